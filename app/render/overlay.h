#pragma once
// What the video shows on top of the rendered scene, drawn with OpenCV on
// the read-back image: the title, the simulated time, |e_o| and the
// predicted |e_o*|, a small inset plot of |e_o|(t) with the predicted level
// (or of the internal force ‖F_int‖(t), or of the clearance with the safety
// stage's as a line), the target marker, the axis names and the grid
// spacing; with robot effects, what effects_overlay.h draws; with obstacles
// or a moving target, what obstacles_overlay.h draws; asked for, the
// grip-force arrows of loads_overlay.h.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "app/render/camera.h"
#include "app/render/chart.h"
#include "app/render/effects_overlay.h"
#include "app/render/error_history.h"
#include "app/render/render_options.h"
#include "app/render/scene_renderer.h"
#include "app/render/scene_state.h"

namespace cot::render {

struct OverlayOptions {
  // Thrust arrows on an ideal run too (a run with effects always has them).
  bool thrust_arrows = false;
  // Grip-force arrows; the trajectory must have gripper loads (has_loads()).
  bool grip_arrows = false;
  // The inset's curve; kInternalForce needs gripper loads, kClearance obstacles.
  InsetPlot inset = InsetPlot::kError;
  // The title and facts panel, the inset and the keys (grid spacing, arrow
  // scales); off for a figure of the scene alone (--no-overlay). The target
  // marker, axis names, arrows and failed robots' marks are the scene's.
  bool annotations = true;
};

// The curve the inset draws against time (made once: each frame draws a
// prefix of it), and its y axis.
struct InsetCurve {
  ChartSeries series;
  double low = 0.0, high = 1.0;
  bool log = false;
  std::string label;
};

class Overlay {
 public:
  // Prepares the inset's axes once for frames of `size`.
  Overlay(const Trajectory& trajectory, const SceneLayout& layout, cv::Size size, const OverlayOptions& options);

  void draw(cv::Mat& bgr, const SceneState& state, const Camera& camera) const;

 private:
  void draw_facts_panel(cv::Mat& bgr, const SceneState& state) const;
  void draw_inset(cv::Mat& bgr, const SceneState& state) const;
  void draw_keys(cv::Mat& bgr) const;
  double panel_font() const;  // the facts panel's font scale (the title's is 1.1 times it)
  int left_margin() const;

  const Trajectory& trajectory_;
  SceneLayout layout_;
  cv::Size size_;
  double scale_;
  OverlayOptions options_;
  ErrorHistory history_;
  InsetCurve curve_;
  cv::Rect inset_;
  ChartAxes inset_axes_;
  cv::Mat inset_background_;  // panel, axes, predicted level and fault times, drawn once
  EffectsOverlay effects_;
  double grip_newtons_per_metre_ = 1.0;
  std::string title_;  // the title line, fitted to the frame's width
};

}  // namespace cot::render
