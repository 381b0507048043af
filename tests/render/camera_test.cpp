#include "app/render/camera.h"

#include <gtest/gtest.h>

#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

constexpr int kWidth = 1280, kHeight = 720;

TEST(Camera, LookAtPointProjectsToTheImageCentre) {
  Camera camera;
  camera.eye = Vec3(3.0, -4.0, 2.0);
  camera.look_at = Vec3(0.5, 0.2, -0.1);
  const Eigen::Vector3d p = camera.project(camera.look_at, kWidth, kHeight);
  EXPECT_NEAR(p.x(), kWidth / 2.0, 1e-9);
  EXPECT_NEAR(p.y(), kHeight / 2.0, 1e-9);
  EXPECT_NEAR(p.z(), (camera.look_at - camera.eye).norm(), 1e-9);
}

TEST(Camera, WorldUpIsImageUp) {
  Camera camera;
  const Eigen::Vector3d low = camera.project(Vec3(0, 0, 0), kWidth, kHeight);
  const Eigen::Vector3d high = camera.project(Vec3(0, 0, 1), kWidth, kHeight);
  EXPECT_LT(high.y(), low.y());  // rows count down from the top
}

TEST(Camera, OverviewKeepsThePathAndTheTeamInTheFrame) {
  const Trajectory trajectory = test::box_team_trajectory();
  const double radius = team_radius(trajectory);
  const double margin = 0.06;
  const Camera camera =
      overview_camera(trajectory.payload_position, radius, {trajectory.target}, double(kWidth) / kHeight, margin);
  const Vec3 forward = (camera.look_at - camera.eye).normalized();
  const Vec3 right = forward.cross(Vec3::UnitZ()).normalized();
  const Vec3 up = right.cross(forward);
  double widest = 0.0, tallest = 0.0;
  for (const Vec3& p : trajectory.payload_position) {
    // The team's sphere about O, sampled where it reaches furthest across
    // the image: the edge points seen from the eye.
    for (const Vec3& side : {right, Vec3(-right), up, Vec3(-up)}) {
      const Eigen::Vector3d q = camera.project(p + radius * side, kWidth, kHeight);
      ASSERT_GT(q.z(), camera.near_plane);
      ASSERT_LT(q.z(), camera.far_plane);
      EXPECT_GE(q.x(), margin * kWidth - 1e-6);
      EXPECT_LE(q.x(), (1 - margin) * kWidth + 1e-6);
      EXPECT_GE(q.y(), margin * kHeight - 1e-6);
      EXPECT_LE(q.y(), (1 - margin) * kHeight + 1e-6);
      widest = std::max(widest, std::abs(q.x() - kWidth / 2.0) / ((0.5 - margin) * kWidth));
      tallest = std::max(tallest, std::abs(q.y() - kHeight / 2.0) / ((0.5 - margin) * kHeight));
    }
  }
  // Framed tightly: the team reaches at least 85 % of the way to the margin
  // in one direction (the cone test is conservative by a few per cent).
  EXPECT_GT(std::max(widest, tallest), 0.85);
}

TEST(Camera, AViewLooksAtThePointFromItsAnglesAndDistance) {
  const Vec3 payload(0.5, -1.0, 2.0);
  const Camera camera = view_camera({30.0, 20.0, 8.0}, payload, 3.0, double(kWidth) / kHeight);
  // The eye 8 m from the payload, 20° above it, 30° about z from +x.
  const double az = 30.0 * M_PI / 180.0, el = 20.0 * M_PI / 180.0;
  EXPECT_TRUE(test::near(camera.eye - payload,
                         8.0 * Vec3(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)), 1e-12));
  const Eigen::Vector3d centre = camera.project(payload, kWidth, kHeight);
  EXPECT_NEAR(centre.x(), kWidth / 2.0, 1e-9);
  EXPECT_NEAR(centre.y(), kHeight / 2.0, 1e-9);
  // The scene (3 m about the payload) lies between the planes.
  EXPECT_LT(camera.near_plane, 8.0 - 3.0);
  EXPECT_GT(camera.far_plane, 8.0 + 3.0);
  // The default direction is the view of -54.4°, 25.8°.
  EXPECT_TRUE(test::near(view_direction({-0.95 * 180.0 / M_PI, 0.45 * 180.0 / M_PI, 1.0}), view_direction(), 1e-12));
}

TEST(Camera, FollowCentresThePayload) {
  const Trajectory trajectory = test::box_team_trajectory();
  const SceneState state = sample_scene(trajectory, 7.0);
  const Camera camera = follow_camera(state, team_radius(trajectory), double(kWidth) / kHeight);
  const Eigen::Vector3d p = camera.project(state.p_WO, kWidth, kHeight);
  EXPECT_NEAR(p.x(), kWidth / 2.0, 1e-6);
  EXPECT_NEAR(p.y(), kHeight / 2.0, 1e-6);
}

TEST(SceneState, InterpolatesBetweenFramesAndClampsAtTheEnds) {
  const Trajectory trajectory = test::box_team_trajectory(3, 2.0);  // frames at 0, 1, 2 s
  const SceneState mid = sample_scene(trajectory, 0.5);
  EXPECT_TRUE(test::near(mid.p_WO, 0.5 * (trajectory.payload_position[0] + trajectory.payload_position[1]), 1e-12));
  EXPECT_EQ(mid.path_frames, 1u);
  const SceneState after = sample_scene(trajectory, 9.0);
  EXPECT_EQ(after.time, 2.0);
  EXPECT_EQ(after.path_frames, 3u);
  EXPECT_TRUE(test::near(after.p_WO, trajectory.payload_position[2], 0.0));
  EXPECT_NEAR(after.error_norm, (trajectory.payload_position[2] - trajectory.target).norm(), 1e-15);
}

}  // namespace
}  // namespace cot::render
