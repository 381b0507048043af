// Grip loads (docs/loads.md): the payload's own balance at every frame, a
// straight-line push in closed form, the steady state on every shipped
// scenario, the internal force of forces the body needs and of a squeeze,
// the grasp matrix by hand, and degenerate teams.

#include <gtest/gtest.h>

#include <Eigen/QR>
#include <algorithm>
#include <array>
#include <cmath>
#include <functional>

#include "app/analysis/grip_loads.h"
#include "app/analysis/regression.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/theory/steady_state.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

struct LoadsRun {
  Scenario scenario;
  MassProperties mass;
  Trajectory trajectory;
};

LoadsRun run(const json& doc, const ControllerFactory& factory = controllers::make_controller) {
  LoadsRun r{parse_scenario(doc, test::scenarios_dir() / "inline.json"), {}, {}};
  r.mass = compute_mass_properties(r.scenario);
  r.trajectory = simulate(r.scenario, r.mass, factory);
  return r;
}

LoadsRun run_shipped(const std::string& name) {
  return run(read_json_file((test::scenarios_dir() / (name + ".json")).string()));
}

const char* kShipped[] = {"paper-1-cylinder-4-symmetric", "paper-2-box-4-asymmetric",     "paper-3-box-6-asymmetric",
                          "paper-4-box-8-symmetric",      "paper-5-rock-10-uniform",      "astrobee-1-cylinder-4-spin",
                          "astrobee-2-box-4-limits",      "astrobee-2-box-4-noise-delay", "astrobee-3-box-6-fault"};

// A controller that pushes with one fixed world force whatever it senses;
// the factory hands them out by robot index (the step loop builds robots in
// order).
class ConstantForce : public controllers::Controller {
 public:
  explicit ConstantForce(const std::array<double, 3>& f, const std::array<double, 3>& torque = {0.0, 0.0, 0.0})
      : u_{{f[0], f[1], f[2]}, {torque[0], torque[1], torque[2]}} {}
  controllers::Command compute(const controllers::Sensing&) override { return u_; }

 private:
  controllers::Command u_;
};

ControllerFactory constant_forces(std::vector<std::array<double, 3>> forces,
                                  std::array<double, 3> torque = {0.0, 0.0, 0.0}) {
  auto next = std::make_shared<std::size_t>(0);
  return [forces, torque, next](const controllers::ControllerConfig&) {
    return std::make_unique<ConstantForce>(forces.at((*next)++), torque);
  };
}

// A sphere payload at rest with robots at `positions` (grips on the surface
// towards them) and no robot effects.
json sphere_team(const std::vector<Vec3>& positions, double radius = 0.5) {
  json doc = test::box_scenario();
  doc["payload"] = {{"shape", {{"type", "sphere"}, {"radius", radius}}},
                    {"mass", 20.0},
                    {"position", {1.0, 0.0, 0.0}},
                    {"orientation", {0.0, 0.0, 0.0}}};
  doc["robots"] = json::array();
  for (const auto& p : positions) {
    const Vec3 g = radius * p.normalized();
    doc["robots"].push_back({{"position", {p.x(), p.y(), p.z()}}, {"grip", {g.x(), g.y(), g.z()}}});
  }
  return doc;
}

// The payload's own Newton and Euler equations about O with the recorded
// grip loads, at every frame. The body's accelerations are worked out here
// again from the frames (the whole body's Newton–Euler equations), and the
// payload's mass properties are its own, not the body's, so the check holds
// only if F_i, M_i and the grip points are right.
//
// With obstacles the frame's recorded contacts (force · normal at point)
// join the body's equations, and those on a payload part the payload's own;
// a contact on a robot's cube reaches the payload only through that robot's
// F_i and M_i. The recorded contact holds only the normal force, so a run
// with contacts must be frictionless. frames.contacts are exactly those of
// the frame's own step, which its loads include; frames.contacts_between,
// which the loads do not include, are left out.
//
// Bound: every term is a sum of a few products of recorded doubles, each
// with a relative error of a few ε = 2.2e-16; 1e-12 of the largest term
// (force scale Σ|f_i| + Σ|c_k| + m·|a|, moment scale that times the body's
// extent plus |I|·(|α| + |ω|²) and Σ|τ_i|) leaves a factor of ~1000 for the
// sums over robots and contacts.
void expect_payload_balance(const LoadsRun& r) {
  const Trajectory& tr = r.trajectory;
  const double m = r.mass.system.mass, m_o = r.mass.payload.mass;
  const Vec3 O_P = r.mass.payload.com, C_P = r.mass.system.com;
  ASSERT_EQ(tr.grip_forces.size(), tr.frame_count());
  ASSERT_TRUE(tr.summary.loads);
  const bool contacts = !tr.contacts.empty();
  if (contacts) {
    ASSERT_EQ(tr.contacts.size(), tr.frame_count());
    ASSERT_TRUE(r.scenario.contact && r.scenario.contact->friction == 0.0)
        << "the recorded contacts hold only their normal force";
  }
  const bool torques = !tr.robot_torques.empty();
  const std::vector<Vec3>& grips_P = tr.summary.loads->grip_points;
  double extent = 0.0;
  for (const auto& p : tr.geometry.robot_positions) extent = std::max(extent, (p - C_P).norm() + 1.0);
  double worst_force = 0.0, worst_moment = 0.0;
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    const Mat3 R = tr.payload_orientation[k].toRotationMatrix();
    const Vec3 x_O = tr.payload_position[k], x_C = x_O + R * (C_P - O_P);
    const Vec3 w = R * tr.payload_angular_velocity[k];
    const Mat3 I_C = R * r.mass.system.inertia * R.transpose();
    const Mat3 I_O = R * r.mass.payload.inertia * R.transpose();
    Vec3 force = Vec3::Zero(), torque = Vec3::Zero(), sum_F = Vec3::Zero(), sum_M = Vec3::Zero();
    double scale = 0.0, torque_scale = 0.0;
    for (std::size_t i = 0; i < tr.robot_count(); ++i) {
      const Vec3& f = tr.robot_forces[k][i];
      force += f;
      torque += (tr.robot_positions[k][i] - x_C).cross(f);
      scale += f.norm();
      if (torques) {
        torque += tr.robot_torques[k][i];
        torque_scale += tr.robot_torques[k][i].norm();
      }
    }
    if (contacts)
      for (const ContactRecord& c : tr.contacts[k]) {
        const Vec3 f = c.force * c.normal;
        force += f;
        torque += (c.point - x_C).cross(f);
        scale += f.norm();
        if (c.part == kPayloadPart) {
          sum_F += f;
          sum_M += (c.point - x_O).cross(f);
        }
      }
    const Vec3 a_C = force / m;
    const Vec3 alpha = I_C.ldlt().solve(torque - w.cross(I_C * w));
    const Vec3 a_O = a_C + alpha.cross(x_O - x_C) + w.cross(w.cross(x_O - x_C));
    for (std::size_t i = 0; i < tr.robot_count(); ++i) {
      const Vec3 g = x_O + R * (grips_P[i] - O_P);
      sum_F += tr.grip_forces[k][i];
      sum_M += (g - x_O).cross(tr.grip_forces[k][i]) + tr.grip_moments[k][i];
    }
    const double force_scale = scale + m * (a_C.norm() + alpha.norm() * extent + w.squaredNorm() * extent);
    const double moment_scale = force_scale * extent + I_C.norm() * (alpha.norm() + w.squaredNorm()) + torque_scale;
    const double force_error = (sum_F - m_o * a_O).norm() / force_scale;
    const double moment_error = (sum_M - (I_O * alpha + w.cross(I_O * w))).norm() / moment_scale;
    worst_force = std::max(worst_force, force_error);
    worst_moment = std::max(worst_moment, moment_error);
  }
  // The last check's worst errors go to the test's XML record (--gtest_output=xml)
  // rather than to the log of every pass.
  ::testing::Test::RecordProperty("worst_relative_force_error", ::testing::PrintToString(worst_force));
  ::testing::Test::RecordProperty("worst_relative_moment_error", ::testing::PrintToString(worst_moment));
  EXPECT_LE(worst_force, 1e-12);
  EXPECT_LE(worst_moment, 1e-12);
}

TEST(GripLoads, ThePayloadBalancesAtEveryFrame) {
  // The paper's asymmetric box, the mesh rock, robots with their own inertia
  // on a spinning payload, and a team with an `off` fault.
  for (const char* name : {"paper-2-box-4-asymmetric", "paper-5-rock-10-uniform", "astrobee-1-cylinder-4-spin",
                           "astrobee-3-box-6-fault"}) {
    SCOPED_TRACE(name);
    expect_payload_balance(run_shipped(name));
  }
}

TEST(GripLoads, RobotsWithoutAGripHoldTheNearestSurfacePoint) {
  // The test box (1.2 × 0.8 × 0.4 m) with robots at (0.84, 0.2, 0),
  // (−0.84, 0, 0) and (0.3, 0.64, 0.1), none with a grip: the nearest points
  // are on the ±x faces and the +y face.
  json doc = test::box_scenario();
  doc["robots"][1]["grip"] = {-0.6, 0.1, 0.0};
  const LoadsRun r = run(doc);
  const LoadsSummary& loads = *r.trajectory.summary.loads;
  EXPECT_EQ(loads.grip_point_sources,
            (std::vector<std::string>{"nearest surface point", "scenario", "nearest surface point"}));
  EXPECT_TRUE(test::near(loads.grip_points[0], Vec3(0.6, 0.2, 0.0), 1e-15));
  EXPECT_TRUE(test::near(loads.grip_points[1], Vec3(-0.6, 0.1, 0.0), 0.0));
  EXPECT_TRUE(test::near(loads.grip_points[2], Vec3(0.3, 0.4, 0.1), 1e-15));
  expect_payload_balance(r);
}

// Two robots on the test box push it (+x) into two frictionless spheres:
// one touches robot 0's cube off its face centre, the other the payload's
// +x face off its centre. The payload balances at every frame with the
// recorded contacts: those on the payload in its own equations, the cube's
// only through F_0 and M_0, which must carry the contact's moment about the
// robot's centre, (p − x_0) × c (up to 4.8 N·m here: without it the moment
// balance missed by 2.8e-2 of its scale, against 2e-17 with it).
// A frame at every step, so that every step of the contact is checked.
// Thrust-only robots (no torque of their
// own) and, again, torque-capable ones applying a small constant torque:
// their recorded torques must stay the actuator's alone (the check adds
// them to the body's equations). Tolerance: expect_payload_balance's 1e-12
// of the scale.
TEST(GripLoads, ThePayloadBalancesWithContactsOnItsPartsAndTheRobotsCubes) {
  for (const bool wrench : {false, true}) {
    SCOPED_TRACE(wrench ? "wrench" : "force");
    json doc = test::box_scenario();
    doc["payload"]["position"] = {0.0, 0.0, 0.0};
    doc["payload"]["orientation"] = {0.0, 0.0, 0.0};
    // Robot 0's cube spans x 0.68..1.0, y and z −0.16..0.16; the payload's
    // +x face is at x = 0.6. Each sphere starts 0.1 mm away.
    doc["robots"] = json::array({{{"position", {0.84, 0.0, 0.0}}}, {{"position", {-0.84, 0.0, 0.0}}}});
    doc["obstacles"] = json::array(
        {{{"name", "cube-post"}, {"shape", {{"type", "sphere"}, {"radius", 0.2}}}, {"position", {1.2001, 0.1, 0.1}}},
         {{"name", "payload-post"},
          {"shape", {{"type", "sphere"}, {"radius", 0.1}}},
          {"position", {0.7001, -0.3, 0.0}}}});
    doc["contact"] = {{"restitution", 0.0}, {"friction", 0.0}};
    doc["simulation"] = {{"duration", 2.0}, {"timestep", 0.004}, {"output_rate", 250}};
    if (wrench) doc["robot"]["actuation"] = "wrench";
    const LoadsRun r =
        run(doc, constant_forces({{2.0, 0.0, 0.0}, {2.0, 0.0, 0.0}}, wrench ? std::array<double, 3>{0.0, 0.02, 0.05}
                                                                            : std::array<double, 3>{0.0, 0.0, 0.0}));
    const Trajectory& tr = r.trajectory;
    ASSERT_EQ(tr.frame_count(), 501u) << "a frame at every step";
    std::size_t cube_frames = 0, payload_frames = 0;
    double cube_moment = 0.0;
    for (std::size_t k = 0; k < tr.frame_count(); ++k) {
      bool cube = false, payload = false;
      for (const ContactRecord& c : tr.contacts[k]) {
        cube = cube || c.part == 0;
        payload = payload || c.part == kPayloadPart;
        if (c.part == 0)
          cube_moment = std::max(cube_moment, (c.point - tr.robot_positions[k][0]).cross(c.force * c.normal).norm());
      }
      cube_frames += cube ? 1 : 0;
      payload_frames += payload ? 1 : 0;
    }
    EXPECT_GT(cube_frames, 400u);
    EXPECT_GT(payload_frames, 300u);
    EXPECT_GT(cube_moment, 0.1) << "the cube's contact should have a moment about the robot's centre";
    if (wrench) {
      ASSERT_EQ(tr.robot_torques.size(), tr.frame_count());
      EXPECT_GT(tr.robot_torques[tr.frame_count() / 2][0].norm(), 0.0);
    }
    expect_payload_balance(r);
  }
}

// The shipped wall hit, frictionless, at its 30 frames per second (500
// steps per second): the impact lies between frames, in contacts_between,
// and every frame's loads balance with its own contacts alone (1e-12 of the
// largest term, as above).
TEST(GripLoads, ThePayloadBalancesWhereAnImpactFallsBetweenFrames) {
  json doc = read_json_file((test::scenarios_dir() / "obstacle-wall-contact.json").string());
  doc["contact"]["friction"] = 0.0;
  doc["simulation"]["duration"] = 6.0;
  doc.erase("expect");
  const LoadsRun r = run(doc);
  const Trajectory& tr = r.trajectory;
  ASSERT_EQ(tr.contacts_between.size(), tr.frame_count());
  const auto between = std::count_if(tr.contacts_between.begin(), tr.contacts_between.end(),
                                     [](const std::vector<ContactRecord>& c) { return !c.empty(); });
  EXPECT_GT(between, 0) << "the impact should fall between frames";
  expect_payload_balance(r);
}

TEST(GripLoads, ASymmetricTeamPushedInALineFromRestInClosedForm) {
  // Four robots at ±x and ±y of a sphere, the target on the x axis: the
  // team is symmetric about O = C, so Σ (x_i − C) × u_i = 0 and the payload
  // only translates (ω = α = 0). With M = m_o + N·m_r and the PD law,
  //   a = Σ u_j / M,  F_i = u_i − m_r·a,  M_i = (x_i − g_i) × F_i,
  // and at t = 0 (at rest, e_0 = x_O − x_d): u_i = −kp·(x_i − x_d),
  // Σ u_j = −N·kp·e_0, so F_i(0) = −kp·(x_i − x_d) + (m_r·N·kp/M)·e_0.
  const std::vector<Vec3> p = {{0.8, 0, 0}, {-0.8, 0, 0}, {0, 0.8, 0}, {0, -0.8, 0}};
  json doc = sphere_team(p);
  doc["target"] = {-1.0, 0.0, 0.0};
  doc["simulation"]["duration"] = 2.0;
  const LoadsRun r = run(doc);
  const Trajectory& tr = r.trajectory;
  const double kp = 0.5, kd = 5.0, m_r = 9.58, M = r.mass.system.mass;
  const double N = 4.0;
  const Vec3 x_d(-1, 0, 0), e0 = Vec3(1, 0, 0) - x_d;
  // Round-off of a few products of numbers of order 1 N.
  constexpr double kTolerance = 1e-12;
  for (std::size_t i = 0; i < 4; ++i) {
    const Vec3 x = Vec3(1, 0, 0) + p[i];
    const Vec3 expected = -kp * (x - x_d) + (m_r * N * kp / M) * e0;
    EXPECT_TRUE(test::near(tr.grip_forces[0][i], expected, kTolerance));
  }
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    SCOPED_TRACE("frame " + std::to_string(k));
    // Still a pure translation: nothing turns the payload.
    ASSERT_LE(tr.payload_angular_velocity[k].norm(), 1e-12);
    Vec3 sum_u = Vec3::Zero();
    std::vector<Vec3> u(4);
    for (std::size_t i = 0; i < 4; ++i) {
      u[i] = -kp * (tr.robot_positions[k][i] - x_d) - kd * tr.payload_velocity[k];
      sum_u += u[i];
    }
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec3 F = u[i] - m_r * sum_u / M;
      const Vec3 g = tr.payload_position[k] + 0.5 * p[i].normalized();
      EXPECT_TRUE(test::near(tr.grip_forces[k][i], F, kTolerance));
      EXPECT_TRUE(test::near(tr.grip_moments[k][i], (tr.robot_positions[k][i] - g).cross(F), kTolerance));
    }
  }
}

// F_i* = −kp·R_final·(p_i − p̄_A) recomputed here from the geometry and the
// last frame's robot states; the tolerance is the run's own (docs/loads.md)
// and must be small against the forces, so the check could fail.
TEST(GripLoads, SteadyStateGripForcesOnEveryShippedScenario) {
  for (const char* name : kShipped) {
    SCOPED_TRACE(name);
    const LoadsRun r = run_shipped(name);
    const Trajectory& tr = r.trajectory;
    const LoadsSummary& loads = *tr.summary.loads;
    const std::size_t last = tr.frame_count() - 1;
    const bool predicted = loads.steady_state.rfind("none", 0) != 0;
    ASSERT_EQ(predicted, loads.robots[0].predicted_grip_force.has_value()) << loads.steady_state;
    if (!predicted) continue;
    const double kp = r.scenario.controller.gain("kp");
    const auto active = [&](std::size_t i) { return tr.robot_states.empty() || tr.robot_states[last][i] == 0; };
    Vec3 centroid = Vec3::Zero();
    double count = 0.0;
    for (std::size_t i = 0; i < tr.robot_count(); ++i)
      if (active(i)) centroid += tr.geometry.robot_positions[i], count += 1.0;
    centroid /= count;
    const Mat3 R = tr.payload_orientation[last].toRotationMatrix();
    for (std::size_t i = 0; i < tr.robot_count(); ++i) {
      SCOPED_TRACE("robot " + std::to_string(i));
      const RobotLoads& robot = loads.robots[i];
      const Vec3 expected = active(i) ? Vec3(-kp * (R * (tr.geometry.robot_positions[i] - centroid))) : Vec3::Zero();
      EXPECT_TRUE(test::near(*robot.predicted_grip_force, expected, 1e-12));
      EXPECT_LE((tr.grip_forces[last][i] - expected).norm(), *robot.steady_state_tolerance);
      const bool noisy = r.scenario.sensing && r.scenario.sensing->position_noise > 0.0;
      // About 1e-3 N against forces of 0.3 to 0.6 N; with noise, 6 sigma of it (docs/loads.md).
      EXPECT_LE(*robot.steady_state_tolerance, noisy ? 0.25 : 0.01);
    }
    const auto checks = check_run(tr, r.scenario.expect);
    const auto steady =
        std::find_if(checks.begin(), checks.end(), [](const Check& c) { return c.name == "steady_state_grip_forces"; });
    ASSERT_NE(steady, checks.end());
    EXPECT_TRUE(steady->passed) << steady->detail;
  }
}

// The steady-state tolerance is its documented formula (docs/loads.md,
// "Steady state"): tol_i = kp·(c + v_i·lag) + kd·v_i + |F_i − f_i| + 3e-6 N
// without noise, v_i = s + w·|p_i − O|. The same run's last frame judged
// with a lag of 0 and of 0.5 s: the tolerance grows by exactly kp·v_i·0.5.
// Tolerance 1e-15 N: rounding of sums of terms of 1e-3 N and less.
TEST(GripLoads, SteadyStateToleranceIsItsFormulaAndGrowsWithTheLag) {
  const LoadsRun r = run(test::box_scenario());
  const Trajectory& tr = r.trajectory;
  SteadyStateInputs in;
  in.kp = 0.5;
  in.kd = 5.0;
  in.active = {0, 1, 2};
  const auto tolerances = [&](double lag) {
    in.lag = lag;
    LoadsSummary loads = *tr.summary.loads;
    predict_steady_state(tr, in, &loads);
    std::vector<double> out;
    for (const auto& robot : loads.robots) out.push_back(*robot.steady_state_tolerance);
    return out;
  };
  const std::vector<double> now = tolerances(0.0), later = tolerances(0.5);
  const SettleRule& rule = in.rule;
  const std::size_t last = tr.frame_count() - 1;
  for (std::size_t i = 0; i < tr.robot_count(); ++i) {
    const double v =
        rule.speed + rule.angular_speed * (tr.geometry.robot_positions[i] - tr.geometry.payload_com).norm();
    const double inertial = (tr.grip_forces[last][i] - tr.robot_forces[last][i]).norm();
    EXPECT_NEAR(now[i], in.kp * rule.centroid_error + in.kd * v + inertial + 3e-6, 1e-15) << "robot " << i;
    EXPECT_NEAR(later[i] - now[i], in.kp * v * 0.5, 1e-15) << "robot " << i;
  }
}

TEST(GripLoads, NoSteadyStateWhereNoneIsPredicted) {
  const auto steady_state = [](const std::function<void(json&)>& change) {
    json doc = test::box_scenario();
    change(doc);
    const LoadsRun r = run(doc);
    const LoadsSummary& loads = *r.trajectory.summary.loads;
    for (const auto& robot : loads.robots) {
      EXPECT_FALSE(robot.predicted_grip_force);
      EXPECT_FALSE(robot.steady_state_tolerance);
    }
    const auto checks = check_run(r.trajectory, std::nullopt);
    EXPECT_TRUE(std::none_of(checks.begin(), checks.end(),
                             [](const Check& c) { return c.name == "steady_state_grip_forces"; }));
    return loads.steady_state;
  };
  EXPECT_EQ(steady_state([](json& d) {
              d["faults"] = {{{"robot", 1}, {"time", 0.2}, {"mode", "stuck"}}};
            }).rfind("none: robot 1 is stuck", 0),
            0u);
  EXPECT_EQ(steady_state([](json& d) {
              d["faults"] = json::array();
              for (int i = 0; i < 3; ++i) d["faults"].push_back({{"robot", i}, {"time", 0.2}, {"mode", "off"}});
            }).rfind("none: every robot is off", 0),
            0u);
  // The box team needs about 0.3 N per robot at rest; 0.01 N cannot hold it.
  EXPECT_EQ(steady_state([](json& d) {
              d["robot"]["thrust_limit"] = {0.01, 0.01, 0.01};
            }).rfind("none: the thrust limit of robot 0, 1, 2 binds", 0),
            0u);
}

TEST(GripLoads, NoInternalForceWhenTheBodyNeedsEveryForce) {
  // Two robots on the x axis through O, both pushing +x with the same force:
  // their grip forces are equal and along the line, which is the least
  // squares way to make the payload's wrench (a pure force through O), so
  // F_int = 0. ‖F_int‖ is a difference of forces of ~1 N: round-off 1e-12.
  const LoadsRun r = run(sphere_team({{0.8, 0, 0}, {-0.8, 0, 0}}), constant_forces({{1, 0, 0}, {1, 0, 0}}));
  for (std::size_t k = 0; k < r.trajectory.frame_count(); ++k) {
    EXPECT_LE(r.trajectory.internal_force[k], 1e-12) << "frame " << k;
    EXPECT_TRUE(test::near(r.trajectory.grip_forces[k][0], r.trajectory.grip_forces[k][1], 1e-12));
  }
  EXPECT_GT(r.trajectory.grip_forces.back()[0].x(), 0.5);  // they do push
}

TEST(GripLoads, TwoRobotsPullingApartSqueezeWithAllTheirForce) {
  // ±s along the line through both robots: no net force, no torque, no
  // acceleration, so F_i = f_i and all of F is internal: ‖F_int‖ = √2·s.
  const double s = 0.7;
  const LoadsRun r = run(sphere_team({{0.8, 0, 0}, {-0.8, 0, 0}}), constant_forces({{s, 0, 0}, {-s, 0, 0}}));
  const LoadsSummary& loads = *r.trajectory.summary.loads;
  for (std::size_t k = 0; k < r.trajectory.frame_count(); ++k)
    EXPECT_NEAR(r.trajectory.internal_force[k], std::sqrt(2.0) * s, 1e-12) << "frame " << k;
  EXPECT_NEAR(loads.peak_internal_force, std::sqrt(2.0) * s, 1e-12);
  EXPECT_NEAR(loads.robots[0].internal_share, 0.5, 1e-12);
  EXPECT_NEAR(loads.robots[1].internal_share, 0.5, 1e-12);
  EXPECT_EQ(loads.grasp_rank, 5);  // two grip points are on one line
}

TEST(GripLoads, GraspOfThreeRobotsAgainstItsMatrixByHand) {
  // Grip points on the three axes, O at (0, 0, 1): r_1 = (1, 0, −1),
  // r_2 = (0, 2, −1), r_3 = (0, 0, 2). Column block i of G is [I; [r_i]×];
  // Grasp never forms G, so it is checked against this one.
  const Grasp grasp({{1, 0, 0}, {0, 2, 0}, {0, 0, 3}}, {0, 0, 1});
  Eigen::MatrixXd expected(6, 9);
  // clang-format off
  expected << 1, 0, 0,   1, 0, 0,   1, 0, 0,
              0, 1, 0,   0, 1, 0,   0, 1, 0,
              0, 0, 1,   0, 0, 1,   0, 0, 1,
              0, 1, 0,   0, 1, 2,   0, -2, 0,
              -1, 0, -1, -1, 0, 0,  2, 0, 0,
              0, 1, 0,   -2, 0, 0,  0, 0, 0;
  // clang-format on
  EXPECT_EQ(grasp.rank(), 6);
  EXPECT_EQ(grasp.case_text(), "full rank");
  // The internal part against the pseudo-inverse by another method (complete
  // orthogonal decomposition): G·F_int = 0 and F − F_int = G⁺·G·F, to
  // round-off of numbers of order 1 (1e-12).
  Eigen::VectorXd F(9);
  F << 0.3, -1.2, 0.5, 2.0, 0.1, -0.7, -0.4, 0.9, 1.1;
  const Eigen::VectorXd internal = grasp.internal(F);
  const Eigen::MatrixXd G_pinv = expected.completeOrthogonalDecomposition().pseudoInverse();
  EXPECT_LE((expected * internal).norm(), 1e-12);
  EXPECT_LE((F - internal - G_pinv * expected * F).norm(), 1e-12);
  // The null space has 9 − 6 = 3 dimensions: the projector's trace.
  double trace = 0.0;
  for (int c = 0; c < 9; ++c) trace += grasp.internal(Eigen::VectorXd::Unit(9, c))(c);
  EXPECT_NEAR(trace, 3.0, 1e-12);
}

TEST(GripLoads, DegenerateGraspsAreNamedAndFinite) {
  const Grasp line({{1, 0, 0}, {-1, 0, 0}, {3, 0, 0}}, Vec3::Zero());
  EXPECT_EQ(line.rank(), 5);
  EXPECT_EQ(line.case_text().rfind("degenerate: grip points on one line", 0), 0u) << line.case_text();
  const Grasp one({{0.5, 0, 0}}, Vec3::Zero());
  EXPECT_EQ(one.rank(), 3);
  EXPECT_EQ(one.case_text().rfind("degenerate: one grip point", 0), 0u) << one.case_text();
  // One robot: every grip force moves the payload.
  EXPECT_LE(one.internal(Eigen::Vector3d(1, 2, 3)).norm(), 1e-12);
  const Grasp same({{0.5, 0, 0}, {0.5, 0, 0}}, Vec3::Zero());
  EXPECT_EQ(same.rank(), 3);

  // A run of a collinear team: the file says which case, and every load is finite.
  const LoadsRun r = run(sphere_team({{0.8, 0, 0}, {-0.8, 0, 0}, {0.9, 0, 0}}));
  const LoadsSummary& loads = *r.trajectory.summary.loads;
  EXPECT_EQ(loads.grasp_rank, 5);
  EXPECT_EQ(loads.grasp_case.rfind("degenerate: grip points on one line", 0), 0u);
  for (std::size_t k = 0; k < r.trajectory.frame_count(); ++k) {
    ASSERT_TRUE(std::isfinite(r.trajectory.internal_force[k]));
    for (std::size_t i = 0; i < 3; ++i) {
      ASSERT_TRUE(r.trajectory.grip_forces[k][i].allFinite());
      ASSERT_TRUE(r.trajectory.grip_moments[k][i].allFinite());
    }
  }
}

TEST(GripLoads, PeaksAreThoseOfTheRecordedFrames) {
  const LoadsRun r = run(test::box_scenario());
  const Trajectory& tr = r.trajectory;
  const LoadsSummary& loads = *tr.summary.loads;
  for (std::size_t i = 0; i < tr.robot_count(); ++i) {
    double peak = 0.0, peak_time = 0.0;
    for (std::size_t k = 0; k < tr.frame_count(); ++k)
      if (tr.grip_forces[k][i].norm() > peak) peak = tr.grip_forces[k][i].norm(), peak_time = tr.t[k];
    EXPECT_EQ(loads.robots[i].peak_grip_force, peak);
    EXPECT_EQ(loads.robots[i].peak_grip_force_time, peak_time);
    EXPECT_EQ(loads.robots[i].final_grip_force, tr.grip_forces.back()[i]);
  }
  EXPECT_EQ(loads.peak_internal_force, *std::max_element(tr.internal_force.begin(), tr.internal_force.end()));
  EXPECT_EQ(loads.final_internal_force, tr.internal_force.back());
  double shares = 0.0;
  for (const auto& robot : loads.robots) shares += robot.internal_share;
  EXPECT_NEAR(shares, 1.0, 1e-12);
}

TEST(GripLoads, ExpectedBoundsAreChecked) {
  json doc = test::box_scenario();
  const LoadsRun free_run = run(doc);
  const double peak_force = free_run.trajectory.summary.loads->robots[0].peak_grip_force;
  doc["expect"] = {
      {"final_error_norm", 0.0}, {"tolerance", 10.0}, {"max_grip_force", 1e-3}, {"max_internal_force", 1e3}};
  const LoadsRun r = run(doc);
  const auto checks = check_run(r.trajectory, r.scenario.expect);
  const auto find = [&](const std::string& name) {
    return *std::find_if(checks.begin(), checks.end(), [&](const Check& c) { return c.name == name; });
  };
  EXPECT_FALSE(find("expect.max_grip_force").passed);  // every robot pushes more than 1 mN
  EXPECT_GE(find("expect.max_grip_force").value.get<double>(), peak_force);
  EXPECT_TRUE(find("expect.max_internal_force").passed);
}

}  // namespace
}  // namespace cot
