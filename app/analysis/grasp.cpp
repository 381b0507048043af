#include "app/analysis/grasp.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

namespace cot {

Eigen::VectorXd stacked_in_P(const Eigen::Matrix3d& R_WP, const std::vector<Vec3>& forces_W) {
  Eigen::VectorXd out(3 * static_cast<Eigen::Index>(forces_W.size()));
  for (std::size_t i = 0; i < forces_W.size(); ++i)
    out.segment<3>(3 * static_cast<Eigen::Index>(i)) = R_WP.transpose() * forces_W[i];
  return out;
}

Grasp::Grasp(const std::vector<Vec3>& grip_points_P, const Vec3& payload_com_P) {
  const std::size_t n = grip_points_P.size();
  Vec3 centroid = Vec3::Zero();
  double extent = 0.0;  // max |g_i − O|
  for (const auto& g : grip_points_P) {
    centroid += g;
    extent = std::max(extent, (g - payload_com_P).norm());
  }
  centroid /= static_cast<double>(std::max<std::size_t>(n, 1));
  Eigen::Matrix<double, 3, Eigen::Dynamic> spread(3, static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    offsets_.push_back(grip_points_P[i] - centroid);
    spread.col(static_cast<Eigen::Index>(i)) = offsets_.back();
  }
  // The spread's singular values σ_k (left singular vectors u_k) give M's
  // eigenpairs: M·u_k = (Σ_j σ_j² − σ_k²)·u_k, the sum of the other two σ²,
  // with no cancellation. G's singular values are √N (three times) and
  // those of M^½ over the moment rows' scale, so the threshold is relative
  // to √N·extent. The spread's rank is 0 (one point), 1 (one line) or more.
  const Eigen::JacobiSVD<Eigen::Matrix<double, 3, Eigen::Dynamic>> svd(spread, Eigen::ComputeFullU);
  const Eigen::VectorXd& sigma = svd.singularValues();  // min(3, N) of them
  const double threshold = kGraspRankThreshold * std::sqrt(static_cast<double>(n)) * extent;
  int spread_rank = 0;
  while (spread_rank < sigma.size() && sigma(spread_rank) > threshold) ++spread_rank;
  // Singular values under the threshold count as zero, in M⁺ as in the rank.
  Vec3 kept = Vec3::Zero();
  for (int k = 0; k < spread_rank; ++k) kept(k) = sigma(k) * sigma(k);
  const double total = kept.sum();
  for (int k = 0; k < 3; ++k) {
    const double eigenvalue = total - kept(k);
    if (eigenvalue > 0.0 && spread_rank > 0)
      M_pinv_ += svd.matrixU().col(k) * svd.matrixU().col(k).transpose() / eigenvalue;
  }
  rank_ = spread_rank >= 2 ? 6 : spread_rank == 1 ? 5 : 3;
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

Eigen::VectorXd Grasp::internal(const Eigen::VectorXd& forces_P) const {
  const auto n = static_cast<Eigen::Index>(offsets_.size());
  Vec3 mean = Vec3::Zero(), moment = Vec3::Zero();
  for (Eigen::Index i = 0; i < n; ++i) {
    const Vec3 f = forces_P.segment<3>(3 * i);
    mean += f;
    moment += offsets_[i].cross(f);
  }
  mean /= static_cast<double>(std::max<Eigen::Index>(n, 1));
  const Vec3 omega = M_pinv_ * moment;
  Eigen::VectorXd out(3 * n);
  for (Eigen::Index i = 0; i < n; ++i)
    out.segment<3>(3 * i) = forces_P.segment<3>(3 * i) - mean - omega.cross(offsets_[i]);
  return out;
}

}  // namespace cot
