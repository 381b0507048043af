#pragma once
// How a team follows a reference that moves or turns (docs/trajectory-format.md,
// `summary.tracking` and `summary.attitude`), from the recorded frames and
// the reference's waypoints; a law's theory adds the predictions.

#include <optional>

#include "app/trajectory/trajectory.h"

namespace cot {

// e_o to r(t) over the frames while r(t) moves (its velocity is not zero),
// and the lag of the robots' centroid behind r(t) along r's velocity at the
// last of them; empty without a reference or where r(t) never moves while
// the frames run. predicted_lag is left empty.
std::optional<TrackingSummary> measure_tracking(const Trajectory& trajectory);

// The angle between the payload's attitude at the last frame and the
// reference attitude ΔR_d·R_WP(0) there; empty without a reference
// rotation. predicted_final_error is left empty.
std::optional<AttitudeSummary> measure_attitude(const Trajectory& trajectory);

}  // namespace cot
