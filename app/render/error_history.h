#pragma once
// |e_o|(t) over a run, the predictions that apply over it, and the range a
// logarithmic axis should show for it together with the predicted levels.

#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::render {

// The level |e_o*| the theory predicts over [from, to]: |ρ_o|/N over the
// whole team, or after `off` faults |ρ_A|/|A| over the active robots A.
// Between faults the team that pushes is fixed, so each prediction applies
// from one fault to the next. No span where a stuck robot pushes or every
// robot is off (there is no equilibrium to predict).
struct PredictionSpan {
  double from = 0.0, to = 0.0;
  double level = 0.0;      // m
  bool whole_team = true;  // |ρ_o|/N, else |ρ_A|/|A|
};

struct ErrorHistory {
  std::vector<double> time;
  std::vector<double> error_norm;  // |x_o − x_d| per frame
  std::vector<PredictionSpan> predictions;
  double axis_low = 1e-3, axis_high = 1.0;  // whole decades, at most kMaxDecades apart
};

inline constexpr int kMaxDecades = 5;

ErrorHistory error_history(const Trajectory& trajectory);

// The spans over the run's time, in time order; see PredictionSpan.
std::vector<PredictionSpan> prediction_spans(const Trajectory& trajectory);

// "|rho_o|/N" or "|rho_A|/|A|" (ASCII: OpenCV's fonts draw nothing else).
std::string prediction_formula(const PredictionSpan& span);

}  // namespace cot::render
