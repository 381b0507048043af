#pragma once
// What the video shows of gripper loads (docs/rendering.md#gripper-loads):
// grip-force arrows at the grip points, drawn with OpenCV on the read-back
// image over the scene like the thrust arrows, at a scale of the run's own
// that the viewer works out alike (web/src/loads.js).

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "app/render/camera.h"
#include "app/render/scene_state.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

// Whether the trajectory holds gripper loads (summary.loads and the frames'
// grip forces); files written before loads existed do not.
bool has_loads(const Trajectory& trajectory);

// The largest |F_i| of any robot at any frame (N), as summary.loads gives
// it (the viewer reads it before the frames arrive); 0 without loads.
double peak_grip_force(const Trajectory& trajectory);

// The grip arrows' scale, newtons per metre of arrow: the smallest 1, 2 or
// 5 × 10^k at least peak_grip_force / (look().grip_peak_length ×
// team_radius), so that the run's largest force is drawn at most that long;
// 1 when no force acts.
double grip_newtons_per_metre(const Trajectory& trajectory);

// One robot's grip force in the world: from its grip point g_i (posed with
// the payload) along F_i, 1/newtons_per_metre metres per newton.
struct GripArrow {
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
};

std::vector<GripArrow> grip_arrows(const Trajectory& trajectory, const SceneState& state, double newtons_per_metre);

// "grip forces: 1 m = 5 N".
std::string grip_scale_label(double newtons_per_metre);

// Draws the grip arrows of `state`. `scale`: pixels per pixel at 720 rows.
void draw_grip_arrows(cv::Mat& bgr, const Trajectory& trajectory, const SceneState& state, const Camera& camera,
                      double newtons_per_metre, double scale);

}  // namespace cot::render
