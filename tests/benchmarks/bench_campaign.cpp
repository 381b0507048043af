// Benchmark: the cost of one campaign trial against a bare simulate() of the
// same scenario, in the same process (docs/benchmarks.md, "Campaigns").
//   build/tests/bench_campaign [PLAN.json] [--trials K] [--repeat R]
// For the first K trials of every cell of the plan (default: the shipped
// N sweep, K = 5): `trial` is TrialMaker::run (draw the values, build and
// validate the scenario, place the robots, simulate, form the row); `bare` is
// simulate() of the scenario that trial built, set up beforehand. Best of R,
// interleaved so that a busy machine slows both alike.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <string>
#include <vector>

#include "app/campaign/plan.h"
#include "app/campaign/trial.h"
#include "app/simulation/simulate.h"

namespace {

double seconds(const std::function<void()>& work) {
  const auto start = std::chrono::steady_clock::now();
  work();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
  std::string plan_file = std::string(COTRANSPORT_SOURCE_DIR_FOR_BENCH) + "/assets/campaigns/box-n-sweep.json";
  std::size_t trials = 5;
  int repeat = 3;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--trials" && i + 1 < argc)
      trials = std::strtoul(argv[++i], nullptr, 10);
    else if (arg == "--repeat" && i + 1 < argc)
      repeat = std::atoi(argv[++i]);
    else
      plan_file = arg;
  }
  const cot::campaign::Plan plan = cot::campaign::load_plan(plan_file);
  const cot::campaign::TrialMaker maker(plan);
  std::printf("%s: first %zu trials of each of %zu cells, best of %d\n", plan.name.c_str(), trials, plan.cell_count(),
              repeat);
  std::printf("%6s %10s %10s %8s\n", "cell", "trial ms", "bare ms", "ratio");
  double trial_sum = 0.0, bare_sum = 0.0;
  for (std::size_t cell = 0; cell < plan.cell_count(); ++cell) {
    std::vector<cot::campaign::TrialSetup> setups;
    std::vector<cot::MassProperties> masses;
    for (std::size_t t = 0; t < trials; ++t) {
      setups.push_back(maker.setup(cell, t));
      masses.push_back(cot::compute_mass_properties(setups.back().scenario));
    }
    double trial_best = 1e300, bare_best = 1e300;
    for (int r = 0; r < repeat; ++r) {
      trial_best = std::min(trial_best, seconds([&] {
                              for (std::size_t t = 0; t < trials; ++t) maker.run(cell, t);
                            }));
      bare_best = std::min(bare_best, seconds([&] {
                             for (std::size_t t = 0; t < trials; ++t) cot::simulate(setups[t].scenario, masses[t]);
                           }));
    }
    std::printf("%6zu %10.2f %10.2f %8.3f\n", cell, 1e3 * trial_best / trials, 1e3 * bare_best / trials,
                trial_best / bare_best);
    trial_sum += trial_best;
    bare_sum += bare_best;
  }
  std::printf("%6s %10.2f %10.2f %8.3f\n", "all", 1e3 * trial_sum / (trials * plan.cell_count()),
              1e3 * bare_sum / (trials * plan.cell_count()), trial_sum / bare_sum);
  return 0;
}
