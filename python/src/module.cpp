// cotransport._engine: the C++ engine the command line runs, for Python
// (docs/python.md). The package (python/cotransport/__init__.py) wraps it;
// nothing here computes what a library of the tool already does.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <thread>
#include <utility>

#include "app/campaign/campaign.h"
#include "app/campaign/plan.h"
#include "app/common/atomic_file.h"
#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/site/site.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/trajectory_reader.h"
#include "python_law.h"
#include "run_arrays.h"

namespace py = pybind11;
namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace cot::python {

namespace {

// JSON to and from Python through the json module: every value JSON holds
// comes across exactly.
py::object to_python(const ordered_json& value) { return py::module_::import("json").attr("loads")(value.dump()); }

json from_python(const py::handle& value) {
  const py::object text = py::module_::import("json").attr("dumps")(value, py::arg("allow_nan") = false);
  return json::parse(text.cast<std::string>());
}

// A scenario as loaded: its document (what Scenario.with_values sets key
// paths in, as a campaign does in its base scenario) and what it reads as.
struct PyScenario {
  json document;
  Scenario scenario;
};

// Read and checked as `cotransport run` reads a file, obstacles included.
PyScenario make_scenario(json document, const fs::path& source) {
  Scenario scenario = parse_scenario(document, source);
  check_obstacles_clear(scenario, compute_mass_properties(scenario));
  return PyScenario{std::move(document), std::move(scenario)};
}

PyScenario with_values(const PyScenario& base, const py::dict& values) {
  json document = base.document;
  for (const auto& [key, value] : values) {
    const std::string path = py::str(key);
    try {
      campaign::set_key_path(&document, path, from_python(value));
    } catch (const std::invalid_argument& e) {
      throw InputError(base.scenario.source.string() + ": " + path + ": key path is not in the scenario: " + e.what());
    }
  }
  return make_scenario(std::move(document), base.scenario.source);
}

// A run: simulated here (then it has its scenario and can be written), or
// read from a trajectory file.
struct PyRun {
  std::optional<Scenario> scenario;
  MassProperties mass;
  Trajectory trajectory;
  ordered_json header;             // every key of the trajectory file but "frames"
  std::optional<py::dict> frames;  // the arrays, made on first use
};

const py::dict& frames_of(PyRun& run) {
  if (!run.frames) run.frames = frame_arrays(run.trajectory);
  return *run.frames;
}

// cotransport.ControllerError, which the module holds.
py::handle controller_error_type;

// The law's failure as cotransport.ControllerError: the engine's message
// (the scenario, the law, the robot, the time), the robot and the time as
// attributes, and the law's own exception as its __cause__.
[[noreturn]] void raise_controller_error(const std::string& message, const LawFailure& failure) {
  py::object error = controller_error_type(message);
  error.attr("robot") = failure.robot;
  error.attr("time") = failure.time ? py::object(py::float_(*failure.time)) : py::object(py::none());
  if (failure.cause) PyException_SetCause(error.ptr(), failure.cause.inc_ref().ptr());  // steals the reference
  PyErr_SetObject(controller_error_type.ptr(), error.ptr());
  throw py::error_already_set();
}

std::unique_ptr<PyRun> simulate_scenario(const PyScenario& loaded, const py::object& law_class) {
  auto run = std::make_unique<PyRun>();
  Scenario scenario = loaded.scenario;
  run->mass = compute_mass_properties(scenario);
  LawFailure failure;
  ControllerFactory factory = controllers::make_controller;
  if (!law_class.is_none()) {
    scenario.controller = python_law_config(scenario.controller, law_class);
    factory = python_law_factory(law_class, scenario.controller, &failure);
  }
  try {
    py::gil_scoped_release release;
    run->trajectory = simulate(scenario, run->mass, factory);
  } catch (const LawError& e) {
    if (law_class.is_none()) throw;
    // Not the law's own failure, where it has none: the engine refused what
    // it returned (a torque from a robot that only pushes), which is as
    // much the law's as a bad return.
    if (!failure.happened) {
      failure.robot = failure.last_robot;
      failure.time = failure.last_time;
    }
    raise_controller_error(e.what(), failure);
  }
  run->header = trajectory_header_json(run->trajectory, scenario, run->mass);
  run->scenario = std::move(scenario);
  return run;
}

std::unique_ptr<PyRun> read_trajectory(const fs::path& file) {
  TrajectoryDocument document = read_trajectory_document(file);
  auto run = std::make_unique<PyRun>();
  run->trajectory = std::move(document.trajectory);
  for (auto& [key, value] : document.header.items()) run->header[key] = std::move(value);
  return run;
}

// What `cotransport run --no-video` writes of the run into `folder`: its
// trajectory file, and the folder's viewer site with the run listed.
py::tuple write_run(const PyRun& run, const fs::path& folder, bool standalone) {
  if (!run.scenario)
    throw py::value_error("this run was read from a trajectory file, which is what write() would write: copy the file");
  fs::path file;
  SiteResult site;
  {
    py::gil_scoped_release release;
    create_output_folder(folder);
    remove_stale_temporaries(folder);
    file = write_trajectory_file(folder, run.trajectory, *run.scenario, run.mass);
    site = update_site(folder, run.trajectory, *run.scenario, run.mass, file, SiteOptions{standalone});
  }
  return py::make_tuple(file, site.skipped);
}

// The command line's `campaign PLAN --out DIR [--jobs J] [--shard K/M]`:
// the same engine functions, without the printing.
fs::path run_campaign(const fs::path& plan_file, const fs::path& folder, std::optional<long> jobs,
                      std::optional<std::string> shard) {
  campaign::RunOptions options;
  options.progress = false;
  if (jobs && (*jobs < 1 || *jobs > 1024))
    throw py::value_error("jobs must be 1 to 1024, got " + std::to_string(*jobs));
  options.jobs = jobs ? static_cast<std::size_t>(*jobs) : std::max(1u, std::thread::hardware_concurrency());
  if (shard) {
    options.shard = campaign::parse_shard(*shard);
    if (!options.shard) throw py::value_error("shard must be \"K/M\" with 0 <= K < M, got \"" + *shard + "\"");
  }
  const campaign::Plan plan = campaign::load_plan(plan_file);
  py::gil_scoped_release release;
  campaign::run_shards(plan, folder, options);
  if (options.shard) return folder;
  const campaign::MergeReport merged = campaign::merge_shards(folder, options.jobs);
  if (!merged.missing.empty())
    throw std::runtime_error(folder.string() + ": " + std::to_string(merged.missing.size()) +
                             " shards are missing, nothing was merged");
  return folder;
}

}  // namespace

}  // namespace cot::python

PYBIND11_MODULE(_engine, m) {
  using namespace cot::python;
  m.doc() = "The cotransport engine (the command line's libraries); use the cotransport package.";
  m.attr("__version__") = COTRANSPORT_VERSION;
  py::register_exception<cot::InputError>(m, "ScenarioError", PyExc_ValueError);
  controller_error_type = py::exception<cot::controllers::ControllerError>(m, "ControllerError", PyExc_RuntimeError);

  bind_sensing(m);

  py::class_<PyScenario>(m, "Scenario")
      .def_property_readonly("name", [](const PyScenario& s) { return s.scenario.name; })
      .def_property_readonly("source", [](const PyScenario& s) { return s.scenario.source; })
      .def("to_dict", [](const PyScenario& s) { return to_python(cot::scenario_to_json(s.scenario)); })
      .def("with_values", &with_values, py::arg("values"))
      .def("__repr__", [](const PyScenario& s) { return "<cotransport.Scenario " + s.scenario.name + ">"; });

  py::class_<PyRun>(m, "Run")
      .def_property_readonly("name", [](const PyRun& r) { return r.trajectory.name; })
      .def_property_readonly("frames", [](PyRun& r) { return py::dict(frames_of(r)); })
      .def_property_readonly("t", [](PyRun& r) { return frames_of(r)["t"]; })
      .def_property_readonly("payload_position", [](PyRun& r) { return frames_of(r)["payload_position"]; })
      .def_property_readonly("payload_orientation", [](PyRun& r) { return frames_of(r)["payload_orientation"]; })
      .def_property_readonly("robot_positions", [](PyRun& r) { return frames_of(r)["robot_positions"]; })
      .def_property_readonly("error", [](const PyRun& r) { return error_array(r.trajectory); })
      .def_property_readonly("summary", [](const PyRun& r) { return to_python(r.header["summary"]); })
      .def_property_readonly("scenario", [](const PyRun& r) { return to_python(r.header["scenario"]); })
      .def("_write", &write_run, py::arg("folder"), py::arg("standalone"))
      .def("__repr__", [](const PyRun& r) {
        return "<cotransport.Run " + r.trajectory.name + ", " + std::to_string(r.trajectory.frame_count()) + " frames>";
      });

  m.def(
      "load_scenario", [](const fs::path& file) { return make_scenario(cot::read_json_file(file.string()), file); },
      py::arg("file"));
  m.def(
      "scenario_from_dict",
      [](const py::dict& document, const fs::path& source) { return make_scenario(from_python(document), source); },
      py::arg("document"), py::arg("source"));
  m.def("simulate", &simulate_scenario, py::arg("scenario"), py::arg("controller") = py::none());
  m.def("read_trajectory", &read_trajectory, py::arg("file"));
  m.def("campaign", &run_campaign, py::arg("plan"), py::arg("out"), py::arg("jobs") = py::none(),
        py::arg("shard") = py::none());
}
