// Frames for figures: --no-overlay leaves the scene alone (no title, facts
// panel, inset or keys), --view places the camera.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "app/render/effects_overlay.h"
#include "app/render/frame_pipeline.h"
#include "app/render/look.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

constexpr int kWidth = 640, kHeight = 360;

using FigureRenderTest = test::EglTest;

cv::Mat render_last(const EglContext& context, const PipelineSettings& base) {
  const Trajectory trajectory = test::box_team_trajectory();
  PipelineSettings settings = base;
  settings.width = kWidth;
  settings.height = kHeight;
  cv::Mat out;
  const double t = trajectory.t.back();
  render_frames(context, trajectory, settings, FrameSchedule{1, t, t},
                [&](const cv::Mat& bgr, long long) { out = bgr.clone(); });
  return out;
}

// Share of the pixels of `area` where two images differ.
double differing_share(const cv::Mat& a, const cv::Mat& b, const cv::Rect& area) {
  cv::Mat diff;
  cv::absdiff(a(area), b(area), diff);
  cv::Mat gray;
  cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
  return static_cast<double>(cv::countNonZero(gray > 8)) / area.area();
}

TEST_F(FigureRenderTest, NoOverlayDrawsNoTitleFactsPanelInsetOrKeys) {
  PipelineSettings bare;
  bare.overlay = false;
  PipelineSettings figure;
  figure.overlay_options.annotations = false;
  const cv::Mat scene = render_last(*context_, bare);
  const cv::Mat with_overlay = render_last(*context_, PipelineSettings{});
  const cv::Mat without = render_last(*context_, figure);
  // Where the overlay puts its panel (top left), inset (bottom right) and keys (bottom left).
  const cv::Rect panel(0, 0, kWidth / 3, kHeight / 5), inset(kWidth * 2 / 3, kHeight * 2 / 3, kWidth / 3, kHeight / 3),
      keys(0, kHeight - kHeight / 12, kWidth / 6, kHeight / 12);
  for (const cv::Rect& area : {panel, inset, keys}) {
    EXPECT_GT(differing_share(with_overlay, scene, area), 0.02) << area;  // the overlay is there by default
    EXPECT_LT(differing_share(without, scene, area), 0.005) << area;      // and gone with --no-overlay
  }
  // The scene's own marks stay: the target's ring and cross differ from the bare scene.
  EXPECT_GT(differing_share(without, scene, cv::Rect(0, 0, kWidth, kHeight)), 0.0005);
}

TEST_F(FigureRenderTest, AViewLooksAtThePayloadFromItsAnglesAndDistance) {
  PipelineSettings settings;
  settings.overlay = false;
  settings.view = CameraView{30.0, 20.0, 6.0};
  const cv::Mat front = render_last(*context_, settings);
  // The payload at rest is in the middle of the frame.
  const cv::Vec3b centre = front.at<cv::Vec3b>(kHeight / 2, kWidth / 2);
  const cv::Scalar payload = bgr_of(look().payload);
  EXPECT_LT(std::abs(centre[0] - payload[0]) + std::abs(centre[1] - payload[1]) + std::abs(centre[2] - payload[2]), 120)
      << centre;
  // Further away, the payload covers fewer pixels; from elsewhere, the picture changes.
  settings.view = CameraView{30.0, 20.0, 12.0};
  const cv::Mat far = render_last(*context_, settings);
  const auto payload_pixels = [&](const cv::Mat& image) {
    cv::Mat mask;
    cv::inRange(image, payload - cv::Scalar::all(40), payload + cv::Scalar::all(40), mask);
    return cv::countNonZero(mask);
  };
  EXPECT_LT(payload_pixels(far), 0.5 * payload_pixels(front));
  settings.view = CameraView{120.0, 20.0, 6.0};
  EXPECT_GT(differing_share(render_last(*context_, settings), front, cv::Rect(0, 0, kWidth, kHeight)), 0.05);
}

}  // namespace
}  // namespace cot::render
