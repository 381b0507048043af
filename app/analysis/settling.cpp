#include "app/analysis/settling.h"

#include <algorithm>
#include <cmath>

#include "app/analysis/robot_states.h"

namespace cot {

Settling assess_settling(const Trajectory& tr, const SettleRule& rule) {
  const std::size_t last = tr.frame_count() - 1;
  const std::optional<Vec3> centroid = active_centroid(tr, last);
  const bool at_rest = tr.payload_velocity[last].norm() <= rule.speed &&
                       tr.payload_angular_velocity[last].norm() <= rule.angular_speed && centroid &&
                       (*centroid - tr.reference_at(last)).norm() <= rule.centroid_error;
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
  // The active robots' centroid from the reference, summed over frames.
  Vec3 centroid_offset = Vec3::Zero();
  std::size_t centroid_frames = 0;
  for (std::size_t k = first; k <= last; ++k) {
    const Vec3 e = tr.payload_position[k] - tr.reference_at(k);
    const int h = k < middle ? 0 : 1;
    mean += e;
    halves[h] += e;
    angular_speed += tr.payload_angular_velocity[k].norm();
    if (const auto c = active_centroid(tr, k)) {
      centroid_offset += *c - tr.reference_at(k);
      ++centroid_frames;
    }
  }
  mean /= static_cast<double>(count);
  Vec3 variance = Vec3::Zero();
  for (std::size_t k = first; k <= last; ++k)
    variance += (tr.payload_position[k] - tr.reference_at(k) - mean).cwiseAbs2();
  variance /= static_cast<double>(std::max<std::size_t>(count - 1, 1));
  double norm_mean = 0.0, norm_variance = 0.0;
  for (std::size_t k = first; k <= last; ++k) norm_mean += (tr.payload_position[k] - tr.reference_at(k)).norm();
  norm_mean /= static_cast<double>(count);
  for (std::size_t k = first; k <= last; ++k)
    norm_variance += std::pow((tr.payload_position[k] - tr.reference_at(k)).norm() - norm_mean, 2);
  norm_variance /= static_cast<double>(std::max<std::size_t>(count - 1, 1));
  *stats = {tr.t[first], end, mean, mean.norm(), variance.cwiseSqrt(), std::sqrt(norm_variance)};

  if (count < 4 || centroid_frames == 0) return {};
  const double n0 = static_cast<double>(middle - first), n1 = static_cast<double>(last + 1 - middle);
  const bool steady = (halves[0] / n0 - halves[1] / n1).norm() <= rule.position_band &&
                      angular_speed / static_cast<double>(count) <= kNoisyAngularSpeedFactor * rule.angular_speed &&
                      (centroid_offset / static_cast<double>(centroid_frames)).norm() <= rule.position_band;
  if (!steady) return {};
  const double band = std::max(rule.position_band, 4.0 * stats->error_std.norm());
  std::size_t first_inside = last;
  while (first_inside > 0 &&
         (tr.payload_position[first_inside - 1] - tr.reference_at(first_inside - 1) - mean).norm() <= band)
    --first_inside;
  return {true, tr.t[first_inside]};
}

}  // namespace cot
