// Whole renders through the public API: the files, their codec, size,
// pixel format and exact frame count, the sidecar that describes them, and
// what the frames show.

#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <iterator>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "app/render/render.h"
#include "app/trajectory/video_sidecar.h"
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

// When each frame is shown, in seconds from the start, as ffprobe reads them.
std::vector<double> frame_times(const std::filesystem::path& file) {
  const std::string command =
      "ffprobe -v error -select_streams v:0 -show_entries frame=best_effort_timestamp_time "
      "-of default=noprint_wrappers=1:nokey=1 '" +
      file.string() + "' 2>/dev/null";
  std::vector<double> times;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return times;
  for (double time; std::fscanf(pipe, "%lf", &time) == 1;) times.push_back(time);
  ::pclose(pipe);
  return times;
}

// Checks the sidecar against what ffprobe finds in the video and what was
// asked for: the viewer shows frame j at video time (j + 0.5)/fps, so frame
// j must start at j/fps.
void expect_sidecar_describes(const std::filesystem::path& video, const Trajectory& trajectory,
                              const RenderOptions& options) {
  const VideoSchedule sidecar = read_video_sidecar(video_sidecar_path(video.parent_path(), trajectory.name));
  const auto probe = test::probe_video(video);
  ASSERT_FALSE(probe.empty()) << "ffprobe (from FFmpeg) is needed for this test";
  EXPECT_EQ(sidecar.file, video.filename().string());
  EXPECT_EQ(sidecar.codec, probe.at("codec_name"));
  EXPECT_EQ(std::to_string(sidecar.width), probe.at("width"));
  EXPECT_EQ(std::to_string(sidecar.height), probe.at("height"));
  EXPECT_EQ(std::to_string(sidecar.frames), probe.at("nb_read_frames"));
  EXPECT_EQ(sidecar.fps, options.fps);
  EXPECT_EQ(sidecar.first_time, trajectory.t.front());
  EXPECT_EQ(sidecar.last_time, trajectory.t.back());
  const std::vector<double> times = frame_times(video);
  ASSERT_EQ(static_cast<long long>(times.size()), sidecar.frames);
  // 1 ms: the container's time base rounds each timestamp (ffprobe prints
  // them to the microsecond), and a frame off by one is a whole frame off
  // (33 ms at 30 fps), far outside it.
  for (std::size_t j = 0; j < times.size(); ++j)
    ASSERT_NEAR(times[j], static_cast<double>(j) / sidecar.fps, 1e-3) << "frame " << j;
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
  ASSERT_EQ(result.written, (std::vector<std::filesystem::path>{video, dir.path() / "box-team.video.json"}));
  EXPECT_EQ(result.video_codec, "H.264 in MP4");
  // 20 s at 10× speed is 2 s of video: 60 frames of motion plus the first.
  EXPECT_EQ(result.frames, 61);
  EXPECT_EQ(test::folder_entries(dir.path()), (std::vector<std::string>{"box-team.mp4", "box-team.video.json"}));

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

TEST_F(VideoTest, SidecarHoldsTheScheduleOfTheVideoBesideIt) {
  const test::ScratchDir dir;
  const Trajectory trajectory = test::box_team_trajectory(61, 20.0);
  const RenderOptions options = small_options();
  render_trajectory(trajectory, dir.path(), options);
  expect_sidecar_describes(dir.path() / "box-team.mp4", trajectory, options);

  // The same render gives the same bytes: no wall time, nothing of this machine.
  std::ifstream in(dir.path() / "box-team.video.json");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text,
            "{\n"
            "  \"format\": \"cotransport.video/1\",\n"
            "  \"file\": \"box-team.mp4\",\n"
            "  \"codec\": \"h264\",\n"
            "  \"width\": 192,\n"
            "  \"height\": 108,\n"
            "  \"fps\": 30,\n"
            "  \"frames\": 61,\n"
            "  \"first_time\": 0.0,\n"
            "  \"last_time\": 20.0\n"
            "}\n");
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
  const Trajectory trajectory = test::box_team_trajectory(61, 20.0);
  const RenderResult result = render_trajectory(trajectory, dir.path(), options);
  const auto video = dir.path() / "box-team.webm";
  ASSERT_EQ(result.written, (std::vector<std::filesystem::path>{video, dir.path() / "box-team.video.json"}));
  EXPECT_EQ(result.video_codec, "VP9 in WebM");
  const auto probe = test::probe_video(video);
  ASSERT_FALSE(probe.empty()) << "ffprobe (from FFmpeg) is needed for this test";
  EXPECT_EQ(probe.at("codec_name"), "vp9");
  EXPECT_EQ(probe.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(probe.at("nb_read_frames"), "21");
  expect_sidecar_describes(video, trajectory, options);
}

TEST_F(VideoTest, RenderingAgainReplacesTheSidecarWithTheNewSchedule) {
  const test::ScratchDir dir;
  const Trajectory trajectory = test::box_team_trajectory(61, 20.0);
  RenderOptions options = small_options();
  render_trajectory(trajectory, dir.path(), options);
  options.codec = VideoCodec::kVp9;
  options.fps = 10;
  render_trajectory(trajectory, dir.path(), options);
  // The old MP4 stays, but the sidecar now names the new video.
  const VideoSchedule sidecar = read_video_sidecar(dir.path() / "box-team.video.json");
  EXPECT_EQ(sidecar.file, "box-team.webm");
  EXPECT_EQ(sidecar.fps, 10);
  EXPECT_EQ(sidecar.frames, 21);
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
