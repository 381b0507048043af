#include "app/analysis/grip_loads.h"

namespace cot {

GripLoads::GripLoads(double robot_mass, std::vector<Mat3> robot_inertia_P, LoadsModel grips, const Vec3& payload_com_P)
    : robot_mass_(robot_mass),
      robot_inertia_P_(std::move(robot_inertia_P)),
      grips_(std::move(grips)),
      grasp_(grips_.grip_points_P, payload_com_P) {}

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
    moments[i] =
        (x[i] - m.X_WP * grips_.grip_points_P[i]).cross(forces[i]) - (J * m.alpha + m.omega.cross(J * m.omega));
  }
  tr->internal_force.push_back(grasp_.internal(stacked_in_P(R, forces)).norm());
  tr->grip_forces.push_back(std::move(forces));
  tr->grip_moments.push_back(std::move(moments));
}

std::size_t most_loaded(const LoadsSummary& loads) {
  std::size_t worst = 0;
  for (std::size_t i = 1; i < loads.robots.size(); ++i)
    if (loads.robots[i].peak_grip_force > loads.robots[worst].peak_grip_force) worst = i;
  return worst;
}

LoadsSummary measure_loads(const Trajectory& tr, const GripLoads& loads) {
  LoadsSummary s;
  s.grip_points = loads.grips().grip_points_P;
  s.grip_point_sources = loads.grips().grip_point_sources;
  s.grasp_rank = loads.grasp().rank();
  s.grasp_case = loads.grasp().case_text();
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
      loads.grasp().internal(stacked_in_P(tr.payload_orientation[peak].toRotationMatrix(), tr.grip_forces[peak]));
  const double total = internal.squaredNorm();
  for (std::size_t i = 0; i < n; ++i) {
    RobotLoads& r = s.robots[i];
    r.final_grip_force = tr.grip_forces[last][i];
    r.internal_share = total > 0.0 ? internal.segment<3>(3 * static_cast<Eigen::Index>(i)).squaredNorm() / total : 0.0;
  }
  return s;
}

}  // namespace cot
