#include "app/simulation/robot_stack.h"

#include <string>

#include "app/simulation/safety_stage.h"

namespace cot {

namespace {

std::optional<FaultSpec> fault_of(std::size_t robot, const std::vector<FaultSpec>& faults) {
  for (const auto& f : faults)
    if (f.robot == robot) return f;
  return std::nullopt;
}

}  // namespace

RobotStack::RobotStack(std::size_t index, const Scenario& scenario, std::unique_ptr<controllers::Controller> controller,
                       long long delay_steps, bool keep_record)
    : turned_(scenario.robots.at(index).orientation.has_value()),
      wrench_(scenario.actuation == Actuation::kWrench),
      keep_record_(keep_record),
      R_PB_(scenario.robot_rotation(index)),
      sensor_(scenario.sensing.value_or(SensingSpec{}), delay_steps, index),
      controller_(std::move(controller)),
      safety_(scenario.safety),
      actuator_(scenario.thrust_limit, scenario.actuation == Actuation::kWrench, scenario.torque_limit,
                fault_of(index, scenario.faults)) {}

void RobotStack::control(double time, const ReferenceState& reference, const Mat3& R_WP, const GripReading* grip) {
  const controllers::Sensing& sensing = sensor_.sense(time, reference, grip);
  const controllers::Command u = controller_->compute(sensing);
  commanded_W_ = Vec3(u.force[0], u.force[1], u.force[2]);
  const Vec3 torque(u.torque[0], u.torque[1], u.torque[2]);
  if (!wrench_ && torque != Vec3::Zero())
    throw controllers::ControllerError("returned a torque of [" + std::to_string(torque.x()) + ", " +
                                       std::to_string(torque.y()) + ", " + std::to_string(torque.z()) +
                                       "] N·m at t = " + std::to_string(time) +
                                       " s, but robot.actuation is \"force\": this robot only pushes");
  const Vec3 thrust =
      safety_
          ? safe_force(*safety_, commanded_W_, Vec3(sensing.position[0], sensing.position[1], sensing.position[2]),
                       Vec3(sensing.velocity[0], sensing.velocity[1], sensing.velocity[2]), sensor_.obstacle_points())
          : commanded_W_;
  if (turned_)
    actuator_.update(time, thrust, torque, R_WP * R_PB_);
  else
    actuator_.update(time, thrust, torque, R_WP);
  if (!keep_record_ || actuator_.state() != RobotState::kActive) return;
  ++record_.updates;
  if (actuator_.clipped()) ++record_.clipped;
  for (int a = 0; a < 3; ++a)
    if (actuator_.clipped_axes()[a]) ++record_.axis_clipped[a];
  record_.peak_B = record_.peak_B.cwiseMax(actuator_.thrust_B().cwiseAbs());
}

Vec3 RobotStack::step_force(const Mat3& R_WP, double dt) {
  const Vec3 f = turned_ ? actuator_.step_force(R_WP * R_PB_) : actuator_.step_force(R_WP);
  if (keep_record_) record_.impulse += f.norm() * dt;
  return f;
}

}  // namespace cot
