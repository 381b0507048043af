// The controller path end to end (docs/controllers.md): plug-ins in a run,
// moving targets, pd-tracking and pd-attitude against their theory, and the
// grip sensor against the recorded loads.

#include <gtest/gtest.h>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "recording_controller.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

Trajectory run(const json& doc, const ControllerFactory& factory = controllers::make_controller) {
  const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  return simulate(s, compute_mass_properties(s), factory);
}

json with_plugin(json doc, const std::string& library, const json& params) {
  doc["controller"] = {{"type", "plugin"}, {"library", library}, {"params", params}};
  return doc;
}

// Must stop with an InputError holding every one of `parts`.
void expect_stop(const json& doc, std::initializer_list<std::string> parts) {
  try {
    run(doc);
    FAIL() << "the run did not stop";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("inline.json"), std::string::npos) << message;
    for (const auto& part : parts)
      EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
  }
}

TEST(ControllerLaws, APluginComputingPdGivesTheBuiltInsFramesExactly) {
  const json pd = test::box_scenario();
  const Trajectory a = run(pd);
  const Trajectory b = run(with_plugin(pd, COTRANSPORT_MY_PD_PLUGIN, {{"kp", 0.5}, {"kd", 5.0}}));
  ASSERT_EQ(a.frame_count(), b.frame_count());
  for (std::size_t k = 0; k < a.frame_count(); ++k) {
    ASSERT_EQ(a.payload_position[k], b.payload_position[k]) << "frame " << k;
    ASSERT_EQ(a.payload_orientation[k].coeffs(), b.payload_orientation[k].coeffs()) << "frame " << k;
    ASSERT_EQ(a.robot_forces[k], b.robot_forces[k]) << "frame " << k;
    ASSERT_EQ(a.grip_forces[k], b.grip_forces[k]) << "frame " << k;
  }
  EXPECT_EQ(a.summary.final_error, b.summary.final_error);
  // A plug-in has no theory: every measurement, no prediction.
  EXPECT_TRUE(a.summary.has_prediction);
  EXPECT_FALSE(b.summary.has_prediction);
}

TEST(ControllerLaws, EveryRobotHasItsOwnPluginInstance) {
  // The plug-in fails if one instance is asked twice for one time, as one
  // shared by the three robots would be.
  EXPECT_NO_THROW(run(with_plugin(test::box_scenario(), COTRANSPORT_TEST_PLUGIN, {{"mode", "one-per-robot"}})));
}

TEST(ControllerLaws, APluginThatFailsStopsTheRunNamingLibraryRobotAndMessage) {
  const json doc = test::box_scenario();
  const std::string plugin = COTRANSPORT_TEST_PLUGIN;
  expect_stop(with_plugin(doc, plugin, {{"mode", "create-fails"}}), {plugin, "robot 0", "asked to fail in create"});
  expect_stop(with_plugin(doc, plugin, {{"mode", "compute-fails"}}),
              {plugin, "robot 0", "t = 0.5", "asked to fail in compute"});
  expect_stop(with_plugin(doc, plugin, {{"mode", "nan"}}), {plugin, "robot 0", "non-finite"});
  expect_stop(with_plugin(doc, plugin, {{"mode", "torque"}}),
              {plugin, "robot 0", "torque", "robot.actuation is \"force\""});
  expect_stop(with_plugin(doc, COTRANSPORT_TEST_PLUGIN_ABI2, {{"mode", "zero"}}),
              {COTRANSPORT_TEST_PLUGIN_ABI2, "robot 0", "ABI 2"});
  expect_stop(with_plugin(doc, COTRANSPORT_TEST_PLUGIN_NO_EXPORT, {{"mode", "zero"}}),
              {COTRANSPORT_TEST_PLUGIN_NO_EXPORT, "robot 0", "cot_controller_plugin"});
  expect_stop(with_plugin(doc, "no-such-plugin.so", {{"mode", "zero"}}), {"no-such-plugin.so", "robot 0"});
  // On wrench robots a torque is fine.
  json wrench = with_plugin(doc, plugin, {{"mode", "torque"}});
  wrench["robot"]["actuation"] = "wrench";
  EXPECT_NO_THROW(run(wrench));
}

// A symmetric team on a box at rest in its own frame: the robots' centroid
// is the body's centre of mass, so the centroid moves as one mass M under
// Σu_i and nothing turns.
json symmetric_team(const std::string& type) {
  json doc = test::box_scenario();
  doc["payload"]["position"] = {-0.1, 0.0, 0.0};
  doc["payload"]["orientation"] = {0.0, 0.0, 0.0};
  doc["payload"]["velocity"] = {0.01, 0.0, 0.0};
  doc["robots"] = json::parse(
      R"([{"position": [0.84, 0, 0]}, {"position": [-0.84, 0, 0]}, {"position": [0, 0.64, 0]}, {"position": [0, -0.64, 0]}])");
  doc["controller"]["type"] = type;
  // 0.01 m/s along x for 200 s; the run stops at 100 s, mid-way.
  doc["target"] =
      json::parse(R"({"waypoints": [{"time": 0, "position": [0, 0, 0]}, {"time": 200, "position": [2, 0, 0]}]})");
  doc["simulation"] = {{"duration", 100.0}, {"timestep", 0.002}, {"output_rate", 1.0}};
  return doc;
}

Vec3 centroid_error_at_end(const Trajectory& tr, const Vec3& reference) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& x : tr.robot_positions.back()) c += x;
  return c / static_cast<double>(tr.robot_positions.back().size()) - reference;
}

TEST(ControllerLaws, PdLagsAConstantVelocityTargetByKdVOverKpAndPdTrackingDoesNot) {
  const Vec3 reference(1.0, 0.0, 0.0);  // x_d(100 s)
  // kd·v/kp = 5 · 0.01 / 0.5 = 0.1 m behind. The run starts 0.1 m behind at
  // speed v, pd's steady state; pd-tracking's 0.1 m decays with the slowest
  // mode (time constant ≈ 6.5 s for M = 58.3 kg, N·kp = 2, N·kd = 20) to
  // ~1e-8 m by 100 s. Bound 1e-6 m: far above both residuals, far below
  // the 0.1 m the two laws differ by.
  const Vec3 pd = centroid_error_at_end(run(symmetric_team("pd")), reference);
  EXPECT_TRUE(test::near(pd, Vec3(-0.1, 0.0, 0.0), 1e-6));
  const Vec3 tracking = centroid_error_at_end(run(symmetric_team("pd-tracking")), reference);
  EXPECT_TRUE(test::near(tracking, Vec3::Zero(), 1e-6));
}

TEST(ControllerLaws, AfterTheLastWaypointTheFinalErrorIsTheTheorys) {
  for (const char* type : {"pd", "pd-tracking"}) {
    SCOPED_TRACE(type);
    json doc = test::box_scenario();  // asymmetric: ρ_o ≠ 0
    doc["controller"]["type"] = type;
    doc["target"] = json::parse(R"({"waypoints": [{"time": 0, "position": [2, 1.5, 1]},
        {"time": 20, "position": [0, 0, 0]}], "interpolation": "linear"})");
    doc["simulation"] = {{"duration", 200.0}, {"timestep", 0.002}};
    const Summary s = run(doc).summary;
    EXPECT_TRUE(s.settled);
    EXPECT_GT(s.predicted_error_norm, 0.01);
    EXPECT_TRUE(test::near(s.final_error, s.predicted_error, 1e-6));
  }
}

TEST(ControllerLaws, PdAttitudeEndsAtTheCommandedRotation) {
  json doc = test::box_scenario();
  doc["robot"]["actuation"] = "wrench";
  doc["controller"] = {{"type", "pd-attitude"}, {"kp", 0.5}, {"kd", 5.0}, {"kr", 0.2}, {"kw", 2.0}};
  doc["target"] = json::parse(R"({"waypoints": [{"time": 0, "position": [0, 0, 0]},
      {"time": 30, "position": [0, 0, 0], "rotation": [0, 0, 1.5707963267948966]}]})");
  doc["simulation"] = {{"duration", 450.0}, {"timestep", 0.002}};
  const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const Trajectory tr = simulate(s, compute_mass_properties(s));
  // R* = ΔR_d·R_WP(0): a quarter turn about the world's z of the start.
  const Eigen::Matrix3d R0 = tr.payload_orientation.front().toRotationMatrix();
  const Eigen::Matrix3d expected = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix() * R0;
  const Eigen::Matrix3d final = tr.payload_orientation.back().toRotationMatrix();
  // The slowest mode is the turn: stiffness N·kr = 0.6 N·m/rad against the
  // damping N·kw = 6 plus what the PD forces add, kd·Σ|r_i|² ≈ 9 N·m·s:
  // a time constant of ~22 s (measured). 420 s after the last waypoint the
  // residual is ~5e-9 rad (the 1.57 rad turn times e^-19); 1e-6 rad bounds
  // it with margin, and the turn taken in the payload's frame instead
  // (R_WP(0)·ΔR_d) would miss by 0.51 rad.
  EXPECT_LT(Eigen::AngleAxisd(final * expected.transpose()).angle(), 1e-6);
  EXPECT_TRUE(tr.summary.settled);
  // e_o* = −(1/N)·R*·ρ_o with that R*.
  const Vec3 predicted = -expected * tr.summary.rho_o / static_cast<double>(s.robots.size());
  EXPECT_TRUE(test::near(tr.summary.final_error, predicted, 1e-6));
}

TEST(ControllerLaws, PdAttitudeNeedsWrenchRobots) {
  json doc = test::box_scenario();
  doc["controller"] = {{"type", "pd-attitude"}, {"kp", 0.5}, {"kd", 5.0}, {"kr", 0.2}, {"kw", 2.0}};
  try {
    parse_scenario(doc, "s.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("controller.type: needs robot.actuation \"wrench\""), std::string::npos)
        << e.what();
  }
  doc["controller"].erase("kw");
  doc["robot"]["actuation"] = "wrench";
  EXPECT_THROW(parse_scenario(doc, "s.json"), InputError);
}

TEST(ControllerLaws, GripSensorReadsTheRecordedLoadsOneStepEarlierInTheRobotFrame) {
  json doc = test::box_scenario();
  doc["robot"]["sensing"] = {{"grip", true}};
  doc["robots"][2]["orientation"] = {0.0, 0.0, 1.0};  // a turned robot: its frame is not the payload's
  doc["simulation"] = {{"duration", 0.2}, {"timestep", 0.002}, {"output_rate", 500.0}};  // a frame every step
  std::vector<std::unique_ptr<test::Recorder>> recorders;
  const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const Trajectory tr = simulate(s, compute_mass_properties(s), test::recording_factory(&recorders));
  ASSERT_EQ(recorders.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    const auto& seen = recorders[i]->seen;
    ASSERT_EQ(seen.size(), tr.frame_count());
    EXPECT_EQ(seen[0].has_grip, 1);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(seen[0].grip_force[a], 0.0);  // no step completed yet
    for (std::size_t k = 1; k < seen.size(); ++k) {
      const Eigen::Matrix3d R_WB = tr.payload_orientation[k - 1].toRotationMatrix() * s.robot_rotation(i);
      const Vec3 F = R_WB.transpose() * tr.grip_forces[k - 1][i];
      const Vec3 M = R_WB.transpose() * tr.grip_moments[k - 1][i];
      // The frames hold the quaternion as the loop had it; rebuilding R_WB
      // from it costs a few ulps of the ~1 N loads: 1e-12.
      EXPECT_TRUE(test::near(Vec3(seen[k].grip_force[0], seen[k].grip_force[1], seen[k].grip_force[2]), F, 1e-12))
          << "robot " << i << " step " << k;
      EXPECT_TRUE(test::near(Vec3(seen[k].grip_torque[0], seen[k].grip_torque[1], seen[k].grip_torque[2]), M, 1e-12))
          << "robot " << i << " step " << k;
    }
  }
  // Without the key the sensor is absent.
  recorders.clear();
  doc["robot"].erase("sensing");
  run(doc, test::recording_factory(&recorders));
  EXPECT_EQ(recorders[0]->seen.back().has_grip, 0);
}

}  // namespace
}  // namespace cot
