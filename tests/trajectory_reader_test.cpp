// The one trajectory reader: every check it makes, each with the key path it
// names, and a run in memory that equals its file read back.

#include "app/trajectory/trajectory_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <functional>

#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/trajectory_json.h"
#include "test_support.h"

namespace cot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

class TrajectoryReaderTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The suite's name too (two suites have a NamesTheKeyOfEachProblem) and
    // the process id: tests run in parallel must not share the folder.
    const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("cotransport-reader-test-" + std::string(info->test_suite_name()) + "-" +
                                        info->name() + "-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    json doc = test::box_scenario();
    doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "../meshes/rock.obj"}, {"scale", 0.5}};
    scenario_ = parse_scenario(doc, test::scenarios_dir() / "inline.json");
    mass_ = compute_mass_properties(scenario_);
    trajectory_ = simulate(scenario_, mass_);
    file_ = write_trajectory_file(dir_, trajectory_, scenario_, mass_);
    document_ = nlohmann::ordered_json::parse(std::ifstream(file_));
  }
  void TearDown() override { fs::remove_all(dir_); }

  // The message of reading the file with `change` made to it. The reader
  // reads the frames as they come when they follow the header, as
  // cotransport writes them, and in a second reading when they come first:
  // both orders must give the same message.
  std::string problem_after(const std::function<void(json&)>& change) const {
    json doc = json(document_);
    change(doc);
    const std::string sorted = problem_in(doc.dump());  // "frames" before "geometry" and "summary"
    nlohmann::ordered_json written;                     // as written: "frames" last
    for (const auto& item : document_.items())
      if (doc.contains(item.key())) written[item.key()] = doc[item.key()];
    for (const auto& item : doc.items())
      if (!written.contains(item.key())) written[item.key()] = item.value();
    const std::string as_written = problem_in(written.dump());
    return sorted == as_written ? sorted : "sorted: " + sorted + "; as written: " + as_written;
  }

  std::string problem_in(const std::string& text) const {
    const fs::path broken = dir_ / "broken.trajectory.json";
    std::ofstream(broken) << text;
    try {
      read_trajectory_document(broken);
    } catch (const InputError& e) {
      const std::string prefix = broken.string() + ": ";
      const std::string message = e.what();
      return message.rfind(prefix, 0) == 0 ? message.substr(prefix.size()) : "(no file name) " + message;
    }
    return "(accepted)";
  }

  fs::path dir_;
  Scenario scenario_;
  MassProperties mass_;
  Trajectory trajectory_;
  fs::path file_;
  nlohmann::ordered_json document_;
};

TEST_F(TrajectoryReaderTest, NamesTheKeyOfEachProblem) {
  const std::pair<std::function<void(json&)>, std::string> cases[] = {
      {[](json& d) { d["format"] = "cotransport.trajectory/2"; }, "format: must be \"cotransport.trajectory/1\""},
      // The probe's defect 1: a name that would put files outside the folder.
      {[](json& d) { d["name"] = "../../evil"; }, "name: must be 1 to 100 letters"},
      {[](json& d) { d["name"] = "/tmp/evil"; }, "name: must be 1 to 100 letters"},
      {[](json& d) { d["name"] = ".hidden"; }, "name: must be 1 to 100 letters"},
      {[](json& d) { d["title"] = std::string(257, 't'); }, "title: must be at most 256 bytes"},
      // frames.count 1e300 was reported as "must have 0 entries".
      {[](json& d) { d["frames"]["count"] = 1e300; }, "frames.count: must be a whole number from 1 to"},
      {[](json& d) { d["frames"]["count"] = 2.5; }, "frames.count: must be a whole number from 1 to"},
      {[](json& d) { d["frames"]["t"].erase(0); }, "frames.t: must have frames.count = 31 entries (has 30)"},
      {[](json& d) { d["frames"]["t"][1] = d["frames"]["t"][0]; }, "frames.t[1]: must be later than the frame before"},
      {[](json& d) { d["frames"]["payload_position"][3][1] = "x"; },
       "frames.payload_position[3][1]: must be a finite number"},
      {[](json& d) {
         d["frames"]["payload_velocity"][2] = {1, 2};
       },
       "frames.payload_velocity[2]: must be an array of 3 numbers"},
      {[](json& d) {
         d["frames"]["payload_orientation"][4] = {0.0, 0.0, 0.0, 2.0};
       },
       "frames.payload_orientation[4]: must be a unit quaternion"},
      {[](json& d) { d["frames"]["robot_forces"][5].erase(0); },
       "frames.robot_forces[5]: must have one entry per robot (3)"},
      {[](json& d) { d["frames"]["robot_positions"][6][2][0] = nullptr; },
       "frames.robot_positions[6][2][0]: must be a finite number"},
      {[](json& d) { d["frames"]["lyapunov"][0] = "high"; }, "frames.lyapunov[0]: must be a finite number"},
      {[](json& d) { d["frames"]["grip_forces"][3].erase(1); },
       "frames.grip_forces[3]: must have one entry per robot (3)"},
      {[](json& d) { d["frames"]["internal_force"][2] = -1.0; }, "frames.internal_force[2]: must be >= 0"},
      {[](json& d) { d["frames"].erase("grip_moments"); }, "frames.grip_moments: missing required key"},
      {[](json& d) { d["summary"]["loads"]["robots"].erase(0); },
       "summary.loads.robots: must have one entry per robot (3)"},
      {[](json& d) { d["summary"]["loads"]["grasp"]["rank"] = 7; },
       "summary.loads.grasp.rank: must be a whole number from 0 to 6"},
      {[](json& d) { d["summary"]["robot_count"] = 4; },
       "summary.robot_count: must equal the number of robots in geometry.robots (3)"},
      {[](json& d) { d["summary"].erase("settled"); }, "summary.settled: missing required key"},
      {[](json& d) { d["geometry"]["payload_parts"][0]["triangles"][0][1] = 100000; },
       "geometry.payload_parts[0].triangles[0][1]: must be a whole number from 0 to"},
      {[](json& d) {
         d["geometry"]["payload_parts"][0]["orientation"] = {0.0, 0.0, 0.5, 0.5};
       },
       "geometry.payload_parts[0].orientation: must be a unit quaternion"},
  };
  for (const auto& [change, problem] : cases)
    EXPECT_EQ(problem_after(change).rfind(problem, 0), 0u) << problem_after(change) << "\nexpected: " << problem;
}

// Files written before grip loads existed have neither summary.loads nor
// the load columns; they still read, and without loads.
TEST_F(TrajectoryReaderTest, FilesWithoutLoadsRead) {
  EXPECT_EQ(problem_after([](json& d) {
              d["summary"].erase("loads");
              for (const char* key : {"grip_forces", "grip_moments", "internal_force"}) d["frames"].erase(key);
            }),
            "(accepted)");
}

TEST_F(TrajectoryReaderTest, NamesMayHoldDotsNotFirst) {
  EXPECT_EQ(problem_after([](json& d) { d["name"] = "kp-0.5"; }), "(accepted)");
  EXPECT_EQ(problem_after([](json& d) { d["name"] = ".."; }).rfind("name: must be", 0), 0u);
  EXPECT_EQ(problem_after([](json& d) { d["title"] = std::string(256, 't'); }), "(accepted)");
}

// Frames before the header are read in a second reading, and read the same.
TEST_F(TrajectoryReaderTest, FramesBeforeTheHeaderReadTheSame) {
  std::ofstream(dir_ / "sorted.trajectory.json") << json(document_).dump();
  const TrajectoryDocument sorted = read_trajectory_document(dir_ / "sorted.trajectory.json");
  const TrajectoryDocument written = read_trajectory_document(file_);
  EXPECT_EQ(sorted.header, written.header);
  EXPECT_EQ(sorted.trajectory.t, written.trajectory.t);
  EXPECT_EQ(sorted.trajectory.robot_positions, written.trajectory.robot_positions);
  EXPECT_EQ(sorted.trajectory.internal_force, written.trajectory.internal_force);
}

// A run in memory becomes the site's packed run without its file being read
// again; that is the same only if it equals the file as read back.
TEST_F(TrajectoryReaderTest, ARunAsWrittenEqualsItsFileReadBack) {
  const TrajectoryDocument read = read_trajectory_document(file_);
  const Trajectory written = trajectory_as_written(trajectory_);
  const Trajectory& back = read.trajectory;
  ASSERT_EQ(back.frame_count(), written.frame_count());
  for (std::size_t k = 0; k < back.frame_count(); ++k) {
    // Exact: the same doubles, bit for bit, or the packed bytes would differ.
    ASSERT_EQ(back.t[k], written.t[k]) << k;
    ASSERT_EQ(back.payload_position[k], written.payload_position[k]) << k;
    ASSERT_EQ(back.payload_orientation[k].coeffs(), written.payload_orientation[k].coeffs()) << k;
    ASSERT_EQ(back.payload_velocity[k], written.payload_velocity[k]) << k;
    ASSERT_EQ(back.payload_angular_velocity[k], written.payload_angular_velocity[k]) << k;
    ASSERT_EQ(back.robot_positions[k], written.robot_positions[k]) << k;
    ASSERT_EQ(back.robot_forces[k], written.robot_forces[k]) << k;
    ASSERT_EQ(back.lyapunov[k], written.lyapunov[k]) << k;
    ASSERT_EQ(back.grip_forces[k], written.grip_forces[k]) << k;
    ASSERT_EQ(back.grip_moments[k], written.grip_moments[k]) << k;
    ASSERT_EQ(back.internal_force[k], written.internal_force[k]) << k;
  }
  ASSERT_TRUE(back.summary.loads);
  EXPECT_EQ(back.summary.loads->robots[1].predicted_grip_force,
            trajectory_.summary.loads->robots[1].predicted_grip_force);
  EXPECT_EQ(back.summary.loads->grasp_case, trajectory_.summary.loads->grasp_case);
  EXPECT_EQ(read.header, json(trajectory_header_json(trajectory_, scenario_, mass_)));
  EXPECT_FALSE(read.header.contains("frames"));
}

TEST(TrajectoryReaderEffects, ARunWithRobotEffectsReadsBackWhole) {
  const fs::path dir = fs::temp_directory_path() / "cotransport-reader-effects-test";
  fs::create_directories(dir);
  json doc = test::box_scenario();
  doc["robot"]["thrust_limit"] = {0.3, 0.2, 0.25};
  doc["robot"]["sensing"] = {{"position_noise", 0.01}, {"seed", 4}};
  doc["robots"][1]["orientation"] = {0.1, 0.2, 0.3};
  doc["controller"]["rate"] = 62.5;
  doc["faults"] = {{{"robot", 2}, {"time", 0.5}, {"mode", "stuck"}}};
  const Scenario scenario = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const MassProperties mass = compute_mass_properties(scenario);
  const Trajectory run = simulate(scenario, mass);
  const fs::path file = write_trajectory_file(dir, run, scenario, mass);
  const Trajectory back = read_trajectory_file(file);
  const Trajectory written = trajectory_as_written(run);
  EXPECT_EQ(back.robot_commanded_forces, written.robot_commanded_forces);
  EXPECT_EQ(back.robot_states, run.robot_states);
  EXPECT_EQ(back.robot_clipped, run.robot_clipped);
  EXPECT_EQ(back.robot_states.back()[2], static_cast<std::uint8_t>(RobotState::kStuck));
  EXPECT_FALSE(back.summary.has_prediction);
  ASSERT_TRUE(back.summary.effects);
  const EffectsSummary& e = *back.summary.effects;
  EXPECT_EQ(e.in_force, run.summary.effects->in_force);
  EXPECT_EQ(e.prediction, run.summary.effects->prediction);
  ASSERT_EQ(e.faults.size(), 1u);
  EXPECT_EQ(e.faults[0].acted_at, run.summary.effects->faults[0].acted_at);
  EXPECT_EQ(e.robots[1].peak_force, run.summary.effects->robots[1].peak_force);
  ASSERT_TRUE(e.noise);
  EXPECT_EQ(e.noise->error_std, run.summary.effects->noise->error_std);
  ASSERT_TRUE(e.noise->error_norm_std);
  EXPECT_EQ(e.noise->error_norm_std, run.summary.effects->noise->error_norm_std);
  ASSERT_TRUE(e.axis_clipped_share);
  EXPECT_EQ(*e.axis_clipped_share, *run.summary.effects->axis_clipped_share);
  EXPECT_GT(e.axis_clipped_share->maxCoeff(), 0.0);  // 0.2 N binds
  ASSERT_FALSE(run.summary.warning_codes.empty());   // and is warned about
  EXPECT_EQ(back.summary.warning_codes, run.summary.warning_codes);
  EXPECT_EQ(back.geometry.thrust_limit, run.geometry.thrust_limit);
  EXPECT_TRUE(back.geometry.robot_orientations[1].isApprox(run.geometry.robot_orientations[1], 1e-9));
  EXPECT_EQ(back.geometry.robot_orientations[0].coeffs(), Eigen::Quaterniond::Identity().coeffs());

  // A robot state outside 0..2 names its cell.
  json broken = json::parse(std::ifstream(file));
  broken["frames"]["robot_states"][3][1] = 5;
  std::ofstream(dir / "broken.trajectory.json") << broken.dump();
  try {
    read_trajectory_file(dir / "broken.trajectory.json");
    ADD_FAILURE() << "accepted a robot state of 5";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames.robot_states[3][1]: must be a whole number from 0 to 2"),
              std::string::npos)
        << e.what();
  }
  // A code per warning, or the file is refused naming the key; a share above 1 too.
  const std::pair<std::function<void(json&)>, std::string> refused[] = {
      {[](json& d) { d["summary"]["warning_codes"].push_back("extra"); },
       "summary.warning_codes: must have one code per entry of summary.warnings"},
      {[](json& d) { d["summary"]["effects"]["clipped_share_y"] = 1.5; },
       "summary.effects.clipped_share_y: must be a share from 0 to 1"},
      {[](json& d) { d["summary"]["effects"]["noise"]["error_norm_std"] = -1.0; },
       "summary.effects.noise.error_norm_std: must be >= 0"},
  };
  for (const auto& [change, message] : refused) {
    json bad = json::parse(std::ifstream(file));
    change(bad);
    std::ofstream(dir / "bad.trajectory.json") << bad.dump();
    try {
      read_trajectory_file(dir / "bad.trajectory.json");
      ADD_FAILURE() << "accepted: " << message;
    } catch (const InputError& error) {
      EXPECT_NE(std::string(error.what()).find(message), std::string::npos) << error.what();
    }
  }
  // Files written before the keys existed read, without them.
  json old = json::parse(std::ifstream(file));
  old["summary"].erase("warning_codes");
  old["summary"]["effects"].erase("clipped_share_x");
  old["summary"]["effects"]["noise"].erase("error_norm_std");
  std::ofstream(dir / "old.trajectory.json") << old.dump();
  const Trajectory before = read_trajectory_file(dir / "old.trajectory.json");
  EXPECT_TRUE(before.summary.warning_codes.empty());
  EXPECT_FALSE(before.summary.effects->axis_clipped_share);
  EXPECT_FALSE(before.summary.effects->noise->error_norm_std);
  fs::remove_all(dir);
}

// The keys of moving targets, wrench robots and obstacles (docs/trajectory-format.md),
// filled by hand on a run that has none, written and read back.
class TrajectoryNewKeysTest : public TrajectoryReaderTest {
 protected:
  void SetUp() override {
    TrajectoryReaderTest::SetUp();
    Trajectory& tr = trajectory_;
    tr.reference = Reference{"linear", {{0.0, Vec3(0, 0, 0), std::nullopt}, {2.0, Vec3(1, 0.5, 0), Vec3(0, 0, 0.3)}}};
    tr.geometry.obstacles = {{"wall", tr.geometry.payload_parts[0]}, {"ball", {}}};
    tr.geometry.obstacles[1].shape.kind = PayloadPart::Kind::kSphere;
    tr.geometry.obstacles[1].shape.radius = 0.4;
    tr.geometry.obstacles[1].shape.position = Vec3(2, 0, 0);
    ObstaclesSummary obstacles;
    obstacles.min_clearance_time = 1.5;
    obstacles.min_clearance_pair = {1, kPayloadPart};
    obstacles.first_contact_time = 1.25;
    obstacles.first_contact_pair = ClearancePair{1, kPayloadPart};
    obstacles.contact_events = 2;
    obstacles.peak_normal_force = 3.5;
    obstacles.contact_impulse = 0.75;
    obstacles.outcome = "blocked";
    tr.summary.obstacles = obstacles;
    const std::size_t count = tr.frame_count();
    for (std::size_t k = 0; k < count; ++k) {
      const double s = static_cast<double>(k) / static_cast<double>(count);
      tr.reference_position.emplace_back(s, 0.5 * s, 1.0 / 3.0);
      tr.reference_rotation.push_back(Eigen::Quaterniond(Eigen::AngleAxisd(0.3 * s, Vec3::UnitZ())));
      tr.robot_torques.push_back(std::vector<Vec3>(tr.robot_count(), Vec3(0.1, -0.2, s)));
      tr.clearance.push_back(k % 5 == 0 ? 0.0 : 0.1 * s);
      tr.clearance_pair.push_back({1, kPayloadPart});
      tr.contacts.emplace_back();
      if (k % 5 == 0) tr.contacts.back().push_back({1, kPayloadPart, Vec3(s, 1, 2), Vec3(-1, 0, 0), 2.0 / 3.0});
      if (k == 10) tr.contacts.back().push_back({0, 2, Vec3(0, 1, 2), Vec3(0, 0, 1), 0.5});
      // A short impact between frames 7 and 8.
      tr.contacts_between.emplace_back();
      if (k == 7) tr.contacts_between.back().push_back({0, 1, Vec3(s, -1, 0), Vec3(0, 1, 0), 1.0 / 3.0});
    }
    file_ = write_trajectory_file(dir_, trajectory_, scenario_, mass_);
    document_ = json::parse(std::ifstream(file_));
  }
};

TEST_F(TrajectoryNewKeysTest, ReadBackAsWritten) {
  const Trajectory back = read_trajectory_file(file_);
  const Trajectory written = trajectory_as_written(trajectory_);
  ASSERT_TRUE(back.reference);
  EXPECT_EQ(back.reference->interpolation, "linear");
  ASSERT_EQ(back.reference->waypoints.size(), 2u);
  EXPECT_EQ(back.reference->waypoints[1].position, Vec3(1, 0.5, 0));
  EXPECT_FALSE(back.reference->waypoints[0].rotation);
  EXPECT_EQ(back.reference->waypoints[1].rotation, std::optional<Vec3>(Vec3(0, 0, 0.3)));
  // The target of a moving reference is its last waypoint.
  EXPECT_EQ(back.target, Vec3(1, 0.5, 0));
  EXPECT_EQ(back.reference_position, written.reference_position);
  ASSERT_EQ(back.reference_rotation.size(), written.reference_rotation.size());
  for (std::size_t k = 0; k < back.frame_count(); ++k)
    EXPECT_EQ(back.reference_rotation[k].coeffs(), written.reference_rotation[k].coeffs()) << k;
  EXPECT_EQ(back.robot_torques, written.robot_torques);
  EXPECT_EQ(back.clearance, written.clearance);
  ASSERT_EQ(back.contacts.size(), written.contacts.size());
  for (std::size_t k = 0; k < back.frame_count(); ++k) {
    ASSERT_EQ(back.contacts[k].size(), written.contacts[k].size()) << k;
    for (std::size_t j = 0; j < back.contacts[k].size(); ++j) {
      const ContactRecord &a = back.contacts[k][j], &b = written.contacts[k][j];
      EXPECT_EQ(a.obstacle, b.obstacle);
      EXPECT_EQ(a.part, b.part);
      EXPECT_EQ(a.point, b.point);
      EXPECT_EQ(a.normal, b.normal);
      EXPECT_EQ(a.force, b.force);
    }
  }
  EXPECT_EQ(back.contacts[10][1].part, 2);
  // 2/3 N is written to 1e-6 N.
  EXPECT_EQ(back.contacts[5][0].force, 0.666667);
  // The contacts between frames, alike.
  ASSERT_EQ(back.contacts_between.size(), back.frame_count());
  for (std::size_t k = 0; k < back.frame_count(); ++k) {
    ASSERT_EQ(back.contacts_between[k].size(), k == 7 ? 1u : 0u) << k;
    ASSERT_EQ(written.contacts_between[k].size(), back.contacts_between[k].size()) << k;
  }
  const ContactRecord &between = back.contacts_between[7][0], &between_written = written.contacts_between[7][0];
  EXPECT_EQ(between.obstacle, 0);
  EXPECT_EQ(between.part, 1);
  EXPECT_EQ(between.point, between_written.point);
  EXPECT_EQ(between.normal, Vec3(0, 1, 0));
  EXPECT_EQ(between.force, 0.333333);
  EXPECT_TRUE(back.contacts[7].empty());
  EXPECT_EQ(&back.shown_contacts(7), &back.contacts_between[7]);
  EXPECT_EQ(&back.shown_contacts(5), &back.contacts[5]);
  EXPECT_EQ(document_["frames"]["contacts_between"][7][0]["part"], 1);
  EXPECT_TRUE(document_["frames"]["contacts_between"][6].is_array() &&
              document_["frames"]["contacts_between"][6].empty());
  ASSERT_EQ(back.geometry.obstacles.size(), 2u);
  EXPECT_EQ(back.geometry.obstacles[0].name, "wall");
  EXPECT_EQ(back.geometry.obstacles[0].shape.triangles, trajectory_.geometry.payload_parts[0].triangles);
  EXPECT_EQ(back.geometry.obstacles[1].shape.kind, PayloadPart::Kind::kSphere);
  EXPECT_EQ(back.geometry.obstacles[1].shape.radius, 0.4);
  EXPECT_EQ(back.geometry.obstacles[1].shape.position, Vec3(2, 0, 0));
  ASSERT_TRUE(back.summary.obstacles);
  EXPECT_EQ(back.summary.obstacles->first_contact_time, std::optional<double>(1.25));
  EXPECT_EQ(back.summary.obstacles->contact_events, 2);
  EXPECT_EQ(back.summary.obstacles->outcome, "blocked");
  EXPECT_EQ(document_["geometry"]["obstacles"][1]["type"], "sphere");
  EXPECT_EQ(document_["frames"]["contacts"][10][1]["part"], 2);
  EXPECT_EQ(document_["frames"]["contacts"][10][0]["part"], "payload");
}

TEST_F(TrajectoryNewKeysTest, NamesTheKeyOfEachProblem) {
  const std::pair<std::function<void(json&)>, std::string> cases[] = {
      {[](json& d) { d["reference"]["interpolation"] = "cubic"; },
       "reference.interpolation: must be \"linear\" or \"step\""},
      {[](json& d) { d["reference"]["waypoints"][1]["time"] = 0.0; },
       "reference.waypoints[1].time: must be later than the waypoint before"},
      {[](json& d) { d["reference"]["waypoints"] = json::array(); },
       "reference.waypoints: must list at least one waypoint"},
      {[](json& d) { d["frames"].erase("reference_position"); }, "frames.reference_position: missing required key"},
      {[](json& d) { d["frames"]["reference_position"].erase(0); },
       "frames.reference_position: must have frames.count = 31 entries (has 30)"},
      {[](json& d) {
         d["frames"]["reference_rotation"][2] = {0.0, 0.0, 0.0, 3.0};
       },
       "frames.reference_rotation[2]: must be a unit quaternion"},
      {[](json& d) { d["frames"]["robot_torques"][4].erase(0); },
       "frames.robot_torques[4]: must have one entry per robot (3)"},
      {[](json& d) { d["frames"]["clearance"][3] = -0.1; }, "frames.clearance[3]: must be >= 0"},
      {[](json& d) { d["frames"].erase("contacts"); }, "frames.contacts: missing required key"},
      {[](json& d) { d["frames"]["contacts"][5][0]["obstacle"] = 2; },
       "frames.contacts[5][0].obstacle: must be a whole number from 0 to 1"},
      {[](json& d) { d["frames"]["contacts"][10][1]["part"] = 3; },
       "frames.contacts[10][1].part: must be a whole number from 0 to 2"},
      {[](json& d) { d["frames"]["contacts"][10][1]["part"] = "arm"; },
       "frames.contacts[10][1].part: must be \"payload\" or a robot index"},
      {[](json& d) { d["frames"]["contacts"][5][0]["force"] = -1; }, "frames.contacts[5][0].force: must be >= 0"},
      {[](json& d) {
         d["frames"]["contacts"][5][0]["normal"] = {1, 0};
       },
       "frames.contacts[5][0].normal"},
      {[](json& d) {
         d["frames"]["contacts"][5] = {{"obstacle", 0}};
       },
       "frames.contacts[5]"},
      {[](json& d) { d["frames"]["contacts_between"][7][0]["force"] = -1; },
       "frames.contacts_between[7][0].force: must be >= 0"},
      {[](json& d) { d["frames"]["contacts_between"][7][0]["part"] = 3; },
       "frames.contacts_between[7][0].part: must be a whole number from 0 to 2"},
      {[](json& d) { d["frames"]["contacts_between"][7][0].erase("point"); },
       "frames.contacts_between[7][0].point: missing required key"},
      {[](json& d) { d["frames"]["contacts_between"].erase(0); },
       "frames.contacts_between: must have frames.count = 31 entries (has 30)"},
      {[](json& d) { d["frames"]["contacts_between"] = 0; }, "frames.contacts_between"},
      {[](json& d) { d["summary"]["obstacles"]["outcome"] = "lost"; },
       "summary.obstacles.outcome: must be \"reached\", \"blocked\" or \"moving\""},
      {[](json& d) { d["summary"]["obstacles"]["min_clearance"] = -1; },
       "summary.obstacles.min_clearance: must be >= 0"},
      {[](json& d) { d["geometry"].erase("obstacles"); },
       "summary.obstacles: must be left out exactly when geometry.obstacles is"},
      {[](json& d) { d["summary"].erase("obstacles"); },
       "summary: must have \"obstacles\" exactly when geometry has obstacles"},
      {[](json& d) { d["geometry"]["obstacles"][1]["type"] = "cone"; }, "geometry.obstacles[1].type: must be one of"},
      {[](json& d) { d["frames"].erase("clearance_pair"); }, "frames.clearance_pair: missing required key"},
      {[](json& d) { d["geometry"]["obstacles"][1].erase("name"); },
       "geometry.obstacles[1].name: missing required key"},
  };
  for (const auto& [change, problem] : cases)
    EXPECT_EQ(problem_after(change).rfind(problem, 0), 0u) << problem_after(change) << "\nexpected: " << problem;
}

// Each optional column is only required where its key says so.
// What the site would pack as null, and the viewer then refuse, is refused
// at read, so the site never lists such a run: a point or a size beyond the
// world (±1e6 m) and a frame value beyond ±1e30 (the packed 32-bit floats
// hold 3.4e38). Each side of the limits.
TEST_F(TrajectoryNewKeysTest, ValuesTheViewerCannotHoldAreRefused) {
  const std::pair<std::function<void(json&)>, std::string> cases[] = {
      {[](json& d) { d["frames"]["contacts"][5][0]["point"][0] = 1e300; }, "frames.contacts[5][0].point[0]: must be"},
      {[](json& d) { d["frames"]["contacts"][5][0]["point"][1] = -1.000001e6; },
       "frames.contacts[5][0].point[1]: must be"},
      {[](json& d) { d["geometry"]["obstacles"][1]["radius"] = 1e300; }, "geometry.obstacles[1].radius: must be"},
      {[](json& d) { d["geometry"]["obstacles"][1]["position"][2] = 2e6; },
       "geometry.obstacles[1].position[2]: must be"},
      {[](json& d) { d["frames"]["payload_position"][3][0] = 1.000001e6; },
       "frames.payload_position[3][0]: must be within the world, ±1e+06 m"},
      {[](json& d) { d["frames"]["robot_positions"][2][1][2] = -2e6; },
       "frames.robot_positions[2][1][2]: must be within the world"},
      {[](json& d) { d["frames"]["robot_forces"][2][0][1] = 1e300; },
       "frames.robot_forces[2][0][1]: must be within ±1e+30"},
      {[](json& d) { d["frames"]["clearance"][3] = 1e31; }, "frames.clearance[3]: must be within ±1e+30"},
  };
  for (const auto& [change, problem] : cases)
    EXPECT_EQ(problem_after(change).rfind(problem, 0), 0u) << problem_after(change) << "\nexpected: " << problem;
  const std::function<void(json&)> within[] = {
      [](json& d) { d["frames"]["contacts"][5][0]["point"][0] = 1e6; },
      [](json& d) { d["geometry"]["obstacles"][1]["radius"] = 1e6; },
      [](json& d) { d["frames"]["payload_position"][3][0] = -1e6; },
      [](json& d) { d["frames"]["robot_forces"][2][0][1] = 1e30; },
  };
  for (const auto& change : within) EXPECT_EQ(problem_after(change), "(accepted)");
}

TEST_F(TrajectoryNewKeysTest, OptionalColumnsGoWithTheirKeys) {
  EXPECT_EQ(problem_after([](json& d) {
              d["frames"].erase("robot_torques");
              d["reference"]["waypoints"][1].erase("rotation");
              d["frames"].erase("reference_rotation");
            }),
            "(accepted)");
  EXPECT_EQ(problem_after([](json& d) { d["reference"]["waypoints"][1].erase("rotation"); }), "(accepted)");
  EXPECT_EQ(problem_after([](json& d) { d["frames"].erase("reference_rotation"); }),
            "frames.reference_rotation: missing required key");
}

// A file with obstacles written before frames.contacts_between reads, with
// none between frames.
TEST_F(TrajectoryNewKeysTest, AFileWithoutContactsBetweenReadsWithNone) {
  EXPECT_EQ(problem_after([](json& d) { d["frames"].erase("contacts_between"); }), "(accepted)");
  json old = document_;
  old["frames"].erase("contacts_between");
  const fs::path file = dir_ / "old.trajectory.json";
  std::ofstream(file) << old.dump();
  const Trajectory back = read_trajectory_file(file);
  ASSERT_EQ(back.contacts_between.size(), back.frame_count());
  for (const auto& between : back.contacts_between) EXPECT_TRUE(between.empty());
  EXPECT_EQ(back.contacts.size(), back.frame_count());
  EXPECT_EQ(back.contacts[5].size(), 1u);
  EXPECT_TRUE(back.shown_contacts(7).empty());
}

// Without the new keys, a file is exactly what it was: no new key appears.
TEST_F(TrajectoryReaderTest, FilesWithoutTheNewKeysHaveNone) {
  for (const char* key :
       {"reference_position", "reference_rotation", "robot_torques", "clearance", "contacts", "contacts_between"})
    EXPECT_FALSE(document_["frames"].contains(key)) << key;
  EXPECT_FALSE(document_.contains("reference"));
  EXPECT_FALSE(document_["geometry"].contains("obstacles"));
  EXPECT_FALSE(document_["summary"].contains("obstacles"));
  const Trajectory back = read_trajectory_file(file_);
  EXPECT_FALSE(back.reference);
  EXPECT_FALSE(back.safety_clearance);
  EXPECT_TRUE(back.clearance.empty());
}

}  // namespace
}  // namespace cot
