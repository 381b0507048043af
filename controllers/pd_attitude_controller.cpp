#include "controllers/pd_attitude_controller.h"

#include "controllers/rotation_error.h"

namespace cot::controllers {

namespace {
Quaternion quaternion(const double (&q)[4]) { return {q[0], q[1], q[2], q[3]}; }
}  // namespace

PdAttitudeController::PdAttitudeController(double kp, double kd, double kr, double kw)
    : force_(kp, kd), kr_(kr), kw_(kw) {
  require_positive_gain("pd-attitude", "kr", kr);
  require_positive_gain("pd-attitude", "kw", kw);
}

Command PdAttitudeController::compute(const Sensing& s) {
  Command u = force_.compute(s);
  const Quaternion desired = multiply(quaternion(s.target_rotation), quaternion(s.initial_orientation));
  const Vector3 theta = rotation_vector(multiply(desired, conjugate(quaternion(s.orientation))));
  for (int k = 0; k < 3; ++k)
    u.torque[k] = kr_ * theta[k] - kw_ * (s.angular_velocity[k] - s.target_angular_velocity[k]);
  return u;
}

std::unique_ptr<Controller> make_pd_attitude_controller(const ControllerConfig& config) {
  return std::make_unique<PdAttitudeController>(config.gain("kp"), config.gain("kd"), config.gain("kr"),
                                                config.gain("kw"));
}

}  // namespace cot::controllers
