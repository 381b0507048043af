#pragma once
// What `run`, `render` and `site` print about the site they wrote.

#include <filesystem>

#include "app/site/site.h"

namespace cot::cli {

// "site: N runs listed in FOLDER/index.html" on stdout.
void print_site(const SiteResult& site, const std::filesystem::path& folder);

// One warning on stderr per trajectory file the site left out; none when
// `quiet` (--quiet).
void print_skipped(const SiteResult& site, bool quiet = false);

}  // namespace cot::cli
