// `cotransport campaign slurm` as a user runs it, without a cluster: the
// scripts and the campaign state it writes, the plans it refuses, and the
// submission through a stand-in `sbatch` on PATH that logs its arguments
// (a real cluster runs them in campaign_slurm_test.sh).

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "app/campaign/slurm_scripts.h"
#include "tests/cli_support.h"

namespace {

namespace fs = std::filesystem;
using cot::campaign::shell_quoted;

const fs::path kSourceDir = COTRANSPORT_SOURCE_DIR;
const fs::path kPlan = kSourceDir / "tests" / "slurm" / "small-plan.json";

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class CampaignSlurmCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("cotransport-campaign-slurm-" +
                                        std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_ / "bin");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // `cotransport campaign slurm PLAN --out TEST_DIR/out OPTIONS`.
  cot::test::Result slurm(const std::string& options, const std::string& environment = "",
                          const fs::path& plan = kPlan) const {
    return cot::test::cotransport(
        "campaign slurm " + shell_quoted(plan.string()) + " --out " + shell_quoted(out().string()) + " " + options,
        environment + " ");
  }
  fs::path out() const { return dir_ / "out"; }

  // A plan like small-plan.json in the test's folder (its scenario given by
  // an absolute path), with `change` applied.
  fs::path plan_copy(const std::function<void(nlohmann::ordered_json&)>& change) const {
    nlohmann::ordered_json plan = nlohmann::ordered_json::parse(read_file(kPlan));
    plan["scenario"] = (kSourceDir / "assets" / "campaigns" / "box-base.json").string();
    change(plan);
    const fs::path file = dir_ / "plan.json";
    std::ofstream(file) << plan.dump(2);
    return file;
  }

  // An `sbatch` on PATH that appends its arguments to sbatch.log, one call a
  // line, and then runs `behaviour` (bash, $n = the call's number).
  std::string fake_sbatch(const std::string& behaviour) const {
    const fs::path script = dir_ / "bin" / "sbatch";
    std::ofstream(script) << "#!/bin/bash\n"
                          << "echo \"$*\" >>" << shell_quoted((dir_ / "sbatch.log").string()) << "\n"
                          << "n=$(wc -l <" << shell_quoted((dir_ / "sbatch.log").string()) << ")\n"
                          << behaviour << "\n";
    fs::permissions(script, fs::perms::owner_all);
    return "PATH=" + shell_quoted((dir_ / "bin").string()) + ":\"$PATH\"";
  }

  fs::path dir_;
};

TEST_F(CampaignSlurmCommand, WritesBothScriptsAndTheCampaignStateWithAbsolutePaths) {
  // Relative paths in, absolute paths out: the nodes start elsewhere.
  const auto r = cot::test::cotransport(
      "campaign slurm small-plan.json --out " + shell_quoted((dir_ / "a b").string()) + " --tasks 4 --cpus-per-task 2",
      "cd " + shell_quoted(kPlan.parent_path().string()) + " && ");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path out = dir_ / "a b";
  EXPECT_NE(r.output.find("sbatch --dependency=afterok:<its job id> " + shell_quoted((out / "merge.sbatch").string())),
            std::string::npos)
      << r.output;
  const std::string array = read_file(out / "campaign.sbatch");
  const std::string exe = fs::canonical(COTRANSPORT_BINARY).string();
  EXPECT_NE(array.find("exec " + shell_quoted(exe) + " campaign " + shell_quoted(kPlan.string()) + " --out " +
                       shell_quoted(out.string()) + " --shard \"${SLURM_ARRAY_TASK_ID}/4\""),
            std::string::npos)
      << array;
  EXPECT_NE(array.find("#SBATCH --array=0-3\n"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --cpus-per-task=2\n"), std::string::npos) << array;
  EXPECT_NE(read_file(out / "merge.sbatch").find("campaign merge " + shell_quoted(out.string())), std::string::npos);
  EXPECT_TRUE(fs::is_directory(out / "slurm"));  // sbatch does not create the folder of --output
  // The state a shard would write: a shard of another split is refused.
  const auto state = nlohmann::json::parse(read_file(out / "campaign.json"));
  EXPECT_EQ(state["shards"], 4);
  EXPECT_EQ(read_file(out / "plan.json"), read_file(kPlan));
  const auto other_split = cot::test::cotransport("campaign " + shell_quoted(kPlan.string()) + " --out " +
                                                  shell_quoted(out.string()) + " --shard 0/3");
  EXPECT_EQ(other_split.exit_code, 2) << other_split.output;
}

TEST_F(CampaignSlurmCommand, ABadPlanExits2NamingTheKeyAndWritesNothing) {
  const fs::path plan = plan_copy([](nlohmann::ordered_json& p) { p["grid"]["controller.kq"] = {1}; });
  const auto r = slurm("--tasks 2", "", plan);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("grid.controller.kq"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out()));
}

// Each value is valid alone, but not together (a fault on robot 3 of a
// cell of two robots): refused here, not by every task on the cluster.
TEST_F(CampaignSlurmCommand, ACellTheScenarioRefusesExits2AndWritesNothing) {
  const fs::path plan = plan_copy([](nlohmann::ordered_json& p) {
    p["grid"] = {{"robots.count", {4, 2}}, {"faults", {{{{"robot", 3}, {"time", 1.0}, {"mode", "off"}}}}}};
    p["random"] = {{"robots", {{"surface", true}}}};
  });
  const auto r = slurm("--tasks 2", "", plan);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("faults[0].robot: must name a robot from 0 to 1"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(CampaignSlurmCommand, BadOptionsExit2AndWriteNothing) {
  for (const char* options : {"", "--tasks 0", "--tasks 2.5", "--tasks 2 --time 1h", "--tasks 2 --cpus-per-task 0",
                              "--tasks 2 --partition 'a b'", "--tasks 2 --partition 't\\est'",
                              "--tasks 2 --partition ''", "--tasks 2 --tasks 3", "--tasks 1000000"}) {
    const auto r = slurm(options);
    EXPECT_EQ(r.exit_code, 2) << options << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out()));
}

TEST_F(CampaignSlurmCommand, AChangedPlanIsRefusedLikeAShardWouldRefuseIt) {
  const fs::path plan = plan_copy([](nlohmann::ordered_json&) {});
  ASSERT_EQ(slurm("--tasks 2", "", plan).exit_code, 0);
  const std::string scripts = read_file(out() / "campaign.sbatch");
  plan_copy([](nlohmann::ordered_json& p) { p["seed"] = 6; });
  const auto r = slurm("--tasks 2", "", plan);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: " + plan.string() + ": changed since the shards of"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(out() / "campaign.sbatch"), scripts);
}

TEST_F(CampaignSlurmCommand, SubmitsTheArrayThenTheMergeAfterItSucceeds) {
  const auto r = slurm("--tasks 3 --submit", fake_sbatch("if ((n == 1)); then echo 41; else echo '42;cluster'; fi"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("submitted campaign.sbatch as job 41 (array 0-2)"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("submitted merge.sbatch as job 42 (after job 41 succeeds)"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(dir_ / "sbatch.log"), "--parsable " + (out() / "campaign.sbatch").string() +
                                                "\n--parsable --dependency=afterok:41 " +
                                                (out() / "merge.sbatch").string() + "\n");
}

TEST_F(CampaignSlurmCommand, WithoutSbatchOnPathItSaysSoAndExits3) {
  const auto r = slurm("--tasks 3 --submit", "PATH=" + shell_quoted((dir_ / "bin").string()));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("sbatch not found on PATH"), std::string::npos) << r.output;
  // The scripts are written and can be submitted by hand elsewhere.
  EXPECT_TRUE(fs::exists(out() / "campaign.sbatch"));
}

TEST_F(CampaignSlurmCommand, AFailedSubmissionExits3) {
  const auto r = slurm("--tasks 3 --partition nope --submit",
                       fake_sbatch("echo 'sbatch: error: invalid partition specified: nope' >&2; exit 1"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("invalid partition specified: nope"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("failed (exit status 1)"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("submitted"), std::string::npos) << r.output;
}

TEST_F(CampaignSlurmCommand, AFailedMergeSubmissionNamesTheQueuedArray) {
  const auto r = slurm("--tasks 3 --submit", fake_sbatch("if ((n == 1)); then echo 41; else exit 1; fi"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("job 41 is queued: submit the merge by hand with sbatch --dependency=afterok:41 " +
                          shell_quoted((out() / "merge.sbatch").string())),
            std::string::npos)
      << r.output;
}

TEST_F(CampaignSlurmCommand, SbatchPrintingNoJobIdIsAnError) {
  const auto r = slurm("--tasks 3 --submit", fake_sbatch("echo 'Submitted batch job 41'"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("printed no job id"), std::string::npos) << r.output;
}

}  // namespace
