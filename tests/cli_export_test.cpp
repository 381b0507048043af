// `cotransport export --csv`, end to end: the tables it writes hold the
// trajectory file's numbers, and bad input exits 2 with nothing written.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.h"
#include "csv_table.h"

namespace {

namespace fs = std::filesystem;
using cot::test::CliTest;
using cot::test::cotransport;
using cot::test::Result;
using cot::test::shell;
using nlohmann::json;

std::string file_text(const fs::path& file) {
  std::ifstream in(file);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// The files in `folder`, by name.
std::vector<std::string> listing(const fs::path& folder) {
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

cot::test::CsvTable read_table(const fs::path& file) { return cot::test::parse_csv(file_text(file)); }

class CliExportTest : public CliTest {
 protected:
  // Runs `scenario_file` into dir_/runs; returns the trajectory file of run `name`.
  fs::path run(const fs::path& scenario_file, const std::string& name) const {
    const Result r = cotransport("run " + scenario_file.string() + " --no-video --out " + (dir_ / "runs").string());
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return dir_ / "runs" / (name + ".trajectory.json");
  }
  // Runs a copy of the shipped scenario `name` cut to `duration` seconds.
  fs::path run_short(const std::string& name, double duration) const {
    json doc = json::parse(std::ifstream(scenario(name)));
    doc["simulation"]["duration"] = duration;
    doc.erase("expect");
    return run(write(name + ".json", doc.dump()), name);
  }
};

// Every number of the export against the trajectory file's: exactly, since
// the export prints the double the reader read in shortest round-trip form
// and strtod of it is that double again. The quaternion is the one
// exception: the reader scales it to unit length, and the file's components
// are rounded to 1e-9, so |q| is 1 within 1e-9 and each component moves by at
// most that much; 2e-9 leaves room for the division's round-off. Returns how
// many columns were compared. The reference is the file's r(t) where it
// has one, else the scenario's target; the error is the position minus it,
// exactly (the export subtracts the same two doubles).
std::size_t expect_file_numbers(const cot::test::CsvTable& table, const json& doc, std::size_t robots) {
  const json& frames = doc["frames"];
  const std::size_t count = frames["count"].get<std::size_t>();
  EXPECT_EQ(table.rows.size(), count);
  std::vector<bool> compared(table.header.size(), false);
  const auto field = [&](std::size_t k, const std::string& name) {
    const std::size_t c = table.column(name);
    compared[c] = true;
    EXPECT_EQ(table.rows[k].size(), table.header.size()) << "row " << k;
    return table.rows[k].at(c);
  };
  const auto expect_number = [&](std::size_t k, const std::string& name, const json& value) {
    const std::string text = field(k, name);
    if (value.is_null())
      EXPECT_EQ(text, "") << name << " at frame " << k;
    else
      EXPECT_EQ(std::strtod(text.c_str(), nullptr), value.get<double>()) << name << " at frame " << k;
  };
  const auto expect_vec3 = [&](std::size_t k, const std::string& prefix, const std::string& unit, const json& v) {
    const char* axes[] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c) expect_number(k, prefix + "_" + axes[c] + "_" + unit, v[c]);
  };
  for (std::size_t k = 0; k < count; ++k) {
    expect_number(k, "t_s", frames["t"][k]);
    expect_vec3(k, "payload_position", "m", frames["payload_position"][k]);
    const json& reference =
        frames.contains("reference_position") ? frames["reference_position"][k] : doc["scenario"]["target"];
    expect_vec3(k, "reference", "m", reference);
    for (int c = 0; c < 3; ++c) {
      const json error = frames["payload_position"][k][c].get<double>() - reference[c].get<double>();
      expect_number(k, std::string("error_") + "xyz"[c] + "_m", error);
    }
    const char* components[] = {"qx", "qy", "qz", "qw"};
    for (int c = 0; c < 4; ++c) {
      const std::string text = field(k, std::string("payload_orientation_") + components[c]);
      EXPECT_NEAR(std::strtod(text.c_str(), nullptr), frames["payload_orientation"][k][c].get<double>(), 2e-9);
    }
    expect_vec3(k, "payload_velocity", "m_per_s", frames["payload_velocity"][k]);
    expect_vec3(k, "payload_angular_velocity_body", "rad_per_s", frames["payload_angular_velocity"][k]);
    expect_number(k, "lyapunov_V_J", frames["lyapunov"][k]);
    expect_number(k, "internal_force_N", frames["internal_force"][k]);
    for (std::size_t i = 0; i < robots; ++i) {
      const std::string robot = "robot" + std::to_string(i) + "_";
      expect_vec3(k, robot + "position", "m", frames["robot_positions"][k][i]);
      expect_vec3(k, robot + "thrust", "N", frames["robot_forces"][k][i]);
      expect_vec3(k, robot + "grip_force", "N", frames["grip_forces"][k][i]);
      expect_vec3(k, robot + "grip_moment", "N_m", frames["grip_moments"][k][i]);
      if (!frames.contains("robot_states")) continue;
      expect_vec3(k, robot + "commanded_thrust", "N", frames["robot_commanded_forces"][k][i]);
      expect_number(k, robot + "state", frames["robot_states"][k][i]);
      expect_number(k, robot + "clipped", frames["robot_clipped"][k][i]);
    }
  }
  // Every column but the angles, which the file does not hold, came from it.
  for (const char* angle : {"payload_roll_rad", "payload_pitch_rad", "payload_yaw_rad"})
    compared[table.column(angle)] = true;
  for (std::size_t c = 0; c < compared.size(); ++c) EXPECT_TRUE(compared[c]) << table.header[c] << " not compared";
  return table.header.size();
}

TEST_F(CliExportTest, IsListedAndHasHelp) {
  EXPECT_NE(cotransport("--help").output.find("  export    write the frames"), std::string::npos);
  const Result r = cotransport("export --help");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("usage: cotransport export OUT/<name>.trajectory.json... --csv [--out DIR]"),
            std::string::npos)
      << r.output;
}

TEST_F(CliExportTest, TheTableHoldsTheTrajectoryFilesNumbers) {
  const fs::path trajectory = run_short("paper-2-box-4-asymmetric", 4.0);
  const Result r = cotransport("export " + trajectory.string() + " --csv");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const fs::path csv = dir_ / "runs" / "paper-2-box-4-asymmetric.csv";
  EXPECT_NE(r.output.find(csv.string()), std::string::npos) << r.output;
  const json doc = json::parse(std::ifstream(trajectory));
  const cot::test::CsvTable table = read_table(csv);
  // 24 payload columns (with the reference and the error); 3 each of position, thrust, grip force and grip
  // moment for each of 4 robots; the internal force.
  EXPECT_EQ(expect_file_numbers(table, doc, 4), 24U + 4 * 12 + 1);
  EXPECT_EQ(table.header.front(), "t_s");
  EXPECT_EQ(table.header.back(), "internal_force_N");
}

TEST_F(CliExportTest, ARunWithRobotEffectsHasTheirColumns) {
  // The fault scenario: robot 2 goes off at 60 s; cut to 61 s so it is in the table.
  const fs::path trajectory = run_short("astrobee-3-box-6-fault", 61.0);
  const fs::path out = dir_ / "tables";
  const Result r = cotransport("export " + trajectory.string() + " --csv --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const json doc = json::parse(std::ifstream(trajectory));
  const cot::test::CsvTable table = read_table(out / "astrobee-3-box-6-fault.csv");
  // With effects, also 3 commanded thrust columns, the state and the clipped flag per robot.
  EXPECT_EQ(expect_file_numbers(table, doc, 6), 24U + 6 * (12 + 3 + 2) + 1);
  EXPECT_EQ(table.rows.front()[table.column("robot2_state")], "0");
  EXPECT_EQ(table.rows.back()[table.column("robot2_state")], "1");
}

TEST_F(CliExportTest, BadInputExitsTwoNamingTheFileAndWritesNothing) {
  const fs::path good = run_short("paper-1-cylinder-4-symmetric", 1.0);
  const fs::path not_json = write("not-json.trajectory.json", "{ not json");
  const fs::path scenario_file = scenario("paper-1-cylinder-4-symmetric");
  const fs::path missing = dir_ / "missing.trajectory.json";
  const fs::path not_a_folder = write("file", "x");
  json broken = json::parse(std::ifstream(good));
  broken["frames"]["t"][1] = broken["frames"]["t"][0];
  const fs::path bad_frames = write("bad-frames.trajectory.json", broken.dump());
  const fs::path out = dir_ / "out";
  const std::pair<std::string, std::string> cases[] = {
      {good.string() + " " + not_json.string() + " --csv --out " + out.string(),
       not_json.string() + ": not valid JSON"},
      {good.string() + " " + scenario_file.string() + " --csv --out " + out.string(),
       scenario_file.string() + ": format: must be \"cotransport.trajectory/1\""},
      {good.string() + " " + bad_frames.string() + " --csv --out " + out.string(),
       bad_frames.string() + ": frames.t[1]: must be later than the frame before"},
      {missing.string() + " --csv --out " + out.string(), missing.string() + ": "},
      {good.string() + " --csv --out " + not_a_folder.string(), "--out " + not_a_folder.string() + ": not a folder"},
      {good.string() + " --out " + out.string(), "give the format: --csv"},
      {good.string() + " --csv --tsv", "unknown option --tsv"},
      {good.string() + " " + good.string() + " --csv", "is also the name of " + good.string()},
  };
  const std::vector<std::string> before = listing(dir_);
  const std::vector<std::string> runs_before = listing(dir_ / "runs");
  for (const auto& [arguments, message] : cases) {
    const Result r = cotransport("export " + arguments);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(message), std::string::npos) << message << " in\n" << r.output;
    EXPECT_EQ(listing(dir_), before) << arguments;
    EXPECT_EQ(listing(dir_ / "runs"), runs_before) << arguments;
  }
  EXPECT_EQ(file_text(not_a_folder), "x");
}

TEST_F(CliExportTest, RefusesToWriteOverItsInput) {
  // A trajectory file named as its own export would be: <name>.csv.
  const fs::path good = run_short("paper-1-cylinder-4-symmetric", 1.0);
  const fs::path input = dir_ / "paper-1-cylinder-4-symmetric.csv";
  fs::copy_file(good, input);
  const Result r = cotransport("export " + input.string() + " --csv");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("would be written over it"), std::string::npos) << r.output;
  EXPECT_EQ(file_text(input), file_text(good));
}

// Issue 9's "done when": the export of paper-5 (10 robots, a rock mesh)
// opens in Python's csv module with the documented columns.
TEST_F(CliExportTest, PaperFiveOpensInPythonsCsvModule) {
  if (std::system("command -v python3 > /dev/null 2>&1") != 0) GTEST_SKIP() << "python3 is not installed";
  const fs::path trajectory = run(scenario("paper-5-rock-10-uniform"), "paper-5-rock-10-uniform");
  ASSERT_EQ(cotransport("export " + trajectory.string() + " --csv --out " + dir_.string()).exit_code, 0);
  const fs::path script = write("check.py", R"(import csv, sys
with open(sys.argv[1], newline="") as f:
    rows = list(csv.reader(f))
header, frames = rows[0], rows[1:]
axes = "xyz"
expected = (["t_s"] + [f"payload_position_{a}_m" for a in axes]
            + [f"reference_{a}_m" for a in axes] + [f"error_{a}_m" for a in axes]
            + [f"payload_orientation_q{c}" for c in "xyzw"]
            + ["payload_roll_rad", "payload_pitch_rad", "payload_yaw_rad"]
            + [f"payload_velocity_{a}_m_per_s" for a in axes]
            + [f"payload_angular_velocity_body_{a}_rad_per_s" for a in axes] + ["lyapunov_V_J"]
            + [f"robot{i}_position_{a}_m" for i in range(10) for a in axes]
            + [f"robot{i}_thrust_{a}_N" for i in range(10) for a in axes]
            + [f"robot{i}_grip_force_{a}_N" for i in range(10) for a in axes]
            + [f"robot{i}_grip_moment_{a}_N_m" for i in range(10) for a in axes] + ["internal_force_N"])
assert header == expected, header
assert len(frames) > 100 and all(len(r) == len(header) for r in frames)
values = [float(v) for r in frames for v in r if v != ""]  # empty: no value
print(f"{len(frames)} rows of {len(header)} columns, last t = {frames[-1][0]}")
)");
  const Result r = shell("python3 " + script.string() + " " + (dir_ / "paper-5-rock-10-uniform.csv").string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rows of 145 columns, last t = 150"), std::string::npos) << r.output;
}

}  // namespace
