// The command line, end to end: exit codes, messages, and what is (not)
// written.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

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

// Values a script's mistake gives: an unset variable ("--shard $TASK"), a
// number in another spelling, an option set twice. Each is a usage error
// of the parser (every command's options) or of the number readers.
TEST_F(CliTest, EmptyMisspelledAndRepeatedOptionValuesExitTwo) {
  const std::string plan = write("plan.json", "{}").string();
  const std::string out = (dir_ / "out").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"campaign " + plan + " --out " + out + " --shard ''", "--shard needs a value (K/M), got an empty one"},
      {"campaign " + plan + " --out " + out + " --jobs ''", "--jobs needs a value (J), got an empty one"},
      {"campaign " + plan + " --out " + out + " --shard=", "--shard needs a value (K/M), got an empty one"},
      {"verify x.json --tolerance ''", "--tolerance needs a value (METRES), got an empty one"},
      {"campaign " + plan + " --out ''", "--out needs a value (DIR), got an empty one"},
      {"campaign " + plan + " --out " + out + " --shard ' 1/2'", "--shard: must be K/M"},
      {"campaign " + plan + " --out " + out + " --shard +1/2", "--shard: must be K/M"},
      {"campaign " + plan + " --out " + out + " --shard 01/02", "--shard: must be K/M"},
      {"campaign " + plan + " --out " + out + " --shard 0/0x10", "--shard: must be K/M"},
      {"campaign " + plan + " --out " + out + " --jobs 0x10", "--jobs: must be a whole number"},
      {"campaign " + plan + " --out " + out + " --jobs +2", "--jobs: must be a whole number"},
      {"campaign " + plan + " --out " + out + " --jobs 02", "--jobs: must be a whole number"},
      {"verify x.json --tolerance 0x10", "--tolerance must be a number"},
      {"verify x.json --tolerance ' 0.1'", "--tolerance must be a number"},
      {"verify x.json --tolerance +0.1", "--tolerance must be a number"},
      {"campaign " + plan + " --out " + out + " --jobs 1 --jobs 2", "--jobs is given twice"},
      {"campaign " + plan + " --out " + out + " --quiet --quiet", "--quiet is given twice"},
      {"verify x.json --tolerance 1 --tolerance=2", "--tolerance is given twice"},
  };
  for (const auto& [args, expected] : cases) {
    const Result r = cotransport(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(expected), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(out));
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

// A plug-in that fails (docs/controllers.md, "Plug-ins"): bad input, exit 2,
// the message naming the scenario, the library, the robot and the
// plug-in's own words, and no file written, for a failure in create() (before
// the run) and in compute() (half way through it).
TEST_F(CliTest, AFailingPluginExitsTwoNamingLibraryRobotAndMessageAndWritesNothing) {
  for (const auto& [mode, words] :
       {std::pair{"create-fails", "asked to fail in create"}, std::pair{"compute-fails", "asked to fail in compute"}}) {
    SCOPED_TRACE(mode);
    nlohmann::json doc = nlohmann::json::parse(std::ifstream(scenario("paper-2-box-4-asymmetric")));
    doc["controller"] = {{"type", "plugin"}, {"library", COTRANSPORT_TEST_PLUGIN}, {"params", {{"mode", mode}}}};
    doc["simulation"]["duration"] = 1.0;
    const fs::path file = write("plugin.json", doc.dump());
    const fs::path out = dir_ / "out";
    const Result r = cotransport("run " + file.string() + " --no-video --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    for (const std::string& part :
         {file.string(), std::string(COTRANSPORT_TEST_PLUGIN), std::string("robot 0"), std::string(words)})
      EXPECT_NE(r.output.find(part), std::string::npos) << "'" << part << "' not in: " << r.output;
    EXPECT_TRUE(!fs::exists(out) || fs::is_empty(out)) << "something was written into " << out;
  }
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

// Each bad obstacle input of the spec through the command line: exit 2, one
// line naming the file and the key path, and nothing written.
TEST_F(CliTest, EachBadObstacleInputExitsTwoNamingItsKeyAndWritesNothing) {
  const nlohmann::json base = nlohmann::json::parse(std::ifstream(scenario("obstacle-wall-contact")));
  const std::pair<std::function<void(nlohmann::json&)>, std::string> cases[] = {
      {[](nlohmann::json& d) { d["obstacles"].push_back(d["obstacles"][0]); }, "obstacles[1].name"},
      {[](nlohmann::json& d) {
         d["safety"] = {{"type", "barrier"}, {"clearance", 0.3}, {"rate", 1.0}};
       },
       "safety"},
      {[](nlohmann::json& d) { d["contact"]["restitution"] = 1.5; }, "contact.restitution"},
      {[](nlohmann::json& d) { d["contact"]["friction"] = -0.1; }, "contact.friction"},
      {[](nlohmann::json& d) {
         d["robot"]["sensing"] = {{"range", 0}};
       },
       "robot.sensing.range"},
      {[](nlohmann::json& d) {
         d["obstacles"][0]["shape"]["size"] = {0, 6, 6};
       },
       "obstacles[0].shape.size"},
  };
  for (const auto& [edit, key] : cases) {
    SCOPED_TRACE(key);
    nlohmann::json doc = base;
    edit(doc);
    const fs::path file = write("bad.json", doc.dump());
    const fs::path out = dir_ / "out";
    const Result r = cotransport("run " + file.string() + " --no-video --out " + out.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_EQ(r.output.rfind("error: " + file.string() + ": " + key, 0), 0u) << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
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
  // It leaves the world (±1e6 m) before its numbers overflow.
  EXPECT_NE(r.output.find(file.string() + ": the body left the world (±1e+06 m) at t = "), std::string::npos)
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
  EXPECT_NE(r.output.find("verify: all 17 scenarios passed"), std::string::npos) << r.output;
}

// The shipped plug-in scenario names the library the main build makes in
// build/my-pd/; here it names this build's, wherever that is.
TEST_F(CliTest, VerifyPassesTheShippedPluginScenario) {
  nlohmann::json doc = nlohmann::json::parse(
      std::ifstream(fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "scenarios" / "plugin" / "grip-sensing-my-pd.json"));
  ASSERT_TRUE(doc.contains("expect"));
  doc["controller"]["library"] = COTRANSPORT_MY_PD_PLUGIN;
  const Result r = cotransport("verify " + write("grip-sensing-my-pd.json", doc.dump()).string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("verify: all 1 scenarios passed"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(" none "), std::string::npos) << r.output;  // no theory: no e_o*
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
    for (const char* key : {"name", "passed", "value", "expected", "tolerance", "detail", "reason"})
      EXPECT_TRUE(check.contains(key)) << key << " in " << check.dump();
  EXPECT_TRUE(theory["reason"].is_null());  // it passed on its numbers
}

// A commanded turn: verify prints the final attitude error beside the row
// and --json holds it to pd-attitude's theory (0 rad) within the settle
// rule's angle band, 1e-3 rad.
TEST_F(CliTest, VerifyPrintsAndChecksTheFinalAttitudeError) {
  const Result table = cotransport("verify " + scenario("attitude-2-box-turn") + " 2>/dev/null");
  ASSERT_EQ(table.exit_code, 0) << table.output;
  EXPECT_NE(table.output.find("    attitude: final error 0.000133 rad, theory 0 rad\n"), std::string::npos)
      << table.output;
  const Result r = cotransport("verify --json " + scenario("attitude-2-box-turn") + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json run = nlohmann::json::parse(r.output)["scenarios"].at(0);
  EXPECT_NEAR(run["final_attitude_error"].get<double>(), 1.33e-4, 1e-6);
  EXPECT_EQ(run["predicted_attitude_error"], 0.0);
  bool checked = false;
  for (const auto& check : run["checks"])
    if (check["name"] == "theory.attitude") {
      checked = true;
      EXPECT_EQ(check["passed"], true);
      EXPECT_EQ(check["value"], run["final_attitude_error"]);
      EXPECT_EQ(check["tolerance"], 1e-3);
    }
  EXPECT_TRUE(checked) << r.output;
}

// The probe's item 21: on bad input (exit 2) stdout is still one
// cotransport.verify/1 document, its `error` what stderr says; and a run
// cut short of settling fails the equilibrium checks with the reason, even
// where the value is inside the tolerance.
TEST_F(CliTest, VerifyJsonIsADocumentOnBadInputAndSaysWhyAnUnsettledCheckFailed) {
  // stdout alone, into a file: the test's shell gives stdout and stderr together.
  const auto verify_json = [&](const fs::path& file, int exit_code) {
    const fs::path out = dir_ / "verify.json";
    const Result r = ::cot::test::shell("(" + std::string(COTRANSPORT_BINARY) + " verify --json " + file.string() +
                                        " > " + out.string() + ")");
    EXPECT_EQ(r.exit_code, exit_code) << r.output;
    return nlohmann::json::parse(std::ifstream(out));
  };
  const fs::path bad = write("bad.json", "{}");
  const nlohmann::json doc = verify_json(bad, 2);
  EXPECT_EQ(doc["format"], "cotransport.verify/1");
  EXPECT_EQ(doc["passed"], false);
  EXPECT_EQ(doc["error"], bad.string() + ": format: missing required key");
  EXPECT_TRUE(doc["scenarios"].empty());

  nlohmann::json short_run = nlohmann::json::parse(std::ifstream(scenario("paper-2-box-4-asymmetric")));
  short_run["simulation"]["duration"] = 5.0;
  short_run.erase("expect");
  const nlohmann::json cut_doc = verify_json(write("short.json", short_run.dump()), 1);
  EXPECT_FALSE(cut_doc.contains("error"));
  for (const auto& check : cut_doc["scenarios"].at(0)["checks"])
    if (check["name"] == "theory" || check["name"] == "steady_state_grip_forces") {
      EXPECT_EQ(check["passed"], false) << check.dump();
      EXPECT_EQ(check["reason"], "not_settled") << check.dump();
    }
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

// The probe's defect 19: `run --out FILE` and `--out ""` were exit 3, as if
// the disk had failed; they are usage errors, as they are for `export`.
TEST_F(CliTest, AnOutThatIsNotAFolderIsAUsageError) {
  const fs::path file = write("file", "not a folder");
  for (const std::string& command :
       {"run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out " + file.string(),
        "campaign " + write("plan.json", "{}").string() + " --out " + file.string()}) {
    const Result r = cotransport(command);
    EXPECT_EQ(r.exit_code, 2) << command << ": " << r.output;
    EXPECT_NE(r.output.find("--out " + file.string() + ": not a folder"), std::string::npos) << r.output;
  }
  const Result empty = cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out ''");
  EXPECT_EQ(empty.exit_code, 2) << empty.output;
  EXPECT_NE(empty.output.find("--out needs a value (DIR), got an empty one"), std::string::npos) << empty.output;
  std::ifstream in(file);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(in), {}), "not a folder");
}

// The probe's defect 20: a folder name with ESC or a newline was printed raw
// in the summary and the site line.
TEST_F(CliTest, FolderNamesArePrintedEscaped) {
  const fs::path out = dir_ / "runs\x1b[31m\nred";
  const Result r =
      cotransport("run " + scenario("paper-1-cylinder-4-symmetric") + " --no-video --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::is_directory(out));
  const std::string shown = (dir_ / "runs\\x1b[31m\\x0ared").string();
  EXPECT_NE(r.output.find("  trajectory      " + shown + "/paper-1-cylinder-4-symmetric.trajectory.json"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("site: 1 run listed in " + shown + "/index.html"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << r.output;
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

// The thrust table has limit and clipped columns only where a thrust limit
// is in force: without one, nothing is clipped and "0.0 %" said nothing.
TEST_F(CliTest, RunPrintsClippedColumnsOnlyWithAThrustLimit) {
  const Result fault = cotransport("run " + scenario("astrobee-3-box-6-fault") + " --no-video --out " + dir_.string());
  ASSERT_EQ(fault.exit_code, 0) << fault.output;
  ASSERT_NE(fault.output.find("  thrust          robot  peak |f|"), std::string::npos) << fault.output;
  EXPECT_EQ(fault.output.find("clipped"), std::string::npos) << fault.output;
  EXPECT_EQ(fault.output.find(" %"), std::string::npos) << fault.output;
  const Result limited =
      cotransport("run " + scenario("astrobee-2-box-4-noise-delay") + " --no-video --out " + dir_.string());
  ASSERT_EQ(limited.exit_code, 0) << limited.output;
  EXPECT_NE(limited.output.find("limit x, y, z (N)         clipped  impulse (N s)"), std::string::npos)
      << limited.output;
  EXPECT_NE(limited.output.find("clipped per axis (largest over robots): x "), std::string::npos) << limited.output;
  // With sensing noise, σ of |e_o| over the final window too.
  EXPECT_NE(limited.output.find("sd |e_o| = "), std::string::npos) << limited.output;
}

// --quiet leaves nothing on stderr but errors: not the run's own warnings,
// which every run repeats (a thrust limit that binds at kp = 1, one line per
// robot and axis; they stay in the summary), nor the site's about a file it
// leaves out.
TEST_F(CliTest, QuietSilencesWarningsToo) {
  nlohmann::json limits = nlohmann::json::parse(std::ifstream(scenario("astrobee-2-box-4-limits")));
  limits["controller"]["kp"] = 1.0;
  limits["simulation"]["duration"] = 10.0;
  const std::string runs =
      "run " + write("kp-1.json", limits.dump()).string() + " --no-video --out " + (dir_ / "out").string();
  fs::create_directories(dir_ / "out");
  write("out/broken.trajectory.json", "{\"format\": \"cotransport.trajectory/1\"}");
  const Result loud = cotransport(runs);
  ASSERT_EQ(loud.exit_code, 0) << loud.output;
  EXPECT_NE(loud.output.find("warning: astrobee-2-box-4-limits: robot "), std::string::npos) << loud.output;
  EXPECT_NE(loud.output.find("warning: site: left out "), std::string::npos) << loud.output;
  fs::remove(dir_ / "out" / "runs.json");  // so that the site is rebuilt, and finds the broken file again
  const Result quiet = cotransport(runs + " --quiet");
  ASSERT_EQ(quiet.exit_code, 0) << quiet.output;
  EXPECT_EQ(quiet.output.find("warning"), std::string::npos) << quiet.output;
  EXPECT_NE(quiet.output.find("site: 1 run listed"), std::string::npos) << quiet.output;
  // The summary still has them.
  const nlohmann::json written =
      nlohmann::json::parse(std::ifstream(dir_ / "out" / "astrobee-2-box-4-limits.trajectory.json"));
  EXPECT_FALSE(written["summary"]["warnings"].empty());
}

TEST_F(CliTest, SiteOfNoFolderExitsTwoAndWritesNothing) {
  const fs::path file = write("file", "not a folder");
  const Result r = cotransport("site " + file.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_), fs::directory_iterator()), 1);
}

}  // namespace
