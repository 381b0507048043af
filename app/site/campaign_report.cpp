#include "app/site/campaign_report.h"

#include <system_error>

#include "app/common/atomic_file.h"
#include "app/common/json_node.h"
#include "app/site/embedded_viewer.h"

namespace cot {

namespace fs = std::filesystem;

void write_campaign_report(const fs::path& folder) {
  const fs::path summary = folder / "summary.json";
  std::error_code error;
  if (!fs::is_regular_file(summary, error)) {
    throw InputError(summary.string() + ": not a file; the report is written after the campaign's summary");
  }
  write_text_atomically(folder / "report.js", embedded_viewer_file("report.js"));
  write_text_atomically(folder / "style.css", embedded_viewer_file("style.css"));
  write_text_atomically(folder / "index.html", embedded_viewer_file("report.html"));
}

}  // namespace cot
