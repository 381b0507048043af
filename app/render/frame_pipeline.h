#pragma once
// Renders a scheduled sequence of frames with drawing, reading back and
// encoding overlapped on three threads:
//
//   calling thread:   sample the trajectory, draw, start the pixel read
//   readback thread:  wait for the read, map it, copy it out as BGR
//   output thread:    draw the overlay, hand the frame to the consumer
//
// Queues between them are bounded (a few frames), so memory does not grow
// with the length of the video. An error in any stage stops all three and
// is rethrown on the calling thread.

#include <functional>
#include <opencv2/core.hpp>
#include <optional>

#include "app/render/camera.h"
#include "app/render/egl_context.h"
#include "app/render/frame_schedule.h"
#include "app/render/overlay.h"
#include "app/trajectory/trajectory.h"

namespace cot::render {

struct PipelineSettings {
  int width = 1280;
  int height = 720;
  int samples = 4;
  CameraMode camera = CameraMode::kOverview;
  // Where the camera looks from (--view): at O at rest (overview) or at O
  // now (follow); unset, each mode frames the run itself.
  std::optional<CameraView> view;
  bool overlay = true;  // off for tests that look at the bare scene
  // Arrows and the inset's curve (with `overlay` only).
  OverlayOptions overlay_options;
  // Simulated seconds per second of video: a contact's ring lasts
  // look().contact_flash seconds of the video, whatever its speed (at the
  // default 10×, a flash of simulated time would be over within two frames).
  double speed = 1.0;
};

// Busy time of each stage, in seconds, waits excluded.
struct PipelineTimes {
  long long frames = 0;
  double total = 0.0;
  double draw = 0.0;
  double readback = 0.0;
  double output = 0.0;  // overlay plus the consumer (the encoder)
};

// Calls `consume(frame, index)` on the output thread for every frame of
// `schedule` in order; `frame` is BGR, valid only during the call.
// `context` must be current on the calling thread.
PipelineTimes render_frames(const EglContext& context, const Trajectory& trajectory, const PipelineSettings& settings,
                            const FrameSchedule& schedule,
                            const std::function<void(const cv::Mat& bgr, long long index)>& consume);

}  // namespace cot::render
