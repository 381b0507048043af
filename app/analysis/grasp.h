#pragma once
// The grasp of a team (docs/loads.md): how the grip forces make the wrench
// on the payload, and which part of them only squeezes it.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

// Singular values of the grip points' spread below this share of
// √N·max |g_i − O| count as zero (docs/loads.md, "Computing it"): the same
// relative 1e-9 by which team_warnings calls robots collinear.
inline constexpr double kGraspRankThreshold = 1e-9;

// The grasp of the grip points g_i, moments about the payload's centre of
// mass O: the wrench on the payload is G·F for grip forces F stacked
// [F_1; …; F_N], G the 6×3N grasp matrix with column block i =
// [I; [g_i − O]×]. Neither G nor anything 3N×3N is formed: G's row space is
// that of the blocks [I; [d_i]×] with d_i = g_i − ḡ the grip points about
// their centroid, whose 6×6 Gram matrix is diag(N·I, M) with
// M = Σ(|d_i|²·I − d_i·d_iᵀ), so the rank and the projector come from the
// 3×N spread [d_1 … d_N] and a 3×3 M⁺, in O(N) time and memory. Grip
// points are fixed in P, so this is built once per run, in P.
class Grasp {
 public:
  Grasp(const std::vector<Vec3>& grip_points_P, const Vec3& payload_com_P);

  // 6 for a full grasp, 5 for grip points on one line (two robots), 3 for
  // one grip point or all at one point.
  int rank() const { return rank_; }
  // "full rank", or "degenerate: …" and why.
  const std::string& case_text() const { return case_; }
  // F_int = (I − G⁺·G)·F, the part of F that G maps to no wrench, with G⁺
  // the Moore–Penrose pseudo-inverse; F and F_int stacked, in P. Computed as
  // F_int,i = F_i − F̄ − ω × d_i, F̄ the mean grip force and
  // ω = M⁺·Σ d_j × F_j: F less the rigid-motion field that fits it best.
  Eigen::VectorXd internal(const Eigen::VectorXd& forces_P) const;

 private:
  std::vector<Vec3> offsets_;  // d_i = g_i − ḡ, in P
  Eigen::Matrix3d M_pinv_ = Eigen::Matrix3d::Zero();
  int rank_ = 0;
  std::string case_;
};

// [R_WPᵀ·F_1; …; R_WPᵀ·F_N]: world forces stacked in P, as Grasp takes them.
Eigen::VectorXd stacked_in_P(const Eigen::Matrix3d& R_WP, const std::vector<Vec3>& forces_W);

}  // namespace cot
