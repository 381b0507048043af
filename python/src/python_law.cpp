#include "python_law.h"

#include <pybind11/numpy.h>

#include <algorithm>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

namespace py = pybind11;

namespace cot::python {

namespace {

// A read-only array over `data`, which `owner` keeps alive: no copy.
py::array read_only_view(const py::handle& owner, const double* data, std::vector<py::ssize_t> shape) {
  py::array array(py::dtype::of<double>(), std::move(shape), data, owner);
  py::detail::array_proxy(array.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return array;
}

// A getter of one array field of the sensing.
template <std::size_t N>
auto field(double (controllers::Sensing::*member)[N]) {
  return [member](const py::object& self) {
    const controllers::Sensing& s = self.cast<const LawSensing&>().data;
    return read_only_view(self, s.*member, {static_cast<py::ssize_t>(N)});
  };
}

// `value` as three doubles, when it is a sequence or array of 3 numbers.
bool vector3(const py::handle& value, double out[3]) {
  const auto array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(value);
  if (!array || array.ndim() != 1 || array.shape(0) != 3) return false;
  std::copy(array.data(), array.data() + 3, out);
  return true;
}

// (force, torque) as compute returns them, when it does.
std::optional<controllers::Command> command_of(const py::object& result) {
  if (!py::isinstance<py::tuple>(result) && !py::isinstance<py::list>(result)) return std::nullopt;
  const py::sequence pair = py::reinterpret_borrow<py::sequence>(result);
  controllers::Command command{};
  if (pair.size() != 2 || !vector3(pair[0], command.force) || !vector3(pair[1], command.torque)) return std::nullopt;
  return command;
}

// repr(value), cut to a line.
std::string short_repr(const py::handle& value) {
  std::string text = py::repr(value);
  std::replace(text.begin(), text.end(), '\n', ' ');
  return text.size() <= 80 ? text : text.substr(0, 77) + "...";
}

// The exception's class name, for the failure's text; the exception keeps
// its traceback, for the cause.
std::string exception_name(const py::error_already_set& e) {
  if (e.trace()) PyException_SetTraceback(e.value().ptr(), e.trace().ptr());
  return py::str(e.type().attr("__name__"));
}

std::string exception_message(const py::error_already_set& e) { return py::str(e.value()); }

class PythonLaw : public controllers::Controller {
 public:
  PythonLaw(py::object instance, std::size_t robot, std::string name, LawFailure* failure)
      : instance_(std::move(instance)),
        compute_(instance_.attr("compute")),
        robot_(robot),
        name_(std::move(name)),
        failure_(failure) {}

  // The step loop drops its controllers without the GIL.
  ~PythonLaw() override {
    py::gil_scoped_acquire gil;
    compute_ = py::object();
    instance_ = py::object();
  }

  controllers::Command compute(const controllers::Sensing& sensing) override {
    py::gil_scoped_acquire gil;
    py::object result;
    try {
      result = compute_(LawSensing{sensing});
    } catch (py::error_already_set& e) {
      fail(sensing.time,
           "compute raised " + exception_name(e) + " at t = " + std::to_string(sensing.time) +
               " s: " + exception_message(e),
           e.value());
    }
    const std::optional<controllers::Command> command = command_of(result);
    if (!command)
      fail(sensing.time, "compute returned " + short_repr(result) + " at t = " + std::to_string(sensing.time) +
                             " s, not (force, torque) of 3 numbers each");
    if (const auto problem = controllers::non_finite_problem(*command, sensing.time)) fail(sensing.time, *problem);
    failure_->last_robot = robot_;
    failure_->last_time = sensing.time;
    return *command;
  }

 private:
  [[noreturn]] void fail(double time, const std::string& problem, const py::object& cause = py::object()) {
    if (!failure_->happened) {
      failure_->happened = true;
      failure_->robot = robot_;
      failure_->time = time;
      failure_->cause = cause;
    }
    throw controllers::ControllerError("python law " + name_ + ": " + problem);
  }

  py::object instance_;
  py::object compute_;  // the bound method, looked up once
  std::size_t robot_;
  std::string name_;
  LawFailure* failure_;
};

}  // namespace

void bind_sensing(py::module_& m) {
  using S = controllers::Sensing;
  py::class_<LawSensing>(m, "Sensing",
                         "What one robot senses at a control update: the fields of cot_sensing "
                         "(controllers/cotransport_controller.h) as read-only numpy arrays.")
      .def_property_readonly("time", [](const LawSensing& s) { return s.data.time; })
      .def_property_readonly("position", field(&S::position))
      .def_property_readonly("velocity", field(&S::velocity))
      .def_property_readonly("orientation", field(&S::orientation))
      .def_property_readonly("angular_velocity", field(&S::angular_velocity))
      .def_property_readonly("initial_orientation", field(&S::initial_orientation))
      .def_property_readonly("target_position", field(&S::target_position))
      .def_property_readonly("target_velocity", field(&S::target_velocity))
      .def_property_readonly("target_rotation", field(&S::target_rotation))
      .def_property_readonly("target_angular_velocity", field(&S::target_angular_velocity))
      .def_property_readonly("has_grip", [](const LawSensing& s) { return s.data.has_grip != 0; })
      .def_property_readonly("grip_force",
                             [](const py::object& self) -> py::object {
                               if (!self.cast<const LawSensing&>().data.has_grip) return py::none();
                               return field(&S::grip_force)(self);
                             })
      .def_property_readonly("grip_torque",
                             [](const py::object& self) -> py::object {
                               if (!self.cast<const LawSensing&>().data.has_grip) return py::none();
                               return field(&S::grip_torque)(self);
                             })
      .def_property_readonly("obstacle_count", [](const LawSensing& s) { return s.data.obstacle_count; })
      .def_property_readonly("obstacle_points", [](const py::object& self) {
        const S& s = self.cast<const LawSensing&>().data;
        return read_only_view(self, &s.obstacle_points[0][0], {s.obstacle_count, 3});
      });
}

controllers::ControllerConfig python_law_config(const controllers::ControllerConfig& scenario_controller,
                                                const py::handle& law_class) {
  if (!PyType_Check(law_class.ptr()))
    throw py::type_error("controller must be a class (one instance is made per robot), got " + short_repr(law_class));
  controllers::ControllerConfig config;
  config.type = "python";
  config.library =
      std::string(py::str(law_class.attr("__module__"))) + "." + std::string(py::str(law_class.attr("__qualname__")));
  if (scenario_controller.type == "plugin") {
    config.params = scenario_controller.params;
  } else {
    nlohmann::json gains = nlohmann::json::object();
    for (const auto& [gain, value] : scenario_controller.gains) gains[gain] = value;
    config.params = gains.dump();
  }
  return config;
}

ControllerFactory python_law_factory(const py::handle& law_class, const controllers::ControllerConfig& config,
                                     LawFailure* failure) {
  auto next_robot = std::make_shared<std::size_t>(0);
  return [law_class, name = config.library, params = config.params, failure,
          next_robot](const controllers::ControllerConfig&) -> std::unique_ptr<controllers::Controller> {
    py::gil_scoped_acquire gil;
    const std::size_t robot = (*next_robot)++;
    try {
      py::object instance = law_class(py::module_::import("json").attr("loads")(params));
      return std::make_unique<PythonLaw>(std::move(instance), robot, name, failure);
    } catch (py::error_already_set& e) {
      const std::string text = exception_name(e) + ": " + exception_message(e);
      if (!failure->happened) *failure = LawFailure{true, robot, std::nullopt, e.value()};
      throw controllers::ControllerError("python law " + name + ": making the robot's instance raised " + text);
    }
  };
}

}  // namespace cot::python
