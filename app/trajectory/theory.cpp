#include "app/trajectory/theory.h"

#include <Eigen/SVD>
#include <cmath>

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

Settling assess_settling(const Trajectory& tr, const SettleRule& rule) {
  const std::size_t last = tr.frame_count() - 1;
  Vec3 centroid = Vec3::Zero();
  for (const auto& x : tr.robot_positions[last]) centroid += x;
  centroid /= static_cast<double>(tr.robot_count());
  const bool at_rest = tr.payload_velocity[last].norm() <= rule.speed &&
                       tr.payload_angular_velocity[last].norm() <= rule.angular_speed &&
                       (centroid - tr.target).norm() <= rule.centroid_error;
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
  const bool on_one_line = sv.size() < 2 || sv(1) <= 1e-9 * std::max(extent, 1e-300);
  if (on_one_line)
    return {"all " + std::to_string(robot_positions_P.size()) +
            " robots lie on one line: rotation about that line is undamped (Q of Eq. 20 is only "
            "semidefinite); the payload may never settle"};
  return {};
}

void summarize(Trajectory* tr, const SettleRule& rule) {
  Summary& s = tr->summary;
  const std::size_t last = tr->frame_count() - 1;
  const Eigen::Quaterniond& q = tr->payload_orientation[last];
  const Vec3 rho = rho_o(tr->geometry.robot_positions, tr->geometry.payload_com);
  s.final_error = tr->payload_position[last] - tr->target;
  s.final_error_norm = s.final_error.norm();
  s.predicted_error = predicted_error(q, rho, tr->robot_count());
  s.predicted_error_norm = rho.norm() / static_cast<double>(tr->robot_count());
  s.rho_o = rho;
  s.final_orientation = rpy_from_rotation(q.toRotationMatrix());
  const Settling settling = assess_settling(*tr, rule);
  s.settled = settling.settled;
  s.settling_time = settling.time;
  s.settle_rule = rule;
  s.warnings = team_warnings(tr->geometry.robot_positions);
}

}  // namespace cot
