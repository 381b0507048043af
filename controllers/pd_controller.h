#pragma once
// The paper's law, Eq. (4): u_i = −kd·ẋ_i − kp·(x_i − x_d(t)). It reads only
// the reference's position, so a moving target makes it lag (docs/controllers.md).

#include "controllers/controller.h"

namespace cot::controllers {

struct PdGains {
  double kp = 0.0;
  double kd = 0.0;
};

class PdController final : public Controller {
 public:
  // @throws std::invalid_argument unless kp > 0 and kd > 0 (both finite).
  explicit PdController(PdGains gains);
  Command compute(const Sensing& sensing) override;

 private:
  PdGains gains_;
};

// The registry's entry: gains "kp" and "kd".
std::unique_ptr<Controller> make_pd_controller(const ControllerConfig& config);

}  // namespace cot::controllers
