#include "app/simulation/robot_stack.h"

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
      keep_record_(keep_record),
      R_PB_(scenario.robot_rotation(index)),
      sensor_(scenario.sensing.value_or(SensingSpec{}), delay_steps, index),
      controller_(std::move(controller)),
      safety_(scenario.safety),
      actuator_(scenario.thrust_limit, fault_of(index, scenario.faults)) {}

void RobotStack::control(double time, const Vec3& target, const Mat3& R_WP) {
  const controllers::RobotSensing sensing = sensor_.sense(time, target);
  const controllers::Force u = controller_->compute(sensing);
  commanded_W_ = Vec3(u[0], u[1], u[2]);
  const Vec3 thrust =
      safety_ ? safe_force(*safety_, commanded_W_, Vec3(sensing.position[0], sensing.position[1], sensing.position[2]),
                           Vec3(sensing.velocity[0], sensing.velocity[1], sensing.velocity[2]),
                           sensor_.obstacle_points())
              : commanded_W_;
  if (turned_)
    actuator_.update(time, thrust, R_WP * R_PB_);
  else
    actuator_.update(time, thrust, R_WP);
  if (!keep_record_ || actuator_.state() != RobotState::kActive) return;
  ++record_.updates;
  if (actuator_.clipped()) ++record_.clipped;
  record_.peak_B = record_.peak_B.cwiseMax(actuator_.thrust_B().cwiseAbs());
}

Vec3 RobotStack::step_force(const Mat3& R_WP, double dt) {
  const Vec3 f = turned_ ? actuator_.step_force(R_WP * R_PB_) : actuator_.step_force(R_WP);
  if (keep_record_) record_.impulse += f.norm() * dt;
  return f;
}

}  // namespace cot
