#include "app/campaign/plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "app/campaign/results.h"
#include "app/common/input_file.h"
#include "app/common/json_node.h"
#include "app/common/run_name.h"
#include "app/scenario/payload_surface.h"
#include "app/scenario/scenario_file.h"

namespace cot::campaign {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

constexpr std::int64_t kMaxInteger = std::int64_t{1} << 53;  // every integer up to it is exact in a double
constexpr auto kMaxRobots = static_cast<std::int64_t>(kMaxSurfaceRobots);

// The range is written out in digits: "from 1 to 10000000", not 1e+07.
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
    root.expect_object({"format", "name", "title", "scenario", "seed", "trials", "grid", "random", "keep", "limits"});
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
    plan_.trials = static_cast<std::size_t>(whole_number(trials, 1, static_cast<std::int64_t>(kMaxTrials)));
    // The sizes first: a plan too large for a machine is refused before
    // its values are checked, which takes a scenario read each.
    if (auto grid = root.find("grid")) check_grid_size(*grid, trials);
    read_base_scenario(root.at("scenario"));
    if (auto grid = root.find("grid")) read_grid(*grid);
    if (auto random = root.find("random")) read_random(*random);
    check_key_overlaps(root);
    check_robot_count_keys(root);
    check_trial_names(name);
    if (auto keep = root.find("keep")) read_keep(*keep);
    if (auto limits = root.find("limits")) read_limits(*limits);
    estimate_output(root);
    return std::move(plan_);
  }

 private:
  void read_base_scenario(const JsonNode& node) {
    plan_.scenario_file = origin_.parent_path() / node.string();
    try {
      plan_.base_scenario = read_json_file(plan_.scenario_file.string());
      plan_.scenario_text = read_bytes(plan_.scenario_file);
      const Scenario base = parse_scenario(plan_.base_scenario, plan_.scenario_file);
      add_input_files(base);
      base_robot_count_ = base.robots.size();
      base_duration_ = base.simulation.duration;
      base_output_rate_ = base.simulation.output_rate;
    } catch (const InputError& e) {
      node.fail(std::string("the base scenario is not valid: ") + e.what());
    }
  }

  void add_input_file(const std::filesystem::path& file) {
    auto& files = plan_.input_files;
    if (std::find(files.begin(), files.end(), file) == files.end()) files.push_back(file);
  }

  void add_mesh_files(const Shape& shape, const std::filesystem::path& folder) {
    if (const auto* mesh = std::get_if<MeshShape>(&shape)) add_input_file((folder / mesh->file).lexically_normal());
    if (const auto* compound = std::get_if<CompoundShape>(&shape))
      for (const auto& part : compound->parts) add_mesh_files(part.shape, folder);
  }

  // The meshes and the plug-in library `scenario` reads.
  void add_input_files(const Scenario& scenario) {
    const std::filesystem::path folder = plan_.scenario_file.parent_path();
    add_mesh_files(scenario.payload.shape, folder);
    for (const auto& obstacle : scenario.obstacles)
      if (const auto* mesh = std::get_if<MeshShape>(&obstacle.shape))
        add_input_file((folder / mesh->file).lexically_normal());
    if (!scenario.controller.library_path.empty())
      add_input_file(std::filesystem::path(scenario.controller.library_path).lexically_normal());
  }

  // The cells are the product of the grid's list sizes, multiplied with a
  // check at every step so that no product wraps around 2^64.
  void check_grid_size(const JsonNode& grid, const JsonNode& trials) {
    if (!grid.value().is_object()) grid.fail("must be an object of key path → list of values");
    std::size_t cells = 1;
    for (const auto& item : written_.at("grid").items()) {
      const JsonNode values = grid.at(item.key().c_str());
      const std::size_t size = values.array_size();
      if (size == 0) values.fail("must list at least one value");
      if (size > kMaxCells / cells)
        grid.fail("has more than " + std::to_string(kMaxCells) + " cells (the limit; docs/campaign-format.md, Limits)");
      cells *= size;
    }
    if (plan_.trials > kMaxTrials / cells)
      trials.fail("gives " + std::to_string(cells) + " cells of " + std::to_string(plan_.trials) +
                  " trials, more than " + std::to_string(kMaxTrials) +
                  " trials in all (the limit; docs/campaign-format.md, Limits)");
  }

  void read_grid(const JsonNode& grid) {
    // A refused value is named with the first cell that takes it: value i
    // of a key is in every cell whose index, divided by the product of the
    // later keys' sizes (the last key varies fastest), leaves i modulo its
    // own size. The sizes are those of the lists (checked just above).
    std::vector<std::size_t> sizes;
    for (const auto& item : written_.at("grid").items()) sizes.push_back(item.value().size());
    std::size_t cells = 1;
    for (const std::size_t size : sizes) cells *= size;
    std::size_t k = 0;
    for (const auto& item : written_.at("grid").items()) {
      const JsonNode values = grid.at(item.key().c_str());
      check_key_path(values, item.key());
      std::size_t stride = 1;
      for (std::size_t later = k + 1; later < sizes.size(); ++later) stride *= sizes[later];
      GridKey key{item.key(), {}};
      for (std::size_t i = 0; i < values.array_size(); ++i) {
        const JsonNode value = values.element(i);
        const std::size_t taking = cells / sizes[k];
        check_setting(
            value, key.path, value.value(),
            " in cell " + std::to_string(i * stride) +
                (taking == 1 ? std::string() : " (the first of " + std::to_string(taking) + " cells with it)"));
        key.values.push_back(value.value());
      }
      plan_.grid.push_back(std::move(key));
      ++k;
    }
  }

  void read_random(const JsonNode& random) {
    if (!random.value().is_object()) random.fail("must be an object of key path → distribution");
    for (const auto& item : written_.at("random").items()) {
      const std::string& path = item.key();
      const JsonNode node = random.at(path.c_str());
      check_key_path(node, path);
      plan_.random.push_back({path, read_distribution(node, path)});
    }
  }

  Distribution read_distribution(const JsonNode& node, const std::string& path) {
    const char* kKinds = "\"uniform\", \"normal\", \"integer\", \"choice\", \"rotation\" or \"list\"";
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
    } else if (kind == "list") {
      d = read_list(spec, path);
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

  // {"count": [fewest, most], "each": ELEMENT, "random": {key path in an
  // element: distribution}}: a list of a drawn number of elements, each
  // ELEMENT with its own draws. The element's draws are checked as those of
  // `path`.0 in a list of one; the count's ends as lists of that many elements.
  Distribution read_list(const JsonNode& spec, const std::string& path) {
    spec.expect_object({"count", "each", "random"});
    Distribution d;
    d.kind = Distribution::Kind::kList;
    const JsonNode count = spec.at("count");
    if (count.array_size() != 2) count.fail("must be [fewest, most] (both included)");
    d.first = whole_number(count.element(0), 0, kMaxListElements);
    d.last = whole_number(count.element(1), 0, kMaxListElements);
    if (d.last < d.first) count.fail("must have fewest <= most");
    const JsonNode each = spec.at("each");
    if (!each.value().is_object()) each.fail("must be an object: the element each drawn one starts from");
    d.element = each.value();
    if (auto random = spec.find("random")) {
      if (!random->value().is_object()) random->fail("must be an object of key path in an element → distribution");
      const json base = plan_.base_scenario;
      try {
        set_key_path(&plan_.base_scenario, path, json::array({list_element(d, 0)}));
      } catch (const std::invalid_argument& e) {
        spec.fail("key path \"" + path + "\" is not in the scenario: " + e.what());
      }
      for (const auto& item : written_.at("random").at(path).at("list").at("random").items()) {
        const JsonNode node = random->at(item.key().c_str());
        check_key_path(node, item.key());
        Distribution drawn = read_distribution(node, path + ".0." + item.key());
        if (drawn.kind == Distribution::Kind::kList || drawn.kind == Distribution::Kind::kSurface)
          node.fail("must be a distribution of one value, not a list or a placement");
        d.each.push_back({item.key(), std::move(drawn)});
      }
      plan_.base_scenario = base;
    }
    for (const JsonNode& end : {count.element(0), count.element(1)}) {
      json list = json::array();
      for (std::int64_t i = 0; i < static_cast<std::int64_t>(end.number()); ++i)
        list.push_back(list_element(d, static_cast<std::size_t>(i)));
      check_setting(end, path, list);
    }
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

  // One spelling per key: an index written "00" or "[0]" would name the
  // same scenario key as "0" while escaping the check that no two keys
  // overlap.
  static void check_key_path(const JsonNode& node, const std::string& path) {
    if (path.find_first_of("[]") != std::string::npos) {
      std::string dotted;
      for (const char c : path)
        if (c == '[')
          dotted += '.';
        else if (c != ']')
          dotted += c;
      node.fail("key paths index lists with dots: write " + dotted + ", not " + path);
    }
    std::size_t start = 0;
    while (true) {
      const std::size_t dot = path.find('.', start);
      const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
      if (key.size() > 1 && key[0] == '0' && key.find_first_not_of("0123456789") == std::string::npos)
        node.fail("key path \"" + path + "\" has an index with a leading zero (\"" + key + "\"); write it as " +
                  std::to_string(std::stoul(key.substr(0, 9))) + (key.size() > 9 ? "..." : ""));
      if (dot == std::string::npos) break;
      start = dot + 1;
    }
  }

  // No scenario key may be set by two plan keys (the last applied would
  // win, and results.csv would show a value that was not used): not the
  // same key swept and drawn, nor a key and a part of it ("target" and
  // "target.0"). robots.count is the surface placement's own setting, not
  // a part of the robots (check_robot_count_keys checks the two).
  void check_key_overlaps(const JsonNode& root) {
    struct Setting {
      const char* section;
      std::string path;
    };
    std::vector<Setting> settings;
    for (const auto& g : plan_.grid) settings.push_back({"grid", g.path});
    for (const auto& r : plan_.random) settings.push_back({"random", r.path});
    const auto covers = [](const std::string& whole, const std::string& part) {
      return part == whole || part.rfind(whole + ".", 0) == 0;
    };
    for (std::size_t a = 0; a < settings.size(); ++a)
      for (std::size_t b = a + 1; b < settings.size(); ++b) {
        const Setting &first = settings[a], &second = settings[b];
        if (first.path == kRobotCountKey || second.path == kRobotCountKey) continue;
        if (!covers(first.path, second.path) && !covers(second.path, first.path)) continue;
        const JsonNode node = root.at(second.section).at(second.path.c_str());
        if (first.path == second.path)
          node.fail(std::string("is set by ") + first.section + "." + first.path +
                    " too; a key is swept or drawn, not both");
        node.fail(std::string("overlaps ") + first.section + "." + first.path +
                  ": both would set the same scenario key; set one of them");
      }
  }

  // `value`, set at `path` in the base scenario alone, must give a valid
  // scenario: a key the scenario format does not know, or a value it
  // refuses, is an error at `node` (the plan's key), said to be `where`
  // (a grid value's cell).
  void check_setting(const JsonNode& node, const std::string& path, const json& value, const std::string& where = "") {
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
      // A value may name a mesh (payload.shape): its bytes are part of
      // what the plan's hash covers.
      const Scenario scenario = parse_scenario(document, plan_.scenario_file);
      add_input_files(scenario);
    } catch (const InputError& e) {
      // Not node.fail, whose message ends with the value: this one says it
      // first, so the scenario's ", got <value>" is left out where it ends so.
      std::string why = e.what();
      const std::string got = ", got " + value.dump();
      if (why.size() > got.size() && why.compare(why.size() - got.size(), got.size(), got) == 0)
        why.resize(why.size() - got.size());
      throw InputError(file_ + ": " + node.path() + ": setting " + path + " to " + value.dump() + where +
                       " gives a scenario that is not valid: " + why);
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

  void read_limits(const JsonNode& node) {
    node.expect_object({"trial_seconds", "trial_memory_mb"});
    if (auto seconds = node.find("trial_seconds")) plan_.limits.seconds = seconds->number_in(0.001, 1e7);
    // Less than the program itself takes could run nothing.
    if (auto memory = node.find("trial_memory_mb"))
      plan_.limits.memory_mb = static_cast<std::size_t>(whole_number(*memory, 256, 1 << 24));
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

  // Bytes per field of results.csv (a number in shortest round-trip form
  // and its comma: 18 to 24 for most), and per body (the payload or a
  // robot) and frame of a trajectory file and its packed copy, measured
  // on the paper's scenarios (docs/campaign-format.md, "Limits").
  static constexpr double kBytesPerField = 20.0;
  static constexpr double kBytesPerBodyFrame = 200.0;

  void estimate_output(const JsonNode& root) {
    OutputEstimate& e = plan_.output;
    const double fields = static_cast<double>(result_columns(plan_).size());
    e.results_bytes = static_cast<std::uintmax_t>(static_cast<double>(plan_.trial_count()) * fields * kBytesPerField);
    if (!plan_.keep) return;
    e.kept_trials = plan_.cell_count() * std::min(plan_.keep->worst, plan_.trials);
    std::size_t robots = base_robot_count_;
    for (const auto& g : plan_.grid)
      if (g.path == kRobotCountKey)
        for (const auto& v : g.values) robots = std::max(robots, v.get<std::size_t>());
    for (const auto& r : plan_.random)
      if (r.path == kRobotCountKey) {
        robots = std::max(robots, static_cast<std::size_t>(std::max<std::int64_t>(r.distribution.last, 0)));
        for (const auto& v : r.distribution.choices) robots = std::max(robots, v.get<std::size_t>());
      }
    const double frames = std::floor(base_duration_ * base_output_rate_) + 1.0;
    const double per_trial = frames * static_cast<double>(robots + 1) * kBytesPerBodyFrame;
    e.kept_bytes = static_cast<std::uintmax_t>(per_trial * static_cast<double>(e.kept_trials));
    if (e.kept_bytes > kMaxKeptBytes)
      root.at("keep").at("worst").fail(
          "keeps " + std::to_string(e.kept_trials) + " trials of about " +
          byte_size_text(static_cast<std::uintmax_t>(per_trial)) + " each, about " + byte_size_text(e.kept_bytes) +
          " in all, more than the limit of " + byte_size_text(kMaxKeptBytes) +
          " (docs/campaign-format.md, Limits): keep fewer, or shorten the runs or their output_rate");
  }

  std::size_t base_robot_count_ = 0;
  double base_duration_ = 0.0, base_output_rate_ = 0.0;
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

std::string byte_size_text(std::uintmax_t bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  double x = static_cast<double>(bytes);
  std::size_t unit = 0;
  while (x >= 1000.0 && unit + 1 < std::size(units)) {
    x /= 1000.0;
    ++unit;
  }
  char text[32];
  std::snprintf(text, sizeof text, unit == 0 || x >= 10.0 ? "%.0f %s" : "%.1f %s", x, units[unit]);
  return text;
}

namespace {

// `null` as a setting: the key is removed, so that a plan can leave out a
// part of the base scenario (`safety: null`: a cell without the stage).
void remove_key_path(json* document, const std::string& path) {
  json* node = document;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (key.empty()) throw std::invalid_argument("an empty key between dots");
    if (node->is_array())
      throw std::invalid_argument(path.substr(0, start == 0 ? 0 : start - 1) +
                                  " is a list: null cannot remove an element of it (the later ones would move); "
                                  "set the whole list");
    if (!node->is_object() || !node->contains(key)) return;  // nothing there to remove
    if (dot == std::string::npos) {
      node->erase(key);
      return;
    }
    node = &(*node)[key];
    start = dot + 1;
  }
}

}  // namespace

std::string read_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in) throw InputError(file.string() + ": cannot read file");
  return text.str();
}

json list_element(const Distribution& list, std::size_t index) {
  json element = list.element;
  if (element.contains("name") && element["name"].is_string())
    element["name"] = element["name"].get<std::string>() + "-" + std::to_string(index);
  return element;
}

void set_key_path(json* document, const std::string& path, const json& value) {
  if (value.is_null()) {
    remove_key_path(document, path);
    return;
  }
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
