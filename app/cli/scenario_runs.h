#pragma once
// What `run` and `verify` share: load every scenario first (so one bad file
// stops the command before anything is written), then simulate them.

#include <string>
#include <vector>

#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"

namespace cot::cli {

struct CompletedRun {
  Scenario scenario;
  MassProperties mass;
  Trajectory trajectory;
  double wall_seconds = 0.0;
};

// @throws InputError for the first file that is not a valid scenario, or
// that has the name of one before it.
std::vector<Scenario> load_scenarios(const std::vector<std::string>& files);

CompletedRun simulate_scenario(const Scenario& scenario);

// Warnings about the team go to stderr once per run; none when `quiet`
// (run --quiet), as they are in the summary (summary.warnings) anyway.
void print_warnings(const CompletedRun& run, bool quiet = false);

}  // namespace cot::cli
