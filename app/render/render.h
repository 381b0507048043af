#pragma once
// The renderer's public interface: turns a trajectory into a video, a
// snapshot and plots, with no display. Reads only the trajectory, never the
// simulator.
//
//   cot::render::RenderOptions options;           // defaults: 1280x720, 30 fps, 10x speed
//   options.snapshot = true;
//   auto result = cot::render::render_trajectory(trajectory, "out", options);
//
// The command-line options that fill RenderOptions are in render_options.h.

#include <filesystem>
#include <string>
#include <vector>

#include "app/render/camera.h"
#include "app/render/egl_context.h"
#include "app/render/video_encoder.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

struct RenderOptions {
  // Write <name>.mp4 (H.264), or <name>.webm (VP9) when H.264 is unavailable,
  // and beside it <name>.video.json, its frame schedule (video_sidecar.h).
  bool video = true;
  // Write the last frame as <name>.png (the paper's snapshot figures).
  bool snapshot = false;
  // Write <name>.position.png, <name>.orientation.png and <name>.error.png.
  bool plots = false;
  // Frame size in pixels; both even, as yuv420p needs.
  int width = 1280;
  int height = 720;
  // Video frames per second.
  int fps = 30;
  // Simulated seconds per second of video: a 200 s run plays in 20 s.
  double speed = 10.0;
  CameraMode camera = CameraMode::kOverview;
  // Multisampling: samples per pixel (1 turns it off).
  int samples = 4;
  VideoCodec codec = VideoCodec::kAuto;
  // EGL device index; -1 picks $COTRANSPORT_EGL_DEVICE when set, else the
  // first display that works (see egl_context.h).
  int egl_device = -1;
  // No device line, no progress bar, no notes on stderr.
  bool quiet = false;
};

struct RenderResult {
  std::vector<std::filesystem::path> written;  // every file made, in order
  std::string device;                          // EglContext::description(), empty when no GL was needed
  std::string video_codec;                     // "H.264 in MP4", "VP9 in WebM", or empty
  long long frames = 0;                        // video frames written
  double seconds = 0.0;                        // wall time of the video
};

// Whether these options need an OpenGL context (video or snapshot).
bool needs_rendering(const RenderOptions& options);

// Writes the requested outputs for `trajectory` into `out_dir` (created if
// missing). Each file appears whole or not at all.
// @throws EglUnavailableError when a video or snapshot is asked for and no
// EGL display works; std::invalid_argument for bad options or an empty
// trajectory; std::runtime_error for any other failure.
RenderResult render_trajectory(const Trajectory& trajectory, const std::filesystem::path& out_dir,
                               const RenderOptions& options);

}  // namespace cot::render
