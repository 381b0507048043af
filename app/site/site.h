#pragma once
// The browsable site of an output folder (docs/web-viewer.md): the web viewer,
// the run list and, per run, the packed data the viewer loads.
//
// write_site() rebuilds it from the `*.trajectory.json` files in the folder;
// update_site() adds or replaces one run that a command has in memory, and
// costs the same however many runs the folder holds. Both hold an exclusive
// lock on the folder while they change the run list, so commands running
// side by side into one folder lose no entry.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "app/scenario/mass_properties.h"
#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory_reader.h"

namespace cot {

struct SiteOptions {
  // Also write `<name>.html` for every run: the viewer and the run in one
  // file that opens from disk with no server.
  bool standalone = false;
};

struct SiteResult {
  std::size_t listed = 0;            // runs in runs.json
  std::vector<std::string> skipped;  // one message per trajectory file left out, naming the file and the problem
};

// Writes into `folder`: for every `<name>.trajectory.json` there that reads
// as a trajectory (trajectory_reader.h) and whose <name> is a run name
// (run_name.h), `<name>.packed.json` (and `<name>.html` when
// `options.standalone`, or when one older than the run or its video's
// sidecar is there, so that none is left out of date); then viewer.html,
// viewer.js, style.css, runs.json and index.html listing those runs. Any
// other trajectory file is left out, and said so in `skipped`: one bad file
// never blocks the site. A run's video comes with its schedule from
// `<name>.video.json` when that sidecar names a file that is there.
// @throws InputError when `folder` is not a folder (nothing is written then).
SiteResult write_site(const std::filesystem::path& folder, const SiteOptions& options = {});

// Lists `run`, just written to `trajectory_file` in `folder`, in the folder's
// site: its packed data (and standalone page, as write_site decides), then
// runs.json with its entry added or replaced and entries whose trajectory
// file is gone dropped, and index.html. A folder with no valid runs.json yet
// is rebuilt as write_site() does, with `run` listed as given (its file is
// not read back).
// @throws InputError when the run's name cannot be listed or its video
// sidecar is not valid.
SiteResult update_site(const std::filesystem::path& folder, const TrajectoryDocument& run,
                       const std::filesystem::path& trajectory_file, const SiteOptions& options = {});

// update_site() for a run simulated in memory and just written to
// `trajectory_file` (trajectory_json.h): it is listed with its header and
// frames as the file holds them, without reading the file back. What `run`
// and the Python module's Run.write do; `trajectory` is taken by value so a
// caller done with it can move it in.
SiteResult update_site(const std::filesystem::path& folder, Trajectory trajectory, const Scenario& scenario,
                       const MassProperties& mass, const std::filesystem::path& trajectory_file,
                       const SiteOptions& options = {});

// `<folder>/<name>.html` for `<folder>/<name>.trajectory.json`.
// @throws InputError when <name> is one of the site's own pages.
std::filesystem::path standalone_path_for(const std::filesystem::path& trajectory_file);

}  // namespace cot
