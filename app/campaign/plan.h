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

struct Distribution {
  enum class Kind { kUniform, kNormal, kInteger, kChoice, kRotation, kSurface };
  Kind kind = Kind::kUniform;
  // kUniform: per element; `vector` says whether the plan gave arrays.
  std::vector<double> low, high;
  bool vector = false;
  double mean = 0.0, sd = 0.0;          // kNormal
  std::int64_t first = 0, last = 0;     // kInteger, inclusive
  std::vector<nlohmann::json> choices;  // kChoice
};

struct GridKey {
  std::string path;
  std::vector<nlohmann::json> values;
};

struct RandomKey {
  std::string path;
  Distribution distribution;
};

struct KeepRule {
  std::size_t worst = 0;
  std::string by;  // a numeric results.csv column
};

struct Plan {
  std::filesystem::path file;  // where it was read from, for messages
  std::string text;            // the file's bytes, as read
  std::string name;
  std::string title;
  std::filesystem::path scenario_file;            // resolved against the plan's folder
  std::string scenario_text;                      // its bytes, as read
  nlohmann::json base_scenario;                   // its document
  std::vector<std::filesystem::path> mesh_files;  // the base scenario's meshes, which its hash covers too
  std::uint64_t seed = 0;
  std::size_t trials = 0;  // per cell
  std::vector<GridKey> grid;
  std::vector<RandomKey> random;  // in the order the plan writes them
  std::optional<KeepRule> keep;

  // The Cartesian product of the grid values; 1 without a grid.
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
// to `value`, creating missing objects on the way.
// @throws std::invalid_argument describing the problem (a scalar or an array
// index on the way that does not exist).
void set_key_path(nlohmann::json* document, const std::string& path, const nlohmann::json& value);

}  // namespace cot::campaign
