#pragma once
// The shared reference r(t) every robot knows (docs/scenario-format.md,
// "Targets"): a fixed target, or waypoints with linear or step
// interpolation. r(t) is the desired position x_d, its velocity ẋ_d, the
// payload's desired rotation ΔR_d from its attitude at t = 0 (applied on the
// left, in the world frame: R_des = ΔR_d·R_WP(0)) and that rotation's
// angular velocity ω_d (world).

#include <Eigen/Geometry>
#include <optional>
#include <vector>

namespace cot {

struct ReferenceState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();            // x_d, world
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();            // ẋ_d, world
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();  // ΔR_d
  Eigen::Vector3d angular_velocity = Eigen::Vector3d::Zero();    // ω_d, world
};

struct Waypoint {
  double time = 0.0;  // s
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  // [roll, pitch, yaw] of ΔR_d as the file gives it; absent: the previous
  // waypoint's (the first's: none). Kept optional so the echo is the file's.
  std::optional<Eigen::Vector3d> rotation;
};

enum class Interpolation { kLinear, kStep };
// "linear" or "step", as scenario and trajectory files write it.
const char* interpolation_name(Interpolation interpolation);

// Waypoints in strictly increasing time (the loader checks it).
class ReferencePath {
 public:
  // @pre at least one waypoint, times strictly increasing.
  ReferencePath(std::vector<Waypoint> waypoints, Interpolation interpolation);

  // r(t). `linear`: position linear and rotation by slerp between
  // waypoints, with their derivatives; `step`: each waypoint holds from its
  // time, derivatives zero. Before the first waypoint, the first; from the
  // last on, the last at rest. At a waypoint's own time the segment that
  // starts there applies.
  ReferenceState at(double t) const;

  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  Interpolation interpolation() const { return interpolation_; }
  // Some waypoint gives a rotation.
  bool rotates() const;

 private:
  std::vector<Waypoint> waypoints_;
  std::vector<Eigen::Quaterniond> rotations_;  // resolved ΔR_d at each waypoint
  Interpolation interpolation_;
};

// A fixed target: at x_d, at rest, no rotation.
ReferenceState fixed_reference(const Eigen::Vector3d& target);

}  // namespace cot
