#include "app/cli/scenario_runs.h"

#include <chrono>
#include <cmath>
#include <iostream>

#include "app/common/json_node.h"
#include "app/common/printable.h"
#include "app/common/progress_bar.h"
#include "app/common/worker_pool.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"

namespace cot::cli {

std::vector<Scenario> load_scenarios(const std::vector<std::string>& files) {
  std::vector<Scenario> scenarios;
  for (const auto& file : files) {
    Scenario scenario = load_scenario(file);
    check_obstacles_clear(scenario, compute_mass_properties(scenario));
    // Each name becomes the run's files: the second would overwrite the first.
    for (const auto& earlier : scenarios)
      if (earlier.name == scenario.name)
        throw InputError(file + ": name: \"" + scenario.name + "\" is also the name of " + earlier.source.string() +
                         " (two runs of one command cannot share a name)");
    scenarios.push_back(std::move(scenario));
  }
  return scenarios;
}

CompletedRun simulate_scenario(const Scenario& scenario) {
  const auto start = std::chrono::steady_clock::now();
  CompletedRun run{scenario, compute_mass_properties(scenario), {}, 0.0};
  // A bar on a terminal for runs long enough to wait for (about a second and more).
  ProgressBar bar(step_count(scenario.simulation), step_count(scenario.simulation) >= 200000,
                  "simulate " + scenario.name, "steps");
  run.trajectory = simulate(run.scenario, run.mass, controllers::make_controller, {},
                            [&](long long done, long long) { bar.update(done); });
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

namespace {

// How the worker's answer says what the work did: its result, or the error
// it threw, as the first byte.
constexpr char kResult = 'R', kInputError = 'I', kOtherError = 'E';

// "FILE: controller (LAW): died of SIGSEGV (Segmentation fault) in robot 1's
// controller at t = 1 s; nothing was written".
std::string law_failure_text(const Scenario& scenario, const WorkerFailure& failure) {
  return scenario.source.string() + ": controller (" + controllers::describe(scenario.controller) +
         "): " + failure.description() + " " + failure.where() + "; nothing was written";
}

}  // namespace

std::string run_guarded(const Scenario& scenario, std::optional<double> timeout_seconds,
                        const std::function<std::string()>& work) {
  if (scenario.controller.type != "plugin" && !timeout_seconds) return work();
  const WorkerOutcome outcome = isolated_call(
      [&]() -> std::string {
        try {
          return kResult + work();
        } catch (const InputError& e) {
          return kInputError + std::string(e.what());
        } catch (const std::bad_alloc&) {
          throw;
        } catch (const std::exception& e) {
          return kOtherError + std::string(e.what());
        }
      },
      WorkerLimits{timeout_seconds, std::nullopt});
  if (outcome.failure) throw LawFailure(printable(law_failure_text(scenario, *outcome.failure)));
  const std::string& answer = *outcome.answer;
  if (answer[0] == kInputError) throw InputError(answer.substr(1));
  if (answer[0] == kOtherError) throw std::runtime_error(answer.substr(1));
  return answer.substr(1);
}

void declare_timeout(ArgParser& parser, std::string* text) {
  parser.option("--timeout", text, "SECONDS",
                "end a run whose wall time passes SECONDS (exit 3); the run goes in a worker process");
}

std::optional<double> parse_timeout(const std::string& text) {
  if (text.empty()) return std::nullopt;
  const double seconds = parse_number("--timeout", text);
  if (!(seconds > 0.0) || !std::isfinite(seconds)) throw UsageError("--timeout must be a number of seconds > 0");
  return seconds;
}

void print_warnings(const CompletedRun& run, bool quiet) {
  if (quiet) return;
  for (const auto& w : run.trajectory.summary.warnings)
    std::cerr << "warning: " << run.scenario.name << ": " << w << "\n";
}

}  // namespace cot::cli
