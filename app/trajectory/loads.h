#pragma once
// Grip loads (docs/loads.md): what each gripper carries and how hard the
// team squeezes the payload. The step loop gives each recorded frame the
// body's motion; everything here is in the payload frame P or the world W.

#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

using Mat3 = Eigen::Matrix3d;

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

// The body's motion at one instant, world frame: what physics/ reports.
struct BodyMotion {
  Eigen::Isometry3d X_WP = Eigen::Isometry3d::Identity();
  Vec3 x_C = Vec3::Zero();    // whole body's centre of mass
  Vec3 a_C = Vec3::Zero();    // its acceleration under the applied forces
  Vec3 alpha = Vec3::Zero();  // angular acceleration
  Vec3 omega = Vec3::Zero();  // angular velocity
};

// Per-frame grip loads of one team. For robot i (point mass m_r at x_i, own
// inertia J_i about x_i, thrust f_i at x_i, grip point g_i):
//   a_i = a_C + α × (x_i − x_C) + ω × (ω × (x_i − x_C))
//   F_i = f_i − m_r·a_i
//   M_i = (x_i − g_i) × F_i − (J_i·α + ω × J_i·ω)
class GripLoads {
 public:
  // `robot_inertia_P`: J_i about each robot's centre in P's axes (zero for
  // point robots).
  GripLoads(double robot_mass, std::vector<Mat3> robot_inertia_P, std::vector<Vec3> grip_points_P,
            const Vec3& payload_com_P);

  // Appends one frame of grip_forces, grip_moments and internal_force to
  // `trajectory`, for robots at x (world) applying f (world).
  void record(const BodyMotion& motion, const std::vector<Vec3>& x, const std::vector<Vec3>& f,
              Trajectory* trajectory) const;

 private:
  double robot_mass_;
  std::vector<Mat3> robot_inertia_P_;
  std::vector<Vec3> grip_points_P_;
  Grasp grasp_;
};

// The robot with the largest peak |F_i| (the first of equals; 0 for no robots).
std::size_t most_loaded(const LoadsSummary& loads);

// Robot indices as text, "0, 2, 3", for messages.
std::string robot_list(const std::vector<std::size_t>& robots);

// Where the robots hold the payload: what summarize_loads needs beyond the
// frames (it builds their Grasp again for the rank, the case and the shares).
struct LoadsModel {
  std::vector<Vec3> grip_points_P;
  std::vector<std::string> grip_point_sources;  // "scenario" or "nearest surface point"
};

// Why the steady state is or is not predicted, from the team at the end.
struct SteadyStateInputs {
  double kp = 0.0;
  double kd = 0.0;
  std::vector<std::size_t> active;  // robots pushing at the last frame
  std::vector<std::size_t> stuck;
  std::vector<std::size_t> binding;  // active robots whose thrust limit binds at the equilibrium
  // σ of each axis of a robot's force from sensing noise,
  // sqrt(kp²·σ_p² + kd²·σ_v²); 0 without noise.
  double force_noise = 0.0;
  double lag = 0.0;  // s: the sensing delay plus the control period
  SettleRule rule;
  bool noisy = false;
};

// The loads summary from the recorded frames (so a reader can check the
// peaks from the file) and the steady-state prediction with its tolerance
// (docs/loads.md, "Steady state").
LoadsSummary summarize_loads(const Trajectory& trajectory, const LoadsModel& model, const SteadyStateInputs& inputs);

}  // namespace cot
