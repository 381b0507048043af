#include "app/analysis/grasp.h"

#include <Eigen/SVD>
#include <algorithm>

namespace cot {

namespace {

Eigen::Matrix3d cross_matrix(const Vec3& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Eigen::VectorXd stacked_in_P(const Eigen::Matrix3d& R_WP, const std::vector<Vec3>& forces_W) {
  Eigen::VectorXd out(3 * static_cast<Eigen::Index>(forces_W.size()));
  for (std::size_t i = 0; i < forces_W.size(); ++i)
    out.segment<3>(3 * static_cast<Eigen::Index>(i)) = R_WP.transpose() * forces_W[i];
  return out;
}

Grasp::Grasp(const std::vector<Vec3>& grip_points_P, const Vec3& payload_com_P) {
  const auto n = static_cast<Eigen::Index>(grip_points_P.size());
  G_ = Eigen::MatrixXd::Zero(6, 3 * n);
  double extent = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 r = grip_points_P[i] - payload_com_P;
    G_.block<3, 3>(0, 3 * i).setIdentity();
    G_.block<3, 3>(3, 3 * i) = cross_matrix(r);
    extent = std::max(extent, r.norm());
  }
  // Scaling rows keeps G's row space, so G⁺G (the projector onto it) is the
  // same; it only makes the rank threshold independent of the unit of length.
  Eigen::MatrixXd scaled = G_;
  if (extent > 0.0) scaled.bottomRows(3) /= extent;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(scaled, Eigen::ComputeThinV);
  const Eigen::VectorXd& sigma = svd.singularValues();
  const double largest = sigma.size() ? sigma(0) : 0.0;
  rank_ = 0;
  while (rank_ < sigma.size() && sigma(rank_) > kGraspRankThreshold * largest) ++rank_;
  const Eigen::MatrixXd V = svd.matrixV().leftCols(rank_);
  internal_projector_ = Eigen::MatrixXd::Identity(3 * n, 3 * n) - V * V.transpose();
  if (rank_ == 6)
    case_ = "full rank";
  else if (n == 1)
    case_ = "degenerate: one grip point (every grip force moves the payload, none is internal)";
  else if (rank_ == 5)
    case_ = "degenerate: grip points on one line (no moment about that line; G+ is the pseudo-inverse of rank 5)";
  else
    case_ = "degenerate: all grip points at one point (no moment about it; G+ is the pseudo-inverse of rank " +
            std::to_string(rank_) + ")";
}

Eigen::VectorXd Grasp::internal(const Eigen::VectorXd& forces_P) const { return internal_projector_ * forces_P; }

}  // namespace cot
