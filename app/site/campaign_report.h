#pragma once
// The report page of a campaign folder (docs/campaign-format.md#report):
// index.html with its script and style, which fetch the folder's
// summary.json and results.csv and draw them in the browser.

#include <filesystem>

namespace cot {

// Writes report.js, style.css and then index.html into `folder`, each
// atomically, so that no index.html names a file that is not there yet. The
// page reads the data when it opens, so this reads nothing but checks that
// summary.json is there: a campaign writes the report after its summary.
// @throws InputError naming the file when `folder/summary.json` is not a
// file (nothing is written then); std::runtime_error when a file cannot be written.
void write_campaign_report(const std::filesystem::path& folder);

}  // namespace cot
