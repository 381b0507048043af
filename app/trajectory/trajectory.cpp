#include "app/trajectory/trajectory.h"

namespace cot {

Eigen::Isometry3d Trajectory::payload_pose(std::size_t k) const {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = payload_orientation[k].toRotationMatrix();
  X_WP.translation() = payload_position[k] - X_WP.linear() * geometry.payload_com;
  return X_WP;
}

Vec3 rho_o(const std::vector<Vec3>& robot_positions_P, const Vec3& payload_com_P) {
  Vec3 sum = Vec3::Zero();
  for (const auto& p : robot_positions_P) sum += p - payload_com_P;
  return sum;
}

}  // namespace cot
