#include "app/render/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>
#include <string>

#include "app/common/atomic_file.h"
#include "app/common/rotation.h"
#include "app/render/chart_svg.h"
#include "app/render/effects_overlay.h"
#include "app/render/error_history.h"
#include "app/render/loads_overlay.h"
#include "app/render/look.h"

namespace cot::render {
namespace {

const cv::Size kPlotSize(1500, 900);
constexpr double kPlotScale = 2.0;  // fonts and lines, for a picture that reads at a glance in a paper
// MATLAB's first colours (BGR), familiar from the paper's figures.
const cv::Scalar kColours[3] = {{189, 114, 0}, {25, 83, 217}, {32, 177, 237}};
// One colour per robot where each robot has a line of its own (BGR; the
// "tab10" colours and two more, all apart from each other in hue or lightness).
const cv::Scalar kRobotColours[kMaxRobotLines] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                                                  {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127},
                                                  {34, 189, 188},  {207, 190, 23}, {121, 59, 57},   {57, 121, 99}};
const cv::Scalar kSettled(150, 150, 150);
const cv::Scalar kErrorColour(40, 40, 200);
const cv::Scalar kWholeTeamPrediction(60, 140, 30);
const cv::Scalar kActivePrediction(150, 60, 140);

struct Range {
  double low, high;
};

// The y range of some series, padded so that lines do not touch the frame.
Range padded_range(const std::vector<ChartSeries>& series) {
  double low = INFINITY, high = -INFINITY;
  for (const auto& s : series)
    for (const double v : s.y) {
      low = std::min(low, v);
      high = std::max(high, v);
    }
  if (!std::isfinite(low)) return {-1.0, 1.0};
  const double pad = std::max(0.06 * (high - low), 1e-3 * std::max(1.0, std::abs(high)));
  return {low - pad, high + pad};
}

// From 0 to a little above the largest value, for magnitudes.
Range from_zero(const std::vector<ChartSeries>& series) {
  double high = 0.0;
  for (const auto& s : series)
    for (const double v : s.y) high = std::max(high, v);
  return {0.0, high > 0.0 ? 1.08 * high : 1.0};
}

double time_end(const Trajectory& trajectory) {
  return trajectory.t.back() > trajectory.t.front() ? trajectory.t.back() : trajectory.t.front() + 1.0;
}

ChartSeries level_line(double from, double to, double value, const cv::Scalar& colour, std::string label) {
  ChartSeries s;
  s.x = {from, to};
  s.y = {value, value};
  s.color = colour;
  s.thickness = 1.5;
  s.dash = 10.0;
  s.label = std::move(label);
  return s;
}

ChartSeries flat_line(const Trajectory& trajectory, double value, const cv::Scalar& colour, std::string label) {
  return level_line(trajectory.t.front(), time_end(trajectory), value, colour, std::move(label));
}

ChartSeries time_series(const Trajectory& trajectory, std::vector<double> y, const cv::Scalar& colour,
                        std::string label) {
  ChartSeries s;
  s.x = trajectory.t;
  s.y = std::move(y);
  s.color = colour;
  s.thickness = 2.0;
  s.label = std::move(label);
  return s;
}

void require_frames(const Trajectory& trajectory) {
  if (trajectory.frame_count() == 0) throw std::invalid_argument("trajectory '" + trajectory.name + "' has no frames");
}

// A chart against the run's time, with its settling time and faults marked.
ChartSpec time_chart(const Trajectory& trajectory, const std::string& what, const std::string& y_label) {
  require_frames(trajectory);
  ChartSpec chart;
  chart.size = kPlotSize;
  chart.scale = kPlotScale;
  chart.title = (trajectory.title.empty() ? trajectory.name : trajectory.title) + ": " + what;
  chart.x_label = "time (s)";
  chart.y_label = y_label;
  chart.x_low = trajectory.t.front();
  chart.x_high = time_end(trajectory);
  if (trajectory.summary.settling_time) {
    char text[48];
    std::snprintf(text, sizeof text, "settled at %.1f s", *trajectory.summary.settling_time);
    chart.marks.push_back({*trajectory.summary.settling_time, kSettled, text});
  }
  for (auto& mark : fault_marks(trajectory)) chart.marks.push_back(std::move(mark));
  return chart;
}

void set_y_range(ChartSpec& chart, Range range) {
  chart.y_low = range.low;
  chart.y_high = range.high;
}

}  // namespace

ChartSpec position_chart(const Trajectory& trajectory) {
  ChartSpec chart = time_chart(trajectory, "payload position", "position of O (m)");
  const char* names[3] = {"x", "y", "z"};
  const Vec3 predicted = trajectory.target + trajectory.summary.predicted_error;
  for (int i = 0; i < 3; ++i) {
    std::vector<double> y;
    for (const auto& p : trajectory.payload_position) y.push_back(p[i]);
    chart.series.push_back(time_series(trajectory, std::move(y), kColours[i], std::string(names[i]) + "_o"));
  }
  for (int i = 0; i < 3; ++i)
    chart.series.push_back(
        flat_line(trajectory, predicted[i], kColours[i], i == 0 ? "predicted steady state x_d + e_o*" : ""));
  set_y_range(chart, padded_range(chart.series));
  return chart;
}

ChartSpec orientation_chart(const Trajectory& trajectory) {
  ChartSpec chart = time_chart(trajectory, "payload orientation", "angle (rad)");
  const char* names[3] = {"roll phi", "pitch theta", "yaw psi"};
  std::vector<std::vector<double>> angles(3);
  Vec3 previous = Vec3::Zero();
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    Vec3 rpy = rpy_from_rotation(trajectory.payload_orientation[k].normalized().toRotationMatrix());
    // Unwrap: keep each angle within π of its previous value, so that a
    // turn through ±π draws as a turn, not a jump.
    if (k > 0)
      for (int i = 0; i < 3; ++i) rpy[i] += 2.0 * M_PI * std::round((previous[i] - rpy[i]) / (2.0 * M_PI));
    previous = rpy;
    for (int i = 0; i < 3; ++i) angles[static_cast<std::size_t>(i)].push_back(rpy[i]);
  }
  for (int i = 0; i < 3; ++i)
    chart.series.push_back(
        time_series(trajectory, std::move(angles[static_cast<std::size_t>(i)]), kColours[i], names[i]));
  // The theory predicts no final orientation (every orientation is an
  // equilibrium, Eq. 23 holds for any R*); the steady state marked is the
  // one reached, which e_o* is computed from.
  for (int i = 0; i < 3; ++i)
    chart.series.push_back(flat_line(trajectory, previous[i], kColours[i], i == 0 ? "steady state (final)" : ""));
  set_y_range(chart, padded_range(chart.series));
  return chart;
}

ChartSpec error_chart(const Trajectory& trajectory) {
  // A moving target's error is to r(t) at each frame (error_history.h).
  ChartSpec chart = time_chart(
      trajectory, trajectory.reference ? "distance to the reference r(t)" : "distance to target", "|e_o| (m)");
  const ErrorHistory history = error_history(trajectory);
  std::vector<double> error;
  for (const double e : history.error_norm) error.push_back(std::max(e, history.axis_low));
  chart.series.push_back(time_series(trajectory, std::move(error), kErrorColour, "|e_o| = |x_o - x_d|"));
  // Each prediction over its span; a formula is named in the legend once.
  std::vector<std::string> named;
  for (const auto& span : history.predictions) {
    const bool zero = span.level <= 0.0;
    std::string label = zero ? "predicted |e_o*| = 0" : "predicted |e_o*| = " + prediction_formula(span);
    if (std::find(named.begin(), named.end(), label) != named.end())
      label.clear();
    else
      named.push_back(label);
    chart.series.push_back(level_line(span.from, span.to, zero ? history.axis_low : span.level,
                                      span.whole_team ? kWholeTeamPrediction : kActivePrediction, label));
  }
  chart.y_low = history.axis_low;
  chart.y_high = history.axis_high;
  chart.log_y = true;
  return chart;
}

ChartSpec internal_force_chart(const Trajectory& trajectory) {
  ChartSpec chart = time_chart(trajectory, "internal force", "|F_int| (N)");
  chart.series.push_back(time_series(trajectory, trajectory.internal_force, bgr_of(look().grip),
                                     "|F_int|, the squeeze that does not move the payload"));
  set_y_range(chart, from_zero(chart.series));
  return chart;
}

ChartSpec grip_force_chart(const Trajectory& trajectory) {
  const std::size_t robots = trajectory.robot_count();
  const bool lines = robots <= kMaxRobotLines;
  ChartSpec chart = time_chart(
      trajectory, lines ? "each robot's grip force" : "grip force over " + std::to_string(robots) + " robots",
      "|F_i| (N)");
  std::vector<std::vector<double>> magnitude(robots);  // [robot][frame]
  for (const auto& forces : trajectory.grip_forces)
    for (std::size_t i = 0; i < robots; ++i) magnitude[i].push_back(forces[i].norm());
  if (!lines) {
    // At each frame the least, middle and largest |F_i| of the team.
    std::vector<double> low, middle, high, sorted(robots);
    for (std::size_t k = 0; k < trajectory.grip_forces.size(); ++k) {
      for (std::size_t i = 0; i < robots; ++i) sorted[i] = magnitude[i][k];
      std::sort(sorted.begin(), sorted.end());
      low.push_back(sorted.front());
      middle.push_back(robots % 2 ? sorted[robots / 2] : 0.5 * (sorted[robots / 2 - 1] + sorted[robots / 2]));
      high.push_back(sorted.back());
    }
    // And the robot whose force peaks highest, named, since that is the one to look at.
    std::size_t peak_robot = 0;
    for (std::size_t i = 1; i < robots; ++i)
      if (*std::max_element(magnitude[i].begin(), magnitude[i].end()) >
          *std::max_element(magnitude[peak_robot].begin(), magnitude[peak_robot].end()))
        peak_robot = i;
    chart.series.push_back(time_series(trajectory, std::move(high), kColours[1], "max over the robots"));
    chart.series.push_back(time_series(trajectory, std::move(middle), bgr_of(look().grip), "median"));
    chart.series.push_back(time_series(trajectory, std::move(low), kColours[2], "min"));
    ChartSeries peak = time_series(trajectory, std::move(magnitude[peak_robot]), kSettled,
                                   "robot " + std::to_string(peak_robot) + ", the highest peak");
    peak.thickness = 1.0;
    chart.series.push_back(std::move(peak));
    set_y_range(chart, from_zero(chart.series));
    return chart;
  }
  for (std::size_t i = 0; i < robots; ++i)
    chart.series.push_back(
        time_series(trajectory, std::move(magnitude[i]), kRobotColours[i], "robot " + std::to_string(i)));
  bool predicted_any = false;
  for (std::size_t i = 0; i < robots; ++i)
    if (const auto& predicted = trajectory.summary.loads->robots[i].predicted_grip_force) {
      chart.series.push_back(flat_line(trajectory, predicted->norm(), kRobotColours[i], ""));
      predicted_any = true;
    }
  if (predicted_any) {
    // The legend's one line for every robot's dashed level: a key without points.
    ChartSeries key;
    key.color = kSettled;
    key.thickness = 1.5;
    key.dash = 10.0;
    key.label = "dashed: predicted steady state |F_i*|";
    chart.series.push_back(std::move(key));
  }
  set_y_range(chart, from_zero(chart.series));
  return chart;
}

ChartSpec thrust_chart(const Trajectory& trajectory, std::size_t robot) {
  const auto& limit = trajectory.geometry.thrust_limit;
  ChartSpec chart = time_chart(
      trajectory, "robot " + std::to_string(robot) + " thrust in its own frame" + (limit ? ", against its limits" : ""),
      "thrust f_B (N)");
  const auto& orientations = trajectory.geometry.robot_orientations;
  const Eigen::Quaterniond R_PB = robot < orientations.size() ? orientations[robot] : Eigen::Quaterniond::Identity();
  std::vector<std::vector<double>> components(3);
  for (std::size_t k = 0; k < trajectory.frame_count(); ++k) {
    const Vec3 f_B =
        R_PB.conjugate() * (trajectory.payload_orientation[k].conjugate() * trajectory.robot_forces[k][robot]);
    for (int a = 0; a < 3; ++a) components[static_cast<std::size_t>(a)].push_back(f_B[a]);
  }
  const char* axes[3] = {"f_x", "f_y", "f_z"};
  for (int a = 0; a < 3; ++a)
    chart.series.push_back(
        time_series(trajectory, std::move(components[static_cast<std::size_t>(a)]), kColours[a], axes[a]));
  if (limit)
    for (int a = 0; a < 3; ++a) {
      char label[64];
      std::snprintf(label, sizeof label, "+/-limit %c %.4g N", "xyz"[a], (*limit)[a]);
      for (const double sign : {1.0, -1.0})
        chart.series.push_back(flat_line(trajectory, sign * (*limit)[a], kColours[a], sign > 0 ? label : ""));
    }
  set_y_range(chart, padded_range(chart.series));
  return chart;
}

std::vector<Plot> run_plots(const Trajectory& trajectory) {
  std::vector<Plot> plots = {{"position", position_chart(trajectory)},
                             {"orientation", orientation_chart(trajectory)},
                             {"error", error_chart(trajectory)}};
  if (has_loads(trajectory)) {
    plots.push_back({"internal-force", internal_force_chart(trajectory)});
    plots.push_back({"grip-force", grip_force_chart(trajectory)});
  }
  if (trajectory.summary.effects && !trajectory.robot_forces.empty())
    for (std::size_t i = 0; i < trajectory.robot_count(); ++i)
      plots.push_back({"thrust-" + std::to_string(i), thrust_chart(trajectory, i)});
  return plots;
}

void write_png(const cv::Mat& bgr, const std::filesystem::path& path) {
  write_atomically(path, [&](const std::filesystem::path& temporary) {
    if (!cv::imwrite(temporary.string(), bgr)) throw std::runtime_error(path.string() + ": cannot write PNG");
  });
}

std::vector<std::filesystem::path> write_plots(const Trajectory& trajectory, const std::filesystem::path& dir,
                                               PlotFormat format) {
  std::vector<std::filesystem::path> written;
  for (const auto& plot : run_plots(trajectory)) {
    const std::string stem = trajectory.name + "." + plot.kind;
    if (format != PlotFormat::kSvg) {
      written.push_back(dir / (stem + ".png"));
      write_png(draw_chart(plot.chart), written.back());
    }
    if (format != PlotFormat::kPng) {
      written.push_back(dir / (stem + ".svg"));
      write_text_atomically(written.back(), chart_svg(plot.chart));
    }
  }
  return written;
}

}  // namespace cot::render
