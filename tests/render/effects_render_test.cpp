// What the video shows of robot effects: thrust arrows in the look's colour,
// clipped ones in the warning colour; failed robots in their own colours
// from their fault time; robots turned by their orientation; the facts
// panel's lines. Ideal runs keep their look (golden_image_test.cpp).

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "app/render/effects_overlay.h"
#include "app/render/frame_pipeline.h"
#include "app/render/look.h"
#include "tests/render/effects_team_trajectory.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

cv::Vec3b bgr_pixel(const Colour& c) {
  const cv::Scalar s = bgr_of(c);
  return cv::Vec3b(static_cast<uchar>(std::lround(s[0])), static_cast<uchar>(std::lround(s[1])),
                   static_cast<uchar>(std::lround(s[2])));
}

double distance(const cv::Vec3b& a, const cv::Vec3b& b) {
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) sum += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
  return std::sqrt(sum);
}

// The frames of `schedule` as the pipeline hands them to the encoder, and
// the camera they were drawn with (follow mode, which is easy to redo here).
struct Rendered {
  std::vector<cv::Mat> frames;
  std::vector<Camera> cameras;
  std::vector<SceneState> states;
};

Rendered render(const EglContext& context, const Trajectory& trajectory, const FrameSchedule& schedule, bool overlay) {
  PipelineSettings settings;
  settings.width = kWidth;
  settings.height = kHeight;
  settings.camera = CameraMode::kFollow;
  settings.overlay = overlay;
  Rendered rendered;
  render_frames(context, trajectory, settings, schedule,
                [&](const cv::Mat& bgr, long long) { rendered.frames.push_back(bgr.clone()); });
  for (long long j = 0; j < schedule.count; ++j) {
    rendered.states.push_back(sample_scene(trajectory, schedule.time_of(j)));
    rendered.cameras.push_back(
        follow_camera(rendered.states.back(), team_radius(trajectory), double(kWidth) / kHeight));
  }
  return rendered;
}

cv::Vec3b pixel_at(const cv::Mat& bgr, const Camera& camera, const Vec3& p) {
  const Eigen::Vector3d q = camera.project(p, kWidth, kHeight);
  return bgr.at<cv::Vec3b>(static_cast<int>(q.y()), static_cast<int>(q.x()));
}

using EffectsRenderTest = test::EglTest;

TEST_F(EffectsRenderTest, ThrustArrowsAreInTheWarningColourWhereClippedAndTheNormalOneWhereNot) {
  const Trajectory trajectory = test::effects_team_trajectory();
  // t = 0: robots 0 and 2 clipped, 1 not; t = 20: robot 0 stuck, no longer clipped.
  const Rendered r = render(*context_, trajectory, FrameSchedule{2, 0.0, 20.0}, true);
  const Look& l = look();
  const std::vector<std::vector<bool>> clipped = {{true, false, true}, {false, false, true}};
  for (std::size_t j = 0; j < 2; ++j) {
    for (std::size_t i = 0; i < 3; ++i) {
      // On the shaft, 60 % of the way to the tip: clear of the head.
      const Vec3 centre = r.states[j].robot_positions[i];
      const Vec3 on_shaft = centre + 0.6 * l.thrust_scale * test::effects_team_forces()[i];
      const cv::Vec3b seen = pixel_at(r.frames[j], r.cameras[j], on_shaft);
      const cv::Vec3b wanted = bgr_pixel(clipped[j][i] ? l.thrust_clipped : l.thrust);
      const cv::Vec3b other = bgr_pixel(clipped[j][i] ? l.thrust : l.thrust_clipped);
      // Tolerance: the pixel lies within 0.71 px of the shaft's centre line
      // and the shaft is 3 px wide at 720 rows, so anti-aliasing leaves it
      // (nearly) the pure colour; 40 of 441 allows a sliver of blending.
      EXPECT_LT(distance(seen, wanted), 40.0) << "robot " << i << " at t = " << r.states[j].time << ": " << seen;
      EXPECT_GT(distance(seen, other), 100.0) << "robot " << i << " at t = " << r.states[j].time;
    }
  }
}

TEST_F(EffectsRenderTest, AFailedRobotChangesColourFromItsFaultTime) {
  const Trajectory trajectory = test::effects_team_trajectory();
  // A frame before the fault and one just after it (a hundredth of a second,
  // so no rounding of the frame times puts it before): the team has hardly
  // moved between them, so the shading is the same.
  const Rendered r =
      render(*context_, trajectory, FrameSchedule{2, test::kFaultTime - 1.0 / 3.0, test::kFaultTime + 0.01}, false);
  const auto centre_pixel = [&](std::size_t j, std::size_t robot) {
    return pixel_at(r.frames[j], r.cameras[j], r.states[j].robot_positions[robot]);
  };
  const auto brightness = [](const cv::Vec3b& p) { return double(p[0]) + p[1] + p[2]; };
  // Off: the lit grey cube turns dark grey (#46464b against #99999e, 46 %
  // as bright: below 65 % leaves room for the highlight, which adds light).
  const cv::Vec3b off_before = centre_pixel(0, 3), off_after = centre_pixel(1, 3);
  EXPECT_LT(brightness(off_after), 0.65 * brightness(off_before)) << off_before << " then " << off_after;
  // Stuck: grey (red and green within a few levels) turns raspberry (#b0307a: red far above green).
  const cv::Vec3b stuck_before = centre_pixel(0, 0), stuck_after = centre_pixel(1, 0);
  EXPECT_LT(std::abs(int(stuck_before[2]) - int(stuck_before[1])), 15) << stuck_before;
  EXPECT_GT(int(stuck_after[2]) - int(stuck_after[1]), 60) << stuck_after;
  // An active robot keeps its colour (a few levels for the small move).
  EXPECT_LT(distance(centre_pixel(0, 1), centre_pixel(1, 1)), 12.0);
}

TEST_F(EffectsRenderTest, ATurnedRobotIsDrawnTurned) {
  const Trajectory straight = test::box_team_trajectory(2, 1.0);
  Trajectory turned = straight;
  turned.geometry.robot_orientations.assign(4, Eigen::Quaterniond::Identity());
  turned.geometry.robot_orientations[0] = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 4, Vec3::UnitZ()));
  const FrameSchedule one{1, 0.0, 0.0};
  const Rendered a = render(*context_, straight, one, false);
  const Rendered b = render(*context_, turned, one, false);
  cv::Mat difference, summed;
  cv::absdiff(a.frames[0], b.frames[0], difference);
  cv::transform(difference, summed, cv::Matx13f(1, 1, 1));
  const cv::Mat changed = summed > 30;
  // Robot 0's cube turns 45° about its centre: its corners sweep a few
  // hundred pixels at this size, all within its circumscribed sphere (half
  // diagonal 0.28 m; 0.4 m in the test's reach); nothing else changes.
  const Camera& camera = a.cameras[0];
  const Vec3 centre = a.states[0].robot_positions[0];
  const Vec3 right = (camera.look_at - camera.eye).cross(Vec3::UnitZ()).normalized();
  const Eigen::Vector3d c = camera.project(centre, kWidth, kHeight);
  const double reach = (camera.project(centre + 0.4 * right, kWidth, kHeight) - c).head<2>().norm();
  int near = 0, far = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if (changed.at<uchar>(y, x) != 0) ++(std::hypot(x + 0.5 - c.x(), y + 0.5 - c.y()) < reach ? near : far);
  EXPECT_GT(near, 300);
  EXPECT_EQ(far, 0);
}

TEST(EffectsOverlay, ArrowsOnRunsWithEffectsAndOnIdealRunsOnlyWhenAsked) {
  EXPECT_FALSE(draws_thrust_arrows(test::box_team_trajectory(), false));
  EXPECT_TRUE(draws_thrust_arrows(test::box_team_trajectory(), true));
  EXPECT_TRUE(draws_thrust_arrows(test::effects_team_trajectory(), false));
  EXPECT_EQ(thrust_scale_label(), "thrust arrows: 1 N = 1 m") << "the look's scale changed: update docs/rendering.md";
}

TEST(EffectsOverlay, ArrowsRunFromTheCentreAlongTheAppliedForceAtTheLookScale) {
  const Trajectory trajectory = test::effects_team_trajectory();
  const SceneState state = sample_scene(trajectory, 0.0);
  const auto arrows = thrust_arrows(state);
  ASSERT_EQ(arrows.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_EQ(arrows[i].from, state.robot_positions[i]);
    EXPECT_NEAR((arrows[i].to - arrows[i].from - look().thrust_scale * test::effects_team_forces()[i]).norm(), 0.0,
                1e-12);
  }
  EXPECT_TRUE(arrows[0].clipped);
  EXPECT_FALSE(arrows[1].clipped);
  EXPECT_FALSE(thrust_arrows(sample_scene(trajectory, 20.0))[0].clipped);
}

TEST(EffectsOverlay, FactsListTheEffectsThePredictionAndFaultsAsTheyHappen) {
  const Trajectory trajectory = test::effects_team_trajectory();
  const EffectsOverlay overlay(trajectory, false);
  const auto before = overlay.facts(sample_scene(trajectory, test::kFaultTime - 0.1));
  ASSERT_GE(before.size(), 2u);
  EXPECT_EQ(before[0], "effects: thrust limit, faults");
  EXPECT_EQ(before[1].rfind("prediction: none: robot 0 is stuck", 0), 0u) << before[1];
  for (const auto& line : before) EXPECT_EQ(line.find("since"), std::string::npos) << line;
  const auto after = overlay.facts(sample_scene(trajectory, test::kFaultTime));
  ASSERT_EQ(after.size(), before.size() + 2);
  EXPECT_EQ(after[after.size() - 2], "robot 0 stuck since 2 s");
  EXPECT_EQ(after.back(), "robot 3 off since 2 s");
  EXPECT_TRUE(EffectsOverlay(test::box_team_trajectory(), false).facts(SceneState{}).empty());
}

// The overlay draws through FreeType (app/render/text.h), so the
// prediction's "·" and Greek letters are kept as the summary writes them.
TEST(EffectsOverlay, ThePredictionKeepsEveryCharacter) {
  Trajectory trajectory = test::effects_team_trajectory();
  trajectory.summary.effects->prediction = "e_o* = -(1/N)\u00b7R*\u00b7\u03c1_o";
  const auto facts = EffectsOverlay(trajectory, false).facts(SceneState{});
  ASSERT_GE(facts.size(), 2u);
  EXPECT_EQ(facts[1], "prediction: e_o* = -(1/N)\u00b7R*\u00b7\u03c1_o");
}

TEST(EffectsOverlay, TextIsWrapped) {
  EXPECT_EQ(wrap_words("aa bb cc dddddd e", 5), (std::vector<std::string>{"aa bb", "cc", "dddddd", "e"}));
}

}  // namespace
}  // namespace cot::render
