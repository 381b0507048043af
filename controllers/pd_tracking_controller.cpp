#include "controllers/pd_tracking_controller.h"

namespace cot::controllers {

PdTrackingController::PdTrackingController(double kp, double kd) : kp_(kp), kd_(kd) {
  require_positive_gain("pd-tracking", "kp", kp);
  require_positive_gain("pd-tracking", "kd", kd);
}

Command PdTrackingController::compute(const Sensing& s) {
  Command u{};
  for (int k = 0; k < 3; ++k)
    u.force[k] = -kd_ * (s.velocity[k] - s.target_velocity[k]) - kp_ * (s.position[k] - s.target_position[k]);
  return u;
}

std::unique_ptr<Controller> make_pd_tracking_controller(const ControllerConfig& config) {
  return std::make_unique<PdTrackingController>(config.gain("kp"), config.gain("kd"));
}

}  // namespace cot::controllers
