#include "app/cli/scenario_runs.h"

#include <chrono>
#include <iostream>

#include "app/common/json_node.h"
#include "app/common/progress_bar.h"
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

void print_warnings(const CompletedRun& run) {
  for (const auto& w : run.trajectory.summary.warnings)
    std::cerr << "warning: " << run.scenario.name << ": " << w << "\n";
}

}  // namespace cot::cli
