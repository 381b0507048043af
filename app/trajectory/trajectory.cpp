#include "app/trajectory/trajectory.h"

namespace cot {

Eigen::Isometry3d Trajectory::payload_pose(std::size_t k) const {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  X_WP.linear() = payload_orientation[k].toRotationMatrix();
  X_WP.translation() = payload_position[k] - X_WP.linear() * geometry.payload_com;
  return X_WP;
}

}  // namespace cot
