#include "app/campaign/plan.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "app/campaign/results.h"
#include "app/common/input_file.h"
#include "app/common/json_node.h"
#include "app/common/run_name.h"
#include "app/scenario/scenario_file.h"

namespace cot::campaign {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr std::int64_t kMaxInteger = std::int64_t{1} << 53;  // every integer up to it is exact in a double
constexpr std::int64_t kMaxTrials = 1000000000;              // in all cells together
constexpr std::int64_t kMaxRobots = 1000;

// The range is written out in digits: "from 1 to 1000000000", not 1e+09.
std::int64_t whole_number(const JsonNode& node, std::int64_t min, std::int64_t max) {
  const double x = node.number();
  if (!(x >= static_cast<double>(min) && x <= static_cast<double>(max) && x == std::floor(x)))
    node.fail("must be a whole number from " + std::to_string(min) + " to " + std::to_string(max));
  return static_cast<std::int64_t>(x);
}

class PlanReader {
 public:
  PlanReader(const std::filesystem::path& read_from, const std::filesystem::path& origin)
      : file_(read_from.string()), origin_(origin) {
    plan_.file = read_from;
    document_ = read_json_file(file_);  // strict: repeated keys, ranges, depth
    plan_.text = read_bytes(read_from);
    // The same bytes once more, keeping the order keys are written in: the
    // grid's cells and the random streams follow it.
    written_ = ordered_json::parse(plan_.text);
  }

  Plan read() {
    const JsonNode root(document_, "", file_);
    root.expect_object({"format", "name", "title", "scenario", "seed", "trials", "grid", "random", "keep"});
    const JsonNode format = root.at("format");
    if (format.string() != kPlanFormat) format.fail(std::string("must be \"") + kPlanFormat + "\"");
    const JsonNode name = root.at("name");
    plan_.name = name.string();
    if (!is_valid_run_name(plan_.name)) name.fail(kRunNameRule);
    plan_.title = plan_.name;
    if (auto title = root.find("title")) {
      plan_.title = title->string();
      // Each trial's title is this one and ": cell C, trial T" (at most 40 bytes).
      if (plan_.title.size() > kMaxTitleBytes - 40)
        title->fail("must be at most " + std::to_string(kMaxTitleBytes - 40) +
                    " bytes (each trial's title adds its cell and trial to it)");
    }
    plan_.seed = root.at("seed").unsigned_integer();
    const JsonNode trials = root.at("trials");
    plan_.trials = static_cast<std::size_t>(whole_number(trials, 1, kMaxTrials));
    read_base_scenario(root.at("scenario"));
    if (auto grid = root.find("grid")) read_grid(*grid);
    if (auto random = root.find("random")) read_random(*random);
    if (static_cast<double>(plan_.cell_count()) * static_cast<double>(plan_.trials) > kMaxTrials)
      trials.fail("gives " + std::to_string(plan_.cell_count()) + " cells of " + std::to_string(plan_.trials) +
                  " trials, more than the limit of 1e9 trials");
    check_robot_count_keys(root);
    check_trial_names(name);
    if (auto keep = root.find("keep")) read_keep(*keep);
    return std::move(plan_);
  }

 private:
  void read_base_scenario(const JsonNode& node) {
    plan_.scenario_file = origin_.parent_path() / node.string();
    try {
      plan_.base_scenario = read_json_file(plan_.scenario_file.string());
      plan_.scenario_text = read_bytes(plan_.scenario_file);
      const Scenario base = parse_scenario(plan_.base_scenario, plan_.scenario_file);
      add_mesh_files(base.payload.shape, plan_.scenario_file.parent_path());
    } catch (const InputError& e) {
      node.fail(std::string("the base scenario is not valid: ") + e.what());
    }
  }

  void add_mesh_files(const Shape& shape, const std::filesystem::path& folder) {
    if (const auto* mesh = std::get_if<MeshShape>(&shape)) plan_.mesh_files.push_back(folder / mesh->file);
    if (const auto* compound = std::get_if<CompoundShape>(&shape))
      for (const auto& part : compound->parts) add_mesh_files(part.shape, folder);
  }

  void read_grid(const JsonNode& grid) {
    if (!grid.value().is_object()) grid.fail("must be an object of key path → list of values");
    for (const auto& item : written_.at("grid").items()) {
      const JsonNode values = grid.at(item.key().c_str());
      if (values.array_size() == 0) values.fail("must list at least one value");
      GridKey key{item.key(), {}};
      for (std::size_t i = 0; i < values.array_size(); ++i) {
        const JsonNode value = values.element(i);
        check_setting(value, key.path, value.value());
        key.values.push_back(value.value());
      }
      plan_.grid.push_back(std::move(key));
    }
  }

  void read_random(const JsonNode& random) {
    if (!random.value().is_object()) random.fail("must be an object of key path → distribution");
    for (const auto& item : written_.at("random").items()) {
      const std::string& path = item.key();
      const JsonNode node = random.at(path.c_str());
      for (const auto& g : plan_.grid)
        if (g.path == path) node.fail("is set by grid." + path + " too; a key is swept or drawn, not both");
      plan_.random.push_back({path, read_distribution(node, path)});
    }
  }

  Distribution read_distribution(const JsonNode& node, const std::string& path) {
    const char* kKinds = "\"uniform\", \"normal\", \"integer\", \"choice\" or \"rotation\"";
    if (!node.value().is_object() || node.value().size() != 1)
      node.fail(std::string("must be an object with one distribution: ") + kKinds +
                (path == kSurfaceRobotsKey ? ", or {\"surface\": true}" : ""));
    const std::string kind = node.value().begin().key();
    const JsonNode spec = node.at(kind.c_str());
    Distribution d;
    if (kind == "surface" && path == kSurfaceRobotsKey) {
      if (!spec.boolean()) spec.fail("must be true (leave the key out to keep the base scenario's robots)");
      d.kind = Distribution::Kind::kSurface;
    } else if (kind == "uniform") {
      d = read_uniform(spec, path);
    } else if (kind == "normal") {
      if (spec.array_size() != 2) spec.fail("must be [mean, standard deviation]");
      d.kind = Distribution::Kind::kNormal;
      d.mean = spec.element(0).number();
      d.sd = spec.element(1).non_negative();
      check_setting(spec.element(0), path, d.mean);
    } else if (kind == "integer") {
      if (spec.array_size() != 2) spec.fail("must be [lowest, highest] (both included)");
      d.kind = Distribution::Kind::kInteger;
      d.first = whole_number(spec.element(0), -kMaxInteger, kMaxInteger);
      d.last = whole_number(spec.element(1), -kMaxInteger, kMaxInteger);
      if (d.last < d.first) spec.fail("must have lowest <= highest");
      check_setting(spec.element(0), path, d.first);
      check_setting(spec.element(1), path, d.last);
    } else if (kind == "choice") {
      if (spec.array_size() == 0) spec.fail("must list at least one value");
      d.kind = Distribution::Kind::kChoice;
      for (std::size_t i = 0; i < spec.array_size(); ++i) {
        check_setting(spec.element(i), path, spec.element(i).value());
        d.choices.push_back(spec.element(i).value());
      }
    } else if (kind == "rotation") {
      if (spec.string() != "uniform") spec.fail("must be \"uniform\" (uniform over all rotations)");
      d.kind = Distribution::Kind::kRotation;
      check_setting(spec, path, json::array({0.0, 0.0, 0.0}));
    } else {
      node.fail("has unknown distribution \"" + kind + "\"; must be " + kKinds +
                (path == kSurfaceRobotsKey ? ", or {\"surface\": true}" : ""));
    }
    if (path == kRobotCountKey && d.kind != Distribution::Kind::kInteger && d.kind != Distribution::Kind::kChoice)
      node.fail("must be an \"integer\" or \"choice\" distribution (a number of robots)");
    return d;
  }

  Distribution read_uniform(const JsonNode& spec, const std::string& path) {
    if (spec.array_size() != 2) spec.fail("must be [low, high]: two numbers or two vectors of one length");
    Distribution d;
    d.kind = Distribution::Kind::kUniform;
    const JsonNode low = spec.element(0), high = spec.element(1);
    d.vector = low.value().is_array();
    if (d.vector) {
      if (!high.value().is_array() || low.array_size() != high.array_size() || low.array_size() == 0)
        spec.fail("must be [low, high] with low and high vectors of one length");
      for (std::size_t i = 0; i < low.array_size(); ++i) {
        d.low.push_back(low.element(i).number());
        d.high.push_back(high.element(i).number());
      }
    } else {
      d.low = {low.number()};
      d.high = {high.number()};
    }
    for (std::size_t i = 0; i < d.low.size(); ++i)
      if (d.high[i] < d.low[i]) spec.fail("must have low <= high in every element");
    check_setting(low, path, low.value());
    check_setting(high, path, high.value());
    return d;
  }

  // `value`, set at `path` in the base scenario alone, must give a valid
  // scenario: a key the scenario format does not know, or a value it
  // refuses, is an error at `node` (the plan's key).
  void check_setting(const JsonNode& node, const std::string& path, const json& value) {
    if (path == kRobotCountKey) {
      whole_number(node, 1, kMaxRobots);
      return;
    }
    json document = plan_.base_scenario;
    try {
      set_key_path(&document, path, value);
    } catch (const std::invalid_argument& e) {
      node.fail("key path \"" + path + "\" is not in the scenario: " + e.what());
    }
    try {
      parse_scenario(document, plan_.scenario_file);
    } catch (const InputError& e) {
      node.fail("setting " + path + " to " + value.dump() + " gives a scenario that is not valid: " + e.what());
    }
  }

  // robots.count is the number of robots random.robots places, and with
  // that placement no other key may set the robots.
  void check_robot_count_keys(const JsonNode& root) {
    const bool surface = plan_.places_robots_on_surface();
    const auto check = [&](const char* section, const std::string& path) {
      const JsonNode node = root.at(section).at(path.c_str());
      if (path == kRobotCountKey && !surface)
        node.fail("needs random.robots = {\"surface\": true}, which places that many robots");
      if (surface && path.rfind("robots.", 0) == 0 && path != kRobotCountKey)
        node.fail("cannot be set: random.robots places the robots");
    };
    for (const auto& g : plan_.grid) check("grid", g.path);
    for (const auto& r : plan_.random) check("random", r.path);
  }

  // Kept trials are named <plan name>-c<cell>-t<trial>: the longest such
  // name must be a run name too.
  void check_trial_names(const JsonNode& name) {
    const std::string longest = trial_name(plan_.name, plan_.cell_count() - 1, plan_.trials - 1);
    if (!is_valid_run_name(longest))
      name.fail("is too long: trial names such as \"" + longest + "\" must be run names too (" + kRunNameRule + ")");
  }

  void read_keep(const JsonNode& node) {
    node.expect_object({"worst", "by"});
    KeepRule keep;
    keep.worst = static_cast<std::size_t>(whole_number(node.at("worst"), 1, 1000));
    const JsonNode by = node.find("by") ? node.at("by") : node;
    keep.by = node.find("by") ? by.string() : "final_error_norm";
    if (!is_summarized_column(keep.by)) by.fail("must be one of " + summarized_columns_text());
    plan_.keep = keep;
  }

  std::string file_;
  std::filesystem::path origin_;
  json document_;
  ordered_json written_;
  Plan plan_;
};

}  // namespace

std::size_t Plan::cell_count() const {
  std::size_t cells = 1;
  for (const auto& g : grid) cells *= g.values.size();
  return cells;
}

std::vector<std::size_t> Plan::grid_indices(std::size_t cell) const {
  std::vector<std::size_t> indices(grid.size());
  for (std::size_t k = grid.size(); k-- > 0;) {
    indices[k] = cell % grid[k].values.size();
    cell /= grid[k].values.size();
  }
  return indices;
}

bool Plan::places_robots_on_surface() const {
  return std::any_of(random.begin(), random.end(),
                     [](const RandomKey& r) { return r.distribution.kind == Distribution::Kind::kSurface; });
}

Plan load_plan(const std::filesystem::path& file) { return PlanReader(file, file).read(); }

Plan load_plan_copy(const std::filesystem::path& copy, const std::filesystem::path& origin) {
  return PlanReader(copy, origin).read();
}

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(file.string() + ": cannot read file");
  return text.str();
}

void set_key_path(json* document, const std::string& path, const json& value) {
  json* node = document;
  std::string done;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw std::invalid_argument("an empty key between dots");
    if (node->is_array()) {
      const bool digits = key.find_first_not_of("0123456789") == std::string::npos;
      if (!digits || key.size() > 9 || std::stoul(key) >= node->size())
        throw std::invalid_argument(
            done + " is a list of " + std::to_string(node->size()) + "; \"" + key + "\" is not " +
            (node->empty() ? "an element of it" : "an index from 0 to " + std::to_string(node->size() - 1)));
      node = &(*node)[std::stoul(key)];
    } else if (node->is_null() && !done.empty() && key.find_first_not_of("0123456789") == std::string::npos) {
      // Indexing a key the base scenario lacks would make an object of it
      // ({"0": ...}), which the scenario then refuses for its shape alone.
      throw std::invalid_argument(done + " is not in the base scenario, so it has no element " + key);
    } else if (node->is_object() || node->is_null()) {
      node = &(*node)[key];
    } else {
      throw std::invalid_argument(done + " is " + node->dump() + ", not an object or a list");
    }
    done += (done.empty() ? "" : ".") + key;
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  *node = value;
}

}  // namespace cot::campaign
