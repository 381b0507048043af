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

TEST(Camera, OverviewKeepsEveryCornerOfTheBoundsInTheFrame) {
  const Trajectory trajectory = test::box_team_trajectory();
  const Eigen::AlignedBox3d bounds = scene_bounds(trajectory);
  const double margin = 0.06;
  const Camera camera = overview_camera(bounds, double(kWidth) / kHeight, margin);
  double widest = 0.0, tallest = 0.0;
  for (int i = 0; i < 8; ++i) {
    const Vec3 corner = bounds.corner(static_cast<Eigen::AlignedBox3d::CornerType>(i));
    const Eigen::Vector3d p = camera.project(corner, kWidth, kHeight);
    EXPECT_GT(p.z(), camera.near_plane);
    EXPECT_LT(p.z(), camera.far_plane);
    // Within the margin, to rounding.
    EXPECT_GE(p.x(), margin * kWidth - 1e-6) << "corner " << i;
    EXPECT_LE(p.x(), (1 - margin) * kWidth + 1e-6) << "corner " << i;
    EXPECT_GE(p.y(), margin * kHeight - 1e-6) << "corner " << i;
    EXPECT_LE(p.y(), (1 - margin) * kHeight + 1e-6) << "corner " << i;
    widest = std::max(widest, std::abs(p.x() - kWidth / 2.0) / (0.5 - margin) / kWidth);
    tallest = std::max(tallest, std::abs(p.y() - kHeight / 2.0) / (0.5 - margin) / kHeight);
  }
  // Framed tightly: some corner touches the margin in one direction.
  EXPECT_NEAR(std::max(widest, tallest), 1.0, 1e-6);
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
