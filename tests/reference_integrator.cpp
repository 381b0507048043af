#include "reference_integrator.h"

#include <algorithm>
#include <functional>

namespace cot::test {

namespace {

using Vec3 = Eigen::Vector3d;

struct Derivative {
  Vec3 dx, dv;
  Eigen::Vector4d dq;  // of q.coeffs() (x, y, z, w)
  Vec3 dw;
};

// Robot i's force in the payload frame, given the state and its attitude R.
using ForceLaw = std::function<Vec3(const ReferenceState&, const Eigen::Matrix3d& R, std::size_t i)>;
// The robots' pure torques, summed, in the payload frame (none: empty).
using TorqueLaw = std::function<Vec3(const ReferenceState&, const Eigen::Matrix3d& R)>;

Derivative derivative(const ReferenceTeam& team, const ReferenceState& s, const ForceLaw& force_P,
                      const TorqueLaw& torque_P) {
  const Eigen::Matrix3d R = s.q.normalized().toRotationMatrix();
  Vec3 force = Vec3::Zero(), torque = torque_P ? torque_P(s, R) : Vec3::Zero();
  for (std::size_t i = 0; i < team.r.size(); ++i) {
    const Vec3 f = force_P(s, R, i);
    force += R * f;
    torque += team.r[i].cross(f);
  }
  Derivative d;
  d.dx = s.v_c;
  d.dv = force / team.mass;                                      // Eq. (2)
  d.dw = team.J.ldlt().solve(torque - s.w.cross(team.J * s.w));  // Eq. (3)
  const Eigen::Quaterniond w_quat(0.0, s.w.x(), s.w.y(), s.w.z());
  d.dq = 0.5 * (s.q * w_quat).coeffs();  // q̇ = ½ q ⊗ ω
  return d;
}

ReferenceState advanced(const ReferenceState& s, const Derivative& d, double h) {
  ReferenceState out = s;
  out.x_c += h * d.dx;
  out.v_c += h * d.dv;
  out.q.coeffs() += h * d.dq;
  out.w += h * d.dw;
  return out;
}

void rk4_step(const ReferenceTeam& team, ReferenceState* s, double dt, const ForceLaw& law,
              const TorqueLaw& torques = {}) {
  const Derivative k1 = derivative(team, *s, law, torques);
  const Derivative k2 = derivative(team, advanced(*s, k1, dt / 2), law, torques);
  const Derivative k3 = derivative(team, advanced(*s, k2, dt / 2), law, torques);
  const Derivative k4 = derivative(team, advanced(*s, k3, dt), law, torques);
  s->x_c += dt / 6 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
  s->v_c += dt / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
  s->q.coeffs() += dt / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
  s->q.normalize();
  s->w += dt / 6 * (k1.dw + 2 * k2.dw + 2 * k3.dw + k4.dw);
}

ReferencePose pose(const ReferenceTeam& team, const ReferenceState& s) {
  return {s.x_c + s.q.normalized() * team.O_from_C, s.q.normalized()};
}

// Eq. (4), evaluated continuously at every RK4 stage.
ForceLaw pd_law(const ReferenceTeam& team) {
  return [&team](const ReferenceState& state, const Eigen::Matrix3d& R, std::size_t i) {
    const Vec3 x_i = state.x_c + R * team.r[i];
    const Vec3 v_i = state.v_c + R * state.w.cross(team.r[i]);
    return Vec3(R.transpose() * (-team.kd * v_i - team.kp * (x_i - team.target)));
  };
}

std::vector<ReferencePose> continuous_path(const ReferenceTeam& team, ReferenceState s, double dt, int steps_per_sample,
                                           int samples, const TorqueLaw& torques) {
  const ForceLaw pd = pd_law(team);
  std::vector<ReferencePose> path;
  for (int k = 0; k < samples; ++k) {
    path.push_back(pose(team, s));
    for (int n = 0; n < steps_per_sample; ++n) rk4_step(team, &s, dt, pd, torques);
  }
  return path;
}

}  // namespace

std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState s, double dt,
                                                  int steps_per_sample, int samples) {
  return continuous_path(team, s, dt, steps_per_sample, samples, {});
}

std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState s, double dt,
                                                  int steps_per_sample, int samples, const ReferenceAttitude& a) {
  const double n = static_cast<double>(team.r.size());
  const TorqueLaw attitude = [&](const ReferenceState& state, const Eigen::Matrix3d& R) {
    const Eigen::AngleAxisd error(a.R_des * R.transpose());
    const Vec3 tau_W = a.kr * error.angle() * error.axis() - a.kw * (R * state.w);
    return Vec3(R.transpose() * (n * tau_W));
  };
  return continuous_path(team, s, dt, steps_per_sample, samples, attitude);
}

std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState s, double dt,
                                                  int steps_per_sample, int samples, const ReferenceEffects& e) {
  const std::size_t n_robots = team.r.size();
  struct Sensed {
    std::vector<Vec3> x, v;
  };
  std::vector<Sensed> history;  // true robot states at every step start
  std::vector<Vec3> thrust_B(n_robots, Vec3::Zero());
  std::vector<Vec3> force_P(n_robots, Vec3::Zero());
  const ForceLaw held = [&](const ReferenceState&, const Eigen::Matrix3d&, std::size_t i) { return force_P[i]; };

  std::vector<ReferencePose> path;
  long long step = 0;
  for (int k = 0; k < samples; ++k) {
    path.push_back(pose(team, s));
    for (int n = 0; n < steps_per_sample; ++n, ++step) {
      const Eigen::Matrix3d R = s.q.normalized().toRotationMatrix();
      Sensed now;
      for (std::size_t i = 0; i < n_robots; ++i) {
        now.x.push_back(s.x_c + R * team.r[i]);
        now.v.push_back(s.v_c + R * s.w.cross(team.r[i]));
      }
      history.push_back(now);
      if (step % e.period_steps == 0) {
        const double t = static_cast<double>(step) * dt;
        const Sensed& seen = history[static_cast<std::size_t>(std::max<long long>(step - e.delay_steps, 0))];
        for (std::size_t i = 0; i < n_robots; ++i) {
          if (e.off_time[i] && t >= *e.off_time[i]) {
            thrust_B[i] = Vec3::Zero();
            continue;
          }
          const Vec3 u = -team.kd * seen.v[i] - team.kp * (seen.x[i] - team.target);
          thrust_B[i] = (R * e.R_PB[i]).transpose() * u;
          if (e.thrust_limit) thrust_B[i] = thrust_B[i].cwiseMax(-*e.thrust_limit).cwiseMin(*e.thrust_limit);
        }
      }
      for (std::size_t i = 0; i < n_robots; ++i) force_P[i] = e.R_PB[i] * thrust_B[i];
      rk4_step(team, &s, dt, held);
    }
  }
  return path;
}

}  // namespace cot::test
