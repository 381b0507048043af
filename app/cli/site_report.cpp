#include "app/cli/site_report.h"

#include <cstdio>
#include <iostream>

#include "app/common/printable.h"

namespace cot::cli {

void print_site(const SiteResult& site, const std::filesystem::path& folder) {
  std::printf("site: %zu run%s listed in %s\n", site.listed, site.listed == 1 ? "" : "s",
              printable((folder / "index.html").string()).c_str());
}

void print_skipped(const SiteResult& site, bool quiet) {
  if (quiet) return;
  for (const auto& problem : site.skipped) std::cerr << "warning: site: left out " << printable(problem) << "\n";
}

}  // namespace cot::cli
