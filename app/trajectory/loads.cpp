#include "app/trajectory/loads.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>

#include "app/trajectory/theory.h"

namespace cot {

namespace {

Mat3 cross_matrix(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// [R_WPᵀ·F_1; …; R_WPᵀ·F_N]: world forces stacked in P, as Grasp takes them.
Eigen::VectorXd stacked_in_P(const Mat3& R_WP, const std::vector<Vec3>& forces_W) {
  Eigen::VectorXd out(3 * static_cast<Eigen::Index>(forces_W.size()));
  for (std::size_t i = 0; i < forces_W.size(); ++i)
    out.segment<3>(3 * static_cast<Eigen::Index>(i)) = R_WP.transpose() * forces_W[i];
  return out;
}

}  // namespace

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

std::size_t most_loaded(const LoadsSummary& loads) {
  std::size_t worst = 0;
  for (std::size_t i = 1; i < loads.robots.size(); ++i)
    if (loads.robots[i].peak_grip_force > loads.robots[worst].peak_grip_force) worst = i;
  return worst;
}

std::string robot_list(const std::vector<std::size_t>& robots) {
  std::string text;
  for (const auto i : robots) text += (text.empty() ? "" : ", ") + std::to_string(i);
  return text;
}

Eigen::VectorXd Grasp::internal(const Eigen::VectorXd& forces_P) const { return internal_projector_ * forces_P; }

GripLoads::GripLoads(double robot_mass, std::vector<Mat3> robot_inertia_P, std::vector<Vec3> grip_points_P,
                     const Vec3& payload_com_P)
    : robot_mass_(robot_mass),
      robot_inertia_P_(std::move(robot_inertia_P)),
      grip_points_P_(std::move(grip_points_P)),
      grasp_(grip_points_P_, payload_com_P) {}

void GripLoads::record(const BodyMotion& m, const std::vector<Vec3>& x, const std::vector<Vec3>& f,
                       Trajectory* tr) const {
  const std::size_t n = x.size();
  const Mat3 R = m.X_WP.linear();
  std::vector<Vec3> forces(n), moments(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 r = x[i] - m.x_C;
    const Vec3 a = m.a_C + m.alpha.cross(r) + m.omega.cross(m.omega.cross(r));
    forces[i] = f[i] - robot_mass_ * a;
    const Mat3 J = R * robot_inertia_P_[i] * R.transpose();
    moments[i] = (x[i] - m.X_WP * grip_points_P_[i]).cross(forces[i]) - (J * m.alpha + m.omega.cross(J * m.omega));
  }
  tr->internal_force.push_back(grasp_.internal(stacked_in_P(R, forces)).norm());
  tr->grip_forces.push_back(std::move(forces));
  tr->grip_moments.push_back(std::move(moments));
}

namespace {

// Allowance for reading the forces back from the file (1e-6 N decimals):
// F_i and f_i are each off by at most √3·5e-7 N, and the check takes three
// such vectors (F_i, and F_i − f_i for the m_r·a_i term).
constexpr double kForceRounding = 3e-6;

// Sensing noise moves each axis of a robot's force by at most 6σ (a miss
// per component has probability 2e-9).
constexpr double kNoiseSigmas = 6.0;

std::string steady_state_text(const Trajectory& tr, const SteadyStateInputs& in) {
  if (!in.stuck.empty())
    return "none: robot " + robot_list(in.stuck) + " is stuck and keeps pushing, so there is no equilibrium";
  if (in.active.empty()) return "none: every robot is off, so nothing holds the payload at rest";
  if (!in.binding.empty())
    return "none: the thrust limit of robot " + robot_list(in.binding) +
           " binds at the predicted equilibrium (see warnings), so it cannot hold F_i*";
  std::string text = "F_i* = -kp·R_final·(p_i - p_bar), p_bar the centroid of the ";
  text += in.active.size() < tr.robot_count() ? "active robots " + robot_list(in.active) + " (off robots: 0)"
                                              : "active robots";
  if (in.noisy) text += "; with sensing noise the last frame is one sample: the tolerance allows 6 sigma of it";
  return text;
}

}  // namespace

LoadsSummary summarize_loads(const Trajectory& tr, const LoadsModel& model, const SteadyStateInputs& in) {
  LoadsSummary s;
  s.grip_points = model.grip_points_P;
  s.grip_point_sources = model.grip_point_sources;
  const Grasp grasp(model.grip_points_P, tr.geometry.payload_com);
  s.grasp_rank = grasp.rank();
  s.grasp_case = grasp.case_text();
  const std::size_t n = tr.robot_count(), last = tr.frame_count() - 1;
  s.robots.resize(n);
  std::size_t peak = 0;  // the frame of the peak internal force
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    for (std::size_t i = 0; i < n; ++i) {
      RobotLoads& r = s.robots[i];
      const double force = tr.grip_forces[k][i].norm(), moment = tr.grip_moments[k][i].norm();
      if (force > r.peak_grip_force) {
        r.peak_grip_force = force;
        r.peak_grip_force_time = tr.t[k];
      }
      if (moment > r.peak_grip_moment) {
        r.peak_grip_moment = moment;
        r.peak_grip_moment_time = tr.t[k];
      }
    }
    if (tr.internal_force[k] > s.peak_internal_force) {
      s.peak_internal_force = tr.internal_force[k];
      s.peak_internal_force_time = tr.t[k];
      peak = k;
    }
  }
  s.final_internal_force = tr.internal_force[last];

  // Shares at the peak frame: F_int again there.
  const Eigen::VectorXd internal =
      grasp.internal(stacked_in_P(tr.payload_orientation[peak].toRotationMatrix(), tr.grip_forces[peak]));
  const double total = internal.squaredNorm();

  s.steady_state = steady_state_text(tr, in);
  const bool predicted = in.stuck.empty() && !in.active.empty() && in.binding.empty();
  Vec3 centroid = Vec3::Zero();
  for (const auto i : in.active) centroid += tr.geometry.robot_positions[i];
  if (predicted) centroid /= static_cast<double>(in.active.size());
  const Mat3 R_final = tr.payload_orientation[last].toRotationMatrix();
  // docs/loads.md, "Steady state": at the last frame of a settled run
  // |f_i − F_i*| ≤ kp·(c + v_i·lag) + kd·v_i with v_i = s + w·|p_i − O|
  // bounding the robot's speed, and F_i − f_i = −m_r·a_i is in the frames.
  // A noisy run's rule bounds the mean |ω| by kNoisyAngularSpeedFactor·w;
  // its speeds are held to the same factor, its centroid to position_band.
  const double speed_factor = in.noisy ? kNoisyAngularSpeedFactor : 1.0;
  const double centroid_error = in.noisy ? in.rule.position_band : in.rule.centroid_error;
  for (std::size_t i = 0; i < n; ++i) {
    RobotLoads& r = s.robots[i];
    r.final_grip_force = tr.grip_forces[last][i];
    r.internal_share = total > 0.0 ? internal.segment<3>(3 * static_cast<Eigen::Index>(i)).squaredNorm() / total : 0.0;
    if (!predicted) continue;
    const bool active = std::find(in.active.begin(), in.active.end(), i) != in.active.end();
    const Vec3& p = tr.geometry.robot_positions[i];
    r.predicted_grip_force = active ? Vec3(-in.kp * (R_final * (p - centroid))) : Vec3::Zero();
    const double v = speed_factor * (in.rule.speed + in.rule.angular_speed * (p - tr.geometry.payload_com).norm());
    const double inertial = (tr.grip_forces[last][i] - tr.robot_forces[last][i]).norm();
    r.steady_state_tolerance = in.kp * (centroid_error + v * in.lag) + in.kd * v + inertial +
                               kNoiseSigmas * std::sqrt(3.0) * in.force_noise + kForceRounding;
  }
  return s;
}

}  // namespace cot
