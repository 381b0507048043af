#pragma once
// Shared helpers for the render tests: hand-made trajectories (no
// simulator), a fixture that skips when no EGL display opens (fails in CI),
// a scratch folder per test, and ffprobe.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "app/render/egl_context.h"
#include "app/trajectory/trajectory.h"
#include "tests/eigen_assertions.h"
#include "tests/render/box_team_trajectory.h"

namespace cot::test {

inline std::filesystem::path render_data_dir() { return COTRANSPORT_RENDER_TEST_DATA; }

// True where every test must run rather than skip: COTRANSPORT_REQUIRE_ALL_TESTS
// set to anything but "" or "0" (.ci/run sets it to 1).
inline bool all_tests_required() {
  const char* value = std::getenv("COTRANSPORT_REQUIRE_ALL_TESTS");
  return value != nullptr && std::string(value) != "" && std::string(value) != "0";
}

// Skips the current test because this machine lacks `missing`, or, where
// all tests are required, fails it: CI must never pass a test it did not run.
// Called from SetUp, either way the test body does not run.
inline void skip_for_missing(const std::string& missing) {
  if (all_tests_required()) {
    GTEST_FAIL() << missing << " (COTRANSPORT_REQUIRE_ALL_TESTS is set, so this test may not skip)";
  }
  GTEST_SKIP() << missing;
}

// Opens an EGL context for each test, or skips the test when this machine
// has no EGL display at all (a developer machine without Mesa).
class EglTest : public ::testing::Test {
 protected:
  void SetUp() override {
    try {
      context_.emplace(render::EglContext::open(-1));
    } catch (const render::EglUnavailableError& e) {
      skip_for_missing(std::string("no EGL display: ") + e.what());
    }
  }
  std::optional<render::EglContext> context_;
};

// An empty folder for one test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = std::filesystem::temp_directory_path() / ("cotransport-render-" + std::string(info->test_suite_name()) +
                                                      "-" + info->name() + "-" + std::to_string(::getpid()));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// Every entry of the folder, hidden ones included.
inline std::vector<std::string> folder_entries(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) names.push_back(entry.path().filename());
  std::sort(names.begin(), names.end());
  return names;
}

// The first video stream's fields as ffprobe prints them, frames counted by
// decoding (nb_read_frames). Empty when ffprobe cannot be run.
inline std::map<std::string, std::string> probe_video(const std::filesystem::path& file) {
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=codec_name,pix_fmt,width,height,nb_read_frames -of default=noprint_wrappers=1 '" +
      file.string() + "' 2>&1";
  std::map<std::string, std::string> fields;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return fields;
  char line[512];
  while (std::fgets(line, sizeof line, pipe) != nullptr) {
    std::string text(line);
    while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
    const auto eq = text.find('=');
    if (eq != std::string::npos) fields[text.substr(0, eq)] = text.substr(eq + 1);
  }
  ::pclose(pipe);
  return fields;
}

// The options x264 writes into the stream it encodes ("cabac=1 ref=1 ...
// subme=2 ... keyint=12 ..."), which tell its preset; empty when there are none.
inline std::string x264_options(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto start = bytes.find("options: ");
  if (start == std::string::npos) return "";
  const auto end = bytes.find('\0', start);
  return bytes.substr(start, end == std::string::npos ? std::string::npos : end - start);
}

}  // namespace cot::test
