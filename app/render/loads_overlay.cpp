#include "app/render/loads_overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/render/effects_overlay.h"
#include "app/render/look.h"

namespace cot::render {

bool has_loads(const Trajectory& trajectory) {
  return trajectory.summary.loads.has_value() && trajectory.grip_forces.size() == trajectory.frame_count() &&
         trajectory.internal_force.size() == trajectory.frame_count();
}

double peak_grip_force(const Trajectory& trajectory) {
  double peak = 0.0;
  if (trajectory.summary.loads)
    for (const auto& robot : trajectory.summary.loads->robots) peak = std::max(peak, robot.peak_grip_force);
  return peak;
}

double grip_newtons_per_metre(const Trajectory& trajectory) {
  const double peak = peak_grip_force(trajectory);
  if (!(peak > 0.0)) return 1.0;
  const double least = peak / (look().grip_peak_length * team_radius(trajectory));
  const double decade = std::pow(10.0, std::floor(std::log10(least)));
  for (const double m : {1.0, 2.0, 5.0})
    if (m * decade >= least * (1.0 - 1e-12)) return m * decade;
  return 10.0 * decade;
}

std::vector<GripArrow> grip_arrows(const Trajectory& trajectory, const SceneState& state, double newtons_per_metre) {
  std::vector<GripArrow> arrows;
  if (!trajectory.summary.loads) return arrows;
  const auto& points = trajectory.summary.loads->grip_points;
  const std::size_t count = std::min(points.size(), state.grip_forces.size());
  for (std::size_t i = 0; i < count; ++i) {
    const Vec3 grip = state.X_WP * points[i];
    arrows.push_back({grip, grip + state.grip_forces[i] / newtons_per_metre});
  }
  return arrows;
}

std::string grip_scale_label(double newtons_per_metre) {
  char text[64];
  std::snprintf(text, sizeof text, "grip forces: 1 m = %g N", newtons_per_metre);
  return text;
}

void draw_grip_arrows(cv::Mat& bgr, const Trajectory& trajectory, const SceneState& state, const Camera& camera,
                      double newtons_per_metre, double scale) {
  const Look& l = look();
  const int thickness = std::max(1, static_cast<int>(std::lround(l.grip_width * scale)));
  for (const auto& arrow : grip_arrows(trajectory, state, newtons_per_metre))
    draw_world_arrow(bgr, camera, arrow.from, arrow.to, bgr_of(l.grip), thickness, l.grip_head * scale);
}

}  // namespace cot::render
