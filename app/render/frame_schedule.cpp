#include "app/render/frame_schedule.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cot::render {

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
  FrameSchedule schedule;
  schedule.first_time = first_time;
  schedule.last_time = last_time;
  schedule.count = std::llround((last_time - first_time) * fps / speed) + 1;
  return schedule;
}

}  // namespace cot::render
