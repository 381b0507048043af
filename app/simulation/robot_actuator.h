#pragma once
// Stage 3 of a robot's stack: the thrusters. At each control update the
// controller's world-frame force is expressed in the robot's own frame B
// (f_B = R_WBᵀ·u), clipped per axis to the thrust limit, and then held fixed
// in B until the next update: the thrusters are bolted to the robot, so the
// world force turns with the body. Faults switch the thrusters off, or stick
// them at their last f_B, from the first update at or after their time.

#include <array>
#include <optional>

#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"

namespace cot {

class RobotActuator {
 public:
  RobotActuator(const std::optional<Vec3>& thrust_limit, const std::optional<FaultSpec>& fault);

  // A control update at `time`: the controller asks for `u_W`; R_WB is the
  // robot's attitude now.
  void update(double time, const Vec3& u_W, const Mat3& R_WB);
  // The world force for the physics step that starts now, R_WB being the
  // attitude at its start. Call once per step.
  Vec3 step_force(const Mat3& R_WB);

  RobotState state() const { return state_; }
  // The thrust held in the robot's frame, and whether the last update clipped it.
  const Vec3& thrust_B() const { return thrust_B_; }
  bool clipped() const { return clipped_; }
  // Which axes of the robot's frame the last update clipped.
  const std::array<bool, 3>& clipped_axes() const { return clipped_axes_; }
  // When a fault took effect (the update it acted at), if it has.
  std::optional<double> fault_time() const { return fault_time_; }

 private:
  std::optional<Vec3> limit_;
  std::optional<FaultSpec> fault_;
  RobotState state_ = RobotState::kActive;
  Vec3 thrust_B_ = Vec3::Zero();
  bool clipped_ = false;
  std::array<bool, 3> clipped_axes_{};
  std::optional<double> fault_time_;
  // At the step of an unclipped update R_WB·f_B is u_W itself; applying u_W
  // keeps the ideal model's bytes when a rate or limit changes nothing.
  std::optional<Vec3> exact_W_;
};

}  // namespace cot
