#pragma once
// The fixed scene of the render tests and the benchmark, made by hand (no
// simulator): the MuJoCo comparison's scene, a box payload and four robot
// cubes.

#include <cmath>
#include <optional>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::test {

// A box payload (1.2 × 0.8 × 0.4 m) carried by four robots, two with arms,
// moving in a straight line from (2, 1.5, 1) to (0.05, 0, 0) while turning
// 60° about z, sampled at `frames` frames over `duration` seconds.
inline Trajectory box_team_trajectory(int frames = 61, double duration = 20.0) {
  Trajectory trajectory;
  trajectory.name = "box-team";
  trajectory.title = "Box, four robots";
  trajectory.target = Vec3::Zero();
  PayloadPart box;
  box.kind = PayloadPart::Kind::kBox;
  box.size = Vec3(1.2, 0.8, 0.4);
  trajectory.geometry.payload_parts = {box};
  trajectory.geometry.robot_size = 0.32;
  trajectory.geometry.robot_positions = {{0.96, 0.0, 0.0}, {-0.96, 0.0, 0.0}, {0.0, 0.66, 0.0}, {0.0, -0.66, 0.0}};
  trajectory.geometry.robot_grips = {Vec3(0.6, 0.0, 0.0), Vec3(-0.6, 0.0, 0.0), std::nullopt, std::nullopt};
  const Vec3 start(2.0, 1.5, 1.0), end(0.05, 0.0, 0.0);
  for (int k = 0; k < frames; ++k) {
    const double s = frames > 1 ? static_cast<double>(k) / (frames - 1) : 1.0;
    const double eased = 1.0 - (1.0 - s) * (1.0 - s);
    trajectory.t.push_back(duration * s);
    const Vec3 p = start + eased * (end - start);
    const Eigen::Quaterniond q(Eigen::AngleAxisd(eased * M_PI / 3.0, Vec3::UnitZ()));
    trajectory.payload_position.push_back(p);
    trajectory.payload_orientation.push_back(q);
    trajectory.payload_velocity.push_back(Vec3::Zero());
    trajectory.payload_angular_velocity.push_back(Vec3::Zero());
    std::vector<Vec3> robots;
    for (const auto& r : trajectory.geometry.robot_positions) robots.push_back(p + q * r);
    trajectory.robot_positions.push_back(robots);
    trajectory.robot_forces.push_back(std::vector<Vec3>(robots.size(), Vec3::Zero()));
    trajectory.lyapunov.push_back(0.0);
  }
  trajectory.summary.predicted_error = Vec3(0.05, 0.0, 0.0);
  trajectory.summary.predicted_error_norm = 0.05;
  trajectory.summary.final_error = end;
  trajectory.summary.final_error_norm = end.norm();
  return trajectory;
}

}  // namespace cot::test
