// The controller boundary: a controller sees only its own robot's sensing.

#include <gtest/gtest.h>

#include <type_traits>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "controllers/pd_controller.h"
#include "test_support.h"

namespace cot {
namespace {

using controllers::Controller;
using controllers::ControllerConfig;
using controllers::PdGains;
using controllers::RobotSensing;

// RobotSensing is time, x_i, ẋ_i and x_d, and nothing else: no room for a
// pointer to the payload, to another robot or for the team size.
static_assert(sizeof(RobotSensing) == 10 * sizeof(double));
static_assert(std::is_trivially_copyable_v<RobotSensing>);
// A controller is made from its configuration alone.
static_assert(
    std::is_same_v<decltype(&controllers::make_controller), std::unique_ptr<Controller> (*)(const ControllerConfig&)>);

TEST(PdController, AppliesEquationFour) {
  controllers::PdController pd(PdGains{0.5, 5.0});
  RobotSensing s;
  s.position = {1.0, -2.0, 0.5};
  s.velocity = {0.1, 0.0, -0.2};
  s.target = {0.5, 0.5, 0.5};
  const auto u = pd.compute(s);
  EXPECT_DOUBLE_EQ(u[0], -5.0 * 0.1 - 0.5 * 0.5);
  EXPECT_DOUBLE_EQ(u[1], -0.5 * -2.5);
  EXPECT_DOUBLE_EQ(u[2], -5.0 * -0.2);
}

TEST(PdController, RejectsGainsOutOfRange) {
  EXPECT_THROW(controllers::PdController(PdGains{0.0, 1.0}), std::invalid_argument);
  EXPECT_THROW(controllers::PdController(PdGains{1.0, -1.0}), std::invalid_argument);
  EXPECT_THROW(controllers::PdController(PdGains{std::nan(""), 1.0}), std::invalid_argument);
  EXPECT_EQ(controllers::describe(PdGains{0.5, 5.0}), "pd (kp=0.5, kd=5)");
}

// A test double that keeps what it was shown.
struct Recorder {
  std::vector<RobotSensing> seen;
};

class RecordingController final : public Controller {
 public:
  RecordingController(Recorder* recorder, PdGains gains) : recorder_(recorder), pd_(gains) {}
  controllers::Force compute(const RobotSensing& s) override {
    recorder_->seen.push_back(s);
    return pd_.compute(s);
  }

 private:
  Recorder* recorder_;
  controllers::PdController pd_;
};

TEST(ControllerBoundary, EachRobotsControllerSeesOnlyThatRobot) {
  nlohmann::json doc = test::box_scenario();
  doc["payload"]["angular_velocity"] = {0.2, 0.1, -0.3};
  doc["simulation"] = {{"duration", 0.5}, {"timestep", 0.01}, {"output_rate", 100.0}};
  const Scenario scenario = parse_scenario(doc, "inline.json");
  std::vector<std::unique_ptr<Recorder>> recorders;
  const ControllerFactory factory = [&](const ControllerConfig& config) -> std::unique_ptr<Controller> {
    recorders.push_back(std::make_unique<Recorder>());
    return std::make_unique<RecordingController>(recorders.back().get(), std::get<PdGains>(config));
  };
  const Trajectory tr = simulate(scenario, compute_mass_properties(scenario), factory);

  ASSERT_EQ(recorders.size(), scenario.robots.size());  // one controller per robot
  ASSERT_EQ(tr.frame_count(), 51u);                     // a frame every step
  for (std::size_t i = 0; i < recorders.size(); ++i) {
    const auto& seen = recorders[i]->seen;
    ASSERT_EQ(seen.size(), tr.frame_count());
    for (std::size_t k = 0; k < seen.size(); ++k) {
      const Vec3 x(seen[k].position[0], seen[k].position[1], seen[k].position[2]);
      EXPECT_TRUE(test::near(x, tr.robot_positions[k][i], 1e-12)) << "robot " << i << " frame " << k;
      EXPECT_DOUBLE_EQ(seen[k].time, tr.t[k]);
      EXPECT_EQ(seen[k].target, (controllers::Vector3{0.0, 0.0, 0.0}));
    }
    // Its own velocity: finite differences of its own positions.
    const Vec3 v(seen[10].velocity[0], seen[10].velocity[1], seen[10].velocity[2]);
    const Vec3 fd = (tr.robot_positions[11][i] - tr.robot_positions[9][i]) / (tr.t[11] - tr.t[9]);
    EXPECT_TRUE(test::near(v, fd, 2e-3));  // O(dt²·|a|) for a 0.01 s central difference
  }
}

}  // namespace
}  // namespace cot
