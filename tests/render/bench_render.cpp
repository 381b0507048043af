// Frames per second of the video path, end to end (draw, read back,
// overlay, encode) beside its parts, on the same frames in the same run:
//
//   bench_render [FRAMES]     (default 240)
//
// For each size (1280x720, 640x480): the pipeline writing an H.264 MP4
// through each encoder backend; the pipeline with no encoder (frames kept
// in memory); each encoder alone on those kept frames. The scene is the MuJoCo comparison's: a box payload,
// four robot cubes, 4x multisampling.

#include <sys/resource.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "app/render/egl_context.h"
#include "app/render/frame_pipeline.h"
#include "app/render/video_encoder.h"
#include "tests/render/box_team_trajectory.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace cot::render;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

// CPU time of the whole process, all threads (the encoder's and the
// rasterizer's included): on a shared machine this moves less than wall time.
double cpu_seconds() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_utime.tv_sec + usage.ru_stime.tv_sec + 1e-6 * (usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
}

// Wall and CPU time of one measured stretch.
class Stopwatch {
 public:
  void report(const char* what, long long frames) const {
    const double wall = seconds_since(wall_start_), cpu = cpu_seconds() - cpu_start_;
    std::printf("  %-52s %7.1f frames/s  (%lld frames in %.2f s; CPU %.1f ms/frame)\n", what, frames / wall, frames,
                wall, 1e3 * cpu / frames);
  }

 private:
  Clock::time_point wall_start_ = Clock::now();
  double cpu_start_ = cpu_seconds();
};

// Both ways to H.264 (video_encoder.h): the default and its fallback.
const std::pair<H264Backend, const char*> kBackends[] = {{H264Backend::kGStreamer, "GStreamer x264 veryfast"},
                                                         {H264Backend::kFfmpeg, "FFmpeg x264 medium"}};

void bench_size(const EglContext& context, const cot::Trajectory& trajectory, int width, int height, long long frames,
                const std::filesystem::path& dir) {
  std::printf("%dx%d, 4x MSAA, %lld frames\n", width, height, frames);
  PipelineSettings settings;
  settings.width = width;
  settings.height = height;
  settings.samples = 4;
  const FrameSchedule schedule{frames, trajectory.t.front(), trajectory.t.back()};
  const std::filesystem::path stem = dir / ("bench-" + std::to_string(width));

  for (const auto& [backend, name] : kBackends) {
    const Stopwatch watch;
    VideoEncoder encoder(stem, cv::Size(width, height), 30, VideoCodec::kH264, backend);
    const PipelineTimes times = render_frames(context, trajectory, settings, schedule,
                                              [&](const cv::Mat& bgr, long long) { encoder.write(bgr); });
    encoder.finish();
    watch.report(("end to end, " + std::string(name)).c_str(), frames);
    std::printf("    busy per frame: draw+read start %.2f ms, readback+convert %.2f ms, overlay+encode %.2f ms\n",
                1e3 * times.draw / frames, 1e3 * times.readback / frames, 1e3 * times.output / frames);
  }

  std::vector<cv::Mat> kept;
  kept.reserve(static_cast<std::size_t>(frames));
  {
    const Stopwatch watch;
    render_frames(context, trajectory, settings, schedule,
                  [&](const cv::Mat& bgr, long long) { kept.push_back(bgr.clone()); });
    watch.report("pipeline without encoder (frames kept)", frames);
  }
  for (const auto& [backend, name] : kBackends) {
    const Stopwatch watch;
    VideoEncoder encoder(stem, cv::Size(width, height), 30, VideoCodec::kH264, backend);
    for (const auto& frame : kept) encoder.write(frame);
    encoder.finish();
    watch.report(("encoder alone, same frames, " + std::string(name)).c_str(), frames);
  }
}

}  // namespace

int main(int argc, char** argv) {
  const long long frames = argc > 1 ? std::atoll(argv[1]) : 240;
  if (frames < 2) {
    std::fprintf(stderr, "usage: bench_render [FRAMES >= 2]\n");
    return 2;
  }
  try {
    const EglContext context = EglContext::open(-1);
    std::printf("device: %s\ncores: %ld\n", context.description().c_str(), sysconf(_SC_NPROCESSORS_ONLN));
    const cot::Trajectory trajectory = cot::test::box_team_trajectory(601, 200.0);
    const auto dir = std::filesystem::temp_directory_path() / ("cotransport-bench-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    bench_size(context, trajectory, 1280, 720, frames, dir);
    bench_size(context, trajectory, 640, 480, frames, dir);
    std::filesystem::remove_all(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_render: %s\n", e.what());
    return 1;
  }
  return 0;
}
