// The batch scripts of `cotransport campaign slurm`, on their text and by
// running them through bash with a stand-in for cotransport that prints the
// arguments it got (the cluster itself is campaign_slurm_test.sh's part).

#include "app/campaign/slurm_scripts.h"

#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "tests/cli_support.h"

namespace cot::campaign {
namespace {

namespace fs = std::filesystem;

SlurmJob plain_job() {
  SlurmJob job;
  job.cotransport = "/opt/cot/bin/cotransport";
  job.plan = "/home/a/plans/box-n-sweep.json";
  job.out = "/shared/sweep";
  job.name = "box-n-sweep";
  job.tasks = 16;
  return job;
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  for (const char c : text) {
    if (c == '\n') {
      lines.push_back(line);
      line.clear();
    } else {
      line += c;
    }
  }
  EXPECT_TRUE(line.empty()) << "the script does not end with a newline";
  return lines;
}

bool has_line(const std::string& text, const std::string& line) {
  for (const auto& l : lines_of(text))
    if (l == line) return true;
  return false;
}

TEST(SlurmScripts, ShellQuotedIsOneWordWhateverItHolds) {
  EXPECT_EQ(shell_quoted("plain"), "'plain'");
  EXPECT_EQ(shell_quoted("with space"), "'with space'");
  EXPECT_EQ(shell_quoted("it's"), "'it'\\''s'");
  EXPECT_EQ(shell_quoted("$HOME `x` \"y\""), "'$HOME `x` \"y\"'");
  EXPECT_EQ(shell_quoted(""), "''");
}

TEST(SlurmScripts, CampaignIsAnArrayOfOneShardPerTask) {
  const std::string text = campaign_sbatch(plain_job());
  EXPECT_EQ(lines_of(text).front(), "#!/bin/bash");
  EXPECT_TRUE(has_line(text, "#SBATCH --array=0-15")) << text;
  EXPECT_TRUE(has_line(text, "#SBATCH --job-name='box-n-sweep'")) << text;
  EXPECT_TRUE(has_line(text, "#SBATCH --output='/shared/sweep/slurm/shard-%a-%A.log'")) << text;
  EXPECT_TRUE(has_line(text, "#SBATCH --cpus-per-task=1")) << text;
  EXPECT_EQ(text.find("--partition"), std::string::npos) << text;
  EXPECT_EQ(text.find("--time"), std::string::npos) << text;
  // The task count is written out, so that an array of only the missing
  // shards still runs them as shards of 16.
  EXPECT_TRUE(has_line(text,
                       "exec '/opt/cot/bin/cotransport' campaign '/home/a/plans/box-n-sweep.json' --out "
                       "'/shared/sweep' --shard \"${SLURM_ARRAY_TASK_ID}/16\" --jobs \"${SLURM_CPUS_PER_TASK:-1}\""))
      << text;
}

TEST(SlurmScripts, OneTaskIsAnArrayOfOne) {
  SlurmJob job = plain_job();
  job.tasks = 1;
  const std::string text = campaign_sbatch(job);
  EXPECT_TRUE(has_line(text, "#SBATCH --array=0-0")) << text;
  EXPECT_NE(text.find("--shard \"${SLURM_ARRAY_TASK_ID}/1\""), std::string::npos) << text;
}

TEST(SlurmScripts, PartitionTimeAndCpusWhereGiven) {
  SlurmJob job = plain_job();
  job.partition = "short";
  job.time_limit = "00:30:00";
  job.cpus_per_task = 8;
  for (const std::string& text : {campaign_sbatch(job), merge_sbatch(job)}) {
    EXPECT_TRUE(has_line(text, "#SBATCH --partition='short'")) << text;
    EXPECT_TRUE(has_line(text, "#SBATCH --time='00:30:00'")) << text;
  }
  // The merge reruns the kept trials on as many CPUs.
  for (const std::string& text : {campaign_sbatch(job), merge_sbatch(job)})
    EXPECT_TRUE(has_line(text, "#SBATCH --cpus-per-task=8")) << text;
}

TEST(SlurmScripts, MergeRunsCampaignMergeOnTheFolder) {
  const std::string text = merge_sbatch(plain_job());
  EXPECT_EQ(text.find("--array"), std::string::npos) << text;
  EXPECT_TRUE(has_line(text, "#SBATCH --job-name='box-n-sweep-merge'")) << text;
  EXPECT_TRUE(has_line(text, "#SBATCH --output='/shared/sweep/slurm/merge-%j.log'")) << text;
  EXPECT_TRUE(has_line(
      text, "exec '/opt/cot/bin/cotransport' campaign merge '/shared/sweep' --jobs \"${SLURM_CPUS_PER_TASK:-1}\""))
      << text;
  // The dependency is the submitter's part (sbatch --dependency=afterok:<id>);
  // the script says so.
  EXPECT_NE(text.find("--dependency=afterok:<array job id>"), std::string::npos) << text;
}

TEST(SlurmScripts, APercentInTheFolderIsNotAPattern) {
  SlurmJob job = plain_job();
  job.out = "/shared/100% sure";
  EXPECT_TRUE(has_line(campaign_sbatch(job), "#SBATCH --output='/shared/100%% sure/slurm/shard-%a-%A.log'"));
  // Only --output has patterns: the command gets the folder as it is.
  EXPECT_NE(campaign_sbatch(job).find("--out '/shared/100% sure'"), std::string::npos);
}

TEST(SlurmScripts, RefusesWhatABatchScriptCannotCarry) {
  const std::vector<std::pair<const char*, std::function<void(SlurmJob&)>>> changes = {
      {"a newline in the folder", [](SlurmJob& j) { j.out = "/shared/two\nlines"; }},
      {"a tab in the plan", [](SlurmJob& j) { j.plan = "/plans/tab\there.json"; }},
      {"a backslash in the folder", [](SlurmJob& j) { j.out = "/shared/back\\slash"; }},
      {"a newline in the partition", [](SlurmJob& j) { j.partition = "a\nb"; }},
      {"a backslash in the partition", [](SlurmJob& j) { j.partition = "t\\est"; }},
      {"an empty partition", [](SlurmJob& j) { j.partition = ""; }},
      {"a newline in the time", [](SlurmJob& j) { j.time_limit = "1:00\n"; }},
      {"no tasks", [](SlurmJob& j) { j.tasks = 0; }},
      {"no CPUs", [](SlurmJob& j) { j.cpus_per_task = 0; }},
  };
  for (const auto& [what, change] : changes) {
    SlurmJob job = plain_job();
    change(job);
    EXPECT_THROW(campaign_sbatch(job), std::invalid_argument) << what;
    EXPECT_THROW(merge_sbatch(job), std::invalid_argument) << what;
  }
}

// Runs `script` with bash in an environment like a Slurm task's and returns
// what it printed.
std::string run_in_bash(const fs::path& script, const std::string& environment) {
  const std::string command = "env " + environment + " bash " + shell_quoted(script.string());
  const test::Result result = test::shell(command);
  EXPECT_EQ(result.exit_code, 0) << command << "\n" << result.output;
  return result.output;
}

void write_file(const fs::path& file, const std::string& text) {
  std::ofstream(file, std::ios::binary) << text;
  ASSERT_TRUE(fs::exists(file));
}

// The shell reads the paths back as they were, spaces, quotes, dollars and
// all, and the shard and job count come from Slurm's variables.
TEST(SlurmScripts, TheShellGetsThePathsBackWordForWord) {
  const fs::path folder = fs::path(::testing::TempDir()) / "slurm scripts 'odd' $HOME";
  fs::remove_all(folder);
  fs::create_directories(folder);
  const fs::path fake = folder / "fake cotransport";
  write_file(fake, "#!/bin/bash\nfor a in \"$@\"; do printf '[%s]\\n' \"$a\"; done\n");
  fs::permissions(fake, fs::perms::owner_all);

  SlurmJob job = plain_job();
  job.cotransport = fake;
  job.plan = folder / "a plan's name.json";
  job.out = folder / "out `dir`";
  job.tasks = 5;
  write_file(folder / "campaign.sbatch", campaign_sbatch(job));
  write_file(folder / "merge.sbatch", merge_sbatch(job));

  EXPECT_EQ(
      run_in_bash(folder / "campaign.sbatch", "SLURM_ARRAY_TASK_ID=3 SLURM_ARRAY_TASK_COUNT=2 SLURM_CPUS_PER_TASK=4"),
      "[campaign]\n[" + job.plan.string() + "]\n[--out]\n[" + job.out.string() +
          "]\n[--shard]\n[3/5]\n[--jobs]\n[4]\n");
  // Without SLURM_CPUS_PER_TASK (older Slurm sets it only when asked for), one job.
  EXPECT_EQ(run_in_bash(folder / "campaign.sbatch", "SLURM_ARRAY_TASK_ID=0"),
            "[campaign]\n[" + job.plan.string() + "]\n[--out]\n[" + job.out.string() +
                "]\n[--shard]\n[0/5]\n[--jobs]\n[1]\n");
  EXPECT_EQ(run_in_bash(folder / "merge.sbatch", "SLURM_JOB_ID=9 SLURM_CPUS_PER_TASK=2"),
            "[campaign]\n[merge]\n[" + job.out.string() + "]\n[--jobs]\n[2]\n");
  fs::remove_all(folder);
}

}  // namespace
}  // namespace cot::campaign
