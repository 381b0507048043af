#pragma once
// Campaign plans (format cotransport.campaign/1, docs/campaign-format.md):
// read strictly, like scenarios. Every error names the plan file, the plan
// key path and the value, and every key a plan sets is checked by applying
// it to the base scenario and reading the result as a scenario file.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace cot::campaign {

inline constexpr const char* kPlanFormat = "cotransport.campaign/1";
// The key path of the number of robots that `robots: {"surface": true}` places.
inline constexpr const char* kRobotCountKey = "robots.count";
// The random key that places the robots on the payload's surface.
inline constexpr const char* kSurfaceRobotsKey = "robots";

// Limits a machine can meet (docs/campaign-format.md, "Limits"): every
// cell's first trial is set up before a run writes anything (a scenario read
// each), and the merge keeps a few numbers per trial in memory.
inline constexpr std::size_t kMaxCells = 100000;
inline constexpr std::size_t kMaxTrials = 10000000;  // in all cells together

struct RandomKey;

struct Distribution {
  enum class Kind { kUniform, kNormal, kInteger, kChoice, kRotation, kSurface, kList };
  Kind kind = Kind::kUniform;
  // kUniform: per element; `vector` says whether the plan gave arrays.
  std::vector<double> low, high;
  bool vector = false;
  double mean = 0.0, sd = 0.0;          // kNormal
  std::int64_t first = 0, last = 0;     // kInteger, inclusive; kList: how many elements
  std::vector<nlohmann::json> choices;  // kChoice
  nlohmann::json element;               // kList: the element each drawn one starts from
  std::vector<RandomKey> each;          // kList: drawn afresh in each element, key paths within it
};

struct GridKey {
  std::string path;
  std::vector<nlohmann::json> values;
};

struct RandomKey {
  std::string path;
  Distribution distribution;
};

// What one trial may take (plan key `limits`): past either, the worker
// running it is ended and the trial is a failure (docs/campaign-format.md,
// "Trials in worker processes").
struct TrialLimits {
  double seconds = 3600.0;               // limits.trial_seconds: wall time
  std::optional<std::size_t> memory_mb;  // limits.trial_memory_mb: a worker's address space
};

// The most elements a list distribution may draw.
inline constexpr std::int64_t kMaxListElements = 1000;

// Element `index` of a drawn list before its own draws: the list's element,
// with a `name` it gives made "<name>-<index>" (names in a list must differ).
nlohmann::json list_element(const Distribution& list, std::size_t index);

struct KeepRule {
  std::size_t worst = 0;
  std::string by;  // a numeric results.csv column
};

// What a whole campaign writes, estimated from the plan before any work
// (docs/campaign-format.md, "Limits"): results.csv from its columns, the
// kept trials' files from the base scenario's duration and output rate and
// the most robots a trial can have.
struct OutputEstimate {
  std::uintmax_t results_bytes = 0;  // results.csv; the shard files hold as much again
  std::size_t kept_trials = 0;
  std::uintmax_t kept_bytes = 0;  // trials/: each kept trial's trajectory and packed files
};
// A plan whose kept trials would take more is refused at keep.worst.
inline constexpr std::uintmax_t kMaxKeptBytes = 20000000000;

// `bytes` for people: "340 kB", "7.6 MB", "76 GB".
std::string byte_size_text(std::uintmax_t bytes);

struct Plan {
  std::filesystem::path file;  // where it was read from, for messages
  std::string text;            // the file's bytes, as read
  std::string name;
  std::string title;
  std::filesystem::path scenario_file;  // resolved against the plan's folder
  std::string scenario_text;            // its bytes, as read
  nlohmann::json base_scenario;         // its document
  // The files a trial reads besides the plan and the base scenario: the
  // meshes (payload and obstacles) and plug-in libraries of the base
  // scenario and of the grid and random values, each once. The plan's hash
  // covers their bytes too.
  std::vector<std::filesystem::path> input_files;
  std::uint64_t seed = 0;
  std::size_t trials = 0;  // per cell
  std::vector<GridKey> grid;
  std::vector<RandomKey> random;  // in the order the plan writes them
  std::optional<KeepRule> keep;
  TrialLimits limits;
  OutputEstimate output;

  // The Cartesian product of the grid values; 1 without a grid. At most
  // kMaxCells, and trial_count() at most kMaxTrials: load_plan checks both.
  std::size_t cell_count() const;
  std::size_t trial_count() const { return cell_count() * trials; }
  // The value index of every grid key in `cell`: the last key varies fastest.
  std::vector<std::size_t> grid_indices(std::size_t cell) const;
  bool places_robots_on_surface() const;
};

// Reads and checks `file`; @throws InputError naming the plan file, the key
// path and the value.
Plan load_plan(const std::filesystem::path& file);

// The same for a copy of a plan (a campaign folder's plan.json) made from
// `origin`, the plan file whose folder relative scenario paths start from.
Plan load_plan_copy(const std::filesystem::path& copy, const std::filesystem::path& origin);

// The bytes of `file`. @throws InputError naming it when it cannot be read.
std::string read_bytes(const std::filesystem::path& file);

// Sets `path` (dot-separated keys; a number indexes an array) in `document`
// to `value`, creating missing objects on the way; `null` removes the key
// instead (nothing to do where it is not there), except from a list, whose
// later elements would move.
// @throws std::invalid_argument describing the problem (a scalar or an array
// index on the way that does not exist).
void set_key_path(nlohmann::json* document, const std::string& path, const nlohmann::json& value);

}  // namespace cot::campaign
