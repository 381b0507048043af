// cotransport run: simulate scenarios and write their outputs.

#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/render_args.h"
#include "app/cli/scenario_runs.h"
#include "app/cli/site_report.h"
#include "app/common/atomic_file.h"
#include "app/trajectory/trajectory_json.h"

namespace cot::cli {

namespace {

void print_summary(const CompletedRun& run, const std::filesystem::path& trajectory_file) {
  const Summary& s = run.trajectory.summary;
  std::printf("%s: %.6g s simulated in %lld steps, %.3f s wall\n", run.scenario.name.c_str(), run.trajectory.t.back(),
              s.steps, run.wall_seconds);
  std::printf("  team            %zu robots, %s\n", run.trajectory.robot_count(),
              controllers::describe(run.scenario.controller).c_str());
  std::printf("  final error     |e_o|  = %.9f m  [%.6f, %.6f, %.6f]\n", s.final_error_norm, s.final_error.x(),
              s.final_error.y(), s.final_error.z());
  std::printf("  theory          |e_o*| = %.9f m  (|rho_o|/N; difference %.2e m)\n", s.predicted_error_norm,
              std::abs(s.final_error_norm - s.predicted_error_norm));
  if (s.settled)
    std::printf("  settled         yes, from t = %.3f s\n", *s.settling_time);
  else
    std::printf("  settled         no\n");
  std::printf("  trajectory      %s\n", trajectory_file.string().c_str());
}

}  // namespace

int run_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string out_dir = "out";
  RenderArgs render_args;
  bool standalone = false;
  ArgParser parser("run SCENARIO.json... [options]",
                   "Simulates each scenario, writes OUT/<name>.trajectory.json and renders OUT/<name>.mp4\n"
                   "(unless --no-video), prints a summary (final payload error, the theory's prediction,\n"
                   "whether and when it settled) and updates the folder's viewer site, OUT/index.html.\n"
                   "All scenarios are checked before any is run; a bad one exits with code 2.");
  parser.positionals(&files, 1);
  parser.option("--out", &out_dir, "DIR", "output folder (created if missing; default: out)");
  render_args.declare(parser);
  parser.flag("--standalone", &standalone,
              "also write OUT/<name>.html: viewer and run in one file that opens from disk");
  if (!parser.parse(args)) return kExitOk;
  const render::RenderOptions render_options = render_args.options();

  const auto scenarios = load_scenarios(files);
  create_output_folder(out_dir);
  remove_stale_temporaries(out_dir);
  SiteResult site;
  for (const auto& scenario : scenarios) {
    const CompletedRun run = simulate_scenario(scenario);
    print_warnings(run);
    const auto trajectory_file = write_trajectory_file(out_dir, run.trajectory, run.scenario, run.mass);
    print_summary(run, trajectory_file);
    render_and_report(run.trajectory, out_dir, render_options);
    // The folder's site lists every run in it, these and earlier ones; this
    // run goes in from memory, as its file would read back.
    const TrajectoryDocument written{trajectory_as_written(run.trajectory),
                                     trajectory_header_json(run.trajectory, run.scenario, run.mass)};
    site = update_site(out_dir, written, trajectory_file, SiteOptions{standalone});
    print_skipped(site);
  }
  print_site(site, out_dir);
  return kExitOk;
}

}  // namespace cot::cli
