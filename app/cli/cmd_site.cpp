// cotransport site: rebuild the browsable site of an output folder from the
// trajectory files in it.

#include <cstdio>
#include <filesystem>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/site/site.h"

namespace cot::cli {

int site_command(const std::vector<std::string>& args) {
  std::vector<std::string> folders;
  bool standalone = false;
  ArgParser parser("site OUT_DIR [options]",
                   "Rebuilds the web site of OUT_DIR from its *.trajectory.json files alone: the viewer\n"
                   "(viewer.html), the run list (index.html, runs.json) and <name>.packed.json per run.\n"
                   "Serve the folder with any static server (python3 -m http.server) and open index.html.\n"
                   "Exits 2 when OUT_DIR is not a folder or holds a broken trajectory.");
  parser.positionals(&folders, 1);
  parser.flag("--standalone", &standalone,
              "also write <name>.html per run: viewer and data in one file that opens from disk");
  if (!parser.parse(args)) return kExitOk;
  if (folders.size() != 1) throw UsageError("give one OUT_DIR, got " + std::to_string(folders.size()));

  const std::filesystem::path folder = folders[0];
  const std::size_t runs = write_site(folder, SiteOptions{standalone});
  std::printf("site: %zu run%s listed in %s\n", runs, runs == 1 ? "" : "s", (folder / "index.html").string().c_str());
  return kExitOk;
}

}  // namespace cot::cli
