// cotransport verify: simulate scenarios and hold each to the theory and to
// its own expectations.

#include <cstdio>
#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/scenario_runs.h"
#include "app/trajectory/regression.h"

namespace cot::cli {

int verify_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string tolerance_text;
  ArgParser parser("verify SCENARIO.json... [options]",
                   "Simulates each scenario and checks that the final payload error equals the theory's\n"
                   "|rho_o|/N (the run must have settled) and the scenario's `expect` values.\n"
                   "Prints a table; exits 1 when any check fails, 2 on bad input.");
  parser.positionals(&files, 1);
  parser.option("--tolerance", &tolerance_text, "METRES",
                "allowed | |e_o| - |rho_o|/N | for the theory check (default 1e-6)");
  if (!parser.parse(args)) return kExitOk;
  const double tolerance = tolerance_text.empty() ? kTheoryTolerance : parse_number("--tolerance", tolerance_text);
  if (!(tolerance > 0.0)) throw UsageError("--tolerance must be > 0");

  const auto scenarios = load_scenarios(files);
  std::printf("%-34s %3s %14s %14s %10s %9s  %s\n", "scenario", "N", "|e_o| (m)", "|e_o*| (m)", "diff (m)", "settled",
              "result");
  int failures = 0;
  for (const auto& scenario : scenarios) {
    const CompletedRun run = simulate_scenario(scenario);
    print_warnings(run);
    const Summary& s = run.trajectory.summary;
    const auto checks = check_run(run.trajectory, scenario.expect, tolerance);
    const bool passed = all_passed(checks);
    failures += passed ? 0 : 1;
    char settled[32];
    if (s.settled)
      std::snprintf(settled, sizeof settled, "%.1f s", *s.settling_time);
    else
      std::snprintf(settled, sizeof settled, "no");
    std::printf("%-34s %3zu %14.9f %14.9f %10.2e %9s  %s\n", scenario.name.c_str(), run.trajectory.robot_count(),
                s.final_error_norm, s.predicted_error_norm, std::abs(s.final_error_norm - s.predicted_error_norm),
                settled, passed ? "PASS" : "FAIL");
    for (const auto& c : checks)
      if (!c.passed) std::printf("    %s failed: %s\n", c.name.c_str(), c.detail.c_str());
  }
  if (failures == 0)
    std::printf("verify: all %zu scenarios passed\n", scenarios.size());
  else
    std::printf("verify: %d of %zu scenarios failed\n", failures, scenarios.size());
  return failures == 0 ? kExitOk : kExitCheckFailed;
}

}  // namespace cot::cli
