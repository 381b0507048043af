#pragma once
// Regression checks of a finished run: against the prediction its law's
// theory put in the summary (if any) and against the scenario's own
// `expect` block, which applies to every run whatever its controller.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"

namespace cot {

inline constexpr const char* kNotSettledReason = "not_settled";
// The one check of a run that nothing else holds to anything (no theory
// prediction, no `expect` block): failed, so that `verify` cannot pass it.
inline constexpr const char* kNothingToCheckReason = "nothing to check: add an expect block";

struct Check {
  std::string name;  // "theory", "expect.final_error_norm", ...
  bool passed = false;
  std::string detail;  // numbers, for the table
  // The same for programs (`verify --json`): what the run gave, what was
  // expected of it, and how far it may be off (null where it does not apply).
  nlohmann::json value;
  nlohmann::json expected;
  nlohmann::json tolerance;
  // Why it failed where its numbers alone do not say: "not_settled" for a
  // check of the equilibrium on a run that never reached it (the value may
  // then be within the tolerance); empty otherwise.
  std::string reason = {};
};

// Default for the theory check: the final |e_o| must equal |ρ_o|/N this
// closely. A settled PD run reaches the equilibrium to ~1e-9 m; 1e-6 m leaves
// room for slow rotational modes without hiding a wrong model.
inline constexpr double kTheoryTolerance = 1e-6;

// A run that has not settled cannot be held to the equilibrium of the
// theory: the theory check then fails, unless the scenario expects
// `settled: false`, in which case it is not made. Nor is it made where the
// theory predicts nothing exact: a stuck robot, no active robot, or sensing
// noise (then `expect.final_error_norm` holds the final window's mean).
// With summary.loads, `steady_state_grip_forces` holds every robot's final
// grip force to its prediction within its steady_state_tolerance (the same
// rule: made only where there is a prediction), and `expect.max_grip_force`
// and `expect.max_internal_force` bound the peaks. With a reference attitude
// and its theory (pd-attitude), `theory.attitude` holds the final attitude
// error to the prediction within the settle rule's angle band (same rule).
// Where none of these applies, the one check is a failed "expect" whose
// reason is kNothingToCheckReason.
std::vector<Check> check_run(const Trajectory& trajectory, const std::optional<ExpectSpec>& expect,
                             double theory_tolerance = kTheoryTolerance);

bool all_passed(const std::vector<Check>& checks);

}  // namespace cot
