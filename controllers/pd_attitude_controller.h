#pragma once

#include "controllers/controller.h"
#include "controllers/pd_tracking_controller.h"

namespace cot::controllers {

// The force of pd-tracking and a torque that turns the robot to
// R_des = ΔR_d(t)·R_WB(0): τ = kr·θ − kw·(ω − ω_d), θ = log(R_des·R_WBᵀ)
// (world). The robots are welded to one body, so each one's R_WB·R_WB(0)ᵀ is
// the payload's rotation since t = 0: all agree on θ without talking.
class PdAttitudeController final : public Controller {
 public:
  // @throws std::invalid_argument unless every gain is finite and > 0.
  PdAttitudeController(double kp, double kd, double kr, double kw);
  Command compute(const Sensing& sensing) override;

 private:
  PdTrackingController force_;
  double kr_, kw_;
};

// The registry's entry: gains "kp", "kd", "kr", "kw".
std::unique_ptr<Controller> make_pd_attitude_controller(const ControllerConfig& config);

}  // namespace cot::controllers
