// cotransport campaign slurm: write (and optionally submit) the batch
// scripts that run a campaign's shards as a Slurm array job and merge them
// once all have succeeded (docs/campaign-format.md, "Slurm").

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <regex>
#include <stdexcept>

#include "app/campaign/campaign.h"
#include "app/campaign/plan.h"
#include "app/campaign/slurm_scripts.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/common/atomic_file.h"

extern char** environ;

namespace cot::cli {
namespace {

namespace fs = std::filesystem;

// Slurm's own limit on an array's size (MaxArraySize) is far below this.
int parse_count(const std::string& option, const std::string& text) {
  return static_cast<int>(parse_whole_number(option, text, 1, 1000000));
}

// The forms sbatch's --time takes: minutes, MM:SS, HH:MM:SS, D-HH, D-HH:MM,
// D-HH:MM:SS; checked here so that a script written without --submit does
// not fail only once someone submits it.
void check_time_limit(const std::string& text) {
  static const std::regex forms(R"(\d+(:\d+){0,2}|\d+-\d+(:\d+){0,2})");
  if (!std::regex_match(text, forms))
    throw UsageError("--time must be HH:MM:SS (or another form sbatch takes: MM, D-HH:MM:SS), got '" + text + "'");
}

// This process's own executable, which the nodes run: the same build as the
// one that wrote the scripts.
fs::path this_executable() {
  std::error_code error;
  const fs::path exe = fs::read_symlink("/proc/self/exe", error);
  if (error) throw std::runtime_error("cannot find this program's path (/proc/self/exe): " + error.message());
  return exe;
}

// Runs `sbatch ARGS...` and returns the job id it prints with --parsable
// ("<id>" or "<id>;<cluster>"). sbatch's messages go to our stderr.
// @throws std::runtime_error when sbatch is not on PATH, fails, or prints no id.
std::string submit(const std::vector<std::string>& args) {
  std::cout.flush();  // what we printed comes before sbatch's messages
  std::vector<std::string> words = {"sbatch", "--parsable"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw std::runtime_error(std::string("cannot make a pipe: ") + std::strerror(errno));
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  pid_t child = 0;
  const int spawned = ::posix_spawnp(&child, "sbatch", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[1]);
  if (spawned != 0) {
    ::close(pipe_fds[0]);
    throw std::runtime_error(spawned == ENOENT ? "sbatch not found on PATH: submit from a machine with Slurm's "
                                                 "client tools (Debian package slurm-client)"
                                               : std::string("cannot run sbatch: ") + std::strerror(spawned));
  }
  std::string output;
  char buffer[4096];
  ssize_t n = 0;
  while ((n = ::read(pipe_fds[0], buffer, sizeof buffer)) > 0 || (n < 0 && errno == EINTR))
    if (n > 0) output.append(buffer, static_cast<std::size_t>(n));
  ::close(pipe_fds[0]);
  int status = 0;
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  std::string command;
  for (const auto& w : words) command += (command.empty() ? "" : " ") + w;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(command + " failed (" +
                             (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                                : "killed by signal " + std::to_string(WTERMSIG(status))) +
                             ")");
  static const std::regex parsable(R"((\d+)(;\S*)?\s*)");
  std::smatch id;
  if (!std::regex_match(output, id, parsable))
    throw std::runtime_error(command + " printed no job id: '" + output + "'");
  return id[1];
}

}  // namespace

int campaign_slurm_command(const std::vector<std::string>& args) {
  std::vector<std::string> plans;
  std::string out_dir, tasks_text, cpus_text = "1", partition, time_limit;
  bool do_submit = false;
  ArgParser parser("campaign slurm PLAN.json --out DIR --tasks M [options]",
                   "Writes DIR/campaign.sbatch, a Slurm array job of M tasks where task K runs shard K of M\n"
                   "(cotransport campaign PLAN --out DIR --shard K/M), and DIR/merge.sbatch, which merges\n"
                   "the shards (cotransport campaign merge DIR) once all have succeeded. DIR must be on\n"
                   "storage every node sees, and this cotransport at the same path on every node. The\n"
                   "plan is checked first (exit 2 naming the key; nothing written) and DIR's campaign\n"
                   "state written, so a changed plan is refused here as by a shard. With --submit, sbatch\n"
                   "submits both (the merge with --dependency=afterok on the array) and the job ids are\n"
                   "printed; a missing sbatch or a failed submission exits 3.");
  parser.positionals(&plans, 1);
  parser.option("--out", &out_dir, "DIR", "the campaign folder (created if missing), shared by the nodes");
  parser.option("--tasks", &tasks_text, "M", "array tasks, one shard each");
  parser.option("--cpus-per-task", &cpus_text, "C",
                "CPUs per task; each shard runs that many trials at once (default 1)");
  parser.option("--partition", &partition, "P", "the partition to run in (default: the cluster's default)");
  parser.option("--time", &time_limit, "HH:MM:SS", "time limit per task and for the merge");
  parser.flag("--submit", &do_submit, "submit both scripts with sbatch and print the job ids");
  if (!parser.parse(args)) return kExitOk;
  if (plans.size() != 1) throw UsageError("give one PLAN.json, got " + std::to_string(plans.size()));
  if (out_dir.empty()) throw UsageError("--out DIR is required");
  if (tasks_text.empty()) throw UsageError("--tasks M is required");
  if (!partition.empty() && partition.find_first_of(" \t\\") != std::string::npos)
    throw UsageError("--partition must be one partition name, got '" + partition + "'");
  if (!time_limit.empty()) check_time_limit(time_limit);

  campaign::SlurmJob job;
  job.tasks = parse_count("--tasks", tasks_text);
  job.cpus_per_task = parse_count("--cpus-per-task", cpus_text);
  if (!partition.empty()) job.partition = partition;
  if (!time_limit.empty()) job.time_limit = time_limit;
  job.cotransport = this_executable();
  job.plan = fs::absolute(plans[0]).lexically_normal();
  job.out = fs::absolute(out_dir).lexically_normal();

  const campaign::Plan plan = campaign::load_plan(job.plan);
  job.name = plan.name;
  std::string campaign_script, merge_script;
  try {
    campaign_script = campaign::campaign_sbatch(job);
    merge_script = campaign::merge_sbatch(job);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }

  campaign::prepare_folder(plan, job.out, static_cast<std::size_t>(job.tasks));
  create_output_folder(campaign::slurm_log_folder(job.out));
  const fs::path campaign_file = job.out / "campaign.sbatch";
  const fs::path merge_file = job.out / "merge.sbatch";
  write_text_atomically(campaign_file, campaign_script);
  write_text_atomically(merge_file, merge_script);
  std::cout << "wrote " << campaign_file.string() << " (" << job.tasks << " tasks, one shard each) and "
            << merge_file.string() << "\n";
  if (!do_submit) {
    std::cout << "submit with: sbatch " << campaign::shell_quoted(campaign_file.string())
              << ", then: sbatch --dependency=afterok:<its job id> " << campaign::shell_quoted(merge_file.string())
              << "\n";
    return kExitOk;
  }

  const std::string array_id = submit({campaign_file.string()});
  std::cout << "submitted campaign.sbatch as job " << array_id << " (array 0-" << job.tasks - 1 << ")" << std::endl;
  std::string merge_id;
  try {
    merge_id = submit({"--dependency=afterok:" + array_id, merge_file.string()});
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string(e.what()) + "; job " + array_id +
                             " is queued: submit the merge by hand with sbatch --dependency=afterok:" + array_id + " " +
                             campaign::shell_quoted(merge_file.string()));
  }
  std::cout << "submitted merge.sbatch as job " << merge_id << " (after job " << array_id << " succeeds)\n";
  return kExitOk;
}

}  // namespace cot::cli
