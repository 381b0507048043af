#pragma once
// The command line's way to render: opens the render module
// (render_module.h) on the first call, from beside the running executable,
// and calls it. Links neither EGL nor OpenCV.

#include <filesystem>

#include "app/render/render_options.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

// render_trajectory() (render.h) in the module.
// @throws InputError for bad options or an unusable trajectory;
// std::runtime_error when the module cannot be opened, no EGL display works
// or rendering fails, with the reason.
RenderResult render_in_module(const Trajectory& trajectory, const std::filesystem::path& out_dir,
                              const RenderOptions& options);

}  // namespace cot::render
