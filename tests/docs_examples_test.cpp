// The examples in README.md and docs/ that claim to be a command's output or
// a shipped file, held to the binary and to the file, so that they cannot
// drift from what a user gets.

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "cli_support.h"

namespace cot::test {
namespace {

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string source_file(const std::string& relative) { return read_text(fs::path(COTRANSPORT_SOURCE_DIR) / relative); }

// The body of the first fenced block (```…```) that starts after `marker`
// in `text`, without its fences.
std::string block_after(const std::string& text, const std::string& marker, const std::string& what) {
  const auto at = text.find(marker);
  EXPECT_NE(at, std::string::npos) << what << ": no \"" << marker << "\"";
  if (at == std::string::npos) return "";
  const auto open = text.find("```", at);
  const auto body = text.find('\n', open) + 1;
  const auto close = text.find("\n```", body);
  EXPECT_NE(close, std::string::npos) << what << ": the block after \"" << marker << "\" is not closed";
  return text.substr(body, close + 1 - body);
}

// The wall time is the one figure of `run` that differs from run to run.
std::string without_wall_time(const std::string& text) {
  return std::regex_replace(text, std::regex(R"(, [0-9.]+ s wall)"), ", <t> s wall");
}

// The lines of a block after its line `first` (a command), to the block's end.
std::string lines_after(const std::string& text, const std::string& first, const std::string& what) {
  const auto at = text.find("\n" + first + "\n");
  EXPECT_NE(at, std::string::npos) << what << ": no line \"" << first << "\"";
  if (at == std::string::npos) return "";
  const auto body = at + first.size() + 2;
  return text.substr(body, text.find("\n```", body) + 1 - body);
}

// Both examples into one `out/`, in the README's order: the second lists two runs.
TEST_F(CliTest, ReadmeRunExamplesAreWhatRunPrints) {
  for (const std::string name : {"paper-2-box-4-asymmetric", "waypoint-tour-pd"}) {
    const std::string command = "build/cotransport run assets/scenarios/" + name + ".json --out out --no-video";
    const std::string shown = lines_after(source_file("README.md"), "$ " + command, "README.md");
    // From a folder of its own, so that `out/` is this test's; stderr apart (warnings).
    const Result r = shell("cd '" + dir_.string() + "' && (" + COTRANSPORT_BINARY + " run " + scenario(name) +
                           " --out out --no-video 2>/dev/null)");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    EXPECT_EQ(without_wall_time(shown), without_wall_time(r.output)) << name;
  }
}

TEST_F(CliTest, ReadmeVerifyJsonExampleIsWhatVerifyPrints) {
  const std::string block =
      block_after(source_file("README.md"), "`verify --json` prints one document on stdout", "README.md");
  // As the README runs it, from the source folder (the document names the file as given).
  const Result r = shell(std::string("cd '") + COTRANSPORT_SOURCE_DIR + "' && (" + COTRANSPORT_BINARY +
                         " verify assets/scenarios/paper-2-box-4-asymmetric.json --json 2>/dev/null)");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Compared as JSON: the README lays it out for reading, with every value the binary prints.
  EXPECT_EQ(nlohmann::json::parse(block), nlohmann::json::parse(r.output))
      << "README.md's verify --json example; the binary prints:\n"
      << r.output;
}

TEST_F(CliTest, ScenarioFormatExampleIsTheShippedPaperTwoFile) {
  const std::string block = block_after(source_file("docs/scenario-format.md"), "naming its key, not a parse failure",
                                        "docs/scenario-format.md");
  EXPECT_EQ(nlohmann::json::parse(block),
            nlohmann::json::parse(source_file("assets/scenarios/paper-2-box-4-asymmetric.json")))
      << "docs/scenario-format.md's first example must be assets/scenarios/paper-2-box-4-asymmetric.json";
}

// The README's robot-effects fragment is a scenario's keys, not a file: in
// paper-2 (one second of it) it must be read and run, and its values must
// be those of the shipped Astrobee files it is drawn from.
TEST_F(CliTest, ReadmeEffectsFragmentRunsAndIsTheShippedAstrobeeValues) {
  const std::string block =
      block_after(source_file("README.md"), "the paper's box team on real Astrobees", "README.md");
  const nlohmann::json fragment = nlohmann::json::parse("{" + block + "}");
  nlohmann::json doc = nlohmann::json::parse(source_file("assets/scenarios/paper-2-box-4-asymmetric.json"));
  for (const auto& [key, value] : fragment.items()) doc[key] = value;
  doc["simulation"]["duration"] = 1.0;
  write("effects.json", doc.dump());
  const Result r = shell("cd '" + dir_.string() + "' && " + COTRANSPORT_BINARY + " run effects.json --no-video");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto shipped = [](const std::string& name) {
    return nlohmann::json::parse(source_file("assets/scenarios/" + name + ".json"));
  };
  EXPECT_EQ(fragment["robot"], shipped("astrobee-2-box-4-noise-delay")["robot"]);
  EXPECT_EQ(fragment["controller"], shipped("astrobee-2-box-4-noise-delay")["controller"]);
  EXPECT_EQ(fragment["faults"], shipped("astrobee-3-box-6-fault")["faults"]);
}

// docs/trajectory-format.md's example file: its numbers are illustrative,
// yet its scenario runs, its keys are those of the file that run writes, and
// what is not a measurement (counts, times, the rule, the warnings and their
// codes) is what the run writes.
TEST_F(CliTest, TrajectoryFormatExampleIsTheShapeOfItsRun) {
  const nlohmann::json example =
      nlohmann::json::parse(block_after(source_file("docs/trajectory-format.md"),
                                        "A run of a one-robot-on-a-sphere scenario", "docs/trajectory-format.md"));
  write("example.json", example["scenario"].dump());
  const Result r = shell("cd '" + dir_.string() + "' && " + COTRANSPORT_BINARY + " run example.json --no-video");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json written = nlohmann::json::parse(read_text(dir_ / "out" / "example.trajectory.json"));
  for (const auto& [key, value] : example.items()) EXPECT_TRUE(written.contains(key)) << key;
  for (const auto& [key, value] : example["summary"].items()) {
    ASSERT_TRUE(written["summary"].contains(key)) << "summary." << key;
    EXPECT_EQ(value.type(), written["summary"][key].type()) << "summary." << key;
  }
  for (const char* key :
       {"robot_count", "steps", "final_time", "settled", "settling_time", "settle_rule", "warnings", "warning_codes"})
    EXPECT_EQ(example["summary"][key], written["summary"][key]) << "summary." << key;
  EXPECT_EQ(example["geometry"]["robots"], written["geometry"]["robots"]);
}

// docs/trajectory-format.md's frames table lists the keys in the order the
// files hold them: a run with every optional column (effects, loads, a
// turning waypoint target, wrench robots, obstacles) writes them in the
// table's order, and none that is not in it.
TEST_F(CliTest, TrajectoryFormatFramesTableIsInTheFilesOrder) {
  const std::string doc = source_file("docs/trajectory-format.md");
  const std::string table = doc.substr(doc.find("## `frames`"));
  std::vector<std::string> listed;
  const std::regex row(R"(^\| `([a-z_]+)` \|)");
  for (std::size_t at = 0; at < table.size();) {
    const std::size_t end = table.find('\n', at);
    const std::string line = table.substr(at, end - at);
    if (!listed.empty() && line.rfind("| ", 0) != 0) break;
    std::smatch m;
    if (std::regex_search(line, m, row)) listed.push_back(m[1]);
    at = end + 1;
  }
  nlohmann::json scenario = nlohmann::json::parse(read_text(this->scenario("attitude-2-box-turn")));
  scenario["simulation"]["duration"] = 2.0;
  scenario["faults"] = {{{"robot", 0}, {"time", 1.0}, {"mode", "off"}}};
  scenario["obstacles"] = {{{"shape", {{"type", "sphere"}, {"radius", 0.5}}}, {"position", {50.0, 50.0, 50.0}}}};
  scenario.erase("expect");
  write("all.json", scenario.dump());
  const Result r = shell("cd '" + dir_.string() + "' && " + COTRANSPORT_BINARY + " run all.json --no-video");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto written = nlohmann::ordered_json::parse(
      read_text(dir_ / "out" / (scenario["name"].get<std::string>() + ".trajectory.json")));
  std::vector<std::string> keys;
  for (const auto& [key, value] : written["frames"].items()) keys.push_back(key);
  std::vector<std::string> in_table_order;
  for (const auto& key : listed)
    if (written["frames"].contains(key)) in_table_order.push_back(key);
  EXPECT_EQ(keys, in_table_order);
  EXPECT_TRUE(written["frames"].contains("reference_rotation") && written["frames"].contains("robot_torques") &&
              written["frames"].contains("contacts_between") && written["frames"].contains("robot_clipped"));
}

TEST_F(CliTest, ReadmeBadScenarioExampleIsTheMessage) {
  const std::string block = block_after(source_file("README.md"), "gets one line naming the file", "README.md");
  nlohmann::json bad = nlohmann::json::parse(source_file("assets/scenarios/paper-2-box-4-asymmetric.json"));
  bad["payload"]["mass"] = -3;
  write("s.json", bad.dump());
  const Result r = shell("cd '" + dir_.string() + "' && " + COTRANSPORT_BINARY + " run s.json --no-video");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(block, r.output);
}

}  // namespace
}  // namespace cot::test
