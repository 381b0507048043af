#pragma once
// The steady-state grip forces of the PD law (docs/loads.md, "Steady
// state"): at the equilibrium robot i pushes F_i* = −kp·R*·(p_i − p̄_A),
// and the tolerance a settled run's final F_i is held to.

#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

// Why the steady state is or is not predicted, from the team at the end.
struct SteadyStateInputs {
  double kp = 0.0;
  double kd = 0.0;
  std::vector<std::size_t> active;  // robots pushing at the last frame
  std::vector<std::size_t> stuck;
  std::vector<std::size_t> binding;  // active robots whose thrust limit binds at the equilibrium
  // σ of each axis of a robot's force from sensing noise,
  // sqrt(kp²·σ_p² + kd²·σ_v²); 0 without noise.
  double force_noise = 0.0;
  double lag = 0.0;  // s: the sensing delay plus the control period
  SettleRule rule;
  bool noisy = false;
};

// Fills loads->steady_state and, where the steady state is predicted, every
// robot's predicted_grip_force and steady_state_tolerance.
void predict_steady_state(const Trajectory& trajectory, const SteadyStateInputs& inputs, LoadsSummary* loads);

}  // namespace cot
