#pragma once

#include "controllers/controller.h"

namespace cot::controllers {

class PdController final : public Controller {
 public:
  // @throws std::invalid_argument unless kp > 0 and kd > 0 (both finite).
  explicit PdController(PdGains gains);
  Force compute(const RobotSensing& sensing) override;

 private:
  PdGains gains_;
};

}  // namespace cot::controllers
