#pragma once
// What `run` and `verify` share: load every scenario first (so one bad file
// stops the command before anything is written), then simulate them.

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/cli/args.h"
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

// A run's law crashed, exited or hung: the run fails (exit 3), the tool
// goes on. The message is one line naming the file, the law, the robot and
// the simulated time, and the signal, status or time limit.
class LawFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Calls `work`, the part of a command that runs `scenario`'s law and
// writes its files, and returns what it returns. Where the law is foreign
// code (a plug-in) or `timeout_seconds` bounds the run, in a worker process
// of its own (app/common/worker_pool.h); a built-in law without a timeout
// runs here, at no cost. What the work prints reaches the terminal either
// way.
// @throws LawFailure when the worker dies, exits or runs past the timeout;
// the InputError (or other error, as std::runtime_error) the work threw.
std::string run_guarded(const Scenario& scenario, std::optional<double> timeout_seconds,
                        const std::function<std::string()>& work);

// `--timeout SECONDS` of `run` and `verify`, and its value (none when not
// given). @throws UsageError unless the value is a number > 0.
void declare_timeout(ArgParser& parser, std::string* text);
std::optional<double> parse_timeout(const std::string& text);

// Warnings about the team go to stderr once per run; none when `quiet`
// (run --quiet), as they are in the summary (summary.warnings) anyway.
void print_warnings(const CompletedRun& run, bool quiet = false);

}  // namespace cot::cli
