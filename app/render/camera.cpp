#include "app/render/camera.h"

#include <algorithm>
#include <cmath>

namespace cot::render {
namespace {

struct Basis {
  Vec3 right, up, forward;
};

Basis camera_basis(const Vec3& forward_direction) {
  Basis b;
  b.forward = forward_direction.normalized();
  b.right = b.forward.cross(Vec3::UnitZ()).normalized();
  b.up = b.right.cross(b.forward);
  return b;
}

// From the eye towards the scene, for the eye's azimuth and elevation (rad).
Vec3 towards_scene(double azimuth, double elevation) {
  const Vec3 to_eye(std::cos(elevation) * std::cos(azimuth), std::cos(elevation) * std::sin(azimuth),
                    std::sin(elevation));
  return -to_eye;
}

}  // namespace

Vec3 view_direction(const CameraView& view) {
  return towards_scene(view.azimuth * M_PI / 180.0, view.elevation * M_PI / 180.0);
}

Vec3 view_direction() {
  // The eye sits at +x, −y and above, so +x points out of the screen to the
  // right and +y into it to the right.
  return towards_scene(-0.95, 0.45);
}

Camera view_camera(const CameraView& view, const Vec3& look_at, double scene_size, double aspect) {
  Camera camera;
  camera.aspect = aspect;
  camera.look_at = look_at;
  camera.eye = look_at - view.distance * view_direction(view);
  camera.near_plane = std::max(1e-3, 0.02 * view.distance);
  camera.far_plane = view.distance + 4.0 * std::max(scene_size, 1e-3);
  return camera;
}

Eigen::Matrix4d Camera::view() const {
  const Basis b = camera_basis(look_at - eye);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = b.right.transpose();
  m.block<1, 3>(1, 0) = b.up.transpose();
  m.block<1, 3>(2, 0) = -b.forward.transpose();
  m(0, 3) = -b.right.dot(eye);
  m(1, 3) = -b.up.dot(eye);
  m(2, 3) = b.forward.dot(eye);
  return m;
}

Eigen::Matrix4d Camera::projection() const {
  const double f = 1.0 / std::tan(0.5 * vertical_fov);
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  m(0, 0) = f / aspect;
  m(1, 1) = f;
  m(2, 2) = (far_plane + near_plane) / (near_plane - far_plane);
  m(2, 3) = 2.0 * far_plane * near_plane / (near_plane - far_plane);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Vector3d Camera::project(const Vec3& p_W, int width, int height) const {
  const Eigen::Vector4d clip = projection() * view() * p_W.homogeneous();
  const double x_ndc = clip.x() / clip.w();
  const double y_ndc = clip.y() / clip.w();
  return {0.5 * (x_ndc + 1.0) * width, 0.5 * (1.0 - y_ndc) * height, clip.w()};
}

Camera overview_camera(const std::vector<Vec3>& points, double radius, const std::vector<Vec3>& marks, double aspect,
                       double margin) {
  Camera camera;
  camera.aspect = aspect;
  const Basis b = camera_basis(view_direction());
  Eigen::AlignedBox3d box;
  for (const Vec3& p : points) box.extend(p);
  for (const Vec3& p : marks) box.extend(p);
  const Vec3 centre = box.center();
  const double tan_v = std::tan(0.5 * camera.vertical_fov) * (1.0 - 2.0 * margin);
  const double tan_h = std::tan(0.5 * camera.vertical_fov) * aspect * (1.0 - 2.0 * margin);
  // Smallest distance from the centre at which every sphere lies inside the
  // frustum: a centre at (x, y, z) in the camera basis needs
  // |x| + r/cos(α_h) ≤ tan(α_h)·(d + z), likewise for y, which is a cone
  // test made conservative by the 1/cos.
  const double grow_h = radius * std::sqrt(1.0 + tan_h * tan_h);
  const double grow_v = radius * std::sqrt(1.0 + tan_v * tan_v);
  double distance = 0.0;
  const auto fit = [&](const Vec3& p, double h, double v) {
    const Vec3 q = p - centre;
    const double x = q.dot(b.right), y = q.dot(b.up), z = q.dot(b.forward);
    distance = std::max({distance, (std::abs(x) + h) / tan_h - z, (std::abs(y) + v) / tan_v - z});
  };
  for (const Vec3& p : points) fit(p, grow_h, grow_v);
  for (const Vec3& p : marks) fit(p, 0.0, 0.0);
  const double size = std::max(box.diagonal().norm() + 2.0 * radius, 1e-3);
  distance = std::max(distance, 0.5 * size);  // a point-like scene still gets a sensible distance
  camera.look_at = centre;
  camera.eye = centre - distance * b.forward;
  camera.near_plane = std::max(0.05 * distance, distance - 1.5 * size);
  camera.far_plane = distance + 4.0 * size;  // room for the grid around the scene
  return camera;
}

Camera follow_camera(const SceneState& state, double team_radius, double aspect) {
  Camera camera;
  camera.aspect = aspect;
  const double half_angle = 0.5 * camera.vertical_fov * std::min(1.0, aspect);
  const double radius = std::max(team_radius, 1e-3);
  const double distance = 1.25 * radius / std::sin(half_angle);
  camera.look_at = state.p_WO;
  camera.eye = state.p_WO - distance * view_direction();
  camera.near_plane = std::max(1e-3, 0.05 * distance);
  camera.far_plane = 50.0 * distance;
  return camera;
}

}  // namespace cot::render
