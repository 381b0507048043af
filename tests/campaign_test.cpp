// Campaigns (docs/campaign-format.md): the plan reader, trials as pure
// functions, and the command line end to end: the same bytes for any split
// into jobs and shards, resumption, missing shards, changed and bad plans.

#include <gtest/gtest.h>
#include <signal.h>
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
#include <sstream>
#include <string>
#include <thread>

#include "app/campaign/plan.h"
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
            "noise_error_mean_norm,max_peak_grip_force,peak_internal_force,min_clearance,contact_events,outcome");
  EXPECT_EQ(std::count(results.begin(), results.end(), '\n'), 11);
  // Every trial records its grip loads: those two figures are filled in;
  // the obstacle figures, the last three, are empty without obstacles.
  const std::size_t row_start = results.find('\n') + 1;
  const std::vector<std::string> row =
      cot::split_csv_record(results.substr(row_start, results.find('\n', row_start) - row_start));
  ASSERT_EQ(row.size(), 28u);
  EXPECT_GT(std::stod(row[23]), 0.0);  // max_peak_grip_force
  EXPECT_GT(std::stod(row[24]), 0.0);  // peak_internal_force
  for (std::size_t k = 25; k < 28; ++k) EXPECT_EQ(row[k], "") << k;

  const json summary = json::parse(read_file(dir_ / "one" / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 2u);
  EXPECT_EQ(summary["cells"][1]["grid"]["controller.kp"], 0.5);
  EXPECT_EQ(summary["cells"][1]["N"], 4);
  EXPECT_EQ(summary["cells"][0]["stats"]["final_error_norm"]["count"], 5);
  // The kept trial opens in the viewer: its trajectory and the site are there.
  const json& kept = summary["cells"][0]["kept"][0];
  EXPECT_TRUE(fs::exists(dir_ / "one" / kept["trajectory"].get<std::string>()));
  EXPECT_TRUE(fs::exists(dir_ / "one" / "trials" / "viewer.html"));
  EXPECT_TRUE(fs::exists(dir_ / "one" / "trials" / (kept["name"].get<std::string>() + ".packed.json")));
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
    EXPECT_DOUBLE_EQ(campaign_mean, stats["mean"].get<double>());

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
  // Enough trials for several local shard files (kLocalShardTrials each).
  nlohmann::ordered_json plan = small_plan();
  plan["trials"] = 60;
  const std::string file = plan_file(plan);
  ASSERT_EQ(cotransport("campaign " + file + " --quiet --out " + out("whole")).exit_code, 0);

  // Killed at whatever point it has reached: what it leaves is complete
  // shard files and hidden temporaries, never a half-written shard.
  const pid_t child = fork();
  if (child == 0) {
    execl(COTRANSPORT_BINARY, COTRANSPORT_BINARY, "campaign", file.c_str(), "--quiet", "--jobs", "2", "--out",
          out("killed").c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  kill(child, SIGKILL);
  waitpid(child, nullptr, 0);
  // And a temporary of a writer that no longer runs, as a kill mid-write leaves.
  fs::create_directories(dir_ / "killed" / "shards");
  std::ofstream(dir_ / "killed" / "shards" / ".shard-1-of-3.csv.999999999.tmp") << "cell,tri";

  const Result resumed = cotransport("campaign " + file + " --out " + out("killed"));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_EQ(read_file(dir_ / "whole" / "results.csv"), read_file(dir_ / "killed" / "results.csv"));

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
  EXPECT_NE(changed.output.find("campaign.json: plan_hash"), std::string::npos) << changed.output;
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
  EXPECT_NE(merge.output.find("plan_hash"), std::string::npos) << merge.output;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "results.csv"));
}

TEST_F(CampaignTest, BadPlansExitTwoNamingTheKeyAndWriteNothing) {
  struct Case {
    std::string key_path;  // a JSON pointer into the plan
    json value;
    std::string expected;  // in the message
  };
  const std::vector<Case> cases = {
      {"/colour", "red", "plan.json: colour: unknown key"},
      {"/trials", 0, "plan.json: trials: must be > 0, got 0"},
      {"/grid/controller.kq", json::array({1}), "plan.json: grid.controller.kq[0]: setting controller.kq"},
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

// The shipped obstacle campaign, cut to four trials a cell: results.csv gains
// min_clearance, contact_events and outcome; each cell's summary gives the
// outcome shares (summing to 1) and the share that touched the rock, which
// the command line prints. The safety stage's 0.8 m keeps every trial clear;
// at 0.01 m the team hits the rock.
TEST_F(CampaignTest, TheObstacleCampaignReportsTheShareOfEachOutcome) {
  const fs::path campaigns = fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "campaigns";
  write("obstacle-base.json", read_file(campaigns / "obstacle-base.json"));
  nlohmann::ordered_json plan = nlohmann::ordered_json::parse(read_file(campaigns / "obstacle-placement.json"));
  plan["trials"] = 4;
  const Result r = cotransport("campaign " + plan_file(plan) + " --out " + out("sweep") + " --jobs 2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("outcomes        cell 0 {\"safety.clearance\":0.8}: reached "), std::string::npos)
      << r.output;

  const std::string results = read_file(dir_ / "sweep" / "results.csv");
  const std::string header = results.substr(0, results.find('\n'));
  const std::string columns = ",peak_internal_force,min_clearance,contact_events,outcome";
  EXPECT_EQ(header.substr(header.size() - columns.size()), columns) << header;
  const json summary = json::parse(read_file(dir_ / "sweep" / "summary.json"));
  ASSERT_EQ(summary["cells"].size(), 2u);
  for (const auto& cell : summary["cells"]) {
    const json& o = cell["outcomes"];
    // Shares of four trials: exact quarters, so the sum is exact.
    EXPECT_EQ(o["reached"].get<double>() + o["blocked"].get<double>() + o["moving"].get<double>(), 1.0) << o;
  }
  EXPECT_EQ(summary["cells"][0]["outcomes"]["collided"], 0.0);
  EXPECT_GT(summary["cells"][1]["outcomes"]["collided"].get<double>(), 0.0);
}

}  // namespace
