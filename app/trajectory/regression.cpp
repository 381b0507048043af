#include "app/trajectory/regression.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace cot {

namespace {

template <class... Numbers>
std::string format(const char* pattern, Numbers... numbers) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, pattern, numbers...);
  return buffer;
}

}  // namespace

std::vector<Check> check_run(const Trajectory& tr, const std::optional<ExpectSpec>& expect, double theory_tolerance) {
  const Summary& s = tr.summary;
  std::vector<Check> checks;
  const bool expects_unsettled = expect && expect->settled == false;
  // With sensing noise there is no exact equilibrium, and with a stuck robot
  // (or none active) no prediction: only the scenario's own `expect` applies.
  const bool noisy = s.effects && s.effects->noise;
  if (s.has_prediction && !noisy && !expects_unsettled) {
    const double diff = std::abs(s.final_error_norm - s.predicted_error_norm);
    Check theory{"theory", s.settled && diff <= theory_tolerance, ""};
    theory.detail = s.settled ? format("|e_o| - |rho_o|/N = %.3g m (tolerance %.3g m)", diff, theory_tolerance)
                              : "not settled by the end of the run";
    checks.push_back(theory);
  }
  if (expect) {
    // A noisy run's last frame is one sample of the noise: its final window's mean is the result.
    const double measured = noisy ? s.effects->noise->error_mean_norm : s.final_error_norm;
    const double diff = std::abs(measured - expect->final_error_norm);
    checks.push_back({"expect.final_error_norm", diff <= expect->tolerance,
                      format(noisy ? "|mean e_o| over the final window = %.9g m, expected %.9g +- %.3g m"
                                   : "|e_o| = %.9g m, expected %.9g +- %.3g m",
                             measured, expect->final_error_norm, expect->tolerance)});
    if (expect->settled)
      checks.push_back({"expect.settled", s.settled == *expect->settled,
                        std::string("settled = ") + (s.settled ? "true" : "false") + ", expected " +
                            (*expect->settled ? "true" : "false")});
    if (expect->settling_time_max) {
      const bool ok = s.settling_time && *s.settling_time <= *expect->settling_time_max;
      checks.push_back({"expect.settling_time_max", ok,
                        s.settling_time ? format("settling time %.4g s, at most %.4g s", *s.settling_time,
                                                 *expect->settling_time_max)
                                        : "not settled"});
    }
  }
  return checks;
}

bool all_passed(const std::vector<Check>& checks) {
  return std::all_of(checks.begin(), checks.end(), [](const Check& c) { return c.passed; });
}

}  // namespace cot
