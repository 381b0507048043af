#pragma once
// The render tests' box team (box_team_trajectory.h) with robot effects,
// made by hand. Each robot pushes outwards (constant world forces): robot 0
// clipped until kFaultTime, then stuck; robot 1 within its limit; robot 2
// clipped throughout; robot 3 pushes nothing and is off from kFaultTime.
// Robots 0 and 3 face the camera early in the run, so their cubes show.

#include <cstdint>

#include "tests/render/box_team_trajectory.h"

namespace cot::test {

inline constexpr double kFaultTime = 2.0;

inline const std::vector<Vec3>& effects_team_forces() {
  static const std::vector<Vec3> forces = {{0.8, 0.0, 0.0}, {-0.6, 0.0, 0.0}, {0.0, 0.8, 0.0}, Vec3::Zero()};
  return forces;
}

inline Trajectory effects_team_trajectory() {
  Trajectory trajectory = box_team_trajectory();  // 61 frames over 20 s
  trajectory.name = "effects-team";
  trajectory.geometry.thrust_limit = Vec3(0.7, 0.7, 0.7);
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    const bool failed = trajectory.t[k] >= kFaultTime - 1e-9;
    const auto stuck = static_cast<std::uint8_t>(failed ? RobotState::kStuck : RobotState::kActive);
    const auto off = static_cast<std::uint8_t>(failed ? RobotState::kOff : RobotState::kActive);
    trajectory.robot_forces[k] = effects_team_forces();
    trajectory.robot_commanded_forces.push_back(effects_team_forces());
    trajectory.robot_states.push_back({stuck, 0, 0, off});
    trajectory.robot_clipped.push_back({static_cast<std::uint8_t>(failed ? 0 : 1), 0, 1, 0});
  }
  EffectsSummary effects;
  effects.in_force = {"thrust_limit", "faults"};
  effects.prediction = "none: robot 0 is stuck and keeps pushing, so there is no equilibrium to predict";
  effects.faults = {{0, "stuck", kFaultTime, kFaultTime}, {3, "off", kFaultTime, kFaultTime}};
  effects.robots.assign(4, RobotThrust{});
  trajectory.summary.effects = effects;
  trajectory.summary.has_prediction = false;
  return trajectory;
}

}  // namespace cot::test
