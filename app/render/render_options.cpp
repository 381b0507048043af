#include "app/render/render_options.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include "app/common/number_text.h"

namespace cot::render {
namespace {

std::invalid_argument bad(const std::string& name, const std::string& value, const std::string& expected) {
  return std::invalid_argument(name + " must be " + expected + ", got '" + value + "'");
}

// Reads `text` as a whole number in [low, high]; errors quote `shown`, the
// option's whole value.
int parse_int(const std::string& name, const std::string& text, const std::string& shown, int low, int high) {
  const auto parsed = parse_long(text);
  if (!parsed || *parsed < low || *parsed > high)
    throw bad(name, shown, "a whole number from " + std::to_string(low) + " to " + std::to_string(high));
  return static_cast<int>(*parsed);
}

// "AZ,EL,DIST": three finite numbers, the elevation strictly between -90 and
// 90 degrees (straight above or below, the camera's up is undefined), the
// distance positive.
CameraView parse_view(const std::string& name, const std::string& value) {
  const std::string expected =
      "AZ,EL,DIST: azimuth and elevation in degrees (elevation between -90 and 90, exclusive) and a distance in "
      "metres above 0, e.g. 30,20,8";
  std::vector<double> numbers;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = value.find(',', start);
    const auto number = parse_finite_double(value.substr(start, comma - start));
    if (!number) throw bad(name, value, expected);
    numbers.push_back(*number);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (numbers.size() != 3 || !(std::abs(numbers[1]) < 90.0) || !(numbers[2] > 0.0)) throw bad(name, value, expected);
  return {numbers[0], numbers[1], numbers[2]};
}

}  // namespace

bool needs_rendering(const RenderOptions& options) { return options.video || options.snapshot; }

bool renders_anything(const RenderOptions& options) { return needs_rendering(options) || options.plots; }

const std::vector<RenderOptionSpec>& render_option_specs() {
  static const std::vector<RenderOptionSpec> specs = {
      {"--no-video", "", "do not write the video"},
      {"--snapshot", "", "also write the last frame as NAME.png"},
      {"--plots", "",
       "also write the plots: NAME.position.png, .orientation.png, .error.png; the forces' with loads or effects"},
      {"--plot-format", "FORMAT", "png (default), svg (vector, for papers) or both: what --plots writes"},
      {"--size", "WxH", "video frame size, both even (default 1280x720)"},
      {"--fps", "N", "video frames per second (default 30)"},
      {"--speed", "X", "simulated seconds per video second (default 10: a 200 s run plays in 20 s)"},
      {"--camera", "MODE", "overview (fixed, framed on the whole run; default) or follow (moves with the payload)"},
      {"--view", "AZ,EL,DIST",
       "look from azimuth AZ and elevation EL (degrees) at DIST metres from the payload (at rest; with follow, "
       "always)"},
      {"--no-overlay", "", "draw the scene alone: no title, facts panel, inset or keys (for figures)"},
      {"--thrust-arrows", "", "draw thrust arrows on a run without robot effects too (a run with effects has them)"},
      {"--grip-arrows", "", "draw each robot's grip force as an arrow at its grip point (needs gripper loads)"},
      {"--inset", "PLOT",
       "what the video's inset plots: error (|e_o|; default), internal-force (|F_int|) or clearance (to obstacles)"},
      {"--samples", "N", "multisampling, samples per pixel (default 4; 1 turns it off)"},
      {"--codec", "CODEC", "auto (H.264 in MP4, else VP9 in WebM; default), h264 or vp9"},
      {"--egl-device", "N", "EGL device to render on (default: $COTRANSPORT_EGL_DEVICE, else the first that works)"},
      {"--quiet", "",
       "nothing on stderr but errors: no device line, progress bar, notes or warnings (they stay in the summary)"},
  };
  return specs;
}

void apply_render_option(RenderOptions& options, const std::string& name, const std::string& value) {
  if (name == "--no-video") {
    options.video = false;
  } else if (name == "--snapshot") {
    options.snapshot = true;
  } else if (name == "--plots") {
    options.plots = true;
  } else if (name == "--no-overlay") {
    options.overlay = false;
  } else if (name == "--plot-format") {
    if (value == "png")
      options.plot_format = PlotFormat::kPng;
    else if (value == "svg")
      options.plot_format = PlotFormat::kSvg;
    else if (value == "both")
      options.plot_format = PlotFormat::kBoth;
    else
      throw bad(name, value, "png, svg or both");
  } else if (name == "--view") {
    options.view = parse_view(name, value);
  } else if (name == "--thrust-arrows") {
    options.thrust_arrows = true;
  } else if (name == "--grip-arrows") {
    options.grip_arrows = true;
  } else if (name == "--quiet") {
    options.quiet = true;
  } else if (name == "--size") {
    const auto x = value.find('x');
    if (x == std::string::npos) throw bad(name, value, "WIDTHxHEIGHT, e.g. 1280x720");
    const int width = parse_int(name, value.substr(0, x), value, 16, 8192);
    const int height = parse_int(name, value.substr(x + 1), value, 16, 8192);
    if (width % 2 != 0 || height % 2 != 0) throw bad(name, value, "even in both directions (yuv420p)");
    options.width = width;
    options.height = height;
  } else if (name == "--fps") {
    options.fps = parse_int(name, value, value, 1, 240);
  } else if (name == "--speed") {
    const auto speed = parse_finite_double(value);
    if (!speed || *speed <= 0.0) throw bad(name, value, "a positive number");
    options.speed = *speed;
  } else if (name == "--camera") {
    if (value == "overview")
      options.camera = CameraMode::kOverview;
    else if (value == "follow")
      options.camera = CameraMode::kFollow;
    else
      throw bad(name, value, "overview or follow");
  } else if (name == "--inset") {
    if (value == "error")
      options.inset = InsetPlot::kError;
    else if (value == "internal-force")
      options.inset = InsetPlot::kInternalForce;
    else if (value == "clearance")
      options.inset = InsetPlot::kClearance;
    else
      throw bad(name, value, "error, internal-force or clearance");
  } else if (name == "--samples") {
    options.samples = parse_int(name, value, value, 1, 32);
  } else if (name == "--codec") {
    if (value == "auto")
      options.codec = VideoCodec::kAuto;
    else if (value == "h264")
      options.codec = VideoCodec::kH264;
    else if (value == "vp9")
      options.codec = VideoCodec::kVp9;
    else
      throw bad(name, value, "auto, h264 or vp9");
  } else if (name == "--egl-device") {
    options.egl_device = parse_int(name, value, value, 0, 1000);
  } else {
    throw std::invalid_argument("unknown render option " + name);
  }
}

}  // namespace cot::render
