// cotransport verify: simulate scenarios and hold each to the theory and to
// its own expectations.

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/analysis/regression.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/scenario_runs.h"
#include "app/common/json_node.h"
#include "app/trajectory/measures.h"

namespace cot::cli {

namespace {

constexpr const char* kVerifyFormat = "cotransport.verify/1";

nlohmann::ordered_json scenario_json(const CompletedRun& run, const std::vector<Check>& checks) {
  const Summary& s = run.trajectory.summary;
  nlohmann::ordered_json list = nlohmann::ordered_json::array();
  for (const auto& c : checks)
    list.push_back({{"name", c.name},
                    {"passed", c.passed},
                    {"value", c.value},
                    {"expected", c.expected},
                    {"tolerance", c.tolerance},
                    {"detail", c.detail},
                    {"reason", c.reason.empty() ? nlohmann::ordered_json(nullptr) : nlohmann::ordered_json(c.reason)}});
  nlohmann::ordered_json out = {{"name", run.scenario.name},
                                {"file", run.scenario.source.string()},
                                {"robot_count", run.trajectory.robot_count()}};
  for (const Measure* m : measures_shown(kInVerify)) out[m->name] = measure_json(m->value(run.trajectory));
  out["warnings"] = s.warnings;
  out["passed"] = all_passed(checks);
  out["checks"] = list;
  return out;
}

void print_row(const CompletedRun& run, const std::vector<Check>& checks) {
  const Summary& s = run.trajectory.summary;
  char settled[32];
  if (s.settled)
    std::snprintf(settled, sizeof settled, "%.1f s", *s.settling_time);
  else
    std::snprintf(settled, sizeof settled, "no");
  // A law without a theory (a plug-in) has no e_o* to print or compare.
  char predicted[32] = "none", diff[32] = "-";
  if (s.has_prediction) {
    std::snprintf(predicted, sizeof predicted, "%.9f", s.predicted_error_norm);
    std::snprintf(diff, sizeof diff, "%.2e", std::abs(s.final_error_norm - s.predicted_error_norm));
  }
  std::printf("%-34s %3zu %14.9f %14s %10s %9s  %s\n", run.scenario.name.c_str(), run.trajectory.robot_count(),
              s.final_error_norm, predicted, diff, settled, all_passed(checks) ? "PASS" : "FAIL");
  // The attitude has no column of its own: a line under the row of a run that turns.
  if (s.attitude) {
    std::printf("    attitude: final error %.3g rad", s.attitude->final_error);
    if (s.attitude->predicted_final_error) std::printf(", theory %.3g rad", *s.attitude->predicted_final_error);
    std::printf("\n");
  }
  for (const auto& c : checks)
    if (!c.passed) std::printf("    %s failed: %s\n", c.name.c_str(), c.detail.c_str());
}

// Loads every file first (bad input stops before any run), then runs and
// checks each, printing its row or adding its document to `results`.
// Returns how many scenarios there were.
std::size_t verify_all(const std::vector<std::string>& files, double tolerance, std::optional<double> timeout,
                       bool as_json, int* failures, nlohmann::ordered_json* results) {
  const auto scenarios = load_scenarios(files);
  if (!as_json)
    std::printf("%-34s %3s %14s %14s %10s %9s  %s\n", "scenario", "N", "|e_o| (m)", "|e_o*| (m)", "diff (m)", "settled",
                "result");
  for (const auto& scenario : scenarios) {
    // The scenario's document (or its printed row) comes back from the
    // worker a plug-in law runs in.
    const std::string answer = run_guarded(scenario, timeout, [&] {
      const CompletedRun run = simulate_scenario(scenario);
      print_warnings(run);
      const auto checks = check_run(run.trajectory, scenario.expect, tolerance);
      if (!as_json) print_row(run, checks);
      return scenario_json(run, checks).dump();
    });
    nlohmann::ordered_json document = nlohmann::ordered_json::parse(answer);
    *failures += document.at("passed").get<bool>() ? 0 : 1;
    if (as_json) results->push_back(std::move(document));
  }
  return scenarios.size();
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
                   "Exits 0 when every check passes, 1 when any fails, 2 on bad input, 3 when a law crashes,\n"
                   "exits or runs past --timeout.");
  parser.positionals(&files, 1);
  parser.option("--tolerance", &tolerance_text, "METRES",
                "allowed | |e_o| - |rho_o|/N | for the theory check (default 1e-6)");
  parser.flag("--json", &as_json, "print every check with its value, expected value, tolerance and verdict as JSON");
  std::string timeout_text;
  declare_timeout(parser, &timeout_text);

  int failures = 0;
  nlohmann::ordered_json results = nlohmann::ordered_json::array();
  // With --json, stdout is a cotransport.verify/1 document on every exit,
  // bad input and bad usage (exit 2) too: its `error` says what stderr says.
  const auto print_document = [&](const std::optional<std::string>& error) {
    nlohmann::ordered_json document = {
        {"format", kVerifyFormat}, {"passed", failures == 0 && !error}, {"failed", failures}};
    if (error) document["error"] = *error;
    document["scenarios"] = results;
    std::cout << document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) << "\n";
  };
  double tolerance = kTheoryTolerance;
  std::optional<double> timeout;
  try {
    if (!parser.parse(args)) return kExitOk;
    timeout = parse_timeout(timeout_text);
    if (!tolerance_text.empty()) tolerance = parse_number("--tolerance", tolerance_text);
    if (!(tolerance > 0.0)) throw UsageError("--tolerance must be > 0");
  } catch (const UsageError& e) {
    // Looked for in `args`: the parser may have stopped before the flag.
    if (std::find(args.begin(), args.end(), "--json") != args.end()) print_document(std::string(e.what()));
    throw;
  }
  std::size_t count = 0;
  try {
    count = verify_all(files, tolerance, timeout, as_json, &failures, &results);
  } catch (const InputError& e) {
    if (as_json) print_document(std::string(e.what()));
    throw;
  } catch (const LawFailure& e) {
    if (as_json) print_document(std::string(e.what()));
    throw;
  }
  if (as_json) {
    print_document(std::nullopt);
  } else if (failures == 0) {
    std::printf("verify: all %zu scenarios passed\n", count);
  } else {
    std::printf("verify: %d of %zu scenarios failed\n", failures, count);
  }
  return failures == 0 ? kExitOk : kExitCheckFailed;
}

}  // namespace cot::cli
