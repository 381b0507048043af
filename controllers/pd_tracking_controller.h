#pragma once

#include "controllers/controller.h"

namespace cot::controllers {

// u_i = −kd·(ẋ_i − ẋ_d(t)) − kp·(x_i − x_d(t)): PD on the error to a moving
// reference, whose velocity it feeds forward, so a constant-velocity target
// is followed without lag. No torque.
class PdTrackingController final : public Controller {
 public:
  // @throws std::invalid_argument unless kp > 0 and kd > 0 (both finite).
  PdTrackingController(double kp, double kd);
  Command compute(const Sensing& sensing) override;

 private:
  double kp_, kd_;
};

// The registry's entry: gains "kp", "kd".
std::unique_ptr<Controller> make_pd_tracking_controller(const ControllerConfig& config);

}  // namespace cot::controllers
