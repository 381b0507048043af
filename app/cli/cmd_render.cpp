// cotransport render: the video, snapshot and plots of runs, from their
// trajectory files alone (no simulation).

#include <cstdio>
#include <filesystem>
#include <set>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/render_args.h"
#include "app/common/atomic_file.h"
#include "app/site/site.h"
#include "app/trajectory/trajectory_json.h"

namespace cot::cli {

int render_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string out_dir;
  RenderArgs render_args;
  ArgParser parser("render OUT/<name>.trajectory.json... [options]",
                   "Renders each trajectory file to <name>.mp4 with no display (EGL), and with --snapshot\n"
                   "and --plots to pictures. Writes beside the trajectory unless --out is given, and\n"
                   "updates the site of a folder that has one (runs.json), so its viewer follows the new video.\n"
                   "Exits 2 for bad options or a broken trajectory file, 1 when rendering fails\n"
                   "(for example when no EGL display opens: the message says what to install).");
  parser.positionals(&files, 1);
  parser.option("--out", &out_dir, "DIR", "output folder (default: the trajectory file's folder)");
  render_args.declare(parser);
  if (!parser.parse(args)) return kExitOk;
  const render::RenderOptions options = render_args.options();

  // Read every file first, so a broken one stops the command before any rendering.
  std::vector<Trajectory> trajectories;
  for (const auto& file : files) trajectories.push_back(read_trajectory_file(file));
  std::set<std::string> targets;
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::filesystem::path folder =
        out_dir.empty() ? std::filesystem::path(files[i]).parent_path() : std::filesystem::path(out_dir);
    const std::string target = folder.empty() ? "." : folder.string();
    remove_stale_temporaries(target);
    std::printf("%s:\n", trajectories[i].name.c_str());
    render_and_report(trajectories[i], target, options);
    targets.insert(target);
  }
  // A site passes each video's schedule on to its viewer; left as it was, a
  // site in a folder just rendered into would pair new videos with old schedules.
  for (const auto& target : targets) {
    if (!std::filesystem::exists(std::filesystem::path(target) / "runs.json")) continue;
    const std::size_t listed = write_site(target);
    std::printf("site: %zu run%s listed in %s\n", listed, listed == 1 ? "" : "s",
                (std::filesystem::path(target) / "index.html").string().c_str());
  }
  return kExitOk;
}

}  // namespace cot::cli
