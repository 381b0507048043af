#include "app/render/frame_schedule.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace cot::render {
namespace {

TEST(FrameSchedule, DefaultSpeedPlaysTwoHundredSecondsInTwentySeconds) {
  const FrameSchedule s = schedule_frames(0.0, 200.0, 30, 10.0);
  EXPECT_EQ(s.count, 601);  // 20 s of video at 30 fps, plus the first frame
}

TEST(FrameSchedule, FirstAndLastFramesAreExactlyTheEnds) {
  // 0.1 has no exact binary form: the last frame must still be exactly t_last.
  const FrameSchedule s = schedule_frames(0.1, 73.3, 24, 3.7);
  EXPECT_EQ(s.time_of(0), 0.1);
  EXPECT_EQ(s.time_of(s.count - 1), 73.3);
  for (long long j = 1; j < s.count; ++j) ASSERT_LT(s.time_of(j - 1), s.time_of(j)) << "frame " << j;
}

TEST(FrameSchedule, CountRoundsToTheNearestFrame) {
  EXPECT_EQ(schedule_frames(0.0, 1.0, 30, 1.0).count, 31);
  EXPECT_EQ(schedule_frames(0.0, 1.01, 30, 1.0).count, 31);  // 30.3 frames of motion round to 30
  EXPECT_EQ(schedule_frames(0.0, 1.02, 30, 1.0).count, 32);  // 30.6 round to 31
  EXPECT_EQ(schedule_frames(5.0, 5.0, 30, 1.0).count, 1);    // a single state is one frame
}

TEST(FrameSchedule, RejectsBadRates) {
  EXPECT_THROW(schedule_frames(0.0, 1.0, 0, 1.0), std::invalid_argument);
  EXPECT_THROW(schedule_frames(0.0, 1.0, 30, 0.0), std::invalid_argument);
  EXPECT_THROW(schedule_frames(1.0, 0.0, 30, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace cot::render
