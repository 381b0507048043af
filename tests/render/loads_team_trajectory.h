#pragma once
// The render tests' box team (box_team_trajectory.h) with gripper loads,
// made by hand: its grip points (robots 2 and 3 have no grip in the
// scenario: the nearest surface points), constant grip forces, and an
// internal force that rises and falls.

#include <cmath>

#include "tests/render/box_team_trajectory.h"

namespace cot::test {

// Each robot's grip force, constant (world, N): robots 0 and 1 push up and
// down, 2 and 3 sideways, so that every arrow leaves the payload's outline.
inline const std::vector<Vec3>& team_grip_forces() {
  static const std::vector<Vec3> forces = {{0.0, 0.0, 0.8}, {0.0, 0.0, -0.5}, {0.0, 0.6, 0.2}, {0.3, -0.4, 0.0}};
  return forces;
}

inline Trajectory with_loads(Trajectory trajectory) {
  LoadsSummary loads;
  loads.grip_points = {{0.6, 0.0, 0.0}, {-0.6, 0.0, 0.0}, {0.0, 0.4, 0.0}, {0.0, -0.4, 0.0}};
  for (const Vec3& f : team_grip_forces()) {
    RobotLoads robot;
    robot.peak_grip_force = f.norm();
    loads.robots.push_back(robot);
  }
  trajectory.summary.loads = loads;
  for (const double t : trajectory.t) {
    trajectory.grip_forces.push_back(team_grip_forces());
    trajectory.grip_moments.push_back(std::vector<Vec3>(4, Vec3::Zero()));
    trajectory.internal_force.push_back(0.4 + 0.3 * std::sin(0.3 * t));
  }
  return trajectory;
}

inline Trajectory loads_team_trajectory() { return with_loads(box_team_trajectory()); }

}  // namespace cot::test
