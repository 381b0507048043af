#pragma once
// A scenario as loaded and validated: plain data, SI units.

#include <cstdint>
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
  // The robot's frame B_i relative to P, roll, pitch, yaw; [0, 0, 0] when
  // absent (kept optional so that a file without it echoes as it was).
  std::optional<Vec3> orientation;
};

// Robot effects (docs/scenario-format.md, "Robot effects"): every one is off
// when its key is absent, and the run is then the paper's ideal model.
struct RobotInertia {
  enum class Kind { kPoint, kCube, kMoments };
  Kind kind = Kind::kPoint;
  Vec3 moments = Vec3::Zero();  // kMoments: principal moments about the robot centre, robot frame
};

struct SensingSpec {
  double position_noise = 0.0;  // σ per axis, m
  double velocity_noise = 0.0;  // σ per axis, m/s
  double delay = 0.0;           // s, a whole number of physics steps
  std::uint64_t seed = 0;
  // m: the robot senses the obstacles whose surface lies within it
  // (docs/obstacles.md); absent: it senses none.
  std::optional<double> range;
};

enum class FaultMode { kOff, kStuck };
// "off" or "stuck", as scenario and trajectory files write it.
const char* fault_mode_name(FaultMode mode);

struct FaultSpec {
  std::size_t robot = 0;  // index into Scenario::robots
  double time = 0.0;      // s; acts from the first control update at or after it
  FaultMode mode = FaultMode::kOff;
};

// A static obstacle fixed in the world (docs/obstacles.md). A mesh stands
// for its convex hull.
struct ObstacleSpec {
  std::string name;  // the run-name rule; default "obstacle-<index>"
  PrimitiveShape shape;
  Vec3 position = Vec3::Zero();     // the shape's frame origin, world
  Vec3 orientation = Vec3::Zero();  // roll, pitch, yaw, world
};

// The effective coefficients of a contact between the body and an obstacle.
struct ContactSpec {
  double restitution = 0.0;  // e in [0, 1]
  double friction = 0.5;     // Coulomb μ >= 0
};

// The per-robot safety stage (docs/obstacles.md, "Safety stage"): a
// second-order control barrier function on the robot's distance to each
// obstacle point it senses.
struct SafetySpec {
  double clearance = 0.0;  // m
  double rate = 0.0;       // 1/s
  double mass = 0.0;       // kg the stage assumes its force moves (default robot.mass)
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
  std::optional<double> max_grip_force;      // N, bound on every robot's peak |F_i|
  std::optional<double> max_internal_force;  // N, bound on the peak ‖F_int‖
  std::optional<std::string> outcome;         // with obstacles: "reached", "blocked" or "moving"
};

struct Scenario {
  std::filesystem::path source;  // the file it came from
  std::string name;
  std::string title;
  PayloadSpec payload;
  double robot_mass = 0.0;
  double robot_size = 0.0;
  RobotInertia robot_inertia;
  std::optional<Vec3> thrust_limit;  // N along the robot's own x, y, z
  std::optional<SensingSpec> sensing;
  std::vector<RobotSpec> robots;
  controllers::ControllerConfig controller;
  std::optional<double> control_rate;  // Hz; absent: every physics step
  std::vector<FaultSpec> faults;
  Vec3 target = Vec3::Zero();
  SimulationSpec simulation;
  std::optional<ExpectSpec> expect;
  std::vector<ObstacleSpec> obstacles;
  // Absent: the defaults of ContactSpec (echoed only when the file has it).
  std::optional<ContactSpec> contact;
  std::optional<SafetySpec> safety;

  std::vector<Vec3> robot_positions() const;
  // Physics steps from one control update to the next: 1/control_rate in
  // steps (the loader has checked it is a whole number), 1 without a rate.
  long long control_period_steps() const;
  // Physics steps a robot's sensing lags behind (a whole number, checked by
  // the loader), 0 without sensing.
  long long sensing_delay_steps() const;
  // R_PB_i: robot i's frame in the payload frame.
  Mat3 robot_rotation(std::size_t i) const;
  // Robot i's own inertia about its centre, in the payload frame's axes
  // (zero for point robots).
  Mat3 robot_inertia_P(std::size_t i) const;
  // The robots' sensing range, if they sense obstacles.
  std::optional<double> sensing_range() const { return sensing ? sensing->range : std::nullopt; }
};

// Pose of an obstacle's shape frame in the world.
Eigen::Isometry3d obstacle_pose(const ObstacleSpec& obstacle);

// The payload's and the whole team's mass properties (robots as point masses
// plus, with `robot.inertia`, their own inertia about their centres).
MassProperties compute_mass_properties(const Scenario& scenario);

}  // namespace cot
