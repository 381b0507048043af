#pragma once
// What the video shows of robot effects (docs/rendering.md#robot-effects),
// drawn with OpenCV on the read-back image as part of the overlay: thrust
// arrows, the marks of failed robots, the effects' lines in the facts panel
// and the fault times on the error inset. Arrows and marks are drawn over
// the scene, like the target marker, so that an arrow shorter than its
// robot's cube, or a robot behind the payload, still shows.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "app/render/camera.h"
#include "app/render/chart.h"
#include "app/render/look.h"
#include "app/render/scene_state.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

// A look colour as OpenCV's BGR.
cv::Scalar bgr_of(const Colour& colour);

// An arrow between two world points as `camera` sees them: a shaft
// `thickness` pixels wide and a filled head `head` pixels long (at most 45 %
// of the arrow). Nothing where either end is behind the camera.
void draw_world_arrow(cv::Mat& bgr, const Camera& camera, const Vec3& from, const Vec3& to, const cv::Scalar& colour,
                      int thickness, double head);

// Whether a video of `trajectory` draws thrust arrows: always when robot
// effects are in force, and for an ideal run when `asked` (--thrust-arrows).
bool draws_thrust_arrows(const Trajectory& trajectory, bool asked);

// One robot's thrust arrow in the world: from its centre along the force it
// applied, look().thrust_scale metres per newton.
struct ThrustArrow {
  Vec3 from = Vec3::Zero();
  Vec3 to = Vec3::Zero();
  bool clipped = false;
};

std::vector<ThrustArrow> thrust_arrows(const SceneState& state);

// "thrust arrows: 1 N = 1 m".
std::string thrust_scale_label();

// Words of `text` on lines of at most `width` characters (a longer word
// gets a line of its own).
std::vector<std::string> wrap_words(const std::string& text, std::size_t width);

// Each fault that acted, as a chart mark at its time in its failed colour,
// labelled "robot 3 off at 2.0 s"; none for a run without effects.
std::vector<ChartMark> fault_marks(const Trajectory& trajectory);

class EffectsOverlay {
 public:
  EffectsOverlay(const Trajectory& trajectory, bool thrust_arrows);

  bool arrows() const { return arrows_; }

  // Failed robots' marks (a cross for off, a ring for stuck, with the
  // word) and the thrust arrows. `scale`: pixels per pixel at 720 rows.
  void draw_marks(cv::Mat& bgr, const SceneState& state, const Camera& camera, double scale) const;

  // The facts panel's lines about effects at this instant: the effects in
  // force, the prediction that applies (wrapped), and the faults that have
  // happened by now. Empty for an ideal run.
  std::vector<std::string> facts(const SceneState& state) const;

  // Each fault's time as a vertical dashed line on the inset.
  void draw_fault_times(cv::Mat& inset, const ChartAxes& axes) const;

 private:
  const Trajectory& trajectory_;
  bool arrows_;
  std::vector<std::string> fixed_facts_;  // effects and prediction: the same in every frame
};

}  // namespace cot::render
