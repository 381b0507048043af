#include "app/render/frame_pipeline.h"

#include <atomic>
#include <chrono>
#include <exception>
#include <mutex>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "app/render/bounded_queue.h"
#include "app/render/joining_thread.h"
#include "app/render/look.h"
#include "app/render/overlay.h"
#include "app/render/pixel_readback.h"
#include "app/render/scene_renderer.h"

namespace cot::render {
namespace {

// Pixel buffers in flight: enough that drawing never waits for a read that
// has just started, few enough to keep the latency and memory small.
constexpr int kPixelBuffers = 3;
// Finished frames waiting for the output thread.
constexpr std::size_t kFrameQueue = 3;

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

struct Drawn {
  long long index;
  int slot;
  SceneState state;
  Camera camera;
};

struct ReadBack {
  long long index;
  cv::Mat bgr;
  SceneState state;
  Camera camera;
};

// The first error of any stage; the others are consequences.
class FirstError {
 public:
  void capture() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::current_exception();
    failed_ = true;
  }
  bool failed() const { return failed_; }
  void rethrow() const {
    if (error_) std::rethrow_exception(error_);
  }

 private:
  std::mutex mutex_;
  std::exception_ptr error_;
  std::atomic<bool> failed_{false};
};

}  // namespace

PipelineTimes render_frames(const EglContext& context, const Trajectory& trajectory, const PipelineSettings& settings,
                            const FrameSchedule& schedule,
                            const std::function<void(const cv::Mat& bgr, long long index)>& consume) {
  const auto start = Clock::now();
  const double aspect = static_cast<double>(settings.width) / settings.height;
  SceneRenderer renderer(trajectory, settings.width, settings.height, settings.samples);
  const std::optional<Overlay> overlay =
      settings.overlay ? std::optional<Overlay>(std::in_place, trajectory, renderer.layout(),
                                                cv::Size(settings.width, settings.height), settings.overlay_options)
                       : std::nullopt;
  const double radius = team_radius(trajectory);
  const SceneLayout& layout = renderer.layout();
  // Marks: the target, the axis triad, and a moving target's reference path.
  std::vector<Vec3> marks = {trajectory.target, layout.axes_origin,
                             layout.axes_origin + layout.axes_length * Vec3::UnitZ()};
  marks.insert(marks.end(), trajectory.reference_position.begin(), trajectory.reference_position.end());
  Eigen::AlignedBox3d bounds;
  for (const Vec3& p : trajectory.payload_position) bounds.extend(p);
  for (const Vec3& p : marks) bounds.extend(p);
  const double scene_size = bounds.diagonal().norm() + 2.0 * radius;
  const auto camera_at = [&](const Vec3& payload) { return view_camera(*settings.view, payload, scene_size, aspect); };
  const Camera overview = settings.view ? camera_at(trajectory.payload_position.back())
                                        : overview_camera(trajectory.payload_position, radius, marks, aspect);
  EglContext reader_context = context.create_shared();
  PixelReadback readback(settings.width, settings.height, kPixelBuffers);

  BoundedQueue<int> free_slots(kPixelBuffers);
  for (int slot = 0; slot < kPixelBuffers; ++slot) free_slots.push(slot);
  BoundedQueue<Drawn> drawn(kPixelBuffers);
  BoundedQueue<ReadBack> read(kFrameQueue);
  // BGR images recycled between the readback and output threads.
  BoundedQueue<cv::Mat> free_images(kFrameQueue + 2);
  for (std::size_t i = 0; i < kFrameQueue + 2; ++i) free_images.push(cv::Mat(settings.height, settings.width, CV_8UC3));

  FirstError error;
  PipelineTimes times;
  const auto stop_all = [&] {
    free_slots.close();
    drawn.close();
    read.close();
    free_images.close();
  };

  JoiningThread reader(
      [&] {
        try {
          reader_context.make_current();
          while (auto job = drawn.pop()) {
            auto image = free_images.pop();
            if (!image) break;
            const auto busy = Clock::now();
            readback.finish(job->slot, [&](const cv::Mat& rgba) { cv::cvtColor(rgba, *image, cv::COLOR_RGBA2BGR); });
            times.readback += seconds_since(busy);
            free_slots.push(job->slot);
            if (!read.push({job->index, std::move(*image), std::move(job->state), job->camera})) break;
          }
          reader_context.release_current();
        } catch (...) {
          reader_context.release_current();
          error.capture();
          stop_all();
        }
      },
      stop_all);

  JoiningThread output(
      [&] {
        try {
          while (auto frame = read.pop()) {
            const auto busy = Clock::now();
            if (overlay) overlay->draw(frame->bgr, frame->state, frame->camera);
            consume(frame->bgr, frame->index);
            times.output += seconds_since(busy);
            free_images.push(std::move(frame->bgr));
          }
        } catch (...) {
          error.capture();
          stop_all();
        }
      },
      stop_all);

  try {
    for (long long index = 0; index < schedule.count && !error.failed(); ++index) {
      const auto slot = free_slots.pop();
      if (!slot) break;
      const auto busy = Clock::now();
      SceneState state = sample_scene(trajectory, schedule.time_of(index));
      state.contacts = contact_marks(trajectory, state.time, look().contact_flash * settings.speed);
      const Camera camera = settings.camera != CameraMode::kFollow ? overview
                            : settings.view                        ? camera_at(state.p_WO)
                                                                   : follow_camera(state, radius, aspect);
      renderer.draw(state, camera);
      readback.start(*slot);
      times.draw += seconds_since(busy);
      if (!drawn.push({index, *slot, std::move(state), camera})) break;
    }
  } catch (...) {
    error.capture();
    stop_all();
  }
  drawn.close();
  reader.join();
  read.close();
  output.join();
  error.rethrow();
  times.frames = schedule.count;
  times.total = seconds_since(start);
  return times;
}

}  // namespace cot::render
