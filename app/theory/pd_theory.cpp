#include "app/theory/pd_theory.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "app/analysis/grasp.h"
#include "app/analysis/robot_states.h"
#include "app/analysis/settling.h"
#include "app/theory/steady_state.h"

namespace cot {

Vec3 predicted_error(const Eigen::Quaterniond& final_orientation, const Vec3& rho, std::size_t robot_count) {
  return -(final_orientation * rho) / static_cast<double>(robot_count);
}

double lyapunov_pd(double kp, std::size_t robot_count, const Vec3& sum_robot_offsets, double mass,
                   const Vec3& com_velocity, const Vec3& angular_velocity_P, const Mat3& J_C) {
  return kp / (2.0 * static_cast<double>(robot_count)) * sum_robot_offsets.squaredNorm() +
         0.5 * mass * com_velocity.squaredNorm() + 0.5 * angular_velocity_P.dot(J_C * angular_velocity_P);
}

std::vector<std::string> team_warnings(const std::vector<Vec3>& robot_positions_P) {
  if (robot_positions_P.size() == 1)
    return {
        "one robot: rotation about any axis through the robot is undamped (Q of Eq. 20 is only "
        "semidefinite); the payload may never settle"};
  Eigen::MatrixXd spread(3, robot_positions_P.size() - 1);
  double extent = 0.0;
  for (std::size_t i = 1; i < robot_positions_P.size(); ++i) {
    spread.col(i - 1) = robot_positions_P[i] - robot_positions_P[0];
    extent = std::max(extent, spread.col(i - 1).norm());
  }
  const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(spread).singularValues();
  const bool on_one_line = sv.size() < 2 || sv(1) <= kGraspRankThreshold * std::max(extent, 1e-300);
  if (on_one_line)
    return {"all " + std::to_string(robot_positions_P.size()) +
            " robots lie on one line: rotation about that line is undamped (Q of Eq. 20 is only "
            "semidefinite); the payload may never settle"};
  return {};
}

DecayTimes slowest_decay(const std::vector<Vec3>& robots_C, const Mat3& R_WP, double mass, const Mat3& J_C, double kp,
                         double kd) {
  // State z = (δe, δθ, v, ω) about the equilibrium e* = −S/N, all in the
  // world frame, with a_i the robots' offsets from C and S = Σ a_i:
  //   m·v̇ = −N·kp·δe + kp·[S]×·δθ − N·kd·v + kd·[S]×·ω
  //   J·ω̇ = −kp·[S]×·δe + (kp/N)·[S]×[S]×·δθ − kd·[S]×·v − kd·M·ω,
  // M = Σ (|a_i|²·I − a_i·a_iᵀ): linearizing Σ u_i and Σ a_i × u_i of Eq. (4).
  const double n = static_cast<double>(robots_C.size());
  Vec3 S = Vec3::Zero();
  Mat3 M = Mat3::Zero();
  double extent = 0.0;
  for (const auto& p : robots_C) {
    const Vec3 a = R_WP * p;
    S += a;
    M += a.squaredNorm() * Mat3::Identity() - a * a.transpose();
    extent = std::max(extent, a.norm());
  }
  const Mat3 J = R_WP * J_C * R_WP.transpose();
  const Mat3 J_inv = J.inverse();
  Mat3 Sx;
  Sx << 0, -S.z(), S.y(), S.z(), 0, -S.x(), -S.y(), S.x(), 0;
  const Mat3 I = Mat3::Identity();
  Eigen::Matrix<double, 12, 12> A = Eigen::Matrix<double, 12, 12>::Zero();
  A.block<3, 3>(0, 6) = I;
  A.block<3, 3>(3, 9) = I;
  A.block<3, 3>(6, 0) = -n * kp / mass * I;
  A.block<3, 3>(6, 3) = kp / mass * Sx;
  A.block<3, 3>(6, 6) = -n * kd / mass * I;
  A.block<3, 3>(6, 9) = kd / mass * Sx;
  A.block<3, 3>(9, 0) = -kp * J_inv * Sx;
  A.block<3, 3>(9, 3) = kp / n * J_inv * Sx * Sx;
  A.block<3, 3>(9, 6) = -kd * J_inv * Sx;
  A.block<3, 3>(9, 9) = -kd * J_inv * M;

  const Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> eigen(A);
  const Eigen::Matrix<std::complex<double>, 12, 1> lambda = eigen.eigenvalues();
  const Eigen::Matrix<std::complex<double>, 12, 12> vectors = eigen.eigenvectors();
  double scale = 0.0;
  for (int k = 0; k < 12; ++k) scale = std::max(scale, std::abs(lambda(k)));
  DecayTimes slowest;
  const double length = std::max(extent, 1e-9);
  for (int k = 0; k < 12; ++k) {
    if (std::abs(lambda(k)) <= 1e-9 * scale) continue;  // the neutral attitude modes
    const auto v = vectors.col(k);
    // Angles count as lengths at the team's size, so the split does not depend on units.
    const double translation = v.segment<3>(0).norm() + v.segment<3>(6).norm();
    const double rotation = length * (v.segment<3>(3).norm() + v.segment<3>(9).norm());
    const double decay = lambda(k).real() < 0.0 ? -1.0 / lambda(k).real() : HUGE_VAL;
    double& slot = rotation > translation ? slowest.rotation : slowest.translation;
    slot = std::max(slot, decay);
  }
  return slowest;
}

namespace {

std::string seconds_text(double seconds) {
  if (!std::isfinite(seconds)) return "never (undamped)";
  char buffer[64];
  if (seconds < 600.0)
    std::snprintf(buffer, sizeof buffer, "%.3g s", seconds);
  else if (seconds < 3.0 * 86400.0)
    std::snprintf(buffer, sizeof buffer, "%.3g h", seconds / 3600.0);
  else
    std::snprintf(buffer, sizeof buffer, "%.3g days", seconds / 86400.0);
  return buffer;
}

const char* kAxisNames[] = {"x", "y", "z"};

// At the predicted equilibrium robot i holds u_i* = −kp·R*·(p_i − p̄_A), in
// its own frame −kp·R_PBᵀ·(p_i − p̄_A) whatever the attitude R*.
struct BindingLimit {
  std::size_t robot;
  int axis;
  double need;  // N, |u_i*| along that axis
};
std::vector<BindingLimit> binding_thrust_limits(const std::vector<std::size_t>& active, const TeamGeometry& g,
                                                double kp) {
  std::vector<BindingLimit> binding;
  if (!g.thrust_limit || active.empty()) return binding;
  Vec3 centroid = Vec3::Zero();
  for (const auto i : active) centroid += g.robot_positions[i];
  centroid /= static_cast<double>(active.size());
  for (const auto i : active) {
    const Vec3 need = -kp * (g.robot_orientations[i].conjugate() * (g.robot_positions[i] - centroid));
    for (int a = 0; a < 3; ++a)
      if (std::abs(need[a]) > (*g.thrust_limit)[a]) binding.push_back({i, a, std::abs(need[a])});
  }
  return binding;
}

std::string thrust_limit_warning(const BindingLimit& b, const TeamGeometry& g) {
  char buffer[300];
  std::snprintf(buffer, sizeof buffer,
                "robot %zu must hold %.4g N along its own %s axis at the predicted equilibrium, above its thrust "
                "limit of %.4g N: the prediction is not guaranteed",
                b.robot, b.need, kAxisNames[b.axis], (*g.thrust_limit)[b.axis]);
  return buffer;
}

std::string prediction_text(const Trajectory& tr, const std::vector<std::size_t>& active,
                            const std::vector<std::size_t>& stuck, bool noisy) {
  std::string text;
  if (!stuck.empty())
    text = "none: robot " + robot_list(stuck) + " is stuck and keeps pushing, so there is no equilibrium to predict";
  else if (active.empty())
    text = "none: every robot is off, so nothing drives the payload; it drifts";
  else if (active.size() < tr.robot_count())
    text = "active robots " + robot_list(active) + ": e_o* = -R*·rho_A/|A| (Eq. 23 over the robots still pushing)";
  else
    text = "all robots: e_o* = -(1/N)·R*·rho_o (Eq. 23)";
  if (noisy && stuck.empty() && !active.empty())
    text += "; with sensing noise there is no exact equilibrium: compare the final window's mean (effects.noise)";
  return text;
}

// V (Eq. 16) of every frame from the recorded state, over the robots active
// at that frame; null (NaN) once none is.
std::vector<double> lyapunov_series(const Trajectory& tr, const TeamModel& model, double kp) {
  std::vector<double> V(tr.frame_count());
  const Vec3 OC_P = model.com - tr.geometry.payload_com;
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    Vec3 offsets = Vec3::Zero();
    std::size_t count = 0;
    for (std::size_t i = 0; i < tr.robot_count(); ++i) {
      if (!active_at(tr, k, i)) continue;
      offsets += tr.robot_positions[k][i] - tr.reference_at(k);
      ++count;
    }
    if (count == 0) {
      V[k] = std::nan("");
      continue;
    }
    const Eigen::Matrix3d R = tr.payload_orientation[k].toRotationMatrix();
    const Vec3& w_P = tr.payload_angular_velocity[k];
    const Vec3 v_C = tr.payload_velocity[k] + (R * w_P).cross(R * OC_P);
    V[k] = lyapunov_pd(kp, count, offsets, model.mass, v_C, w_P, model.inertia);
  }
  return V;
}

// The PD law's theory. `torques_damp_rotation`: the law adds pd-attitude's
// torques, which stiffen and damp every rotation, so neither a team on one
// line nor the PD loop's linearized decay times say anything about it; its
// equilibrium and loads are the PD law's (docs/controllers.md).
class PdTheory final : public LawTheory {
 public:
  explicit PdTheory(bool torques_damp_rotation) : torques_damp_rotation_(torques_damp_rotation) {}
  void predict(const TeamModel& model, Trajectory* trajectory) const override;

 private:
  bool torques_damp_rotation_;
};

void PdTheory::predict(const TeamModel& model, Trajectory* tr) const {
  const double kp = model.controller.gain("kp"), kd = model.controller.gain("kd");
  Summary& s = tr->summary;
  const std::size_t last = tr->frame_count() - 1;
  const Eigen::Quaterniond& q = tr->payload_orientation[last];
  const TeamGeometry& g = tr->geometry;
  tr->lyapunov = lyapunov_series(*tr, model, kp);

  // The theory counts the robots that still push: `off` ones drop out, and
  // a `stuck` one leaves no equilibrium to predict.
  const auto [active, stuck] = final_states(*tr);
  std::vector<Vec3> active_P;
  for (const auto i : active) active_P.push_back(g.robot_positions[i]);

  s.has_prediction = stuck.empty() && !active.empty();
  const std::vector<Vec3>& counted = s.has_prediction ? active_P : g.robot_positions;
  const Vec3 rho = rho_o(counted, g.payload_com);
  s.predicted_error = predicted_error(q, rho, counted.size());
  s.predicted_error_norm = rho.norm() / static_cast<double>(counted.size());
  s.rho_o = rho;
  const bool noisy = judged_noisy(s);
  if (s.effects) s.effects->prediction = prediction_text(*tr, active, stuck, noisy);

  s.warnings = torques_damp_rotation_ ? std::vector<std::string>{}
                                      : team_warnings(active_P.empty() ? g.robot_positions : active_P);
  const bool degenerate = !s.warnings.empty();
  s.warning_codes.assign(s.warnings.size(), kDegenerateTeamCode);
  const std::vector<BindingLimit> binding = binding_thrust_limits(active, g, kp);
  for (const auto& b : binding) {
    s.warnings.push_back(thrust_limit_warning(b, g));
    s.warning_codes.push_back(kThrustLimitBindingCode);
  }
  if (active.size() >= 2 && !degenerate && !torques_damp_rotation_) {
    std::vector<Vec3> from_C;
    for (const auto& p : active_P) from_C.push_back(p - model.com);
    const DecayTimes decay = slowest_decay(from_C, q.toRotationMatrix(), model.mass, model.inertia, kp, kd);
    for (const auto& [what, seconds] : {std::pair{"rotation", decay.rotation}, {"translation", decay.translation}}) {
      if (seconds <= model.duration) continue;
      s.warnings.push_back(std::string("slow to settle: the team's slowest ") + what + " mode decays with a time " +
                           "constant of " + seconds_text(seconds) + " (the closed loop linearized about the " +
                           "equilibrium), longer than the run (" + seconds_text(model.duration) + ")");
      s.warning_codes.push_back(kSlowToSettleCode);
    }
  }

  // At constant velocity the forces cancel when the centroid trails r(t) by
  // kd·v/kp; pd-tracking's feed-forward leaves none (docs/controllers.md).
  if (s.tracking) s.tracking->predicted_lag = model.controller.type == "pd" ? kd * s.tracking->speed / kp : 0.0;
  // pd-attitude's torques vanish only at R* = ΔR_d·R_WP(0).
  if (s.attitude && torques_damp_rotation_) s.attitude->predicted_final_error = 0.0;

  if (!s.loads) return;
  SteadyStateInputs inputs{kp,
                           kd,
                           active,
                           stuck,
                           {},
                           std::hypot(kp * model.position_noise, kd * model.velocity_noise),
                           model.control_lag,
                           s.settle_rule,
                           noisy};
  for (const auto& b : binding)
    if (inputs.binding.empty() || inputs.binding.back() != b.robot) inputs.binding.push_back(b.robot);
  predict_steady_state(*tr, inputs, &*s.loads);
}

}  // namespace

const LawTheory& pd_theory() {
  static const PdTheory theory(false);
  return theory;
}

const LawTheory& pd_attitude_theory() {
  static const PdTheory theory(true);
  return theory;
}

}  // namespace cot
