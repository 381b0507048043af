#include "app/render/frame_schedule.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace cot::render {
namespace {

// Shortest round-trip form ("1e-09", "200", "6e+12").
std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", value);
  return text;
}

}  // namespace

double FrameSchedule::time_of(long long frame) const {
  if (count <= 1) return last_time;
  if (frame == count - 1) return last_time;  // exactly, not up to rounding
  return first_time + (last_time - first_time) * static_cast<double>(frame) / static_cast<double>(count - 1);
}

FrameSchedule schedule_frames(double first_time, double last_time, int fps, double speed) {
  if (fps <= 0) throw std::invalid_argument("frames per second must be positive, got " + std::to_string(fps));
  if (!(speed > 0.0)) throw std::invalid_argument("playback speed must be positive, got " + std::to_string(speed));
  if (!(last_time >= first_time))
    throw std::invalid_argument("trajectory ends (" + std::to_string(last_time) + " s) before it starts (" +
                                std::to_string(first_time) + " s)");
  // In double first: the count may be far past what a long long holds.
  const double intervals = std::round((last_time - first_time) * fps / speed);
  if (!(intervals < static_cast<double>(kMaxVideoFrames)))
    throw InputError("--speed " + number_text(speed) + " and --fps " + std::to_string(fps) + " make a video of " +
                     number_text(intervals + 1.0) + " frames from " + number_text(last_time - first_time) +
                     " s of trajectory; at most " + std::to_string(kMaxVideoFrames) +
                     " frames are allowed: raise --speed or lower --fps");
  FrameSchedule schedule;
  schedule.first_time = first_time;
  schedule.last_time = last_time;
  schedule.count = static_cast<long long>(intervals) + 1;
  return schedule;
}

}  // namespace cot::render
