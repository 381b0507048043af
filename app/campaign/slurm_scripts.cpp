#include "app/campaign/slurm_scripts.h"

#include <stdexcept>

namespace cot::campaign {
namespace {

void require_one_line(std::string_view what, std::string_view text) {
  for (const char c : text) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte < 0x20 || byte == 0x7f)
      throw std::invalid_argument(std::string(what) + " holds a control character, which a batch script cannot carry");
  }
}

void check(const SlurmJob& job) {
  require_one_line("the cotransport executable's path", job.cotransport.string());
  require_one_line("the plan's path", job.plan.string());
  require_one_line("the campaign folder's path", job.out.string());
  require_one_line("the job name", job.name);
  if (job.out.string().find('\\') != std::string::npos)
    throw std::invalid_argument("the campaign folder's path holds a backslash, which sbatch drops from --output: " +
                                job.out.string());
  if (job.partition) {
    require_one_line("the partition", *job.partition);
    // sbatch reads "#SBATCH --partition='t\est'" as partition "test".
    if (job.partition->empty() || job.partition->find('\\') != std::string::npos)
      throw std::invalid_argument("the partition must be a partition's name, got '" + *job.partition + "'");
  }
  if (job.time_limit) require_one_line("the time limit", *job.time_limit);
  if (job.tasks < 1) throw std::invalid_argument("tasks must be >= 1, got " + std::to_string(job.tasks));
  if (job.cpus_per_task < 1)
    throw std::invalid_argument("cpus per task must be >= 1, got " + std::to_string(job.cpus_per_task));
}

// sbatch expands %A, %a, %j... in --output; a '%' of the folder's own name
// stays itself as "%%".
std::string output_pattern(const SlurmJob& job, std::string_view file_pattern) {
  std::string folder;
  for (const char c : slurm_log_folder(job.out).string()) {
    folder += c;
    if (c == '%') folder += '%';
  }
  return folder + "/" + std::string(file_pattern);
}

// As many trials at once as the CPUs Slurm gave the job (a shard's trials,
// the merge's reruns of kept trials), not every core of a node it shares.
constexpr const char* kJobsFromSlurm = " --jobs \"${SLURM_CPUS_PER_TASK:-1}\"";

// The #SBATCH lines both jobs share, after the shebang and the comment.
std::string directives(const SlurmJob& job, const std::string& name, std::string_view log_pattern) {
  std::string text = "#SBATCH --job-name=" + shell_quoted(name) + "\n";
  text += "#SBATCH --output=" + shell_quoted(output_pattern(job, log_pattern)) + "\n";
  text += "#SBATCH --cpus-per-task=" + std::to_string(job.cpus_per_task) + "\n";
  if (job.partition) text += "#SBATCH --partition=" + shell_quoted(*job.partition) + "\n";
  if (job.time_limit) text += "#SBATCH --time=" + shell_quoted(*job.time_limit) + "\n";
  return text;
}

}  // namespace

std::filesystem::path slurm_log_folder(const std::filesystem::path& out) { return out / "slurm"; }

std::string shell_quoted(std::string_view text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'')
      quoted += "'\\''";
    else
      quoted += c;
  }
  return quoted + "'";
}

std::string campaign_sbatch(const SlurmJob& job) {
  check(job);
  const std::string tasks = std::to_string(job.tasks);
  std::string text = "#!/bin/bash\n";
  text += "# Written by `cotransport campaign slurm`: array task K runs shard K of " + tasks + " of the campaign.\n";
  text += "# Submit merge.sbatch with --dependency=afterok:<this job's id>. To rerun only missing shards:\n";
  text += "# sbatch --array=K1,K2,... campaign.sbatch (a shard that finished is skipped).\n";
  text += "#SBATCH --array=0-" + std::to_string(job.tasks - 1) + "\n";
  text += directives(job, job.name, "shard-%a-%A.log");
  text += "set -euo pipefail\n";
  text += "exec " + shell_quoted(job.cotransport.string()) + " campaign " + shell_quoted(job.plan.string()) +
          " --out " + shell_quoted(job.out.string()) + " --shard \"${SLURM_ARRAY_TASK_ID}/" + tasks + "\"" +
          kJobsFromSlurm + "\n";
  return text;
}

std::string merge_sbatch(const SlurmJob& job) {
  check(job);
  std::string text = "#!/bin/bash\n";
  text += "# Written by `cotransport campaign slurm`: merges the shards of campaign.sbatch into\n";
  text += "# results.csv, summary.json and the report. Submit with --dependency=afterok:<array job id>.\n";
  text += directives(job, job.name + "-merge", "merge-%j.log");
  text += "set -euo pipefail\n";
  text += "exec " + shell_quoted(job.cotransport.string()) + " campaign merge " + shell_quoted(job.out.string()) +
          kJobsFromSlurm + "\n";
  return text;
}

}  // namespace cot::campaign
