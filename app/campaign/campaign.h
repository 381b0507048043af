#pragma once
// Running a campaign into its folder, in shards, and merging the shards
// (docs/campaign-format.md, "Shards and resumption").
//
// The trials, in order (cell, then trial), are split into M shards of
// consecutive trials; shard K of M holds trials [K·T/M, (K+1)·T/M) and is
// written whole, atomically, to shards/shard-K-of-M.csv once its last trial
// is done. campaign.json fixes M and the plan's hash when a folder is first
// used, so that every later run, shard and merge of the folder agrees on
// both; a run skips the shards whose files exist, which is how a killed run
// resumes.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/campaign/plan.h"
#include "app/campaign/summary.h"

namespace cot::campaign {

inline constexpr const char* kStateFormat = "cotransport.campaign-state/1";
// The first line of a shard file names this format, the plan's hash and the
// shard: "# cotransport.campaign-shard/1 plan_hash=<hash> shard=K/M".
inline constexpr const char* kShardFormat = "cotransport.campaign-shard/1";
// The most shards one folder is split into (docs/campaign-format.md, "Limits").
inline constexpr std::size_t kMaxShards = 1000000;
// Trials per shard file of a run without --shard: what a killed run loses at
// most per job.
inline constexpr std::size_t kLocalShardTrials = 50;

struct ShardId {
  std::size_t index = 0;  // K, 0-based
  std::size_t count = 1;  // M
};

// "K/M" as --shard gives it; nullopt unless 0 <= K < M.
std::optional<ShardId> parse_shard(const std::string& text);

// Hex digest of the plan's bytes, its base scenario's and the base
// scenario's mesh files' (FNV-1a, 64 bits): what campaign.json keeps.
std::string plan_hash(const Plan& plan);

std::filesystem::path shard_file(const std::filesystem::path& folder, ShardId shard);

// Checks that `folder` holds this plan's campaign, split into `shard_count`
// shards where given, and that the first trial of every cell sets up; then
// a new folder gets plan.json and campaign.json (with `shard_count`, or
// shards of kLocalShardTrials trials). Returns the shard count. What
// `campaign slurm` does before writing its scripts, so that a plan a shard
// would refuse is refused there, before anything is submitted.
// @throws InputError as run_shards, before anything is written.
std::size_t prepare_folder(const Plan& plan, const std::filesystem::path& folder,
                           std::optional<std::size_t> shard_count);

struct RunOptions {
  std::size_t jobs = 1;          // worker processes
  std::optional<ShardId> shard;  // all shards when empty
  bool progress = true;          // a bar on a terminal
};

struct RunReport {
  std::size_t shard_count = 0;  // M of the folder
  std::size_t shards_run = 0;
  std::size_t shards_skipped = 0;  // complete already
  std::size_t trials_run = 0;
  std::size_t trials_failed = 0;  // of trials_run: rows with a failure
  double seconds = 0.0;
};

// Runs the plan's shards (one, or all) into `folder` in `options.jobs`
// worker processes forked from this one (docs/campaign-format.md, "Trials
// in worker processes"), one trial at a time each; a trial whose law
// crashes, exits, hangs, runs out of memory or reports an error is a row
// with its `failure`, and the run goes on.
// @throws InputError when the folder holds another plan's campaign, or
// is split into another number of shards, or a generated scenario is not
// valid; std::runtime_error when a file cannot be written.
RunReport run_shards(const Plan& plan, const std::filesystem::path& folder, const RunOptions& options);

struct MergeReport {
  std::vector<std::filesystem::path> missing;  // shard files not there: nothing was written
  std::size_t trials = 0;
  std::size_t kept = 0;
  // Kept trials whose rerun failed (a law that fails on some runs only):
  // they have no trajectory in trials/.
  std::vector<KeptTrial> kept_failed;
  nlohmann::ordered_json summary;  // as summary.json has it
};

// Joins the shards of `folder` into results.csv and summary.json, reruns the
// kept trials (in `jobs` worker processes, as the trials ran: a rerun that
// crashes is told on stderr and in kept_failed) into trials/ with the viewer site there, and writes the report
// page (index.html, site/campaign_report.h). Missing shards are
// reported, and nothing is written then.
// @throws InputError when the folder is not a campaign folder, its plan or
// base scenario changed, or a shard file is not one this plan writes.
MergeReport merge_shards(const std::filesystem::path& folder, std::size_t jobs);

}  // namespace cot::campaign
