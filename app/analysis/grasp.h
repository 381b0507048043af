#pragma once
// The grasp of a team (docs/loads.md): how the grip forces make the wrench
// on the payload, and which part of them only squeezes it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

// Singular values of the grasp matrix (moment rows divided by the grip
// points' extent, so both kinds of row are in newtons) below this share of
// the largest count as zero: the same relative 1e-9 by which team_warnings
// calls robots collinear.
inline constexpr double kGraspRankThreshold = 1e-9;

// The 6×3N grasp matrix G of the grip points, moments about the payload's
// centre of mass O: the wrench on the payload is G·F for grip forces F
// stacked [F_1; …; F_N], with column block i = [I; [g_i − O]×]. Grip points
// are fixed in P, so G and the projector onto internal forces are built once
// in P.
class Grasp {
 public:
  Grasp(const std::vector<Vec3>& grip_points_P, const Vec3& payload_com_P);

  const Eigen::MatrixXd& matrix() const { return G_; }
  // 6 for a full grasp, 5 for grip points on one line (two robots), 3 for
  // one grip point.
  int rank() const { return rank_; }
  // "full rank", or "degenerate: …" and why.
  const std::string& case_text() const { return case_; }
  // F_int = (I − G⁺·G)·F, the part of F that G maps to no wrench, with G⁺
  // the Moore–Penrose pseudo-inverse; F and F_int stacked, in P.
  Eigen::VectorXd internal(const Eigen::VectorXd& forces_P) const;

 private:
  Eigen::MatrixXd G_;
  Eigen::MatrixXd internal_projector_;  // I − G⁺G, 3N×3N
  int rank_ = 0;
  std::string case_;
};

// [R_WPᵀ·F_1; …; R_WPᵀ·F_N]: world forces stacked in P, as Grasp takes them.
Eigen::VectorXd stacked_in_P(const Eigen::Matrix3d& R_WP, const std::vector<Vec3>& forces_W);

}  // namespace cot
