#include "app/analysis/tracking.h"

#include <algorithm>
#include <cmath>

#include "app/scenario/reference.h"

namespace cot {

namespace {

ReferencePath path_of(const Reference& reference) {
  return ReferencePath(reference.waypoints,
                       reference.interpolation == "step" ? Interpolation::kStep : Interpolation::kLinear);
}

// How long r(t) moves between `from` and `to`: the overlap of every linear
// segment between two different positions with that span.
double moving_time(const Reference& reference, double from, double to) {
  if (reference.interpolation != "linear") return 0.0;
  double seconds = 0.0;
  const auto& w = reference.waypoints;
  for (std::size_t j = 0; j + 1 < w.size(); ++j)
    if (w[j].position != w[j + 1].position)
      seconds += std::max(0.0, std::min(to, w[j + 1].time) - std::max(from, w[j].time));
  return seconds;
}

}  // namespace

std::optional<TrackingSummary> measure_tracking(const Trajectory& tr) {
  if (!tr.reference) return std::nullopt;
  const ReferencePath path = path_of(*tr.reference);
  TrackingSummary s;
  double sum = 0.0;
  std::size_t moving = 0;
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    const Vec3 velocity = path.at(tr.t[k]).velocity;
    if (velocity.isZero(0.0)) continue;
    const double error = (tr.payload_position[k] - tr.reference_at(k)).norm();
    sum += error;
    if (moving++ == 0 || error > s.error_max) {
      s.error_max = error;
      s.error_max_time = tr.t[k];
    }
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& p : tr.robot_positions[k]) centroid += p;
    centroid /= static_cast<double>(tr.robot_positions[k].size());
    s.speed = velocity.norm();
    s.lag = -(centroid - tr.reference_at(k)).dot(velocity / s.speed);
    s.lag_time = tr.t[k];
  }
  if (moving == 0) return std::nullopt;
  s.error_mean = sum / static_cast<double>(moving);
  s.moving_time = moving_time(*tr.reference, tr.t.front(), tr.t.back());
  return s;
}

std::optional<AttitudeSummary> measure_attitude(const Trajectory& tr) {
  if (tr.reference_rotation.empty()) return std::nullopt;
  const std::size_t last = tr.frame_count() - 1;
  const Eigen::Quaterniond wanted = tr.reference_rotation[last] * tr.payload_orientation.front();
  AttitudeSummary s;
  s.final_error = tr.payload_orientation[last].angularDistance(wanted);
  return s;
}

}  // namespace cot
