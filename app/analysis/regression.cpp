#include "app/analysis/regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/analysis/grip_loads.h"
#include "app/analysis/settling.h"

namespace cot {

namespace {

template <class... Numbers>
std::string format(const char* pattern, Numbers... numbers) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, pattern, numbers...);
  return buffer;
}

// The steady-state grip forces against their prediction (made like the
// theory check: only for a prediction, and failed when the run has not
// settled unless the scenario expects that), and the scenario's load bounds.
std::vector<Check> load_checks(const LoadsSummary& loads, const std::optional<ExpectSpec>& expect, bool settled,
                               bool expects_unsettled) {
  std::vector<Check> checks;
  const bool predicted = std::all_of(loads.robots.begin(), loads.robots.end(),
                                     [](const RobotLoads& r) { return r.predicted_grip_force.has_value(); });
  if (predicted && !expects_unsettled) {
    // The robot furthest off relative to its own tolerance speaks for the team.
    std::size_t worst = 0;
    double worst_ratio = -1.0;
    for (std::size_t i = 0; i < loads.robots.size(); ++i) {
      const RobotLoads& r = loads.robots[i];
      const double ratio = (r.final_grip_force - *r.predicted_grip_force).norm() / *r.steady_state_tolerance;
      if (ratio > worst_ratio) {
        worst = i;
        worst_ratio = ratio;
      }
    }
    const RobotLoads& r = loads.robots[worst];
    const double off = (r.final_grip_force - *r.predicted_grip_force).norm();
    Check check{"steady_state_grip_forces", settled && worst_ratio <= 1.0, "", off, 0.0, *r.steady_state_tolerance};
    check.detail = settled ? format(
                                 "robot %zu: |F_i - F_i*| = %.3g N (tolerance %.3g N), the most of any robot "
                                 "relative to its tolerance",
                                 worst, off, *r.steady_state_tolerance)
                           : "not settled by the end of the run";
    if (!settled) check.reason = kNotSettledReason;
    checks.push_back(check);
  }
  if (expect && expect->max_grip_force) {
    const std::size_t i = most_loaded(loads);
    const double peak = loads.robots[i].peak_grip_force;
    checks.push_back({"expect.max_grip_force", peak <= *expect->max_grip_force,
                      format("robot %zu: peak |F_i| = %.6g N at t = %.4g s, at most %.6g N", i, peak,
                             loads.robots[i].peak_grip_force_time, *expect->max_grip_force),
                      peak, *expect->max_grip_force, nullptr});
  }
  if (expect && expect->max_internal_force)
    checks.push_back({"expect.max_internal_force", loads.peak_internal_force <= *expect->max_internal_force,
                      format("peak |F_int| = %.6g N at t = %.4g s, at most %.6g N", loads.peak_internal_force,
                             loads.peak_internal_force_time, *expect->max_internal_force),
                      loads.peak_internal_force, *expect->max_internal_force, nullptr});
  return checks;
}

}  // namespace

std::vector<Check> check_run(const Trajectory& tr, const std::optional<ExpectSpec>& expect, double theory_tolerance) {
  const Summary& s = tr.summary;
  std::vector<Check> checks;
  const bool expects_unsettled = expect && expect->settled == false;
  // With sensing noise there is no exact equilibrium, and with a stuck robot
  // (or none active) no prediction: only the scenario's own `expect` applies.
  const bool noisy = judged_noisy(s);
  if (s.has_prediction && !noisy && !expects_unsettled) {
    const double diff = std::abs(s.final_error_norm - s.predicted_error_norm);
    Check theory{"theory",        s.settled && diff <= theory_tolerance, "", s.final_error_norm, s.predicted_error_norm,
                 theory_tolerance};
    theory.detail = s.settled ? format("|e_o| - |rho_o|/N = %.3g m (tolerance %.3g m)", diff, theory_tolerance)
                              : "not settled by the end of the run";
    if (!s.settled) theory.reason = kNotSettledReason;
    checks.push_back(theory);
  }
  // The settling rule holds the attitude within its angle band, so the
  // theory's final attitude is held to that band too.
  if (s.attitude && s.attitude->predicted_final_error && !expects_unsettled) {
    const double diff = std::abs(s.attitude->final_error - *s.attitude->predicted_final_error);
    const double band = s.settle_rule.angle_band;
    Check attitude{"theory.attitude",       s.settled && diff <= band,          "",
                   s.attitude->final_error, *s.attitude->predicted_final_error, band};
    attitude.detail = s.settled ? format("final attitude error %.3g rad, theory %.3g rad (tolerance %.3g rad)",
                                         s.attitude->final_error, *s.attitude->predicted_final_error, band)
                                : "not settled by the end of the run";
    if (!s.settled) attitude.reason = kNotSettledReason;
    checks.push_back(attitude);
  }
  if (expect) {
    // A noisy run's last frame is one sample of the noise: its final window's mean is the result.
    const double measured = noisy ? s.effects->noise->error_mean_norm : s.final_error_norm;
    const double diff = std::abs(measured - expect->final_error_norm);
    checks.push_back({"expect.final_error_norm", diff <= expect->tolerance,
                      format(noisy ? "|mean e_o| over the final window = %.9g m, expected %.9g +- %.3g m"
                                   : "|e_o| = %.9g m, expected %.9g +- %.3g m",
                             measured, expect->final_error_norm, expect->tolerance),
                      measured, expect->final_error_norm, expect->tolerance});
    if (expect->settled)
      checks.push_back({"expect.settled", s.settled == *expect->settled,
                        std::string("settled = ") + (s.settled ? "true" : "false") + ", expected " +
                            (*expect->settled ? "true" : "false"),
                        s.settled, *expect->settled, nullptr});
    if (expect->settling_time_max) {
      const bool ok = s.settling_time && *s.settling_time <= *expect->settling_time_max;
      checks.push_back({"expect.settling_time_max", ok,
                        s.settling_time ? format("settling time %.4g s, at most %.4g s", *s.settling_time,
                                                 *expect->settling_time_max)
                                        : "not settled",
                        s.settling_time ? nlohmann::json(*s.settling_time) : nlohmann::json(nullptr),
                        *expect->settling_time_max, nullptr});
    }
  }
  if (expect && expect->outcome) {
    const std::string outcome = s.obstacles ? s.obstacles->outcome : "none";
    checks.push_back({"expect.outcome", outcome == *expect->outcome,
                      "outcome " + outcome + ", expected " + *expect->outcome, outcome, *expect->outcome, nullptr});
  }
  if (s.loads)
    for (auto& check : load_checks(*s.loads, expect, s.settled, expects_unsettled)) checks.push_back(std::move(check));
  // No theory and no expect block: a run that went anywhere would pass.
  if (checks.empty())
    checks.push_back({"expect", false, kNothingToCheckReason, nullptr, nullptr, nullptr, kNothingToCheckReason});
  return checks;
}

bool all_passed(const std::vector<Check>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed; });
}

}  // namespace cot
