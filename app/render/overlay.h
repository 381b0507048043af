#pragma once
// What the video shows on top of the rendered scene, drawn with OpenCV on
// the read-back image: the title, the simulated time, |e_o| and the
// predicted |e_o*|, a small inset plot of |e_o|(t) with the predicted level,
// the target marker, the axis names and the grid spacing; with robot
// effects, what effects_overlay.h draws.

#include <opencv2/core.hpp>

#include "app/render/camera.h"
#include "app/render/chart.h"
#include "app/render/effects_overlay.h"
#include "app/render/error_history.h"
#include "app/render/scene_renderer.h"
#include "app/render/scene_state.h"

namespace cot::render {

class Overlay {
 public:
  // Prepares the inset's axes once for frames of `size`. `thrust_arrows`
  // asks for arrows on an ideal run too (a run with effects always has them).
  Overlay(const Trajectory& trajectory, const SceneLayout& layout, cv::Size size, bool thrust_arrows);

  void draw(cv::Mat& bgr, const SceneState& state, const Camera& camera) const;

 private:
  const Trajectory& trajectory_;
  SceneLayout layout_;
  cv::Size size_;
  double scale_;
  ErrorHistory history_;
  cv::Rect inset_;
  ChartAxes inset_axes_;
  cv::Mat inset_background_;  // panel, axes, predicted level and fault times, drawn once
  EffectsOverlay effects_;
};

}  // namespace cot::render
