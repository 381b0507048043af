// What the video shows of gripper loads: --grip-arrows draws each robot's
// grip force from its grip point, in the look's grip colour, at a scale of
// 1, 2 or 5 × 10^k N per m; --inset internal-force plots ‖F_int‖(t); both
// refuse a trajectory without loads before anything is drawn.

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core.hpp>
#include <stdexcept>

#include "app/render/effects_overlay.h"
#include "app/render/frame_pipeline.h"
#include "app/render/loads_overlay.h"
#include "app/render/look.h"
#include "app/render/render.h"
#include "tests/render/loads_team_trajectory.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

using test::loads_team_trajectory;
using test::team_grip_forces;

double distance(const cv::Vec3b& a, const cv::Scalar& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += (a[i] - b[i]) * (a[i] - b[i]);
  return std::sqrt(sum);
}

struct Frame {
  cv::Mat bgr;
  Camera camera;
  SceneState state;
};

Frame render_at(const EglContext& context, const Trajectory& trajectory, double time, const OverlayOptions& options) {
  PipelineSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  settings.camera = CameraMode::kFollow;
  settings.overlay_options = options;
  Frame frame;
  render_frames(context, trajectory, settings, FrameSchedule{1, time, time},
                [&](const cv::Mat& bgr, long long) { frame.bgr = bgr.clone(); });
  frame.state = sample_scene(trajectory, time);
  frame.camera = follow_camera(frame.state, team_radius(trajectory), double(kWidth) / kHeight);
  return frame;
}

cv::Point pixel_of(const Frame& frame, const Vec3& p) {
  const Eigen::Vector3d q = frame.camera.project(p, kWidth, kHeight);
  return {static_cast<int>(q.x()), static_cast<int>(q.y())};
}

TEST(LoadsOverlay, TheScaleIsRoundAndDrawsThePeakAtMostPeakLengthTeamRadiiLong) {
  const Trajectory trajectory = loads_team_trajectory();
  ASSERT_TRUE(has_loads(trajectory));
  EXPECT_FALSE(has_loads(test::box_team_trajectory()));
  EXPECT_DOUBLE_EQ(peak_grip_force(trajectory), 0.8);
  const double scale = grip_newtons_per_metre(trajectory);
  // 0.8 N over (peak_length × 1.237 m): at most that long, and a round number.
  const double longest = 0.8 / scale;
  EXPECT_LE(longest, look().grip_peak_length * team_radius(trajectory) * (1 + 1e-12));
  EXPECT_GT(longest, 0.2 * look().grip_peak_length * team_radius(trajectory));
  const double mantissa = scale / std::pow(10.0, std::floor(std::log10(scale)));
  EXPECT_TRUE(std::abs(mantissa - 1) < 1e-9 || std::abs(mantissa - 2) < 1e-9 || std::abs(mantissa - 5) < 1e-9) << scale;
  EXPECT_EQ(grip_scale_label(2.0), "grip forces: 1 m = 2 N");
  Trajectory still = trajectory;
  for (auto& robot : still.summary.loads->robots) robot.peak_grip_force = 0.0;
  EXPECT_EQ(grip_newtons_per_metre(still), 1.0);
}

TEST(LoadsOverlay, ArrowsStartAtTheGripPointPosedWithThePayload) {
  const Trajectory trajectory = loads_team_trajectory();
  const SceneState state = sample_scene(trajectory, 7.0);
  const auto arrows = grip_arrows(trajectory, state, 2.0);
  ASSERT_EQ(arrows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_NEAR((arrows[i].from - state.X_WP * trajectory.summary.loads->grip_points[i]).norm(), 0.0, 1e-12);
    EXPECT_NEAR((arrows[i].to - arrows[i].from - team_grip_forces()[i] / 2.0).norm(), 0.0, 1e-12);
  }
}

TEST(LoadsOverlay, OptionsThatNeedLoadsRefuseATrajectoryWithoutThem) {
  const Trajectory old = test::box_team_trajectory();
  RenderOptions options;
  options.grip_arrows = true;
  const test::ScratchDir scratch;
  const auto message = [&] {
    try {
      render_trajectory(old, scratch.path(), options);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message().find("--grip-arrows needs gripper loads, and trajectory 'box-team' has none"), std::string::npos)
      << message();
  options.grip_arrows = false;
  options.inset = InsetPlot::kInternalForce;
  EXPECT_NE(message().find("--inset internal-force needs gripper loads"), std::string::npos) << message();
  EXPECT_TRUE(test::folder_entries(scratch.path()).empty()) << "refused, yet something was written";
}

using LoadsRenderTest = test::EglTest;

TEST_F(LoadsRenderTest, GripArrowsChangeThePixelsAtTheGripPointsInTheGripColour) {
  const Trajectory trajectory = loads_team_trajectory();
  const double time = 1.0;  // the team faces the follow camera
  const Frame without = render_at(*context_, trajectory, time, {});
  const Frame with = render_at(*context_, trajectory, time, {false, true, InsetPlot::kError});
  const double scale = grip_newtons_per_metre(trajectory);
  const cv::Scalar grip = bgr_of(look().grip);
  for (const auto& arrow : grip_arrows(trajectory, with.state, scale)) {
    // On the shaft, 40 % of the way from the grip point: clear of the head,
    // and of the gripper block drawn at the point itself.
    const cv::Point at = pixel_of(with, arrow.from + 0.4 * (arrow.to - arrow.from));
    // Tolerance: the pixel lies within 0.71 px of the shaft's centre line and
    // the shaft is 3 px wide at 720 rows (2.5 rounded), so it is (nearly) the
    // pure colour; 40 of 441 allows a sliver of blending.
    const cv::Vec3b seen = with.bgr.at<cv::Vec3b>(at), before = without.bgr.at<cv::Vec3b>(at);
    EXPECT_LT(distance(seen, grip), 40.0) << "at " << at << ": " << seen;
    // And without the option the scene there is another colour (the
    // payload's shaded side is the nearest, some 80 away).
    EXPECT_GT(distance(seen, cv::Scalar(before[0], before[1], before[2])), 50.0) << "at " << at << ": " << before;
  }
  // The scale is written bottom left, in the grip colour.
  const cv::Rect key(0, kHeight - 60, 300, 30);
  cv::Mat difference;
  cv::absdiff(with.bgr(key), without.bgr(key), difference);
  EXPECT_GT(cv::countNonZero(difference.reshape(1) > 60), 50) << "no scale label";
}

TEST_F(LoadsRenderTest, TheInsetPlotsTheInternalForce) {
  const Trajectory trajectory = loads_team_trajectory();
  const Frame error = render_at(*context_, trajectory, 20.0, {});
  const Frame internal = render_at(*context_, trajectory, 20.0, {false, false, InsetPlot::kInternalForce});
  // The inset, bottom right (30 % × 27 % of the frame, 1.5 % of its height
  // from the edges): its curve in the grip colour, which the error inset (in
  // the path colour) does not use.
  const int width = static_cast<int>(0.30 * kWidth), height = static_cast<int>(0.27 * kHeight);
  const int margin = static_cast<int>(0.015 * kHeight);
  const cv::Rect inset(kWidth - width - margin, kHeight - height - margin, width, height);
  const cv::Scalar grip = bgr_of(look().grip);
  const auto grip_pixels = [&](const cv::Mat& bgr) {
    int count = 0;
    for (int y = inset.y; y < inset.y + inset.height; ++y)
      for (int x = inset.x; x < inset.x + inset.width; ++x)
        if (distance(bgr.at<cv::Vec3b>(y, x), grip) < 40.0) ++count;
    return count;
  };
  // A 2 px line across most of the plot's width: hundreds of pixels.
  EXPECT_GT(grip_pixels(internal.bgr), 400);
  EXPECT_EQ(grip_pixels(error.bgr), 0);
  // The curve follows the values: at its peak (0.7 N, at t = 5.2 s) it runs
  // higher in the inset than at its lowest (0.1 N, at t = 15.7 s).
  const auto highest_row = [&](double from, double to) {
    const int left = inset.x + static_cast<int>((from / 20.0) * inset.width);
    const int right = inset.x + static_cast<int>((to / 20.0) * inset.width);
    for (int y = inset.y; y < inset.y + inset.height; ++y)
      for (int x = left; x < right; ++x)
        if (distance(internal.bgr.at<cv::Vec3b>(y, x), grip) < 40.0) return y;
    return inset.y + inset.height;
  };
  EXPECT_LT(highest_row(4.0, 6.5), highest_row(14.5, 17.0) - 20);
}

}  // namespace
}  // namespace cot::render
