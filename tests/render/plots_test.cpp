#include "app/render/plots.h"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "app/render/chart.h"
#include "app/render/error_history.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

// Pixels close to a colour (BGR), e.g. a series' line.
int pixels_near(const cv::Mat& image, const cv::Scalar& colour, int tolerance = 30) {
  cv::Mat mask;
  cv::inRange(image, colour - cv::Scalar::all(tolerance), colour + cv::Scalar::all(tolerance), mask);
  return cv::countNonZero(mask);
}

TEST(Plots, WritesThreeReadablePictures) {
  const test::ScratchDir dir;
  const auto files = write_plots(test::box_team_trajectory(), dir.path());
  ASSERT_EQ(files.size(), 3u);
  EXPECT_EQ(files[0].filename(), "box-team.position.png");
  EXPECT_EQ(files[1].filename(), "box-team.orientation.png");
  EXPECT_EQ(files[2].filename(), "box-team.error.png");
  for (const auto& file : files) {
    const cv::Mat image = cv::imread(file.string());
    ASSERT_FALSE(image.empty()) << file;
    EXPECT_EQ(image.cols, 1500);
    EXPECT_EQ(image.rows, 900);
    // Ink for axes and labels: thousands of dark pixels.
    EXPECT_GT(pixels_near(image, cv::Scalar(40, 40, 40), 40), 2000) << file;
  }
  EXPECT_EQ(test::folder_entries(dir.path()).size(), 3u);  // no temporary files left
}

TEST(Plots, PositionPlotDrawsEachCoordinateInItsColour) {
  const cv::Mat image = position_plot(test::box_team_trajectory());
  for (const cv::Scalar& colour : {cv::Scalar(189, 114, 0), cv::Scalar(25, 83, 217), cv::Scalar(32, 177, 237)})
    EXPECT_GT(pixels_near(image, colour), 500) << colour;
}

TEST(Plots, ErrorAxisSpansTheRunAndThePrediction) {
  Trajectory trajectory = test::box_team_trajectory();
  trajectory.summary.predicted_error_norm = 0.0004;
  const ErrorHistory history = error_history(trajectory);
  EXPECT_LE(history.axis_low, 0.0004);
  EXPECT_GE(history.axis_high, history.error_norm.front());
  EXPECT_LE(std::log10(history.axis_high / history.axis_low), kMaxDecades + 1e-9);
}

TEST(Chart, TextTooWideForTheFrameIsCutWithAnEllipsis) {
  const std::string title = "Six Astrobee robots at random on the box: thrust limits, 1 cm sensing noise — swept";
  EXPECT_EQ(fit_text("short", 0.7, 2, 400), "short");
  const std::string cut = fit_text(title, 0.7, 2, 400);
  EXPECT_LE(text_size(cut, 0.7, 2).width, 400);
  ASSERT_GT(cut.size(), 3u);
  EXPECT_EQ(cut.substr(cut.size() - 3), "...");
  EXPECT_EQ(title.compare(0, cut.size() - 3, cut, 0, cut.size() - 3), 0) << cut;
  // Cut at a character boundary: the em dash's bytes are all kept or all
  // dropped; and the longest start that fits, as cutting one character at a
  // time from the end finds it.
  for (int width = 300; width < 700; width += 7) {
    const std::string c = fit_text(title, 0.7, 2, width);
    ASSERT_NE(c, title) << width;  // the title is wider than any of these
    const std::size_t kept = c.size() - 3;
    if (kept > 0) {
      EXPECT_NE(static_cast<unsigned char>(title[kept]) & 0xC0, 0x80) << width;
    }
    std::size_t longest = title.size();
    while (longest > 0 && ((static_cast<unsigned char>(title[longest]) & 0xC0) == 0x80 ||
                           text_size(title.substr(0, longest) + "...", 0.7, 2).width > width))
      --longest;
    EXPECT_EQ(kept, longest) << width;
  }
  EXPECT_EQ(fit_text(title, 0.7, 2, 1), "...");
}

TEST(Chart, TicksAreRoundNumbersCoveringTheRange) {
  const auto ticks = nice_ticks(-0.13, 2.71, 6);
  ASSERT_FALSE(ticks.empty());
  EXPECT_DOUBLE_EQ(ticks.front(), 0.0);
  EXPECT_DOUBLE_EQ(ticks.back(), 2.5);
  EXPECT_DOUBLE_EQ(ticks[1] - ticks[0], 0.5);
  EXPECT_EQ(tick_label(0.5, 0.5), "0.5");
  EXPECT_EQ(tick_label(-2.0, 1.0), "-2");
  EXPECT_EQ(tick_label(1e-14, 0.5), "0");
}

}  // namespace
}  // namespace cot::render
