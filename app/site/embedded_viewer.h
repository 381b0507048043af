#pragma once
// The web viewer's files, built from web/ by web/build.mjs and compiled into
// the binary, so that `cotransport` writes a site from any directory.

#include <string_view>
#include <vector>

namespace cot {

struct EmbeddedFile {
  std::string_view name;  // e.g. "viewer.js"
  std::string_view content;
};

// index.html, viewer.html, viewer.js, style.css and standalone.html (the
// viewer page with script and style inlined, for one-file runs); report.html
// and report.js, the campaign report (campaign_report.h).
const std::vector<EmbeddedFile>& embedded_viewer_files();

// The content of the file `name` of embedded_viewer_files().
// @throws std::logic_error when there is none (a build that left it out).
std::string_view embedded_viewer_file(std::string_view name);

}  // namespace cot
