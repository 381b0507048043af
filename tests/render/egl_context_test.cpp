#include "app/render/egl_context.h"

#include <gtest/gtest-spi.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>

#include "app/render/gl.h"
#include "tests/render/render_test_support.h"

namespace cot::render {
namespace {

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// What every failure must tell the user: what was tried, and the fixes.
void expect_helpful(const std::string& message) {
  EXPECT_TRUE(contains(message, "Tried:")) << message;
  EXPECT_TRUE(contains(message, "/dev/dri")) << message;
  EXPECT_TRUE(contains(message, "10_nvidia.json")) << message;
  EXPECT_TRUE(contains(message, "--egl-device")) << message;
  EXPECT_TRUE(contains(message, "--no-video")) << message;
}

using EglContextTest = test::EglTest;

TEST_F(EglContextTest, OpensOpenGl33CoreWithNoSurface) {
  EXPECT_TRUE(contains(context_->description(), "GL_RENDERER")) << context_->description();
  GLint major = 0, minor = 0, profile = 0;
  glGetIntegerv(GL_MAJOR_VERSION, &major);
  glGetIntegerv(GL_MINOR_VERSION, &minor);
  glGetIntegerv(GL_CONTEXT_PROFILE_MASK, &profile);
  EXPECT_GE(major * 10 + minor, 33);
  EXPECT_TRUE(profile & GL_CONTEXT_CORE_PROFILE_BIT);
  if (contains(context_->description(), "llvmpipe")) {
    EXPECT_TRUE(context_->software());
  }
}

TEST_F(EglContextTest, SharedContextWorksOnAnotherThread) {
  const EglContext shared = context_->create_shared();
  std::string error;
  std::thread([&] {
    try {
      shared.make_current();
      if (glGetString(GL_RENDERER) == nullptr) error = "no renderer string";
      shared.release_current();
    } catch (const std::exception& e) {
      error = e.what();
    }
  }).join();
  EXPECT_EQ(error, "");
}

TEST(EglContextErrors, ImpossibleDeviceSaysWhatWasTriedAndHowToFixIt) {
  try {
    EglContext::open(999);
    FAIL() << "device 999 opened";
  } catch (const EglUnavailableError& e) {
    EXPECT_TRUE(contains(e.what(), "EGL device 999")) << e.what();
    expect_helpful(e.what());
  }
}

TEST(EglContextErrors, EnvironmentVariablePicksTheDevice) {
  ::setenv(kEglDeviceVariable, "999", 1);
  EXPECT_THROW(EglContext::open(-1), EglUnavailableError);
  ::setenv(kEglDeviceVariable, "first", 1);
  EXPECT_THROW(EglContext::open(-1), std::invalid_argument);
  ::unsetenv(kEglDeviceVariable);
}

// With no EGL vendor library at all, every display fails: run in a fresh
// process (libglvnd reads its vendor list once), which prints the message
// and exits 3 only if the message is the helpful one.
TEST(EglContextErrors, NoEglDriverGivesTheFullExplanation) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ::setenv("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/cotransport-test-vendor.json", 1);
        ::unsetenv(kEglDeviceVariable);
        try {
          EglContext::open(-1);
          std::cerr << "a context opened with no vendor library";
          std::_Exit(4);
        } catch (const EglUnavailableError& e) {
          const std::string message = e.what();
          std::cerr << message;
          const bool complete = contains(message, "Tried:") && contains(message, "EGL default display") &&
                                contains(message, "/dev/dri") && contains(message, "--no-video");
          std::_Exit(complete ? 3 : 5);
        }
      },
      ::testing::ExitedWithCode(3), "cannot open an OpenGL 3.3 core context through EGL");
}

// .ci/run sets COTRANSPORT_REQUIRE_ALL_TESTS=1: there, a machine without EGL
// fails the render tests instead of skipping them.
TEST(EglTestSkipPolicy, MissingEglFailsWhereAllTestsAreRequired) {
  const char* before = std::getenv("COTRANSPORT_REQUIRE_ALL_TESTS");
  const std::string saved = before ? before : "";
  ::setenv("COTRANSPORT_REQUIRE_ALL_TESTS", "1", 1);
  EXPECT_FATAL_FAILURE(test::skip_for_missing("no EGL display: made up"), "COTRANSPORT_REQUIRE_ALL_TESTS is set");
  ::setenv("COTRANSPORT_REQUIRE_ALL_TESTS", "0", 1);
  EXPECT_FALSE(test::all_tests_required());
  if (before)
    ::setenv("COTRANSPORT_REQUIRE_ALL_TESTS", saved.c_str(), 1);
  else
    ::unsetenv("COTRANSPORT_REQUIRE_ALL_TESTS");
}

}  // namespace
}  // namespace cot::render
