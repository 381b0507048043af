#include "app/campaign/campaign.h"

#include <signal.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <map>

#include "app/campaign/results.h"
#include "app/campaign/summary.h"
#include "app/campaign/trial.h"
#include "app/common/atomic_file.h"
#include "app/common/csv.h"
#include "app/common/input_file.h"
#include "app/common/json_node.h"
#include "app/common/number_text.h"
#include "app/common/printable.h"
#include "app/common/progress_bar.h"
#include "app/common/worker_pool.h"
#include "app/simulation/simulate.h"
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
  std::map<std::string, std::string> inputs;  // every file the trials read → its bytes' hash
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
  root.expect_object({"format", "plan_hash", "plan_file", "shards", "cells", "trials", "inputs"});
  const JsonNode format = root.at("format");
  if (format.string() != kStateFormat) format.fail(std::string("must be \"") + kStateFormat + "\"");
  FolderState state;
  state.plan_hash = root.at("plan_hash").string();
  state.plan_file = root.at("plan_file").string();
  state.shard_count = static_cast<std::size_t>(root.at("shards").number_in(1.0, static_cast<double>(kMaxShards)));
  // Folders started before campaign.json listed its inputs have none.
  if (const auto inputs = root.find("inputs")) {
    if (!inputs->value().is_object()) inputs->fail("must be an object of file → hash");
    for (const auto& item : inputs->value().items()) state.inputs[item.key()] = inputs->at(item.key().c_str()).string();
  }
  return state;
}

// The files the plan's trials read, the plan and its base scenario first,
// each with the hash of its bytes.
std::map<std::string, std::string> input_hashes(const Plan& plan) {
  const auto hash_of = [](const std::string& bytes) {
    Fnv1a hash;
    hash.add(bytes);
    return hash.hex();
  };
  std::map<std::string, std::string> inputs = {
      {fs::absolute(plan.file).lexically_normal().string(), hash_of(plan.text)},
      {fs::absolute(plan.scenario_file).lexically_normal().string(), hash_of(plan.scenario_text)}};
  for (const auto& file : plan.input_files)
    inputs[fs::absolute(file).lexically_normal().string()] = hash_of(read_bytes(file));
  return inputs;
}

// A folder's shards are one plan's over the same files: a mesh or plug-in
// library rebuilt between two shards would mix two worlds or two laws in
// one results.csv. The message names the file that changed where
// campaign.json lists its inputs.
void check_same_plan(const FolderState& state, const Plan& plan, const std::string& hash, const fs::path& folder) {
  if (state.plan_hash == hash) return;
  for (const auto& [file, now] : input_hashes(plan)) {
    const auto then = state.inputs.find(file);
    if (then != state.inputs.end() && then->second != now)
      throw InputError(file + ": changed since the shards of " + folder.string() + " were written (its hash was " +
                       then->second + ", it is " + now +
                       "): every shard of a campaign must read the same files; restore it or use a new --out folder");
  }
  throw InputError(state_file(folder).string() + ": plan_hash: \"" + state.plan_hash +
                   "\" is another plan's or of other files (this one's is \"" + hash +
                   "\"): the plan, its base scenario, a mesh or a plug-in library changed since the folder's shards "
                   "were written; use a new --out folder");
}

// Every shard holds at least one trial, and a folder at most kMaxShards files.
void check_shard_count(const Plan& plan, std::size_t count) {
  const std::size_t most = std::min(plan.trial_count(), kMaxShards);
  if (count > most)
    throw InputError(plan.file.string() + ": cannot be split into " + std::to_string(count) + " shards: at most " +
                     std::to_string(most) +
                     (most == kMaxShards ? " (the limit; docs/campaign-format.md, Limits)"
                                         : ", its number of trials (each shard holds one at least)"));
}

// The first name in the folder that is not hidden (the temporaries of a
// campaign being started are), or nothing for a folder that is new or empty.
std::optional<std::string> first_visible_name(const fs::path& folder) {
  std::error_code error;
  if (!fs::exists(folder, error)) return std::nullopt;
  if (!fs::is_directory(folder, error)) throw InputError(folder.string() + ": not a folder");
  for (const auto& entry : fs::directory_iterator(folder, error)) {
    const std::string name = entry.path().filename().string();
    if (name.empty() || name[0] != '.') return name;
  }
  if (error) throw InputError(folder.string() + ": cannot list the folder: " + error.message());
  return std::nullopt;
}

// The folder's shard count, after checking that it holds this plan; for a
// new folder, the one asked for or the local default. Writes nothing.
//
// A folder without campaign.json is used only when it is new or empty: the
// campaign's outputs would overwrite files of the same names. A folder found
// without campaign.json and then listed with files may have been started by
// another run in between; campaign.json is the first file a run publishes
// there, so looking for it again after the listing tells the two apart.
std::size_t shard_count_for(const Plan& plan, const std::string& hash, const fs::path& folder,
                            std::optional<std::size_t> asked) {
  if (asked) check_shard_count(plan, *asked);
  if (!fs::exists(state_file(folder))) {
    const std::optional<std::string> name = first_visible_name(folder);
    if (!name) {
      const std::size_t total = plan.trial_count();
      return asked.value_or((total + kLocalShardTrials - 1) / kLocalShardTrials);
    }
    if (!fs::exists(state_file(folder)))
      throw InputError(folder.string() + ": not a campaign folder (no campaign.json) and not empty (it holds " +
                       json(*name).dump() +
                       "): a campaign writes results.csv, summary.json, index.html and more there; use a new or "
                       "empty --out folder");
  }
  const FolderState state = read_state(folder);
  check_same_plan(state, plan, hash, folder);
  if (asked && *asked != state.shard_count)
    throw InputError(state_file(folder).string() + ": shards: the folder is split into " +
                     std::to_string(state.shard_count) + " shards, not " + std::to_string(*asked) + "; run --shard K/" +
                     std::to_string(state.shard_count) + " or use a new --out folder");
  return state.shard_count;
}

// A new folder gets campaign.json, which fixes its plan and shard count,
// then plan.json. campaign.json is created exclusively: of two runs that
// start one folder at once, the second finds the first's and is checked
// against it like any later run (another plan or split is refused). A run
// of the folder's plan writes plan.json where it is missing (one killed
// between the two files).
void start_folder(const Plan& plan, const std::string& hash, const fs::path& folder, std::size_t shard_count) {
  create_output_folder(folder);
  const ordered_json state = {{"format", kStateFormat},
                              {"plan_hash", hash},
                              {"plan_file", fs::absolute(plan.file).lexically_normal().string()},
                              {"shards", shard_count},
                              {"cells", plan.cell_count()},
                              {"trials", plan.trials},
                              {"inputs", input_hashes(plan)}};
  // Checked again whenever the file is there now, not only where it was
  // when this run looked: another run may have started the folder since.
  if (!write_text_exclusively(state_file(folder), state.dump(2) + "\n"))
    shard_count_for(plan, hash, folder, shard_count);
  if (!fs::exists(folder / "plan.json")) write_text_atomically(folder / "plan.json", plan.text);
}

std::size_t shard_begin(std::size_t total, ShardId shard) { return total * shard.index / shard.count; }
std::size_t shard_end(std::size_t total, ShardId shard) { return total * (shard.index + 1) / shard.count; }

// A shard file's first line: which plan and which shard its rows are.
std::string shard_title(const std::string& hash, ShardId shard) {
  return std::string("# ") + kShardFormat + " plan_hash=" + hash + " shard=" + std::to_string(shard.index) + "/" +
         std::to_string(shard.count) + "\n";
}

// A row's text, its two lines of header included, is at most this long: a
// bound on what a shard file may hold, so that no file makes a merge read
// for ever.
constexpr std::uintmax_t kMaxRowBytes = 1 << 20;

// Whether shard `id`'s file is there. Something there that is not a
// regular file of a shard's size at most (a link to /dev/zero, a FIFO) is
// bad input, never a finished shard.
bool shard_is_there(const fs::path& folder, ShardId id, std::size_t total) {
  const fs::path file = shard_file(folder, id);
  std::error_code error;
  if (!fs::exists(fs::symlink_status(file, error))) return false;
  const std::uintmax_t rows = shard_end(total, id) - shard_begin(total, id);
  if (const auto problem = input_file_problem(file, (rows + 2) * kMaxRowBytes))
    throw InputError(file.string() + ": " + *problem);
  return true;
}

// What every row of this plan's shards must be (docs/campaign-format.md,
// "Merge checks"), from results.csv's column table.
class RowCheck {
 public:
  RowCheck(const Plan& plan, std::string hash)
      : plan_(plan), hash_(std::move(hash)), columns_(result_columns(plan)), header_(csv_record(columns_)) {
    for (const auto& name : ResultNumbers().columns) numeric_.push_back(index(name));
    settled_column_ = index("settled");
    robots_column_ = index("N");
    warnings_column_ = index("warnings");
    outcome_column_ = index("outcome");
    failure_column_ = index(kFailureColumn);
    first_figure_column_ = failure_column_ - figure_column_count();
    for (const auto& name : {"contact_events", "min_clearance", "max_clipped_share", "clipped_share_x",
                             "clipped_share_y", "clipped_share_z"})
      ranged_.emplace(index(name), name);
    find_cells_with_obstacles();
    const auto count = std::find(columns_.begin(), columns_.end(), kRobotCountKey);
    if (count != columns_.end()) robot_count_column_ = static_cast<std::size_t>(count - columns_.begin());
    // A grid or random value of `robots` (a list of robots) sets the count
    // too; the surface placement places the base scenario's number, or
    // robots.count.
    bool robots_vary = false;
    for (const auto& g : plan.grid) robots_vary = robots_vary || g.path == kSurfaceRobotsKey;
    for (const auto& r : plan.random)
      robots_vary = robots_vary || (r.path == kSurfaceRobotsKey && r.distribution.kind != Distribution::Kind::kSurface);
    if (!robots_vary) base_robot_count_ = std::to_string(plan.base_scenario.at("robots").size());
  }

  const std::string& header() const { return header_; }

  // Reads `file`, shard `id` of the plan's trials, checking every line;
  // `numbers` (where given) gets each row's numbers and `visit` (where
  // given) each row's index and text.
  // @throws InputError naming the file and the line.
  void read(const fs::path& file, ShardId id, ResultNumbers* numbers,
            const std::function<void(std::size_t, const std::string&)>& visit) const {
    const std::size_t total = plan_.trial_count();
    const std::size_t begin = shard_begin(total, id), end = shard_end(total, id);
    std::ifstream in(file, std::ios::binary);
    if (!in) throw InputError(file.string() + ": cannot open file");
    std::string line;
    std::size_t line_number = 1;
    const auto fail = [&](const std::string& problem) {
      throw InputError(file.string() + ": line " + std::to_string(line_number) + ": " + problem);
    };
    if (!std::getline(in, line) || line + "\n" != shard_title(hash_, id))
      fail("not the first line of shard " + std::to_string(id.index) + " of " + std::to_string(id.count) +
           " of this plan (plan_hash " + hash_ + "): a shard of another plan or split, or not a shard file");
    ++line_number;
    if (!std::getline(in, line) || line + "\n" != header_) fail("not the header of this plan's results");
    std::size_t g = begin;
    for (; std::getline(in, line); ++g) {
      ++line_number;
      if (g >= end) fail("a row more than the shard's " + std::to_string(end - begin) + " trials");
      check_row(line, g, numbers, fail);
      if (visit) visit(g, line + "\n");
    }
    if (g != end)
      throw InputError(file.string() + ": has " + std::to_string(g - begin) + " rows, the shard has " +
                       std::to_string(end - begin) + " trials");
  }

 private:
  std::size_t index(const std::string& name) const {
    const auto found = std::find(columns_.begin(), columns_.end(), name);
    if (found == columns_.end()) throw std::logic_error("results.csv has no column " + name);
    return static_cast<std::size_t>(found - columns_.begin());
  }

  template <class Fail>
  void check_row(const std::string& line, std::size_t g, ResultNumbers* numbers, const Fail& fail) const {
    std::vector<std::string> fields;
    try {
      fields = split_csv_record(line);
    } catch (const std::invalid_argument& e) {
      fail(e.what());
    }
    if (fields.size() != columns_.size())
      fail("has " + std::to_string(fields.size()) + " fields, the header " + std::to_string(columns_.size()));
    const std::size_t cell = g / plan_.trials, trial = g % plan_.trials;
    if (fields[0] != std::to_string(cell) || fields[1] != std::to_string(trial))
      fail("expected the row of cell " + std::to_string(cell) + ", trial " + std::to_string(trial));
    const auto indices = plan_.grid_indices(cell);
    for (std::size_t k = 0; k < plan_.grid.size(); ++k) {
      const std::string expected = value_field(plan_.grid[k].values[indices[k]]);
      if (fields[2 + k] != expected)
        fail(plan_.grid[k].path + " is " + json(fields[2 + k]).dump() + "; cell " + std::to_string(cell) +
             " of the plan has " + json(expected).dump());
    }
    // A failed trial is its settings, empty figures and how it failed.
    const std::string& failure = fields[failure_column_];
    const std::optional<TrialFailure> kind = trial_failure(failure);
    if (!kind)
      fail("failure is " + json(failure).dump() +
           ", not empty, signal:SIG<NAME>, exit:<status>, timeout, out_of_memory or error:<message>");
    if (*kind != TrialFailure::kNone) {
      for (std::size_t c = first_figure_column_; c < failure_column_; ++c)
        if (!fields[c].empty())
          fail(columns_[c] + " is " + json(fields[c]).dump() + " for a trial that failed (" + failure +
               "): a failed trial's figures are empty");
    }
    if (numbers) numbers->failures.push_back(*kind);
    for (std::size_t n = 0; n < numeric_.size(); ++n) {
      const std::string& field = fields[numeric_[n]];
      const std::string& name = columns_[numeric_[n]];
      double value = std::numeric_limits<double>::quiet_NaN();
      if (field == "inf" || field == "-inf") {  // csv_number's infinities
        value = field == "inf" ? HUGE_VAL : -HUGE_VAL;
      } else if (!field.empty()) {
        const auto parsed = parse_finite_double(field);
        if (!parsed) fail(name + " is " + json(field).dump() + ", not a number");
        value = *parsed;
      }
      if (const auto ranged = ranged_.find(numeric_[n]); ranged != ranged_.end() && !field.empty())
        check_range(ranged->second, field, value, fail);
      if (numbers) numbers->values[n].push_back(value);
    }
    if (*kind != TrialFailure::kNone) {
      if (numbers) {
        numbers->outcomes.push_back(TrialOutcome::kNone);
        numbers->warnings.push_back(0);  // a failed trial gave no warning: every row has its entry
      }
      return;
    }
    const std::string& settled = fields[settled_column_];
    if (settled != "0" && settled != "1") fail("settled is " + json(settled).dump() + ", not 0 or 1");
    // A trial that did not settle says why (at least not_settled): text, never summarized.
    if (settled == "0" && fields[warnings_column_].find(kNotSettledCode) == std::string::npos)
      fail("warnings is " + json(fields[warnings_column_]).dump() + " for a trial that did not settle, without " +
           kNotSettledCode);
    const std::optional<std::uint8_t> codes = warning_bits(fields[warnings_column_]);
    if (!codes) fail("warnings is " + json(fields[warnings_column_]).dump() + ", not ';'-separated warning codes");
    if (numbers) numbers->warnings.push_back(*codes);
    const std::optional<TrialOutcome> outcome = trial_outcome(fields[outcome_column_]);
    if (!outcome)
      fail("outcome is " + json(fields[outcome_column_]).dump() + ", not empty, reached, blocked or moving");
    if (const auto obstacles = cell_has_obstacles_[cell]; obstacles && *obstacles != (*outcome != TrialOutcome::kNone))
      fail("outcome is " + json(fields[outcome_column_]).dump() + "; cell " + std::to_string(cell) +
           (*obstacles ? " has obstacles: reached, blocked or moving" : " has no obstacles: empty"));
    if (numbers) numbers->outcomes.push_back(*outcome);
    const std::string& robots = fields[robots_column_];
    const std::string expected_robots = robot_count_column_ ? fields[*robot_count_column_] : base_robot_count_;
    if (expected_robots.empty() ? !parse_long(robots) || *parse_long(robots) < 1 : robots != expected_robots)
      fail("N is " + json(robots).dump() + "; the plan gives " +
           (expected_robots.empty() ? std::string("a whole number >= 1") : expected_robots));
  }

  // What a run can write in the columns with a range: a count of events is
  // whole and >= 0, a clearance >= 0, a share in [0, 1].
  template <class Fail>
  static void check_range(const std::string& name, const std::string& field, double value, const Fail& fail) {
    if (name == "contact_events") {
      if (!(value >= 0.0 && std::isfinite(value) && value == std::floor(value)))
        fail(name + " is " + json(field).dump() + ", not a whole number >= 0");
    } else if (name == "min_clearance") {
      if (!(value >= 0.0)) fail(name + " is " + json(field).dump() + ", not >= 0");
    } else if (!(value >= 0.0 && value <= 1.0)) {
      fail(name + " is " + json(field).dump() + ", not a share in [0, 1]");
    }
  }

  // Whether each cell's trials have obstacles, from the base scenario and
  // the cell's grid values; unknown (either is accepted) where a random
  // value may set them.
  void find_cells_with_obstacles() {
    const auto sets_obstacles = [](const std::string& path) { return path.rfind("obstacles", 0) == 0; };
    const bool drawn = std::any_of(plan_.random.begin(), plan_.random.end(),
                                   [&](const RandomKey& r) { return sets_obstacles(r.path); });
    const bool swept =
        std::any_of(plan_.grid.begin(), plan_.grid.end(), [&](const GridKey& g) { return sets_obstacles(g.path); });
    const auto has_obstacles = [](const json& document) {
      const auto found = document.find("obstacles");
      return found != document.end() && found->is_array() && !found->empty();
    };
    const bool base = has_obstacles(plan_.base_scenario);
    cell_has_obstacles_.assign(plan_.cell_count(), drawn ? std::nullopt : std::optional<bool>(base));
    if (drawn || !swept) return;
    for (std::size_t cell = 0; cell < plan_.cell_count(); ++cell) {
      json document = plan_.base_scenario;
      const auto indices = plan_.grid_indices(cell);
      for (std::size_t k = 0; k < plan_.grid.size(); ++k)
        if (sets_obstacles(plan_.grid[k].path))
          set_key_path(&document, plan_.grid[k].path, plan_.grid[k].values[indices[k]]);
      cell_has_obstacles_[cell] = has_obstacles(document);
    }
  }

  const Plan& plan_;
  std::string hash_;
  std::vector<std::string> columns_;
  std::string header_;
  std::vector<std::size_t> numeric_;  // of ResultNumbers' columns, in its order
  std::size_t settled_column_ = 0, robots_column_ = 0, warnings_column_ = 0, outcome_column_ = 0;
  std::size_t failure_column_ = 0, first_figure_column_ = 0;
  std::map<std::size_t, std::string> ranged_;  // column → name, of those check_range checks
  std::vector<std::optional<bool>> cell_has_obstacles_;
  std::optional<std::size_t> robot_count_column_;
  std::string base_robot_count_;  // empty where a grid or random value sets the robots
};

// For the test of resumption (campaign_test.cpp): with this variable set to
// N, a run kills itself (SIGKILL, as a lost node or a time limit does) once
// it has finished N trials. Nothing else reads it.
std::optional<std::size_t> trials_before_test_kill() {
  const char* text = std::getenv("COTRANSPORT_TEST_KILL_AFTER_TRIALS");
  if (!text) return std::nullopt;
  const auto n = parse_long(text);
  if (!n || *n < 0) return std::nullopt;
  return static_cast<std::size_t>(*n);
}

// What a worker answers for a trial: its row ('R'), a law's failure it
// reports ('F', the message) or a generated scenario that is not valid
// ('I', the message: bad input, which stops the campaign).
constexpr char kTrialRow = 'R', kLawFailed = 'F', kNotValid = 'I';

std::string serve_trial(const TrialMaker& maker, const std::string& request) {
  const std::size_t g = std::stoull(request), trials = maker.plan().trials;
  try {
    return kTrialRow + maker.run(g / trials, g % trials).row;
  } catch (const LawError& e) {
    return kLawFailed + std::string(e.what());
  } catch (const InputError& e) {
    return kNotValid + std::string(e.what());
  }
}

struct TrialRow {
  std::string text;
  bool failed = false;
};

// How a request failed, as results.csv's `failure` field and for a message:
// its worker died ("died of SIGSEGV in robot 2's controller at t = 1 s"), or
// the answer is a law's reported failure (its first byte a code, then the
// message).
struct FailureText {
  std::string field, description;
};
FailureText failure_text(const WorkerOutcome& outcome) {
  if (!outcome.failure) {
    const std::string message = outcome.answer->substr(1);
    return {error_failure_field(message), message};
  }
  const WorkerFailure& f = *outcome.failure;
  return {f.field(), f.description() + " " + f.where()};
}

// What a worker answers for a kept trial run again for its trajectory: the
// trajectory written into `trials` ('W'), a row other than its shard's ('D',
// the message), or a law's failure or a scenario refused ('F', the message).
constexpr char kTrajectoryWritten = 'W', kRowDiffers = 'D';

std::string serve_kept_rerun(const TrialMaker& maker, const KeptTrial& k, const std::string& shard_row,
                             const fs::path& trials) {
  try {
    const TrialRun run = maker.run(k.cell, k.trial);
    if (run.row != shard_row)
      return kRowDiffers + ("cell " + std::to_string(k.cell) + ", trial " + std::to_string(k.trial) +
                            " run again gives another row than its shard has (was the shard written by "
                            "another build of cotransport?)");
    write_trajectory_file(trials, run.trajectory, run.setup.scenario, run.mass);
    return std::string(1, kTrajectoryWritten);
  } catch (const InputError& e) {
    return kLawFailed + std::string(e.what());
  }
}

// Trial g's row from its worker's outcome; a failure is also told on stderr,
// naming the plan, the cell and the trial.
TrialRow trial_row(const TrialMaker& maker, std::size_t g, WorkerOutcome outcome) {
  const Plan& plan = maker.plan();
  const std::size_t cell = g / plan.trials, trial = g % plan.trials;
  if (!outcome.failure) {
    const std::string& answer = *outcome.answer;
    if (answer[0] == kTrialRow) return {answer.substr(1), false};
    if (answer[0] == kNotValid) throw InputError(answer.substr(1));
  }
  const auto [failure, description] = failure_text(outcome);
  std::fprintf(stderr, "warning: %s: cell %zu, trial %zu failed (%s): %s\n", printable(plan.file.string()).c_str(),
               cell, trial, outcome.failure ? failure.c_str() : "error", printable(description).c_str());
  return {maker.failed_row(cell, trial, failure), true};
}

// A shard being run: its rows fill in as its trials finish, in any order;
// they are made when its first trial starts and freed once it is written,
// so that a run holds the rows of the few shards in progress.
struct ShardWork {
  ShardId id;
  std::size_t begin = 0, end = 0;
  std::vector<std::string> rows;
  std::size_t remaining = 0;
};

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
  for (const auto& file : plan.input_files) hash.add(read_bytes(file));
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
  // first_trial[w]: how many trials of the run come before work[w]'s.
  std::vector<std::size_t> first_trial;
  std::size_t trial_count = 0;
  for (std::size_t k = 0; k < report.shard_count; ++k) {
    const ShardId id{k, report.shard_count};
    if (options.shard && options.shard->index != k) continue;
    if (shard_is_there(folder, id, total)) {
      ++report.shards_skipped;
      continue;
    }
    const std::size_t begin = shard_begin(total, id), end = shard_end(total, id);
    work.push_back({id, begin, end, {}, end - begin});
    first_trial.push_back(trial_count);
    trial_count += end - begin;
  }
  // The i-th trial of the run, as (shard, trial index).
  const auto trial_at = [&](std::size_t i) {
    const std::size_t w =
        static_cast<std::size_t>(std::upper_bound(first_trial.begin(), first_trial.end(), i) - first_trial.begin()) - 1;
    return std::make_pair(w, work[w].begin + (i - first_trial[w]));
  };

  // The first trial of each cell to run is set up before anything is
  // written, so that a combination of grid values the scenario refuses is
  // bad input that leaves nothing behind (each trial is checked again as it
  // runs: draws may be refused too).
  const TrialMaker maker(plan);
  {
    ProgressBar bar(static_cast<long long>(work.size()), options.progress, "checking " + plan.name, "shards");
    std::optional<std::size_t> last_cell;
    for (std::size_t w = 0; w < work.size(); ++w) {
      for (std::size_t g = work[w].begin; g < work[w].end; g = (g / plan.trials + 1) * plan.trials) {
        if (last_cell != g / plan.trials) maker.setup(g / plan.trials, g % plan.trials);
        last_cell = g / plan.trials;
      }
      bar.update(static_cast<long long>(w + 1));
    }
  }
  start_folder(plan, hash, folder, report.shard_count);
  create_output_folder(folder / "shards");
  // What killed writers left. Not from a shard: on storage that cluster
  // nodes share, a temporary's process id may be a live process elsewhere.
  if (!options.shard) remove_stale_temporaries(folder / "shards");

  const std::string header = csv_record(result_columns(plan));
  const auto write_shard = [&](const ShardWork& shard) {
    std::string text = shard_title(hash, shard.id) + header;
    for (const auto& row : shard.rows) text += row;
    write_text_atomically(shard_file(folder, shard.id), text);
  };

  const std::optional<std::size_t> kill_after = trials_before_test_kill();
  ProgressBar bar(static_cast<long long>(trial_count), options.progress, "campaign " + plan.name, "trials");
  std::size_t done = 0;
  // Each trial in a worker process (one per job): a law that crashes, exits,
  // hangs or takes too much memory costs that trial, which is a row with
  // its `failure`, and the worker is replaced for the next.
  WorkerPool workers(
      options.jobs, [&](const std::string& request) { return serve_trial(maker, request); },
      WorkerLimits{plan.limits.seconds, plan.limits.memory_mb});
  workers.run(
      trial_count, [&](std::size_t i) { return std::to_string(trial_at(i).second); },
      [&](std::size_t i, WorkerOutcome outcome) {
        const auto [w, g] = trial_at(i);
        ShardWork& shard = work[w];
        if (shard.rows.empty()) shard.rows.resize(shard.end - shard.begin);
        TrialRow row = trial_row(maker, g, std::move(outcome));
        report.trials_failed += row.failed;
        shard.rows[g - shard.begin] = std::move(row.text);
        if (--shard.remaining == 0) {
          write_shard(shard);
          shard.rows = {};
        }
        bar.update(static_cast<long long>(++done));
        if (kill_after && done >= *kill_after) ::kill(::getpid(), SIGKILL);
      });
  report.shards_run = work.size();
  report.trials_run = trial_count;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

MergeReport merge_shards(const fs::path& folder, std::size_t jobs) {
  const FolderState state = read_state(folder);
  const Plan plan = load_plan_copy(folder / "plan.json", state.plan_file);
  const std::string hash = plan_hash(plan);
  check_same_plan(state, plan, hash, folder);
  check_shard_count(plan, state.shard_count);

  MergeReport report;
  const std::size_t total = plan.trial_count();
  for (std::size_t k = 0; k < state.shard_count; ++k)
    if (!shard_is_there(folder, {k, state.shard_count}, total))
      report.missing.push_back(shard_file(folder, {k, state.shard_count}));
  if (!report.missing.empty()) return report;

  // Three reads of the shards, each checking every row, so that the merge
  // holds a few numbers per trial rather than the rows: the numbers, then
  // the kept trials' rows, then results.csv streamed from the files.
  const RowCheck check(plan, hash);
  const auto shard_of = [&](std::size_t g) {
    // ⌊g·M/T⌋ starts at or before g; the shard holding g is it or a later one.
    ShardId id{g * state.shard_count / total, state.shard_count};
    while (shard_end(total, id) <= g) ++id.index;
    return id;
  };
  ResultNumbers numbers;
  for (auto& column : numbers.values) column.reserve(total);
  for (std::size_t k = 0; k < state.shard_count; ++k)
    check.read(shard_file(folder, {k, state.shard_count}), {k, state.shard_count}, &numbers, nullptr);
  report.trials = total;

  const std::vector<KeptTrial> kept = worst_trials(plan, numbers);
  std::map<std::size_t, std::string> kept_rows;  // by trial index
  for (const auto& k : kept) kept_rows[k.cell * plan.trials + k.trial];
  std::optional<std::size_t> last_shard;
  for (const auto& [g, row] : kept_rows) {
    const ShardId id = shard_of(g);
    if (last_shard == id.index) continue;
    last_shard = id.index;
    check.read(shard_file(folder, id), id, nullptr, [&](std::size_t i, const std::string& line) {
      const auto found = kept_rows.find(i);
      if (found != kept_rows.end()) found->second = line;
    });
  }

  // Trials are pure: the kept ones are run again for their trajectories, in
  // worker processes as the trials ran. A law that fails on some runs only
  // may fail there: that costs the kept trial its trajectory, not the merge.
  if (!kept.empty()) {
    const fs::path trials = folder / "trials";
    create_output_folder(trials);
    const TrialMaker maker(plan);
    const auto shard_row = [&](const KeptTrial& k) -> const std::string& {
      return kept_rows.at(k.cell * plan.trials + k.trial);
    };
    WorkerPool workers(
        jobs,
        [&](const std::string& request) {
          const KeptTrial& k = kept[std::stoull(request)];
          return serve_kept_rerun(maker, k, shard_row(k), trials);
        },
        WorkerLimits{plan.limits.seconds, plan.limits.memory_mb});
    workers.run(
        kept.size(), [](std::size_t i) { return std::to_string(i); },
        [&](std::size_t i, WorkerOutcome outcome) {
          if (!outcome.failure) {
            const std::string& answer = *outcome.answer;
            if (answer[0] == kTrajectoryWritten) return;
            if (answer[0] == kRowDiffers) throw std::runtime_error(answer.substr(1));
          }
          const auto [failure, description] = failure_text(outcome);
          std::fprintf(stderr,
                       "warning: %s: kept cell %zu, trial %zu failed when run again for its trajectory (%s): %s\n",
                       printable(plan.file.string()).c_str(), kept[i].cell, kept[i].trial,
                       outcome.failure ? failure.c_str() : "error", printable(description).c_str());
          report.kept_failed.push_back(kept[i]);
        });
    write_site(trials);
  }
  report.kept = kept.size();
  write_text_atomically(folder / "results.csv", [&](const TextSink& sink) {
    std::string text = check.header();
    for (std::size_t k = 0; k < state.shard_count; ++k) {
      check.read(shard_file(folder, {k, state.shard_count}), {k, state.shard_count}, nullptr,
                 [&](std::size_t, const std::string& line) {
                   text += line;
                   if (text.size() >= (1 << 20)) {
                     sink(text);
                     text.clear();
                   }
                 });
    }
    sink(text);
  });
  // summary.json lists the kept trials that have their trajectories.
  std::vector<KeptTrial> written;
  for (const KeptTrial& k : kept)
    if (std::none_of(report.kept_failed.begin(), report.kept_failed.end(),
                     [&](const KeptTrial& f) { return f.cell == k.cell && f.trial == k.trial; }))
      written.push_back(k);
  report.summary = summary_json(plan, hash, numbers, written);
  write_text_atomically(folder / "summary.json", report.summary.dump(2) + "\n");
  write_campaign_report(folder);
  return report;
}

}  // namespace cot::campaign
