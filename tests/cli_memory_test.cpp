// What reading a large trajectory costs (the probe's defect 4: about 20
// bytes of memory per byte of file, and an 860 MB file ended in SIGABRT):
// measured on the command, in a process of its own, so that nothing else
// the tests hold is counted.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;
using cot::test::CliTest;
using cot::test::cotransport;
using cot::test::Result;
using cot::test::shell;

// The peak resident memory (bytes) of `cotransport args...` and its exit
// status, from the kernel's account of the finished child (wait4).
std::pair<double, int> peak_memory(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv = {const_cast<char*>(COTRANSPORT_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    ::execv(COTRANSPORT_BINARY, argv.data());
    ::_exit(127);
  }
  int status = 0;
  rusage usage{};
  ::wait4(pid, &status, 0, &usage);
  return {1024.0 * static_cast<double>(usage.ru_maxrss), WIFEXITED(status) ? WEXITSTATUS(status) : -1};
}

class CliMemoryTest : public CliTest {
 protected:
  // A run with a frame every physics step: a trajectory file of about 25 MB
  // (40,001 frames of 4 robots), and a short one of the same team.
  void SetUp() override {
    CliTest::SetUp();
    nlohmann::json doc = nlohmann::json::parse(std::ifstream(scenario("paper-2-box-4-asymmetric")));
    for (const auto& [name, duration] : {std::pair<const char*, double>{"large", 80.0}, {"small", 1.0}}) {
      doc["name"] = name;
      doc["simulation"] = {{"duration", duration}, {"timestep", 0.002}, {"output_rate", 500.0}};
      const fs::path file = write(std::string(name) + ".json", doc.dump());
      const Result r = cotransport("run " + file.string() + " --no-video --out " + (dir_ / "runs").string());
      ASSERT_EQ(r.exit_code, 0) << r.output;
    }
    large_ = dir_ / "runs" / "large.trajectory.json";
    small_ = dir_ / "runs" / "small.trajectory.json";
  }

  // Memory per byte of `file` that `export --csv` of it takes above the
  // short run's export, and the export's exit status.
  std::pair<double, int> export_bytes_per_byte(const fs::path& file) const {
    const auto [baseline, small_status] =
        peak_memory({"export", small_.string(), "--csv", "--out", (dir_ / "a").string()});
    EXPECT_EQ(small_status, 0);
    const auto [peak, status] = peak_memory({"export", file.string(), "--csv", "--out", (dir_ / "b").string()});
    return {(peak - baseline) / static_cast<double>(fs::file_size(file)), status};
  }

  fs::path large_, small_;
};

// Read in about the file's size: the trajectory it holds and its header,
// never the whole document. The bound, twice the file, leaves room for the
// heap's own growth; the whole document took more than 5 times the file.
TEST_F(CliMemoryTest, ATrajectoryIsReadInABoundedMultipleOfItsSize) {
  ASSERT_GT(fs::file_size(large_), 20e6);
  const auto [per_byte, status] = export_bytes_per_byte(large_);
  ASSERT_EQ(status, 0);
  EXPECT_LT(per_byte, 2.0) << per_byte << " bytes of memory per byte";
}

// Whatever key holds the bulk, reading stays within about 4 bytes per byte
// (docs/trajectory-format.md): here a top-level `reference` of 700,000
// waypoints (about 25 MB) on the short run, which the whole document built
// at 8 to 15 bytes per byte. The reader refuses it, naming where it stopped.
TEST_F(CliMemoryTest, BulkOutsideTheFramesIsReadInTheSameBound) {
  nlohmann::ordered_json document = nlohmann::ordered_json::parse(std::ifstream(small_));
  nlohmann::ordered_json waypoints = nlohmann::ordered_json::array();
  for (int k = 0; k < 700000; ++k) waypoints.push_back({{"time", k}, {"position", {0, 0, 0}}});
  document["reference"] = {{"interpolation", "linear"}, {"waypoints", std::move(waypoints)}};
  const fs::path bulky = write("bulky.trajectory.json", document.dump());
  document = nullptr;
  ASSERT_GT(fs::file_size(bulky), 20e6);
  const auto [per_byte, status] = export_bytes_per_byte(bulky);
  EXPECT_EQ(status, 2);
  EXPECT_LT(per_byte, 4.0) << per_byte << " bytes of memory per byte";
  const Result r = cotransport("export " + bulky.string() + " --csv --out " + (dir_ / "b").string());
  EXPECT_NE(r.output.find("reference.waypoints["), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("values outside its streamed arrays"), std::string::npos) << r.output;
}

// `cotransport args` with at most `mib` MiB of address space.
Result within(long mib, const std::string& args) {
  return shell("ulimit -v " + std::to_string(mib * 1024) + "; " + COTRANSPORT_BINARY + " " + args);
}

// The least address space (MiB, to 8) that `args` needs here to exit 0.
long least_memory(const std::string& args) {
  long low = 8, high = 4096;  // fails at low, succeeds at high
  EXPECT_EQ(within(high, args).exit_code, 0);
  while (high - low > 8) {
    const long middle = (low + high) / 2;
    (within(middle, args).exit_code == 0 ? high : low) = middle;
  }
  return high;
}

// Memory running out while reading is an internal failure, exit 3 with a
// message, never a signal (std::bad_alloc thrown during unwinding was SIGABRT).
TEST_F(CliMemoryTest, RunningOutOfMemoryExitsThree) {
  const auto export_within = [&](long mib, const fs::path& file) {
    return within(mib, "export " + file.string() + " --csv --out " + (dir_ / "c").string());
  };
  // The least the small file's export needs ...
  const long high = least_memory("export " + small_.string() + " --csv --out " + (dir_ / "c").string());
  // ... and with a fifth of the large file's size more, the large one cannot be read.
  const long extra = static_cast<long>(fs::file_size(large_) / 5 / (1 << 20));
  const Result r = export_within(high + extra, large_);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("cotransport export: out of memory"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "c" / "large.csv"));
}

// Wherever a run runs out (the simulation, Bullet's pools, the file, the
// site), it exits 3: Bullet wrote through the null pointer malloc gave it
// (SIGSEGV).
TEST_F(CliMemoryTest, ARunOutOfMemoryExitsThreeWherever) {
  const std::string args = "run " + (dir_ / "small.json").string() + " --no-video --out " + (dir_ / "d").string();
  const long least = least_memory(args);
  for (long mib = 8; mib < least; mib += 2) {
    const Result r = within(mib, args);
    // 127: too little to start the program at all. 0 too: what a run reserves
    // varies from run to run (the search's limit is one run's), so some
    // smaller limits still suffice; what must never come is a signal.
    EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 3 || r.exit_code == 127)
        << mib << " MiB: exit " << r.exit_code << ": " << r.output;
  }
}

}  // namespace
