#pragma once
// What every run measures, whatever its controller: the final error, the
// settling verdict, the effects' statistics and the grip loads. A law's
// theory (app/theory/) adds its prediction afterwards.

#include <optional>

#include "app/analysis/grip_loads.h"
#include "app/trajectory/trajectory.h"

namespace cot {

// Fills the measured part of trajectory->summary from its frames:
// final_error(_norm), final_orientation, settle_rule, settled and
// settling_time (the noisy rule when `effects` has sensing_noise in force,
// with its statistics in effects.noise), effects (as the step loop recorded
// them; empty for the ideal model) and, when the frames have grip loads,
// loads without a steady-state prediction, and tracking and attitude
// (app/analysis/tracking.h) without theirs. The lyapunov column is all null
// (V is a law's: its theory fills it); the prediction fields are left alone.
void measure(Trajectory* trajectory, const SettleRule& rule, std::optional<EffectsSummary> effects,
             const GripLoads& loads);

}  // namespace cot
