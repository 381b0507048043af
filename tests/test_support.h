#pragma once
// Shared helpers for the core tests: where the data is, and scenario
// documents built in code.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "eigen_assertions.h"

namespace cot::test {

inline std::filesystem::path source_dir() { return COTRANSPORT_SOURCE_DIR; }
inline std::filesystem::path scenarios_dir() { return source_dir() / "assets" / "scenarios"; }

// A small valid scenario document: a box with three robots, kp 0.5, kd 5.
inline nlohmann::json box_scenario() {
  return nlohmann::json::parse(R"({
    "format": "cotransport.scenario/1",
    "name": "test-box",
    "payload": {"shape": {"type": "box", "size": [1.2, 0.8, 0.4]}, "mass": 20.0,
                "position": [2.0, 1.5, 1.0], "orientation": [0.3, 0.2, 0.1]},
    "robot": {"mass": 9.58, "size": 0.32},
    "robots": [{"position": [0.84, 0.2, 0.0]}, {"position": [-0.84, 0.0, 0.0]},
               {"position": [0.3, 0.64, 0.1]}],
    "controller": {"type": "pd", "kp": 0.5, "kd": 5.0},
    "target": [0.0, 0.0, 0.0],
    "simulation": {"duration": 1.0, "timestep": 0.002}
  })");
}

}  // namespace cot::test
