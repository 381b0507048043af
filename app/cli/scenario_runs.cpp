#include "app/cli/scenario_runs.h"

#include <chrono>
#include <iostream>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"

namespace cot::cli {

std::vector<Scenario> load_scenarios(const std::vector<std::string>& files) {
  std::vector<Scenario> scenarios;
  for (const auto& file : files) scenarios.push_back(load_scenario(file));
  return scenarios;
}

CompletedRun simulate_scenario(const Scenario& scenario) {
  const auto start = std::chrono::steady_clock::now();
  CompletedRun run{scenario, compute_mass_properties(scenario), {}, 0.0};
  run.trajectory = simulate(run.scenario, run.mass);
  run.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

void print_warnings(const CompletedRun& run) {
  for (const auto& w : run.trajectory.summary.warnings)
    std::cerr << "warning: " << run.scenario.name << ": " << w << "\n";
}

}  // namespace cot::cli
