#pragma once
// Which simulated time each video frame shows. Frames are counted, never
// accumulated from a float time step: frame j shows
// t_first + j·(t_last − t_first)/(count − 1), so the first and last frames are
// the trajectory's first and last states, and a video always has exactly
// `count` frames.

#include "app/common/json_node.h"

namespace cot::render {

// The most frames one video may have: an hour at 30 frames/s is 108 000, and
// a hundred thousand frames take about half an hour to render on two cores.
// More is a mistyped --speed or --fps (or frames 1e6 s apart), not a video.
inline constexpr long long kMaxVideoFrames = 100'000;

struct FrameSchedule {
  long long count = 1;
  double first_time = 0.0;
  double last_time = 0.0;

  double time_of(long long frame) const;
};

// count = round((t_last − t_first) · fps / speed) + 1, so that the video
// lasts (t_last − t_first)/speed seconds to within half a frame.
// @throws std::invalid_argument for fps ≤ 0, speed ≤ 0 or t_last < t_first;
// InputError naming --speed and --fps for more than kMaxVideoFrames frames.
FrameSchedule schedule_frames(double first_time, double last_time, int fps, double speed);

}  // namespace cot::render
