// The controller path end to end (docs/controllers.md): plug-ins in a run,
// moving targets, pd-tracking and pd-attitude against their theory, and the
// grip sensor against the recorded loads.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/trajectory_reader.h"
#include "controllers/rotation_error.h"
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
  // A missing library is refused when the scenario loads (tests/input_integrity_test.cpp).
  expect_stop(with_plugin(doc, "no-such-plugin.so", {{"mode", "zero"}}),
              {"controller.library", "no-such-plugin.so", "does not exist"});
  // On wrench robots a torque is fine.
  json wrench = with_plugin(doc, plugin, {{"mode", "torque"}});
  wrench["robot"]["actuation"] = "wrench";
  EXPECT_NO_THROW(run(wrench));
}

// rotation_vector takes the short way round: q and −q, one rotation, give
// the same vector (+90° about z is (0, 0, π/2), not −270°), and its norm is
// at most π for any unit q (10000 drawn, seeded). Tolerance 1e-12: a few
// ulps of the O(1) angles.
TEST(RotationVector, QAndMinusQGiveOneVectorOfNormAtMostPi) {
  using controllers::Quaternion;
  using controllers::rotation_vector;
  const double c = std::cos(M_PI / 4), s = std::sin(M_PI / 4);
  for (const Quaternion& q : {Quaternion{c, 0, 0, s}, Quaternion{-c, 0, 0, -s}}) {
    const auto theta = rotation_vector(q);
    EXPECT_NEAR(theta[0], 0.0, 1e-12);
    EXPECT_NEAR(theta[1], 0.0, 1e-12);
    EXPECT_NEAR(theta[2], M_PI / 2, 1e-12);
  }
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal;
  for (int k = 0; k < 10000; ++k) {
    Quaternion q = {normal(random), normal(random), normal(random), normal(random)};
    const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
    for (double& e : q) e /= n;
    const auto a = rotation_vector(q);
    const auto b = rotation_vector({-q[0], -q[1], -q[2], -q[3]});
    ASSERT_LE(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), M_PI + 1e-12) << k;
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(a[i], b[i], 1e-12) << k;
  }
}

// A plug-in's command that carries the body out of the world (±1e6 m), or
// makes its state stop being finite, stops the run naming the plug-in and
// the robot that gave it: here robot 1, the one whose x (1.16 m, the box
// team unrotated) is below 1.5. 1e100 N leaves in one step; 1e9 N on the
// 49 kg team reaches 1e6 m at about 0.3 s; 1e5 N goes 1 km in the 1 s run.
TEST(ControllerLaws, APluginCommandThatCarriesTheBodyOutOfTheWorldStopsTheRunNamingIt) {
  json doc = test::box_scenario();
  doc["payload"]["orientation"] = {0.0, 0.0, 0.0};
  const std::string plugin = COTRANSPORT_TEST_PLUGIN;
  const auto push = [&](double newtons) {
    return with_plugin(doc, plugin, {{"mode", "push"}, {"newtons", newtons}, {"below_x", 1.5}});
  };
  expect_stop(push(1e100), {plugin, "robot 1", "left the world (±1e+06 m)", "a force of 1e+100 N"});
  expect_stop(push(1e9), {plugin, "robot 1", "left the world", "a force of 1e+09 N"});
  EXPECT_NO_THROW(run(push(1e5)));
}

// A built-in law's run that drifts out of the world stops too, naming the
// file's values: every robot off, the payload at 1e4 m/s from x = 2 m
// crosses 1e6 m at t ≈ 100 s of the 200 s run.
TEST(ControllerLaws, ARunThatDriftsOutOfTheWorldStops) {
  json doc = test::box_scenario();
  doc["payload"]["velocity"] = {1e4, 0.0, 0.0};
  doc["faults"] = json::array();
  for (int i = 0; i < 3; ++i) doc["faults"].push_back({{"robot", i}, {"time", 0.0}, {"mode", "off"}});
  doc["simulation"] = {{"duration", 200.0}, {"timestep", 0.1}, {"output_rate", 1.0}};
  expect_stop(doc, {"left the world", "t = 100."});
  doc["simulation"]["duration"] = 99.0;
  EXPECT_NO_THROW(run(doc));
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

// A pd-attitude turn on wrench robots with `torque_limit` per axis.
json attitude_turn(double torque_limit, double duration) {
  json doc = test::box_scenario();
  doc["robot"]["actuation"] = "wrench";
  doc["robot"]["torque_limit"] = {torque_limit, torque_limit, torque_limit};
  doc["controller"] = {{"type", "pd-attitude"}, {"kp", 0.5}, {"kd", 5.0}, {"kr", 0.2}, {"kw", 2.0}};
  doc["target"] = json::parse(R"({"waypoints": [{"time": 0, "position": [0, 0, 0]},
      {"time": 10, "position": [0, 0, 0], "rotation": [0, 0, 1.5707963267948966]}]})");
  doc["simulation"] = {{"duration", duration}, {"timestep", 0.002}, {"output_rate", 50.0}};
  return doc;
}

TEST(ControllerLaws, AWaypointRunRecordsItsReferenceAndMeasuresTheErrorFromIt) {
  const json doc = attitude_turn(0.05, 5.0);  // ends mid-turn: r(t) is not the last waypoint
  const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const MassProperties mass = compute_mass_properties(s);
  const Trajectory tr = simulate(s, mass);
  ASSERT_TRUE(tr.reference);
  EXPECT_EQ(tr.reference->interpolation, "linear");
  ASSERT_EQ(tr.reference->waypoints.size(), 2u);
  EXPECT_EQ(tr.target, Vec3::Zero());
  ASSERT_EQ(tr.reference_position.size(), tr.frame_count());
  ASSERT_EQ(tr.reference_rotation.size(), tr.frame_count());
  ASSERT_EQ(tr.robot_torques.size(), tr.frame_count());
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    // r(t) at the frame's own time, the same evaluation as the loop's. The
    // frame's time is recorded as the file writes it (k·dt rounded, 1e-14 s
    // off at most here), so r(t) agrees to that times its rate: 1e-12 is
    // a hundred times that, and a frame off by one step (2 ms) is 1e-4 off.
    const ReferenceState r = s.reference(tr.t[k]);
    EXPECT_LT((tr.reference_position[k] - r.position).norm(), 1e-12) << "frame " << k;
    EXPECT_LT((tr.reference_rotation[k].coeffs() - r.rotation.coeffs()).norm(), 1e-12) << "frame " << k;
    EXPECT_EQ(tr.robot_torques[k].size(), 3u);
  }
  // Half way through the turn at 5 s: 45° about z.
  EXPECT_NEAR(
      tr.reference_rotation.back().angularDistance(Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()))), 0.0,
      1e-12);  // slerp round-off on O(1) numbers
  // e_o from r(t) at the last frame, not from the target.
  EXPECT_EQ(tr.summary.final_error, tr.payload_position.back() - tr.reference_position.back());

  // The file holds the columns and gives them back (to its rounding).
  const auto dir = std::filesystem::temp_directory_path() / "cotransport-controller-laws-reference";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const Trajectory back = read_trajectory_file(write_trajectory_file(dir, tr, s, mass));
  std::filesystem::remove_all(dir);
  const Trajectory written = trajectory_as_written(tr);
  ASSERT_TRUE(back.reference);
  EXPECT_EQ(back.reference->waypoints.back().rotation, tr.reference->waypoints.back().rotation);
  EXPECT_EQ(back.reference_position, written.reference_position);
  EXPECT_EQ(back.robot_torques, written.robot_torques);
  EXPECT_EQ(back.reference_rotation.size(), written.reference_rotation.size());

  // A fixed target on force robots: none of these columns.
  const Trajectory plain = run(test::box_scenario());
  EXPECT_FALSE(plain.reference);
  EXPECT_TRUE(plain.reference_position.empty());
  EXPECT_TRUE(plain.reference_rotation.empty());
  EXPECT_TRUE(plain.robot_torques.empty());
  // Waypoints without a rotation: positions only.
  json positions = test::box_scenario();
  positions["target"] =
      json::parse(R"({"waypoints": [{"time": 0, "position": [0, 0, 0]}, {"time": 1, "position": [1, 0, 0]}]})");
  const Trajectory moving = run(positions);
  EXPECT_EQ(moving.reference_position.size(), moving.frame_count());
  EXPECT_TRUE(moving.reference_rotation.empty());
}

TEST(ControllerLaws, PdAttitudeTorquesNeverExceedTheirLimitsInTheRobotFrame) {
  // At the start the turn asks kr·θ up to 0.2 · π/2 ≈ 0.3 N·m about z: a
  // 0.05 N·m limit binds, a 1 N·m one never does.
  for (const double limit : {0.05, 1.0}) {
    SCOPED_TRACE(limit);
    json doc = attitude_turn(limit, 20.0);
    doc["robots"][2]["orientation"] = {0.4, 0.0, 1.0};  // a turned robot: its axes are not the payload's
    const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
    const Trajectory tr = simulate(s, compute_mass_properties(s));
    double largest = 0.0;
    for (std::size_t k = 0; k < tr.frame_count(); ++k)
      for (std::size_t i = 0; i < 3; ++i) {
        const Mat3 R_WB = tr.payload_orientation[k].toRotationMatrix() * s.robot_rotation(i);
        const Vec3 tau_B = R_WB.transpose() * tr.robot_torques[k][i];
        // The torque is held in the robot's frame and recorded in the world:
        // turning it back costs a few ulps of 0.05 N·m, far below 1e-12.
        EXPECT_LE(tau_B.cwiseAbs().maxCoeff(), limit + 1e-12) << "frame " << k << " robot " << i;
        largest = std::max(largest, tau_B.cwiseAbs().maxCoeff());
      }
    if (limit < 0.1)
      EXPECT_NEAR(largest, limit, 1e-12);  // it binds
    else
      EXPECT_LT(largest, 0.5 * limit);  // it never does
  }
}

TEST(ControllerLaws, ATwoRobotTeamSettlesOnlyWithPdAttitude) {
  // The shipped team: two robots on the box's x axis, the box spinning at
  // 0.05 rad/s about that line, which the PD forces cannot damp.
  json doc = read_json_file((test::scenarios_dir() / "attitude-two-robot-team.json").string());
  doc["simulation"]["duration"] = 100.0;  // pd-attitude settles by ~56 s
  const Summary attitude = run(doc).summary;
  EXPECT_TRUE(attitude.settled);
  EXPECT_TRUE(attitude.warnings.empty());  // the torques damp the line's rotation
  // ρ_o = 0 (the robots are symmetric about O), so e_o* = 0; at 100 s the
  // last of the decay is ~1e-5 m: 1e-4 m bounds it.
  EXPECT_LT(attitude.final_error_norm, 1e-4);
  doc["controller"] = {{"type", "pd"}, {"kp", 0.5}, {"kd", 5.0}};
  doc["robot"]["actuation"] = "force";
  const Summary pd = run(doc).summary;
  EXPECT_FALSE(pd.settled);
  ASSERT_EQ(pd.warnings.size(), 1u);
  EXPECT_NE(pd.warnings[0].find("one line"), std::string::npos);
}

TEST(ControllerLaws, BadControllerKeysNameTheKeyPathAndTheValue) {
  const auto expect_bad = [](const json& controller, std::initializer_list<std::string> parts) {
    json doc = test::box_scenario();
    doc["robot"]["actuation"] = "wrench";
    doc["controller"] = controller;
    try {
      parse_scenario(doc, "s.json");
      ADD_FAILURE() << "accepted " << controller.dump();
    } catch (const InputError& e) {
      const std::string message = e.what();
      for (const auto& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  };
  const json attitude = {{"type", "pd-attitude"}, {"kp", 0.5}, {"kd", 5.0}, {"kr", 0.2}, {"kw", 2.0}};
  json bad = attitude;
  bad["kr"] = -0.2;
  expect_bad(bad, {"s.json", "controller.kr", "-0.2"});
  bad = attitude;
  bad["kw"] = "2";
  expect_bad(bad, {"controller.kw", "\"2\""});
  bad = attitude;
  bad["kw"] = 0.0;  // the boundary: gains must be > 0
  expect_bad(bad, {"controller.kw", "0"});
  bad = attitude;
  bad.erase("kr");
  expect_bad(bad, {"controller", "kr"});
  expect_bad({{"type", "pd-tracking"}, {"kp", 0.5}, {"kd", 5.0}, {"kr", 0.2}}, {"controller", "kr"});
  const json plugin = {{"type", "plugin"}, {"library", COTRANSPORT_TEST_PLUGIN}, {"params", json::object()}};
  bad = plugin;
  bad["library"] = 3;
  expect_bad(bad, {"controller.library", "3"});
  bad = plugin;
  bad["library"] = "";
  expect_bad(bad, {"controller.library", "shared library"});
  bad = plugin;
  bad["params"] = json::array({1, 2});
  expect_bad(bad, {"controller.params", "object", "[1,2]"});
  bad = plugin;
  bad.erase("params");
  expect_bad(bad, {"controller", "params"});
  bad = plugin;
  bad["kp"] = 0.5;
  expect_bad(bad, {"controller", "kp"});
  expect_bad({{"type", "pid"}, {"kp", 0.5}}, {"controller.type", "pid"});
  // The good forms parse.
  json doc = test::box_scenario();
  doc["robot"]["actuation"] = "wrench";
  doc["controller"] = attitude;
  EXPECT_NO_THROW(parse_scenario(doc, "s.json"));
  doc["controller"] = plugin;
  EXPECT_NO_THROW(parse_scenario(doc, "s.json"));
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
