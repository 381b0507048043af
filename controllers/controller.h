#pragma once
// The boundary between a robot and its brain. A controller is built from its
// configuration alone and, at each control update, receives one Sensing: what
// that one robot measures of itself and the shared reference. Sensing is the
// plug-in interface's C struct (cotransport_controller.h), so built-in laws
// and plug-ins see exactly the same thing; it has no field that could name the
// payload, another robot or the team size, and this library links only the
// standard library, so decentralisation holds by construction.

#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "controllers/cotransport_controller.h"

namespace cot::controllers {

using Sensing = cot_sensing;
// A force (N) and a torque about the robot's centre (N·m), both world frame.
using Command = cot_command;

// A controller that cannot go on (a plug-in's failure); the message says why.
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Controller {
 public:
  virtual ~Controller() = default;
  // Not const: a law may keep state (integrators, filters, estimators).
  // @throws ControllerError if it cannot compute a command.
  virtual Command compute(const Sensing& sensing) = 0;
};

// A controller type of the scenario format and its gains, in the order the
// type lists them (registry.h).
struct ControllerConfig {
  std::string type;
  std::vector<std::pair<std::string, double>> gains;

  // @throws std::out_of_range if the type has no gain of that name.
  double gain(std::string_view name) const;
};

// A fresh, independent controller for one robot.
// @throws std::invalid_argument for an unknown type or gains out of range.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config);

// Short human-readable description, e.g. "pd (kp=0.5, kd=5)".
std::string describe(const ControllerConfig& config);

}  // namespace cot::controllers
