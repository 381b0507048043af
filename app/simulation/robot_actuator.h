#pragma once
// Stage 3 of a robot's stack: the thrusters. At each control update the
// controller's world-frame force is expressed in the robot's own frame B
// (f_B = R_WBᵀ·u), clipped per axis to the thrust limit, and then held fixed
// in B until the next update: the thrusters are bolted to the robot, so the
// world force turns with the body. Faults switch the thrusters off, or stick
// them at their last f_B, from the first update at or after their time.
// A robot with `actuation: "wrench"` holds its torque the same way, clipped
// to `torque_limit`.

#include <optional>

#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"

namespace cot {

// One world vector (a force or a torque) expressed in the robot's frame at an
// update, clipped per axis to `limit`, and held in that frame until the next.
class HeldVector {
 public:
  explicit HeldVector(const std::optional<Vec3>& limit) : limit_(limit) {}
  void set(const Vec3& v_W, const Mat3& R_WB);
  // Holds zero (an `off` fault).
  void clear() {
    held_B_ = Vec3::Zero();
    hold();
  }
  // An update that changes nothing (a fault): the held value turns with the
  // robot from now on, and is no clipping of this update.
  void hold() {
    exact_W_.reset();
    clipped_axes_ = {};
  }
  // The world vector for the physics step that starts now. Call once per step.
  Vec3 step(const Mat3& R_WB);
  const Vec3& held_B() const { return held_B_; }
  // Whether the last update clipped, on any axis or on each axis of the robot's frame.
  bool clipped() const { return clipped_axes_[0] || clipped_axes_[1] || clipped_axes_[2]; }
  const std::array<bool, 3>& clipped_axes() const { return clipped_axes_; }

 private:
  std::optional<Vec3> limit_;
  Vec3 held_B_ = Vec3::Zero();
  std::array<bool, 3> clipped_axes_{};
  // At the step of an unclipped update R_WB·v_B is v_W itself; applying v_W
  // keeps the ideal model's bytes when a rate or limit changes nothing.
  std::optional<Vec3> exact_W_;
};

class RobotActuator {
 public:
  // `wrench`: the robot makes torques too (else update() ignores tau_W and
  // step_torque() is zero).
  RobotActuator(const std::optional<Vec3>& thrust_limit, bool wrench, const std::optional<Vec3>& torque_limit,
                const std::optional<FaultSpec>& fault);

  // A control update at `time`: the controller asks for the force `u_W` and
  // the torque `tau_W`; R_WB is the robot's attitude now.
  void update(double time, const Vec3& u_W, const Vec3& tau_W, const Mat3& R_WB);
  // The world force and torque for the physics step that starts now, R_WB
  // being the attitude at its start. Call each once per step.
  Vec3 step_force(const Mat3& R_WB) { return thrust_.step(R_WB); }
  Vec3 step_torque(const Mat3& R_WB) { return torque_ ? torque_->step(R_WB) : Vec3::Zero(); }

  RobotState state() const { return state_; }
  // The thrust held in the robot's frame, and whether the last update clipped it.
  const Vec3& thrust_B() const { return thrust_.held_B(); }
  bool clipped() const { return thrust_.clipped(); }
  const std::array<bool, 3>& clipped_axes() const { return thrust_.clipped_axes(); }
  // When a fault took effect (the update it acted at), if it has.
  std::optional<double> fault_time() const { return fault_time_; }

 private:
  std::optional<FaultSpec> fault_;
  RobotState state_ = RobotState::kActive;
  HeldVector thrust_;
  std::optional<HeldVector> torque_;  // with `wrench` only
  std::optional<double> fault_time_;
};

}  // namespace cot
