// The trajectory file: its keys, its rounding, reading it back.

#include "app/trajectory/trajectory_json.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <vector>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/frame_keys.h"
#include "app/trajectory/trajectory_reader.h"
#include "docs_table.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

// The writer's and the reader's frame columns are the docs' table, in the
// order a file holds them (the table's first row, `count`, is not a column).
TEST(FrameColumnsTest, DocsTableListsEveryColumnInOrder) {
  std::vector<std::string> documented =
      test::docs_table_names("trajectory-format.md", "## `frames`", "| key | shape |");
  ASSERT_FALSE(documented.empty());
  EXPECT_EQ(documented.front(), "count");
  documented.erase(documented.begin());
  EXPECT_EQ(written_frame_keys(), documented);
  EXPECT_EQ(read_frame_keys(), documented);
}

class TrajectoryFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        std::filesystem::temp_directory_path() /
        ("cotransport-trajectory-test-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir_);
    nlohmann::json doc = test::box_scenario();
    doc["robots"][0]["grip"] = {0.6, 0.2, 0.0};
    doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "../meshes/rock.obj"}, {"scale", 0.5}};
    scenario_ = parse_scenario(doc, test::scenarios_dir() / "inline.json");
    mass_ = compute_mass_properties(scenario_);
    trajectory_ = simulate(scenario_, mass_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path dir_;
  Scenario scenario_;
  MassProperties mass_;
  Trajectory trajectory_;
};

TEST_F(TrajectoryFileTest, HoldsTheDocumentedKeys) {
  const auto path = write_trajectory_file(dir_, trajectory_, scenario_, mass_);
  EXPECT_EQ(path, dir_ / "test-box.trajectory.json");
  const json doc = json::parse(std::ifstream(path));
  EXPECT_EQ(doc["format"], "cotransport.trajectory/1");
  for (const char* key : {"final_error", "final_error_norm", "predicted_error", "predicted_error_norm",
                          "final_orientation", "settled", "settling_time", "warnings", "rho_o"})
    EXPECT_TRUE(doc["summary"].contains(key)) << key;
  const std::size_t count = doc["frames"]["count"];
  EXPECT_EQ(count, trajectory_.frame_count());
  for (const char* key : {"t", "payload_position", "payload_orientation", "payload_velocity",
                          "payload_angular_velocity", "robot_positions", "robot_forces", "lyapunov"})
    EXPECT_EQ(doc["frames"][key].size(), count) << key;
  EXPECT_EQ(doc["frames"]["robot_positions"][0].size(), 3u);
  EXPECT_EQ(doc["frames"]["payload_orientation"][0].size(), 4u);
  // The scenario as loaded is itself a valid scenario.
  EXPECT_NO_THROW(parse_scenario(doc["scenario"], test::scenarios_dir() / "inline.json"));
  EXPECT_DOUBLE_EQ(doc["mass_properties"]["system"]["mass"], mass_.system.mass);
  // The summary is written at full precision.
  EXPECT_EQ(doc["summary"]["final_error_norm"].get<double>(), trajectory_.summary.final_error_norm);
  // Nothing of this machine or this moment.
  const std::string text = trajectory_file_text(trajectory_, scenario_, mass_);
  EXPECT_EQ(text.find(dir_.string()), std::string::npos);
  EXPECT_EQ(text.find(test::source_dir().string()), std::string::npos);
}

TEST_F(TrajectoryFileTest, ReadsBackWithinTheDocumentedRounding) {
  const auto path = write_trajectory_file(dir_, trajectory_, scenario_, mass_);
  const Trajectory back = read_trajectory_file(path);
  ASSERT_EQ(back.frame_count(), trajectory_.frame_count());
  EXPECT_EQ(back.title, trajectory_.title);
  ASSERT_EQ(back.geometry.payload_parts.size(), 1u);
  EXPECT_EQ(back.geometry.payload_parts[0].triangles, trajectory_.geometry.payload_parts[0].triangles);
  EXPECT_TRUE(back.geometry.robot_grips[0]);
  EXPECT_FALSE(back.geometry.robot_grips[1]);
  for (std::size_t k = 0; k < back.frame_count(); ++k) {
    // Positions are rounded to 1e-6 m: half a step at most.
    EXPECT_TRUE(test::near(back.payload_position[k], trajectory_.payload_position[k], 0.5e-6 + 1e-15));
    EXPECT_TRUE(test::near(back.payload_orientation[k].coeffs(), trajectory_.payload_orientation[k].coeffs(), 1e-8));
    EXPECT_TRUE(test::near(back.robot_positions[k][2], trajectory_.robot_positions[k][2], 0.5e-6 + 1e-15));
  }
  EXPECT_EQ(back.summary.final_error_norm, trajectory_.summary.final_error_norm);
  EXPECT_EQ(back.summary.settled, trajectory_.summary.settled);
}

TEST_F(TrajectoryFileTest, ConsecutiveQuaternionsShareAHemisphere) {
  for (std::size_t k = 1; k < trajectory_.frame_count(); ++k)
    EXPECT_GE(trajectory_.payload_orientation[k].dot(trajectory_.payload_orientation[k - 1]), 0.0);
}

TEST_F(TrajectoryFileTest, RejectsOtherFormatsAndBrokenFiles) {
  const auto path = write_trajectory_file(dir_, trajectory_, scenario_, mass_);
  json doc = json::parse(std::ifstream(path));
  doc["format"] = "cotransport.trajectory/2";
  std::ofstream(dir_ / "other.json") << doc.dump();
  EXPECT_THROW(read_trajectory_file(dir_ / "other.json"), InputError);
  doc["format"] = "cotransport.trajectory/1";
  doc["frames"]["t"].erase(0);
  std::ofstream(dir_ / "short.json") << doc.dump();
  try {
    read_trajectory_file(dir_ / "short.json");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.t"), std::string::npos) << e.what();
  }
}

TEST_F(TrajectoryFileTest, AFailedWriteLeavesNothingBehind) {
  EXPECT_THROW(write_trajectory_file(dir_ / "missing-folder", trajectory_, scenario_, mass_), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_empty(dir_));
}

// The writer rounds to its decimals as std::round does (half away from
// zero) without calling it. Checked against std::round itself on the same
// product, exactly: values in every range a file holds, both signs, and
// near 3e6 s, where x·10⁹ is a multiple of 0.5 and half the cases are ties.
TEST(TrajectoryNumbers, RoundToTheirDecimalsAsStdRoundDoes) {
  const auto by_std_round = [](double x) {
    const double scaled = std::round(x * 1e9);
    return std::abs(scaled) < 9e18 ? scaled / 1e9 + 0.0 : x;
  };
  std::vector<double> values = {
      0.0, -0.0, 0.5e-9,  -0.5e-9, 1.5e-9, 2.5e-9, 56.3, 28150 * 0.002, 0.49999999999999994e-9,
      9e9, -9e9, 8.999e9, 1e300,   -1e300};
  std::mt19937_64 random(12);
  for (int k = 0; k < 20000; ++k) {
    const double magnitude = std::pow(10.0, std::uniform_real_distribution<double>(-12.0, 9.0)(random));
    const double x = (k % 2 ? -1.0 : 1.0) * magnitude * std::uniform_real_distribution<double>(0.0, 1.0)(random);
    values.push_back(x);
    values.push_back(std::nextafter(x, 0.0));
  }
  int ties = 0;
  for (int k = 0; k < 2000; ++k) {
    const double x = 3e6 + 1e-9 * k * 0.5 + 0.25e-9;
    ties += (x * 1e9 - std::trunc(x * 1e9)) == 0.5;
    values.push_back(x);
    values.push_back(-x);
  }
  ASSERT_GT(ties, 100);  // the tie cases are really there
  for (const double x : values) ASSERT_EQ(time_as_written(x), by_std_round(x)) << std::hexfloat << x;
  for (const double x : {std::nan(""), HUGE_VAL, -HUGE_VAL}) {
    const double written = time_as_written(x);
    EXPECT_TRUE(written == x || (std::isnan(written) && std::isnan(x))) << x;
  }
}

}  // namespace
}  // namespace cot
