#include "app/render/render.h"

#include <iostream>
#include <mutex>
#include <optional>
#include <stdexcept>

#include "app/common/progress_bar.h"
#include "app/render/frame_pipeline.h"
#include "app/render/frame_schedule.h"
#include "app/render/loads_overlay.h"
#include "app/render/obstacles_overlay.h"
#include "app/render/plots.h"
#include "app/render/video_encoder.h"
#include "app/trajectory/video_sidecar.h"

namespace cot::render {
namespace {

void validate(const RenderOptions& options, const Trajectory& trajectory) {
  if (trajectory.frame_count() == 0) throw std::invalid_argument("trajectory '" + trajectory.name + "' has no frames");
  if (options.width <= 0 || options.height <= 0 || options.width % 2 != 0 || options.height % 2 != 0)
    throw std::invalid_argument("frame size must be positive and even, got " + std::to_string(options.width) + "x" +
                                std::to_string(options.height));
  if (options.fps <= 0) throw std::invalid_argument("fps must be positive, got " + std::to_string(options.fps));
  if (!(options.speed > 0.0))
    throw std::invalid_argument("speed must be positive, got " + std::to_string(options.speed));
  if (options.samples < 1)
    throw std::invalid_argument("samples must be at least 1, got " + std::to_string(options.samples));
  const char* needs_loads = options.grip_arrows                          ? "--grip-arrows"
                            : options.inset == InsetPlot::kInternalForce ? "--inset internal-force"
                                                                         : nullptr;
  if (needs_loads && needs_rendering(options) && !has_loads(trajectory))
    throw std::invalid_argument(std::string(needs_loads) + " needs gripper loads, and trajectory '" + trajectory.name +
                                "' has none (no summary.loads or frames.grip_forces: a file from before they existed; "
                                "run its scenario again)");
  if (options.inset == InsetPlot::kClearance && needs_rendering(options) && !has_obstacles(trajectory))
    throw std::invalid_argument("--inset clearance needs obstacles, and trajectory '" + trajectory.name +
                                "' has none (its scenario has no obstacles)");
}

// Puts the video in place, then its sidecar; returns both paths. A sidecar
// from an earlier render describes that video, not this one, so it goes
// first: a crash in between leaves a video without a sidecar, never one with
// the wrong schedule.
std::vector<std::filesystem::path> finish_video(VideoEncoder& encoder, const std::string& run_name,
                                                const RenderOptions& options, const FrameSchedule& schedule) {
  const std::filesystem::path sidecar = video_sidecar_path(encoder.target().parent_path(), run_name);
  std::filesystem::remove(sidecar);
  const std::filesystem::path video = encoder.finish();
  VideoSchedule written;
  written.file = video.filename().string();
  written.codec = encoder.codec_id();
  written.width = options.width;
  written.height = options.height;
  written.fps = options.fps;
  written.frames = schedule.count;
  written.first_time = schedule.first_time;
  written.last_time = schedule.last_time;
  write_video_sidecar(sidecar, written);
  return {video, sidecar};
}

}  // namespace

RenderResult render_trajectory(const Trajectory& trajectory, const std::filesystem::path& out_dir,
                               const RenderOptions& options) {
  validate(options, trajectory);
  // Without a video only the last frame is drawn. Scheduled first: a video
  // too long to make is bad input, found before anything opens.
  const FrameSchedule schedule =
      options.video ? schedule_frames(trajectory.t.front(), trajectory.t.back(), options.fps, options.speed)
                    : FrameSchedule{1, trajectory.t.back(), trajectory.t.back()};
  RenderResult result;
  if (needs_rendering(options)) {
    const EglContext context = EglContext::open(options.egl_device);
    std::filesystem::create_directories(out_dir);  // only once there is something to write
    result.device = context.description();
    // Once per process: `run` renders several scenarios on the same device.
    static std::once_flag described;
    if (!options.quiet)
      std::call_once(described, [&] {
        std::cerr << "render: " << context.description() << "\n";
        if (context.software()) std::cerr << "render: software rasterizer, drawing on the CPU\n";
      });
    PipelineSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    settings.samples = options.samples;
    settings.camera = options.camera;
    settings.view = options.view;
    settings.overlay_options = {options.thrust_arrows, options.grip_arrows, options.inset, options.overlay};
    settings.speed = options.speed;

    std::optional<VideoEncoder> encoder;
    if (options.video) {
      encoder.emplace(out_dir / trajectory.name, cv::Size(options.width, options.height), options.fps, options.codec);
      if (encoder->fell_back() && !options.quiet)
        std::cerr << "render: H.264 is not available here; writing " << encoder->codec_name() << " instead\n";
    }
    cv::Mat last_frame;
    ProgressBar progress(schedule.count, options.video && !options.quiet, "render " + trajectory.name);
    const PipelineTimes times =
        render_frames(context, trajectory, settings, schedule, [&](const cv::Mat& bgr, long long index) {
          if (encoder) encoder->write(bgr);
          if (index == schedule.count - 1 && options.snapshot) bgr.copyTo(last_frame);
          progress.update(index + 1);
        });
    if (encoder) {
      for (auto& path : finish_video(*encoder, trajectory.name, options, schedule)) result.written.push_back(path);
      result.video_codec = encoder->codec_name();
      result.frames = encoder->frames_written();
      result.seconds = times.total;
    }
    if (options.snapshot) {
      result.written.push_back(out_dir / (trajectory.name + ".png"));
      write_png(last_frame, result.written.back());
    }
  }
  if (options.plots) {
    std::filesystem::create_directories(out_dir);
    for (auto& path : write_plots(trajectory, out_dir, options.plot_format)) result.written.push_back(std::move(path));
  }
  return result;
}

}  // namespace cot::render
