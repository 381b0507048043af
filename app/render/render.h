#pragma once
// The renderer's public interface: turns a trajectory into a video, a
// snapshot and plots, with no display. Reads only the trajectory, never the
// simulator.
//
//   cot::render::RenderOptions options;           // defaults: 1280x720, 30 fps, 10x speed
//   options.snapshot = true;
//   auto result = cot::render::render_trajectory(trajectory, "out", options);
//
// What to render and the command-line options that fill it are in
// render_options.h; `cotransport` reaches this through the render module
// (render_module.h), so that only commands that render load EGL and OpenCV.

#include <filesystem>

#include "app/render/egl_context.h"
#include "app/render/render_options.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

// Writes the requested outputs for `trajectory` into `out_dir` (created if
// missing). Each file appears whole or not at all.
// @throws EglUnavailableError when a video or snapshot is asked for and no
// EGL display works; std::invalid_argument for bad options or an empty
// trajectory; std::runtime_error for any other failure.
RenderResult render_trajectory(const Trajectory& trajectory, const std::filesystem::path& out_dir,
                               const RenderOptions& options);

}  // namespace cot::render
