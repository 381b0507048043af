// The shared reference r(t) of a waypoint target, against values worked by
// hand, and its parsing and echo. Tolerances: 1e-12, a few ulps of the
// O(1) numbers involved (the interpolation is a handful of operations).

#include "app/scenario/reference.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "app/scenario/scenario_file.h"
#include "scenario_file_fixture.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;
constexpr double kTol = 1e-12;

ReferencePath tour(Interpolation interpolation) {
  // Two segments: 10 s from (0,0,0) to (3,0,0) while turning 90° about z,
  // then 20 s to (3,4,0) holding the turn (rotation absent: the previous).
  return ReferencePath({{10.0, Vec3(0, 0, 0), std::nullopt},
                        {20.0, Vec3(3, 0, 0), Vec3(0, 0, M_PI / 2)},
                        {40.0, Vec3(3, 4, 0), std::nullopt}},
                       interpolation);
}

// The slerp's turn is R_{k+1}·R_kᵀ, applied on the left (world frame): from
// R_a = Rx(90°) to R_b = Rz(90°)·Rx(90°) over 10 s it is Rz(90°), so at
// t = 5 the rotation is Rz(45°)·Rx(90°) and ω_d = (0, 0, π/20); R_b at
// t = 10. (R_kᵀ·R_{k+1} would turn about Rx(90°)ᵀ·z, the y axis: the two
// agree only when the rotations commute, as every turn about z does.)
TEST(ReferenceTest, SlerpTurnsInTheWorldFrameBetweenRotationsThatDoNotCommute) {
  const ReferencePath path(
      {{0.0, Vec3::Zero(), Vec3(M_PI / 2, 0, 0)}, {10.0, Vec3::Zero(), Vec3(M_PI / 2, 0, M_PI / 2)}},
      Interpolation::kLinear);
  const Eigen::Matrix3d Rx = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitX()).toRotationMatrix();
  const auto Rz = [](double angle) { return Eigen::AngleAxisd(angle, Vec3::UnitZ()).toRotationMatrix(); };
  ReferenceState r = path.at(5.0);
  EXPECT_TRUE(r.rotation.toRotationMatrix().isApprox(Rz(M_PI / 4) * Rx, kTol)) << r.rotation.toRotationMatrix();
  EXPECT_TRUE(test::near(r.angular_velocity, Vec3(0, 0, M_PI / 20), kTol));
  r = path.at(10.0);
  EXPECT_TRUE(r.rotation.toRotationMatrix().isApprox(Rz(M_PI / 2) * Rx, kTol)) << r.rotation.toRotationMatrix();
}

TEST(ReferenceTest, LinearPositionAndVelocityBetweenWaypoints) {
  const ReferencePath path = tour(Interpolation::kLinear);
  // t = 12.5: a quarter of the first segment, 0.3 m/s along x.
  ReferenceState r = path.at(12.5);
  EXPECT_TRUE(test::near(r.position, Vec3(0.75, 0, 0), kTol));
  EXPECT_TRUE(test::near(r.velocity, Vec3(0.3, 0, 0), kTol));
  // t = 30: half the second segment, 4 m in 20 s along y.
  r = path.at(30.0);
  EXPECT_TRUE(test::near(r.position, Vec3(3, 2, 0), kTol));
  EXPECT_TRUE(test::near(r.velocity, Vec3(0, 0.2, 0), kTol));
}

TEST(ReferenceTest, SlerpRotationAndItsAngularVelocity) {
  const ReferencePath path = tour(Interpolation::kLinear);
  // A quarter of the way from none to 90° about z: 22.5° about z, turning
  // at (π/2)/10 s about z.
  const ReferenceState r = path.at(12.5);
  const Eigen::Quaterniond expected(Eigen::AngleAxisd(M_PI / 8, Vec3::UnitZ()));
  EXPECT_NEAR(std::abs(r.rotation.dot(expected)), 1.0, kTol);
  EXPECT_TRUE(test::near(r.angular_velocity, Vec3(0, 0, M_PI / 20), kTol));
  // The second segment holds the turn: no angular velocity.
  const ReferenceState held = path.at(30.0);
  EXPECT_NEAR(std::abs(held.rotation.dot(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ())))), 1.0, kTol);
  EXPECT_TRUE(test::near(held.angular_velocity, Vec3::Zero(), kTol));
}

TEST(ReferenceTest, SlerpTakesTheShortWayRound) {
  // From yaw 170° to yaw −170°: 20° through 180°, not 340° back.
  const ReferencePath path(
      {{0.0, Vec3::Zero(), Vec3(0, 0, 170 * M_PI / 180)}, {10.0, Vec3::Zero(), Vec3(0, 0, -170 * M_PI / 180)}},
      Interpolation::kLinear);
  const ReferenceState r = path.at(5.0);
  EXPECT_NEAR(std::abs(r.rotation.dot(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI, Vec3::UnitZ())))), 1.0, kTol);
  EXPECT_TRUE(test::near(r.angular_velocity, Vec3(0, 0, (20 * M_PI / 180) / 10), kTol));
}

TEST(ReferenceTest, BeforeTheFirstAndAfterTheLastAtRest) {
  const ReferencePath path = tour(Interpolation::kLinear);
  for (double t : {0.0, 9.999}) {
    const ReferenceState r = path.at(t);
    EXPECT_TRUE(test::near(r.position, Vec3::Zero(), kTol)) << t;
    EXPECT_TRUE(test::near(r.velocity, Vec3::Zero(), kTol)) << t;
    EXPECT_NEAR(std::abs(r.rotation.w()), 1.0, kTol) << t;
  }
  for (double t : {40.0, 1e5}) {
    const ReferenceState r = path.at(t);
    EXPECT_TRUE(test::near(r.position, Vec3(3, 4, 0), kTol)) << t;
    EXPECT_TRUE(test::near(r.velocity, Vec3::Zero(), kTol)) << t;
    EXPECT_TRUE(test::near(r.angular_velocity, Vec3::Zero(), kTol)) << t;
  }
}

TEST(ReferenceTest, AtAWaypointTheSegmentStartingThereApplies) {
  const ReferenceState r = tour(Interpolation::kLinear).at(20.0);
  EXPECT_TRUE(test::near(r.position, Vec3(3, 0, 0), kTol));
  EXPECT_TRUE(test::near(r.velocity, Vec3(0, 0.2, 0), kTol));
}

TEST(ReferenceTest, StepHoldsEachWaypointFromItsTime) {
  const ReferencePath path = tour(Interpolation::kStep);
  const auto quarter_turn = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()));
  struct Case {
    double t;
    Vec3 position;
    bool turned;
  };
  for (const Case& c :
       {Case{5.0, Vec3(0, 0, 0), false}, Case{19.99, Vec3(0, 0, 0), false}, Case{20.0, Vec3(3, 0, 0), true},
        Case{39.0, Vec3(3, 0, 0), true}, Case{40.0, Vec3(3, 4, 0), true}}) {
    const ReferenceState r = path.at(c.t);
    EXPECT_TRUE(test::near(r.position, c.position, kTol)) << c.t;
    EXPECT_TRUE(test::near(r.velocity, Vec3::Zero(), 0.0)) << c.t;
    EXPECT_TRUE(test::near(r.angular_velocity, Vec3::Zero(), 0.0)) << c.t;
    EXPECT_NEAR(std::abs(r.rotation.dot(c.turned ? quarter_turn : Eigen::Quaterniond::Identity())), 1.0, kTol) << c.t;
  }
}

TEST(ReferenceTest, AFixedTargetIsAtRestWithoutRotation) {
  const ReferenceState r = fixed_reference(Vec3(1, 2, 3));
  EXPECT_EQ(r.position, Vec3(1, 2, 3));
  EXPECT_EQ(r.velocity, Vec3::Zero());
  EXPECT_EQ(r.rotation.coeffs(), Eigen::Quaterniond::Identity().coeffs());
  EXPECT_EQ(r.angular_velocity, Vec3::Zero());
}

class TargetFileTest : public test::ScenarioFileFixture {
 protected:
  // The box scenario with `target` must fail to load, naming the file and every part.
  void expect_target_error(const json& target, std::initializer_list<std::string> parts) {
    json doc = test::box_scenario();
    doc["target"] = target;
    expect_error(doc, parts);
  }
};

TEST_F(TargetFileTest, AFixedTargetEchoesAsBefore) {
  const Scenario s = load(test::box_scenario());
  EXPECT_FALSE(s.path);
  EXPECT_EQ(scenario_to_json(s)["target"].dump(), "[0.0,0.0,0.0]");
}

TEST_F(TargetFileTest, WaypointsLoadEchoAndReload) {
  json doc = test::box_scenario();
  doc["target"] = json::parse(R"({"waypoints": [{"time": 0, "position": [0, 0, 0]},
      {"time": 60, "position": [3, 0, 0], "rotation": [0, 0, 1.5708]}, {"time": 120, "position": [3, 3, 0]}]})");
  const Scenario s = load(doc);
  ASSERT_TRUE(s.path);
  EXPECT_EQ(s.path->interpolation(), Interpolation::kLinear);  // the default
  EXPECT_EQ(s.target, Vec3(3, 3, 0));                          // the last waypoint
  EXPECT_TRUE(s.path->rotates());
  const auto echo = scenario_to_json(s);
  EXPECT_EQ(echo["target"].dump(),
            R"({"waypoints":[{"time":0.0,"position":[0.0,0.0,0.0]},{"time":60.0,"position":[3.0,0.0,0.0],)"
            R"("rotation":[0.0,0.0,1.5708]},{"time":120.0,"position":[3.0,3.0,0.0]}],"interpolation":"linear"})");
  const Scenario again = load(json::parse(echo.dump()));
  EXPECT_EQ(scenario_to_json(again).dump(), echo.dump());
}

TEST_F(TargetFileTest, RejectsBadWaypoints) {
  const json one = {{"time", 0}, {"position", {0, 0, 0}}};
  expect_target_error("here", {"target", "must be [x, y, z] or", "\"here\""});
  expect_target_error({{"waypoints", json::array()}}, {"target.waypoints", "at least one waypoint"});
  expect_target_error({{"waypoints", one}}, {"target.waypoints", "array"});
  expect_target_error({{"waypoints", {one}}, {"interpolation", "cubic"}},
                      {"target.interpolation", "\"linear\" or \"step\"", "cubic"});
  expect_target_error({{"waypoints", {one}}, {"interpolation", 1}}, {"target.interpolation", "string"});
  expect_target_error({{"waypoints", {one}}, {"speed", 1}}, {"target", "speed"});
  expect_target_error({{"waypoints", {{{"time", -1}, {"position", {0, 0, 0}}}}}}, {"target.waypoints[0].time", "-1"});
  expect_target_error({{"waypoints", {{{"time", "0"}, {"position", {0, 0, 0}}}}}},
                      {"target.waypoints[0].time", "\"0\""});
  expect_target_error({{"waypoints", {{{"position", {0, 0, 0}}}}}}, {"target.waypoints[0]", "time"});
  expect_target_error({{"waypoints", {one, {{"time", 0}, {"position", {1, 0, 0}}}}}},
                      {"target.waypoints[1].time", "strictly", "got 0"});
  expect_target_error({{"waypoints", {{{"time", 5}, {"position", {0, 0, 0}}}, {{"time", 4}, {"position", {1, 0, 0}}}}}},
                      {"target.waypoints[1].time", "got 4"});
  expect_target_error({{"waypoints", {{{"time", 0}, {"position", {0, 0}}}}}}, {"target.waypoints[0].position"});
  expect_target_error({{"waypoints", {{{"time", 0}, {"position", {0, 0, 1e9}}}}}}, {"target.waypoints[0].position[2]"});
  expect_target_error({{"waypoints", {{{"time", 0}, {"position", {0, 0, 0}}, {"rotation", {0, true, 0}}}}}},
                      {"target.waypoints[0].rotation[1]", "true"});
  expect_target_error({{"waypoints", {{{"time", 0}, {"position", {0, 0, 0}}, {"turn", 1}}}}},
                      {"target.waypoints[0]", "turn"});
}

}  // namespace
}  // namespace cot
