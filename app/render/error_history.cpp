#include "app/render/error_history.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "app/trajectory/trajectory.h"

namespace cot::render {

std::vector<PredictionSpan> prediction_spans(const Trajectory& trajectory) {
  const double start = trajectory.t.front(), end = trajectory.t.back();
  const std::size_t n = trajectory.robot_count();
  const TeamGeometry& g = trajectory.geometry;
  // The times the team changes: each fault's, once.
  std::vector<double> changes;
  bool acted = false;
  if (trajectory.summary.effects)
    for (const auto& fault : trajectory.summary.effects->faults) {
      if (!fault.acted_at) continue;
      acted = true;
      if (*fault.acted_at > start && *fault.acted_at < end) changes.push_back(*fault.acted_at);
    }
  if (!acted) {
    // The same team throughout: the summary's own prediction, if any.
    if (!trajectory.summary.has_prediction) return {};
    return {{start, end, trajectory.summary.predicted_error_norm, true}};
  }
  std::sort(changes.begin(), changes.end());
  changes.erase(std::unique(changes.begin(), changes.end()), changes.end());
  std::vector<PredictionSpan> spans;
  double from = start;
  for (std::size_t c = 0; c <= changes.size(); ++c) {
    const double to = c < changes.size() ? changes[c] : end;
    // The team as it is during [from, to): faults that acted by `from`.
    std::vector<Vec3> active;
    bool stuck = false;
    for (std::size_t i = 0; i < n; ++i) {
      std::string mode;
      for (const auto& fault : trajectory.summary.effects->faults)
        if (fault.robot == i && fault.acted_at && *fault.acted_at <= from) mode = fault.mode;
      if (mode == "stuck") stuck = true;
      if (mode.empty()) active.push_back(g.robot_positions[i]);
    }
    if (!stuck && !active.empty())
      spans.push_back(
          {from, to, rho_o(active, g.payload_com).norm() / static_cast<double>(active.size()), active.size() == n});
    from = to;
  }
  return spans;
}

std::string prediction_formula(const PredictionSpan& span) { return span.whole_team ? "|rho_o|/N" : "|rho_A|/|A|"; }

ErrorHistory error_history(const Trajectory& trajectory) {
  ErrorHistory history;
  history.time = trajectory.t;
  history.predictions = prediction_spans(trajectory);
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    const double e = (trajectory.payload_position[k] - trajectory.reference_at(k)).norm();
    history.error_norm.push_back(e);
    largest = std::max(largest, e);
    if (e > 0.0) smallest = std::min(smallest, e);
  }
  for (const auto& span : history.predictions)
    if (span.level > 0.0) {
      largest = std::max(largest, span.level);
      smallest = std::min(smallest, span.level);
    }
  if (!(largest > 0.0)) return history;  // nothing to show on a log axis: keep the default range
  const double high = std::ceil(std::log10(largest) - 1e-9);
  const double low = std::isfinite(smallest) ? std::floor(std::log10(smallest) + 1e-9) : high - kMaxDecades;
  history.axis_high = std::pow(10.0, high);
  history.axis_low = std::pow(10.0, std::clamp(low, high - kMaxDecades, high - 1.0));
  return history;
}

}  // namespace cot::render
