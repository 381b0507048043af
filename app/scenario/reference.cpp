#include "app/scenario/reference.h"

#include <algorithm>
#include <cassert>

#include "app/common/rotation.h"

namespace cot {

const char* interpolation_name(Interpolation interpolation) {
  return interpolation == Interpolation::kLinear ? "linear" : "step";
}

ReferencePath::ReferencePath(std::vector<Waypoint> waypoints, Interpolation interpolation)
    : waypoints_(std::move(waypoints)), interpolation_(interpolation) {
  assert(!waypoints_.empty());
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  for (const auto& w : waypoints_) {
    if (w.rotation) q = Eigen::Quaterniond(rotation_from_rpy(*w.rotation)).normalized();
    rotations_.push_back(q);
  }
}

bool ReferencePath::rotates() const {
  return std::any_of(waypoints_.begin(), waypoints_.end(), [](const Waypoint& w) { return w.rotation.has_value(); });
}

ReferenceState ReferencePath::at(double t) const {
  // The last waypoint at or before t (the first before it).
  const auto after = std::upper_bound(waypoints_.begin(), waypoints_.end(), t,
                                      [](double time, const Waypoint& w) { return time < w.time; });
  const std::size_t k = after == waypoints_.begin() ? 0 : static_cast<std::size_t>(after - waypoints_.begin()) - 1;
  ReferenceState r;
  r.position = waypoints_[k].position;
  r.rotation = rotations_[k];
  const bool between = t >= waypoints_[k].time && k + 1 < waypoints_.size();
  if (interpolation_ == Interpolation::kStep || !between) return r;

  const Waypoint& a = waypoints_[k];
  const Waypoint& b = waypoints_[k + 1];
  const double span = b.time - a.time;
  const double s = (t - a.time) / span;
  r.velocity = (b.position - a.position) / span;
  r.position = a.position + s * (b.position - a.position);
  // The world-frame turn from a to b, the short way round: ΔR(s) =
  // exp(s·φ)·ΔR_a, so ω_d = φ / span.
  Eigen::Quaterniond turn = rotations_[k + 1] * rotations_[k].conjugate();
  if (turn.w() < 0.0) turn.coeffs() = -turn.coeffs();
  const Eigen::AngleAxisd phi(turn);
  r.angular_velocity = phi.angle() * phi.axis() / span;
  r.rotation = (Eigen::AngleAxisd(s * phi.angle(), phi.axis()) * rotations_[k]).normalized();
  return r;
}

ReferenceState fixed_reference(const Eigen::Vector3d& target) {
  ReferenceState r;
  r.position = target;
  return r;
}

}  // namespace cot
