#include "app/campaign/campaign.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <functional>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/campaign/results.h"
#include "app/campaign/summary.h"
#include "app/campaign/trial.h"
#include "app/common/atomic_file.h"
#include "app/common/csv.h"
#include "app/common/json_node.h"
#include "app/common/number_text.h"
#include "app/common/progress_bar.h"
#include "app/site/campaign_report.h"
#include "app/site/site.h"
#include "app/trajectory/trajectory_json.h"

namespace cot::campaign {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

struct FolderState {
  std::string plan_hash;
  fs::path plan_file;  // the plan the folder's plan.json was copied from
  std::size_t shard_count = 0;
};

fs::path state_file(const fs::path& folder) { return folder / "campaign.json"; }

class Fnv1a {
 public:
  // Each part with its length first, so that no two splits of the same
  // bytes hash alike.
  void add(const std::string& bytes) {
    const std::uint64_t size = bytes.size();
    for (int i = 0; i < 8; ++i) add_byte(static_cast<unsigned char>(size >> (8 * i)));
    for (const char c : bytes) add_byte(static_cast<unsigned char>(c));
  }
  std::string hex() const {
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
    return text;
  }

 private:
  void add_byte(unsigned char byte) {
    hash_ ^= byte;
    hash_ *= 0x100000001b3ULL;
  }
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

FolderState read_state(const fs::path& folder) {
  const std::string file = state_file(folder).string();
  if (!fs::exists(file)) throw InputError(folder.string() + ": not a campaign folder (no campaign.json)");
  const json document = read_json_file(file);
  const JsonNode root(document, "", file);
  root.expect_object({"format", "plan_hash", "plan_file", "shards", "cells", "trials"});
  const JsonNode format = root.at("format");
  if (format.string() != kStateFormat) format.fail(std::string("must be \"") + kStateFormat + "\"");
  FolderState state;
  state.plan_hash = root.at("plan_hash").string();
  state.plan_file = root.at("plan_file").string();
  state.shard_count = static_cast<std::size_t>(root.at("shards").number_in(1.0, 1e9));
  return state;
}

void check_same_plan(const FolderState& state, const std::string& hash, const fs::path& folder) {
  if (state.plan_hash != hash)
    throw InputError(state_file(folder).string() + ": plan_hash: \"" + state.plan_hash +
                     "\" is another plan's or base scenario's (this one's is \"" + hash +
                     "\"): they changed since the folder's shards were written; use a new --out folder");
}

// The folder's shard count, after checking that it holds this plan; for a
// new folder, the one asked for or the local default. Writes nothing.
std::size_t shard_count_for(const Plan& plan, const std::string& hash, const fs::path& folder,
                            std::optional<std::size_t> asked) {
  if (!fs::exists(state_file(folder))) {
    const std::size_t total = plan.trial_count();
    return asked.value_or((total + kLocalShardTrials - 1) / kLocalShardTrials);
  }
  const FolderState state = read_state(folder);
  check_same_plan(state, hash, folder);
  if (asked && *asked != state.shard_count)
    throw InputError(state_file(folder).string() + ": shards: the folder is split into " +
                     std::to_string(state.shard_count) + " shards, not " + std::to_string(*asked) + "; run --shard K/" +
                     std::to_string(state.shard_count) + " or use a new --out folder");
  return state.shard_count;
}

// A new folder gets plan.json and campaign.json, which fix its plan and
// shard count.
void start_folder(const Plan& plan, const std::string& hash, const fs::path& folder, std::size_t shard_count) {
  if (fs::exists(state_file(folder))) return;
  create_output_folder(folder);
  write_text_atomically(folder / "plan.json", plan.text);
  const ordered_json state = {{"format", kStateFormat},
                              {"plan_hash", hash},
                              {"plan_file", fs::absolute(plan.file).lexically_normal().string()},
                              {"shards", shard_count},
                              {"cells", plan.cell_count()},
                              {"trials", plan.trials}};
  write_text_atomically(state_file(folder), state.dump(2) + "\n");
}

std::size_t shard_begin(std::size_t total, ShardId shard) { return total * shard.index / shard.count; }
std::size_t shard_end(std::size_t total, ShardId shard) { return total * (shard.index + 1) / shard.count; }

// A shard being run: its rows fill in as its trials finish, in any order.
struct ShardWork {
  ShardId id;
  std::size_t begin = 0;
  std::vector<std::string> rows;
  std::size_t remaining = 0;
};

// The rows of one shard file, checked against what the plan writes.
std::vector<std::string> read_shard(const fs::path& file, const std::string& header, const Plan& plan,
                                    std::size_t begin, std::size_t end) {
  std::istringstream in(read_bytes(file));
  std::string line;
  if (!std::getline(in, line) || line + "\n" != header)
    throw InputError(file.string() + ": line 1: not the header of this plan's results");
  std::vector<std::string> rows;
  for (std::size_t g = begin; std::getline(in, line); ++g) {
    const std::string expected = std::to_string(g / plan.trials) + "," + std::to_string(g % plan.trials) + ",";
    if (g >= end || line.rfind(expected, 0) != 0)
      throw InputError(file.string() + ": line " + std::to_string(rows.size() + 2) + ": expected the row of cell " +
                       std::to_string(g / plan.trials) + ", trial " + std::to_string(g % plan.trials));
    rows.push_back(line + "\n");
  }
  if (rows.size() != end - begin)
    throw InputError(file.string() + ": has " + std::to_string(rows.size()) + " rows, the shard has " +
                     std::to_string(end - begin) + " trials");
  return rows;
}

// Calls work(i) for every i < count on `jobs` threads (this one among them),
// taking the i in order; the first exception stops the others from taking
// more and passes on once all have stopped.
void parallel_for(std::size_t count, std::size_t jobs, const std::function<void(std::size_t)>& work) {
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      for (std::size_t i = next++; i < count && !failed; i = next++) work(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t j = 1; j < std::min(jobs, count); ++j) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace

std::size_t prepare_folder(const Plan& plan, const fs::path& folder, std::optional<std::size_t> shard_count) {
  const std::string hash = plan_hash(plan);
  const std::size_t count = shard_count_for(plan, hash, folder, shard_count);
  // As run_shards does for the cells it runs: a grid combination the
  // scenario refuses is bad input before anything is written.
  const TrialMaker maker(plan);
  for (std::size_t cell = 0; cell < plan.cell_count(); ++cell) maker.setup(cell, 0);
  start_folder(plan, hash, folder, count);
  return count;
}

std::optional<ShardId> parse_shard(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  const auto index = parse_long(text.substr(0, slash));
  const auto count = parse_long(text.substr(slash + 1));
  if (!index || !count || *index < 0 || *count < 1 || *index >= *count) return std::nullopt;
  return ShardId{static_cast<std::size_t>(*index), static_cast<std::size_t>(*count)};
}

std::string plan_hash(const Plan& plan) {
  Fnv1a hash;
  hash.add(plan.text);
  hash.add(plan.scenario_text);
  for (const auto& mesh : plan.mesh_files) hash.add(read_bytes(mesh));
  return hash.hex();
}

fs::path shard_file(const fs::path& folder, ShardId shard) {
  return folder / "shards" / ("shard-" + std::to_string(shard.index) + "-of-" + std::to_string(shard.count) + ".csv");
}

RunReport run_shards(const Plan& plan, const fs::path& folder, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  RunReport report;
  const std::string hash = plan_hash(plan);
  report.shard_count = shard_count_for(plan, hash, folder,
                                       options.shard ? std::optional<std::size_t>(options.shard->count) : std::nullopt);

  const std::size_t total = plan.trial_count();
  std::vector<ShardWork> work;
  for (std::size_t k = 0; k < report.shard_count; ++k) {
    const ShardId id{k, report.shard_count};
    if (options.shard && options.shard->index != k) continue;
    if (fs::exists(shard_file(folder, id))) {
      ++report.shards_skipped;
      continue;
    }
    const std::size_t begin = shard_begin(total, id), end = shard_end(total, id);
    work.push_back({id, begin, std::vector<std::string>(end - begin), end - begin});
  }
  // Every trial to run, in order, as (shard, trial index).
  std::vector<std::pair<std::size_t, std::size_t>> trials;
  for (std::size_t w = 0; w < work.size(); ++w)
    for (std::size_t g = work[w].begin; g < work[w].begin + work[w].rows.size(); ++g) trials.emplace_back(w, g);

  // The first trial of each cell to run is set up before anything is
  // written, so that a combination of grid values the scenario refuses is
  // bad input that leaves nothing behind (each trial is checked again as it
  // runs: draws may be refused too).
  const TrialMaker maker(plan);
  for (std::size_t i = 0; i < trials.size(); ++i) {
    const std::size_t cell = trials[i].second / plan.trials;
    if (i == 0 || trials[i - 1].second / plan.trials != cell) maker.setup(cell, trials[i].second % plan.trials);
  }
  start_folder(plan, hash, folder, report.shard_count);
  create_output_folder(folder / "shards");
  // What killed writers left. Not from a shard: on storage that cluster
  // nodes share, a temporary's process id may be a live process elsewhere.
  if (!options.shard) remove_stale_temporaries(folder / "shards");

  const std::string header = csv_record(result_columns(plan));
  const auto write_shard = [&](const ShardWork& shard) {
    std::string text = header;
    for (const auto& row : shard.rows) text += row;
    write_text_atomically(shard_file(folder, shard.id), text);
  };
  // A shard with no trials (more shards than trials) is complete at once.
  for (const auto& shard : work)
    if (shard.rows.empty()) write_shard(shard);

  ProgressBar bar(static_cast<long long>(trials.size()), options.progress, "campaign " + plan.name, "trials");
  std::mutex mutex;  // guards the shards' counts and the bar
  std::size_t done = 0;
  parallel_for(trials.size(), options.jobs, [&](std::size_t i) {
    const auto [w, g] = trials[i];
    ShardWork& shard = work[w];
    shard.rows[g - shard.begin] = maker.run(g / plan.trials, g % plan.trials).row;
    bool shard_done = false;
    {
      std::lock_guard<std::mutex> lock(mutex);
      shard_done = --shard.remaining == 0;
      bar.update(static_cast<long long>(++done));
    }
    if (shard_done) write_shard(shard);
  });

  report.shards_run = work.size();
  report.trials_run = trials.size();
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

MergeReport merge_shards(const fs::path& folder, std::size_t jobs) {
  const FolderState state = read_state(folder);
  const Plan plan = load_plan_copy(folder / "plan.json", state.plan_file);
  const std::string hash = plan_hash(plan);
  check_same_plan(state, hash, folder);

  MergeReport report;
  for (std::size_t k = 0; k < state.shard_count; ++k)
    if (!fs::exists(shard_file(folder, {k, state.shard_count})))
      report.missing.push_back(shard_file(folder, {k, state.shard_count}));
  if (!report.missing.empty()) return report;

  ResultRows results;
  results.columns = result_columns(plan);
  const std::string header = csv_record(results.columns);
  std::string text = header;
  std::vector<std::string> lines;
  const std::size_t total = plan.trial_count();
  for (std::size_t k = 0; k < state.shard_count; ++k) {
    const ShardId id{k, state.shard_count};
    for (auto& row : read_shard(shard_file(folder, id), header, plan, shard_begin(total, id), shard_end(total, id))) {
      text += row;
      results.rows.push_back(split_csv_record(row.substr(0, row.size() - 1)));
      lines.push_back(std::move(row));
    }
  }
  report.trials = results.rows.size();

  // Trials are pure: the kept ones are run again for their trajectories.
  const std::vector<KeptTrial> kept = worst_trials(plan, results);
  if (!kept.empty()) {
    const fs::path trials = folder / "trials";
    create_output_folder(trials);
    const TrialMaker maker(plan);
    parallel_for(kept.size(), jobs, [&](std::size_t i) {
      const KeptTrial& k = kept[i];
      const TrialRun run = maker.run(k.cell, k.trial);
      if (run.row != lines[k.cell * plan.trials + k.trial])
        throw std::runtime_error("cell " + std::to_string(k.cell) + ", trial " + std::to_string(k.trial) +
                                 " run again gives another row than its shard has (was the shard written by "
                                 "another build of cotransport?)");
      write_trajectory_file(trials, run.trajectory, run.setup.scenario, run.mass);
    });
    write_site(trials);
  }
  report.kept = kept.size();
  write_text_atomically(folder / "results.csv", text);
  write_text_atomically(folder / "summary.json", summary_json(plan, hash, results, kept).dump(2) + "\n");
  write_campaign_report(folder);
  return report;
}

}  // namespace cot::campaign
