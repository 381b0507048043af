// The command line, end to end: exit codes, messages, and what is (not)
// written.

#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

Result cotransport(const std::string& args) {
  const std::string command = std::string(COTRANSPORT_BINARY) + " " + args + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  std::array<char, 4096> buffer{};
  while (std::fgets(buffer.data(), buffer.size(), pipe)) output += buffer.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cotransport-cli-test-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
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

TEST_F(CliTest, HelpForEveryCommand) {
  EXPECT_EQ(cotransport("--help").exit_code, 0);
  for (const char* command : {"run", "verify"}) {
    const Result r = cotransport(std::string(command) + " --help");
    EXPECT_EQ(r.exit_code, 0) << command;
    EXPECT_NE(r.output.find("usage: cotransport " + std::string(command)), std::string::npos) << r.output;
  }
}

TEST_F(CliTest, UsageErrorsExitTwo) {
  EXPECT_EQ(cotransport("").exit_code, 2);
  EXPECT_EQ(cotransport("fly").exit_code, 2);
  EXPECT_EQ(cotransport("run").exit_code, 2);
  const Result r = cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " --colour red");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown option --colour"), std::string::npos) << r.output;
  EXPECT_EQ(cotransport("verify x.json --tolerance abc").exit_code, 2);
}

TEST_F(CliTest, RunWritesTheTrajectoryAndSummarizes) {
  const Result r = cotransport("run " + scenario("paper-2-box-4-asymmetric") + " --no-video --out " + dir_.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "paper-2-box-4-asymmetric.trajectory.json"));
  for (const char* line : {"final error", "theory", "settled         yes", "wall"})
    EXPECT_NE(r.output.find(line), std::string::npos) << line << " in\n" << r.output;
}

TEST_F(CliTest, BadScenarioExitsTwoWithOneLineAndWritesNothing) {
  const fs::path bad = write("bad.json", R"({"format": "cotransport.scenario/1", "name": "bad",
    "payload": {"shape": {"type": "sphere", "radius": 0.5}, "mass": -3, "position": [0,0,0]},
    "robot": {"mass": 1, "size": 0.3}, "robots": [{"position": [1,0,0]}],
    "controller": {"type": "pd", "kp": 1, "kd": 1}, "target": [0,0,0], "simulation": {"duration": 1}})");
  const fs::path out = dir_ / "out";
  // A good scenario before the bad one is not run either: all are checked first.
  const Result r = cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " " + bad.string() +
                               " --no-video --out " + out.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.output, "error: " + bad.string() + ": payload.mass: must be > 0, got -3\n");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, VerifyPassesTheShippedScenarios) {
  const Result r =
      cotransport("verify " + (fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "scenarios").string() + "/*.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("verify: all 9 scenarios passed"), std::string::npos) << r.output;
}

TEST_F(CliTest, VerifyFailsOnAWrongExpectation) {
  std::ifstream in(scenario("paper-3-box-6-asymmetric"));
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string key = "\"final_error_norm\": 0.033333333";
  text.replace(text.find(key), key.size(), "\"final_error_norm\": 0.05");
  // The mesh-free box scenario can move to another folder unchanged.
  const fs::path wrong = write("wrong.json", text);
  const Result r = cotransport("verify " + wrong.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("expect.final_error_norm failed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("verify: 1 of 1 scenarios failed"), std::string::npos) << r.output;
}

}  // namespace
