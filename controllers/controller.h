#pragma once
// The boundary between a robot and its brain. A controller is built from its
// configuration alone and, at each control update, receives one Sensing: what
// that one robot measures of itself and the shared reference. Sensing is the
// plug-in interface's C struct (cotransport_controller.h), so built-in laws
// and plug-ins see exactly the same thing; it has no field that could name the
// payload, another robot or the team size, and this library links only the
// standard library, so decentralisation holds by construction.

#include <memory>
#include <optional>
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
  // "plugin" only: the shared library as the scenario names it, where it is
  // (resolved against the scenario's folder), and `params` as compact JSON.
  // "python" (a law the Python module runs, docs/python.md): `library` is
  // the law's class, by its qualified name, and `params` what it was given.
  std::string library;
  std::string library_path;
  std::string params;

  // @throws std::out_of_range if the type has no gain of that name.
  double gain(std::string_view name) const;
};

// @throws std::invalid_argument unless `value` is finite and > 0, naming the
// law and the gain.
void require_positive_gain(const char* law, const char* name, double value);

// "compute returned a non-finite force or torque at t = T s" when a
// component of `command` is not finite: what a plug-in's or a Python law's
// failure says.
std::optional<std::string> non_finite_problem(const Command& command, double time);

// A fresh, independent controller for one robot.
// @throws std::invalid_argument for an unknown type or gains out of range.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config);

// Short human-readable description, e.g. "pd (kp=0.5, kd=5)".
std::string describe(const ControllerConfig& config);

}  // namespace cot::controllers
