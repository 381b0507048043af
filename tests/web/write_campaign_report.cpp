// Test helper: writes the campaign report into a folder that holds a
// summary.json, as a campaign's merge does, for the report's browser test to
// run on fixture campaigns.
//
//   write_campaign_report FOLDER

#include <exception>
#include <iostream>

#include "app/site/campaign_report.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_campaign_report FOLDER\n";
    return 2;
  }
  try {
    cot::write_campaign_report(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "write_campaign_report: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
