// cotransport campaign: run a plan's trials into a folder, on every core or
// one shard at a time, and merge the shards (docs/campaign-format.md).

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

#include "app/campaign/campaign.h"
#include "app/campaign/plan.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/common/printable.h"

namespace cot::cli {

namespace {

// --jobs as given, or every core.
std::size_t job_count(const std::string& text) {
  if (text.empty()) return std::max(1u, std::thread::hardware_concurrency());
  return static_cast<std::size_t>(parse_whole_number("--jobs", text, 1, 1024));
}

// "1 trial", "2 trials": a count and its noun, plural but for one.
std::string counted(std::size_t n, const char* noun) { return std::to_string(n) + " " + noun + (n == 1 ? "" : "s"); }

// Before the work: what the whole campaign will write (the shard files
// hold as much as results.csv again).
void print_expected_output(const campaign::Plan& plan) {
  const campaign::OutputEstimate& e = plan.output;
  std::printf("  expected        results.csv about %s", campaign::byte_size_text(e.results_bytes).c_str());
  if (e.kept_trials != 0)
    std::printf(", trials/ about %s (%s)", campaign::byte_size_text(e.kept_bytes).c_str(),
                counted(e.kept_trials, "kept trial").c_str());
  std::printf("\n");
  std::fflush(stdout);
}

// With obstacles: each cell's shares of the outcomes, as summary.json has them.
void print_outcome_shares(const nlohmann::ordered_json& summary) {
  for (const auto& cell : summary["cells"]) {
    if (!cell.contains("outcomes")) continue;
    const nlohmann::ordered_json& o = cell["outcomes"];
    std::printf("  outcomes        cell %d %s: reached %.0f%%, blocked %.0f%%, moving %.0f%%; collided %.0f%%\n",
                cell["cell"].get<int>(), cell["grid"].dump().c_str(), 100.0 * o["reached"].get<double>(),
                100.0 * o["blocked"].get<double>(), 100.0 * o["moving"].get<double>(),
                100.0 * o["collided"].get<double>());
  }
}

int merge_and_report(const std::filesystem::path& folder, bool quiet, std::size_t jobs) {
  const campaign::MergeReport merged = campaign::merge_shards(folder, jobs);
  if (!merged.missing.empty()) {
    std::cerr << "cotransport campaign merge: " << merged.missing.size() << " shard"
              << (merged.missing.size() == 1 ? " is" : "s are") << " missing, nothing was merged:\n";
    for (const auto& file : merged.missing) std::cerr << "  " << printable(file.string()) << "\n";
    return kExitCheckFailed;
  }
  if (quiet) return kExitOk;
  std::printf("  results         %s (%s)\n", printable((folder / "results.csv").string()).c_str(),
              counted(merged.trials, "trial").c_str());
  std::printf("  summary         %s\n", printable((folder / "summary.json").string()).c_str());
  print_outcome_shares(merged.summary);
  if (merged.kept != 0)
    std::printf("  kept trials     %s (%s%s)\n", printable((folder / "trials" / "index.html").string()).c_str(),
                counted(merged.kept, "run").c_str(),
                merged.kept_failed.empty()
                    ? ""
                    : (", " + std::to_string(merged.kept_failed.size()) + " failed when run again").c_str());
  std::printf("  report          %s (serve the folder to open it)\n",
              printable((folder / "index.html").string()).c_str());
  return kExitOk;
}

int merge_command(const std::vector<std::string>& args) {
  std::vector<std::string> folders;
  std::string jobs_text;
  bool quiet = false;
  ArgParser parser("campaign merge DIR [--jobs J] [--quiet]",
                   "Joins DIR/shards/*.csv into DIR/results.csv and DIR/summary.json and runs the kept\n"
                   "trials again into DIR/trials (with the viewer site there); DIR/index.html is the report\n"
                   "page, with plots, for a browser (serve DIR). Exits 1 naming the missing\n"
                   "shards, writing nothing, when any is missing; 2 when DIR's plan or base scenario\n"
                   "changed since its shards were written.");
  parser.positionals(&folders, 1);
  parser.option("--jobs", &jobs_text, "J", "worker processes that rerun the kept trials (default: every core)");
  parser.flag("--quiet", &quiet, "print nothing but errors");
  if (!parser.parse(args)) return kExitOk;
  if (folders.size() != 1) throw UsageError("give one DIR, got " + std::to_string(folders.size()));
  return merge_and_report(folders[0], quiet, job_count(jobs_text));
}

int run_plan_command(const std::vector<std::string>& args) {
  std::vector<std::string> plans;
  std::string out_dir, jobs_text, shard_text;
  bool quiet = false;
  ArgParser parser(
      "campaign PLAN.json --out DIR [--jobs J] [--shard K/M] [--quiet]\n"
      "       cotransport campaign merge DIR [--jobs J] [--quiet]\n"
      "       cotransport campaign slurm PLAN.json --out DIR --tasks M [--submit]  (see campaign slurm --help)",
      "Runs every trial of the plan (each a scenario with the plan's grid values and random\n"
      "draws) into DIR, then merges: DIR/results.csv (a row per trial), DIR/summary.json\n"
      "(statistics per cell), DIR/index.html (the report page, with plots; serve DIR to open it)\n"
      "and DIR/trials (the kept trials, for the viewer). Trials run on\n"
      "--jobs worker processes and are written in shard files (DIR/shards), so a run that was stopped\n"
      "resumes where it was. With --shard K/M it runs only shard K (0-based) of M and does not\n"
      "merge: what one task of a cluster runs, before `campaign merge DIR`. A bad plan exits 2\n"
      "naming the plan key, and writes nothing.");
  parser.positionals(&plans, 1);
  parser.option("--out", &out_dir, "DIR", "the campaign's folder (created if missing; required)");
  parser.option("--jobs", &jobs_text, "J", "worker processes (default: every core)");
  parser.option("--shard", &shard_text, "K/M", "run shard K of M only (0 <= K < M), and do not merge");
  parser.flag("--quiet", &quiet, "no progress bar, print nothing but errors");
  if (!parser.parse(args)) return kExitOk;
  if (plans.size() != 1) throw UsageError("give one PLAN.json, got " + std::to_string(plans.size()));
  if (out_dir.empty()) throw UsageError("--out DIR is required");
  check_output_folder("--out", out_dir);

  campaign::RunOptions options;
  options.jobs = job_count(jobs_text);
  if (!shard_text.empty()) {
    options.shard = campaign::parse_shard(shard_text);
    if (!options.shard) throw UsageError("--shard: must be K/M with 0 <= K < M, got " + shard_text);
  }
  options.progress = !quiet;

  const campaign::Plan plan = campaign::load_plan(plans[0]);
  const std::filesystem::path folder = out_dir;
  if (!quiet) print_expected_output(plan);
  const campaign::RunReport run = campaign::run_shards(plan, folder, options);
  if (!quiet) {
    std::printf("%s: %s (%s of %zu) in %s\n", plan.name.c_str(), counted(plan.trial_count(), "trial").c_str(),
                counted(plan.cell_count(), "cell").c_str(), plan.trials, counted(run.shard_count, "shard").c_str());
    if (run.shards_skipped != 0)
      std::printf("  skipped         %s already complete\n", counted(run.shards_skipped, "shard").c_str());
    std::printf("  ran             %s, %s in %.1f s (%.1f trials/s, %s)\n", counted(run.shards_run, "shard").c_str(),
                counted(run.trials_run, "trial").c_str(), run.seconds,
                run.seconds > 0 ? run.trials_run / run.seconds : 0.0, counted(options.jobs, "job").c_str());
    if (run.trials_failed != 0)
      std::printf(
          "  failed          %s (their law crashed, exited, hung, ran out of memory or reported an "
          "error: results.csv's failure column)\n",
          counted(run.trials_failed, "trial").c_str());
  }
  if (options.shard) return kExitOk;
  return merge_and_report(folder, quiet, options.jobs);
}

// `campaign VERB ...`; anything else is `campaign PLAN ...`.
struct CampaignVerb {
  const char* name;
  int (*run)(const std::vector<std::string>&);
};

const CampaignVerb kCampaignVerbs[] = {
    {"merge", merge_command},
    {"slurm", campaign_slurm_command},
};

}  // namespace

int campaign_command(const std::vector<std::string>& args) {
  if (!args.empty())
    for (const auto& verb : kCampaignVerbs)
      if (args[0] == verb.name) return verb.run(std::vector<std::string>(args.begin() + 1, args.end()));
  return run_plan_command(args);
}

}  // namespace cot::cli
