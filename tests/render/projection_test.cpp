// A robot at a known world point must land on the pixel the camera math
// says: the renderer and Camera::project agree, rows come out top-down.

#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <vector>

#include "app/render/camera.h"
#include "app/render/gl.h"
#include "app/render/scene_renderer.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

constexpr int kWidth = 320, kHeight = 180;

cv::Mat read_pixels() {
  std::vector<unsigned char> rgba(static_cast<std::size_t>(kWidth) * kHeight * 4);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glReadPixels(0, 0, kWidth, kHeight, GL_RGBA, GL_UNSIGNED_BYTE, rgba.data());
  return cv::Mat(kHeight, kWidth, CV_8UC4, rgba.data()).clone();
}

using ProjectionTest = test::EglTest;

TEST_F(ProjectionTest, RobotLandsOnItsProjectedPixel) {
  Trajectory trajectory = test::box_team_trajectory(2, 1.0);
  trajectory.geometry.robot_grips.assign(4, std::nullopt);  // cubes only, no arms
  SceneRenderer renderer(trajectory, kWidth, kHeight, 1);
  Camera camera;
  camera.aspect = double(kWidth) / kHeight;
  camera.eye = Vec3(6.0, -8.0, 5.0);
  camera.look_at = Vec3(0.0, 0.0, 0.0);
  camera.near_plane = 1.0;
  camera.far_plane = 50.0;

  // The same instant twice: once with one robot at a known point (away from
  // the payload, which is moved out of view), once with no robot. The pixels
  // that differ are the robot's.
  SceneState with_robot = sample_scene(trajectory, 0.0);
  with_robot.X_WP.translation() = Vec3(0.0, 0.0, 40.0);
  with_robot.path_frames = 0;
  const Vec3 robot(0.9, -0.4, 1.1);
  with_robot.robot_positions = {robot};
  SceneState without = with_robot;
  without.robot_positions.clear();

  renderer.draw(with_robot, camera);
  const cv::Mat a = read_pixels();
  renderer.draw(without, camera);
  const cv::Mat b = read_pixels();

  double sum_x = 0, sum_y = 0, count = 0;
  for (int y = 0; y < kHeight; ++y)
    for (int x = 0; x < kWidth; ++x)
      if (a.at<cv::Vec4b>(y, x) != b.at<cv::Vec4b>(y, x)) {
        sum_x += x + 0.5;
        sum_y += y + 0.5;
        ++count;
      }
  ASSERT_GT(count, 20) << "the robot covers too few pixels to locate";
  const Eigen::Vector3d expected = camera.project(robot, kWidth, kHeight);
  // The centroid of a small cube's silhouette sits within a pixel of its
  // projected centre: perspective shifts it by well under that at this
  // size and distance, and pixel coverage is exact without multisampling.
  EXPECT_NEAR(sum_x / count, expected.x(), 1.0);
  EXPECT_NEAR(sum_y / count, expected.y(), 1.0);
}

}  // namespace
}  // namespace cot::render
