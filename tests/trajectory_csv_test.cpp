// The CSV export of a trajectory: its columns, their names, and numbers that
// equal the trajectory's read back from its file.

#include "app/trajectory/trajectory_csv.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/common/rotation.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/trajectory_reader.h"
#include "csv_table.h"
#include "docs_table.h"
#include "test_support.h"

namespace cot {
namespace {

namespace fs = std::filesystem;

test::CsvTable exported(const Trajectory& trajectory) {
  std::ostringstream out;
  write_trajectory_csv(out, trajectory);
  return test::parse_csv(out.str());
}

// Two robots, two frames, every number chosen by hand; no effects.
Trajectory two_robot_trajectory() {
  Trajectory tr;
  tr.name = "hand-made";
  tr.geometry.robot_positions = {Vec3(1, 0, 0), Vec3(-1, 0, 0)};
  tr.t = {0.0, 0.5};
  tr.payload_position = {Vec3(1, 2, 3), Vec3(0.1, 0.2, 0.3)};
  tr.payload_orientation = {Eigen::Quaterniond::Identity(), Eigen::Quaterniond(0.6, 0.8, 0, 0)};
  tr.payload_velocity = {Vec3(0, 0, 0), Vec3(-0.25, 0, 1e-6)};
  tr.payload_angular_velocity = {Vec3(0, 0, 0), Vec3(0, 0, 0.125)};
  tr.robot_positions = {{Vec3(2, 2, 3), Vec3(0, 2, 3)}, {Vec3(1.1, 0.2, 0.3), Vec3(-0.9, 0.2, 0.3)}};
  tr.robot_forces = {{Vec3(-1, -2, -3), Vec3(1, 0, 0)}, {Vec3(0.5, 0, 0), Vec3(0, 0, 0)}};
  tr.lyapunov = {7.5, std::nan("")};
  return tr;
}

// One quantity per line.
// clang-format off
const std::vector<std::string> kTwoRobotHeader = {
    "t_s",
    "payload_position_x_m", "payload_position_y_m", "payload_position_z_m",
    "reference_x_m", "reference_y_m", "reference_z_m",
    "error_x_m", "error_y_m", "error_z_m",
    "payload_orientation_qx", "payload_orientation_qy", "payload_orientation_qz", "payload_orientation_qw",
    "payload_roll_rad", "payload_pitch_rad", "payload_yaw_rad",
    "payload_velocity_x_m_per_s", "payload_velocity_y_m_per_s", "payload_velocity_z_m_per_s",
    "payload_angular_velocity_body_x_rad_per_s", "payload_angular_velocity_body_y_rad_per_s",
    "payload_angular_velocity_body_z_rad_per_s",
    "lyapunov_V_J",
    "robot0_position_x_m", "robot0_position_y_m", "robot0_position_z_m",
    "robot1_position_x_m", "robot1_position_y_m", "robot1_position_z_m",
    "robot0_thrust_x_N", "robot0_thrust_y_N", "robot0_thrust_z_N",
    "robot1_thrust_x_N", "robot1_thrust_y_N", "robot1_thrust_z_N",
};
// clang-format on

TEST(TrajectoryCsvTest, NamesEveryColumnWithItsQuantityAxisAndUnit) {
  const Trajectory tr = two_robot_trajectory();
  EXPECT_EQ(trajectory_csv_header(tr), kTwoRobotHeader);
  EXPECT_EQ(exported(tr).header, kTwoRobotHeader);
}

TEST(TrajectoryCsvTest, WritesOneRowPerFrameWithNoValueForAMissingV) {
  const auto table = exported(two_robot_trajectory());
  ASSERT_EQ(table.rows.size(), 2U);
  std::vector<std::string> second = table.rows[1];
  const std::vector<std::string> angles(second.begin() + 14, second.begin() + 17);
  second.erase(second.begin() + 14, second.begin() + 17);
  // The target is the origin: the reference is 0 and the error the position.
  EXPECT_EQ(second,
            (std::vector<std::string>{"0.5", "0.1", "0.2",  "0.3",   "0",   "0",     "0", "0.1", "0.2",   "0.3", "0.8",
                                      "0",   "0",   "0.6",  "-0.25", "0",   "1e-06", "0", "0",   "0.125", "",    "1.1",
                                      "0.2", "0.3", "-0.9", "0.2",   "0.3", "0.5",   "0", "0",   "0",     "0",   "0"}));
  // Roll, pitch, yaw: q = (w 0.6, x 0.8) turns by 2·atan2(0.8, 0.6) about x.
  // The angles pass through a rotation matrix, so within a few ulps (1e-12 rad).
  EXPECT_NEAR(std::stod(angles[0]), 2 * std::atan2(0.8, 0.6), 1e-12);
  EXPECT_NEAR(std::stod(angles[1]), 0.0, 1e-12);
  EXPECT_NEAR(std::stod(angles[2]), 0.0, 1e-12);
  EXPECT_EQ(table.rows[0][table.column("lyapunov_V_J")], "7.5");
}

TEST(TrajectoryCsvTest, TheRobotEffectsColumnsAppearWhereRecorded) {
  Trajectory tr = two_robot_trajectory();
  tr.robot_commanded_forces = tr.robot_forces;
  tr.robot_states = {{0, 0}, {1, 2}};
  tr.robot_clipped = {{0, 1}, {0, 0}};
  const auto table = exported(tr);
  std::vector<std::string> header = kTwoRobotHeader;
  for (const char* name : {"robot0_commanded_thrust_x_N", "robot0_commanded_thrust_y_N", "robot0_commanded_thrust_z_N",
                           "robot1_commanded_thrust_x_N", "robot1_commanded_thrust_y_N", "robot1_commanded_thrust_z_N",
                           "robot0_state", "robot1_state", "robot0_clipped", "robot1_clipped"})
    header.push_back(name);
  EXPECT_EQ(table.header, header);
  const std::vector<std::string> last_fields(table.rows[1].end() - 4, table.rows[1].end());
  EXPECT_EQ(last_fields, (std::vector<std::string>{"1", "2", "0", "0"}));
  EXPECT_EQ(table.rows[0].back(), "1");  // robot1 clipped at frame 0
}

TEST(TrajectoryCsvTest, TheTorqueAndObstacleColumnsAppearWhereRecorded) {
  Trajectory tr = two_robot_trajectory();
  tr.robot_torques = {{Vec3(0.1, 0, 0), Vec3(0, -0.2, 0)}, {Vec3(0, 0, 0.3), Vec3(0, 0, 0)}};
  tr.clearance = {0.25, 0.0};
  ContactRecord a, b;
  a.force = 1.5;
  b.force = 0.25;
  tr.contacts = {{}, {a, b}};
  const auto table = exported(tr);
  std::vector<std::string> header = kTwoRobotHeader;
  const auto thrust_end = std::find(header.begin(), header.end(), "robot1_thrust_z_N") + 1;
  header.insert(thrust_end, {"robot0_torque_x_N_m", "robot0_torque_y_N_m", "robot0_torque_z_N_m", "robot1_torque_x_N_m",
                             "robot1_torque_y_N_m", "robot1_torque_z_N_m"});
  for (const char* name : {"clearance_m", "contact_count", "contact_normal_force_N"}) header.push_back(name);
  EXPECT_EQ(table.header, header);
  EXPECT_EQ(table.rows[0][table.column("robot1_torque_y_N_m")], "-0.2");
  EXPECT_EQ(table.rows[1][table.column("robot0_torque_z_N_m")], "0.3");
  const std::vector<std::string> first(table.rows[0].end() - 3, table.rows[0].end());
  const std::vector<std::string> second(table.rows[1].end() - 3, table.rows[1].end());
  EXPECT_EQ(first, (std::vector<std::string>{"0.25", "0", "0"}));
  EXPECT_EQ(second, (std::vector<std::string>{"0", "2", "1.75"}));
}

// docs/csv-export.md's names with `robot<i>` for each of `robots` and each
// `{a,b}` for each of its words, in the export's order.
std::vector<std::string> documented_columns(std::size_t robots) {
  std::vector<std::string> names;
  for (const std::string& pattern :
       test::docs_table_names("csv-export.md", "## Columns, in order", "| columns | meaning |")) {
    std::vector<std::string> per_robot = {pattern};
    if (const auto at = pattern.find("<i>"); at != std::string::npos) {
      per_robot.clear();
      for (std::size_t i = 0; i < robots; ++i)
        per_robot.push_back(std::string(pattern).replace(at, 3, std::to_string(i)));
    }
    for (const std::string& name : per_robot) {
      const auto open = name.find('{');
      if (open == std::string::npos) {
        names.push_back(name);
        continue;
      }
      const auto close = name.find('}', open);
      std::stringstream words(name.substr(open + 1, close - open - 1));
      for (std::string word; std::getline(words, word, ',');)
        names.push_back(name.substr(0, open) + word + name.substr(close + 1));
    }
  }
  return names;
}

// With every quantity recorded, the export's columns are the docs' table.
TEST(TrajectoryCsvTest, DocsTableListsEveryColumnInOrder) {
  Trajectory tr = two_robot_trajectory();
  tr.robot_commanded_forces = tr.robot_forces;
  tr.robot_states = {{0, 0}, {0, 0}};
  tr.robot_clipped = {{0, 0}, {0, 0}};
  tr.robot_torques = tr.robot_forces;
  tr.grip_forces = tr.robot_forces;
  tr.grip_moments = tr.robot_forces;
  tr.internal_force = {0.0, 0.0};
  tr.clearance = {0.25, 0.0};
  tr.contacts = {{}, {}};
  EXPECT_EQ(trajectory_csv_header(tr), documented_columns(tr.robot_count()));
}

// A run written to its file and read back: every number of the export is the
// reader's, exactly (the export prints the double it holds in shortest
// round-trip form, so strtod gives that double back, no tolerance).
TEST(TrajectoryCsvTest, ARunReadBackFromItsFileExportsItsNumbersExactly) {
  const fs::path dir = fs::temp_directory_path() / "cotransport-trajectory-csv-test";
  fs::create_directories(dir);
  nlohmann::json doc = test::box_scenario();
  doc["faults"] = {{{"robot", 1}, {"time", 0.5}, {"mode", "off"}}};
  doc["robot"]["thrust_limit"] = {0.3, 0.3, 0.3};
  const Scenario scenario = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const MassProperties mass = compute_mass_properties(scenario);
  const Trajectory tr = read_trajectory_file(write_trajectory_file(dir, simulate(scenario, mass), scenario, mass));
  fs::remove_all(dir);

  const auto table = exported(tr);
  ASSERT_EQ(table.rows.size(), tr.frame_count());
  std::size_t checked = 0;
  const auto value = [&](std::size_t k, const std::string& name) {
    ++checked;
    const std::string& field = table.rows[k].at(table.column(name));
    return field.empty() ? std::nan("") : std::strtod(field.c_str(), nullptr);
  };
  const auto expect_vec3 = [&](std::size_t k, const std::string& prefix, const std::string& unit, const Vec3& v) {
    const char* axes[] = {"x", "y", "z"};
    for (int c = 0; c < 3; ++c) EXPECT_EQ(value(k, prefix + "_" + axes[c] + "_" + unit), v[c]) << prefix << " " << k;
  };
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    checked = 0;
    EXPECT_EQ(value(k, "t_s"), tr.t[k]);
    expect_vec3(k, "payload_position", "m", tr.payload_position[k]);
    expect_vec3(k, "reference", "m", tr.reference_at(k));
    // e_o from the export's own columns: the difference of the two doubles, exactly.
    for (const char* axis : {"x", "y", "z"}) {
      const std::string a = axis;
      EXPECT_EQ(value(k, "error_" + a + "_m"),
                value(k, "payload_position_" + a + "_m") - value(k, "reference_" + a + "_m"));
      checked -= 2;  // the position and reference were counted above
    }
    const Eigen::Quaterniond& q = tr.payload_orientation[k];
    EXPECT_EQ(value(k, "payload_orientation_qx"), q.x());
    EXPECT_EQ(value(k, "payload_orientation_qy"), q.y());
    EXPECT_EQ(value(k, "payload_orientation_qz"), q.z());
    EXPECT_EQ(value(k, "payload_orientation_qw"), q.w());
    const Vec3 rpy = rpy_from_rotation(q.toRotationMatrix());
    EXPECT_EQ(value(k, "payload_roll_rad"), rpy.x());
    EXPECT_EQ(value(k, "payload_pitch_rad"), rpy.y());
    EXPECT_EQ(value(k, "payload_yaw_rad"), rpy.z());
    expect_vec3(k, "payload_velocity", "m_per_s", tr.payload_velocity[k]);
    expect_vec3(k, "payload_angular_velocity_body", "rad_per_s", tr.payload_angular_velocity[k]);
    if (std::isnan(tr.lyapunov[k]))
      EXPECT_TRUE(std::isnan(value(k, "lyapunov_V_J")));
    else
      EXPECT_EQ(value(k, "lyapunov_V_J"), tr.lyapunov[k]);
    for (std::size_t i = 0; i < tr.robot_count(); ++i) {
      const std::string robot = "robot" + std::to_string(i) + "_";
      expect_vec3(k, robot + "position", "m", tr.robot_positions[k][i]);
      expect_vec3(k, robot + "thrust", "N", tr.robot_forces[k][i]);
      expect_vec3(k, robot + "commanded_thrust", "N", tr.robot_commanded_forces[k][i]);
      EXPECT_EQ(value(k, robot + "state"), tr.robot_states[k][i]);
      EXPECT_EQ(value(k, robot + "clipped"), tr.robot_clipped[k][i]);
      expect_vec3(k, robot + "grip_force", "N", tr.grip_forces[k][i]);
      expect_vec3(k, robot + "grip_moment", "N_m", tr.grip_moments[k][i]);
    }
    EXPECT_EQ(value(k, "internal_force_N"), tr.internal_force[k]);
    // Every column was compared.
    ASSERT_EQ(checked, table.header.size());
  }
  // The fault and the limit show in the export.
  EXPECT_EQ(table.rows.back()[table.column("robot1_state")], "1");
}

// A moving target: the reference columns are r(t) as the frames record it,
// not the last waypoint, and the error is e_o to it.
TEST(TrajectoryCsvTest, AMovingTargetExportsItsReferenceAndTheErrorToIt) {
  nlohmann::json doc = test::box_scenario();
  doc["target"] = nlohmann::json::parse(R"({"interpolation": "linear", "waypoints": [
      {"time": 0, "position": [0, 0, 0]}, {"time": 1, "position": [1, 0, 0]}]})");
  const Scenario scenario = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const Trajectory tr = simulate(scenario, compute_mass_properties(scenario));
  ASSERT_EQ(tr.reference_position.size(), tr.frame_count());
  const auto table = exported(tr);
  const std::size_t middle = tr.frame_count() / 2;
  EXPECT_GT(tr.reference_position[middle].x(), 0.0);
  EXPECT_LT(tr.reference_position[middle].x(), 1.0);
  for (const std::size_t k : {std::size_t{0}, middle, tr.frame_count() - 1}) {
    EXPECT_EQ(std::stod(table.rows[k][table.column("reference_x_m")]), tr.reference_position[k].x()) << k;
    EXPECT_EQ(std::stod(table.rows[k][table.column("error_x_m")]),
              tr.payload_position[k].x() - tr.reference_position[k].x())
        << k;
  }
}

}  // namespace
}  // namespace cot
