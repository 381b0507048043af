#pragma once
// The world every scenario, run and trajectory lives in
// (docs/scenario-format.md, "Limits").

namespace cot {

// m: every position a scenario gives, a run reaches and a trajectory holds
// lies within ±this on each axis; a run whose body leaves it stops.
inline constexpr double kWorldLimit = 1e6;

}  // namespace cot
