// The frame pipeline under failure (a stage that throws stops every thread
// and the error reaches the caller) and end to end: a frame decoded from the
// video is the frame a single render at its time makes.

#include <gtest/gtest.h>

#include <atomic>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "app/render/bounded_queue.h"
#include "app/render/frame_pipeline.h"
#include "app/render/joining_thread.h"
#include "app/render/render.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

TEST(JoiningThread, AThrowWhileItRunsStopsAndJoinsIt) {
  // Without the join this test ends in std::terminate, not in the catch.
  BoundedQueue<int> queue(1);
  std::atomic<bool> returned{false};
  try {
    const JoiningThread worker(
        [&] {
          while (queue.pop()) {
          }
          returned = true;
        },
        [&] { queue.close(); });
    queue.push(1);
    throw std::runtime_error("starting the next stage failed");
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "starting the next stage failed");
  }
  EXPECT_TRUE(returned) << "the thread was not stopped and joined";
}

using PipelineTest = test::EglTest;

PipelineSettings small_frames() {
  PipelineSettings settings;
  settings.width = 320;
  settings.height = 180;
  return settings;
}

TEST_F(PipelineTest, AConsumerThatThrowsStopsTheRunAndTheErrorReachesTheCaller) {
  const Trajectory trajectory = test::box_team_trajectory();
  const FrameSchedule schedule{200, trajectory.t.front(), trajectory.t.back()};
  std::vector<long long> consumed;
  try {
    render_frames(*context_, trajectory, small_frames(), schedule, [&](const cv::Mat&, long long index) {
      consumed.push_back(index);
      if (index == 5) throw std::runtime_error("encoder failed at frame 5");
    });
    FAIL() << "the consumer's error was lost";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "encoder failed at frame 5");
  }
  EXPECT_EQ(consumed, (std::vector<long long>{0, 1, 2, 3, 4, 5})) << "frames were consumed after the error";
}

TEST_F(PipelineTest, RunsAgainAfterAFailure) {
  // A failed run leaves no thread, buffer or context state behind that a
  // second run on the same context trips over.
  const Trajectory trajectory = test::box_team_trajectory();
  const FrameSchedule schedule{20, trajectory.t.front(), trajectory.t.back()};
  EXPECT_THROW(render_frames(*context_, trajectory, small_frames(), schedule,
                             [](const cv::Mat&, long long index) {
                               if (index == 0) throw std::runtime_error("first frame refused");
                             }),
               std::runtime_error);
  long long frames = 0;
  render_frames(*context_, trajectory, small_frames(), schedule, [&](const cv::Mat&, long long) { ++frames; });
  EXPECT_EQ(frames, 20);
}

// Per-channel absolute difference of two BGR images, after 2×2 averaging
// and with the mean difference of each channel taken out. yuv420p keeps
// colour at half resolution, so along a sharp colour edge single pixels
// differ by far more than the encoding's error; averaged over the 2×2 block
// the colour plane samples, they do not. And the decoder's YUV to RGB
// rounds differently from the encoder's RGB to YUV, which shifts every
// pixel by about 2 levels (the background comes back as 244, 245, 248 for
// 246, 247, 250): a shift of the whole image is not a wrong frame.
struct Difference {
  double mean = 0.0;
  double max = 0.0;
};
Difference difference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat small_a, small_b, signed_diff, diff;
  cv::resize(a, small_a, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::resize(b, small_b, cv::Size(), 0.5, 0.5, cv::INTER_AREA);
  cv::subtract(small_a, small_b, signed_diff, cv::noArray(), CV_16SC3);
  const cv::Scalar shift = cv::mean(signed_diff);
  cv::subtract(signed_diff, shift, signed_diff);
  diff = cv::abs(signed_diff);
  const cv::Scalar means = cv::mean(diff);
  double max = 0.0;
  cv::minMaxLoc(diff.reshape(1), nullptr, &max);
  return {(means[0] + means[1] + means[2]) / 3.0, max};
}

TEST_F(PipelineTest, DecodedFrameMatchesASingleRenderAtItsTime) {
  const test::ScratchDir dir;
  const Trajectory trajectory = test::box_team_trajectory();
  RenderOptions options;
  options.width = 640;
  options.height = 360;
  options.speed = 10.0;  // 20 s at 10x and 30 fps: 61 frames
  options.quiet = true;
  render_trajectory(trajectory, dir.path(), options);
  context_->make_current();  // render_trajectory made and dropped its own
  const FrameSchedule schedule = schedule_frames(trajectory.t.front(), trajectory.t.back(), options.fps, options.speed);
  ASSERT_EQ(schedule.count, 61);

  // Frame 10 is early in the move, where the team is fastest: its
  // neighbours look clearly different, so a frame off by one fails below.
  const long long k = 10;
  cv::VideoCapture video((dir.path() / "box-team.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(video.isOpened());
  std::vector<cv::Mat> decoded;
  for (cv::Mat frame; static_cast<long long>(decoded.size()) <= k + 2 && video.read(frame);)
    decoded.push_back(frame.clone());
  ASSERT_EQ(static_cast<long long>(decoded.size()), k + 3);

  const auto render_at = [&](double time) {
    cv::Mat single;
    PipelineSettings settings;
    settings.width = options.width;
    settings.height = options.height;
    render_frames(*context_, trajectory, settings, FrameSchedule{1, time, time},
                  [&](const cv::Mat& bgr, long long) { bgr.copyTo(single); });
    return single;
  };
  const cv::Mat expected = render_at(schedule.time_of(k));
  // H.264 at constant quality 23 loses a little everywhere and most along
  // edges and the overlay's text. Measured (levels of 255, after the 2×2
  // averaging and the colour shift taken out): this frame 0.78 mean and 92
  // max; its neighbours, a frame (3.3 cm of motion) away, 1.6 mean and 225
  // max. The bounds sit between the two.
  const Difference same = difference(decoded[k], expected);
  const double mean_bound = 1.2, max_bound = 160.0;
  EXPECT_LT(same.mean, mean_bound) << "frame " << k << " of the video is not the render at its time";
  EXPECT_LT(same.max, max_bound) << "frame " << k << " of the video is not the render at its time";
  for (const long long other : {k - 1, k + 1}) {
    const Difference neighbour = difference(decoded[other], expected);
    EXPECT_GT(neighbour.mean, mean_bound) << "frame " << other << " cannot be told from frame " << k;
    EXPECT_GT(neighbour.max, max_bound) << "frame " << other << " cannot be told from frame " << k;
  }
}

}  // namespace
}  // namespace cot::render
