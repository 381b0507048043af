// `cotransport render` end to end: exit codes 0, 2 and 3, its files, and the
// site it brings up to date.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

// `environment`: "NAME=value ..." put before the command.
Result cotransport_with_environment(const std::string& environment, const std::string& args) {
  const std::string command = environment + " " + std::string(COTRANSPORT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

Result cotransport(const std::string& args) { return cotransport_with_environment("", args); }

using RenderCommandTest = test::EglTest;

// Runs paper-1 into `dir` with no video; returns its trajectory file.
std::string run_paper_1(const test::ScratchDir& dir) {
  const std::string scenario =
      std::string(COTRANSPORT_SOURCE_DIR) + "/assets/scenarios/paper-1-cylinder-4-symmetric.json";
  const Result run = cotransport("run " + scenario + " --no-video --out " + dir.path().string());
  EXPECT_EQ(run.exit_code, 0) << run.output;
  return (dir.path() / "paper-1-cylinder-4-symmetric.trajectory.json").string();
}

TEST_F(RenderCommandTest, RendersATrajectoryFileAndReportsFailures) {
  const test::ScratchDir dir;
  const std::string out = dir.path().string();
  const std::string trajectory = run_paper_1(dir);

  const Result ok = cotransport("render " + trajectory + " --size 160x90 --fps 5 --snapshot --quiet");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_EQ(ok.output.find("moov atom"), std::string::npos) << "libav's notes reach the user: " << ok.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "paper-1-cylinder-4-symmetric.mp4")) << ok.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "paper-1-cylinder-4-symmetric.png")) << ok.output;
  // The folder's site (written by `run`) now passes the new video's schedule to the viewer.
  const auto run = nlohmann::json::parse(std::ifstream(dir.path() / "runs.json"))["runs"][0];
  EXPECT_EQ(run["video"], "paper-1-cylinder-4-symmetric.mp4");
  EXPECT_EQ(run["video_schedule"]["fps"], 5);
  EXPECT_EQ(run["video_schedule"]["width"], 160);
  EXPECT_EQ(run["video_schedule"]["last_time"], 120.0);

  // Rendering fails (exit 3) with the explanation; nothing half-written.
  const Result no_device = cotransport("render " + trajectory + " --size 160x90 --egl-device 99 --out " + out + "/x");
  EXPECT_EQ(no_device.exit_code, 3) << no_device.output;
  EXPECT_NE(no_device.output.find("--no-video"), std::string::npos) << no_device.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x"));

  // Bad input and bad usage: exit 2.
  std::ofstream(dir.path() / "broken.trajectory.json") << "{\"format\": \"something else\"}";
  EXPECT_EQ(cotransport("render " + out + "/broken.trajectory.json").exit_code, 2);
  EXPECT_EQ(cotransport("render " + trajectory + " --size 161x90").exit_code, 2);
  // A video of more than 100 000 frames: 120 s at 1e-9x would be 3.6e12.
  const Result endless = cotransport("render " + trajectory + " --speed 1e-9 --out " + out + "/endless");
  EXPECT_EQ(endless.exit_code, 2) << endless.output;
  EXPECT_NE(endless.output.find("--speed 1e-09 and --fps 30 make a video of 3.6e+12 frames"), std::string::npos)
      << endless.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "endless"));
  EXPECT_EQ(cotransport("render").exit_code, 2);
  EXPECT_EQ(cotransport("render --help").exit_code, 0);
}

// --grip-arrows and --inset internal-force on a run (every run has loads),
// and on the same file with its load keys removed (a file from before
// loads): exit 2 naming the option, and nothing written.
TEST_F(RenderCommandTest, LoadOptionsDrawARunWithLoadsAndRefuseAFileWithout) {
  const test::ScratchDir dir;
  const std::string out = dir.path().string();
  const std::string trajectory = run_paper_1(dir);
  const std::string options = " --no-video --snapshot --size 320x180 --quiet --grip-arrows --inset internal-force";
  const Result ok = cotransport("render " + trajectory + options + " --out " + out + "/with");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "with" / "paper-1-cylinder-4-symmetric.png")) << ok.output;

  auto doc = nlohmann::json::parse(std::ifstream(trajectory));
  doc["summary"].erase("loads");
  for (const char* key : {"grip_forces", "grip_moments", "internal_force"}) doc["frames"].erase(key);
  std::filesystem::create_directories(dir.path() / "old");
  std::ofstream(dir.path() / "old" / "paper-1-cylinder-4-symmetric.trajectory.json") << doc.dump();
  const Result refused = cotransport("render " + out + "/old/paper-1-cylinder-4-symmetric.trajectory.json" + options +
                                     " --out " + out + "/refused");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find("--grip-arrows needs gripper loads"), std::string::npos) << refused.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "refused"));
}

// The figure options end to end: vector plots of a fault run with the fault
// marked and the active robots' prediction named; a clean snapshot from a
// chosen view; a bad view refused (exit 2 naming the option and the value)
// before anything is written.
TEST_F(RenderCommandTest, FigureOptionsWriteVectorPlotsAndACleanSnapshot) {
  const test::ScratchDir dir;
  const std::string out = dir.path().string();
  const std::string scenario = std::string(COTRANSPORT_SOURCE_DIR) + "/assets/scenarios/astrobee-3-box-6-fault.json";
  const Result run = cotransport("run " + scenario + " --no-video --plots --plot-format svg --quiet --out " + out);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string name = "astrobee-3-box-6-fault";
  EXPECT_FALSE(std::filesystem::exists(dir.path() / (name + ".error.png")));
  std::ifstream in(dir.path() / (name + ".error.svg"));
  const std::string svg((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(svg.find("predicted |e_o*| = |rho_A|/|A|"), std::string::npos);
  EXPECT_NE(svg.find(" off at "), std::string::npos);
  for (const char* kind : {"internal-force", "grip-force", "thrust-5"})
    EXPECT_TRUE(std::filesystem::exists(dir.path() / (name + "." + kind + ".svg"))) << kind;

  const std::string trajectory = out + "/" + name + ".trajectory.json";
  const Result figure =
      cotransport("render " + trajectory +
                  " --no-video --snapshot --no-overlay --view 30,20,8 --size 320x180 --quiet --out " + out + "/figure");
  EXPECT_EQ(figure.exit_code, 0) << figure.output;
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "figure" / (name + ".png"))) << figure.output;

  const Result bad =
      cotransport("render " + trajectory + " --no-video --snapshot --view 30,95,8 --out " + out + "/bad");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--view"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("'30,95,8'"), std::string::npos) << bad.output;
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "bad"));
}

// Without GStreamer's x264enc (here: GStreamer finds no plugins at all) the
// video still comes, from OpenCV's FFmpeg writer, with nothing on stderr
// about the missing plugin.
TEST_F(RenderCommandTest, FallsBackToFfmpegWithoutGStreamer) {
  const test::ScratchDir dir;
  const std::string out = dir.path().string();
  const std::string trajectory = run_paper_1(dir);
  std::filesystem::create_directories(dir.path() / "no-plugins");
  const std::string no_plugins = (dir.path() / "no-plugins").string();
  const Result result = cotransport("render " + trajectory + " --size 160x90 --fps 5 --quiet --out " + out + "/video");
  EXPECT_EQ(result.exit_code, 0) << result.output;
  const Result fallback = cotransport_with_environment(
      "GST_PLUGIN_SYSTEM_PATH_1_0=" + no_plugins + " GST_PLUGIN_PATH_1_0=" + no_plugins +
          " GST_REGISTRY_1_0=" + no_plugins + "/registry.bin",
      "render " + trajectory + " --size 160x90 --fps 5 --quiet --out " + out + "/fallback");
  EXPECT_EQ(fallback.exit_code, 0) << fallback.output;
  EXPECT_EQ(fallback.output.rfind("paper-1-cylinder-4-symmetric:\n  video           H.264 in MP4, 61 frames in ", 0), 0)
      << fallback.output;
  const auto video = dir.path() / "fallback" / "paper-1-cylinder-4-symmetric.mp4";
  EXPECT_EQ(test::probe_video(video)["nb_read_frames"], "61");  // 120 s at 10x and 5 fps
  EXPECT_NE(test::x264_options(video).find(" subme=7 "), std::string::npos) << "not FFmpeg's x264 at medium";
  EXPECT_NE(test::x264_options(dir.path() / "video" / "paper-1-cylinder-4-symmetric.mp4").find(" subme=1 "),
            std::string::npos)
      << "with its plugins GStreamer should have encoded";
}

}  // namespace
}  // namespace cot::render
