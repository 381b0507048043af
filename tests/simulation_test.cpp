// The simulation against the theory (Eq. 23), against an independent RK4
// integration of Eqs. (2)–(3), and for determinism.

#include <gtest/gtest.h>

#include "app/analysis/regression.h"
#include "app/analysis/settling.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/theory/pd_theory.h"
#include "app/trajectory/trajectory_json.h"
#include "reference_integrator.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

// kTheoryTolerance (1e-6 m, app/analysis/regression.h) is what `verify`
// promises; a settled PD run sits at the equilibrium of Eq. (13) to within
// ~1e-8 m (measured), so the shipped scenarios must meet it with room to spare.
// Bullet's semi-implicit Euler with forces held over each 2 ms step departs
// from the continuous dynamics by O(dt): 0.32–0.44 mm at worst over these
// runs (measured), under the millimetre the product promises.
constexpr double kPathTolerance = 1e-3;
// Orientation, same comparison. The hand-made teams start spinning and the
// integrators part by up to 4.7e-4 rad (measured); 1 mrad bounds that. The
// paper's teams start at rest and turn little: 7e-6 rad at worst, so they
// are held to 1e-4 rad. Either bound catches a 20 % error in the inertia,
// which turns the payloads 1.8e-4 to 0.1 rad off (checked by hand).
constexpr double kAngleTolerance = 1e-3;
constexpr double kPaperAngleTolerance = 1e-4;

struct TeamRun {
  Scenario scenario;
  MassProperties mass;
  Trajectory trajectory;
};

TeamRun run(const Scenario& scenario) {
  TeamRun r{scenario, compute_mass_properties(scenario), {}};
  r.trajectory = simulate(r.scenario, r.mass);
  return r;
}

TeamRun run_file(const std::filesystem::path& file) { return run(load_scenario(file)); }

TeamRun run_json(const json& document) { return run(parse_scenario(document, test::scenarios_dir() / "inline.json")); }

// The paper's five teams (paper-*.json), the ideal model.
std::vector<std::filesystem::path> shipped_scenarios() {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(test::scenarios_dir()))
    if (entry.path().extension() == ".json" && entry.path().filename().string().rfind("paper-", 0) == 0)
      files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(Simulation, ShipsTheFivePaperScenarios) {
  const auto files = shipped_scenarios();
  ASSERT_EQ(files.size(), 5u);
  const std::size_t robots[] = {4, 4, 6, 8, 10};
  for (std::size_t i = 0; i < files.size(); ++i) {
    EXPECT_EQ(files[i].filename().string().rfind("paper-" + std::to_string(i + 1) + "-", 0), 0u) << files[i];
    EXPECT_EQ(load_scenario(files[i]).robots.size(), robots[i]) << files[i];
  }
}

TEST(Simulation, EveryShippedScenarioEndsWhereTheTheorySays) {
  for (const auto& file : shipped_scenarios()) {
    SCOPED_TRACE(file.string());
    const TeamRun r = run_file(file);
    const Summary& s = r.trajectory.summary;
    EXPECT_TRUE(s.settled);
    EXPECT_NEAR(s.final_error_norm, s.predicted_error_norm, kTheoryTolerance);
    EXPECT_TRUE(test::near(s.final_error, s.predicted_error, kTheoryTolerance));
    // Symmetric teams (ρ_o = 0) bring the payload's centre of mass onto the target.
    if (s.rho_o.norm() < 1e-12) {
      EXPECT_LT(s.final_error_norm, kTheoryTolerance);
    }
    EXPECT_TRUE(s.warnings.empty());
  }
}

TEST(Simulation, LyapunovFunctionNeverIncreases) {
  // V̇ = −kd Σ|ẋ_i|² ≤ 0 (Eq. 19). The discrete integrator may add rounding
  // noise of order ε·V(0) per frame; 1e-9·V(0) is far above that and far
  // below any real energy injection.
  for (const auto& file : shipped_scenarios()) {
    SCOPED_TRACE(file.string());
    const TeamRun r = run_file(file);
    const auto& V = r.trajectory.lyapunov;
    for (std::size_t k = 1; k < V.size(); ++k)
      ASSERT_LE(V[k], V[k - 1] + 1e-9 * V[0]) << "at t = " << r.trajectory.t[k];
    EXPECT_LT(V.back(), 1e-9 * V[0]);
  }
}

TEST(Simulation, SameScenarioGivesTheSameBytes) {
  const auto file = test::scenarios_dir() / "paper-5-rock-10-uniform.json";
  const TeamRun a = run_file(file);
  const TeamRun b = run_file(file);
  EXPECT_EQ(trajectory_file_text(a.trajectory, a.scenario, a.mass),
            trajectory_file_text(b.trajectory, b.scenario, b.mass));
}

// The payload path, compared frame by frame with the RK4 reference.
struct PathDeviation {
  double position = 0.0;  // m, payload centre of mass
  double angle = 0.0;     // rad, payload orientation
};

// With `effects`, the reference models the scenario's robot effects too.
PathDeviation max_path_deviation(const TeamRun& r, const std::optional<test::ReferenceEffects>& effects = {}) {
  const Scenario& s = r.scenario;
  const double kp = s.controller.gain("kp"), kd = s.controller.gain("kd");
  test::ReferenceTeam team{
      r.mass.system.mass, r.mass.system.inertia, {}, r.mass.payload.com - r.mass.system.com, kp, kd, s.target};
  for (const auto& robot : s.robots) team.r.push_back(robot.position - r.mass.system.com);

  test::ReferenceState start;
  const Mat3 R = rotation_from_rpy(s.payload.orientation);
  start.q = Eigen::Quaterniond(R);
  start.w = s.payload.angular_velocity;
  const Vec3 O_world = s.payload.position + R * r.mass.payload.com;
  start.x_c = O_world - R * team.O_from_C;
  start.v_c = s.payload.velocity + (R * start.w).cross(-R * team.O_from_C);

  // Frames are every round(k·steps_per_frame) steps; compare at frames that
  // land on whole multiples, here every 3rd frame (50 steps = 0.1 s).
  const double dt = s.simulation.timestep;
  const int stride_steps = 50;
  const int samples = static_cast<int>(r.trajectory.t.back() / (stride_steps * dt)) + 1;
  const auto path = effects ? test::reference_payload_path(team, start, dt, stride_steps, samples, *effects)
                            : test::reference_payload_path(team, start, dt, stride_steps, samples);
  PathDeviation worst;
  for (std::size_t k = 0; k < r.trajectory.frame_count(); ++k) {
    const long long step = std::llround(r.trajectory.t[k] / dt);
    if (step % stride_steps != 0) continue;
    const test::ReferencePose& reference = path[step / stride_steps];
    worst.position = std::max(worst.position, (r.trajectory.payload_position[k] - reference.O).norm());
    worst.angle = std::max(worst.angle, r.trajectory.payload_orientation[k].angularDistance(reference.q));
  }
  return worst;
}

TEST(Simulation, PaperScenariosFollowAnIndependentIntegration) {
  for (const auto& file : shipped_scenarios()) {
    SCOPED_TRACE(file.string());
    const PathDeviation d = max_path_deviation(run_file(file));
    EXPECT_LT(d.position, kPathTolerance);
    EXPECT_LT(d.angle, kPaperAngleTolerance);
  }
}

// Hand-made teams of every shape: moving and spinning starts, targets off the
// origin, part masses. Each must settle where Eq. (23) says and follow the
// reference integration.
json hand_made(const json& shape, const json& robots) {
  json doc = test::box_scenario();
  doc["payload"]["shape"] = shape;
  doc["payload"]["velocity"] = {0.05, -0.1, 0.02};
  doc["payload"]["angular_velocity"] = {0.1, -0.05, 0.2};
  doc["robots"] = robots;
  doc["target"] = {-1.0, 0.5, 2.0};
  doc["simulation"] = {{"duration", 150.0}, {"timestep", 0.002}};
  return doc;
}

TEST(Simulation, HandMadeTeamsOfEveryShapeMatchTheoryAndReference) {
  const json three = {
      {{"position", {0.7, 0.1, 0.0}}}, {{"position", {-0.5, 0.5, 0.2}}}, {{"position", {0.0, -0.6, -0.3}}}};
  const json sphere = {{"type", "sphere"}, {"radius", 0.3}};
  const json cases[] = {
      hand_made({{"type", "box"}, {"size", {1.0, 0.6, 0.5}}}, three),
      hand_made(sphere, three),
      hand_made({{"type", "cylinder"}, {"radius", 0.3}, {"length", 1.2}, {"axis", "y"}}, three),
      hand_made({{"type", "mesh"}, {"file", "../meshes/rock.obj"}, {"scale", 0.7}}, three),
      hand_made({{"type", "compound"},
                 {"parts",
                  {{{"shape", sphere}, {"position", {0.4, 0, 0}}, {"mass", 15.0}},
                   {{"shape", {{"type", "box"}, {"size", {0.4, 0.4, 0.8}}}},
                    {"position", {-0.3, 0, 0}},
                    {"orientation", {0.0, 0.3, 0.0}},
                    {"mass", 5.0}}}}},
                three),
  };
  for (const auto& doc : cases) {
    SCOPED_TRACE(doc["payload"]["shape"].dump());
    const TeamRun r = run_json(doc);
    const Summary& s = r.trajectory.summary;
    EXPECT_TRUE(s.settled);
    EXPECT_GT(s.predicted_error_norm, 0.01);  // asymmetric on purpose
    EXPECT_NEAR(s.final_error_norm, s.predicted_error_norm, kTheoryTolerance);
    EXPECT_TRUE(test::near(s.final_error, s.predicted_error, kTheoryTolerance));
    const PathDeviation d = max_path_deviation(r);
    EXPECT_LT(d.position, kPathTolerance);
    EXPECT_LT(d.angle, kAngleTolerance);
  }
}

// The reference's own model of a scenario's robot effects.
test::ReferenceEffects reference_effects(const Scenario& s) {
  test::ReferenceEffects e;
  const double dt = s.simulation.timestep;
  if (s.control_rate) e.period_steps = static_cast<int>(std::llround(1.0 / *s.control_rate / dt));
  if (s.sensing) e.delay_steps = static_cast<int>(std::llround(s.sensing->delay / dt));
  e.thrust_limit = s.thrust_limit;
  for (std::size_t i = 0; i < s.robots.size(); ++i) {
    e.R_PB.push_back(s.robot_rotation(i));
    e.off_time.emplace_back();
  }
  for (const auto& f : s.faults) e.off_time[f.robot] = f.time;
  return e;
}

TEST(Simulation, RobotEffectsFollowAnIndependentIntegration) {
  // A clipped, 62.5 Hz, delayed team with turned robots and a fault, and a
  // spinning team of robots with cube inertia. Bullet holds each step's
  // world force while the reference turns the body-fixed thrust through its
  // RK4 stages: the same O(dt) departure as the ideal model, so the same
  // 1 mm / 1 mrad bounds.
  json clipped = hand_made({{"type", "box"}, {"size", {1.0, 0.6, 0.5}}},
                           {{{"position", {0.7, 0.1, 0.0}}, {"orientation", {0.0, 0.0, 1.5708}}},
                            {{"position", {-0.5, 0.5, 0.2}}, {"orientation", {0.3, -0.2, 0.1}}},
                            {{"position", {0.0, -0.6, -0.3}}}});
  clipped["robot"]["thrust_limit"] = {0.849, 0.406, 0.486};
  clipped["robot"]["sensing"] = {{"delay", 0.05}};
  clipped["controller"]["rate"] = 62.5;
  clipped["faults"] = {{{"robot", 2}, {"time", 100.0}, {"mode", "off"}}};
  json spinning =
      hand_made({{"type", "cylinder"}, {"radius", 0.3}, {"length", 1.2}, {"axis", "y"}},
                {{{"position", {0.7, 0.1, 0.0}}}, {{"position", {-0.5, 0.5, 0.2}}}, {{"position", {0.0, -0.6, -0.3}}}});
  spinning["robot"]["inertia"] = "cube";
  spinning["payload"]["angular_velocity"] = {0.3, -0.2, 0.5};
  for (const auto& doc : {clipped, spinning}) {
    SCOPED_TRACE(doc["name"].dump() + " " + doc["robot"].dump());
    const TeamRun r = run_json(doc);
    const PathDeviation d = max_path_deviation(r, reference_effects(r.scenario));
    EXPECT_LT(d.position, kPathTolerance);
    EXPECT_LT(d.angle, kAngleTolerance);
  }
  // The clipped team was clipped, or this test would not test clipping.
  const TeamRun r = run_json(clipped);
  ASSERT_TRUE(r.trajectory.summary.effects);
  EXPECT_GT(r.trajectory.summary.effects->robots[0].clipped_share, 0.0);
}

TEST(Simulation, FramesAreScheduledByStepCount) {
  json doc = test::box_scenario();
  doc["simulation"] = {{"duration", 1.0}, {"timestep", 0.002}};
  TeamRun r = run_json(doc);
  ASSERT_EQ(r.trajectory.frame_count(), 31u);  // t = 0, 1/30, ..., 1
  EXPECT_EQ(r.trajectory.t.front(), 0.0);
  EXPECT_DOUBLE_EQ(r.trajectory.t.back(), 1.0);
  EXPECT_EQ(r.trajectory.summary.steps, 500);
  for (std::size_t k = 0; k < r.trajectory.frame_count(); ++k)
    EXPECT_DOUBLE_EQ(r.trajectory.t[k], std::llround(k * 500.0 / 30.0) * 0.002);

  // A duration off the schedule still ends with the final state.
  doc["simulation"]["duration"] = 1.01;
  r = run_json(doc);
  ASSERT_EQ(r.trajectory.frame_count(), 32u);
  EXPECT_DOUBLE_EQ(r.trajectory.t.back(), 1.01);
}

TEST(Simulation, InitialStateIsTheScenarios) {
  json doc = hand_made({{"type", "box"}, {"size", {1.0, 0.6, 0.5}}},
                       {{{"position", {0.7, 0.1, 0.0}}}, {{"position", {-0.5, 0.5, 0.2}}}});
  const TeamRun r = run_json(doc);
  const Trajectory& tr = r.trajectory;
  EXPECT_TRUE(test::near(tr.payload_position[0], Vec3(2.0, 1.5, 1.0), 1e-12));
  EXPECT_TRUE(test::near(tr.payload_velocity[0], Vec3(0.05, -0.1, 0.02), 1e-12));
  EXPECT_TRUE(test::near(tr.payload_angular_velocity[0], Vec3(0.1, -0.05, 0.2), 1e-12));
  const Mat3 R = rotation_from_rpy(Vec3(0.3, 0.2, 0.1));
  EXPECT_TRUE(test::near(tr.payload_orientation[0].toRotationMatrix(), R, 1e-12));
  EXPECT_TRUE(test::near(tr.robot_positions[0][0], Vec3(2.0, 1.5, 1.0) + R * Vec3(0.7, 0.1, 0.0), 1e-12));
}

TEST(Simulation, DegenerateTeamsAreWarnedAboutAndMayNotSettle) {
  // Two robots always lie on one line; a spin about that line is undamped.
  json doc = test::box_scenario();
  doc["robots"] = {{{"position", {0.84, 0.0, 0.0}}}, {{"position", {-0.84, 0.0, 0.0}}}};
  doc["payload"]["orientation"] = {0, 0, 0};
  doc["payload"]["angular_velocity"] = {0.2, 0.0, 0.0};
  doc["simulation"] = {{"duration", 100.0}, {"timestep", 0.002}};
  const TeamRun r = run_json(doc);
  ASSERT_EQ(r.trajectory.summary.warnings.size(), 1u);
  EXPECT_NE(r.trajectory.summary.warnings[0].find("one line"), std::string::npos);
  EXPECT_FALSE(r.trajectory.summary.settled);
  EXPECT_FALSE(r.trajectory.summary.settling_time);
  EXPECT_NEAR(r.trajectory.payload_angular_velocity.back().x(), 0.2, 1e-6);  // still spinning

  EXPECT_EQ(team_warnings({Vec3(1, 0, 0)}).size(), 1u);
  EXPECT_EQ(team_warnings({Vec3(1, 0, 0), Vec3(2, 1, 1), Vec3(3, 2, 2)}).size(), 1u);
  EXPECT_TRUE(team_warnings({Vec3(1, 0, 0), Vec3(2, 1, 1), Vec3(3, 2, 2.5)}).empty());
}

TEST(Simulation, StillMovingPayloadIsNotSettled) {
  json doc = test::box_scenario();
  doc["simulation"] = {{"duration", 10.0}, {"timestep", 0.002}};
  const TeamRun r = run_json(doc);
  EXPECT_FALSE(r.trajectory.summary.settled);
  EXPECT_FALSE(r.trajectory.summary.settling_time);
}

}  // namespace
}  // namespace cot
