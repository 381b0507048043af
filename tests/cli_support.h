#pragma once
// The command line run as a user runs it, for the cli tests: its exit code
// and output, and a fixture with a folder of its own per test.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace cot::test {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

// Runs `command` in the shell; its stdout and stderr together.
inline Result shell(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

// `environment` is put before the command, e.g. "LD_DEBUG=libs ".
inline Result cotransport(const std::string& args, const std::string& environment = "") {
  return shell(environment + std::string(COTRANSPORT_BINARY) + " " + args);
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The process id too: two checkouts' tests running at once on one
    // machine (or a cli and a campaign test of one name) must not share it.
    dir_ = fs::temp_directory_path() /
           ("cotransport-cli-test-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string scenario(const std::string& name) const {
    return (fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "scenarios" / (name + ".json")).string();
  }
  fs::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  fs::path dir_;
};

}  // namespace cot::test
