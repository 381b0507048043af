#include "app/render/overlay.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "app/render/loads_overlay.h"
#include "app/render/look.h"
#include "app/render/obstacles_overlay.h"

namespace cot::render {
namespace {

const cv::Scalar kInk(40, 40, 40);

std::string format(const char* pattern, double value) {
  char text[64];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

// Metres with a precision that suits the magnitude.
std::string metres(double value) {
  if (value == 0.0) return "0 m";
  if (std::abs(value) < 1e-3) return format("%.2e m", value);
  return format("%.4f m", value);
}

cv::Rect inset_rect(cv::Size size) {
  const int width = static_cast<int>(0.30 * size.width), height = static_cast<int>(0.27 * size.height);
  const int margin = static_cast<int>(0.015 * size.height);
  return {size.width - width - margin, size.height - height - margin, width, height};
}

// |e_o| on a log axis, the range chosen with the predicted level.
InsetCurve error_curve(const ErrorHistory& history) {
  InsetCurve curve;
  curve.series.x = history.time;
  curve.series.y = history.error_norm;
  curve.series.color = bgr_of(look().path);
  curve.low = history.axis_low;
  curve.high = history.axis_high;
  curve.log = true;
  curve.label = "|e_o| (m)";
  return curve;
}

// ‖F_int‖ on a linear axis from 0 to a little above its peak.
InsetCurve internal_force_curve(const Trajectory& trajectory) {
  InsetCurve curve;
  curve.series.x = trajectory.t;
  curve.series.y = trajectory.internal_force;
  curve.series.color = bgr_of(look().grip);
  const double peak = *std::max_element(curve.series.y.begin(), curve.series.y.end());
  curve.high = peak > 0.0 ? 1.08 * peak : 1.0;
  curve.label = "|F_int| (N)";
  return curve;
}

// The clearance on a linear axis from 0 to a little above its largest, or
// the safety stage's clearance where that is larger.
InsetCurve clearance_curve(const Trajectory& trajectory) {
  InsetCurve curve;
  curve.series.x = trajectory.t;
  curve.series.y = trajectory.clearance;
  curve.series.color = bgr_of(look().clearance);
  const double peak = std::max(*std::max_element(curve.series.y.begin(), curve.series.y.end()),
                               trajectory.safety_clearance.value_or(0.0));
  curve.high = peak > 0.0 ? 1.08 * peak : 1.0;
  curve.label = "clearance (m)";
  return curve;
}

InsetCurve inset_curve(const Trajectory& trajectory, InsetPlot plot, const ErrorHistory& history) {
  switch (plot) {
    case InsetPlot::kInternalForce:
      return internal_force_curve(trajectory);
    case InsetPlot::kClearance:
      return clearance_curve(trajectory);
    case InsetPlot::kError:
      break;
  }
  return error_curve(history);
}

// A level across the whole inset, dashed, with its label at the left.
void draw_level(cv::Mat& inset, const ChartAxes& axes, const Trajectory& trajectory, double level,
                const cv::Scalar& colour, const std::string& label, double scale) {
  ChartSeries line;
  line.x = {trajectory.t.front(), trajectory.t.back()};
  line.y = {level, level};
  line.color = colour;
  line.thickness = 1.5;
  line.dash = 6.0;
  axes.draw_series(inset, line);
  const cv::Point2d start = axes.to_pixel(trajectory.t.front(), level);
  draw_text(inset, label, {static_cast<int>(start.x) + 4, static_cast<int>(start.y) - 5}, 0.4 * scale, colour);
}

}  // namespace

Overlay::Overlay(const Trajectory& trajectory, const SceneLayout& layout, cv::Size size, const OverlayOptions& options)
    : trajectory_(trajectory),
      layout_(layout),
      size_(size),
      scale_(size.height / 720.0),
      options_(options),
      history_(error_history(trajectory)),
      curve_(inset_curve(trajectory, options.inset, history_)),
      inset_(inset_rect(size)),
      inset_axes_(cv::Rect(0, 0, inset_.width, inset_.height), trajectory.t.front(),
                  trajectory.t.back() > trajectory.t.front() ? trajectory.t.back() : trajectory.t.front() + 1.0,
                  curve_.low, curve_.high, curve_.log, 0.75 * scale_, curve_.label, "t (s)", ""),
      effects_(trajectory, options.thrust_arrows) {
  // Fitted once: measuring the title is the costliest text of a frame.
  title_ = fit_text(trajectory.title.empty() ? trajectory.name : trajectory.title, 1.1 * panel_font(),
                    FontWeight::kBold, size.width - 2 * left_margin());
  if (options.grip_arrows) grip_newtons_per_metre_ = grip_newtons_per_metre(trajectory);
  inset_background_ = cv::Mat(inset_.height, inset_.width, CV_8UC3, cv::Scalar(250, 250, 250));
  inset_axes_.draw_frame(inset_background_);
  // Each prediction over the time it applies (error_history.h), the first labelled.
  for (std::size_t i = 0; options.inset == InsetPlot::kError && i < history_.predictions.size(); ++i) {
    const PredictionSpan& span = history_.predictions[i];
    ChartSeries predicted;
    const double level = span.level > 0.0 ? span.level : history_.axis_low;
    predicted.x = {span.from, span.to};
    predicted.y = {level, level};
    predicted.color = bgr_of(look().target);
    predicted.thickness = 1.5;
    predicted.dash = 6.0;
    inset_axes_.draw_series(inset_background_, predicted);
    if (i > 0) continue;
    const std::string label = span.level > 0.0 ? "predicted" : "predicted: 0";
    const double font = 0.4 * scale_;
    const cv::Point2d start = inset_axes_.to_pixel(span.from, level);
    draw_text(inset_background_, label, {static_cast<int>(start.x) + 4, static_cast<int>(start.y) - 5}, font,
              bgr_of(look().target));
  }
  // The stage keeps each robot's centre this far from what it senses
  // (docs/obstacles.md), while the curve is the whole body's least distance:
  // the label says which, so that a curve below the line reads right.
  if (options.inset == InsetPlot::kClearance && trajectory.safety_clearance)
    draw_level(inset_background_, inset_axes_, trajectory, *trajectory.safety_clearance,
               bgr_of(look().safety_clearance), "safety clearance (robot centres)", scale_);
  effects_.draw_fault_times(inset_background_, inset_axes_);
  cv::rectangle(inset_background_, cv::Rect(0, 0, inset_.width, inset_.height), cv::Scalar(190, 190, 190), 1);
}

void Overlay::draw(cv::Mat& bgr, const SceneState& state, const Camera& camera) const {
  // Under the text, so that the panel stays readable.
  effects_.draw_marks(bgr, state, camera, scale_);
  if (options_.grip_arrows) draw_grip_arrows(bgr, trajectory_, state, camera, grip_newtons_per_metre_, scale_);
  draw_reference_mark(bgr, trajectory_, state, camera, scale_);
  draw_contacts(bgr, state, camera, scale_);
  if (options_.annotations) {
    draw_facts_panel(bgr, state);
    draw_inset(bgr, state);
  }
  // Target marker: a ring and a cross, drawn over everything so it shows
  // even when the payload covers it.
  const Eigen::Vector3d target = camera.project(trajectory_.target, size_.width, size_.height);
  if (target.z() > 0.0) {
    const cv::Point2d c(target.x(), target.y());
    const double r = 9 * scale_;
    const int thickness = std::max(1, static_cast<int>(std::lround(2 * scale_)));
    cv::circle(bgr, c, static_cast<int>(r), bgr_of(look().target), thickness, cv::LINE_AA);
    cv::line(bgr, c - cv::Point2d(1.7 * r, 0), c + cv::Point2d(1.7 * r, 0), bgr_of(look().target), thickness,
             cv::LINE_AA);
    cv::line(bgr, c - cv::Point2d(0, 1.7 * r), c + cv::Point2d(0, 1.7 * r), bgr_of(look().target), thickness,
             cv::LINE_AA);
    draw_text(bgr, "target", cv::Point(static_cast<int>(c.x + 1.4 * r), static_cast<int>(c.y - 1.2 * r)), 0.5 * scale_,
              bgr_of(look().target));
  }

  // Axis names at the tips of the triad.
  const char* names[3] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    const Vec3 tip = layout_.axes_origin + 1.15 * layout_.axes_length * Vec3::Unit(i);
    const Eigen::Vector3d p = camera.project(tip, size_.width, size_.height);
    if (p.z() > 0.0)
      draw_text(bgr, names[i], cv::Point(static_cast<int>(p.x() - 5 * scale_), static_cast<int>(p.y() + 5 * scale_)),
                0.55 * scale_, kInk);
  }
  if (options_.annotations) draw_keys(bgr);
}

double Overlay::panel_font() const { return 0.62 * scale_; }

int Overlay::left_margin() const { return static_cast<int>(18 * scale_); }

void Overlay::draw_facts_panel(cv::Mat& bgr, const SceneState& state) const {
  const double font = panel_font();
  const int line = static_cast<int>(34 * scale_);
  const int left = left_margin();
  // Text panel, top left, on a translucent white box so it reads over the
  // scene; the effects' lines below, smaller.
  std::vector<std::string> lines = {
      title_,
      format("t = %.1f s", state.time),
      "|e_o|  = " + metres(state.error_norm),
      trajectory_.summary.has_prediction
          ? "|e_o*| = " + metres(trajectory_.summary.predicted_error_norm) + " (predicted)"
          : "|e_o*|: no prediction",
  };
  const std::size_t main_lines = lines.size();
  for (auto& text : obstacle_facts(trajectory_, state)) lines.push_back(std::move(text));
  for (auto& text : effects_.facts(state)) lines.push_back(std::move(text));
  const double small = 0.75;  // the effects' lines: font and spacing
  const auto font_of = [&](std::size_t i) { return i == 0 ? 1.1 * font : i < main_lines ? font : small * font; };
  const auto weight_of = [](std::size_t i) { return i == 0 ? FontWeight::kBold : FontWeight::kRegular; };
  int width = 0, height = left / 2;
  std::vector<int> baselines;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    width = std::max(width, text_size(lines[i], font_of(i), weight_of(i)).width);
    height += i < main_lines ? line : static_cast<int>(small * line);
    baselines.push_back(height - line / 4);
  }
  const cv::Rect panel(left / 2, left / 2, std::min(width + left, size_.width - left),
                       std::min(height, size_.height - left));
  cv::Mat area = bgr(panel);
  area.convertTo(area, -1, 0.25, 255 * 0.75);
  for (std::size_t i = 0; i < lines.size(); ++i)
    draw_text(bgr, lines[i], {left, baselines[i]}, font_of(i), kInk, weight_of(i));
}

void Overlay::draw_inset(cv::Mat& bgr, const SceneState& state) const {
  // Inset: the curve so far, and a dot at now.
  cv::Mat inset = bgr(inset_);
  inset_background_.copyTo(inset);
  inset_axes_.draw_series(inset, curve_.series, static_cast<long>(state.path_frames));
  const double value = options_.inset == InsetPlot::kInternalForce ? state.internal_force
                       : options_.inset == InsetPlot::kClearance   ? state.clearance
                                                                   : state.error_norm;
  const cv::Point2d now = inset_axes_.to_pixel(state.time, curve_.log ? std::max(value, curve_.low) : value);
  if (inset_axes_.plot().contains(cv::Point(static_cast<int>(now.x), static_cast<int>(now.y))))
    cv::circle(inset, now, std::max(2, static_cast<int>(4 * scale_)), curve_.series.color, cv::FILLED, cv::LINE_AA);
}

void Overlay::draw_keys(cv::Mat& bgr) const {
  // The grid spacing, and the arrows' scales one line each above it.
  const int left = left_margin();
  draw_text(bgr, "grid " + format("%g", layout_.grid_spacing) + " m",
            {left, size_.height - static_cast<int>(16 * scale_)}, 0.5 * scale_, kInk);
  int key_row = 40;
  if (options_.grip_arrows) {
    draw_text(bgr, grip_scale_label(grip_newtons_per_metre_), {left, size_.height - static_cast<int>(40 * scale_)},
              0.5 * scale_, bgr_of(look().grip));
    key_row += 24;
  }
  if (effects_.arrows()) {
    // The arrows' scale, and their two colours.
    const cv::Point at(left, size_.height - static_cast<int>(key_row * scale_));
    const std::string label = thrust_scale_label() + ", ";
    draw_text(bgr, label, at, 0.5 * scale_, bgr_of(look().thrust));
    draw_text(bgr, "clipped", {at.x + text_size(label, 0.5 * scale_).width, at.y}, 0.5 * scale_,
              bgr_of(look().thrust_clipped));
  }
}

}  // namespace cot::render
