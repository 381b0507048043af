#include "app/trajectory/theory.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>

#include "app/common/rotation.h"

namespace cot {

Vec3 rho_o(const std::vector<Vec3>& robot_positions_P, const Vec3& payload_com_P) {
  Vec3 sum = Vec3::Zero();
  for (const auto& p : robot_positions_P) sum += p - payload_com_P;
  return sum;
}

Vec3 predicted_error(const Eigen::Quaterniond& final_orientation, const Vec3& rho, std::size_t robot_count) {
  return -(final_orientation * rho) / static_cast<double>(robot_count);
}

double lyapunov_pd(double kp, std::size_t robot_count, const Vec3& sum_robot_offsets, double mass,
                   const Vec3& com_velocity, const Vec3& angular_velocity_P, const Mat3& J_C) {
  return kp / (2.0 * static_cast<double>(robot_count)) * sum_robot_offsets.squaredNorm() +
         0.5 * mass * com_velocity.squaredNorm() + 0.5 * angular_velocity_P.dot(J_C * angular_velocity_P);
}

namespace {

// Robots still pushing at frame k (all, for a run without effects).
bool active_at(const Trajectory& tr, std::size_t k, std::size_t i) {
  return tr.robot_states.empty() || tr.robot_states[k][i] == 0;
}

// The centroid of the robots active at frame k; empty when none is.
std::optional<Vec3> active_centroid(const Trajectory& tr, std::size_t k) {
  Vec3 sum = Vec3::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < tr.robot_count(); ++i) {
    if (!active_at(tr, k, i)) continue;
    sum += tr.robot_positions[k][i];
    ++count;
  }
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

}  // namespace

Settling assess_settling(const Trajectory& tr, const SettleRule& rule) {
  const std::size_t last = tr.frame_count() - 1;
  const std::optional<Vec3> centroid = active_centroid(tr, last);
  const bool at_rest = tr.payload_velocity[last].norm() <= rule.speed &&
                       tr.payload_angular_velocity[last].norm() <= rule.angular_speed && centroid &&
                       (*centroid - tr.target).norm() <= rule.centroid_error;
  if (!at_rest) return {};

  const Vec3& final_position = tr.payload_position[last];
  const Eigen::Quaterniond& final_orientation = tr.payload_orientation[last];
  std::size_t first_inside = last;
  while (first_inside > 0) {
    const std::size_t k = first_inside - 1;
    const bool inside = (tr.payload_position[k] - final_position).norm() <= rule.position_band &&
                        tr.payload_orientation[k].angularDistance(final_orientation) <= rule.angle_band;
    if (!inside) break;
    first_inside = k;
  }
  return {true, tr.t[first_inside]};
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

Settling assess_noisy_settling(const Trajectory& tr, const SettleRule& rule, NoiseStatistics* stats) {
  const std::size_t last = tr.frame_count() - 1;
  const double end = tr.t[last];
  const double start = end - kNoiseWindowShare * (end - tr.t.front());
  std::size_t first = last;
  while (first > 0 && tr.t[first - 1] >= start) --first;
  const std::size_t count = last - first + 1;
  const std::size_t middle = first + count / 2;

  Vec3 mean = Vec3::Zero(), halves[2] = {Vec3::Zero(), Vec3::Zero()};
  double angular_speed = 0.0;
  Vec3 centroid = Vec3::Zero();
  std::size_t centroid_frames = 0;
  for (std::size_t k = first; k <= last; ++k) {
    const Vec3 e = tr.payload_position[k] - tr.target;
    const int h = k < middle ? 0 : 1;
    mean += e;
    halves[h] += e;
    angular_speed += tr.payload_angular_velocity[k].norm();
    if (const auto c = active_centroid(tr, k)) {
      centroid += *c;
      ++centroid_frames;
    }
  }
  mean /= static_cast<double>(count);
  Vec3 variance = Vec3::Zero();
  for (std::size_t k = first; k <= last; ++k) variance += (tr.payload_position[k] - tr.target - mean).cwiseAbs2();
  variance /= static_cast<double>(std::max<std::size_t>(count - 1, 1));
  double norm_mean = 0.0, norm_variance = 0.0;
  for (std::size_t k = first; k <= last; ++k) norm_mean += (tr.payload_position[k] - tr.target).norm();
  norm_mean /= static_cast<double>(count);
  for (std::size_t k = first; k <= last; ++k)
    norm_variance += std::pow((tr.payload_position[k] - tr.target).norm() - norm_mean, 2);
  norm_variance /= static_cast<double>(std::max<std::size_t>(count - 1, 1));
  *stats = {tr.t[first], end, mean, mean.norm(), variance.cwiseSqrt(), std::sqrt(norm_variance)};

  if (count < 4 || centroid_frames == 0) return {};
  const double n0 = static_cast<double>(middle - first), n1 = static_cast<double>(last + 1 - middle);
  const bool steady = (halves[0] / n0 - halves[1] / n1).norm() <= rule.position_band &&
                      angular_speed / static_cast<double>(count) <= kNoisyAngularSpeedFactor * rule.angular_speed &&
                      (centroid / static_cast<double>(centroid_frames) - tr.target).norm() <= rule.position_band;
  if (!steady) return {};
  const double band = std::max(rule.position_band, 4.0 * stats->error_std.norm());
  std::size_t first_inside = last;
  while (first_inside > 0 && (tr.payload_position[first_inside - 1] - tr.target - mean).norm() <= band) --first_inside;
  return {true, tr.t[first_inside]};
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
std::vector<double> lyapunov_series(const Trajectory& tr, const TeamModel& model) {
  std::vector<double> V(tr.frame_count());
  const Vec3 OC_P = model.com - tr.geometry.payload_com;
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    Vec3 offsets = Vec3::Zero();
    std::size_t count = 0;
    for (std::size_t i = 0; i < tr.robot_count(); ++i) {
      if (!active_at(tr, k, i)) continue;
      offsets += tr.robot_positions[k][i] - tr.target;
      ++count;
    }
    if (count == 0) {
      V[k] = std::nan("");
      continue;
    }
    const Eigen::Matrix3d R = tr.payload_orientation[k].toRotationMatrix();
    const Vec3& w_P = tr.payload_angular_velocity[k];
    const Vec3 v_C = tr.payload_velocity[k] + (R * w_P).cross(R * OC_P);
    V[k] = lyapunov_pd(model.kp, count, offsets, model.mass, v_C, w_P, model.inertia);
  }
  return V;
}

}  // namespace

void summarize(Trajectory* tr, const SettleRule& rule, const TeamModel& model) {
  Summary& s = tr->summary;
  const std::size_t last = tr->frame_count() - 1;
  const Eigen::Quaterniond& q = tr->payload_orientation[last];
  const TeamGeometry& g = tr->geometry;
  tr->lyapunov = lyapunov_series(*tr, model);

  // The theory counts the robots that still push: `off` ones drop out, and
  // a `stuck` one leaves no equilibrium to predict.
  std::vector<std::size_t> active;
  std::vector<std::size_t> stuck;
  for (std::size_t i = 0; i < tr->robot_count(); ++i) {
    if (active_at(*tr, last, i))
      active.push_back(i);
    else if (tr->robot_states[last][i] == static_cast<std::uint8_t>(RobotState::kStuck))
      stuck.push_back(i);
  }
  std::vector<Vec3> active_P;
  for (const auto i : active) active_P.push_back(g.robot_positions[i]);

  s.final_error = tr->payload_position[last] - tr->target;
  s.final_error_norm = s.final_error.norm();
  s.has_prediction = stuck.empty() && !active.empty();
  const std::vector<Vec3>& counted = s.has_prediction ? active_P : g.robot_positions;
  const Vec3 rho = rho_o(counted, g.payload_com);
  s.predicted_error = predicted_error(q, rho, counted.size());
  s.predicted_error_norm = rho.norm() / static_cast<double>(counted.size());
  s.rho_o = rho;
  s.final_orientation = rpy_from_rotation(q.toRotationMatrix());
  s.settle_rule = rule;
  s.effects = model.effects;
  const bool noisy = s.effects && std::find(s.effects->in_force.begin(), s.effects->in_force.end(), "sensing_noise") !=
                                      s.effects->in_force.end();
  if (s.effects) s.effects->prediction = prediction_text(*tr, active, stuck, noisy);

  Settling settling;
  if (noisy) {
    NoiseStatistics statistics;
    settling = assess_noisy_settling(*tr, rule, &statistics);
    if (s.effects) s.effects->noise = statistics;
  } else {
    settling = assess_settling(*tr, rule);
  }
  s.settled = settling.settled;
  s.settling_time = settling.time;

  s.warnings = team_warnings(active_P.empty() ? g.robot_positions : active_P);
  const bool degenerate = !s.warnings.empty();
  s.warning_codes.assign(s.warnings.size(), kDegenerateTeamCode);
  const std::vector<BindingLimit> binding = binding_thrust_limits(active, g, model.kp);
  for (const auto& b : binding) {
    s.warnings.push_back(thrust_limit_warning(b, g));
    s.warning_codes.push_back(kThrustLimitBindingCode);
  }
  if (active.size() >= 2 && !degenerate) {
    std::vector<Vec3> from_C;
    for (const auto& p : active_P) from_C.push_back(p - model.com);
    const DecayTimes decay = slowest_decay(from_C, q.toRotationMatrix(), model.mass, model.inertia, model.kp, model.kd);
    for (const auto& [what, seconds] : {std::pair{"rotation", decay.rotation}, {"translation", decay.translation}}) {
      if (seconds <= model.duration) continue;
      s.warnings.push_back(std::string("slow to settle: the team's slowest ") + what + " mode decays with a time " +
                           "constant of " + seconds_text(seconds) + " (the closed loop linearized about the " +
                           "equilibrium), longer than the run (" + seconds_text(model.duration) + ")");
      s.warning_codes.push_back(kSlowToSettleCode);
    }
  }

  if (tr->grip_forces.empty()) return;
  SteadyStateInputs inputs{model.kp, model.kd, active, stuck, {}, model.force_noise, model.control_lag, rule, noisy};
  for (const auto& b : binding)
    if (inputs.binding.empty() || inputs.binding.back() != b.robot) inputs.binding.push_back(b.robot);
  s.loads = summarize_loads(*tr, model.loads, inputs);
}

}  // namespace cot
