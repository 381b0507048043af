// cotransport export: the frames of trajectory files as tables for other
// tools (docs/csv-export.md).

#include <cstdio>
#include <filesystem>
#include <system_error>
#include <utility>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/common/atomic_file.h"
#include "app/common/json_node.h"
#include "app/trajectory/trajectory_csv.h"
#include "app/trajectory/trajectory_reader.h"

namespace cot::cli {

namespace fs = std::filesystem;

namespace {

// One file to export and where its table goes.
struct Export {
  fs::path input;
  Trajectory trajectory;
  fs::path target;
};

// Whether `a` and `b` are one file: the same file where both exist (through
// links too), else the same path once made absolute and normal.
bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code error;
  if (fs::equivalent(a, b, error)) return true;
  std::error_code error_a;
  std::error_code error_b;
  const fs::path canonical_a = fs::weakly_canonical(a, error_a);
  const fs::path canonical_b = fs::weakly_canonical(b, error_b);
  return !error_a && !error_b && canonical_a == canonical_b;
}

}  // namespace

int export_command(const std::vector<std::string>& args) {
  std::vector<std::string> files;
  std::string out_dir;
  bool csv = false;
  ArgParser parser("export OUT/<name>.trajectory.json... --csv [--out DIR]",
                   "Writes the frames of each trajectory file as <name>.csv, one row per frame, for MATLAB,\n"
                   "Python or a spreadsheet; the columns are described in docs/csv-export.md. Writes beside\n"
                   "the trajectory unless --out is given. Every file is read and checked before anything is\n"
                   "written, and each table appears whole or not at all. Exits 2 for bad options or a file\n"
                   "that is not a trajectory (the message names the file and the key), 3 when a file cannot\n"
                   "be written.");
  parser.positionals(&files, 1);
  parser.flag("--csv", &csv, "write CSV (RFC 4180 quoting; the one format so far, and required)");
  parser.option("--out", &out_dir, "DIR", "output folder, made if missing (default: each trajectory file's folder)");
  if (!parser.parse(args)) return kExitOk;
  if (!csv) throw UsageError("give the format: --csv");
  if (!out_dir.empty()) check_output_folder("--out", out_dir);

  // Read every file first, so a bad one stops the command before anything is written.
  std::vector<Export> exports;
  for (const std::string& file : files) {
    Export e{file, read_trajectory_file(file), {}};
    const fs::path folder = out_dir.empty() ? e.input.parent_path() : fs::path(out_dir);
    e.target = (folder.empty() ? fs::path(".") : folder) / (e.trajectory.name + ".csv");
    exports.push_back(std::move(e));
  }
  for (std::size_t i = 0; i < exports.size(); ++i) {
    for (std::size_t j = 0; j < exports.size(); ++j) {
      if (same_file(exports[i].target, exports[j].input))
        throw InputError(exports[j].input.string() + ": the export of " + exports[i].input.string() +
                         " would be written over it, as " + exports[i].target.string());
      if (j < i && same_file(exports[i].target, exports[j].target))
        throw InputError(exports[i].input.string() + ": name: \"" + exports[i].trajectory.name +
                         "\" is also the name of " + exports[j].input.string() + " (both would be exported to " +
                         exports[i].target.string() + ")");
    }
  }

  if (!out_dir.empty()) create_output_folder(out_dir);
  for (const Export& e : exports) {
    remove_stale_temporaries(e.target.parent_path());
    write_trajectory_csv_file(e.target, e.trajectory);
    std::printf("%s: %s (%zu rows)\n", e.trajectory.name.c_str(), printable(e.target.string()).c_str(),
                e.trajectory.frame_count());
  }
  return kExitOk;
}

}  // namespace cot::cli
