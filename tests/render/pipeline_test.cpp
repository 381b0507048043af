// The frame pipeline under failure (a stage that throws stops every thread
// and the error reaches the caller) and end to end: a frame decoded from the
// video is the frame a single render at its time makes.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

#include "app/render/bounded_queue.h"
#include "app/render/frame_pipeline.h"
#include "app/render/joining_thread.h"
#include "app/render/look.h"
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

// The box team moved off its straight line by 1.5 m sin(3πs) along z at
// fraction s of the run: back on the line at s = 0, 1/3, 2/3 and 1.
Trajectory looping(Trajectory trajectory) {
  const double duration = trajectory.t.back() - trajectory.t.front();
  for (std::size_t k = 0; k < trajectory.t.size(); ++k) {
    const Vec3 off = 1.5 * std::sin(3.0 * M_PI * (trajectory.t[k] - trajectory.t.front()) / duration) * Vec3::UnitZ();
    trajectory.payload_position[k] += off;
    for (Vec3& robot : trajectory.robot_positions[k]) robot += off;
  }
  return trajectory;
}

TEST_F(PipelineTest, EachFrameIsExactlyASingleRenderAtItsTime) {
  // Through an unchanged camera the renderer draws and resolves only what
  // moved since the frame before (scene_renderer.h); anything it missed
  // would leave a trail of the team, or a piece of it or of the path
  // missing, in the frames after. The overview camera stays put, the follow
  // camera moves every frame. In 40 frames the team moves by less than its
  // size from one to the next; in 4 frames of the looping run it is on the
  // straight line in each, and the path drawn in between is far from it.
  // Without multisampling the drawn image is the one read back.
  // The robots push, in directions that turn as the team moves, so that
  // whatever the video draws of the forces moves too.
  Trajectory straight = test::box_team_trajectory();
  for (std::size_t k = 0; k < straight.t.size(); ++k)
    for (std::size_t i = 0; i < straight.robot_forces[k].size(); ++i) {
      const double angle = 0.3 * static_cast<double>(k) + static_cast<double>(i);
      straight.robot_forces[k][i] = Vec3(std::cos(angle), std::sin(angle), 0.5);
    }
  const Trajectory loops = looping(straight);
  struct Case {
    const Trajectory* trajectory;
    CameraMode camera;
    long long frames;
    int samples;
    const char* name;
  };
  for (const Case& c : {Case{&straight, CameraMode::kOverview, 40, 4, "overview, 40 frames"},
                        Case{&loops, CameraMode::kOverview, 4, 4, "overview, looping, 4 frames"},
                        Case{&straight, CameraMode::kFollow, 40, 4, "follow, 40 frames"},
                        Case{&straight, CameraMode::kOverview, 10, 1, "overview, 10 frames, no multisampling"}}) {
    const FrameSchedule schedule{c.frames, c.trajectory->t.front(), c.trajectory->t.back()};
    PipelineSettings settings = small_frames();
    settings.camera = c.camera;
    settings.samples = c.samples;
    settings.overlay = false;
    std::vector<cv::Mat> frames;
    render_frames(*context_, *c.trajectory, settings, schedule,
                  [&](const cv::Mat& bgr, long long) { frames.push_back(bgr.clone()); });
    ASSERT_EQ(static_cast<long long>(frames.size()), schedule.count);
    for (const long long k : {1LL, 2LL, c.frames / 2, c.frames - 1}) {
      cv::Mat single;
      render_frames(*context_, *c.trajectory, settings, FrameSchedule{1, schedule.time_of(k), schedule.time_of(k)},
                    [&](const cv::Mat& bgr, long long) { bgr.copyTo(single); });
      cv::Mat diff;
      cv::absdiff(frames[static_cast<std::size_t>(k)], single, diff);
      EXPECT_EQ(cv::countNonZero(diff.reshape(1)), 0)
          << "frame " << k << " (" << c.name << ") differs from a render of its time alone";
      // The corner is outside the scene, where only the clear colour goes.
      const Colour& background = look().background;
      const cv::Vec3b expected(static_cast<uchar>(std::lround(255 * background.z())),
                               static_cast<uchar>(std::lround(255 * background.y())),
                               static_cast<uchar>(std::lround(255 * background.x())));
      EXPECT_EQ(frames[static_cast<std::size_t>(k)].at<cv::Vec3b>(0, 0), expected)
          << "frame " << k << " (" << c.name << "): the corner is not the background";
    }
  }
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
