// cotransport render: the video, snapshot and plots of runs, from their
// trajectory files alone (no simulation).

#include <cstdio>
#include <filesystem>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/render_args.h"
#include "app/cli/site_report.h"
#include "app/common/atomic_file.h"
#include "app/trajectory/trajectory_reader.h"

namespace cot::cli {

int render_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string out_dir;
  RenderArgs render_args;
  ArgParser parser("render OUT/<name>.trajectory.json... [options]",
                   "Renders each trajectory file to <name>.mp4 with no display (EGL), and with --snapshot\n"
                   "and --plots to pictures. Writes beside the trajectory unless --out is given, and\n"
                   "updates the site of a folder that has one (runs.json), so its viewer follows the new video.\n"
                   "Exits 2 for bad options or a broken trajectory file (the message names the key), 3 when\n"
                   "rendering fails (for example when no EGL display opens: the message says what to install).");
  parser.positionals(&files, 1);
  parser.option("--out", &out_dir, "DIR", "output folder (default: the trajectory file's folder)");
  render_args.declare(parser);
  if (!parser.parse(args)) return kExitOk;
  if (!out_dir.empty()) check_output_folder("--out", out_dir);
  const render::RenderOptions options = render_args.options();

  // Read every file first, so a broken one stops the command before any rendering.
  std::vector<TrajectoryDocument> runs;
  for (const auto& file : files) runs.push_back(read_trajectory_document(file));
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::filesystem::path trajectory_file = files[i];
    const std::filesystem::path folder =
        out_dir.empty() ? trajectory_file.parent_path() : std::filesystem::path(out_dir);
    const std::filesystem::path target = folder.empty() ? "." : folder;
    remove_stale_temporaries(target);
    std::printf("%s:\n", runs[i].trajectory.name.c_str());
    render_and_report(runs[i].trajectory, target.string(), options);
    // A site passes each video's schedule on to its viewer; left as it was, a
    // site in a folder just rendered into would pair the new video with the old schedule.
    if (!std::filesystem::exists(target / "runs.json")) continue;
    std::error_code error;
    const bool beside_its_run = std::filesystem::equivalent(
        trajectory_file.parent_path().empty() ? "." : trajectory_file.parent_path(), target, error);
    const SiteResult site = beside_its_run ? update_site(target, runs[i], trajectory_file) : write_site(target);
    print_skipped(site, options.quiet);
    print_site(site, target);
  }
  return kExitOk;
}

}  // namespace cot::cli
