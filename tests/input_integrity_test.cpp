// Every input a run reads is checked when the scenario loads, before any
// work: where a plug-in library is found, what kind of file it is, and the
// limits that keep a run's time and memory bounded (docs/scenario-format.md).

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>

#include "app/scenario/scenario_file.h"
#include "scenario_file_fixture.h"
#include "test_support.h"

namespace cot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using InputIntegrityTest = test::ScenarioFileFixture;

json with_library(const std::string& library) {
  json doc = test::box_scenario();
  doc["controller"] = {{"type", "plugin"}, {"library", library}, {"params", {{"mode", "zero"}}}};
  return doc;
}

// A bare name is the scenario folder's file, as a mesh's is, never one that
// dlopen would search LD_LIBRARY_PATH and the system for: "libm.so.6" is not
// the system's libm.
TEST_F(InputIntegrityTest, ABareLibraryNameIsTheScenarioFoldersFileNeverTheSystems) {
  expect_error(with_library("libm.so.6"),
               {"controller.library", (dir_ / "libm.so.6").string(), "does not exist", "\"libm.so.6\""});
  fs::copy_file(COTRANSPORT_TEST_PLUGIN, dir_ / "libctl.so");
  EXPECT_EQ(load(with_library("libctl.so")).controller.library_path, (dir_ / "libctl.so").string());
}

// A scenario named without a folder ("s.json") still hands dlopen a path
// with a slash: "./libctl.so", the working folder's file.
TEST_F(InputIntegrityTest, AScenarioInTheWorkingFolderGivesTheLibraryAPathWithASlash) {
  fs::copy_file(COTRANSPORT_TEST_PLUGIN, dir_ / "libctl.so");
  write(with_library("libctl.so"));
  const fs::path before = fs::current_path();
  fs::current_path(dir_);
  const Scenario s = load_scenario("s.json");
  fs::current_path(before);
  EXPECT_EQ(s.controller.library_path, "./libctl.so");
}

// dlopen blocks for ever on a FIFO and fails on a folder, mid-command: the
// library must be a regular file when the scenario loads.
TEST_F(InputIntegrityTest, TheLibraryMustBeARegularFile) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo.so").c_str(), 0600), 0);
  expect_error(with_library("fifo.so"), {"controller.library", (dir_ / "fifo.so").string(), "not a regular file"});
  fs::create_directory(dir_ / "folder.so");
  expect_error(with_library("folder.so"), {"controller.library", (dir_ / "folder.so").string(), "not a regular file"});
  expect_error(with_library("missing.so"), {"controller.library", (dir_ / "missing.so").string(), "does not exist"});
  // A link to a regular file is that file.
  fs::create_symlink(COTRANSPORT_TEST_PLUGIN, dir_ / "link.so");
  EXPECT_NO_THROW(load(with_library("link.so")));
}

// Waypoints closer than one physics step would give a target velocity the
// steps cannot follow (1e-300 s apart: infinite): refused at the later
// waypoint's time. Each side of the step (0.002 s), and 0.3 − 0.2 with a
// step of 0.1 (0.1 less a rounding) is one step.
TEST_F(InputIntegrityTest, WaypointsCloserThanOneStepAreRefused) {
  const auto tour = [](double t1, double t2, double timestep) {
    json doc = test::box_scenario();
    doc["simulation"]["timestep"] = timestep;
    doc["simulation"]["output_rate"] = 1.0;
    doc["target"] = {{"waypoints",
                      {{{"time", 0.0}, {"position", {0, 0, 0}}},
                       {{"time", t1}, {"position", {1, 0, 0}}},
                       {{"time", t2}, {"position", {2, 0, 0}}}}}};
    return doc;
  };
  expect_error(tour(1e-300, 0.5, 0.002),
               {"target.waypoints[1].time", "at least simulation.timestep (0.002 s)", "waypoint's time (0.0)"});
  expect_error(tour(0.5, 0.5 + 0.0019, 0.002), {"target.waypoints[2].time", "simulation.timestep"});
  EXPECT_NO_THROW(load(tour(0.5, 0.502, 0.002)));
  EXPECT_NO_THROW(load(tour(0.2, 0.3, 0.1)));
}

// Limits at load (docs/scenario-format.md, "Limits"): 10000 waypoints and
// 1000 obstacles, each side.
TEST_F(InputIntegrityTest, WaypointAndObstacleCountsAreBounded) {
  const auto tour = [](std::size_t count) {
    json doc = test::box_scenario();
    json waypoints = json::array();
    for (std::size_t k = 0; k < count; ++k)
      waypoints.push_back({{"time", 0.01 * static_cast<double>(k)}, {"position", {0, 0, 0}}});
    doc["target"] = {{"waypoints", waypoints}};
    return doc;
  };
  EXPECT_NO_THROW(load(tour(10000)));
  expect_error(tour(10001), {"target.waypoints", "lists 10001 waypoints, more than 10000"});
  const auto field = [](std::size_t count) {
    json doc = test::box_scenario();
    doc["obstacles"] = json::array();
    for (std::size_t k = 0; k < count; ++k)
      doc["obstacles"].push_back(
          {{"shape", {{"type", "sphere"}, {"radius", 0.1}}}, {"position", {100.0 + static_cast<double>(k), 0.0, 0.0}}});
    return doc;
  };
  EXPECT_NO_THROW(load(field(1000)));
  expect_error(field(1001), {"obstacles", "lists 1001 obstacles, more than 1000"});
}

}  // namespace
}  // namespace cot
