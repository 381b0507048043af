#include "app/scenario/scenario.h"

#include <cmath>

#include "app/common/rotation.h"

namespace cot {

std::vector<Vec3> Scenario::robot_positions() const {
  std::vector<Vec3> out;
  for (const auto& r : robots) out.push_back(r.position);
  return out;
}

const char* fault_mode_name(FaultMode mode) { return mode == FaultMode::kOff ? "off" : "stuck"; }

long long Scenario::sensing_delay_steps() const {
  return sensing ? std::llround(sensing->delay / simulation.timestep) : 0;
}

long long Scenario::control_period_steps() const {
  return control_rate ? std::llround(1.0 / (*control_rate * simulation.timestep)) : 1;
}

Mat3 Scenario::robot_rotation(std::size_t i) const {
  const auto& rpy = robots.at(i).orientation;
  return rpy ? rotation_from_rpy(*rpy) : Mat3::Identity();
}

Mat3 Scenario::robot_inertia_P(std::size_t i) const {
  Vec3 moments = Vec3::Zero();
  switch (robot_inertia.kind) {
    case RobotInertia::Kind::kPoint:
      return Mat3::Zero();
    case RobotInertia::Kind::kCube:
      // A uniform solid cube of edge s: m·s²/6 about every axis through its centre.
      moments = Vec3::Constant(robot_mass * robot_size * robot_size / 6.0);
      break;
    case RobotInertia::Kind::kMoments:
      moments = robot_inertia.moments;
      break;
  }
  const Mat3 R = robot_rotation(i);
  return R * moments.asDiagonal() * R.transpose();
}

Eigen::Isometry3d obstacle_pose(const ObstacleSpec& obstacle) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation_from_rpy(obstacle.orientation);
  X.translation() = obstacle.position;
  return X;
}

MassProperties compute_mass_properties(const Scenario& s) {
  std::vector<Mat3> robot_inertias;
  if (s.robot_inertia.kind != RobotInertia::Kind::kPoint)
    for (std::size_t i = 0; i < s.robots.size(); ++i) robot_inertias.push_back(s.robot_inertia_P(i));
  return compute_mass_properties(s.payload.shape, s.payload.mass, s.payload.inertia, s.robot_mass, s.robot_positions(),
                                 robot_inertias);
}

}  // namespace cot
