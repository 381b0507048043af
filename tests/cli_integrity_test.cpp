// The command line against hostile or careless input: every input file is
// checked before anything runs or is written, nothing from a scenario reaches
// the terminal raw, and a verdict is never a pass by default.

#include <gtest/gtest.h>
#include <sys/stat.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "cli_support.h"

namespace {

namespace fs = std::filesystem;
using cot::test::CliTest;
using cot::test::cotransport;
using cot::test::Result;

// The shipped box team, short, driven by the plug-in `library` (my-pd's params).
nlohmann::json plugin_scenario(const std::string& library) {
  nlohmann::json doc = nlohmann::json::parse(
      std::ifstream(fs::path(COTRANSPORT_SOURCE_DIR) / "assets" / "scenarios" / "paper-2-box-4-asymmetric.json"));
  doc["controller"] = {{"type", "plugin"}, {"library", library}, {"params", {{"kp", 0.5}, {"kd", 5.0}}}};
  doc["simulation"]["duration"] = 1.0;
  doc.erase("expect");
  return doc;
}

void expect_in(const std::string& output, std::initializer_list<std::string> parts) {
  for (const auto& part : parts)
    EXPECT_NE(output.find(part), std::string::npos) << "'" << part << "' not in: " << output;
}

// A FIFO would block dlopen for ever: the second file's library is checked
// with every other input, so the good first scenario is not run either and
// nothing is written. (`timeout`: today's code would hang.)
TEST_F(CliTest, RunRefusesALibraryThatIsAFifoBeforeRunningAnything) {
  ASSERT_EQ(::mkfifo((dir_ / "fifo.so").c_str(), 0600), 0);
  const fs::path bad = write("bad.json", plugin_scenario("fifo.so").dump());
  const fs::path out = dir_ / "out";
  const Result r = cot::test::shell("timeout 60 " + std::string(COTRANSPORT_BINARY) + " run " +
                                    scenario("paper-1-cylinder-4-symmetric") + " " + bad.string() +
                                    " --no-video --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_in(r.output, {bad.string(), "controller.library", "not a regular file"});
  EXPECT_FALSE(fs::exists(out));
}

// A bare library name is the scenario folder's file: an LD_LIBRARY_PATH
// entry holding a library of that name does not stand in for it.
TEST_F(CliTest, LdLibraryPathDoesNotSubstituteALibraryMissingFromTheScenarioFolder) {
  fs::create_directory(dir_ / "elsewhere");
  fs::copy_file(COTRANSPORT_MY_PD_PLUGIN, dir_ / "elsewhere" / "libctl.so");
  const fs::path file = write("s.json", plugin_scenario("libctl.so").dump());
  const fs::path out = dir_ / "out";
  const std::string args = "run " + file.string() + " --no-video --out " + out.string();
  const Result r = cotransport(args, "LD_LIBRARY_PATH=" + (dir_ / "elsewhere").string() + " ");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  expect_in(r.output, {(dir_ / "libctl.so").string(), "does not exist"});
  EXPECT_FALSE(fs::exists(out));
  // The same name in the scenario's folder is the one loaded.
  fs::copy_file(COTRANSPORT_MY_PD_PLUGIN, dir_ / "libctl.so");
  EXPECT_EQ(cotransport(args).exit_code, 0);
}

// ESC and BEL in a library's name would set the terminal's title: `run`
// prints the name as every other name, escaped.
TEST_F(CliTest, RunPrintsTheLibraryNameEscaped) {
  const std::string name = "lib\x1b]0;pwned\x07.so";
  fs::copy_file(COTRANSPORT_MY_PD_PLUGIN, dir_ / name);
  const fs::path file = write("s.json", plugin_scenario(name).dump());
  const Result r = cotransport("run " + file.string() + " --no-video --out " + (dir_ / "out").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\x07'), std::string::npos) << r.output;
  expect_in(r.output, {"plugin lib\\x1b]0;pwned\\x07.so"});
}

// A law without a theory and no expect block leaves nothing to check: that
// is not a pass (the team here ends 2 m off and never settles).
TEST_F(CliTest, VerifyOfAScenarioWithNothingToCheckFails) {
  const fs::path file = write("s.json", plugin_scenario(COTRANSPORT_MY_PD_PLUGIN).dump());
  const Result table = cotransport("verify " + file.string());
  EXPECT_EQ(table.exit_code, 1) << table.output;
  expect_in(table.output, {"FAIL", "nothing to check: add an expect block"});
  const Result r = cotransport("verify --json " + file.string());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  const auto document = nlohmann::json::parse(r.output);
  EXPECT_FALSE(document["passed"]);
  const auto& checks = document["scenarios"][0]["checks"];
  ASSERT_EQ(checks.size(), 1u) << r.output;
  EXPECT_FALSE(checks[0]["passed"]);
  EXPECT_EQ(checks[0]["reason"], "nothing to check: add an expect block");
}

// With --json, stdout is the document on a usage error too, wherever the
// flag stands; stderr says the same.
TEST_F(CliTest, VerifyJsonPrintsItsDocumentOnAUsageError) {
  for (const std::string args : {"--json --tolerance abc ", "--tolerance -1 --json ", "--no-such-option --json "}) {
    SCOPED_TRACE(args);
    // stdout alone: the shell's 2>&1 comes after the parentheses.
    const Result r = cot::test::shell("(" + std::string(COTRANSPORT_BINARY) + " verify " + args +
                                      scenario("paper-1-cylinder-4-symmetric") + " 2>/dev/null)");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    const auto document = nlohmann::json::parse(r.output);
    EXPECT_EQ(document["format"], "cotransport.verify/1");
    EXPECT_FALSE(document["passed"]);
    EXPECT_TRUE(document["error"].is_string());
    EXPECT_TRUE(document["scenarios"].empty());
  }
}

// A run that fails half way leaves no empty --out folder it created (nor
// its parents); a folder that was there stays.
TEST_F(CliTest, AFailedRunRemovesTheEmptyOutputFolderItCreated) {
  nlohmann::json doc = plugin_scenario(COTRANSPORT_TEST_PLUGIN);
  doc["controller"]["params"] = {{"mode", "compute-fails"}};
  const fs::path file = write("s.json", doc.dump());
  const fs::path out = dir_ / "new" / "out";
  const Result r = cotransport("run " + file.string() + " --no-video --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_FALSE(fs::exists(dir_ / "new"));
  fs::create_directory(dir_ / "there");
  EXPECT_EQ(cotransport("run " + file.string() + " --no-video --out " + (dir_ / "there").string()).exit_code, 2);
  EXPECT_TRUE(fs::is_directory(dir_ / "there"));
}

// The site never lists a run its viewer cannot open: a contact point of
// 1e300 (packed as a 32-bit float it reached the viewer as null) and an
// obstacle of size 1e300 are each refused at read, and the run left out
// with a warning naming the key.
TEST_F(CliTest, SiteLeavesOutARunWithValuesTheViewerCannotHold) {
  const fs::path runs = dir_ / "runs";
  ASSERT_EQ(cotransport("run " + scenario("obstacle-wall-contact") + " --no-video --out " + runs.string()).exit_code,
            0);
  const fs::path file = runs / "obstacle-wall-contact.trajectory.json";
  const nlohmann::ordered_json written = nlohmann::ordered_json::parse(std::ifstream(file));
  const auto site_of = [&](const std::function<void(nlohmann::ordered_json&)>& change) {
    nlohmann::ordered_json document = written;
    change(document);
    std::ofstream(file) << document.dump();
    const Result r = cotransport("site " + runs.string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    const auto manifest = nlohmann::json::parse(std::ifstream(runs / "runs.json"));
    return std::pair{manifest["runs"].size(), r.output};
  };
  EXPECT_EQ(site_of([](nlohmann::ordered_json&) {}).first, 1u);
  const auto [contact_runs, contact_output] = site_of([](nlohmann::ordered_json& d) {
    // This run's one contact falls between frames.
    for (auto& frame : d["frames"]["contacts_between"])
      if (!frame.empty()) {
        frame[0]["point"][0] = 1e300;
        return;
      }
  });
  EXPECT_EQ(contact_runs, 0u);
  expect_in(contact_output, {"left out", "frames.contacts_between[", "point[0]"});
  const auto [size_runs, size_output] =
      site_of([](nlohmann::ordered_json& d) { d["geometry"]["obstacles"][0]["size"][0] = 1e300; });
  EXPECT_EQ(size_runs, 0u);
  expect_in(size_output, {"left out", "geometry.obstacles[0].size"});
}

}  // namespace
