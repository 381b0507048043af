#include "controllers/pd_controller.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cot::controllers {

PdController::PdController(PdGains gains) : gains_(gains) {
  auto check = [](const char* name, double value) {
    if (!std::isfinite(value) || value <= 0.0)
      throw std::invalid_argument(std::string("PD gain ") + name + " must be a finite number > 0, got " +
                                  std::to_string(value));
  };
  check("kp", gains.kp);
  check("kd", gains.kd);
}

Command PdController::compute(const Sensing& s) {
  Command u{};
  for (int k = 0; k < 3; ++k)
    u.force[k] = -gains_.kd * s.velocity[k] - gains_.kp * (s.position[k] - s.target_position[k]);
  return u;
}

std::unique_ptr<Controller> make_pd_controller(const ControllerConfig& config) {
  return std::make_unique<PdController>(PdGains{config.gain("kp"), config.gain("kd")});
}

}  // namespace cot::controllers
