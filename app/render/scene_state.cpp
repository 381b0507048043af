#include "app/render/scene_state.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace cot::render {
namespace {

// Farthest distance from the part frame origin of any point of the part.
double part_radius(const PayloadPart& part) {
  switch (part.kind) {
    case PayloadPart::Kind::kBox:
      return 0.5 * part.size.norm();
    case PayloadPart::Kind::kSphere:
      return part.radius;
    case PayloadPart::Kind::kCylinder:
      return std::hypot(part.radius, 0.5 * part.length);
    case PayloadPart::Kind::kMesh: {
      double radius = 0.0;
      for (const auto& v : part.vertices) radius = std::max(radius, v.norm());
      return radius;
    }
  }
  return 0.0;
}

// Whether the same obstacle and part touch among `contacts`: a contact that
// was in force the frame before has not just begun.
bool touching(const std::vector<ContactRecord>& contacts, const ContactRecord& c) {
  return std::any_of(contacts.begin(), contacts.end(),
                     [&](const ContactRecord& o) { return o.obstacle == c.obstacle && o.part == c.part; });
}

}  // namespace

SceneState sample_scene(const Trajectory& trajectory, double time) {
  const std::size_t count = trajectory.frame_count();
  if (count == 0) throw std::invalid_argument("trajectory '" + trajectory.name + "' has no frames");
  const auto& t = trajectory.t;
  const double clamped = std::clamp(time, t.front(), t.back());
  // First frame strictly after `clamped`; the sample lies between it and the one before.
  const std::size_t after = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), clamped) - t.begin());
  const std::size_t k1 = std::min(after, count - 1);
  const std::size_t k0 = after == 0 ? 0 : after - 1;
  const double span = t[k1] - t[k0];
  const double s = span > 0.0 ? (clamped - t[k0]) / span : 0.0;

  SceneState state;
  state.time = clamped;
  state.path_frames = after;
  state.p_WO = (1.0 - s) * trajectory.payload_position[k0] + s * trajectory.payload_position[k1];
  const Eigen::Quaterniond q = trajectory.payload_orientation[k0].slerp(s, trajectory.payload_orientation[k1]);
  state.X_WP.linear() = q.normalized().toRotationMatrix();
  state.X_WP.translation() = state.p_WO - state.X_WP.linear() * trajectory.geometry.payload_com;
  const auto& r0 = trajectory.robot_positions[k0];
  const auto& r1 = trajectory.robot_positions[k1];
  state.robot_positions.resize(r0.size());
  for (std::size_t i = 0; i < r0.size(); ++i) state.robot_positions[i] = (1.0 - s) * r0[i] + s * r1[i];
  state.reference = (1.0 - s) * trajectory.reference_at(k0) + s * trajectory.reference_at(k1);
  state.error_norm = (state.p_WO - state.reference).norm();
  const std::size_t held = k0;  // the frame at or before `time`
  if (held < trajectory.robot_forces.size()) state.robot_forces = trajectory.robot_forces[held];
  if (held < trajectory.robot_states.size())
    for (const auto value : trajectory.robot_states[held]) state.robot_states.push_back(static_cast<RobotState>(value));
  if (held < trajectory.robot_clipped.size())
    for (const auto value : trajectory.robot_clipped[held]) state.robot_clipped.push_back(value != 0);
  if (held < trajectory.grip_forces.size()) state.grip_forces = trajectory.grip_forces[held];
  if (held < trajectory.internal_force.size()) state.internal_force = trajectory.internal_force[held];
  if (held < trajectory.clearance.size()) state.clearance = trajectory.clearance[held];
  return state;
}

std::vector<ContactMark> contact_marks(const Trajectory& trajectory, double time, double flash) {
  std::vector<ContactMark> marks;
  if (trajectory.contacts.empty()) return marks;
  const auto& t = trajectory.t;
  const double clamped = std::clamp(time, t.front(), t.back());
  const auto held = static_cast<std::size_t>(std::upper_bound(t.begin(), t.end(), clamped) - t.begin()) - 1;
  for (const ContactRecord& c : trajectory.shown_contacts(held)) marks.push_back({c.point, 0.0, 0.0, true});
  for (std::size_t j = held + 1; j-- > 0 && clamped - t[j] < flash;)
    for (const ContactRecord& c : trajectory.shown_contacts(j))
      if (j == 0 || !touching(trajectory.shown_contacts(j - 1), c))
        marks.push_back({c.point, clamped - t[j], (clamped - t[j]) / flash, false});
  return marks;
}

Eigen::Matrix3d robot_rotation(const TeamGeometry& geometry, std::size_t i) {
  if (i >= geometry.robot_orientations.size()) return Eigen::Matrix3d::Identity();
  return geometry.robot_orientations[i].normalized().toRotationMatrix();
}

double team_radius(const Trajectory& trajectory) {
  const auto& geometry = trajectory.geometry;
  double radius = 0.0;
  for (const auto& part : geometry.payload_parts)
    radius = std::max(radius, (part.position - geometry.payload_com).norm() + part_radius(part));
  const double robot_half_diagonal = 0.5 * std::sqrt(3.0) * geometry.robot_size;
  for (const auto& p : geometry.robot_positions)
    radius = std::max(radius, (p - geometry.payload_com).norm() + robot_half_diagonal);
  return radius;
}

Eigen::AlignedBox3d scene_bounds(const Trajectory& trajectory) {
  Eigen::AlignedBox3d bounds(trajectory.target, trajectory.target);
  // A sphere of the team's radius about O bounds the payload and the robots
  // in any orientation; checking frames, not every step, is enough for a view.
  const double radius = team_radius(trajectory);
  const Vec3 extent = Vec3::Constant(radius);
  for (const auto& p : trajectory.payload_position) {
    bounds.extend(p - extent);
    bounds.extend(p + extent);
  }
  for (const auto& r : trajectory.reference_position) bounds.extend(r);
  return bounds;
}

}  // namespace cot::render
