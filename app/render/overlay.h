#pragma once
// What the video shows on top of the rendered scene, drawn with OpenCV on
// the read-back image: the title, the simulated time, |e_o| and the
// predicted |e_o*|, a small inset plot of |e_o|(t) with the predicted level,
// the target marker, the axis names and the grid spacing.

#include <opencv2/core.hpp>

#include "app/render/camera.h"
#include "app/render/chart.h"
#include "app/render/error_history.h"
#include "app/render/scene_renderer.h"
#include "app/render/scene_state.h"

namespace cot::render {

class Overlay {
 public:
  // Prepares the inset's axes once for frames of `size`.
  Overlay(const Trajectory& trajectory, const SceneLayout& layout, cv::Size size);

  void draw(cv::Mat& bgr, const SceneState& state, const Camera& camera) const;

 private:
  const Trajectory& trajectory_;
  SceneLayout layout_;
  cv::Size size_;
  double scale_;
  ErrorHistory history_;
  cv::Rect inset_;
  ChartAxes inset_axes_;
  cv::Mat inset_background_;  // panel, axes and predicted level, drawn once
};

}  // namespace cot::render
