#include "app/render/error_history.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace cot::render {

ErrorHistory error_history(const Trajectory& trajectory) {
  ErrorHistory history;
  history.time = trajectory.t;
  history.predicted_norm = trajectory.summary.predicted_error_norm;
  double largest = 0.0, smallest = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    const double e = (trajectory.payload_position[k] - trajectory.reference_at(k)).norm();
    history.error_norm.push_back(e);
    largest = std::max(largest, e);
    if (e > 0.0) smallest = std::min(smallest, e);
  }
  if (history.predicted_norm > 0.0) {
    largest = std::max(largest, history.predicted_norm);
    smallest = std::min(smallest, history.predicted_norm);
  }
  if (!(largest > 0.0)) return history;  // nothing to show on a log axis: keep the default range
  const double high = std::ceil(std::log10(largest) - 1e-9);
  const double low = std::isfinite(smallest) ? std::floor(std::log10(smallest) + 1e-9) : high - kMaxDecades;
  history.axis_high = std::pow(10.0, high);
  history.axis_low = std::pow(10.0, std::clamp(low, high - kMaxDecades, high - 1.0));
  return history;
}

}  // namespace cot::render
