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

TEST(FrameSchedule, BoundsTheNumberOfFrames) {
  // Exactly the limit passes; one more frame, a speed of 1e-9 (6e12 frames)
  // or frames 1e6 s apart (3e6 frames at 10x) is bad input naming the options.
  const double longest = (kMaxVideoFrames - 1) / 30.0;
  EXPECT_EQ(schedule_frames(0.0, longest, 30, 1.0).count, kMaxVideoFrames);
  EXPECT_THROW(schedule_frames(0.0, longest + 1.0 / 30.0, 30, 1.0), InputError);
  EXPECT_THROW(schedule_frames(0.0, 1e6, 30, 10.0), InputError);
  try {
    schedule_frames(0.0, 200.0, 30, 1e-9);
    FAIL() << "a speed of 1e-9 was accepted";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(),
                 "--speed 1e-09 and --fps 30 make a video of 6e+12 frames from 200 s of trajectory; at most 100000 "
                 "frames are allowed: raise --speed or lower --fps");
  }
  EXPECT_THROW(schedule_frames(0.0, 1e300, 30, 1e-300), InputError);  // past any integer
}

}  // namespace
}  // namespace cot::render
