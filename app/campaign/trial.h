#pragma once
// One trial of a campaign: a pure function of (plan, cell, trial). Every
// random draw comes from Random({seed, cell, trial, key index}), the key's
// place among the plan's random keys, so a trial gives the same scenario and
// the same row whichever thread, job or shard runs it.

#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/campaign/plan.h"
#include "app/scenario/payload_surface.h"
#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"

namespace cot::campaign {

struct TrialSetup {
  std::size_t cell = 0;
  std::size_t trial = 0;
  Scenario scenario;                // generated and validated like a file
  std::vector<std::string> fields;  // cell, trial, grid and drawn values: the row's first fields
};

struct TrialRun {
  TrialSetup setup;
  MassProperties mass;
  Trajectory trajectory;
  std::string row;  // its line of results.csv, an empty failure field last
};

// Makes the trials of one plan. Thread-safe: workers share one.
class TrialMaker {
 public:
  explicit TrialMaker(const Plan& plan);
  ~TrialMaker();

  const Plan& plan() const { return plan_; }

  // The trial's scenario and settings.
  // @throws InputError naming the plan, the cell and trial and the settings
  // when the generated scenario is not valid.
  TrialSetup setup(std::size_t cell, std::size_t trial) const;

  // Sets up and simulates the trial (on the calling thread) and forms its row.
  // @throws LawError (simulate.h) when the law reports a failure.
  TrialRun run(std::size_t cell, std::size_t trial) const;

  // The row of a trial that failed: its settings, empty figures and
  // `failure` (results.h, kFailureColumn).
  std::string failed_row(std::size_t cell, std::size_t trial, const std::string& failure) const;

 private:
  const Plan& plan_;
  // The base scenario's file, absolute: what a trial's messages (and a
  // failed trial's `error:` field) name, whatever folder the plan was named
  // from, so that shards started from other folders write the same rows.
  std::filesystem::path scenario_file_;
  // Surface samplers of the payload shapes the grid gives, made once each
  // by whichever trial needs one first.
  mutable std::mutex samplers_mutex_;
  mutable std::map<std::string, std::shared_ptr<const SurfaceSampler>> samplers_;
};

}  // namespace cot::campaign
