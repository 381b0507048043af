// Torque-capable robots (docs/controllers.md): robot.actuation,
// robot.torque_limit and robot.sensing.grip; the actuator's torque is
// clipped per axis in the robot's frame and held there like the thrust.

#include <gtest/gtest.h>

#include <fstream>
#include <functional>

#include "app/scenario/scenario_file.h"
#include "app/simulation/robot_actuator.h"
#include "scenario_file_fixture.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

class WrenchKeysTest : public test::ScenarioFileFixture {
 protected:
  // The box scenario, changed, must fail to load, naming the file and every part.
  void expect_changed_error(const std::function<void(json&)>& change, std::initializer_list<std::string> parts) {
    json doc = test::box_scenario();
    change(doc);
    expect_error(doc, parts);
  }
};

TEST_F(WrenchKeysTest, ReadsAndEchoesTheNewRobotKeys) {
  json doc = test::box_scenario();
  const Scenario plain = load(doc);
  EXPECT_EQ(plain.actuation, Actuation::kForce);
  EXPECT_FALSE(plain.torque_limit);
  EXPECT_FALSE(scenario_to_json(plain)["robot"].contains("actuation"));

  doc["robot"]["actuation"] = "wrench";
  doc["robot"]["torque_limit"] = {0.1, 0.2, 0.3};
  doc["robot"]["sensing"] = {{"grip", true}};
  const Scenario s = load(doc);
  EXPECT_EQ(s.actuation, Actuation::kWrench);
  EXPECT_EQ(*s.torque_limit, Vec3(0.1, 0.2, 0.3));
  ASSERT_TRUE(s.sensing);
  EXPECT_TRUE(s.sensing->grip);
  const json echo = json::parse(scenario_to_json(s).dump());
  EXPECT_EQ(echo["robot"]["actuation"], "wrench");
  EXPECT_EQ(echo["robot"]["torque_limit"], json({0.1, 0.2, 0.3}));
  EXPECT_EQ(echo["robot"]["sensing"]["grip"], true);
  EXPECT_EQ(scenario_to_json(load(echo)).dump(), scenario_to_json(s).dump());
}

TEST_F(WrenchKeysTest, RejectsBadRobotKeys) {
  expect_changed_error([](json& d) { d["robot"]["actuation"] = "torque"; },
                       {"robot.actuation", "\"force\" or \"wrench\"", "torque"});
  expect_changed_error([](json& d) { d["robot"]["actuation"] = 1; }, {"robot.actuation", "string"});
  expect_changed_error(
      [](json& d) {
        d["robot"]["torque_limit"] = {0.1, 0.1, 0.1};
      },
      {"robot.torque_limit", "needs robot.actuation \"wrench\""});
  expect_changed_error(
      [](json& d) {
        d["robot"]["actuation"] = "force";
        d["robot"]["torque_limit"] = {0.1, 0.1, 0.1};
      },
      {"robot.torque_limit", "needs robot.actuation"});
  expect_changed_error(
      [](json& d) {
        d["robot"]["actuation"] = "wrench";
        d["robot"]["torque_limit"] = {0.1, 0.0, 0.1};
      },
      {"robot.torque_limit[1]", "got 0"});
  expect_changed_error(
      [](json& d) {
        d["robot"]["actuation"] = "wrench";
        d["robot"]["torque_limit"] = 0.1;
      },
      {"robot.torque_limit", "0.1"});
  expect_changed_error([](json& d) { d["robot"]["sensing"] = {{"grip", 1}}; }, {"robot.sensing.grip", "got 1"});
  expect_changed_error([](json& d) { d["robot"]["sensing"] = {{"grip", "yes"}}; }, {"robot.sensing.grip", "\"yes\""});
}

TEST(WrenchActuator, TorqueIsClippedPerAxisInTheRobotFrameAndHeldThere) {
  const Mat3 R = Eigen::AngleAxisd(M_PI / 2, Vec3::UnitZ()).toRotationMatrix();  // robot x = world y
  RobotActuator actuator(std::nullopt, true, Vec3(0.1, 0.2, 0.3), std::nullopt);
  // World torque (0.5, 0, 0.05) is (0, -0.5, 0.05) in the robot's frame: y clips to -0.2.
  actuator.update(0.0, Vec3::Zero(), Vec3(0.5, 0.0, 0.05), R);
  EXPECT_TRUE(test::near(actuator.step_torque(R), R * Vec3(0.0, -0.2, 0.05), 1e-15));
  // Held in the robot's frame: when the robot turns, the world torque turns with it.
  const Mat3 turned = Eigen::AngleAxisd(0.3, Vec3::UnitX()).toRotationMatrix() * R;
  EXPECT_TRUE(test::near(actuator.step_torque(turned), turned * Vec3(0.0, -0.2, 0.05), 1e-15));
  // Unclipped: the world torque itself at the update's step.
  actuator.update(1.0, Vec3::Zero(), Vec3(0.01, 0.02, 0.03), R);
  EXPECT_EQ(actuator.step_torque(R), Vec3(0.01, 0.02, 0.03));
}

TEST(WrenchActuator, OffFaultsStopTheTorqueAndForceRobotsMakeNone) {
  RobotActuator actuator(std::nullopt, true, std::nullopt, FaultSpec{0, 1.0, FaultMode::kOff});
  actuator.update(0.0, Vec3::Zero(), Vec3(0.0, 0.0, 1.0), Mat3::Identity());
  EXPECT_EQ(actuator.step_torque(Mat3::Identity()), Vec3(0.0, 0.0, 1.0));
  actuator.update(1.0, Vec3::Zero(), Vec3(0.0, 0.0, 1.0), Mat3::Identity());
  EXPECT_EQ(actuator.step_torque(Mat3::Identity()), Vec3::Zero());
  RobotActuator force_only(std::nullopt, false, std::nullopt, std::nullopt);
  force_only.update(0.0, Vec3::Zero(), Vec3(0.0, 0.0, 1.0), Mat3::Identity());
  EXPECT_EQ(force_only.step_torque(Mat3::Identity()), Vec3::Zero());
}

}  // namespace
}  // namespace cot
