#pragma once
// The two batch scripts that run a campaign on a Slurm cluster
// (`cotransport campaign slurm`, docs/campaign-format.md, "Slurm"):
//
// - campaign.sbatch, an array job of `tasks` tasks; task K runs shard K of
//   `tasks` (`cotransport campaign PLAN --out DIR --shard K/M`) on the CPUs
//   Slurm gave it;
// - merge.sbatch, the merge of the shards (`cotransport campaign merge DIR`,
//   which reruns the kept trials on its CPUs), submitted to start once every
//   task has succeeded (afterok).
//
// Text only: writing and submitting them is the command line's part.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace cot::campaign {

struct SlurmJob {
  std::filesystem::path cotransport;      // the executable the nodes run, absolute
  std::filesystem::path plan;             // the plan file, absolute
  std::filesystem::path out;              // the campaign folder, absolute, on storage the nodes share
  std::string name;                       // the plan's name: the jobs are `name` and `name-merge`
  int tasks = 1;                          // array tasks, one shard each, >= 1
  int cpus_per_task = 1;                  // each shard runs that many trials at once (--jobs)
  std::optional<std::string> partition;   // --partition, where given
  std::optional<std::string> time_limit;  // --time, where given (HH:MM:SS, or any form sbatch takes)
};

// Where the tasks' output goes: DIR/slurm/, one log per task (and one for the merge).
std::filesystem::path slurm_log_folder(const std::filesystem::path& out);

// `text` as one word for the shell and for sbatch's reading of #SBATCH lines
// (which honours the same single quotes): 'it'\''s' for it's.
std::string shell_quoted(std::string_view text);

// The array job's script. Task K runs `--shard K/M` with M = `tasks` written
// out, not $SLURM_ARRAY_TASK_COUNT, so that resubmitting only the missing
// shards (`sbatch --array=3,7 campaign.sbatch`, an array of 2) still runs
// shards 3 and 7 of M.
// @throws std::invalid_argument when a path, the name, the partition or the
// time limit holds a control character (a newline would end an #SBATCH line
// early), the folder or the partition a backslash (sbatch drops it), the
// partition is empty, or `tasks`
// or `cpus_per_task` is < 1.
std::string campaign_sbatch(const SlurmJob& job);

// The merge job's script; @throws as campaign_sbatch.
std::string merge_sbatch(const SlurmJob& job);

}  // namespace cot::campaign
