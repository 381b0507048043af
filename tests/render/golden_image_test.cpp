// One frame of a fixed scene against a stored picture. Set
// COTRANSPORT_UPDATE_GOLDEN=1 to rewrite the picture after a deliberate
// change of the look (and look at it before committing).

#include <gtest/gtest.h>

#include <cstdlib>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/render/render.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

using GoldenImageTest = test::EglTest;

TEST_F(GoldenImageTest, BoxTeamSnapshotMatchesTheStoredFrame) {
  const test::ScratchDir dir;
  RenderOptions options;
  options.video = false;
  options.snapshot = true;
  options.width = 320;
  options.height = 180;
  options.quiet = true;
  render_trajectory(test::box_team_trajectory(), dir.path(), options);
  const cv::Mat frame = cv::imread((dir.path() / "box-team.png").string());
  ASSERT_FALSE(frame.empty());
  const auto golden_path = test::render_data_dir() / "box_team_320x180.png";
  if (std::getenv("COTRANSPORT_UPDATE_GOLDEN") != nullptr) {
    ASSERT_TRUE(cv::imwrite(golden_path.string(), frame));
    GTEST_SKIP() << "rewrote " << golden_path;
  }
  const cv::Mat golden = cv::imread(golden_path.string());
  ASSERT_FALSE(golden.empty()) << "missing " << golden_path;
  ASSERT_EQ(golden.size(), frame.size());

  cv::Mat difference;
  cv::absdiff(frame, golden, difference);
  const cv::Scalar channel_means = cv::mean(difference);
  const double mean = channel_means[0] + channel_means[1] + channel_means[2];
  cv::Mat worst;
  cv::transform(difference, worst, cv::Matx13f(1, 1, 1));  // summed over channels
  const double far_off = cv::countNonZero(worst > 60) / double(worst.total());
  // Tolerance: rasterizers (Mesa versions, GPU drivers) differ in how they
  // anti-alias edges and text, which moves a few edge pixels by a lot and
  // leaves the rest alone. A wrong colour, a missing or moved object or a
  // moved camera changes thousands of pixels: a mean over 3 or more than 1 %
  // of the pixels far off. The mean's bound, 1.5, sits halfway between that
  // and what this render gives against itself on Mesa llvmpipe: 0 and 0.
  EXPECT_LE(mean, 1.5) << "mean difference summed over channels";
  EXPECT_LE(far_off, 0.01) << "fraction of pixels off by more than 60 (summed over channels)";
  if (HasFailure()) {
    const auto kept = std::filesystem::temp_directory_path() / "box_team_320x180.actual.png";
    cv::imwrite(kept.string(), frame);
    ADD_FAILURE() << "this render was kept as " << kept;
  }
}

}  // namespace
}  // namespace cot::render
