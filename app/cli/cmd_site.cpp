// cotransport site: rebuild the browsable site of an output folder from the
// trajectory files in it.

#include <filesystem>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/site_report.h"

namespace cot::cli {

int site_command(const std::vector<std::string>& args) {
  std::vector<std::string> folders;
  bool standalone = false;
  ArgParser parser("site OUT_DIR [options]",
                   "Rebuilds the web site of OUT_DIR from its *.trajectory.json files alone: the viewer\n"
                   "(viewer.html), the run list (index.html, runs.json) and <name>.packed.json per run.\n"
                   "Serve the folder with any static server (python3 -m http.server) and open index.html.\n"
                   "A trajectory file that does not read as one is left out with a warning naming the file\n"
                   "and the key. Exits 2 when OUT_DIR is not a folder (and writes nothing), 3 when a file\n"
                   "cannot be written.");
  parser.positionals(&folders, 1);
  parser.flag("--standalone", &standalone,
              "also write <name>.html per run: viewer and data in one file that opens from disk");
  if (!parser.parse(args)) return kExitOk;
  if (folders.size() != 1) throw UsageError("give one OUT_DIR, got " + std::to_string(folders.size()));

  const std::filesystem::path folder = folders[0];
  const SiteResult site = write_site(folder, SiteOptions{standalone});
  print_skipped(site);
  print_site(site, folder);
  return kExitOk;
}

}  // namespace cot::cli
