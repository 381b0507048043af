// Campaigns (docs/campaign-format.md): the plan reader, trials as pure
// functions, and the command line end to end: the same bytes for any split
// into jobs and shards, resumption, missing shards, changed and bad plans.

#include "app/campaign/campaign.h"

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <thread>

#include "app/campaign/plan.h"
#include "app/campaign/results.h"
#include "app/campaign/summary.h"
#include "app/campaign/trial.h"
#include "app/common/csv.h"
#include "app/common/json_node.h"
#include "app/common/random.h"
#include "app/scenario/payload_surface.h"
#include "app/scenario/scenario_file.h"
#include "cli_support.h"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

using cot::test::cotransport;
using cot::test::Result;

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// A short run of the paper's box (2 s at dt 0.01): trials take milliseconds.
json short_box_scenario() {
  return json::parse(R"({
    "format": "cotransport.scenario/1",
    "name": "short-box",
    "payload": {"shape": {"type": "box", "size": [1.2, 0.8, 0.4]}, "mass": 20.0, "position": [2.0, 1.5, 1.0]},
    "robot": {"mass": 9.58, "size": 0.32},
    "robots": [{"position": [0.84, 0.2, 0.0], "grip": [0.6, 0.2, 0.0]},
               {"position": [-0.84, 0.0, 0.0], "grip": [-0.6, 0.0, 0.0]},
               {"position": [0.3, 0.64, 0.0], "grip": [0.3, 0.4, 0.0]},
               {"position": [0.0, -0.64, 0.1], "grip": [0.0, -0.4, 0.1]}],
    "controller": {"type": "pd", "kp": 0.5, "kd": 5.0},
    "target": [0.0, 0.0, 0.0],
    "simulation": {"duration": 2.0, "timestep": 0.01, "output_rate": 10.0}
  })");
}

// Ten trials: two cells of five, with every kind of drawn value. Ordered:
// the order of the plan's keys orders its cells and columns.
nlohmann::ordered_json small_plan() {
  return nlohmann::ordered_json::parse(R"({
    "format": "cotransport.campaign/1",
    "name": "small",
    "scenario": "short-box.json",
    "seed": 3,
    "trials": 5,
    "grid": {"controller.kp": [0.3, 0.5]},
    "random": {
      "payload.position": {"uniform": [[1, 1, 0], [3, 2, 2]]},
      "payload.orientation": {"rotation": "uniform"},
      "controller.kd": {"normal": [5, 0.5]},
      "simulation.output_rate": {"choice": [5, 10]},
      "robot.sensing.seed": {"integer": [0, 1000000]}
    },
    "keep": {"worst": 1, "by": "final_error_norm"}
  })");
}

class CampaignTest : public cot::test::CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    write("short-box.json", short_box_scenario().dump(2));
  }

  std::string plan_file(const nlohmann::ordered_json& plan, const std::string& name = "plan.json") const {
    return write(name, plan.dump(2)).string();
  }
  std::string out(const std::string& name) const { return (dir_ / name).string(); }
};

TEST(CampaignPlan, QuantilesInterpolateBetweenClosestRanksAsNumpy) {
  // numpy.percentile([1, 2, 3, 4], [5, 50, 95]) = [1.15, 2.5, 3.85]
  const std::vector<double> v = {1, 2, 3, 4};
  EXPECT_NEAR(cot::campaign::quantile(v, 0.05), 1.15, 1e-12);
  EXPECT_DOUBLE_EQ(cot::campaign::quantile(v, 0.5), 2.5);
  EXPECT_NEAR(cot::campaign::quantile(v, 0.95), 3.85, 1e-12);
  EXPECT_DOUBLE_EQ(cot::campaign::quantile({7.0}, 0.95), 7.0);
}

// By settling_time a trial that did not settle (no settling time) ranks as
// the slowest, so the runs that never settle can be kept; by another
// column a trial without a value is still not ranked.
TEST(CampaignPlan, KeepBySettlingTimeKeepsTrialsThatDidNotSettle) {
  cot::campaign::Plan plan;
  plan.trials = 3;
  plan.grid = {{"controller.kp", {0.3, 0.5}}};
  plan.keep = cot::campaign::KeepRule{2, "settling_time"};
  cot::campaign::ResultNumbers results;
  const double none = std::nan("");
  // Cell 0: settled at 5 s, not settled, settled at 9 s; cell 1: all settled.
  const std::vector<double> settled = {1, 0, 1, 1, 1, 1}, times = {5, none, 9, 4, 8, 6};
  for (std::size_t row = 0; row < settled.size(); ++row) {
    results.outcomes.push_back(cot::campaign::TrialOutcome::kNone);
    results.warnings.push_back(settled[row] == 0.0 ? *cot::campaign::warning_bits("not_settled") : 0);
    results.failures.push_back(cot::campaign::TrialFailure::kNone);
    for (std::size_t c = 0; c < results.columns.size(); ++c) {
      const std::string& name = results.columns[c];
      results.values[c].push_back(name == "settled" ? settled[row] : name == "settling_time" ? times[row] : 1.0);
    }
  }
  const auto kept = cot::campaign::worst_trials(plan, results);
  ASSERT_EQ(kept.size(), 4u);
  EXPECT_EQ(kept[0].trial, 1u);  // never settled: the slowest
  EXPECT_TRUE(std::isinf(kept[0].value));
  EXPECT_EQ(kept[1].trial, 2u);
  EXPECT_EQ(kept[2].trial, 1u);  // cell 1: 8 s, then 6 s
  EXPECT_EQ(kept[3].trial, 2u);
  const auto summary = cot::campaign::summary_json(plan, "0", results, kept);
  EXPECT_TRUE(summary["cells"][0]["kept"][0]["value"].is_null());
  EXPECT_EQ(summary["cells"][0]["kept"][1]["value"], 9.0);

  plan.keep = cot::campaign::KeepRule{3, "final_error_norm"};
  results.values[results.column("final_error_norm")][1] = none;
  const auto by_error = cot::campaign::worst_trials(plan, results);
  EXPECT_EQ(by_error.size(), 5u);  // cell 0's trial 1 has no value: not ranked
}

TEST(CampaignPlan, KeyPathsSetNestedKeysAndArrayElements) {
  json document = short_box_scenario();
  cot::campaign::set_key_path(&document, "robot.sensing.seed", 4);
  cot::campaign::set_key_path(&document, "robots.1.position.2", 0.5);
  EXPECT_EQ(document["robot"]["sensing"]["seed"], 4);
  EXPECT_EQ(document["robots"][1]["position"][2], 0.5);
  EXPECT_THROW(cot::campaign::set_key_path(&document, "robots.9.position", 1), std::invalid_argument);
  EXPECT_THROW(cot::campaign::set_key_path(&document, "controller.kp.x", 1), std::invalid_argument);
  EXPECT_THROW(cot::campaign::set_key_path(&document, "controller..kp", 1), std::invalid_argument);
}

TEST(CampaignPlan, NullRemovesAKeyButNoListElement) {
  json document = short_box_scenario();
  document["robot"]["sensing"] = {{"range", 2.0}};
  cot::campaign::set_key_path(&document, "robot.sensing", nullptr);
  EXPECT_FALSE(document["robot"].contains("sensing"));
  cot::campaign::set_key_path(&document, "safety.clearance", nullptr);  // not there: nothing to remove
  EXPECT_FALSE(document.contains("safety"));
  EXPECT_THROW(cot::campaign::set_key_path(&document, "robots.0", nullptr), std::invalid_argument);
  EXPECT_EQ(document["robots"].size(), 4u);
}

// A grid value null leaves a key out of a cell's scenarios: "without the
// safety stage" is a cell of its own, not a 1 cm clearance.
TEST_F(CampaignTest, ANullGridValueRemovesTheKeyForItsCell) {
  json base = short_box_scenario();
  base["robot"]["sensing"] = {{"range", 2.0}};
  base["obstacles"] = json::array({{{"shape", {{"type", "sphere"}, {"radius", 0.3}}}, {"position", {50, 0, 0}}}});
  base["safety"] = {{"type", "barrier"}, {"clearance", 0.8}, {"rate", 1.0}};
  write("guarded-box.json", base.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan["scenario"] = "guarded-box.json";
  plan["grid"] = {{"safety", {{{"type", "barrier"}, {"clearance", 0.5}, {"rate", 1.0}}, nullptr}}};
  const cot::campaign::Plan loaded = cot::campaign::load_plan(plan_file(plan));
  const cot::campaign::TrialMaker maker(loaded);
  const auto with = maker.setup(0, 0), without = maker.setup(1, 0);
  ASSERT_TRUE(with.scenario.safety);
  EXPECT_DOUBLE_EQ(with.scenario.safety->clearance, 0.5);
  EXPECT_FALSE(without.scenario.safety);
  EXPECT_EQ(without.fields[2], "null");  // results.csv's grid column
}

// A list of a drawn length: each trial has between `count`'s ends of the
// element, each with its own draws, named apart; results.csv has the count.
TEST_F(CampaignTest, AListDistributionDrawsHowManyElementsThereAre) {
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 40;
  plan["random"] = nlohmann::ordered_json::object();
  plan["random"]["obstacles"] = {
      {"list",
       {{"count", {0, 3}},
        {"each", {{"name", "rock"}, {"shape", {{"type", "sphere"}, {"radius", 0.2}}}, {"position", {50, 0, 0}}}},
        {"random", {{"position.1", {{"uniform", {-5, 5}}}}}}}}};
  const cot::campaign::Plan loaded = cot::campaign::load_plan(plan_file(plan));
  const auto columns = cot::campaign::result_columns(loaded);
  ASSERT_EQ(columns[3], "obstacles.count");
  const cot::campaign::TrialMaker maker(loaded);
  std::set<std::size_t> counts;
  for (std::size_t trial = 0; trial < 40; ++trial) {
    const auto setup = maker.setup(0, trial);
    const auto& obstacles = setup.scenario.obstacles;
    counts.insert(obstacles.size());
    EXPECT_EQ(setup.fields[3], std::to_string(obstacles.size()));
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      EXPECT_EQ(obstacles[i].name, "rock-" + std::to_string(i));
      EXPECT_EQ(obstacles[i].position.x(), 50.0);  // the element's own value
      EXPECT_GE(obstacles[i].position.y(), -5.0);
      EXPECT_LT(obstacles[i].position.y(), 5.0);
      if (i > 0) {
        EXPECT_NE(obstacles[i].position.y(), obstacles[i - 1].position.y());  // each draws its own
      }
    }
  }
  EXPECT_EQ(counts, (std::set<std::size_t>{0, 1, 2, 3}));  // both ends and between
}

TEST_F(CampaignTest, TrialsArePureFunctionsOfPlanCellAndTrial) {
  const cot::campaign::Plan plan = cot::campaign::load_plan(plan_file(small_plan()));
  ASSERT_EQ(plan.cell_count(), 2u);
  const cot::campaign::TrialMaker maker(plan);
  const auto a = maker.setup(1, 3), b = maker.setup(1, 3), other = maker.setup(1, 4);
  EXPECT_EQ(cot::scenario_to_json(a.scenario), cot::scenario_to_json(b.scenario));
  EXPECT_EQ(a.fields, b.fields);
  EXPECT_NE(a.fields, other.fields);
  EXPECT_EQ(a.scenario.name, "small-c1-t3");
  EXPECT_EQ(a.scenario.controller.gain("kp"), 0.5);  // cell 1: the second kp
  // Draws stay within their ranges.
  for (int i = 0; i < 3; ++i) {
    EXPECT_GE(a.scenario.payload.position[i], i < 2 ? 1.0 : 0.0);
    EXPECT_LE(a.scenario.payload.position[i], i == 0 ? 3.0 : 2.0);
  }
}

// Trial t of two cells draws differently, and each key's first draw is the
// one docs/campaign-format.md pins: Random({seed, cell, trial, j}) for the
// key's place j among the random keys.
TEST_F(CampaignTest, EachDrawComesFromTheStreamOfItsSeedCellTrialAndKey) {
  const cot::campaign::Plan plan = cot::campaign::load_plan(plan_file(small_plan()));
  const cot::campaign::TrialMaker maker(plan);
  constexpr std::size_t kKd = 9;  // cell, trial, controller.kp, payload.position (3), payload.orientation (3)
  const auto first = maker.setup(0, 2), second = maker.setup(1, 2);
  for (std::size_t field = 3; field < first.fields.size(); ++field) {
    if (field == 10) continue;  // simulation.output_rate chooses between two values, which may repeat
    EXPECT_NE(first.fields[field], second.fields[field]) << "field " << field;
  }
  for (std::size_t cell = 0; cell < 2; ++cell) {
    cot::Random random({3, cell, 2, 2});  // seed 3, trial 2, controller.kd: random key 2
    EXPECT_EQ((cell == 0 ? first : second).fields[kKd], cot::csv_number(5.0 + 0.5 * random.normal()));
    cot::Random position({3, cell, 2, 0});  // payload.position: key 0, uniform in [1, 3] first
    EXPECT_EQ((cell == 0 ? first : second).fields[3], cot::csv_number(1.0 + 2.0 * position.uniform()));
  }
}

// summary.json's statistics recomputed from results.csv, independently of
// app/campaign/summary.cpp: sorted values, numpy's linear percentiles, the
// mean of the values. Tolerance: 1e-12 relative, far above the rounding of
// 25 values and far below any swap of statistics or unsorted quantiles.
TEST_F(CampaignTest, SummaryStatisticsAreThoseOfTheResultsRows) {
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 25;
  const Result r = cotransport("campaign " + plan_file(plan) + " --quiet --out " + out("c"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json summary = json::parse(read_file(dir_ / "c" / "summary.json"));
  std::istringstream rows(read_file(dir_ / "c" / "results.csv"));
  std::string line;
  std::getline(rows, line);
  const auto header = cot::split_csv_record(line);
  std::vector<std::vector<std::string>> table;
  while (std::getline(rows, line)) table.push_back(cot::split_csv_record(line));
  ASSERT_EQ(table.size(), 50u);

  const auto column = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin());
  };
  const auto percentile = [](const std::vector<double>& sorted, double q) {
    const double h = (static_cast<double>(sorted.size()) - 1.0) * q;
    const auto lo = static_cast<std::size_t>(h);
    return lo + 1 < sorted.size() ? sorted[lo] + (h - static_cast<double>(lo)) * (sorted[lo + 1] - sorted[lo])
                                  : sorted[lo];
  };
  const auto near = [](double expected) { return 1e-12 * std::max(1.0, std::abs(expected)); };
  std::size_t checked = 0;
  for (const json& cell : summary["cells"]) {
    const auto index = cell["cell"].get<std::size_t>();
    std::vector<std::size_t> mine;
    for (std::size_t i = 0; i < table.size(); ++i)
      if (table[i][0] == std::to_string(index)) mine.push_back(i);
    EXPECT_EQ(cell["count"], mine.size());
    double settled = 0.0;
    for (const std::size_t i : mine) settled += std::stod(table[i][column("settled")]);
    EXPECT_NEAR(cell["settled_fraction"].get<double>(), settled / mine.size(), 1e-12);
    for (const json& name : summary["columns"]) {
      std::vector<double> values;
      for (const std::size_t i : mine)
        if (!table[i][column(name)].empty()) values.push_back(std::stod(table[i][column(name)]));
      const json& stats = cell["stats"][name.get<std::string>()];
      EXPECT_EQ(stats["count"], values.size()) << name;
      if (values.empty()) {
        EXPECT_TRUE(stats["mean"].is_null()) << name;
        continue;
      }
      double sum = 0.0;
      for (const double v : values) sum += v;
      std::sort(values.begin(), values.end());
      const double mean = sum / static_cast<double>(values.size());
      EXPECT_NEAR(stats["mean"].get<double>(), mean, near(mean)) << name;
      for (const auto& [key, q] : {std::pair<const char*, double>{"median", 0.5}, {"p5", 0.05}, {"p95", 0.95}}) {
        const double expected = percentile(values, q);
        EXPECT_NEAR(stats[key].get<double>(), expected, near(expected)) << name << " " << key;
      }
      EXPECT_EQ(stats["max"].get<double>(), values.back()) << name;
      ++checked;
    }
  }
  EXPECT_GE(checked, 8u);  // final error, prediction, settling time and loads in both cells at least
  // The per-axis shares and σ of |e_o| are summarized; the warnings column is text and is not.
  const auto& columns = summary["columns"];
  for (const char* name : {"clipped_share_x", "clipped_share_y", "clipped_share_z", "noise_error_std"})
    EXPECT_NE(std::find(columns.begin(), columns.end(), name), columns.end()) << name;
  EXPECT_EQ(std::find(columns.begin(), columns.end(), "warnings"), columns.end());
  EXPECT_NE(std::find(header.begin(), header.end(), "warnings"), header.end());
  for (const json& cell : summary["cells"]) EXPECT_FALSE(cell["stats"].contains("warnings"));
}

// Limits a machine can meet, checked before any work (docs/campaign-format.md,
// "Limits"): the cell count's product checked at every step (2^64 + 6464
// and 2^64 do not wrap around), the trials in all cells, the shard count.
TEST_F(CampaignTest, PlansAndSplitsBeyondTheLimitsAreRefusedBeforeAnyWork) {
  const auto grid_of = [](const std::vector<std::size_t>& sizes) {
    nlohmann::ordered_json grid = nlohmann::ordered_json::object();
    const char* keys[] = {"controller.kp",      "controller.kd",      "payload.mass",
                          "robot.mass",         "robot.size",         "payload.position.0",
                          "payload.position.1", "payload.position.2", "simulation.duration"};
    for (std::size_t k = 0; k < sizes.size(); ++k) {
      nlohmann::ordered_json values = nlohmann::ordered_json::array();
      for (std::size_t i = 0; i < sizes[k]; ++i) values.push_back(1.0 + static_cast<double>(i) * 1e-3);
      grid[keys[k]] = values;
    }
    return grid;
  };
  struct Case {
    std::string what;
    nlohmann::ordered_json grid;
    double trials;
    std::string expected;
  };
  const std::vector<Case> cases = {
      // 2^6 · 3^2 · 5 · 167^2 · 409 · 761 · 859^2 = 2^64 + 6464
      {"2^64 + 6464 cells", grid_of({64, 9, 5, 167, 167, 409, 761, 859, 859}), 1, "grid: has more than 100000 cells"},
      {"2^64 cells", grid_of({256, 256, 256, 256, 256, 256, 256, 256}), 1, "grid: has more than 100000 cells"},
      {"100001 cells", grid_of({1, 100001}), 1, "grid: has more than 100000 cells"},
      {"1e9 trials", nlohmann::ordered_json::object(), 1e9, "plan.json: trials: must be"},
      {"10000001 trials", grid_of({2}), 5000001, "gives 2 cells of 5000001 trials, more than 10000000"},
  };
  for (const Case& c : cases) {
    nlohmann::ordered_json plan = small_plan();
    plan["grid"] = c.grid;
    plan["trials"] = c.trials;
    plan.erase("keep");
    plan["random"] = nlohmann::ordered_json::object();
    const Result r = cotransport("campaign " + plan_file(plan) + " --out " + out("big"));
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "big")) << c.what;
  }
  // Exactly at the limits: accepted (checked, not run).
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = grid_of({100, 1000});
  plan["random"] = nlohmann::ordered_json::object();
  EXPECT_EQ(cot::campaign::load_plan(plan_file(plan)).cell_count(), 100000u);

  // Shards: at most one per trial (10 here), at most 1e6, K < M.
  const std::string small = plan_file(small_plan());
  for (const char* shard : {"0/11", "0/1000000000000", "10/10", "0/99999999999999999999"}) {
    const Result r = cotransport("campaign " + small + " --out " + out("split") + " --shard " + shard);
    EXPECT_EQ(r.exit_code, 2) << shard << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "split")) << shard;
  }
  const Result eleven = cotransport("campaign " + small + " --out " + out("split") + " --shard 0/11");
  EXPECT_NE(eleven.output.find("cannot be split into 11 shards: at most 10"), std::string::npos) << eleven.output;
  EXPECT_EQ(cotransport("campaign " + small + " --quiet --out " + out("split") + " --shard 9/10").exit_code, 0);
}

// One of anything is said so: "1 job", "1 run", not "1 jobs", "1 runs";
// and the help gives merge its options.
TEST_F(CampaignTest, CountsOfOneAreSingularAndTheHelpListsMergesOptions) {
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 1;
  plan["grid"] = {{"controller.kp", {0.5}}};
  const Result one = cotransport("campaign " + plan_file(plan) + " --out " + out("one") + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  for (const char* said : {"(1 kept trial)\n", "small: 1 trial (1 cell of 1) in 1 shard\n",
                           "ran             1 shard, 1 trial in ", " trials/s, 1 job)\n", "(1 trial)\n", "(1 run)\n"})
    EXPECT_NE(one.output.find(said), std::string::npos) << said << " in " << one.output;
  plan["trials"] = 2;
  const Result two = cotransport("campaign " + plan_file(plan) + " --out " + out("two") + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  for (const char* said : {"small: 2 trials (1 cell of 2) in ", " trials/s, 2 jobs)\n", "(2 trials)\n"})
    EXPECT_NE(two.output.find(said), std::string::npos) << said << " in " << two.output;
  const Result help = cotransport("campaign --help");
  EXPECT_NE(help.output.find("campaign merge DIR [--jobs J] [--quiet]"), std::string::npos) << help.output;
}

// A run says what the whole campaign will write before it starts, and a
// keep rule whose files would pass the limit (about 20 GB) is refused.
TEST_F(CampaignTest, TheExpectedOutputIsPrintedAndHugeKeptTrialsAreRefused) {
  // 10 trials of (25 or so) fields at 20 bytes; 2 kept trials of 21 frames
  // of 5 bodies at 200 bytes.
  const std::string file = plan_file(small_plan());
  const std::size_t fields = cot::campaign::result_columns(cot::campaign::load_plan(file)).size();
  const Result r = cotransport("campaign " + file + " --out " + out("c"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("expected        results.csv about " + cot::campaign::byte_size_text(10 * fields * 20) +
                          ", trials/ about 42 kB (2 kept trials)"),
            std::string::npos)
      << r.output;

  // 400 s at 10 frames/s: 4001 frames of 5 bodies, 4.0 MB a kept trial.
  json scenario = short_box_scenario();
  scenario["simulation"]["duration"] = 400.0;
  write("short-box.json", scenario.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = {{"controller.kp", {0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0}}};
  plan["trials"] = 1000;
  plan["keep"]["worst"] = 1000;
  const Result huge = cotransport("campaign " + plan_file(plan) + " --out " + out("huge"));
  EXPECT_EQ(huge.exit_code, 2) << huge.output;
  EXPECT_NE(huge.output.find("plan.json: keep.worst: keeps 10000 trials of about 4.0 MB each, about 40 GB in all, "
                             "more than the limit of 20 GB"),
            std::string::npos)
      << huge.output;
  EXPECT_FALSE(fs::exists(dir_ / "huge"));
  plan["keep"]["worst"] = 100;  // 4 GB
  const cot::campaign::Plan fewer = cot::campaign::load_plan(plan_file(plan));
  EXPECT_EQ(fewer.output.kept_trials, 1000u);
  EXPECT_EQ(fewer.output.kept_bytes, 4001u * 5u * 200u * 1000u);
}

// A mesh named by a grid value is part of the plan's hash, as the base
// scenario's meshes are: a changed mesh between shards is refused.
TEST_F(CampaignTest, MeshesNamedByGridValuesArePartOfThePlanHash) {
  const std::string cube =
      "v -0.6 -0.4 -0.2\nv 0.6 -0.4 -0.2\nv -0.6 0.4 -0.2\nv 0.6 0.4 -0.2\n"
      "v -0.6 -0.4 0.2\nv 0.6 -0.4 0.2\nv -0.6 0.4 0.2\nv 0.6 0.4 0.2\n"
      "f 1 3 4\nf 1 4 2\nf 5 6 8\nf 5 8 7\nf 1 2 6\nf 1 6 5\n"
      "f 3 7 8\nf 3 8 4\nf 1 5 7\nf 1 7 3\nf 2 4 8\nf 2 8 6\n";
  write("cube.obj", cube);
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = {
      {"payload.shape", {{{"type", "box"}, {"size", {1.2, 0.8, 0.4}}}, {{"type", "mesh"}, {"file", "cube.obj"}}}}};
  const std::string file = plan_file(plan);
  const std::string before = cot::campaign::plan_hash(cot::campaign::load_plan(file));
  write("cube.obj", cube + "# changed\n");
  EXPECT_NE(cot::campaign::plan_hash(cot::campaign::load_plan(file)), before);
}

TEST_F(CampaignTest, KeyPathsHaveOneSpellingAndNoTwoKeysOverlap) {
  struct Case {
    std::string what;
    nlohmann::ordered_json grid, random;
    std::string expected;
  };
  const nlohmann::ordered_json none = nlohmann::ordered_json::object();
  const std::vector<Case> cases = {
      {"a leading zero",
       {{"target.00", {0.5}}},
       none,
       "plan.json: grid.target.00: key path \"target.00\" has an index with a leading zero (\"00\"); write it as 0"},
      {"an index in brackets",
       {{"robots[3].position", {{0.0, 0.0, 0.0}}}},
       none,
       "plan.json: grid.robots[3].position: key paths index lists with dots: write robots.3.position"},
      {"a key and its element",
       {{"target", {{0.0, 0.0, 0.0}}}, {"target.0", {0.5}}},
       none,
       "plan.json: grid.target.0: overlaps grid.target"},
      {"swept and drawn",
       {{"target", {{0.0, 0.0, 0.0}}}},
       {{"target.0", {{"uniform", {0, 1}}}}},
       "plan.json: random.target.0: overlaps grid.target"},
      {"drawn twice",
       none,
       {{"target.1", {{"uniform", {0, 1}}}}, {"target", {{"uniform", {{0, 0, 0}, {1, 1, 1}}}}}},
       "plan.json: random.target: overlaps random.target.1"},
      {"the same key swept and drawn",
       {{"target.0", {0.5}}},
       {{"target.0", {{"uniform", {0, 1}}}}},
       "plan.json: random.target.0: is set by grid.target.0 too"},
  };
  for (const Case& c : cases) {
    nlohmann::ordered_json plan = small_plan();
    plan["grid"] = c.grid;
    plan["random"] = c.random;
    plan.erase("keep");
    const Result r = cotransport("campaign " + plan_file(plan) + " --out " + out("bad"));
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << c.what;
  }
  // Keys that share only a prefix of their names do not overlap.
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = {{"robot.size", {0.32}}, {"robot.sensing.seed", {1}}};
  plan["random"] = none;
  EXPECT_NO_THROW(cot::campaign::load_plan(plan_file(plan)));
}

TEST_F(CampaignTest, ANonEmptyFolderWithoutCampaignJsonIsRefused) {
  fs::create_directories(dir_ / "mine");
  std::ofstream(dir_ / "mine" / "results.csv") << "my own results\n";
  const Result r = cotransport("campaign " + plan_file(small_plan()) + " --out " + out("mine"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("not a campaign folder (no campaign.json) and not empty"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(dir_ / "mine" / "results.csv"), "my own results\n");
  EXPECT_FALSE(fs::exists(dir_ / "mine" / "campaign.json"));
  EXPECT_FALSE(fs::exists(dir_ / "mine" / "summary.json"));
  // An empty folder is a new one.
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(cotransport("campaign " + plan_file(small_plan()) + " --quiet --out " + out("empty")).exit_code, 0);
}

// Two plans started at once on one new folder: campaign.json is created
// exclusively, so one starts the folder and the other is refused as another
// plan's (before, both passed the check and wrote shards under one hash).
// The loser may find the folder without campaign.json and then list it with
// the winner's files; it must still be told the folder is another plan's,
// not that it is someone else's non-empty folder. That window is narrow:
// 20 races (about 0.3 s) hit it on most runs of the code that missed it.
TEST_F(CampaignTest, OfTwoPlansStartedAtOnceOnOneFolderOneIsRefused) {
  nlohmann::ordered_json other = small_plan();
  other["seed"] = 4;
  const std::string a = plan_file(small_plan(), "a.json"), b = plan_file(other, "b.json");
  for (int attempt = 0; attempt < 20; ++attempt) {
    const std::string folder = out("race" + std::to_string(attempt));
    const Result r = cot::test::shell("{ (" + std::string(COTRANSPORT_BINARY) + " campaign " + a + " --quiet --out " +
                                      folder + " --shard 0/2; echo \"a=$?\") & (" + COTRANSPORT_BINARY + " campaign " +
                                      b + " --quiet --out " + folder + " --shard 1/2; echo \"b=$?\") & wait; }");
    const bool a_ran = r.output.find("a=0") != std::string::npos, b_ran = r.output.find("b=0") != std::string::npos;
    EXPECT_NE(a_ran, b_ran) << r.output;
    EXPECT_TRUE(r.output.find("a=2") != std::string::npos || r.output.find("b=2") != std::string::npos) << r.output;
    EXPECT_NE(r.output.find("is another plan's"), std::string::npos) << r.output;
    // The folder holds the winner's plan, and only its shard.
    const std::string winner = read_file(a_ran ? a : b);
    EXPECT_EQ(read_file(fs::path(folder) / "plan.json"), winner);
    EXPECT_EQ(fs::exists(fs::path(folder) / "shards" / "shard-1-of-2.csv"), b_ran);
    EXPECT_EQ(fs::exists(fs::path(folder) / "shards" / "shard-0-of-2.csv"), a_ran);
  }
}

// A shard file that is not one this plan's run writes is bad input (exit 2)
// naming the file and the line, and the merge writes nothing: another
// plan's shard, a row whose fields are not what the plan's columns hold, a
// number that is not one, a quote that does not end, a file that is not a
// regular file.
TEST_F(CampaignTest, MergeRefusesShardRowsThePlanDoesNotWrite) {
  const std::string plan = plan_file(small_plan());
  for (const char* shard : {"0/2", "1/2"})
    ASSERT_EQ(cotransport("campaign " + plan + " --quiet --out " + out("c") + " --shard " + shard).exit_code, 0);
  nlohmann::ordered_json other = small_plan();
  other["seed"] = 4;
  ASSERT_EQ(cotransport("campaign " + plan_file(other, "other.json") + " --quiet --out " + out("o") + " --shard 1/2")
                .exit_code,
            0);
  const fs::path shard = dir_ / "c" / "shards" / "shard-1-of-2.csv";
  const std::string good = read_file(shard);
  // The shard's lines: its title, the header, then its five rows.
  std::vector<std::string> lines;
  std::istringstream in(good);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  ASSERT_EQ(lines.size(), 7u);
  const auto header = cot::split_csv_record(lines[1]);
  // The shard with fields of its first row (line 3) set: column, value.
  const auto with_fields = [&](const std::vector<std::pair<std::string, std::string>>& changes) {
    auto fields = cot::split_csv_record(lines[2]);
    for (const auto& [column, value] : changes)
      fields[static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin())] = value;
    std::string text = lines[0] + "\n" + lines[1] + "\n" + cot::csv_record(fields);
    for (std::size_t i = 3; i < lines.size(); ++i) text += lines[i] + "\n";
    return text;
  };
  const auto with_field = [&](const std::string& column, const std::string& value) {
    return with_fields({{column, value}});
  };
  const auto with_line = [&](std::size_t index, const std::string& line) {
    std::string text;
    for (std::size_t i = 0; i < lines.size(); ++i) text += (i == index ? line : lines[i]) + "\n";
    return text;
  };
  // The shard with lines i and j swapped.
  const auto swapped = [&](std::size_t i, std::size_t j) {
    std::vector<std::string> order = lines;
    std::swap(order[i], order[j]);
    std::string text;
    for (const auto& line : order) text += line + "\n";
    return text;
  };
  struct Case {
    std::string what;
    std::string text;
    std::string expected;
  };
  const std::string file = shard.string() + ": line ";
  const std::vector<Case> cases = {
      {"another plan's shard", read_file(dir_ / "o" / "shards" / "shard-1-of-2.csv"),
       file + "1: not the first line of shard 1 of 2 of this plan"},
      {"no title", good.substr(good.find('\n') + 1), file + "1: not the first line of shard 1 of 2"},
      {"NaN", with_field("final_error_norm", "nan"), file + "3: final_error_norm is \"nan\", not a number"},
      {"1e999", with_field("settling_time", "1e999"), file + "3: settling_time is \"1e999\", not a number"},
      {"text", with_field("predicted_error_norm", "abc"), file + "3: predicted_error_norm is \"abc\", not a number"},
      {"settled 2", with_field("settled", "2"), file + "3: settled is \"2\", not 0 or 1"},
      {"a per-axis share of text", with_field("clipped_share_x", "abc"),
       file + "3: clipped_share_x is \"abc\", not a number"},
      {"sigma of |e_o| of text", with_field("noise_error_std", "0x1p3"),
       file + "3: noise_error_std is \"0x1p3\", not a number"},
      {"not settled, no reason", with_fields({{"settled", "0"}, {"warnings", "slow_to_settle"}}),
       file + "3: warnings is \"slow_to_settle\" for a trial that did not settle, without not_settled"},
      {"an unknown outcome", with_field("outcome", "lost"),
       file + "3: outcome is \"lost\", not empty, reached, blocked or moving"},
      {"an outcome without obstacles", with_field("outcome", "reached"),
       file + "3: outcome is \"reached\"; cell 1 has no obstacles: empty"},
      {"contact events below 0", with_field("contact_events", "-5"),
       file + "3: contact_events is \"-5\", not a whole number >= 0"},
      {"half a contact event", with_field("contact_events", "0.5"),
       file + "3: contact_events is \"0.5\", not a whole number >= 0"},
      {"a clearance below 0", with_field("min_clearance", "-3"), file + "3: min_clearance is \"-3\", not >= 0"},
      {"a share above 1", with_field("clipped_share_x", "7"),
       file + "3: clipped_share_x is \"7\", not a share in [0, 1]"},
      {"a share below 0", with_field("max_clipped_share", "-0.1"),
       file + "3: max_clipped_share is \"-0.1\", not a share in [0, 1]"},
      {"an unknown failure", with_field("failure", "crashed"), file + "3: failure is \"crashed\", not empty"},
      // Two rows swapped: each row is its own trial's, in order.
      {"two rows swapped", swapped(2, 3), file + "3: expected the row of cell 1, trial 0"},
      {"N 999", with_field("N", "999"), file + "3: N is \"999\"; the plan gives 4"},
      {"another grid value", with_field("controller.kp", "0.4"),
       file + "3: controller.kp is \"0.4\"; cell 1 of the plan has \"0.5\""},
      {"an extra field", with_line(2, lines[2] + ",7"), "fields, the header"},
      {"an unterminated quote", with_line(3, lines[3] + ",\"open"), file + "4: a quoted field does not end"},
      {"a row too many", good + lines[6] + "\n", file + "8: a row more than the shard's 5 trials"},
  };
  for (const Case& c : cases) {
    std::ofstream(shard, std::ios::binary | std::ios::trunc) << c.text;
    const Result r = cotransport("campaign merge " + out("c"));
    EXPECT_EQ(r.exit_code, 2) << c.what << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.what << ": " << r.output;
    EXPECT_EQ(r.output.find("stod"), std::string::npos) << c.what << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "c" / "results.csv")) << c.what;
  }

  // Not a regular file: refused by the merge, and not a finished shard to a run.
  fs::remove(shard);
  fs::create_symlink("/dev/zero", shard);
  for (const std::string& command : {"campaign merge " + out("c"), "campaign " + plan + " --out " + out("c")}) {
    const Result r = cotransport(command);
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_NE(r.output.find("shard-1-of-2.csv: cannot open file: not a regular file"), std::string::npos)
        << command << ": " << r.output;
  }
  fs::remove(shard);
  ASSERT_EQ(mkfifo(shard.c_str(), 0644), 0);
  EXPECT_EQ(cotransport("campaign merge " + out("c")).exit_code, 2);
  fs::remove(shard);
  std::ofstream(shard, std::ios::binary) << good;
  EXPECT_EQ(cotransport("campaign merge " + out("c")).exit_code, 0);
  // The warnings column holds codes, not a number: known codes pass (their
  // shares go into summary.json), and a settled trial's may be empty; a code
  // no run writes is refused.
  fs::remove(dir_ / "c" / "results.csv");
  fs::remove(dir_ / "c" / "summary.json");
  std::ofstream(shard, std::ios::binary | std::ios::trunc)
      << with_fields({{"settled", "1"}, {"warnings", "thrust_limit_binding;slow_to_settle"}});
  EXPECT_EQ(cotransport("campaign merge " + out("c")).exit_code, 0);
  EXPECT_NE(read_file(dir_ / "c" / "results.csv").find(",thrust_limit_binding;slow_to_settle,"), std::string::npos);
  fs::remove(dir_ / "c" / "results.csv");
  fs::remove(dir_ / "c" / "summary.json");
  std::ofstream(shard, std::ios::binary | std::ios::trunc)
      << with_fields({{"settled", "1"}, {"warnings", "thrust_limit_binding;1.5"}});
  const Result unknown = cotransport("campaign merge " + out("c"));
  EXPECT_EQ(unknown.exit_code, 2) << unknown.output;
  EXPECT_NE(unknown.output.find("warnings is \"thrust_limit_binding;1.5\", not ';'-separated warning codes"),
            std::string::npos)
      << unknown.output;
}

TEST_F(CampaignTest, APluginCampaignSweepsItsParamsAndGivesTheSameResultsOnOneAndTwoJobs) {
  // The example plug-in my-pd, one instance per robot and trial, on the
  // campaign's threads; its params swept as key paths.
  json scenario = short_box_scenario();
  scenario["controller"] = {
      {"type", "plugin"}, {"library", COTRANSPORT_MY_PD_PLUGIN}, {"params", {{"kp", 0.5}, {"kd", 5.0}}}};
  write("short-box.json", scenario.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = {{"controller.params.kd", {4.0, 6.0}}};
  plan["random"].erase("controller.kd");
  const std::string file = plan_file(plan);
  const Result one = cotransport("campaign " + file + " --out " + out("one") + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const Result two = cotransport("campaign " + file + " --out " + out("two") + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  const std::string results = read_file(dir_ / "one" / "results.csv");
  EXPECT_EQ(results, read_file(dir_ / "two" / "results.csv"));
  EXPECT_EQ(results.rfind("cell,trial,controller.params.kd,", 0), 0u) << results.substr(0, results.find('\n'));
  // The two cells' kd differ, and so do their runs.
  const cot::campaign::Plan loaded = cot::campaign::load_plan(file);
  const cot::campaign::TrialMaker maker(loaded);
  EXPECT_NE(maker.setup(0, 0).scenario.controller.params, maker.setup(1, 0).scenario.controller.params);
}

TEST(CampaignPlan, TheMovingTargetPlanComparesPdAndPdTrackingOverRandomPlacements) {
  const cot::campaign::Plan plan = cot::campaign::load_plan(fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "campaigns" /
                                                            "moving-target-pd-vs-tracking.json");
  ASSERT_EQ(plan.cell_count(), 2u);
  EXPECT_TRUE(plan.places_robots_on_surface());
  const cot::campaign::TrialMaker maker(plan);
  const auto pd = maker.setup(0, 7), tracking = maker.setup(1, 7);
  EXPECT_EQ(pd.scenario.controller.type, "pd");
  EXPECT_EQ(tracking.scenario.controller.type, "pd-tracking");
  ASSERT_TRUE(pd.scenario.path);  // the base scenario's waypoints
  EXPECT_EQ(pd.scenario.robots.size(), 4u);
}

// A moving target swept over the two laws: each trial's row has its
// tracking figures, summary.json their statistics per cell, and keep.by can
// rank by them. 1 m in 20 s, kd/kp = 2 s: pd trails by kd·v/kp = 0.1 m at
// the end of the leg, pd-tracking by none, each within 5e-3 m (what is left
// at t = 20 s of the start's transient: about 2e-3 m for pd-tracking).
TEST_F(CampaignTest, ACampaignSweepsAndSummarizesTheTrackingLag) {
  json scenario = short_box_scenario();
  scenario["controller"] = {{"type", "pd"}, {"kp", 2.5}, {"kd", 5.0}};
  scenario["target"] = json::parse(R"({"interpolation": "linear", "waypoints": [
      {"time": 0, "position": [0, 0, 0]}, {"time": 20, "position": [1, 0, 0]}]})");
  scenario["simulation"] = {{"duration", 22.0}, {"timestep", 0.01}, {"output_rate", 10.0}};
  scenario["payload"]["position"] = {0.0, 0.0, 0.0};  // at rest on r(0)
  scenario["payload"]["orientation"] = {0.0, 0.0, 0.0};
  write("moving.json", scenario.dump(2));
  nlohmann::ordered_json plan = nlohmann::ordered_json::parse(R"({
    "format": "cotransport.campaign/1", "name": "lag", "scenario": "moving.json", "seed": 1, "trials": 1,
    "grid": {"controller.type": ["pd", "pd-tracking"]},
    "keep": {"worst": 1, "by": "tracking_lag"}})");
  const Result r = cotransport("campaign " + plan_file(plan) + " --out " + out("lag") + " --jobs 1 --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json summary = json::parse(read_file(dir_ / "lag" / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 2u);
  const json& pd = summary["cells"][0]["stats"];
  const json& tracking = summary["cells"][1]["stats"];
  EXPECT_NEAR(pd["predicted_tracking_lag"]["mean"].get<double>(), 0.1, 1e-12);
  EXPECT_NEAR(pd["tracking_lag"]["mean"].get<double>(), 0.1, 5e-3);
  EXPECT_EQ(tracking["predicted_tracking_lag"]["mean"].get<double>(), 0.0);
  EXPECT_NEAR(tracking["tracking_lag"]["mean"].get<double>(), 0.0, 5e-3);
  EXPECT_GT(pd["tracking_error_mean"]["mean"].get<double>(), tracking["tracking_error_mean"]["mean"].get<double>());
  EXPECT_EQ(summary["cells"][0]["kept"][0]["by"], "tracking_lag");
}

TEST_F(CampaignTest, ResultsAreByteIdenticalForAnySplitIntoJobsAndShards) {
  const std::string plan = plan_file(small_plan());
  const Result one = cotransport("campaign " + plan + " --out " + out("one") + " --jobs 1");
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const Result two = cotransport("campaign " + plan + " --out " + out("two") + " --jobs 2");
  ASSERT_EQ(two.exit_code, 0) << two.output;
  for (int k = 0; k < 3; ++k) {
    const Result shard =
        cotransport("campaign " + plan + " --out " + out("sharded") + " --shard " + std::to_string(k) + "/3 --jobs 2");
    ASSERT_EQ(shard.exit_code, 0) << shard.output;
    EXPECT_TRUE(fs::exists(dir_ / "sharded" / "shards" / ("shard-" + std::to_string(k) + "-of-3.csv")));
  }
  EXPECT_FALSE(fs::exists(dir_ / "sharded" / "results.csv"));  // shards do not merge
  const Result merge = cotransport("campaign merge " + out("sharded"));
  ASSERT_EQ(merge.exit_code, 0) << merge.output;

  const std::string results = read_file(dir_ / "one" / "results.csv");
  EXPECT_EQ(results, read_file(dir_ / "two" / "results.csv"));
  EXPECT_EQ(results, read_file(dir_ / "sharded" / "results.csv"));
  EXPECT_EQ(read_file(dir_ / "one" / "summary.json"), read_file(dir_ / "sharded" / "summary.json"));
  // The header as docs/campaign-format.md lists it, and a row per trial.
  EXPECT_EQ(results.substr(0, results.find('\n')),
            "cell,trial,controller.kp,payload.position.0,payload.position.1,payload.position.2,"
            "payload.orientation.0,payload.orientation.1,payload.orientation.2,controller.kd,"
            "simulation.output_rate,robot.sensing.seed,N,final_error.0,final_error.1,final_error.2,"
            "final_error_norm,predicted_error_norm,settled,settling_time,max_peak_thrust,max_clipped_share,"
            "clipped_share_x,clipped_share_y,clipped_share_z,noise_error_mean_norm,noise_error_std,"
            "max_peak_grip_force,peak_internal_force,warnings,min_clearance,contact_events,outcome,"
            "tracking_error_mean,tracking_error_max,tracking_lag,predicted_tracking_lag,final_attitude_error,"
            "predicted_attitude_error,final_internal_force,max_final_grip_force,most_clipped_robot,"
            "most_clipped_axis,most_clipped_share,most_clipped_time,contact_impulse,largest_episode_impulse,"
            "largest_episode_mean_force,failure");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 11);
  // Every trial records its grip loads: their two figures are filled in.
  const std::size_t row_start = results.find('\n') + 1;
  const std::vector<std::string> header = cot::split_csv_record(results.substr(0, row_start - 1));
  const std::vector<std::string> first_row =
      cot::split_csv_record(results.substr(row_start, results.find('\n', row_start) - row_start));
  ASSERT_EQ(first_row.size(), header.size());
  const auto field = [&](const std::string& name) {
    return first_row[static_cast<std::size_t>(std::find(header.begin(), header.end(), name) - header.begin())];
  };
  EXPECT_GT(std::stod(field("max_peak_grip_force")), 0.0);
  EXPECT_GT(std::stod(field("peak_internal_force")), 0.0);
  EXPECT_GT(std::stod(field("final_internal_force")), 0.0);
  EXPECT_GT(std::stod(field("max_final_grip_force")), 0.0);
  // The obstacle, tracking and attitude figures are empty without obstacles
  // and with a fixed target.
  for (const char* name : {"min_clearance", "contact_events", "outcome", "contact_impulse", "largest_episode_impulse",
                           "tracking_error_mean", "tracking_lag", "final_attitude_error"})
    EXPECT_EQ(field(name), "") << name;
  // Two seconds are too short to settle, and the row says so: the team's
  // slowest modes (rotation and translation) decay more slowly than the run
  // lasts, one code for both, then not_settled.
  EXPECT_EQ(field("settled"), "0");
  EXPECT_EQ(field("warnings"), "slow_to_settle;not_settled");

  const json summary = json::parse(read_file(dir_ / "one" / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 2u);
  EXPECT_EQ(summary["cells"][1]["grid"]["controller.kp"], 0.5);
  EXPECT_EQ(summary["cells"][1]["N"], 4);
  EXPECT_EQ(summary["cells"][0]["stats"]["final_error_norm"]["count"], 5);
  // Each cell's share of trials with each warning code, every code listed,
  // as results.csv's warnings fields give them.
  const std::vector<std::string>& codes = cot::campaign::warning_codes();
  std::vector<std::vector<std::string>> warnings_of_cell(2);
  for (std::size_t start = row_start; start < results.size(); start = results.find('\n', start) + 1) {
    const auto row = cot::split_csv_record(results.substr(start, results.find('\n', start) - start));
    warnings_of_cell[std::stoul(row[0])].push_back(
        row[static_cast<std::size_t>(std::find(header.begin(), header.end(), "warnings") - header.begin())]);
  }
  for (std::size_t cell = 0; cell < 2; ++cell) {
    const json& shares = summary["cells"][cell]["warnings"];
    ASSERT_EQ(shares.size(), codes.size());
    for (const auto& code : codes) {
      const auto& fields = warnings_of_cell[cell];
      const double with = static_cast<double>(std::count_if(fields.begin(), fields.end(), [&](const std::string& f) {
        return (";" + f + ";").find(";" + code + ";") != std::string::npos;
      }));
      EXPECT_EQ(shares[code], with / 5.0) << cell << " " << code;
    }
  }
  EXPECT_EQ(summary["cells"][0]["warnings"]["not_settled"], 1.0);  // 2 s: no trial settles
  EXPECT_EQ(summary["cells"][0]["warnings"]["degenerate_team"], 0.0);
  // The kept trial opens in the viewer: its trajectory and the site are there.
  const json& kept = summary["cells"][0]["kept"][0];
  EXPECT_TRUE(fs::exists(dir_ / "one" / kept["trajectory"].get<std::string>()));
  EXPECT_TRUE(fs::exists(dir_ / "one" / "trials" / "viewer.html"));
  EXPECT_TRUE(fs::exists(dir_ / "one" / "trials" / (kept["name"].get<std::string>() + ".packed.json")));
}

// A trial's row says why it may be off (its warning codes, not_settled) and
// carries the summary's per-axis clipped shares and σ of |e_o|: a settled run
// under a limit that never binds, a limit that binds, and each with sensing noise.
TEST_F(CampaignTest, RowsSayWhyATrialDidNotSettleAndHowItsThrustClipped) {
  json scenario = short_box_scenario();
  scenario["simulation"]["duration"] = 80.0;  // the paper's box settles in about 50 s
  scenario["robot"]["sensing"] = {{"position_noise", 0.0}, {"velocity_noise", 0.0}, {"seed", 1}};
  write("short-box.json", scenario.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 1;
  plan["grid"] = nlohmann::ordered_json::parse(
      R"({"robot.thrust_limit": [[10, 10, 10], [0.1, 0.1, 0.1]], "robot.sensing.position_noise": [0, 0.001]})");
  plan.erase("random");
  plan.erase("keep");
  const cot::campaign::Plan loaded = cot::campaign::load_plan(plan_file(plan));
  const cot::campaign::TrialMaker maker(loaded);
  const std::vector<std::string> columns = cot::campaign::result_columns(loaded);
  for (std::size_t cell = 0; cell < 4; ++cell) {
    SCOPED_TRACE("cell " + std::to_string(cell));
    const cot::campaign::TrialRun run = maker.run(cell, 0);
    const std::vector<std::string> row = cot::split_csv_record(run.row.substr(0, run.row.size() - 1));
    ASSERT_EQ(row.size(), columns.size());
    const auto field = [&](const std::string& name) {
      return row[static_cast<std::size_t>(std::find(columns.begin(), columns.end(), name) - columns.begin())];
    };
    const cot::Summary& s = run.trajectory.summary;
    const bool binding = cell >= 2, noisy = cell % 2 == 1;
    ASSERT_TRUE(s.effects);
    // The codes, each once in the summary's order, then not_settled exactly when the run did not settle.
    std::string expected;
    for (const auto& code : s.warning_codes)
      if (expected.find(code) == std::string::npos) expected += (expected.empty() ? "" : ";") + code;
    if (!s.settled) expected += std::string(expected.empty() ? "" : ";") + "not_settled";
    EXPECT_EQ(field("warnings"), expected);
    EXPECT_EQ(field("settled") == "0", !field("warnings").empty());
    if (binding) {
      // Each robot must hold more than 0.1 N at the equilibrium along some axis: one code per robot and axis.
      ASSERT_FALSE(s.warning_codes.empty());
      EXPECT_EQ(s.warning_codes.size(), s.warnings.size());
      for (const auto& code : s.warning_codes) EXPECT_EQ(code, "thrust_limit_binding");
      // One reason, however many robots and axes it binds on.
      EXPECT_EQ(field("warnings").rfind("thrust_limit_binding"), field("warnings").find("thrust_limit_binding"));
      EXPECT_EQ(field("warnings").rfind("thrust_limit_binding", 0), 0u);
    } else if (!noisy) {
      EXPECT_TRUE(s.settled);  // the quiet team under a limit that never binds settles, and is not warned
      EXPECT_EQ(field("warnings"), "");
    }
    // The per-axis shares as the summary has them: 0 where 10 N never binds, some where 0.1 N does.
    ASSERT_TRUE(s.effects->axis_clipped_share);
    for (int a = 0; a < 3; ++a)
      EXPECT_EQ(field(std::string("clipped_share_") + char('x' + a)),
                cot::csv_number((*s.effects->axis_clipped_share)[a]));
    EXPECT_EQ(s.effects->axis_clipped_share->maxCoeff() > 0.0, binding);
    // σ of |e_o| only with noise.
    EXPECT_EQ(field("noise_error_std").empty(), !noisy);
    if (noisy) {
      EXPECT_EQ(field("noise_error_std"), cot::csv_number(s.effects->noise->error_norm_std));
    }
  }
}

// The theory column of a cell is mean |ρ_o|/N over the cell's placements. An
// independent Monte Carlo of the same sampler (another stream, 20000 teams)
// estimates E|ρ_o|/N; the two agree within 4 standard errors of their
// difference (both means of independent draws: SE² = var/n each), which a
// correct pipeline fails with probability about 6e-5.
TEST_F(CampaignTest, MeanPredictedErrorPerCellMatchesAnIndependentEstimate) {
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 300;
  plan["grid"] = {{"robots.count", {3, 8}}};
  plan["random"] = {{"robots", {{"surface", true}}}};
  plan.erase("keep");
  // The prediction is geometry alone: a run of one step gives it.
  json scenario = short_box_scenario();
  scenario["simulation"] = {{"duration", 0.01}, {"timestep", 0.01}, {"output_rate", 100.0}};
  write("short-box.json", scenario.dump(2));
  const Result r = cotransport("campaign " + plan_file(plan) + " --quiet --out " + out("c"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json summary = json::parse(read_file(dir_ / "c" / "summary.json"));

  const cot::Scenario base = cot::parse_scenario(scenario, dir_ / "short-box.json");
  const cot::SurfaceSampler sampler(base.payload.shape);
  const cot::Vec3 com = cot::compute_mass_properties(base).payload.com;
  for (const json& cell : summary["cells"]) {
    const auto n = cell["N"].get<std::size_t>();
    const json& stats = cell["stats"]["predicted_error_norm"];
    const double campaign_mean = cell["theory"]["predicted_error_norm_mean"].get<double>();
    // The same 300 values summed in two orders (as drawn, and sorted): each
    // sum's rounding error is below 300 ulps of the largest partial sum, so
    // the means agree within 300 · 2^-52 relative, about 7e-14.
    EXPECT_NEAR(campaign_mean, stats["mean"].get<double>(), 1e-13 * campaign_mean);

    // The cell's own spread, from its rows, for its standard error.
    std::istringstream rows(read_file(dir_ / "c" / "results.csv"));
    std::string line;
    std::getline(rows, line);
    const auto header = cot::split_csv_record(line);
    const auto column =
        static_cast<std::size_t>(std::find(header.begin(), header.end(), "predicted_error_norm") - header.begin());
    double sum_sq = 0.0;
    std::size_t count = 0;
    while (std::getline(rows, line)) {
      const auto fields = cot::split_csv_record(line);
      if (std::stoul(fields[0]) != cell["cell"].get<std::size_t>()) continue;
      const double x = std::stod(fields[column]);
      sum_sq += (x - campaign_mean) * (x - campaign_mean);
      ++count;
    }
    ASSERT_EQ(count, 300u);
    const double campaign_se = std::sqrt(sum_sq / (count - 1) / count);

    constexpr std::size_t kTeams = 20000;
    cot::Random random({987654321, n});
    double mc_sum = 0.0, mc_sum_sq = 0.0;
    for (std::size_t i = 0; i < kTeams; ++i) {
      cot::Vec3 rho = cot::Vec3::Zero();
      for (const auto& robot : cot::place_robots_on_surface(sampler, n, base.robot_size, random))
        rho += robot.position - com;
      const double x = rho.norm() / static_cast<double>(n);
      mc_sum += x;
      mc_sum_sq += x * x;
    }
    const double mc_mean = mc_sum / kTeams;
    const double mc_se = std::sqrt((mc_sum_sq / kTeams - mc_mean * mc_mean) / (kTeams - 1));
    EXPECT_LE(std::abs(campaign_mean - mc_mean), 4.0 * std::hypot(campaign_se, mc_se))
        << "N = " << n << ": campaign " << campaign_mean << " ± " << campaign_se << ", Monte Carlo " << mc_mean << " ± "
        << mc_se;
  }
}

TEST_F(CampaignTest, AKilledRunResumesToTheSameResults) {
  // 120 trials in ⌈120 / kLocalShardTrials⌉ = 3 shard files: [0, 40),
  // [40, 80) and [80, 120).
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 60;
  const std::string file = plan_file(plan);
  ASSERT_EQ(cotransport("campaign " + file + " --quiet --out " + out("whole")).exit_code, 0);

  // Killed (SIGKILL, by the test hook of app/campaign/campaign.cpp) once it
  // has finished 70 trials (one job: trials 0 to 69): the first shard is
  // written, the second is not.
  const Result killed = cotransport("campaign " + file + " --quiet --jobs 1 --out " + out("killed"),
                                    "COTRANSPORT_TEST_KILL_AFTER_TRIALS=70 ");
  // -1: the shell exec'd it and the signal shows; 137: the shell reports it.
  ASSERT_TRUE(killed.exit_code == -1 || killed.exit_code == 137) << killed.exit_code << ": " << killed.output;
  const fs::path shards = dir_ / "killed" / "shards";
  EXPECT_TRUE(fs::exists(shards / "shard-0-of-3.csv"));
  EXPECT_FALSE(fs::exists(shards / "shard-1-of-3.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "killed" / "results.csv"));
  // Every shard file there is complete: its two header lines and its rows.
  const std::size_t rows[] = {40, 40, 40};
  for (int k = 0; k < 3; ++k) {
    const fs::path shard = shards / ("shard-" + std::to_string(k) + "-of-3.csv");
    if (!fs::exists(shard)) continue;
    const std::string text = read_file(shard);
    EXPECT_EQ(static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n')), rows[k] + 2) << shard;
    EXPECT_EQ(text.back(), '\n') << shard;
  }
  // And a temporary of a writer that no longer runs, as a kill mid-write leaves.
  std::ofstream(shards / ".shard-1-of-3.partial-999999999-abcdefgh.csv") << "cell,tri";

  const Result resumed = cotransport("campaign " + file + " --out " + out("killed"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("skipped         1 shard already complete"), std::string::npos) << resumed.output;
  EXPECT_EQ(read_file(dir_ / "whole" / "results.csv"), read_file(dir_ / "killed" / "results.csv"));
  EXPECT_FALSE(fs::exists(shards / ".shard-1-of-3.partial-999999999-abcdefgh.csv"));

  // A run of a complete folder runs nothing.
  const Result again = cotransport("campaign " + file + " --out " + out("killed"));
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("skipped         3 shards already complete"), std::string::npos) << again.output;
  EXPECT_NE(again.output.find("ran             0 shards, 0 trials"), std::string::npos) << again.output;
}

TEST_F(CampaignTest, MergeNamesTheMissingShardsAndWritesNothing) {
  const std::string plan = plan_file(small_plan());
  ASSERT_EQ(cotransport("campaign " + plan + " --out " + out("c") + " --shard 0/3").exit_code, 0);
  ASSERT_EQ(cotransport("campaign " + plan + " --out " + out("c") + " --shard 2/3").exit_code, 0);
  const Result merge = cotransport("campaign merge " + out("c"));
  EXPECT_EQ(merge.exit_code, 1) << merge.output;
  EXPECT_NE(merge.output.find("shard-1-of-3.csv"), std::string::npos) << merge.output;
  EXPECT_EQ(merge.output.find("shard-0-of-3.csv"), std::string::npos) << merge.output;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "results.csv"));
  EXPECT_FALSE(fs::exists(dir_ / "c" / "summary.json"));
  // Another shard count for the same folder is refused.
  const Result other_split = cotransport("campaign " + plan + " --out " + out("c") + " --shard 1/4");
  EXPECT_EQ(other_split.exit_code, 2) << other_split.output;
  EXPECT_NE(other_split.output.find("split into 3 shards"), std::string::npos) << other_split.output;
}

TEST_F(CampaignTest, AChangedPlanOrBaseScenarioIsRefused) {
  nlohmann::ordered_json plan = small_plan();
  const std::string file = plan_file(plan);
  ASSERT_EQ(cotransport("campaign " + file + " --out " + out("c") + " --shard 0/2").exit_code, 0);
  plan["seed"] = 4;
  plan_file(plan);
  const Result changed = cotransport("campaign " + file + " --out " + out("c") + " --shard 1/2");
  EXPECT_EQ(changed.exit_code, 2) << changed.output;
  EXPECT_NE(changed.output.find("error: " + file + ": changed since the shards of"), std::string::npos)
      << changed.output;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "shards" / "shard-1-of-2.csv"));

  // The base scenario changed between the shards and the merge.
  plan["seed"] = 3;
  plan_file(plan);
  ASSERT_EQ(cotransport("campaign " + file + " --out " + out("c") + " --shard 1/2").exit_code, 0);
  json scenario = short_box_scenario();
  scenario["controller"]["kd"] = 4.0;
  write("short-box.json", scenario.dump(2));
  const Result merge = cotransport("campaign merge " + out("c"));
  EXPECT_EQ(merge.exit_code, 2) << merge.output;
  EXPECT_NE(merge.output.find("error: " + (dir_ / "short-box.json").string() + ": changed since the shards of"),
            std::string::npos)
      << merge.output;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "results.csv"));
}

// Seeds are 64-bit, taken exactly (2^53 + 1 was rounded to 2^53).
TEST_F(CampaignTest, PlanSeedsAreTakenExactly) {
  nlohmann::ordered_json plan = small_plan();
  plan["seed"] = 9007199254740993ULL;
  EXPECT_EQ(cot::campaign::load_plan(plan_file(plan)).seed, 9007199254740993ULL);
  plan["seed"] = 18446744073709551615ULL;
  EXPECT_EQ(cot::campaign::load_plan(plan_file(plan)).seed, 18446744073709551615ULL);
}

TEST_F(CampaignTest, BadPlansExitTwoNamingTheKeyAndWriteNothing) {
  struct Case {
    std::string key_path;  // a JSON pointer into the plan
    json value;
    std::string expected;  // in the message
  };
  const std::vector<Case> cases = {
      {"/colour", "red", "plan.json: colour: unknown key"},
      {"/trials", 0, "plan.json: trials: must be a whole number from 1 to 10000000, got 0\n"},
      // The probe's defect 18: "got 1.5, got 1.5", and 2^53 shown as 9.0072e+15.
      {"/trials", 1.5, "plan.json: trials: must be a whole number from 1 to 10000000, got 1.5\n"},
      {"/random/robot.sensing.seed",
       {{"integer", {0, 1e16}}},
       "plan.json: random.robot.sensing.seed.integer[1]: must be a whole number from -9007199254740992 to "
       "9007199254740992, got 1e+16\n"},
      {"/random/controller.kd",
       {{"uniform", {2, 1}}},
       "plan.json: random.controller.kd.uniform: must have low <= high in every element, got [2,1]\n"},
      {"/seed", -1, "plan.json: seed: must be a whole number from 0 to 18446744073709551615 (2^64 - 1)"},
      // The probe's defect 18: a fault's key on a scenario without faults was "faults: must be an array".
      {"/grid/faults.0.time", json::array({1.0}),
       "plan.json: grid.faults.0.time[0]: key path \"faults.0.time\" is not in the scenario: faults is not in the "
       "base scenario, so it has no element 0"},
      {"/grid/controller.kq", json::array({1}), "plan.json: grid.controller.kq[0]: setting controller.kq"},
      // The value once, where the scenario's message names it ("got null, got null" before).
      {"/grid/payload", json::array({nullptr}),
       "plan.json: grid.payload[0]: setting payload to null in cell 0 (the first of 2 cells with it) gives a "
       "scenario that is not valid: "},
      // null leaves the key out: the scenario then lacks it.
      {"/grid/payload", json::array({nullptr}), "short-box.json: payload: missing required key\n"},
      {"/grid/controller.kp", json::array({0.5, -1}), "plan.json: grid.controller.kp[1]: setting controller.kp to -1"},
      {"/grid/payload.mass", json::array(), "plan.json: grid.payload.mass: must list at least one value"},
      {"/random/controller.kd",
       {{"gauss", {5, 1}}},
       "plan.json: random.controller.kd: has unknown distribution \"gauss\""},
      {"/random/payload.position", {{"uniform", {{1, 1}, {2, 2, 2}}}}, "plan.json: random.payload.position.uniform"},
      {"/random/payload.mass",
       {{"uniform", {-1, 3}}},
       "plan.json: random.payload.mass.uniform[0]: setting payload.mass to -1"},
      {"/random/faults.0.time", {{"uniform", {1, 2}}}, "plan.json: random.faults.0.time.uniform[0]"},
      {"/random/robot.sensing.seed",
       {{"integer", {5, 1}}},
       "plan.json: random.robot.sensing.seed.integer: must have lowest <= highest"},
      {"/grid/robots.count", json::array({2, 4}), "plan.json: grid.robots.count: needs random.robots"},
      {"/keep/by", "colour", "plan.json: keep.by: must be one of"},
      {"/random/obstacles", json::parse(R"({"list": {"count": [3, 1], "each": {"position": [50, 0, 0]}}})"),
       "plan.json: random.obstacles.list.count: must have fewest <= most"},
      // The element alone is checked in the lists of the count's ends: here it has no shape.
      {"/random/obstacles", json::parse(R"({"list": {"count": [0, 2], "each": {"position": [50, 0, 0]}}})"),
       "plan.json: random.obstacles.list.count[1]: setting obstacles to"},
      {"/random/obstacles", json::parse(R"({"list": {"count": [1, 2],
         "each": {"shape": {"type": "sphere", "radius": 0.2}, "position": [50, 0, 0]},
         "random": {"shape.radius": {"uniform": [-1, 1]}}}})"),
       "plan.json: random.obstacles.list.random.shape.radius.uniform[0]: setting obstacles.0.shape.radius to -1"},
      // null removes a key, but not an element of a list.
      {"/grid/robots.1", json::array({nullptr}),
       "plan.json: grid.robots.1[0]: key path \"robots.1\" is not in the "
       "scenario: robots is a list: null cannot remove an element of it"},
  };
  for (const Case& c : cases) {
    nlohmann::ordered_json plan = small_plan();
    plan[json::json_pointer(c.key_path)] = c.value;
    const std::string file = plan_file(plan);
    const Result r = cotransport("campaign " + file + " --out " + out("bad"));
    EXPECT_EQ(r.exit_code, 2) << c.key_path << ": " << r.output;
    EXPECT_NE(r.output.find(c.expected), std::string::npos) << c.key_path << ": " << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad")) << c.key_path;
  }

  // Each value is valid alone, but not together: a fault on robot 3 of a
  // cell with two robots. The run refuses it before writing anything.
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = {{"robots.count", {4, 2}}, {"faults", {{{{"robot", 3}, {"time", 1.0}, {"mode", "off"}}}}}};
  plan["random"] = {{"robots", {{"surface", true}}}};
  const Result r = cotransport("campaign " + plan_file(plan) + " --out " + out("bad"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("plan.json: cell 1, trial 0 (robots.count = 2"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("faults[0].robot: must name a robot from 0 to 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
}

// A grid value naming a library that is not there is bad input found before
// anything is written: `campaign` and `campaign slurm` both exit 2 naming the
// grid key and its value (that of the cells that take it), and leave no
// folder. (Before, the library was first opened by the trials, after the
// folder was written.)
TEST_F(CampaignTest, AGridValueNamingAMissingLibraryIsRefusedBeforeAnythingIsWritten) {
  nlohmann::ordered_json scenario = short_box_scenario();
  scenario["controller"] = {
      {"type", "plugin"}, {"library", COTRANSPORT_MY_PD_PLUGIN}, {"params", {{"kp", 0.5}, {"kd", 5.0}}}};
  write("short-box.json", scenario.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan["random"].erase("controller.kd");
  plan["grid"] = {{"controller.library", {COTRANSPORT_MY_PD_PLUGIN, "missing.so"}}};
  const std::string file = plan_file(plan);
  for (const std::string command : {"campaign " + file + " --quiet", "campaign slurm " + file + " --tasks 2"}) {
    SCOPED_TRACE(command);
    const Result r = cotransport(command + " --out " + out("c"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const std::string part :
         {std::string("grid.controller.library[1]"), std::string("setting controller.library to \"missing.so\""),
          (dir_ / "missing.so").string(), std::string("does not exist")})
      EXPECT_NE(r.output.find(part), std::string::npos) << "'" << part << "' not in: " << r.output;
    EXPECT_FALSE(fs::exists(out("c")));
  }
}

// The shipped obstacle campaign as it ships (2 cells of 30 trials, about
// 3 s on two cores): results.csv gains min_clearance, contact_events and
// outcome; each cell's summary gives the outcome shares (summing to 1) and
// the share that touched the rock, which the command line prints. The
// safety stage's 0.8 m keeps every trial clear; at 0.01 m the team hits the
// rock. With the shipped seed the rock lands on the path and around the
// target often enough that the plan shows every outcome its title names:
// some trials reach the target, some are blocked (held off by the stage, or
// resting on the rock) and some touch it.
TEST_F(CampaignTest, TheObstacleCampaignReportsTheShareOfEachOutcome) {
  const fs::path campaigns = fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "campaigns";
  write("obstacle-base.json", read_file(campaigns / "obstacle-base.json"));
  const nlohmann::ordered_json plan = nlohmann::ordered_json::parse(read_file(campaigns / "obstacle-placement.json"));
  const Result r = cotransport("campaign " + plan_file(plan) + " --out " + out("sweep") + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("outcomes        cell 0 {\"safety.clearance\":0.8}: reached "), std::string::npos)
      << r.output;

  const std::string results = read_file(dir_ / "sweep" / "results.csv");
  const std::string header = results.substr(0, results.find('\n'));
  const std::string columns = ",peak_internal_force,warnings,min_clearance,contact_events,outcome,";
  EXPECT_NE(header.find(columns), std::string::npos) << header;
  const std::string contact = ",contact_impulse,largest_episode_impulse,largest_episode_mean_force";
  EXPECT_NE(header.find(contact), std::string::npos) << header;
  EXPECT_EQ(header.substr(header.size() - 8), ",failure") << header;
  const json summary = json::parse(read_file(dir_ / "sweep" / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 2u);
  double most_reached = 0.0, most_blocked = 0.0;
  for (const auto& cell : summary["cells"]) {
    const json& o = cell["outcomes"];
    // Shares of 30 trials, k/30 each: their sum is 1 to round-off.
    EXPECT_NEAR(o["reached"].get<double>() + o["blocked"].get<double>() + o["moving"].get<double>(), 1.0, 1e-12) << o;
    most_reached = std::max(most_reached, o["reached"].get<double>());
    most_blocked = std::max(most_blocked, o["blocked"].get<double>());
  }
  EXPECT_EQ(summary["cells"][0]["outcomes"]["collided"], 0.0);
  EXPECT_GT(summary["cells"][1]["outcomes"]["collided"].get<double>(), 0.0);
  EXPECT_GT(most_reached, 0.0);
  EXPECT_GT(most_blocked, 0.0);
}

}  // namespace

// The short box under the hostile law (tests/plugins/test_plugin.c): the
// PD law, then from t = 1 s whatever the grid's mode asks for.
nlohmann::ordered_json hostile_plan(const std::vector<std::string>& modes) {
  nlohmann::ordered_json plan = {{"format", "cotransport.campaign/1"},
                                 {"name", "hostile"},
                                 {"scenario", "hostile.json"},
                                 {"seed", 1},
                                 {"trials", 3},
                                 {"grid", {{"controller.params.mode", modes}}},
                                 // A good trial takes milliseconds, the memory mode under a second.
                                 {"limits", {{"trial_seconds", 2}, {"trial_memory_mb", 400}}}};
  return plan;
}

class HostileCampaignTest : public CampaignTest {
 protected:
  void SetUp() override {
    CampaignTest::SetUp();
    json scenario = short_box_scenario();
    scenario["controller"] = {{"type", "plugin"}, {"library", COTRANSPORT_TEST_PLUGIN}, {"params", {{"mode", "pd"}}}};
    write("hostile.json", scenario.dump(2));
  }
};

// The rows of results.csv, by the value of column `column`.
std::vector<std::vector<std::string>> rows_where(const std::string& results, const std::string& column,
                                                 const std::string& value) {
  std::istringstream in(results);
  std::string line;
  std::getline(in, line);
  const auto header = cot::split_csv_record(line);
  const auto at = static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin());
  std::vector<std::vector<std::string>> rows;
  while (std::getline(in, line)) {
    auto fields = cot::split_csv_record(line);
    if (fields.at(at) == value) rows.push_back(std::move(fields));
  }
  return rows;
}

// A grid value naming a library that is not there is bad input before
// anything is written, naming the grid key, the value once and the first
// cell that takes it: with the library's key last (fastest) that is cell 1,
// with it first cell 2.
TEST_F(HostileCampaignTest, AGridValueNamingAMissingLibraryNamesTheKeyAndTheCell) {
  for (const bool library_last : {true, false}) {
    SCOPED_TRACE(library_last);
    nlohmann::ordered_json plan = hostile_plan({"pd", "zero"});
    const json libraries = json::array({COTRANSPORT_TEST_PLUGIN, "missing.so"});
    if (library_last) {
      plan["grid"]["controller.library"] = libraries;
    } else {
      plan["grid"] = {{"controller.library", libraries}, {"controller.params.mode", {"pd", "zero"}}};
    }
    const Result r = cotransport("campaign " + plan_file(plan) + " --quiet --out " + out("c"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "c"));
    EXPECT_NE(r.output.find(std::string("plan.json: grid.controller.library[1]: setting controller.library to "
                                        "\"missing.so\" in cell ") +
                            (library_last ? "1" : "2") +
                            " (the first of 2 cells with it) gives a scenario that is not valid: " +
                            (dir_ / "hostile.json").string() + ": controller.library: library " +
                            (dir_ / "missing.so").string() + " does not exist\n"),
              std::string::npos)
        << r.output;
    EXPECT_EQ(r.output.find("got"), std::string::npos) << r.output;
  }
}

// The merge runs the kept trials again for their trajectories, in worker
// processes as the trials ran: a law that crashes on that run only (here
// told to by the environment the merge has) costs the kept trial its
// trajectory, and the merge finishes with the results the shards hold.
TEST_F(HostileCampaignTest, AKeptTrialWhoseRerunCrashesIsThatTrialsFailureAndTheMergeFinishes) {
  nlohmann::ordered_json plan = hostile_plan({"pd", "segfault-when-told"});
  plan["keep"] = {{"worst", 1}, {"by", "final_error_norm"}};
  const std::string file = plan_file(plan);
  for (const char* folder : {"calm", "told"})
    ASSERT_EQ(cotransport("campaign " + file + " --quiet --jobs 2 --shard 0/1 --out " + out(folder)).exit_code, 0);
  const Result calm = cotransport("campaign merge " + out("calm") + " --jobs 2");
  ASSERT_EQ(calm.exit_code, 0) << calm.output;
  EXPECT_EQ(calm.output.find("failed when run again"), std::string::npos) << calm.output;

  const Result told = cotransport("campaign merge " + out("told") + " --jobs 2", "COTRANSPORT_TEST_PLUGIN_CRASH=1 ");
  ASSERT_EQ(told.exit_code, 0) << told.output;
  const json calm_cells = json::parse(read_file(dir_ / "calm" / "summary.json"))["cells"];
  const json told_cells = json::parse(read_file(dir_ / "told" / "summary.json"))["cells"];
  ASSERT_EQ(calm_cells[1]["kept"].size(), 1u) << calm_cells;
  const std::size_t trial = calm_cells[1]["kept"][0]["trial"].get<std::size_t>();
  // summary.json lists the kept trials that have their trajectories.
  EXPECT_EQ(told_cells[0]["kept"], calm_cells[0]["kept"]);
  EXPECT_EQ(told_cells[1]["kept"], json::array());
  // Named by the folder's copy of the plan, which the merge reads.
  EXPECT_NE(told.output.find("warning: " + out("told") + "/plan.json: kept cell 1, trial " + std::to_string(trial) +
                             " failed when run again for its trajectory (signal:SIGSEGV): died of SIGSEGV "
                             "(Segmentation fault) in robot 0's controller at t = 1 s"),
            std::string::npos)
      << told.output;
  EXPECT_NE(told.output.find("(2 runs, 1 failed when run again)"), std::string::npos) << told.output;
  // The results are the shards', as without the crash; cell 0's kept trial
  // has its trajectory, cell 1's none.
  EXPECT_EQ(read_file(dir_ / "told" / "results.csv"), read_file(dir_ / "calm" / "results.csv"));
  std::size_t calm_trajectories = 0, told_trajectories = 0;
  for (const auto& [folder, count] : {std::pair{"calm", &calm_trajectories}, std::pair{"told", &told_trajectories}})
    for (const auto& entry : fs::directory_iterator(dir_ / folder / "trials"))
      *count += entry.path().string().size() > 16 &&
                entry.path().string().rfind(".trajectory.json") == entry.path().string().size() - 16;
  EXPECT_EQ(calm_trajectories, 2u);
  EXPECT_EQ(told_trajectories, 1u);
}

// A law that segfaults, exits, loops, aborts or takes memory past the limit
// fails its trials only: the campaign finishes (exit 0), each failed row names
// its kind and has empty figures, the good rows are those of a campaign of
// the good cell alone, summary.json counts the failures, and shards give the
// same bytes as 2 jobs.
TEST_F(HostileCampaignTest, EachWayALawFailsIsItsTrialsFailureAndTheCampaignGoesOn) {
  const std::string plan =
      plan_file(hostile_plan({"pd", "segfault", "exit", "loop", "abort", "memory", "compute-fails"}));
  const Result r = cotransport("campaign " + plan + " --quiet --jobs 2 --out " + out("all"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Each failure is told naming the plan, the cell and the trial.
  EXPECT_NE(r.output.find("warning: " + plan + ": cell 1, trial 2 failed (signal:SIGSEGV): died of SIGSEGV"),
            std::string::npos)
      << r.output;
  const std::string results = read_file(dir_ / "all" / "results.csv");
  const std::size_t figures = cot::campaign::figure_column_count();
  for (const auto& [mode, failure] :
       {std::pair{"segfault", "signal:SIGSEGV"}, std::pair{"exit", "exit:0"}, std::pair{"loop", "timeout"},
        std::pair{"abort", "signal:SIGABRT"}, std::pair{"memory", "out_of_memory"}}) {
    SCOPED_TRACE(mode);
    const auto rows = rows_where(results, "controller.params.mode", mode);
    ASSERT_EQ(rows.size(), 3u);
    for (const auto& row : rows) {
      EXPECT_EQ(row.back(), failure);
      for (std::size_t c = row.size() - 1 - figures; c + 1 < row.size(); ++c) EXPECT_EQ(row[c], "") << c;
    }
  }
  for (const auto& row : rows_where(results, "controller.params.mode", "compute-fails"))
    EXPECT_EQ(row.back().rfind("error:" + (dir_ / "hostile.json").string() + ": controller (plugin ", 0), 0u)
        << row.back();

  const std::string good = plan_file(hostile_plan({"pd"}), "good.json");
  ASSERT_EQ(cotransport("campaign " + good + " --quiet --out " + out("good")).exit_code, 0);
  const std::string good_results = read_file(dir_ / "good" / "results.csv");
  const std::string good_rows = good_results.substr(good_results.find('\n') + 1);
  EXPECT_EQ(results.substr(results.find('\n') + 1, good_rows.size()), good_rows);
  EXPECT_EQ(rows_where(results, "failure", "").size(), 3u);

  const json summary = json::parse(read_file(dir_ / "all" / "summary.json"));
  EXPECT_EQ(summary["cells"][0]["failures"],
            json::parse(R"({"signal": 0, "exit": 0, "timeout": 0, "out_of_memory": 0, "error": 0})"));
  EXPECT_EQ(summary["cells"][1]["failures"]["signal"], 3);
  EXPECT_EQ(summary["cells"][2]["failures"]["exit"], 3);
  EXPECT_EQ(summary["cells"][3]["failures"]["timeout"], 3);
  EXPECT_EQ(summary["cells"][5]["failures"]["out_of_memory"], 3);
  EXPECT_EQ(summary["cells"][6]["failures"]["error"], 3);
  EXPECT_EQ(summary["cells"][1]["stats"]["final_error_norm"]["count"], 0);

  // In shards of one job each, merged: the same bytes; a failed trial is a
  // finished one, so a second run finds nothing left to do.
  for (const char* shard : {"0/3", "1/3", "2/3"})
    ASSERT_EQ(cotransport("campaign " + plan + " --quiet --out " + out("sharded") + " --shard " + shard).exit_code, 0);
  ASSERT_EQ(cotransport("campaign merge " + out("sharded")).exit_code, 0);
  EXPECT_EQ(read_file(dir_ / "sharded" / "results.csv"), results);
  EXPECT_EQ(read_file(dir_ / "sharded" / "summary.json"), read_file(dir_ / "all" / "summary.json"));
  const Result again = cotransport("campaign " + plan + " --out " + out("sharded"));
  EXPECT_EQ(again.exit_code, 0) << again.output;
  EXPECT_EQ(again.output.find("failed ("), std::string::npos) << again.output;
}

// Without limits.trial_memory_mb a worker's memory is not limited (the
// good law's trials run), and limits out of their ranges or of unknown
// names are refused naming the key, before anything is written.
TEST_F(HostileCampaignTest, LimitsAreCheckedAndAbsentMeansNone) {
  nlohmann::ordered_json plan = hostile_plan({"pd"});
  plan["limits"].erase("trial_memory_mb");
  ASSERT_EQ(cotransport("campaign " + plan_file(plan) + " --quiet --out " + out("nolimit")).exit_code, 0);
  EXPECT_EQ(rows_where(read_file(dir_ / "nolimit" / "results.csv"), "failure", "").size(), 3u);
  for (const auto& [key, value, words] : {std::tuple{"trial_seconds", json(0), "limits.trial_seconds"},
                                          std::tuple{"trial_memory_mb", json(100), "limits.trial_memory_mb"},
                                          std::tuple{"trial_megabytes", json(1000), "limits.trial_megabytes"}}) {
    nlohmann::ordered_json bad = hostile_plan({"pd"});
    bad["limits"][key] = value;
    const Result r = cotransport("campaign " + plan_file(bad) + " --out " + out("bad"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(dir_ / "bad"));
  }
}

// Every file a trial reads is in the plan's hash: a plug-in library, one a
// grid value names, and an obstacle's mesh, each changed between two shards,
// is refused naming the file.
TEST_F(CampaignTest, ALibraryOrObstacleMeshChangedBetweenShardsIsRefusedNamingIt) {
  fs::copy_file(COTRANSPORT_MY_PD_PLUGIN, dir_ / "a.so");
  fs::copy_file(COTRANSPORT_MY_PD_PLUGIN, dir_ / "b.so");
  fs::copy_file(fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "meshes" / "rock.obj", dir_ / "rock.obj");
  json scenario = short_box_scenario();
  scenario["controller"] = {{"type", "plugin"}, {"library", "a.so"}, {"params", {{"kp", 0.5}, {"kd", 5.0}}}};
  scenario["obstacles"] = json::parse(
      R"([{"name": "rock", "shape": {"type": "mesh", "file": "rock.obj", "scale": 0.5}, "position": [20, 20, 20]}])");
  write("short-box.json", scenario.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan["grid"] = {{"controller.library", {"a.so", "b.so"}}};
  plan.erase("random");
  const std::string file = plan_file(plan);
  for (const std::string changed : {"a.so", "b.so", "rock.obj"}) {
    SCOPED_TRACE(changed);
    const std::string folder = out("c-" + changed);
    ASSERT_EQ(cotransport("campaign " + file + " --quiet --out " + folder + " --shard 0/2").exit_code, 0);
    const std::string bytes = read_file(dir_ / changed);
    std::ofstream(dir_ / changed, std::ios::binary | std::ios::app) << "\n";
    const Result r = cotransport("campaign " + file + " --quiet --out " + folder + " --shard 1/2");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("error: " + (dir_ / changed).string() + ": changed since the shards of"), std::string::npos)
        << r.output;
    EXPECT_FALSE(fs::exists(fs::path(folder) / "shards" / "shard-1-of-2.csv"));
    std::ofstream(dir_ / changed, std::ios::binary | std::ios::trunc) << bytes;
  }
}

// `outcome` is there exactly when the trial has obstacles, and a failed
// trial's figures are empty: the merge refuses a shard that says otherwise.
TEST_F(CampaignTest, MergeHoldsOutcomesToTheObstaclesAndFailuresToEmptyFigures) {
  json scenario = short_box_scenario();
  scenario["obstacles"] =
      json::parse(R"([{"name": "rock", "shape": {"type": "sphere", "radius": 0.5}, "position": [20, 20, 20]}])");
  write("short-box.json", scenario.dump(2));
  nlohmann::ordered_json plan = small_plan();
  plan.erase("random");
  plan["trials"] = 1;
  ASSERT_EQ(cotransport("campaign " + plan_file(plan) + " --quiet --out " + out("c") + " --shard 0/2").exit_code, 0);
  ASSERT_EQ(cotransport("campaign " + plan_file(plan) + " --quiet --out " + out("c") + " --shard 1/2").exit_code, 0);
  const fs::path shard = dir_ / "c" / "shards" / "shard-0-of-2.csv";
  const std::string good = read_file(shard);
  const std::size_t row_start = good.find('\n', good.find('\n') + 1) + 1;
  const auto header = cot::split_csv_record(good.substr(good.find('\n') + 1, row_start - good.find('\n') - 2));
  const auto fields = cot::split_csv_record(good.substr(row_start, good.size() - row_start - 1));
  const auto with = [&](const std::vector<std::pair<std::string, std::string>>& changes) {
    auto changed = fields;
    for (const auto& [column, value] : changes)
      changed[static_cast<std::size_t>(std::find(header.begin(), header.end(), column) - header.begin())] = value;
    return good.substr(0, row_start) + cot::csv_record(changed);
  };
  std::vector<std::string> blank_figures;
  const std::size_t first_figure = header.size() - 1 - cot::campaign::figure_column_count();
  for (std::size_t c = first_figure; c + 1 < header.size(); ++c) blank_figures.push_back(header[c]);
  const auto failed = [&](const std::string& failure, const std::string& keep) {
    std::vector<std::pair<std::string, std::string>> changes = {{"failure", failure}};
    for (const auto& column : blank_figures)
      if (column != keep) changes.push_back({column, ""});
    return with(changes);
  };
  const std::string at = shard.string() + ": line 3: ";
  for (const auto& [text, expected] : std::vector<std::pair<std::string, std::string>>{
           {with({{"outcome", ""}}), at + "outcome is \"\"; cell 0 has obstacles: reached, blocked or moving"},
           {failed("signal:SIGSEGV", "N"), at + "N is \"4\" for a trial that failed (signal:SIGSEGV)"},
           {failed("signal:segv", ""), at + "failure is \"signal:segv\", not empty, signal:SIG<NAME>"},
           {failed("exit:256", ""), at + "failure is \"exit:256\""},
           {failed("error:", ""), at + "failure is \"error:\""},
       }) {
    std::ofstream(shard, std::ios::binary | std::ios::trunc) << text;
    const Result r = cotransport("campaign merge " + out("c"));
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << expected << "\n" << r.output;
  }
  // Each form of a failure, with the figures empty, merges.
  for (const std::string failure : {"signal:SIGSEGV", "exit:0", "exit:255", "timeout", "out_of_memory", "error:x"}) {
    std::ofstream(shard, std::ios::binary | std::ios::trunc) << failed(failure, "");
    const Result r = cotransport("campaign merge " + out("c"));
    EXPECT_EQ(r.exit_code, 0) << failure << ": " << r.output;
  }
}
