#pragma once
// Laws written in Python (docs/python.md, "Controllers in Python"): a class
// whose instances, one per robot, are made from the scenario's controller
// parameters and whose compute(sensing) returns (force, torque). Each
// instance is a controllers::Controller, so everything after the law (the
// actuator, effects, safety stage, loads, analysis, outputs) is the engine's
// own, and its failures are ControllerErrors the step loop reports naming
// the robot. The Python exception behind a failure is kept in a LawFailure
// so that the caller can raise it as the cause.

#include <pybind11/pybind11.h>

#include <cstddef>
#include <optional>
#include <string>

#include "app/simulation/simulate.h"
#include "controllers/controller.h"

namespace cot::python {

// What the Python law's compute() gets: one robot's cot_sensing, copied, as
// a Python object whose fields are read-only numpy arrays over that copy.
struct LawSensing {
  controllers::Sensing data;
};

void bind_sensing(pybind11::module_& m);

// The first failure of a Python law in a run. Lives, and dies, where the
// GIL is held.
struct LawFailure {
  bool happened = false;
  std::size_t robot = 0;
  std::optional<double> time;  // empty when making the robot's instance failed
  pybind11::object cause;      // the Python exception; none for a bad return
  // The robot and time of the last compute that returned a command. A
  // command the engine then refuses (a torque from a robot that only
  // pushes) is that call's: the engine checks each command as it gets it.
  std::size_t last_robot = 0;
  double last_time = 0.0;
};

// The scenario's controller as the trajectory names a Python law: type
// "python", the class's qualified name, and the parameters its instances get
// (the scenario's controller.params, or its gains as a dict).
controllers::ControllerConfig python_law_config(const controllers::ControllerConfig& scenario_controller,
                                                const pybind11::handle& law_class);

// Makes one instance of `law_class` per call (robot 0, 1, ...), from
// `config.params`. `law_class` and `failure` must outlive the run.
ControllerFactory python_law_factory(const pybind11::handle& law_class, const controllers::ControllerConfig& config,
                                     LawFailure* failure);

}  // namespace cot::python
