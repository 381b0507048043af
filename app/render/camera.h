#pragma once
// A perspective camera in the Z-up world, and the two ways of placing it:
// an overview framed from the whole run's bounds, and one that follows the
// payload. Pure math; the renderer and the projection tests share it.

#include <Eigen/Geometry>
#include <vector>

#include "app/render/scene_state.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

struct Camera {
  Vec3 eye = Vec3(4.0, -5.0, 3.0);
  Vec3 look_at = Vec3::Zero();
  double vertical_fov = 0.6;   // rad
  double aspect = 16.0 / 9.0;  // width / height
  double near_plane = 0.05;
  double far_plane = 100.0;

  Eigen::Matrix4d view() const;        // world → camera (OpenGL convention: looking down −z)
  Eigen::Matrix4d projection() const;  // camera → clip
  // Pixel of a world point in an image `width`×`height` with its origin at the
  // top-left corner and pixel centres at half-integers; z is the distance
  // along the view direction (negative behind the camera).
  Eigen::Vector3d project(const Vec3& p_W, int width, int height) const;
};

enum class CameraMode {
  kOverview,  // fixed, framed so that the whole path, the payload and the target stay in view
  kFollow,    // moves with the payload's centre of mass, framed on the team
};

// Where a camera looks from (--view): the eye at `azimuth` degrees about +z
// from +x and `elevation` degrees above the horizontal (strictly between
// -90 and 90), `distance` metres from the point it looks at.
struct CameraView {
  double azimuth = 0.0;
  double elevation = 0.0;
  double distance = 1.0;
};

// The direction from the eye towards the scene for a view's angles.
Vec3 view_direction(const CameraView& view);

// The direction the camera looks from, shared by both modes: a
// three-quarter view from above, like the paper's figures (azimuth
// -54.4°, elevation 25.8°).
Vec3 view_direction();

// Fixed camera that keeps a sphere of `radius` about each of `points` (the
// path of O) and each of `marks` (the target, the axis triad) inside the
// frame, with `margin` (a fraction of the frame) to spare on each side.
// Framing the points rather than their bounding box keeps a diagonal path
// from shrinking into the middle of an empty box.
Camera overview_camera(const std::vector<Vec3>& points, double radius, const std::vector<Vec3>& marks, double aspect,
                       double margin = 0.06);

// Camera at `view` from `look_at`; `scene_size` (the extent of what is drawn)
// sets the far plane.
Camera view_camera(const CameraView& view, const Vec3& look_at, double scene_size, double aspect);

// Camera centred on O at this instant, at a distance that frames a sphere of
// `team_radius` about it.
Camera follow_camera(const SceneState& state, double team_radius, double aspect);

}  // namespace cot::render
