#include "app/render/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "app/common/atomic_file.h"
#include "app/common/rotation.h"
#include "app/render/chart.h"
#include "app/render/error_history.h"

namespace cot::render {
namespace {

const cv::Size kPlotSize(1500, 900);
constexpr double kPlotScale = 2.0;  // fonts and lines, for a picture that reads at a glance in a paper
// MATLAB's first colours (BGR), familiar from the paper's figures.
const cv::Scalar kColours[3] = {{189, 114, 0}, {25, 83, 217}, {32, 177, 237}};
const cv::Scalar kSettled(150, 150, 150);

struct Range {
  double low, high;
};

// The y range of some series, padded so that lines do not touch the frame.
Range padded_range(const std::vector<const std::vector<double>*>& columns) {
  double low = INFINITY, high = -INFINITY;
  for (const auto* column : columns)
    for (const double v : *column) {
      low = std::min(low, v);
      high = std::max(high, v);
    }
  if (!std::isfinite(low)) return {-1.0, 1.0};
  const double pad = std::max(0.06 * (high - low), 1e-3 * std::max(1.0, std::abs(high)));
  return {low - pad, high + pad};
}

double time_end(const Trajectory& trajectory) {
  return trajectory.t.back() > trajectory.t.front() ? trajectory.t.back() : trajectory.t.front() + 1.0;
}

ChartSeries flat_line(const Trajectory& trajectory, double value, const cv::Scalar& colour, std::string label) {
  ChartSeries s;
  s.x = {trajectory.t.front(), time_end(trajectory)};
  s.y = {value, value};
  s.color = colour;
  s.thickness = 1.5;
  s.dash = 10.0;
  s.label = std::move(label);
  return s;
}

// A vertical mark at the settling time, with its label.
void mark_settling(cv::Mat& image, const ChartAxes& axes, const Trajectory& trajectory) {
  if (!trajectory.summary.settling_time) return;
  const double t = *trajectory.summary.settling_time;
  const cv::Point2d top = axes.to_pixel(t, 0.0);
  const cv::Rect& plot = axes.plot();
  draw_polyline(image, {{top.x, double(plot.y)}, {top.x, double(plot.y + plot.height)}}, kSettled,
                std::max(1, static_cast<int>(std::lround(axes.scale()))), 5.0 * axes.scale());
  char text[48];
  std::snprintf(text, sizeof text, "settled at %.1f s", t);
  const double font = 0.42 * axes.scale();
  const int x = static_cast<int>(top.x) + 6 > plot.x + plot.width - text_size(text, font).width
                    ? static_cast<int>(top.x) - text_size(text, font).width - 6
                    : static_cast<int>(top.x) + 6;
  draw_text(image, text, {x, plot.y + plot.height - 10}, font, kSettled);
}

cv::Mat draw_plot(const Trajectory& trajectory, const std::string& title, const std::string& y_label, Range y,
                  bool log_y, const std::vector<ChartSeries>& series) {
  cv::Mat image(kPlotSize, CV_8UC3, cv::Scalar(255, 255, 255));
  const ChartAxes axes(cv::Rect(0, 0, kPlotSize.width, kPlotSize.height), trajectory.t.front(), time_end(trajectory),
                       y.low, y.high, log_y, kPlotScale, title, "time (s)", y_label);
  axes.draw_frame(image);
  mark_settling(image, axes, trajectory);
  for (const auto& s : series) axes.draw_series(image, s);
  axes.draw_legend(image, series);
  return image;
}

std::string plot_title(const Trajectory& trajectory, const char* what) {
  return (trajectory.title.empty() ? trajectory.name : trajectory.title) + ": " + what;
}

void require_frames(const Trajectory& trajectory) {
  if (trajectory.frame_count() == 0) throw std::invalid_argument("trajectory '" + trajectory.name + "' has no frames");
}

}  // namespace

cv::Mat position_plot(const Trajectory& trajectory) {
  require_frames(trajectory);
  const char* names[3] = {"x", "y", "z"};
  std::vector<ChartSeries> series;
  const Vec3 predicted = trajectory.target + trajectory.summary.predicted_error;
  for (int i = 0; i < 3; ++i) {
    ChartSeries s;
    s.x = trajectory.t;
    for (const auto& p : trajectory.payload_position) s.y.push_back(p[i]);
    s.color = kColours[i];
    s.thickness = 2.0;
    s.label = std::string(names[i]) + "_o";
    series.push_back(std::move(s));
  }
  for (int i = 0; i < 3; ++i)
    series.push_back(
        flat_line(trajectory, predicted[i], kColours[i], i == 0 ? "predicted steady state x_d + e_o*" : ""));
  std::vector<const std::vector<double>*> columns;
  for (const auto& s : series) columns.push_back(&s.y);
  return draw_plot(trajectory, plot_title(trajectory, "payload position"), "position of O (m)", padded_range(columns),
                   false, series);
}

cv::Mat orientation_plot(const Trajectory& trajectory) {
  require_frames(trajectory);
  const char* names[3] = {"roll phi", "pitch theta", "yaw psi"};
  std::vector<ChartSeries> series(3);
  Vec3 previous = Vec3::Zero();
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    Vec3 rpy = rpy_from_rotation(trajectory.payload_orientation[k].normalized().toRotationMatrix());
    // Unwrap: keep each angle within π of its previous value, so that a
    // turn through ±π draws as a turn, not a jump.
    if (k > 0)
      for (int i = 0; i < 3; ++i) rpy[i] += 2.0 * M_PI * std::round((previous[i] - rpy[i]) / (2.0 * M_PI));
    previous = rpy;
    for (int i = 0; i < 3; ++i) series[static_cast<std::size_t>(i)].y.push_back(rpy[i]);
  }
  for (int i = 0; i < 3; ++i) {
    auto& s = series[static_cast<std::size_t>(i)];
    s.x = trajectory.t;
    s.color = kColours[i];
    s.thickness = 2.0;
    s.label = names[i];
  }
  // The theory predicts no final orientation (every orientation is an
  // equilibrium, Eq. 23 holds for any R*); the steady state marked is the
  // one reached, which e_o* is computed from.
  for (int i = 0; i < 3; ++i)
    series.push_back(flat_line(trajectory, previous[i], kColours[i], i == 0 ? "steady state (final)" : ""));
  std::vector<const std::vector<double>*> columns;
  for (const auto& s : series) columns.push_back(&s.y);
  return draw_plot(trajectory, plot_title(trajectory, "payload orientation"), "angle (rad)", padded_range(columns),
                   false, series);
}

cv::Mat error_plot(const Trajectory& trajectory) {
  require_frames(trajectory);
  const ErrorHistory history = error_history(trajectory);
  ChartSeries error;
  error.x = history.time;
  for (const double e : history.error_norm) error.y.push_back(std::max(e, history.axis_low));
  error.color = cv::Scalar(40, 40, 200);
  error.thickness = 2.0;
  error.label = "|e_o| = |x_o - x_d|";
  const bool zero = history.predicted_norm <= 0.0;
  ChartSeries predicted =
      flat_line(trajectory, zero ? history.axis_low : history.predicted_norm, cv::Scalar(60, 140, 30),
                zero ? "predicted |e_o*| = 0" : "predicted |e_o*| = |rho_o|/N");
  return draw_plot(trajectory, plot_title(trajectory, "distance to target"), "|e_o| (m)",
                   {history.axis_low, history.axis_high}, true, {error, predicted});
}

void write_png(const cv::Mat& bgr, const std::filesystem::path& path) {
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    if (!cv::imwrite(temporary.string(), bgr)) throw std::runtime_error(path.string() + ": cannot write PNG");
  });
}

std::vector<std::filesystem::path> write_plots(const Trajectory& trajectory, const std::filesystem::path& dir) {
  const std::vector<std::pair<const char*, cv::Mat>> plots = {{".position.png", position_plot(trajectory)},
                                                              {".orientation.png", orientation_plot(trajectory)},
                                                              {".error.png", error_plot(trajectory)}};
  std::vector<std::filesystem::path> written;
  for (const auto& [suffix, image] : plots) {
    written.push_back(dir / (trajectory.name + suffix));
    write_png(image, written.back());
  }
  return written;
}

}  // namespace cot::render
