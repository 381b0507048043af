#pragma once
// The paper's time plots as PNG pictures (Figs. 4–5 and their kin): the
// payload's position and orientation against time, and |e_o|(t) against the
// predicted |e_o*|, each with axes, ticks, units, a legend and the
// predicted steady state marked.

#include <filesystem>
#include <opencv2/core.hpp>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::render {

// Each plot as an image, for writing or for tests.
cv::Mat position_plot(const Trajectory& trajectory);
cv::Mat orientation_plot(const Trajectory& trajectory);
cv::Mat error_plot(const Trajectory& trajectory);

// Writes <dir>/<name>.position.png, .orientation.png and .error.png
// atomically and returns their paths. @throws std::runtime_error when a
// file cannot be written.
std::vector<std::filesystem::path> write_plots(const Trajectory& trajectory, const std::filesystem::path& dir);

// Writes a BGR image as PNG, atomically. @throws std::runtime_error.
void write_png(const cv::Mat& bgr, const std::filesystem::path& path);

}  // namespace cot::render
