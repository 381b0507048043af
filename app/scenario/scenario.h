#pragma once
// A scenario as loaded and validated: plain data, SI units.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/mass_properties.h"
#include "app/scenario/shapes.h"
#include "controllers/controller.h"

namespace cot {

struct PayloadSpec {
  Shape shape;
  double mass = 0.0;
  std::optional<Mat3> inertia;           // about O, payload frame
  Vec3 position = Vec3::Zero();          // payload frame origin, world
  Vec3 orientation = Vec3::Zero();       // roll, pitch, yaw
  Vec3 velocity = Vec3::Zero();          // of O, world frame
  Vec3 angular_velocity = Vec3::Zero();  // payload frame
};

struct RobotSpec {
  Vec3 position = Vec3::Zero();  // payload frame
  std::optional<Vec3> grip;      // payload frame
};

struct SimulationSpec {
  double duration = 0.0;
  double timestep = 1.0 / 240.0;
  // Extension (optional key `simulation.output_rate`): trajectory samples per
  // simulated second.
  double output_rate = 30.0;
};

struct ExpectSpec {
  double final_error_norm = 0.0;
  double tolerance = 0.0;
  std::optional<bool> settled;
  std::optional<double> settling_time_max;
};

struct Scenario {
  std::filesystem::path source;  // the file it came from
  std::string name;
  std::string title;
  PayloadSpec payload;
  double robot_mass = 0.0;
  double robot_size = 0.0;
  std::vector<RobotSpec> robots;
  controllers::ControllerConfig controller;
  Vec3 target = Vec3::Zero();
  SimulationSpec simulation;
  std::optional<ExpectSpec> expect;

  std::vector<Vec3> robot_positions() const;
};

// The payload's and the whole team's mass properties (robots as point masses).
MassProperties compute_mass_properties(const Scenario& scenario);

}  // namespace cot
