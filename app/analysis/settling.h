#pragma once
// Whether a run settled, and from when: the rules every run is judged by,
// whatever its controller (docs/trajectory-format.md, "Settling").

#include <optional>

#include "app/trajectory/trajectory.h"

namespace cot {

struct Settling {
  bool settled = false;
  std::optional<double> time;
};

// The ideal-model rule (docs/trajectory-format.md): at rest at the last frame,
// the active robots' centroid on the target, then the band test backwards.
Settling assess_settling(const Trajectory& trajectory, const SettleRule& rule);

// Share of the run's time, at its end, over which noisy runs are judged.
inline constexpr double kNoiseWindowShare = 0.25;
// Noise jitters ω by about 2e-4 rad/s on the shipped noisy team; a payload
// still spinning at 1e-2 rad/s is not settled.
inline constexpr double kNoisyAngularSpeedFactor = 100.0;

// The rule for runs with sensing noise, which never come to rest: over the
// final window, the mean of e_o in its first half and in its second half
// must agree within `position_band`, the active robots' mean centroid must
// be within `position_band` of the target, and the mean |ω| must be at most
// kNoisyAngularSpeedFactor·`angular_speed`, so a drifting, swinging or
// spinning payload is not settled. The attitude itself is not held still:
// the PD law has no attitude stiffness (every attitude is an equilibrium),
// so noise makes it wander (about 2 mrad in 30 s on the shipped noisy team)
// without moving |e_o*| = |ρ_o|/N. Settling time: the earliest frame from
// which e_o stays within max(position_band, 4·σ) of the window's mean.
Settling assess_noisy_settling(const Trajectory& trajectory, const SettleRule& rule, NoiseStatistics* statistics);

// Whether the run was judged by the noisy rule: its summary then holds the
// final window's statistics.
inline bool judged_noisy(const Summary& summary) { return summary.effects && summary.effects->noise; }

}  // namespace cot
