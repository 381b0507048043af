// The campaign report's files: written whole beside summary.json, and not at
// all where there is no summary.json.

#include "app/site/campaign_report.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <string>

#include "app/common/json_node.h"
#include "app/site/embedded_viewer.h"

namespace cot {
namespace {

namespace fs = std::filesystem;

class CampaignReportTest : public ::testing::Test {
 protected:
  void SetUp() override {
    folder_ = fs::temp_directory_path() / ("cotransport-report-test-" + std::to_string(::getpid()));
    fs::remove_all(folder_);
    fs::create_directories(folder_);
  }
  void TearDown() override { fs::remove_all(folder_); }

  static std::string read(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }

  fs::path folder_;
};

TEST_F(CampaignReportTest, WritesThePageItsScriptAndStyleBesideTheSummary) {
  std::ofstream(folder_ / "summary.json") << "{}";
  write_campaign_report(folder_);
  EXPECT_EQ(read(folder_ / "index.html"), embedded_viewer_file("report.html"));
  EXPECT_EQ(read(folder_ / "report.js"), embedded_viewer_file("report.js"));
  EXPECT_EQ(read(folder_ / "style.css"), embedded_viewer_file("style.css"));
  // The page names its script and style, which sit beside it.
  EXPECT_NE(read(folder_ / "index.html").find("<script src=\"report.js\"></script>"), std::string::npos);
  EXPECT_NE(read(folder_ / "index.html").find("<link rel=\"stylesheet\" href=\"style.css\">"), std::string::npos);
  // Nothing else: no temporaries left behind.
  EXPECT_EQ(std::distance(fs::directory_iterator(folder_), fs::directory_iterator()), 4);
}

TEST_F(CampaignReportTest, WithoutASummaryWritesNothingAndNamesTheFile) {
  try {
    write_campaign_report(folder_);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((folder_ / "summary.json").string()), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_empty(folder_));
}

}  // namespace
}  // namespace cot
