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

// ---- the noisy rule (probe item 23): each of its conditions on its own ----

// 401 frames 0.1 s apart: the final window (a quarter of the run) is frames
// 300..400, 101 of them, so its halves have 50 and 51 frames and a mean
// that divided one half's sum by the other's count would differ.
constexpr std::size_t kNoisyFrames = 401;
constexpr std::size_t kWindowFirst = 300;

// A run whose payload sits at `e(k)` from the target at frame k, jittered by
// ±0.4 mm (a noise-like alternation), not turning, its two robots moving
// with it so that their centroid is `e(k)` plus `centroid_offset` from the
// target.
template <class Offset>
Trajectory noisy_run(Offset e, const Vec3& centroid_offset) {
  Trajectory tr;
  tr.target = kTarget;
  tr.geometry.robot_positions = {Vec3(0.5, 0.0, 0.0), Vec3(-0.5, 0.0, 0.0)};
  for (std::size_t k = 0; k < kNoisyFrames; ++k) {
    const Vec3 jitter = oblique(k % 2 == 0 ? 4e-4 : -4e-4);
    const Vec3 at = kTarget + e(k) + jitter;
    tr.t.push_back(0.1 * static_cast<double>(k));
    tr.payload_position.push_back(at);
    tr.payload_orientation.push_back(Eigen::Quaterniond::Identity());
    tr.payload_velocity.push_back(Vec3::Zero());
    tr.payload_angular_velocity.push_back(Vec3::Zero());
    const Vec3 centroid = kTarget + e(k) + centroid_offset;
    tr.robot_positions.push_back({centroid + Vec3(0.5, 0.0, 0.0), centroid - Vec3(0.5, 0.0, 0.0)});
  }
  return tr;
}

Settling assess_noisy(const Trajectory& tr) {
  NoiseStatistics statistics;
  const Settling s = assess_noisy_settling(tr, SettleRule{}, &statistics);
  EXPECT_DOUBLE_EQ(statistics.window_start, 0.1 * kWindowFirst);
  return s;
}

// At rest 0.3 m off the target (an asymmetric team's e_o*), its robots'
// centroid on it: settled, from the window's first frame at the latest.
TEST(NoisySettlingRule, ANoisyRestOffTheTargetSettles) {
  const Vec3 rest = oblique(0.3);
  const Trajectory tr = noisy_run([&](std::size_t) { return rest; }, -rest);
  const Settling s = assess_noisy(tr);
  ASSERT_TRUE(s.settled);
  EXPECT_LE(*s.time, 0.1 * kWindowFirst);
}

// A slow drift straight through the target, crossing it at mid-window: the
// window's mean is on the target and so is the robots' mean centroid, so
// only the halves' disagreement (10 mm, ten times the band) says it is not
// settled.
TEST(NoisySettlingRule, ASlowDriftThroughTheTargetDoesNotSettle) {
  const auto drift = [](std::size_t k) {
    const double s = (static_cast<double>(k) - 350.0) / 100.0;  // -0.5 .. 0.5 over the window
    return oblique(0.02 * s);
  };
  const Trajectory tr = noisy_run(drift, Vec3::Zero());
  EXPECT_FALSE(assess_noisy(tr).settled);
  // The same drift at 0.09 of the speed (0.9 mm between the halves' means,
  // inside the 1 mm band) settles.
  const auto slow = [](std::size_t k) { return oblique(0.9 * 0.002 * (static_cast<double>(k) - 350.0) / 100.0); };
  EXPECT_TRUE(assess_noisy(noisy_run(slow, Vec3::Zero())).settled);
}

// Each of the other two conditions on its own: the robots' mean centroid
// just inside and just outside the position band, and the mean |ω| just
// inside and just outside kNoisyAngularSpeedFactor times the rule's.
TEST(NoisySettlingRule, CentroidAndSpinThresholds) {
  const Vec3 rest = oblique(0.3);
  for (const double factor : {kInside, kOutside}) {
    const Trajectory off = noisy_run([&](std::size_t) { return rest; }, -rest + oblique(factor * kPositionBand));
    EXPECT_EQ(assess_noisy(off).settled, factor < 1.0) << "centroid " << factor * kPositionBand;
    Trajectory spinning = noisy_run([&](std::size_t) { return rest; }, -rest);
    for (auto& w : spinning.payload_angular_velocity) w = oblique(factor * kNoisyAngularSpeedFactor * kAngularSpeed);
    EXPECT_EQ(assess_noisy(spinning).settled, factor < 1.0)
        << "|ω| " << factor * kNoisyAngularSpeedFactor * kAngularSpeed;
  }
}

}  // namespace
}  // namespace cot
