// `cotransport render` end to end: exit codes 0, 2 and 3, its files, and the
// site it brings up to date.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result cotransport(const std::string& args) {
  const std::string command = std::string(COTRANSPORT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe) != nullptr) output += buffer.data();
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

using RenderCommandTest = test::EglTest;

TEST_F(RenderCommandTest, RendersATrajectoryFileAndReportsFailures) {
  const test::ScratchDir dir;
  const std::string out = dir.path().string();
  const std::string scenario =
      std::string(COTRANSPORT_SOURCE_DIR) + "/assets/scenarios/paper-1-cylinder-4-symmetric.json";
  ASSERT_EQ(cotransport("run " + scenario + " --no-video --out " + out).exit_code, 0);
  const std::string trajectory = out + "/paper-1-cylinder-4-symmetric.trajectory.json";

  const Result ok = cotransport("render " + trajectory + " --size 160x90 --fps 5 --snapshot --quiet");
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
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
  EXPECT_EQ(cotransport("render").exit_code, 2);
  EXPECT_EQ(cotransport("render --help").exit_code, 0);
}

}  // namespace
}  // namespace cot::render
