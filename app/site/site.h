#pragma once
// The browsable site of an output folder (docs/web-viewer.md): the web viewer,
// the run list and, per run, the packed data the viewer loads. Everything is
// rebuilt from the `*.trajectory.json` files in the folder alone.

#include <cstddef>
#include <filesystem>

namespace cot {

struct SiteOptions {
  // Also write `<name>.html` for every run: the viewer and the run in one
  // file that opens from disk with no server.
  bool standalone = false;
};

// Writes into `folder`: viewer.html, viewer.js, style.css; for every
// `<name>.trajectory.json` there, `<name>.packed.json` (and `<name>.html`
// when `options.standalone`, or when one older than the run or its video's
// sidecar is there, so that none is left out of date); then runs.json and index.html listing every run. A run's
// video comes with its schedule from `<name>.video.json` when that sidecar
// names a file that is there. Returns the number of runs listed.
// @throws InputError naming the file (and the field) when `folder`, a
// trajectory or a video sidecar cannot be used.
std::size_t write_site(const std::filesystem::path& folder, const SiteOptions& options = {});

// Writes `out_html`: one page holding the viewer and the run of
// `trajectory_file`, with its video's schedule as write_site finds it.
// @throws InputError naming the file when it is not a valid trajectory, or its
// video sidecar is not valid.
void write_standalone(const std::filesystem::path& trajectory_file, const std::filesystem::path& out_html);

// `<folder>/<name>.html` for `<folder>/<name>.trajectory.json`.
std::filesystem::path standalone_path_for(const std::filesystem::path& trajectory_file);

}  // namespace cot
