// cotransport verify: simulate scenarios and hold each to the theory and to
// its own expectations.

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "app/analysis/regression.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/scenario_runs.h"

namespace cot::cli {

namespace {

constexpr const char* kVerifyFormat = "cotransport.verify/1";

nlohmann::ordered_json optional_number(const std::optional<double>& value) {
  return value ? nlohmann::ordered_json(*value) : nlohmann::ordered_json(nullptr);
}

nlohmann::ordered_json scenario_json(const CompletedRun& run, const std::vector<Check>& checks) {
  const Summary& s = run.trajectory.summary;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& c : checks)
    list.push_back({{"name", c.name},
                    {"passed", c.passed},
                    {"value", c.value},
                    {"expected", c.expected},
                    {"tolerance", c.tolerance},
                    {"detail", c.detail}});
  return {{"name", run.scenario.name},
          {"file", run.scenario.source.string()},
          {"robot_count", run.trajectory.robot_count()},
          {"final_error_norm", s.final_error_norm},
          {"predicted_error_norm", s.predicted_error_norm},
          {"settled", s.settled},
          {"settling_time", optional_number(s.settling_time)},
          {"warnings", s.warnings},
          {"passed", all_passed(checks)},
          {"checks", list}};
}

void print_row(const CompletedRun& run, const std::vector<Check>& checks) {
  const Summary& s = run.trajectory.summary;
  char settled[32];
  if (s.settled)
    std::snprintf(settled, sizeof settled, "%.1f s", *s.settling_time);
  else
    std::snprintf(settled, sizeof settled, "no");
  std::printf("%-34s %3zu %14.9f %14.9f %10.2e %9s  %s\n", run.scenario.name.c_str(), run.trajectory.robot_count(),
              s.final_error_norm, s.predicted_error_norm, std::abs(s.final_error_norm - s.predicted_error_norm),
              settled, all_passed(checks) ? "PASS" : "FAIL");
  for (const auto& c : checks)
    if (!c.passed) std::printf("    %s failed: %s\n", c.name.c_str(), c.detail.c_str());
}

}  // namespace

int verify_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string tolerance_text;
  bool as_json = false;
  ArgParser parser("verify SCENARIO.json... [options]",
                   "Simulates each scenario and checks that the final payload error equals the theory's\n"
                   "|rho_o|/N (the run must have settled), that the final grip forces equal their steady\n"
                   "state (docs/loads.md), and the scenario's `expect` values.\n"
                   "Prints a table, or with --json one cotransport.verify/1 document (README.md).\n"
                   "Exits 0 when every check passes, 1 when any fails, 2 on bad input.");
  parser.positionals(&files, 1);
  parser.option("--tolerance", &tolerance_text, "METRES",
                "allowed | |e_o| - |rho_o|/N | for the theory check (default 1e-6)");
  parser.flag("--json", &as_json, "print every check with its value, expected value, tolerance and verdict as JSON");
  if (!parser.parse(args)) return kExitOk;
  const double tolerance = tolerance_text.empty() ? kTheoryTolerance : parse_number("--tolerance", tolerance_text);
  if (!(tolerance > 0.0)) throw UsageError("--tolerance must be > 0");

  const auto scenarios = load_scenarios(files);
  if (!as_json)
    std::printf("%-34s %3s %14s %14s %10s %9s  %s\n", "scenario", "N", "|e_o| (m)", "|e_o*| (m)", "diff (m)", "settled",
                "result");
  int failures = 0;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  for (const auto& scenario : scenarios) {
    const CompletedRun run = simulate_scenario(scenario);
    print_warnings(run);
    const auto checks = check_run(run.trajectory, scenario.expect, tolerance);
    failures += all_passed(checks) ? 0 : 1;
    if (as_json)
      results.push_back(scenario_json(run, checks));
    else
      print_row(run, checks);
  }
  if (as_json) {
    const nlohmann::ordered_json document = {
        {"format", kVerifyFormat}, {"passed", failures == 0}, {"failed", failures}, {"scenarios", results}};
    std::cout << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  } else if (failures == 0) {
    std::printf("verify: all %zu scenarios passed\n", scenarios.size());
  } else {
    std::printf("verify: %d of %zu scenarios failed\n", failures, scenarios.size());
  }
  return failures == 0 ? kExitOk : kExitCheckFailed;
}

}  // namespace cot::cli
