// The controller boundary: a controller sees only its own robot's sensing.

#include <gtest/gtest.h>

#include <cstddef>
#include <type_traits>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "controllers/pd_controller.h"
#include "controllers/registry.h"
#include "recording_controller.h"
#include "test_support.h"

namespace cot {
namespace {

using controllers::Controller;
using controllers::ControllerConfig;
using controllers::PdGains;
using controllers::Sensing;

// Sensing is the plug-in interface's C struct, field for field as
// docs/controllers.md gives it: the robot's own state, its attitude at t = 0,
// the shared reference, its own grip sensor and the obstacle points it
// senses. No room for a pointer to the payload, to another robot or for the
// team size: a field added here must be added to this list on purpose.
static_assert(std::is_trivially_copyable_v<Sensing>);
static_assert(offsetof(cot_sensing, position) == 1 * sizeof(double));
static_assert(offsetof(cot_sensing, orientation) == 7 * sizeof(double));
static_assert(offsetof(cot_sensing, angular_velocity) == 11 * sizeof(double));
static_assert(offsetof(cot_sensing, initial_orientation) == 14 * sizeof(double));
static_assert(offsetof(cot_sensing, target_position) == 18 * sizeof(double));
static_assert(offsetof(cot_sensing, target_rotation) == 24 * sizeof(double));
static_assert(offsetof(cot_sensing, target_angular_velocity) == 28 * sizeof(double));
static_assert(offsetof(cot_sensing, has_grip) == 31 * sizeof(double));
static_assert(offsetof(cot_sensing, grip_force) == 32 * sizeof(double));
static_assert(offsetof(cot_sensing, obstacle_count) == 38 * sizeof(double));
static_assert(offsetof(cot_sensing, obstacle_points) == 39 * sizeof(double));
static_assert(sizeof(cot_sensing) == (39 + 24) * sizeof(double));
static_assert(sizeof(cot_command) == 6 * sizeof(double));
// A controller is made from its configuration alone.
static_assert(
    std::is_same_v<decltype(&controllers::make_controller), std::unique_ptr<Controller> (*)(const ControllerConfig&)>);

const ControllerConfig kPd{"pd", {{"kp", 0.5}, {"kd", 5.0}}};

TEST(PdController, AppliesEquationFour) {
  const auto pd = controllers::make_controller(kPd);
  Sensing s{};
  const double x[3] = {1.0, -2.0, 0.5}, v[3] = {0.1, 0.0, -0.2}, x_d[3] = {0.5, 0.5, 0.5};
  for (int k = 0; k < 3; ++k) {
    s.position[k] = x[k];
    s.velocity[k] = v[k];
    s.target_position[k] = x_d[k];
    s.target_velocity[k] = 7.0;  // pd ignores the reference's velocity: it lags a moving target
  }
  const auto u = pd->compute(s);
  EXPECT_DOUBLE_EQ(u.force[0], -5.0 * 0.1 - 0.5 * 0.5);
  EXPECT_DOUBLE_EQ(u.force[1], -0.5 * -2.5);
  EXPECT_DOUBLE_EQ(u.force[2], -5.0 * -0.2);
  for (double torque : u.torque) EXPECT_EQ(torque, 0.0);
}

TEST(PdController, RejectsGainsOutOfRange) {
  EXPECT_THROW(controllers::PdController(PdGains{0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(controllers::PdController(PdGains{1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(controllers::PdController(PdGains{std::nan(""), 1.0}), std::invalid_argument);
  EXPECT_EQ(controllers::describe(kPd), "pd (kp=0.5, kd=5)");
}

TEST(ControllerRegistry, FindsTypesByNameAndRefusesUnknownOnes) {
  const controllers::ControllerType* pd = controllers::find_controller_type("pd");
  ASSERT_NE(pd, nullptr);
  EXPECT_EQ(pd->gains, (std::vector<std::string_view>{"kp", "kd"}));
  EXPECT_FALSE(pd->needs_wrench);
  EXPECT_EQ(controllers::find_controller_type("PD"), nullptr);
  EXPECT_EQ(controllers::find_controller_type(""), nullptr);
  EXPECT_THROW(controllers::make_controller({"pid", {}}), std::invalid_argument);
  EXPECT_THROW(kPd.gain("ki"), std::out_of_range);
  EXPECT_EQ(kPd.gain("kd"), 5.0);
}

TEST(ControllerBoundary, EachRobotsControllerSeesOnlyThatRobot) {
  nlohmann::json doc = test::box_scenario();
  doc["payload"]["angular_velocity"] = {0.2, 0.1, -0.3};
  doc["simulation"] = {{"duration", 0.5}, {"timestep", 0.01}, {"output_rate", 100.0}};
  const Scenario scenario = parse_scenario(doc, "inline.json");
  std::vector<std::unique_ptr<test::Recorder>> recorders;
  const Trajectory tr = simulate(scenario, compute_mass_properties(scenario), test::recording_factory(&recorders));

  ASSERT_EQ(recorders.size(), scenario.robots.size());  // one controller per robot
  ASSERT_EQ(tr.frame_count(), 51u);                     // a frame every step
  for (std::size_t i = 0; i < recorders.size(); ++i) {
    const auto& seen = recorders[i]->seen;
    ASSERT_EQ(seen.size(), tr.frame_count());
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const Vec3 x(seen[k].position[0], seen[k].position[1], seen[k].position[2]);
      EXPECT_TRUE(test::near(x, tr.robot_positions[k][i], 1e-12)) << "robot " << i << " frame " << k;
      EXPECT_DOUBLE_EQ(seen[k].time, tr.t[k]);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(seen[k].target_position[c], 0.0);
        EXPECT_EQ(seen[k].target_velocity[c], 0.0);
        EXPECT_EQ(seen[k].target_angular_velocity[c], 0.0);
      }
      // Its own attitude and angular velocity are the payload's (it is welded
      // to it and not turned), its attitude at t = 0 that of frame 0.
      // 1e-12: the rounding of a matrix-to-quaternion conversion.
      const auto matrix = [](const double q[4]) {
        return Eigen::Quaterniond(q[0], q[1], q[2], q[3]).toRotationMatrix();
      };
      const Eigen::Quaterniond q = tr.payload_orientation[k];
      EXPECT_LT((matrix(seen[k].orientation) - q.toRotationMatrix()).norm(), 1e-12) << "robot " << i << " frame " << k;
      EXPECT_LT((matrix(seen[k].initial_orientation) - tr.payload_orientation[0].toRotationMatrix()).norm(), 1e-12);
      const Vec3 w_W = q * tr.payload_angular_velocity[k];
      const Vec3 w(seen[k].angular_velocity[0], seen[k].angular_velocity[1], seen[k].angular_velocity[2]);
      EXPECT_TRUE(test::near(w, w_W, 1e-9)) << "robot " << i << " frame " << k;
      EXPECT_EQ(seen[k].has_grip, 0);
      EXPECT_EQ(seen[k].obstacle_count, 0);
    }
    // Its own velocity: finite differences of its own positions.
    const Vec3 v(seen[10].velocity[0], seen[10].velocity[1], seen[10].velocity[2]);
    const Vec3 fd = (tr.robot_positions[11][i] - tr.robot_positions[9][i]) / (tr.t[11] - tr.t[9]);
    EXPECT_TRUE(test::near(v, fd, 2e-3));  // O(dt²·|a|) for a 0.01 s central difference
  }
}

}  // namespace
}  // namespace cot
