// A failed or interrupted encode never leaves a truncated video under the
// target's name.

#include "app/render/video_encoder.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <optional>
#include <thread>

#include "app/render/render.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

TEST(VideoEncoder, DestroyedWithoutFinishLeavesNothing) {
  const test::ScratchDir dir;
  {
    VideoEncoder encoder(dir.path() / "clip", cv::Size(64, 48), 30, VideoCodec::kAuto);
    for (int i = 0; i < 5; ++i) encoder.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 40, 80, 160)));
    EXPECT_FALSE(test::folder_entries(dir.path()).empty()) << "the encoder should be writing a temporary file";
  }
  EXPECT_EQ(test::folder_entries(dir.path()), std::vector<std::string>{});
}

TEST(VideoEncoder, FinishPutsTheWholeFileInPlace) {
  const test::ScratchDir dir;
  VideoEncoder encoder(dir.path() / "clip", cv::Size(64, 48), 30, VideoCodec::kH264);
  for (int i = 0; i < 5; ++i) encoder.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 40, 80, 160)));
  EXPECT_EQ(encoder.finish(), dir.path() / "clip.mp4");
  EXPECT_EQ(test::folder_entries(dir.path()), std::vector<std::string>{"clip.mp4"});
  EXPECT_EQ(test::probe_video(dir.path() / "clip.mp4")["nb_read_frames"], "5");
}

// Writes five frames and checks the H.264 file they make; returns x264's
// options from it.
std::string x264_options_of_clip(VideoEncoder& encoder) {
  for (int i = 0; i < 5; ++i) encoder.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 40, 80, 160)));
  const auto video = encoder.finish();
  const auto probe = test::probe_video(video);
  EXPECT_EQ(probe.at("codec_name"), "h264");
  EXPECT_EQ(probe.at("pix_fmt"), "yuv420p");
  EXPECT_EQ(probe.at("nb_read_frames"), "5");
  return test::x264_options(video);
}

// x264's options, written into every stream it makes, tell how it
// encoded: through GStreamer at veryfast with the fastest sub-pixel search
// (subme=1; veryfast's own is 2) on one thread, the cheapest CPU per frame
// for a file about as small (docs/benchmarks.md); FFmpeg's medium at 7.
TEST(VideoEncoder, H264GoesThroughGStreamerAtVeryfastWhenItIsThere) {
  const test::ScratchDir dir;
  std::optional<VideoEncoder> encoder;
  try {
    encoder.emplace(dir.path() / "clip", cv::Size(64, 48), 30, VideoCodec::kH264, H264Backend::kGStreamer);
  } catch (const std::runtime_error& e) {
    GTEST_SKIP() << "GStreamer with x264enc (gstreamer1.0-plugins-ugly) is not installed: " << e.what();
  }
  EXPECT_EQ(encoder->backend_name(), "GStreamer x264enc");
  const std::string options = x264_options_of_clip(*encoder);
  EXPECT_NE(options.find(" subme=1 "), std::string::npos) << options;
  EXPECT_NE(options.find(" threads=1 "), std::string::npos) << options;
  EXPECT_NE(options.find(" me=hex "), std::string::npos) << options;  // veryfast's motion search
  EXPECT_NE(options.find(" crf=23.0 "), std::string::npos) << options;
  // The default picks it too.
  EXPECT_EQ(VideoEncoder(dir.path() / "other", cv::Size(64, 48), 30, VideoCodec::kAuto).backend_name(),
            "GStreamer x264enc");
}

TEST(VideoEncoder, FfmpegWritesTheSameKindOfFileAtMedium) {
  const test::ScratchDir dir;
  VideoEncoder encoder(dir.path() / "clip", cv::Size(64, 48), 30, VideoCodec::kH264, H264Backend::kFfmpeg);
  EXPECT_EQ(encoder.backend_name(), "FFmpeg");
  const std::string options = x264_options_of_clip(encoder);
  EXPECT_NE(options.find(" subme=7 "), std::string::npos) << options;
}

TEST(VideoEncoder, GStreamerTakesFolderNamesWithQuotesAndSpaces) {
  const test::ScratchDir dir;
  const auto folder = dir.path() / "a \"b\" \\ c ! d";
  std::filesystem::create_directories(folder);
  VideoEncoder encoder(folder / "clip", cv::Size(64, 48), 30, VideoCodec::kH264);
  for (int i = 0; i < 3; ++i) encoder.write(cv::Mat(48, 64, CV_8UC3, cv::Scalar(i * 40, 80, 160)));
  EXPECT_EQ(encoder.finish(), folder / "clip.mp4");
  EXPECT_EQ(test::folder_entries(folder), std::vector<std::string>{"clip.mp4"});
}

TEST(VideoEncoder, RejectsOddSizesAndWrongFrames) {
  const test::ScratchDir dir;
  EXPECT_THROW(VideoEncoder(dir.path() / "clip", cv::Size(63, 48), 30, VideoCodec::kAuto), std::invalid_argument);
  VideoEncoder encoder(dir.path() / "clip", cv::Size(64, 48), 30, VideoCodec::kAuto);
  EXPECT_THROW(encoder.write(cv::Mat(48, 64, CV_8UC4)), std::invalid_argument);
  EXPECT_THROW(encoder.write(cv::Mat(40, 64, CV_8UC3)), std::invalid_argument);
}

using FailedRenderTest = test::EglTest;

TEST_F(FailedRenderTest, ErrorAfterTheEncoderOpenedLeavesNoFile) {
  const test::ScratchDir dir;
  Trajectory trajectory = test::box_team_trajectory();
  // A mesh with a bad index fails when the scene is built, after the
  // encoder has opened its file.
  PayloadPart broken;
  broken.kind = PayloadPart::Kind::kMesh;
  broken.vertices = {Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()};
  broken.triangles = {{0, 1, 7}};
  trajectory.geometry.payload_parts.push_back(broken);
  RenderOptions options;
  options.width = 64;
  options.height = 48;
  options.quiet = true;
  EXPECT_THROW(render_trajectory(trajectory, dir.path(), options), std::invalid_argument);
  EXPECT_EQ(test::folder_entries(dir.path()), std::vector<std::string>{});
}

// A process killed mid-encode (no destructor runs) leaves only a hidden
// temporary file, never box-team.mp4. The render runs in a fresh process
// that kills itself once its encoder is writing.
TEST_F(FailedRenderTest, CrashMidEncodeLeavesNoVideo) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  // The child process runs this test again from the top, so the parent
  // hands it the folder through the environment.
  const char* const kFolderVariable = "COTRANSPORT_CRASH_TEST_FOLDER";
  const char* inherited = std::getenv(kFolderVariable);
  std::optional<test::ScratchDir> dir;
  if (inherited == nullptr) {
    dir.emplace();
    ::setenv(kFolderVariable, dir->path().c_str(), 1);
  }
  const std::filesystem::path folder = inherited != nullptr ? inherited : dir->path();
  EXPECT_EXIT(
      {
        std::thread([folder] {
          // Wait for the encoder's hidden file, then let it write a while.
          while (test::folder_entries(folder).empty()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
          std::this_thread::sleep_for(std::chrono::milliseconds(300));
          std::raise(SIGKILL);
        }).detach();
        RenderOptions options;
        options.width = 64;
        options.height = 48;
        options.quiet = true;
        options.speed = 0.02;  // 20 s at 0.02× and 30 fps: 30 000 frames, far longer than the wait
        render_trajectory(test::box_team_trajectory(), folder, options);
        std::_Exit(0);
      },
      ::testing::KilledBySignal(SIGKILL), "");
  ::unsetenv(kFolderVariable);
  ASSERT_FALSE(test::folder_entries(folder).empty()) << "the killed render should have left its hidden file";
  for (const auto& name : test::folder_entries(folder)) {
    EXPECT_EQ(name[0], '.') << "visible file left by a crashed render: " << name;
    EXPECT_EQ(name.find("box-team.mp4"), std::string::npos);
  }
}

}  // namespace
}  // namespace cot::render
