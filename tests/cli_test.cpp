// The command line, end to end: exit codes, messages, and what is (not)
// written.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;
using cot::test::CliTest;
using cot::test::cotransport;
using cot::test::Result;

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
  // The loads as the file's summary has them (README, "Grip loads").
  for (const char* line : {"peak |F_i| = 0.818 N (robot 0, t = 0.000 s)", "internal force  peak 0.7642 N",
                           "final 0.7637 N; grasp full rank"})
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

// An obstacle through the body at t = 0 is bad input found before any run:
// the good scenario before it is not run either.
TEST_F(CliTest, AnObstacleOverlappingTheBodyExitsTwoAndWritesNothing) {
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(scenario("obstacle-wall-contact")));
  doc["obstacles"][0]["position"] = {0.5, 0.0, 0.0};
  const fs::path file = write("overlap.json", doc.dump());
  const fs::path out = dir_ / "out";
  const Result r = cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " " + file.string() +
                               " --no-video --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("error: " + file.string() + ": obstacles[0]: \"wall\" overlaps the body at t = 0"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// The probe's defect 3: kd = 1e5 on a 2 ms step makes the motion blow up;
// the run wrote -nan tokens into a file it then could not read back.
TEST_F(CliTest, ARunThatStopsBeingFiniteExitsTwoAndWritesNothing) {
  nlohmann::json doc = nlohmann::json::parse(std::ifstream(scenario("paper-2-box-4-asymmetric")));
  doc["controller"]["kd"] = 100000;
  doc["simulation"]["duration"] = 10;
  const fs::path file = write("blow-up.json", doc.dump());
  const fs::path out = dir_ / "out";
  const Result r = cotransport("run " + file.string() + " --no-video --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file.string() + ": the simulated state stopped being finite at t = "), std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(out / "paper-2-box-4-asymmetric.trajectory.json"));
  // The folder stays usable: a good run into it afterwards lists one run.
  const Result good =
      cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out " + out.string());
  EXPECT_EQ(good.exit_code, 0) << good.output;
  EXPECT_NE(good.output.find("site: 1 run listed"), std::string::npos) << good.output;
}

TEST_F(CliTest, VerifyPassesTheShippedScenarios) {
  const Result r =
      cotransport("verify " + (fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "scenarios").string() + "/*.json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("verify: all 13 scenarios passed"), std::string::npos) << r.output;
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

// The shared libraries a command loaded, as the dynamic loader reports them
// at run time (LD_DEBUG=libs: one "calling init" line per library).
std::string loaded_libraries(const std::string& args) {
  return cotransport(args + " 3>&1 1>/dev/null 2>&3 | grep 'calling init'", "LD_DEBUG=libs ").output;
}

bool loads_a_renderer_library(const std::string& loaded) {
  for (const char* library : {"libopencv", "libEGL", "libGL", "libavformat", "libavcodec", "cotransport-render"})
    if (loaded.find(library) != std::string::npos) return true;
  return false;
}

TEST_F(CliTest, CommandsThatDrawNothingLoadNoRenderer) {
  const std::string help = loaded_libraries("--help");
  ASSERT_NE(help.find("libstdc++"), std::string::npos) << "LD_DEBUG reported nothing:\n" << help;
  EXPECT_FALSE(loads_a_renderer_library(help)) << help;
  const std::string run =
      loaded_libraries("run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out " + dir_.string());
  EXPECT_FALSE(loads_a_renderer_library(run)) << run;
  EXPECT_TRUE(fs::exists(dir_ / "index.html"));
  // The check sees the renderer when it is loaded: plots need OpenCV, not EGL.
  const std::string plots = loaded_libraries(
      "render " + (dir_ / "paper-1-cylinder-4-symmetric.trajectory.json").string() + " --no-video --plots");
  EXPECT_TRUE(loads_a_renderer_library(plots)) << plots;
}

TEST_F(CliTest, VersionAndExitCodesInTheHelp) {
  const Result version = cotransport("--version");
  EXPECT_EQ(version.exit_code, 0);
  EXPECT_EQ(version.output.rfind("cotransport ", 0), 0u) << version.output;
  const Result help = cotransport("--help");
  for (const char* line : {"0  ok", "1  a check failed", "2  bad input or usage", "3  the environment"})
    EXPECT_NE(help.output.find(line), std::string::npos) << line;
}

TEST_F(CliTest, VerifyJsonGivesEachCheckWithItsNumbers) {
  const Result r = cotransport("verify --json " + scenario("paper-2-box-4-asymmetric") + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  EXPECT_EQ(doc["format"], "cotransport.verify/1");
  EXPECT_EQ(doc["passed"], true);
  const nlohmann::json& run = doc["scenarios"].at(0);
  EXPECT_EQ(run["name"], "paper-2-box-4-asymmetric");
  EXPECT_EQ(run["passed"], true);
  const nlohmann::json& theory = run["checks"].at(0);
  EXPECT_EQ(theory["name"], "theory");
  EXPECT_EQ(theory["passed"], true);
  EXPECT_EQ(theory["tolerance"], 1e-6);
  EXPECT_EQ(theory["value"], run["final_error_norm"]);
  EXPECT_EQ(theory["expected"], run["predicted_error_norm"]);
  for (const auto& check : run["checks"])
    for (const char* key : {"name", "passed", "value", "expected", "tolerance", "detail"})
      EXPECT_TRUE(check.contains(key)) << key << " in " << check.dump();
}

// The load checks of a scenario with load bounds (docs/loads.md): each
// robot's final grip force against its steady state, and the bounds.
TEST_F(CliTest, VerifyJsonGivesTheLoadChecks) {
  const Result r = cotransport("verify --json " + scenario("astrobee-2-box-4-limits") + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json doc = nlohmann::json::parse(r.output);
  const nlohmann::json& checks = doc["scenarios"].at(0)["checks"];
  const auto check = [&](const std::string& name) {
    for (const auto& c : checks)
      if (c["name"] == name) return c;
    ADD_FAILURE() << "no check " << name << " in " << checks.dump();
    return nlohmann::json();
  };
  const nlohmann::json steady = check("steady_state_grip_forces");
  EXPECT_EQ(steady["passed"], true);
  EXPECT_EQ(steady["expected"], 0.0);
  EXPECT_LT(steady["value"].get<double>(), steady["tolerance"].get<double>());
  const nlohmann::json grip = check("expect.max_grip_force");
  EXPECT_EQ(grip["expected"], 0.64);
  EXPECT_LE(grip["value"].get<double>(), 0.64);
  EXPECT_EQ(check("expect.max_internal_force")["expected"], 0.84);
}

// The probe's defect 12: the second run silently replaced the first.
TEST_F(CliTest, TwoScenariosOfOneNameAreBadInputNamingBoth) {
  std::ifstream in(scenario("paper-3-box-6-asymmetric"));
  const fs::path copy = write("copy.json", std::string(std::istreambuf_iterator<char>(in), {}));
  const fs::path out = dir_ / "out";
  const Result r = cotransport("run " + scenario("paper-3-box-6-asymmetric") + " " + copy.string() +
                               " --no-video --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(copy.string()), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(scenario("paper-3-box-6-asymmetric")), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

// The probe's defect 10: an output folder that cannot be written was exit 1 with no reason.
TEST_F(CliTest, AnOutputFolderThatCannotBeMadeExitsThreeWithTheReason) {
  const fs::path file = write("file", "not a folder");
  const Result r =
      cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out " + (file / "out").string());
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("Not a directory"), std::string::npos) << r.output;
}

class CliTrajectoryTest : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    const Result r = cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out " +
                                 (dir_ / "runs").string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    document_ = nlohmann::json::parse(std::ifstream(dir_ / "runs" / "paper-1-cylinder-4-symmetric.trajectory.json"));
  }
  // The run's file with one change, in a folder of its own.
  fs::path broken(const std::function<void(nlohmann::json&)>& change, const std::string& folder) const {
    nlohmann::json doc = document_;
    change(doc);
    fs::create_directories(dir_ / folder);
    const fs::path file = dir_ / folder / "broken.trajectory.json";
    std::ofstream(file) << doc.dump();
    return file;
  }
  nlohmann::json document_;
};

// The probe's defect 1: `render` took file names from the trajectory's name unchecked.
TEST_F(CliTrajectoryTest, RenderRefusesANameThatLeavesTheFolder) {
  for (const char* name : {"../../evil", "/tmp/cotransport-evil"}) {
    const fs::path file = broken([&](nlohmann::json& d) { d["name"] = name; }, "evil/a/b");
    const Result r =
        cotransport("render " + file.string() + " --no-video --plots --out " + (dir_ / "evil/a/b").string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(file.string() + ": name: must be 1 to 100 letters"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_ / "evil.position.png"));
  EXPECT_FALSE(fs::exists("/tmp/cotransport-evil.position.png"));
}

// The probe's defect 11: render and site accepted different files, and site
// left its viewer behind when it refused one. Now both read them with one
// reader: render refuses with exit 2 and the key path, site leaves the run
// out with the same message and lists the rest.
TEST_F(CliTrajectoryTest, RenderAndSiteReadTrajectoriesAlike) {
  const std::pair<std::function<void(nlohmann::json&)>, std::string> cases[] = {
      {[](nlohmann::json& d) { d["frames"]["t"][2] = d["frames"]["t"][1]; }, "frames.t[2]"},
      {[](nlohmann::json& d) { d["summary"]["robot_count"] = 7; }, "summary.robot_count"},
      {[](nlohmann::json& d) { d["frames"]["robot_forces"][1].erase(0); }, "frames.robot_forces[1]"},
      {[](nlohmann::json& d) {
         d["frames"]["payload_orientation"][0] = {0, 0, 0, 3};
       },
       "frames.payload_orientation[0]"},
      {[](nlohmann::json& d) { d["frames"]["count"] = 1e300; }, "frames.count"},
  };
  int i = 0;
  for (const auto& [change, key] : cases) {
    const std::string folder = "case-" + std::to_string(i++);
    const fs::path file = broken(change, folder);
    const Result render = cotransport("render " + file.string() + " --no-video --plots");
    EXPECT_EQ(render.exit_code, 2) << render.output;
    const std::string message = file.string() + ": " + key + ": ";
    EXPECT_NE(render.output.find(message), std::string::npos) << render.output;
    const Result site = cotransport("site " + (dir_ / folder).string());
    EXPECT_EQ(site.exit_code, 0) << site.output;
    EXPECT_NE(site.output.find("warning: site: left out " + message), std::string::npos) << site.output;
    EXPECT_NE(site.output.find("site: 0 runs listed"), std::string::npos) << site.output;
  }
}

TEST_F(CliTest, SiteOfNoFolderExitsTwoAndWritesNothing) {
  const fs::path file = write("file", "not a folder");
  const Result r = cotransport("site " + file.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

}  // namespace
