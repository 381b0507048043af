#include "app/campaign/trial.h"

#include <cmath>
#include <mutex>
#include <optional>

#include "app/campaign/results.h"
#include "app/common/csv.h"
#include "app/common/json_node.h"
#include "app/common/random.h"
#include "app/common/rotation.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"

namespace cot::campaign {

using nlohmann::json;

namespace {

json vec_json(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

// A rotation uniform over SO(3): a uniform unit quaternion (Shoemake, 1992).
Vec3 uniform_rotation_rpy(Random& random) {
  constexpr double kTwoPi = 6.283185307179586476925286766559;
  const double u1 = random.uniform(), u2 = random.uniform(), u3 = random.uniform();
  const double a = std::sqrt(1.0 - u1), b = std::sqrt(u1);
  const Eigen::Quaterniond q(b * std::cos(kTwoPi * u3), a * std::sin(kTwoPi * u2), a * std::cos(kTwoPi * u2),
                             b * std::sin(kTwoPi * u3));
  return rpy_from_rotation(q.toRotationMatrix());
}

// A whole number from `first` to `last`, both included. The modulo's bias is
// below (range / 2^64): nothing any plan can see.
std::int64_t draw_integer(std::int64_t first, std::int64_t last, Random& random) {
  const auto range = static_cast<std::uint64_t>(last - first) + 1;
  return first + static_cast<std::int64_t>(random.next_u64() % range);
}

// One draw of `d`, and its results.csv fields appended to `fields`.
json draw(const Distribution& d, Random& random, std::vector<std::string>* fields) {
  switch (d.kind) {
    case Distribution::Kind::kUniform: {
      json values = json::array();
      for (std::size_t i = 0; i < d.low.size(); ++i) {
        const double x = d.low[i] + (d.high[i] - d.low[i]) * random.uniform();
        values.push_back(x);
        fields->push_back(csv_number(x));
      }
      return d.vector ? values : values[0];
    }
    case Distribution::Kind::kNormal: {
      const double x = d.mean + d.sd * random.normal();
      fields->push_back(csv_number(x));
      return x;
    }
    case Distribution::Kind::kInteger: {
      const std::int64_t x = draw_integer(d.first, d.last, random);
      fields->push_back(std::to_string(x));
      return x;
    }
    case Distribution::Kind::kList: {
      // The count, then each element's draws in order, from the key's one
      // stream; only the count is a column.
      const std::int64_t count = draw_integer(d.first, d.last, random);
      fields->push_back(std::to_string(count));
      json list = json::array();
      std::vector<std::string> element_fields;
      for (std::size_t i = 0; i < static_cast<std::size_t>(count); ++i) {
        json element = list_element(d, i);
        for (const RandomKey& key : d.each)
          set_key_path(&element, key.path, draw(key.distribution, random, &element_fields));
        list.push_back(std::move(element));
      }
      return list;
    }
    case Distribution::Kind::kChoice: {
      const json& x = d.choices[random.next_u64() % d.choices.size()];
      const bool expands = x.is_array() && drawn_columns({"", d}).size() == x.size();
      if (expands)
        for (const auto& element : x) fields->push_back(value_field(element));
      else
        fields->push_back(value_field(x));
      return x;
    }
    case Distribution::Kind::kRotation: {
      const Vec3 rpy = uniform_rotation_rpy(random);
      for (int i = 0; i < 3; ++i) fields->push_back(csv_number(rpy[i]));
      return vec_json(rpy);
    }
    case Distribution::Kind::kSurface:
      break;
  }
  throw std::logic_error("the surface placement is not drawn as a value");
}

// The payload shape `document` gives, read by the scenario reader (a mesh
// loaded and checked), whatever its robots and faults: they are placed next.
Shape payload_shape(json document, const std::filesystem::path& source) {
  document["robots"] = json::array({{{"position", {0.0, 0.0, 0.0}}}});
  document.erase("faults");
  document.erase("expect");
  return parse_scenario(document, source).payload.shape;
}

bool random_keys_change_shape(const Plan& plan) {
  for (const auto& r : plan.random)
    if (r.path.rfind("payload.shape", 0) == 0 || r.path == "payload") return true;
  return false;
}

}  // namespace

TrialMaker::TrialMaker(const Plan& plan)
    : plan_(plan), scenario_file_(std::filesystem::absolute(plan.scenario_file).lexically_normal()) {}
TrialMaker::~TrialMaker() = default;

TrialSetup TrialMaker::setup(std::size_t cell, std::size_t trial) const {
  TrialSetup setup{cell, trial, {}, {std::to_string(cell), std::to_string(trial)}};
  json document = plan_.base_scenario;
  std::optional<std::size_t> robot_count;
  const std::vector<std::size_t> indices = plan_.grid_indices(cell);
  for (std::size_t k = 0; k < plan_.grid.size(); ++k) {
    const json& value = plan_.grid[k].values[indices[k]];
    setup.fields.push_back(value_field(value));
    if (plan_.grid[k].path == kRobotCountKey)
      robot_count = value.get<std::size_t>();
    else
      set_key_path(&document, plan_.grid[k].path, value);
  }
  std::optional<Random> surface_stream;
  for (std::size_t j = 0; j < plan_.random.size(); ++j) {
    const RandomKey& key = plan_.random[j];
    Random random({plan_.seed, cell, trial, j});
    if (key.distribution.kind == Distribution::Kind::kSurface) {
      surface_stream = random;
      continue;
    }
    const json value = draw(key.distribution, random, &setup.fields);
    if (key.path == kRobotCountKey)
      robot_count = value.get<std::size_t>();
    else
      set_key_path(&document, key.path, value);
  }
  const std::string name = trial_name(plan_.name, cell, trial);
  document["name"] = name;
  document["title"] = plan_.title + ": cell " + std::to_string(cell) + ", trial " + std::to_string(trial);
  try {
    if (surface_stream) {
      const std::size_t count = robot_count.value_or(plan_.base_scenario.at("robots").size());
      const std::string shape_key = document.at("payload").at("shape").dump();
      std::shared_ptr<const SurfaceSampler> sampler;
      {
        std::lock_guard<std::mutex> lock(samplers_mutex_);
        const auto found = samplers_.find(shape_key);
        if (found != samplers_.end()) sampler = found->second;
      }
      if (!sampler) {
        sampler = std::make_shared<const SurfaceSampler>(payload_shape(document, scenario_file_));
        // Shapes from grid values are few; ones drawn per trial are not kept.
        if (!random_keys_change_shape(plan_)) {
          std::lock_guard<std::mutex> lock(samplers_mutex_);
          samplers_.emplace(shape_key, sampler);
        }
      }
      const double robot_size = document.at("robot").at("size").get<double>();
      json robots = json::array();
      for (const RobotSpec& r : place_robots_on_surface(*sampler, count, robot_size, *surface_stream))
        robots.push_back({{"position", vec_json(r.position)}, {"grip", vec_json(r.grip.value_or(r.position))}});
      document["robots"] = robots;
    }
    setup.scenario = parse_scenario(document, scenario_file_);
  } catch (const InputError& e) {
    std::string settings;
    const auto columns = result_columns(plan_);
    for (std::size_t i = 2; i < setup.fields.size(); ++i)
      settings += (i > 2 ? ", " : "") + columns[i] + " = " + setup.fields[i];
    throw InputError(plan_.file.string() + ": cell " + std::to_string(cell) + ", trial " + std::to_string(trial) +
                     (settings.empty() ? "" : " (" + settings + ")") +
                     ": the generated scenario is not valid: " + e.what());
  }
  return setup;
}

TrialRun TrialMaker::run(std::size_t cell, std::size_t trial) const {
  TrialRun run{setup(cell, trial), {}, {}, {}};
  run.mass = compute_mass_properties(run.setup.scenario);
  run.trajectory = simulate(run.setup.scenario, run.mass);
  std::vector<std::string> fields = run.setup.fields;
  for (auto& f : figure_fields(run.trajectory)) fields.push_back(std::move(f));
  fields.emplace_back();  // failure: none
  run.row = csv_record(fields);
  return run;
}

std::string TrialMaker::failed_row(std::size_t cell, std::size_t trial, const std::string& failure) const {
  std::vector<std::string> fields = setup(cell, trial).fields;
  fields.resize(fields.size() + figure_column_count());
  fields.push_back(failure);
  return csv_record(fields);
}

}  // namespace cot::campaign
