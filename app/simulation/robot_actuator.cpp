#include "app/simulation/robot_actuator.h"

#include <algorithm>

namespace cot {

RobotActuator::RobotActuator(const std::optional<Vec3>& thrust_limit, const std::optional<FaultSpec>& fault)
    : limit_(thrust_limit), fault_(fault) {}

void RobotActuator::update(double time, const Vec3& u_W, const Mat3& R_WB) {
  if (state_ == RobotState::kActive && fault_ && time >= fault_->time) {
    state_ = fault_->mode == FaultMode::kOff ? RobotState::kOff : RobotState::kStuck;
    fault_time_ = time;
    if (state_ == RobotState::kOff) thrust_B_ = Vec3::Zero();
    clipped_ = false;
    clipped_axes_ = {};
  }
  exact_W_.reset();
  if (state_ != RobotState::kActive) return;
  thrust_B_ = R_WB.transpose() * u_W;
  clipped_ = false;
  clipped_axes_ = {};
  if (limit_) {
    for (int a = 0; a < 3; ++a) {
      const double clamped = std::clamp(thrust_B_[a], -(*limit_)[a], (*limit_)[a]);
      clipped_axes_[a] = clamped != thrust_B_[a];
      clipped_ = clipped_ || clipped_axes_[a];
      thrust_B_[a] = clamped;
    }
  }
  if (!clipped_) exact_W_ = u_W;
}

Vec3 RobotActuator::step_force(const Mat3& R_WB) {
  if (exact_W_) {
    const Vec3 f = *exact_W_;
    exact_W_.reset();
    return f;
  }
  return R_WB * thrust_B_;
}

}  // namespace cot
