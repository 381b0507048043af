#pragma once
// One robot as the step loop sees it, built per robot index:
//   sensing (delay, noise, obstacle points) → controller (sees only its
//   Sensing) → safety stage (with `safety`: keeps the robot clear of the
//   obstacle points it senses) → actuator (robot frame, clipping,
//   zero-order hold, faults).
// The stack also keeps the robot's thrust record (peaks, clipping, impulse).

#include <array>
#include <memory>

#include "app/simulation/robot_actuator.h"
#include "app/simulation/robot_sensor.h"
#include "controllers/controller.h"

namespace cot {

// What a robot's thrusters did over a run.
struct ThrustRecord {
  Vec3 peak_B = Vec3::Zero();               // largest |f| per axis of the robot's frame (N)
  long long updates = 0;                    // control updates while active
  long long clipped = 0;                    // of those, how many the limit clipped
  std::array<long long, 3> axis_clipped{};  // of those, how many it clipped on each axis of the robot's frame
  double impulse = 0.0;                     // ∫|f| dt (N·s)
};

class RobotStack {
 public:
  // `delay_steps`: the sensing delay in physics steps. `keep_record`: keep
  // the thrust record (only runs with effects report it; the ideal model's
  // loop skips the bookkeeping).
  RobotStack(std::size_t index, const Scenario& scenario, std::unique_ptr<controllers::Controller> controller,
             long long delay_steps, bool keep_record);

  // Every physics step, first: the robot's true state (world frame), with
  // the payload's attitude as R_WP and as the unit quaternion q_WP (one
  // conversion per step serves every robot not turned), and its angular
  // velocity omega.
  void observe(const Vec3& position, const Vec3& velocity, const Mat3& R_WP, const Eigen::Quaterniond& q_WP,
               const Vec3& omega) {
    sensor_.observe(position, velocity, turned_ ? Eigen::Quaterniond(Mat3(R_WP * R_PB_)).normalized() : q_WP, omega);
  }
  // With robot.sensing.range: how the robot finds the obstacles near it.
  void sense_obstacles(ObstacleSensing sensing) { sensor_.sense_obstacles(std::move(sensing)); }
  // A control update at `time`, with the reference r(t), the payload's
  // attitude R_WP now and, for a robot with `sensing.grip`, its gripper's
  // reading (null otherwise).
  // @throws ControllerError when the controller fails, or returns a torque
  // for a robot with `actuation: "force"`.
  void control(double time, const ReferenceState& reference, const Mat3& R_WP, const GripReading* grip);
  // The world force for the step of length `dt` that starts now (dt = 0 for
  // the last frame, which no step follows).
  Vec3 step_force(const Mat3& R_WP, double dt);
  // The world torque for that step (zero for thrust-only robots).
  Vec3 step_torque(const Mat3& R_WP) { return actuator_.step_torque(attitude(R_WP)); }
  // R_WB now, from the payload's attitude.
  Mat3 attitude(const Mat3& R_WP) const { return turned_ ? Mat3(R_WP * R_PB_) : R_WP; }

  const Vec3& commanded_W() const { return commanded_W_; }
  const RobotActuator& actuator() const { return actuator_; }
  const ThrustRecord& record() const { return record_; }

 private:
  // Most robots are not turned: their R_WB is R_WP, without the 27
  // multiplications of R_WP·I.
  bool turned_;
  bool wrench_;
  bool keep_record_;
  Mat3 R_PB_;
  RobotSensor sensor_;
  std::unique_ptr<controllers::Controller> controller_;
  std::optional<SafetySpec> safety_;
  RobotActuator actuator_;
  Vec3 commanded_W_ = Vec3::Zero();
  ThrustRecord record_;
};

}  // namespace cot
