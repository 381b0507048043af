#include "app/cli/site_report.h"

#include <cstdio>
#include <iostream>

namespace cot::cli {

void print_site(const SiteResult& site, const std::filesystem::path& folder) {
  std::printf("site: %zu run%s listed in %s\n", site.listed, site.listed == 1 ? "" : "s",
              (folder / "index.html").string().c_str());
}

void SkippedReport::print(const SiteResult& site) {
  if (quiet_) return;
  for (const auto& problem : site.skipped)
    if (printed_.insert(problem).second) std::cerr << "warning: site: left out " << problem << "\n";
}

}  // namespace cot::cli
