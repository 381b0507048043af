#pragma once
// |e_o|(t) over a run, and the range a logarithmic axis should show for it
// together with the predicted level |e_o*|.

#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::render {

struct ErrorHistory {
  std::vector<double> time;
  std::vector<double> error_norm;           // |x_o − x_d| per frame, x_d a moving target's r(t)
  double predicted_norm = 0.0;              // |e_o*| = |ρ_o|/N
  double axis_low = 1e-3, axis_high = 1.0;  // whole decades, at most kMaxDecades apart
};

inline constexpr int kMaxDecades = 5;

ErrorHistory error_history(const Trajectory& trajectory);

}  // namespace cot::render
