#pragma once
// The boundary between a robot and its brain. A controller is built from its
// gains alone and, each control step, receives one RobotSensing: what that one
// robot measures of itself. Nothing in this header (or in this library, which
// links only the standard library) can name the payload, another robot or the
// team size, so decentralisation holds by construction.

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <variant>

#include "controllers/cotransport_controller.h"

namespace cot::controllers {

using Vector3 = std::array<double, 3>;

// What robot i knows at time t: its own position x_i and velocity ẋ_i in the
// world frame, and the shared target x_d. Nothing else.
struct RobotSensing {
  double time = 0.0;
  Vector3 position{};
  Vector3 velocity{};
  Vector3 target{};
};

// What a robot senses and what it asks for, as the plug-in header has them.
using Sensing = cot_sensing;
using Command = cot_command;

// A controller that cannot go on (a plug-in that failed).
class ControllerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A force the robot asks its thrusters for, in the world frame (N).
using Force = Vector3;

class Controller {
 public:
  virtual ~Controller() = default;
  // Not const: later controllers (integrators, filters, estimators) keep state.
  virtual Force compute(const RobotSensing& sensing) = 0;
};

// u_i = -kd ẋ_i - kp (x_i - x_d), the paper's Eq. (4).
struct PdGains {
  double kp = 0.0;
  double kd = 0.0;
};

// One alternative per controller type of the scenario format.
using ControllerConfig = std::variant<PdGains>;

// A fresh, independent controller for one robot.
// @throws std::invalid_argument if the configuration is out of range.
std::unique_ptr<Controller> make_controller(const ControllerConfig& config);

// Short human-readable description, e.g. "pd (kp=0.5, kd=5)".
std::string describe(const ControllerConfig& config);

}  // namespace cot::controllers
