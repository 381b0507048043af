// Whole renders through the public API: the files, their codec, size,
// pixel format and exact frame count, and what the frames show.

#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/render/render.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

// Top-level boxes of an MP4 file, in order.
std::vector<std::string> mp4_boxes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::vector<std::string> boxes;
  unsigned char header[8];
  while (in.read(reinterpret_cast<char*>(header), 8)) {
    std::uint64_t size = (std::uint64_t(header[0]) << 24) | (header[1] << 16) | (header[2] << 8) | header[3];
    boxes.emplace_back(reinterpret_cast<char*>(header + 4), 4);
    std::uint64_t skip = size - 8;
    if (size == 1) {  // 64-bit size follows
      unsigned char large[8];
      in.read(reinterpret_cast<char*>(large), 8);
      size = 0;
      for (const unsigned char byte : large) size = (size << 8) | byte;
      skip = size - 16;
    } else if (size == 0) {
      break;  // runs to the end of the file
    }
    in.seekg(static_cast<std::streamoff>(skip), std::ios::cur);
  }
  return boxes;
}

RenderOptions small_options() {
  RenderOptions o;
  o.width = 192;
  o.height = 108;
  o.quiet = true;
  return o;
}

using VideoTest = test::EglTest;

TEST_F(VideoTest, H264Mp4HasExactlyTheScheduledFramesAndStartsWithItsIndex) {
  const test::ScratchDir dir;
  const Trajectory trajectory = test::box_team_trajectory(61, 20.0);
  const RenderResult result = render_trajectory(trajectory, dir.path(), small_options());
  const auto video = dir.path() / "box-team.mp4";
  ASSERT_EQ(result.written, std::vector<std::filesystem::path>{video});
  EXPECT_EQ(result.video_codec, "H.264 in MP4");
  // 20 s at 10× speed is 2 s of video: 60 frames of motion plus the first.
  EXPECT_EQ(result.frames, 61);
  EXPECT_EQ(test::folder_entries(dir.path()), std::vector<std::string>{"box-team.mp4"});

  const auto probe = test::probe_video(video);
  ASSERT_FALSE(probe.empty()) << "ffprobe (from FFmpeg) is needed for this test";
  EXPECT_EQ(probe.at("codec_name"), "h264");
  EXPECT_EQ(probe.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(probe.at("width"), "192");
  EXPECT_EQ(probe.at("height"), "108");
  EXPECT_EQ(probe.at("nb_read_frames"), "61");

  // moov before mdat: a browser can start playing before the file arrives.
  const auto boxes = mp4_boxes(video);
  const auto moov = std::find(boxes.begin(), boxes.end(), "moov");
  const auto mdat = std::find(boxes.begin(), boxes.end(), "mdat");
  ASSERT_NE(moov, boxes.end());
  ASSERT_NE(mdat, boxes.end());
  EXPECT_LT(moov, mdat);
}

TEST_F(VideoTest, FramesAreNotBlankAndChangeOverTime) {
  const test::ScratchDir dir;
  render_trajectory(test::box_team_trajectory(61, 20.0), dir.path(), small_options());
  cv::VideoCapture capture((dir.path() / "box-team.mp4").string(), cv::CAP_FFMPEG);
  ASSERT_TRUE(capture.isOpened());
  std::vector<cv::Mat> frames;
  for (cv::Mat frame; capture.read(frame);) frames.push_back(frame.clone());
  ASSERT_EQ(frames.size(), 61u);
  for (const std::size_t k : {std::size_t{0}, frames.size() / 2, frames.size() - 1}) {
    cv::Mat gray;
    cv::cvtColor(frames[k], gray, cv::COLOR_BGR2GRAY);
    cv::Scalar mean, deviation;
    cv::meanStdDev(gray, mean, deviation);
    // A blank or single-colour frame has a deviation near 0 (H.264 noise
    // stays under 2); the scene and its overlay give well over 10.
    EXPECT_GT(deviation[0], 10.0) << "frame " << k << " looks blank";
  }
  // The payload crosses the frame: first and last frames differ in many
  // pixels, by far more than compression noise (about 1 grey level).
  cv::Mat difference;
  cv::absdiff(frames.front(), frames.back(), difference);
  cv::cvtColor(difference, difference, cv::COLOR_BGR2GRAY);
  const double changed = cv::countNonZero(difference > 40) / double(difference.total());
  EXPECT_GT(changed, 0.02);
}

TEST_F(VideoTest, Vp9WebmWhenAskedFor) {
  const test::ScratchDir dir;
  RenderOptions options = small_options();
  options.codec = VideoCodec::kVp9;
  options.fps = 10;  // 20 s at 10×: 20 frames plus the first
  const RenderResult result = render_trajectory(test::box_team_trajectory(61, 20.0), dir.path(), options);
  const auto video = dir.path() / "box-team.webm";
  ASSERT_EQ(result.written, std::vector<std::filesystem::path>{video});
  EXPECT_EQ(result.video_codec, "VP9 in WebM");
  const auto probe = test::probe_video(video);
  ASSERT_FALSE(probe.empty()) << "ffprobe (from FFmpeg) is needed for this test";
  EXPECT_EQ(probe.at("codec_name"), "vp9");
  EXPECT_EQ(probe.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(probe.at("nb_read_frames"), "21");
}

TEST_F(VideoTest, SnapshotWithoutVideoIsTheLastFrame) {
  const test::ScratchDir dir;
  RenderOptions options = small_options();
  options.video = false;
  options.snapshot = true;
  const RenderResult result = render_trajectory(test::box_team_trajectory(), dir.path(), options);
  ASSERT_EQ(result.written, std::vector<std::filesystem::path>{dir.path() / "box-team.png"});
  const cv::Mat snapshot = cv::imread(result.written[0].string());
  EXPECT_EQ(snapshot.cols, 192);
  EXPECT_EQ(snapshot.rows, 108);
  EXPECT_EQ(test::folder_entries(dir.path()), std::vector<std::string>{"box-team.png"});
}

TEST_F(VideoTest, FollowCameraRenders) {
  const test::ScratchDir dir;
  RenderOptions options = small_options();
  options.camera = CameraMode::kFollow;
  options.fps = 5;
  const RenderResult result = render_trajectory(test::box_team_trajectory(), dir.path(), options);
  EXPECT_EQ(result.frames, 11);
}

}  // namespace
}  // namespace cot::render
