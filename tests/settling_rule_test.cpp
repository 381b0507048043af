// The settling rule's thresholds, pinned: for each one a run just inside it
// and one just outside it, built by hand so nothing else decides. The
// thresholds are the documented ones (docs/trajectory-format.md), and the
// rule is the default a run uses, so a loosened or tightened default fails.

#include <gtest/gtest.h>

#include "app/analysis/settling.h"

namespace cot {
namespace {

// The documented values, written out rather than read from SettleRule.
constexpr double kSpeed = 1e-4;          // m/s
constexpr double kAngularSpeed = 1e-4;   // rad/s
constexpr double kCentroidError = 1e-4;  // m
constexpr double kPositionBand = 1e-3;   // m
constexpr double kAngleBand = 1e-3;      // rad

// Just inside and just outside a threshold.
constexpr double kInside = 0.9;
constexpr double kOutside = 1.1;

const Vec3 kTarget(1.0, -2.0, 0.5);
const Vec3 kRestingPosition(0.2, 0.3, -0.1);
constexpr std::size_t kFrames = 10;
constexpr std::size_t kFirstAtRest = 6;  // frames 0..5 differ from the final pose

// Not parallel to any axis, so a rule that tested one component would fail.
Vec3 oblique(double length) { return Vec3(1.0, 2.0, -2.0).normalized() * length; }

// Two robots whose centroid is on the target, the payload at rest from
// frame kFirstAtRest on; frames before that are moved by `early_offset` and
// turned by `early_angle` from the final pose.
Trajectory resting_run(double early_offset = 10.0 * kPositionBand, double early_angle = 0.0) {
  Trajectory tr;
  tr.target = kTarget;
  tr.geometry.robot_positions = {Vec3(0.5, 0.0, 0.0), Vec3(-0.5, 0.0, 0.0)};
  for (std::size_t k = 0; k < kFrames; ++k) {
    const bool early = k < kFirstAtRest;
    tr.t.push_back(0.5 * static_cast<double>(k));
    tr.payload_position.push_back(kRestingPosition + (early ? oblique(early_offset) : Vec3::Zero()));
    tr.payload_orientation.push_back(
        Eigen::Quaterniond(Eigen::AngleAxisd(early ? early_angle : 0.0, Vec3(0.0, 0.6, 0.8))));
    tr.payload_velocity.push_back(Vec3::Zero());
    tr.payload_angular_velocity.push_back(Vec3::Zero());
    tr.robot_positions.push_back({kTarget + Vec3(0.5, 0.0, 0.0), kTarget - Vec3(0.5, 0.0, 0.0)});
  }
  return tr;
}

Settling assess(const Trajectory& tr) { return assess_settling(tr, SettleRule{}); }

TEST(SettlingRule, RestingRunSettlesWhenItEntersTheBands) {
  const Settling s = assess(resting_run());
  ASSERT_TRUE(s.settled);
  EXPECT_DOUBLE_EQ(*s.time, 0.5 * kFirstAtRest);
}

TEST(SettlingRule, FinalSpeedThreshold) {
  for (const double factor : {kInside, kOutside}) {
    Trajectory tr = resting_run();
    tr.payload_velocity.back() = oblique(factor * kSpeed);
    EXPECT_EQ(assess(tr).settled, factor < 1.0) << "|v_O| = " << factor * kSpeed;
  }
}

TEST(SettlingRule, FinalAngularSpeedThreshold) {
  for (const double factor : {kInside, kOutside}) {
    Trajectory tr = resting_run();
    tr.payload_angular_velocity.back() = oblique(factor * kAngularSpeed);
    EXPECT_EQ(assess(tr).settled, factor < 1.0) << "|ω| = " << factor * kAngularSpeed;
  }
}

TEST(SettlingRule, FinalCentroidErrorThreshold) {
  for (const double factor : {kInside, kOutside}) {
    Trajectory tr = resting_run();
    for (auto& x : tr.robot_positions.back()) x += oblique(factor * kCentroidError);
    EXPECT_EQ(assess(tr).settled, factor < 1.0) << "|centroid − target| = " << factor * kCentroidError;
  }
}

TEST(SettlingRule, PositionBandDecidesTheSettlingTime) {
  // Early frames inside the band count as settled already; outside it they do not.
  const Settling inside = assess(resting_run(kInside * kPositionBand));
  const Settling outside = assess(resting_run(kOutside * kPositionBand));
  ASSERT_TRUE(inside.settled && outside.settled);
  EXPECT_DOUBLE_EQ(*inside.time, 0.0);
  EXPECT_DOUBLE_EQ(*outside.time, 0.5 * kFirstAtRest);
}

TEST(SettlingRule, AngleBandDecidesTheSettlingTime) {
  const Settling inside = assess(resting_run(0.0, kInside * kAngleBand));
  const Settling outside = assess(resting_run(0.0, kOutside * kAngleBand));
  ASSERT_TRUE(inside.settled && outside.settled);
  EXPECT_DOUBLE_EQ(*inside.time, 0.0);
  EXPECT_DOUBLE_EQ(*outside.time, 0.5 * kFirstAtRest);
}

TEST(SettlingRule, DefaultsAreTheDocumentedThresholds) {
  const SettleRule rule;
  EXPECT_EQ(rule.speed, kSpeed);
  EXPECT_EQ(rule.angular_speed, kAngularSpeed);
  EXPECT_EQ(rule.centroid_error, kCentroidError);
  EXPECT_EQ(rule.position_band, kPositionBand);
  EXPECT_EQ(rule.angle_band, kAngleBand);
}

}  // namespace
}  // namespace cot
