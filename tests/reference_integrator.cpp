#include "reference_integrator.h"

namespace cot::test {

namespace {

struct Derivative {
  Eigen::Vector3d dx, dv;
  Eigen::Vector4d dq;  // of q.coeffs() (x, y, z, w)
  Eigen::Vector3d dw;
};

Derivative derivative(const ReferenceTeam& team, const ReferenceState& s) {
  const Eigen::Matrix3d R = s.q.normalized().toRotationMatrix();
  Eigen::Vector3d force = Eigen::Vector3d::Zero(), torque = Eigen::Vector3d::Zero();
  for (const auto& r : team.r) {
    const Eigen::Vector3d x_i = s.x_c + R * r;
    const Eigen::Vector3d v_i = s.v_c + R * s.w.cross(r);
    const Eigen::Vector3d u = -team.kd * v_i - team.kp * (x_i - team.target);  // Eq. (4)
    force += u;
    torque += r.cross(R.transpose() * u);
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

}  // namespace

std::vector<ReferencePose> reference_payload_path(const ReferenceTeam& team, ReferenceState s, double dt,
                                                  int steps_per_sample, int samples) {
  std::vector<ReferencePose> path;
  for (int k = 0; k < samples; ++k) {
    path.push_back({s.x_c + s.q.normalized() * team.O_from_C, s.q.normalized()});
    for (int n = 0; n < steps_per_sample; ++n) {
      const Derivative k1 = derivative(team, s);
      const Derivative k2 = derivative(team, advanced(s, k1, dt / 2));
      const Derivative k3 = derivative(team, advanced(s, k2, dt / 2));
      const Derivative k4 = derivative(team, advanced(s, k3, dt));
      s.x_c += dt / 6 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
      s.v_c += dt / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
      s.q.coeffs() += dt / 6 * (k1.dq + 2 * k2.dq + 2 * k3.dq + k4.dq);
      s.q.normalize();
      s.w += dt / 6 * (k1.dw + 2 * k2.dw + 2 * k3.dw + k4.dw);
    }
  }
  return path;
}

}  // namespace cot::test
