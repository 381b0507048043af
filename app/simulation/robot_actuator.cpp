#include "app/simulation/robot_actuator.h"

#include <algorithm>

namespace cot {

void HeldVector::set(const Vec3& v_W, const Mat3& R_WB) {
  held_B_ = R_WB.transpose() * v_W;
  clipped_axes_ = {};
  if (limit_) {
    for (int a = 0; a < 3; ++a) {
      const double clamped = std::clamp(held_B_[a], -(*limit_)[a], (*limit_)[a]);
      clipped_axes_[a] = clamped != held_B_[a];
      held_B_[a] = clamped;
    }
  }
  if (clipped())
    exact_W_.reset();
  else
    exact_W_ = v_W;
}

Vec3 HeldVector::step(const Mat3& R_WB) {
  if (exact_W_) {
    const Vec3 v = *exact_W_;
    exact_W_.reset();
    return v;
  }
  return R_WB * held_B_;
}

RobotActuator::RobotActuator(const std::optional<Vec3>& thrust_limit, bool wrench,
                             const std::optional<Vec3>& torque_limit, const std::optional<FaultSpec>& fault)
    : fault_(fault), thrust_(thrust_limit) {
  if (wrench) torque_.emplace(torque_limit);
}

void RobotActuator::update(double time, const Vec3& u_W, const Vec3& tau_W, const Mat3& R_WB) {
  if (state_ == RobotState::kActive && fault_ && time >= fault_->time) {
    state_ = fault_->mode == FaultMode::kOff ? RobotState::kOff : RobotState::kStuck;
    fault_time_ = time;
    if (state_ == RobotState::kOff) {
      thrust_.clear();
      if (torque_) torque_->clear();
    }
  }
  if (state_ != RobotState::kActive) {
    thrust_.hold();
    if (torque_) torque_->hold();
    return;
  }
  thrust_.set(u_W, R_WB);
  if (torque_) torque_->set(tau_W, R_WB);
}

}  // namespace cot
