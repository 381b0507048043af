// A law that crashes, exits or hangs ends its run, not the tool
// (docs/controllers.md, "When a law fails"): `run` and `verify` exit 3 with
// one line naming the file, the library, the robot, the simulated time and
// the signal or status, and write nothing; `--timeout` bounds a run's wall
// time.

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace cot::test {
namespace {

class LawFailureTest : public CliTest {
 protected:
  // paper-2's box and team under the hostile law (tests/plugins/test_plugin.c),
  // which misbehaves from t = 1 s on; 2 s in all.
  fs::path hostile_scenario(const std::string& mode) const {
    nlohmann::json doc = nlohmann::json::parse(std::ifstream(scenario("paper-2-box-4-asymmetric")));
    doc["controller"] = {{"type", "plugin"}, {"library", COTRANSPORT_TEST_PLUGIN}, {"params", {{"mode", mode}}}};
    doc["simulation"]["duration"] = 2.0;
    return write(mode + ".json", doc.dump());
  }
  // The failure's one line (the last of the output: verify's table header
  // comes first) names the file, the law, robot 0 (the first asked at
  // t = 1 s), the time and `how`.
  void expect_one_line_naming(const Result& r, const fs::path& file, const std::string& how) const {
    EXPECT_EQ(r.exit_code, 3) << r.output;
    ASSERT_FALSE(r.output.empty());
    const std::size_t start = r.output.rfind('\n', r.output.size() - 2);
    const std::string line = r.output.substr(start == std::string::npos ? 0 : start + 1);
    for (const std::string& part :
         {file.string(), std::string(COTRANSPORT_TEST_PLUGIN), std::string("robot 0's controller at t = 1 s"), how})
      EXPECT_NE(line.find(part), std::string::npos) << "'" << part << "' not in: " << line;
  }
};

TEST_F(LawFailureTest, RunOfALawThatCrashesOrExitsExitsThreeNamingItAndWritesNothing) {
  for (const auto& [mode, how] : {std::pair{"segfault", "died of SIGSEGV"}, std::pair{"abort", "died of SIGABRT"},
                                  std::pair{"exit", "exited with status 0"}}) {
    SCOPED_TRACE(mode);
    const fs::path file = hostile_scenario(mode);
    const fs::path out = dir_ / (std::string("out-") + mode);
    const Result r = cotransport("run " + file.string() + " --no-video --quiet --out " + out.string());
    expect_one_line_naming(r, file, how);
    EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "something was written into " << out;
  }
}

// The same law before it misbehaves (mode "pd") runs to the end in its worker
// and writes its files, as any run does.
TEST_F(LawFailureTest, RunOfAPluginLawThatBehavesWritesItsFilesFromItsWorker) {
  const fs::path file = hostile_scenario("pd");
  const fs::path out = dir_ / "out";
  const Result r = cotransport("run " + file.string() + " --no-video --quiet --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out / "paper-2-box-4-asymmetric.trajectory.json"));
  EXPECT_NE(r.output.find("site: 1 run"), std::string::npos) << r.output;
}

TEST_F(LawFailureTest, VerifyOfALawThatCrashesExitsThreeAndItsJsonSaysWhy) {
  const fs::path file = hostile_scenario("segfault");
  expect_one_line_naming(cotransport("verify " + file.string()), file, "died of SIGSEGV");
  const Result r = cotransport("verify --json " + file.string());
  EXPECT_EQ(r.exit_code, 3);
  // The document, then stderr's line.
  const std::size_t end = r.output.find("\n}\n");
  ASSERT_NE(end, std::string::npos) << r.output;
  const nlohmann::json document = nlohmann::json::parse(r.output.substr(0, end + 2));
  EXPECT_EQ(document["passed"], false);
  EXPECT_NE(document["error"].get<std::string>().find("died of SIGSEGV"), std::string::npos) << r.output;
}

// An endless loop is ended by --timeout: both sides of the limit, for run
// and verify (the good law's run takes about 0.1 s; 30 s is far above it).
TEST_F(LawFailureTest, TimeoutEndsALawThatHangsAndSparesOneThatFinishes) {
  const fs::path hangs = hostile_scenario("loop");
  for (const std::string command : {"run", "verify"}) {
    SCOPED_TRACE(command);
    const fs::path out = dir_ / ("out-" + command);
    const Result r = cotransport(command + " " + hangs.string() + " --timeout 1" +
                                 (command == "run" ? " --no-video --out " + out.string() : ""));
    expect_one_line_naming(r, hangs, "timed out after 1 s in robot 0's controller");
    EXPECT_FALSE(fs::exists(out / "paper-2-box-4-asymmetric.trajectory.json"));
  }
  const Result good = cotransport("run " + hostile_scenario("pd").string() + " --timeout 30 --no-video --out " +
                                  (dir_ / "good").string());
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_EQ(cotransport("run " + hangs.string() + " --timeout 0").exit_code, 2);
}

}  // namespace
}  // namespace cot::test
