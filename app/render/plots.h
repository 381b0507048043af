#pragma once
// The paper's time plots (Figs. 4–5 and their kin), as PNG pictures or SVG
// (vector, for papers) from one description of each chart (chart.h): the
// payload's position and orientation against time, |e_o|(t) against the
// predictions that apply; with gripper loads the internal force and each
// robot's grip force; with robot effects each robot's thrust in its own
// frame against its limits. Each has axes, ticks, units, a legend, the
// settling time and the faults' times marked.

#include <filesystem>
#include <string>
#include <vector>

#include "app/render/chart.h"
#include "app/render/render_options.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

ChartSpec position_chart(const Trajectory& trajectory);
ChartSpec orientation_chart(const Trajectory& trajectory);
// |e_o| on a log axis, and each prediction over the time it applies
// (prediction_spans(): before an `off` fault |rho_o|/N, after it the active
// robots' |rho_A|/|A|).
ChartSpec error_chart(const Trajectory& trajectory);
// ‖F_int‖ from 0 N; needs gripper loads.
ChartSpec internal_force_chart(const Trajectory& trajectory);
// A team of at most this many robots has a line per robot in a chart of
// them all; a larger one would be a tangle, and its chart draws the team's
// envelope instead.
constexpr std::size_t kMaxRobotLines = 12;

// Every robot's |F_i| from 0 N; needs gripper loads. Up to kMaxRobotLines
// robots, a line each, named in the legend, with its predicted steady state
// |F_i*| dashed in its colour where the run predicts one; beyond, the least,
// median and largest |F_i| of the team at each time, and the robot whose
// force peaks highest.
ChartSpec grip_force_chart(const Trajectory& trajectory);
// Robot i's applied thrust in its own frame, f_B = R_PBᵀ·R_WPᵀ·f_W, with
// ±thrust_limit per axis dashed where the run has a limit; needs effects.
ChartSpec thrust_chart(const Trajectory& trajectory, std::size_t robot);

// Every plot of a run, each with the part of its file name after the run's
// name ("position", "thrust-2"): position, orientation and error; with
// loads internal-force and grip-force (one for the team); with effects
// thrust-I per robot.
struct Plot {
  std::string kind;
  ChartSpec chart;
};
std::vector<Plot> run_plots(const Trajectory& trajectory);

// Writes <dir>/<name>.<kind>.png and/or .svg for every plot, atomically, and
// returns their paths. @throws std::runtime_error when a file cannot be written.
std::vector<std::filesystem::path> write_plots(const Trajectory& trajectory, const std::filesystem::path& dir,
                                               PlotFormat format = PlotFormat::kPng);

// Writes a BGR image as PNG, atomically. @throws std::runtime_error.
void write_png(const cv::Mat& bgr, const std::filesystem::path& path);

}  // namespace cot::render
