#include "app/theory/pd_theory.h"

#include <Eigen/Eigenvalues>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <unsupported/Eigen/MatrixFunctions>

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

namespace {

using ClosedLoop = Eigen::Matrix<double, 12, 12>;

// The team's offsets from C in the world frame, as the linearized loop sees them.
struct WorldTeam {
  std::vector<Vec3> offsets;  // a_i = R_WP·p_i
  Vec3 sum = Vec3::Zero();    // S = Σ a_i
  double extent = 0.0;        // the largest |a_i|
};

WorldTeam world_team(const std::vector<Vec3>& robots_C, const Mat3& R_WP) {
  WorldTeam team;
  for (const auto& p : robots_C) {
    team.offsets.push_back(R_WP * p);
    team.sum += team.offsets.back();
    team.extent = std::max(team.extent, team.offsets.back().norm());
  }
  return team;
}

Mat3 cross_matrix(const Vec3& v) {
  Mat3 m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// State z = (δe, δθ, v, ω) about the equilibrium e* = −S/N, all in the
// world frame, with a_i the robots' offsets from C and S = Σ a_i:
//   m·v̇ = −N·kp·δe + kp·[S]×·δθ − N·kd·v + kd·[S]×·ω
//   J·ω̇ = −kp·[S]×·δe + (kp/N)·[S]×[S]×·δθ − kd·[S]×·v − kd·M·ω,
// M = Σ (|a_i|²·I − a_i·a_iᵀ): linearizing Σ u_i and Σ a_i × u_i of Eq. (4).
ClosedLoop closed_loop(const WorldTeam& team, const Mat3& R_WP, double mass, const Mat3& J_C, double kp, double kd) {
  const double n = static_cast<double>(team.offsets.size());
  Mat3 M = Mat3::Zero();
  for (const auto& a : team.offsets) M += a.squaredNorm() * Mat3::Identity() - a * a.transpose();
  const Mat3 J = R_WP * J_C * R_WP.transpose();
  const Mat3 J_inv = J.inverse();
  const Mat3 Sx = cross_matrix(team.sum);
  const Mat3 I = Mat3::Identity();
  ClosedLoop A = ClosedLoop::Zero();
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
  return A;
}

}  // namespace

DecayTimes slowest_decay(const std::vector<Vec3>& robots_C, const Mat3& R_WP, double mass, const Mat3& J_C, double kp,
                         double kd) {
  const WorldTeam team = world_team(robots_C, R_WP);
  const ClosedLoop A = closed_loop(team, R_WP, mass, J_C, kp, kd);
  const Eigen::EigenSolver<Eigen::Matrix<double, 12, 12>> eigen(A);
  const Eigen::Matrix<std::complex<double>, 12, 1> lambda = eigen.eigenvalues();
  const Eigen::Matrix<std::complex<double>, 12, 12> vectors = eigen.eigenvectors();
  double scale = 0.0;
  for (int k = 0; k < 12; ++k) scale = std::max(scale, std::abs(lambda(k)));
  DecayTimes slowest;
  const double length = std::max(team.extent, 1e-9);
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

LinearMotion linearized_motion(const std::vector<Vec3>& robots_C, const Mat3& R_WP, double mass, const Mat3& J_C,
                               double kp, double kd, const LinearMotion& start, double elapsed) {
  const WorldTeam team = world_team(robots_C, R_WP);
  const ClosedLoop A = closed_loop(team, R_WP, mass, J_C, kp, kd);
  // Starting at the attitude the loop is linearized about (δθ = 0), the
  // centroid's offset C + S/N − x_d is δe.
  Eigen::Matrix<double, 12, 1> z = Eigen::Matrix<double, 12, 1>::Zero();
  z.segment<3>(0) = start.centroid_offset;
  z.segment<3>(6) = start.com_velocity;
  z.segment<3>(9) = start.angular_velocity;
  const Eigen::Matrix<double, 12, 1> end = (A * elapsed).exp() * z;
  const Vec3 centre = team.sum / static_cast<double>(team.offsets.size());
  return {end.segment<3>(0) + Vec3(end.segment<3>(3)).cross(centre), end.segment<3>(6), end.segment<3>(9)};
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

// The first frame from which the reference stays at rest: frame 0 for a
// fixed target, else the first at or after the last waypoint; none when the
// reference still moves at the run's end.
std::optional<std::size_t> rest_frame(const Trajectory& tr) {
  if (!tr.reference) return 0;
  const double from = tr.reference->waypoints.back().time;
  for (std::size_t k = 0; k < tr.frame_count(); ++k)
    if (tr.t[k] >= from) return k;
  return std::nullopt;
}

std::string three_digits(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3g", x);
  return buffer;
}

// The slowest modes may decay faster than the run lasts and still leave the
// run unsettled: from the state at the reference's rest frame, the
// linearized loop predicts the state at the run's end, which the settling
// rule's at-rest thresholds (docs/trajectory-format.md, "Settling") judge as
// they judge the run. The warning names the first threshold missed and the
// slowest mode of its kind (translation for the centroid and the speed,
// rotation for ω); none where the prediction settles.
std::optional<std::string> unsettled_forecast(const Trajectory& tr, const TeamModel& model,
                                              const std::vector<std::size_t>& active, const std::vector<Vec3>& from_C,
                                              const DecayTimes& decay, bool noisy) {
  const std::optional<std::size_t> k = rest_frame(tr);
  if (!k) return std::nullopt;
  const Mat3 R_start = tr.payload_orientation[*k].toRotationMatrix();
  const Mat3 R_end = tr.payload_orientation.back().toRotationMatrix();
  const Vec3 OC_P = model.com - tr.geometry.payload_com;
  LinearMotion start;
  for (const auto i : active) start.centroid_offset += tr.robot_positions[*k][i];
  start.centroid_offset = start.centroid_offset / static_cast<double>(active.size()) - tr.reference_at(*k);
  start.angular_velocity = R_start * tr.payload_angular_velocity[*k];
  start.com_velocity = tr.payload_velocity[*k] + start.angular_velocity.cross(R_start * OC_P);
  const double elapsed = tr.t.back() - tr.t[*k];
  const LinearMotion end = linearized_motion(from_C, R_end, model.mass, model.inertia, model.controller.gain("kp"),
                                             model.controller.gain("kd"), start, elapsed);
  // The noisy rule judges means over the final window (settling.h): the
  // centroid within the position band and |ω| within a wider bound, and no speed.
  const SettleRule& rule = tr.summary.settle_rule;
  const double centroid_limit = noisy ? rule.position_band : rule.centroid_error;
  const double angular_limit = noisy ? kNoisyAngularSpeedFactor * rule.angular_speed : rule.angular_speed;
  const double speed = (end.com_velocity - end.angular_velocity.cross(R_end * OC_P)).norm();
  const auto warning = [&](const char* what, double value, double limit, const char* unit, const char* mode,
                           double seconds) {
    return std::string("slow to settle: the closed loop linearized about the equilibrium, started from the state at ") +
           "t = " + three_digits(tr.t[*k]) + " s, still has " + what + " " + three_digits(value) + " " + unit +
           " at the run's end (" + seconds_text(tr.t.back()) + "), above the settling rule's " + three_digits(limit) +
           " " + unit + "; the team's slowest " + mode + " mode decays with a time constant of " +
           seconds_text(seconds);
  };
  if (end.centroid_offset.norm() > centroid_limit)
    return warning("the robots' centroid off the target by", end.centroid_offset.norm(), centroid_limit, "m",
                   "translation", decay.translation);
  if (!noisy && speed > rule.speed)
    return warning("the payload moving at", speed, rule.speed, "m/s", "translation", decay.translation);
  if (end.angular_velocity.norm() > angular_limit)
    return warning("the payload turning at", end.angular_velocity.norm(), angular_limit, "rad/s", "rotation",
                   decay.rotation);
  return std::nullopt;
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
    bool slow = false;
    for (const auto& [what, seconds] : {std::pair{"rotation", decay.rotation}, {"translation", decay.translation}}) {
      if (seconds <= model.duration) continue;
      s.warnings.push_back(std::string("slow to settle: the team's slowest ") + what + " mode decays with a time " +
                           "constant of " + seconds_text(seconds) + " (the closed loop linearized about the " +
                           "equilibrium), longer than the run (" + seconds_text(model.duration) + ")");
      s.warning_codes.push_back(kSlowToSettleCode);
      slow = true;
    }
    if (!slow)
      if (auto warning = unsettled_forecast(*tr, model, active, from_C, decay, noisy)) {
        s.warnings.push_back(std::move(*warning));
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
