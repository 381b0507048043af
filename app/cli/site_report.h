#pragma once
// What `run`, `render` and `site` print about the site they wrote.

#include <filesystem>
#include <set>
#include <string>

#include "app/site/site.h"

namespace cot::cli {

// "site: N runs listed in FOLDER/index.html" on stdout.
void print_site(const SiteResult& site, const std::filesystem::path& folder);

// One warning on stderr per trajectory file a site left out, once per
// command: `run` and `render` update the site after every run, and each
// update finds the same broken file again. `quiet` (--quiet) prints none.
class SkippedReport {
 public:
  explicit SkippedReport(bool quiet = false) : quiet_(quiet) {}
  void print(const SiteResult& site);

 private:
  bool quiet_;
  std::set<std::string> printed_;
};

}  // namespace cot::cli
