#pragma once
// What to render, and the render options as command-line options, in one
// place, so that `cotransport run` and `cotransport render` take the same
// set. The command line parser declares each spec and passes what it read to
// apply_render_option(). Nothing here needs OpenGL, EGL or OpenCV: the
// command line links this, and opens the renderer itself only to render
// (render_module.h).

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "app/render/camera.h"
#include "app/render/video_codec.h"

namespace cot::render {

// What the video's inset plots against time.
enum class InsetPlot {
  kError,          // |e_o| on a log axis, with the predicted |e_o*|
  kInternalForce,  // ‖F_int‖ of the gripper loads
  kClearance,      // the body's clearance to the obstacles, with the safety stage's
};

// Which files --plots writes: PNG pictures, SVG (vector, for papers), or both.
enum class PlotFormat { kPng, kSvg, kBoth };

struct RenderOptions {
  // Write <name>.mp4 (H.264), or <name>.webm (VP9) when H.264 is unavailable,
  // and beside it <name>.video.json, its frame schedule (app/trajectory/video_sidecar.h).
  bool video = true;
  // Write the last frame as <name>.png (the paper's snapshot figures).
  bool snapshot = false;
  // Write the plots (plots.h): <name>.position.png, .orientation.png,
  // .error.png and, with loads or effects, theirs; as `plot_format` says.
  bool plots = false;
  PlotFormat plot_format = PlotFormat::kPng;
  // Frame size in pixels; both even, as yuv420p needs.
  int width = 1280;
  int height = 720;
  // Video frames per second.
  int fps = 30;
  // Simulated seconds per second of video: a 200 s run plays in 20 s.
  double speed = 10.0;
  CameraMode camera = CameraMode::kOverview;
  // --view: where the camera looks from; unset, each mode frames the run itself.
  std::optional<CameraView> view;
  // The title, facts panel, inset and keys over the scene; off (--no-overlay)
  // for a figure of the scene alone.
  bool overlay = true;
  // Thrust arrows on a run without robot effects too; a run with effects
  // always has them (docs/rendering.md#robot-effects).
  bool thrust_arrows = false;
  // Grip-force arrows at the grip points (needs a trajectory with gripper loads).
  bool grip_arrows = false;
  InsetPlot inset = InsetPlot::kError;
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

// Whether these options ask for any file at all (video, snapshot or plots).
bool renders_anything(const RenderOptions& options);

struct RenderOptionSpec {
  std::string name;     // "--size"
  std::string metavar;  // "WxH"; empty for a flag
  std::string help;     // one line, with the default
};

const std::vector<RenderOptionSpec>& render_option_specs();

// Applies the option `name` (one of render_option_specs()) with its text
// `value` (ignored for flags).
// @throws std::invalid_argument naming the option and the bad value.
void apply_render_option(RenderOptions& options, const std::string& name, const std::string& value);

}  // namespace cot::render
