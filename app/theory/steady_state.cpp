#include "app/theory/steady_state.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "app/analysis/robot_states.h"
#include "app/analysis/settling.h"

namespace cot {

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

void predict_steady_state(const Trajectory& tr, const SteadyStateInputs& in, LoadsSummary* loads) {
  loads->steady_state = steady_state_text(tr, in);
  const bool predicted = in.stuck.empty() && !in.active.empty() && in.binding.empty();
  if (!predicted) return;
  const std::size_t last = tr.frame_count() - 1;
  Vec3 centroid = Vec3::Zero();
  for (const auto i : in.active) centroid += tr.geometry.robot_positions[i];
  centroid /= static_cast<double>(in.active.size());
  const Eigen::Matrix3d R_final = tr.payload_orientation[last].toRotationMatrix();
  // docs/loads.md, "Steady state": at the last frame of a settled run
  // |f_i − F_i*| ≤ kp·(c + v_i·lag) + kd·v_i with v_i = s + w·|p_i − O|
  // bounding the robot's speed, and F_i − f_i = −m_r·a_i is in the frames.
  // A noisy run's rule bounds the mean |ω| by kNoisyAngularSpeedFactor·w;
  // its speeds are held to the same factor, its centroid to position_band.
  const double speed_factor = in.noisy ? kNoisyAngularSpeedFactor : 1.0;
  const double centroid_error = in.noisy ? in.rule.position_band : in.rule.centroid_error;
  for (std::size_t i = 0; i < tr.robot_count(); ++i) {
    RobotLoads& r = loads->robots[i];
    const bool active = std::find(in.active.begin(), in.active.end(), i) != in.active.end();
    const Vec3& p = tr.geometry.robot_positions[i];
    r.predicted_grip_force = active ? Vec3(-in.kp * (R_final * (p - centroid))) : Vec3::Zero();
    const double v = speed_factor * (in.rule.speed + in.rule.angular_speed * (p - tr.geometry.payload_com).norm());
    const double inertial = (tr.grip_forces[last][i] - tr.robot_forces[last][i]).norm();
    r.steady_state_tolerance = in.kp * (centroid_error + v * in.lag) + in.kd * v + inertial +
                               kNoiseSigmas * std::sqrt(3.0) * in.force_noise + kForceRounding;
  }
}

}  // namespace cot
