// The site export and the videos beside its runs: the schedule of a video's
// sidecar reaches the run list and the packed run (and so the viewer); a
// video without one is listed as before; a broken sidecar is refused.

#include "app/site/site.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/site/packed_trajectory.h"
#include "app/trajectory/measures.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/trajectory_reader.h"
#include "app/trajectory/video_sidecar.h"
#include "tests/test_support.h"

namespace cot {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The schedule the tests' sidecars hold, as the site passes it on.
const char* const kSchedule = R"({"file": "test-box.mp4", "codec": "h264", "width": 320, "height": 180,
                                  "fps": 30, "frames": 31, "first_time": 0.0, "last_time": 1.0})";

class SiteVideoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("cotransport-site-test-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
            "-" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const Scenario scenario = parse_scenario(test::box_scenario(), test::scenarios_dir() / "inline.json");
    const MassProperties mass = compute_mass_properties(scenario);
    write_trajectory_file(dir_, simulate(scenario, mass), scenario, mass);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void write(const std::string& name, const std::string& text) const { std::ofstream(dir_ / name) << text; }

  void write_sidecar(const json& document) const { write("test-box.video.json", document.dump()); }

  json sidecar_document() const {
    json document = json::parse(kSchedule);
    document["format"] = "cotransport.video/1";
    return document;
  }

  json listed_run() const { return json::parse(std::ifstream(dir_ / "runs.json"))["runs"][0]; }
  json packed_run() const { return json::parse(std::ifstream(dir_ / "test-box.packed.json")); }

  fs::path dir_;
};

TEST_F(SiteVideoTest, ScheduleFromTheSidecarReachesTheRunListAndThePackedRun) {
  write("test-box.mp4", "the video's bytes");
  write_sidecar(sidecar_document());
  write_site(dir_, SiteOptions{true});

  const json run = listed_run();
  EXPECT_EQ(run["video"], "test-box.mp4");
  EXPECT_EQ(run["video_schedule"], json::parse(kSchedule));
  // In runs.json the schedule keeps the sidecar's order, for people reading it.
  const auto listed = nlohmann::ordered_json::parse(std::ifstream(dir_ / "runs.json"))["runs"][0]["video_schedule"];
  EXPECT_EQ(listed.begin().key(), "file");
  EXPECT_EQ(packed_run()["video_schedule"], json::parse(kSchedule));

  std::ifstream page(dir_ / "test-box.html");
  const std::string html((std::istreambuf_iterator<char>(page)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("\"video_schedule\":" + json::parse(kSchedule).dump()), std::string::npos)
      << "the standalone page lacks the schedule";
}

// The run list shows the registry's listed measures, each as verify --json
// gives it, between the final time and the files, in the registry's order.
TEST_F(SiteVideoTest, TheRunListShowsTheRegistrysListedMeasuresInOrder) {
  write_site(dir_, SiteOptions{true});
  const auto run = nlohmann::ordered_json::parse(std::ifstream(dir_ / "runs.json"))["runs"][0];
  const Trajectory trajectory = read_trajectory_file(dir_ / "test-box.trajectory.json");
  std::vector<std::string> keys, expected = {"name", "title", "robot_count", "final_time"};
  for (const auto& item : run.items()) keys.push_back(item.key());
  const std::vector<const Measure*> listed = measures_shown(kInListing);
  ASSERT_FALSE(listed.empty());
  for (const Measure* m : listed) {
    expected.emplace_back(m->name);
    EXPECT_EQ(run[m->name], measure_json(m->value(trajectory))) << m->name;
  }
  expected.emplace_back("trajectory");
  keys.resize(std::min(keys.size(), expected.size()));
  EXPECT_EQ(keys, expected);
}

TEST_F(SiteVideoTest, AStandalonePageOlderThanTheSidecarGetsTheNewSchedule) {
  write("test-box.mp4", "the video's bytes");
  write_sidecar(sidecar_document());
  write_site(dir_, SiteOptions{true});
  json rendered_again = sidecar_document();
  rendered_again["fps"] = 10;
  rendered_again["frames"] = 11;
  write_sidecar(rendered_again);
  // Newer than the run, older than the sidecar.
  const auto rendered = fs::last_write_time(dir_ / "test-box.video.json");
  fs::last_write_time(dir_ / "test-box.trajectory.json", rendered - std::chrono::seconds(2));
  const fs::path page = dir_ / "test-box.html";
  fs::last_write_time(page, rendered - std::chrono::seconds(1));
  write_site(dir_);  // no --standalone: only a page out of date is written
  std::ifstream in(page);
  const std::string html((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(html.find("\"fps\":10,\"frames\":11"), std::string::npos) << "the page kept the old schedule";
}

TEST_F(SiteVideoTest, TheSidecarWritersOwnFormatIsReadBack) {
  write("test-box.mp4", "the video's bytes");
  VideoSchedule schedule;
  schedule.file = "test-box.mp4";
  schedule.codec = "h264";
  schedule.width = 320;
  schedule.height = 180;
  schedule.fps = 30;
  schedule.frames = 31;
  schedule.first_time = 0.0;
  schedule.last_time = 1.0;
  write_video_sidecar(video_sidecar_path(dir_, "test-box"), schedule);
  write_site(dir_);
  EXPECT_EQ(listed_run()["video_schedule"], json::parse(kSchedule));
}

TEST_F(SiteVideoTest, AVideoWithoutSidecarIsListedWithNoSchedule) {
  write("test-box.webm", "the video's bytes");
  write_site(dir_);
  EXPECT_EQ(listed_run()["video"], "test-box.webm");
  EXPECT_TRUE(listed_run()["video_schedule"].is_null());
  EXPECT_TRUE(packed_run()["video_schedule"].is_null());
  // The packed run names its video as runs.json does, so the viewer asks for that one alone.
  EXPECT_EQ(packed_run()["video"], "test-box.webm");
}

// The viewer reads the packed header: a run with no video says so (null), and
// the viewer then asks for none (no requests for <name>.mp4 and .webm that 404).
TEST_F(SiteVideoTest, ARunWithoutAVideoSaysSoInItsPackedHeader) {
  write_site(dir_);
  EXPECT_TRUE(listed_run()["video"].is_null());
  ASSERT_TRUE(packed_run().contains("video"));
  EXPECT_TRUE(packed_run()["video"].is_null());
}

TEST_F(SiteVideoTest, ASidecarWhoseVideoIsGoneIsPassedOver) {
  write_sidecar(sidecar_document());  // names test-box.mp4, which is not there
  write_site(dir_);
  EXPECT_TRUE(listed_run()["video"].is_null());
  EXPECT_TRUE(listed_run()["video_schedule"].is_null());

  write("test-box.webm", "another video of the run");
  write_site(dir_);
  EXPECT_EQ(listed_run()["video"], "test-box.webm");
  EXPECT_TRUE(packed_run()["video_schedule"].is_null());
}

TEST_F(SiteVideoTest, TheVideoTheSidecarNamesIsListedOverAnotherOfTheRunsName) {
  write("test-box.mp4", "an older render, in H.264");
  write("test-box.webm", "the latest render, in VP9");
  json document = sidecar_document();
  document["file"] = "test-box.webm";
  write_sidecar(document);
  write_site(dir_);
  EXPECT_EQ(listed_run()["video"], "test-box.webm");
  EXPECT_EQ(listed_run()["video_schedule"]["file"], "test-box.webm");
}

TEST_F(SiteVideoTest, ABrokenSidecarIsRefusedNamingTheFileAndTheField) {
  write("test-box.mp4", "the video's bytes");
  const std::string file = (dir_ / "test-box.video.json").string();
  const auto with = [&](const char* key, const json& value) {
    json document = sidecar_document();
    document[key] = value;
    return document.dump();
  };
  json no_fps = sidecar_document();
  no_fps.erase("fps");
  const std::pair<std::string, std::string> cases[] = {
      {"{\"format\":", "not valid JSON"},
      {"[1, 2]", "(document): must be a JSON object"},
      {with("format", "cotransport.video/2"), "format: must be \"cotransport.video/1\", got \"cotransport.video/2\""},
      {no_fps.dump(), "fps: missing required key"},
      {with("file", "../elsewhere.mp4"), "file: must be the name of a file in the sidecar's folder"},
      {with("codec", 264), "codec: must be a string, got 264"},
      {with("width", "wide"), "width: must be a number, got \"wide\""},
      {with("fps", 0), "fps: must be a whole number >= 1, got 0"},
      {with("frames", 2.5), "frames: must be a whole number >= 1, got 2.5"},
      {with("last_time", -1.0), "last_time: must be >= first_time, got -1.0"},
      {with("last_time", 0.0), "last_time: must be > first_time when there is more than one frame, got 0.0"},
  };
  for (const auto& [text, problem] : cases) {
    write("test-box.video.json", text);
    const SiteResult site = write_site(dir_);
    // The run is left out, and the message says why.
    EXPECT_EQ(site.listed, 0u) << text;
    ASSERT_EQ(site.skipped.size(), 1u) << text;
    EXPECT_EQ(site.skipped[0].rfind(file + ": " + problem, 0), 0u)
        << "message: " << site.skipped[0] << "\nexpected it to start with: " << file << ": " << problem;
  }
}

class SiteTest : public SiteVideoTest {
 protected:
  // A run of the test box named `name`, written into the folder; returns it as the run has it in memory.
  TrajectoryDocument add_run(const std::string& name) const {
    json doc = test::box_scenario();
    doc["name"] = name;
    const Scenario scenario = parse_scenario(doc, test::scenarios_dir() / "inline.json");
    const MassProperties mass = compute_mass_properties(scenario);
    const Trajectory trajectory = simulate(scenario, mass);
    write_trajectory_file(dir_, trajectory, scenario, mass);
    return {trajectory_as_written(trajectory), json(trajectory_header_json(trajectory, scenario, mass))};
  }
  fs::path trajectory_file(const std::string& name) const { return dir_ / (name + ".trajectory.json"); }
  std::vector<std::string> listed() const {
    std::vector<std::string> names;
    const json list = json::parse(std::ifstream(dir_ / "runs.json"));
    for (const auto& run : list["runs"]) names.push_back(run["name"]);
    return names;
  }
  std::string text_of(const std::string& name) const {
    std::ifstream in(dir_ / name, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
  }
};

// The probe's defect 3: one bad file made every later `run` or `site` into the folder fail.
TEST_F(SiteTest, OneBrokenTrajectoryDoesNotBlockTheSite) {
  write("broken.trajectory.json", "{\"format\": \"cotransport.trajectory/1\", \"frames\": [-nan]}");
  const SiteResult site = write_site(dir_);
  EXPECT_EQ(site.listed, 1u);
  ASSERT_EQ(site.skipped.size(), 1u);
  EXPECT_EQ(site.skipped[0].rfind((dir_ / "broken.trajectory.json").string() + ": not valid JSON", 0), 0u)
      << site.skipped[0];
  EXPECT_EQ(listed(), std::vector<std::string>{"test-box"});
  EXPECT_FALSE(fs::exists(dir_ / "broken.packed.json"));
}

// The probe's defect 5: the index linked to a file named `javascript:...`.
TEST_F(SiteTest, ATrajectoryFileNamedOtherThanARunIsLeftOut) {
  fs::copy_file(trajectory_file("test-box"),
                dir_ / "javascript:document.body.setAttribute('data-pwned','9').trajectory.json");
  const SiteResult site = write_site(dir_);
  EXPECT_EQ(site.listed, 1u);
  ASSERT_EQ(site.skipped.size(), 1u);
  EXPECT_NE(site.skipped[0].find("file name: must be 1 to 100 letters"), std::string::npos) << site.skipped[0];
  EXPECT_EQ(text_of("runs.json").find("javascript"), std::string::npos);
}

// `run` lists its run from memory: the same files as a rebuild from the trajectory files.
TEST_F(SiteTest, AnUpdateFromMemoryWritesWhatARebuildWrites) {
  write_site(dir_);
  const TrajectoryDocument run = add_run("second");
  update_site(dir_, run, trajectory_file("second"));
  const std::string packed = text_of("second.packed.json");
  const std::string list = text_of("runs.json");
  const std::string index = text_of("index.html");
  write_site(dir_);
  EXPECT_EQ(text_of("second.packed.json"), packed);
  EXPECT_EQ(text_of("runs.json"), list);
  EXPECT_EQ(text_of("index.html"), index);
}

// An update reads no other trajectory: its cost does not grow with the folder.
TEST_F(SiteTest, AnUpdateReadsNoOtherRun) {
  write_site(dir_);
  // Not a trajectory any more, but still listed: a rebuild would drop it with a warning.
  write("test-box.trajectory.json", "not JSON");
  const TrajectoryDocument run = add_run("second");
  const SiteResult site = update_site(dir_, run, trajectory_file("second"));
  EXPECT_TRUE(site.skipped.empty());
  EXPECT_EQ(listed(), (std::vector<std::string>{"second", "test-box"}));
  // A run whose file is gone leaves the list at the next update.
  fs::remove(trajectory_file("test-box"));
  update_site(dir_, run, trajectory_file("second"));
  EXPECT_EQ(listed(), std::vector<std::string>{"second"});
}

TEST_F(SiteTest, AFolderWithoutARunListIsRebuiltWhole) {
  const TrajectoryDocument run = add_run("second");
  const SiteResult site = update_site(dir_, run, trajectory_file("second"));
  EXPECT_EQ(site.listed, 2u);
  EXPECT_EQ(listed(), (std::vector<std::string>{"second", "test-box"}));
  for (const char* file : {"viewer.html", "viewer.js", "style.css", "index.html", "test-box.packed.json"})
    EXPECT_TRUE(fs::exists(dir_ / file)) << file;
  // The run's own files as a rebuild from its trajectory file writes them.
  const std::string packed = text_of("second.packed.json");
  const std::string list = text_of("runs.json");
  write_site(dir_);
  EXPECT_EQ(text_of("second.packed.json"), packed);
  EXPECT_EQ(text_of("runs.json"), list);
}

// The rebuild of a folder without a run list takes the updated run as the
// command has it: reading back the file it just wrote was a third of a
// whole `run` of paper-2 over 200 s into a new folder (docs/benchmarks.md).
TEST_F(SiteTest, AFirstUpdateDoesNotReadItsOwnRunBack) {
  const TrajectoryDocument run = add_run("second");
  // Its file no longer reads as a trajectory: a rebuild that read it back would leave it out.
  write("second.trajectory.json", "not JSON");
  const SiteResult site = update_site(dir_, run, trajectory_file("second"));
  EXPECT_TRUE(site.skipped.empty()) << site.skipped.front();
  EXPECT_EQ(listed(), (std::vector<std::string>{"second", "test-box"}));
}

// Runs side by side into one folder (the probe ran 40) must not drop each other's entries.
TEST_F(SiteTest, UpdatesSideBySideLoseNoRun) {
  write_site(dir_);
  constexpr int kRuns = 8;
  std::vector<TrajectoryDocument> runs;
  for (int i = 0; i < kRuns; ++i) runs.push_back(add_run("run-" + std::to_string(i)));
  std::vector<pid_t> children;
  for (int i = 0; i < kRuns; ++i) {
    const pid_t child = ::fork();
    if (child == 0) {
      try {
        update_site(dir_, runs[i], trajectory_file("run-" + std::to_string(i)));
        ::_exit(0);
      } catch (...) {
        ::_exit(1);
      }
    }
    children.push_back(child);
  }
  for (const pid_t child : children) {
    int status = 0;
    ::waitpid(child, &status, 0);
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
  EXPECT_EQ(listed().size(), static_cast<std::size_t>(kRuns + 1));
}

// Runs of the box scenario `doc`, written and read back: the trajectory as read and its packed form.
std::pair<Trajectory, PackedTrajectory> packed_run(const json& doc, const std::string& test) {
  const fs::path dir = fs::temp_directory_path() / ("cotransport-" + test + "-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const Scenario scenario = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const MassProperties mass = compute_mass_properties(scenario);
  const TrajectoryDocument read =
      read_trajectory_document(write_trajectory_file(dir, simulate(scenario, mass), scenario, mass));
  fs::remove_all(dir);
  return {read.trajectory, pack_trajectory(read)};
}

float float_at(const PackedTrajectory& packed, std::size_t at) {
  float value;
  std::memcpy(&value, packed.frames.data() + at, sizeof value);
  return value;
}

// Per frame: t, the payload's position and orientation, the robot positions.
std::size_t plain_frame_bytes(std::size_t robots) { return 8 + 4 * (3 + 4 + 3 * robots); }
// With loads, each robot's grip force and the internal force.
std::size_t load_frame_bytes(const Trajectory& run) {
  return run.internal_force.empty() ? 0 : 4 * (3 * run.robot_count() + 1);
}

// The packed frames of a run with robot effects carry its applied forces,
// states and clipped flags after the robot positions and the load columns; a
// run without effects has no effect columns, and its header no robot_effects.
TEST(PackedTrajectoryTest, RobotEffectColumnsFollowTheOthersOnlyWithEffects) {
  const auto [plain_run, plain] = packed_run(test::box_scenario(), "packed-effects-test");
  const std::size_t robots = plain_run.robot_count();
  const std::size_t frames = plain_run.frame_count();
  EXPECT_FALSE(plain.header["frames"].contains("robot_effects"));
  EXPECT_EQ(plain.frames.size(), frames * (plain_frame_bytes(robots) + load_frame_bytes(plain_run)));

  json doc = test::box_scenario();
  doc["robot"]["thrust_limit"] = {0.3, 0.2, 0.25};
  doc["faults"] = {{{"robot", 2}, {"time", 0.5}, {"mode", "stuck"}}};
  const auto [run, packed] = packed_run(doc, "packed-effects-test");
  EXPECT_EQ(packed.header["frames"]["robot_effects"], true);
  const std::size_t forces_at = frames * (plain_frame_bytes(robots) + load_frame_bytes(run));
  ASSERT_EQ(packed.frames.size(), forces_at + frames * (4 * 3 * robots + 2 * robots));
  ASSERT_LE(frames, kPackedBlockFrames);  // one block: its columns at offsets of `frames` rows
  const std::size_t states_at = forces_at + frames * 4 * 3 * robots;
  const std::size_t clipped_at = states_at + frames * robots;
  const auto byte = [&](std::size_t at) { return static_cast<std::uint8_t>(packed.frames[at]); };
  bool some_clipped = false;
  for (std::size_t k = 0; k < frames; ++k) {
    for (std::size_t i = 0; i < robots; ++i) {
      ASSERT_EQ(byte(states_at + k * robots + i), run.robot_states[k][i]) << k << ", " << i;
      ASSERT_EQ(byte(clipped_at + k * robots + i), run.robot_clipped[k][i]) << k << ", " << i;
      some_clipped = some_clipped || run.robot_clipped[k][i] == 1;
      for (std::size_t j = 0; j < 3; ++j)
        ASSERT_EQ(float_at(packed, forces_at + 4 * ((k * robots + i) * 3 + j)),
                  static_cast<float>(run.robot_forces[k][i][j]))
            << k << ", " << i << ", " << j;
    }
  }
  EXPECT_TRUE(some_clipped) << "the limit never clipped: the test shows nothing";
  EXPECT_EQ(run.robot_states.back()[2], static_cast<std::uint8_t>(RobotState::kStuck));
}

// The packed frames of a run carry each robot's grip force and the internal
// force right after the robot positions (frames.loads); a trajectory from
// before loads existed (no summary.loads, no load columns) is packed as
// before, with no loads key.
TEST(PackedTrajectoryTest, LoadColumnsFollowTheRobotPositionsAndOldRunsKeepTheirLayout) {
  const auto [run, packed] = packed_run(test::box_scenario(), "packed-loads-test");
  const std::size_t robots = run.robot_count();
  const std::size_t frames = run.frame_count();
  ASSERT_EQ(run.internal_force.size(), frames) << "a new run has loads";
  EXPECT_EQ(packed.header["frames"]["loads"], true);
  EXPECT_TRUE(packed.header["trajectory"]["summary"].contains("loads"));
  ASSERT_EQ(packed.frames.size(), frames * (plain_frame_bytes(robots) + 4 * (3 * robots + 1)));
  ASSERT_LE(frames, kPackedBlockFrames);
  const std::size_t grip_at = frames * plain_frame_bytes(robots);
  const std::size_t internal_at = grip_at + frames * 4 * 3 * robots;
  for (std::size_t k = 0; k < frames; ++k) {
    ASSERT_EQ(float_at(packed, internal_at + 4 * k), static_cast<float>(run.internal_force[k])) << k;
    for (std::size_t i = 0; i < robots; ++i)
      for (std::size_t j = 0; j < 3; ++j)
        ASSERT_EQ(float_at(packed, grip_at + 4 * ((k * robots + i) * 3 + j)),
                  static_cast<float>(run.grip_forces[k][i][j]))
            << k << ", " << i << ", " << j;
  }

  TrajectoryDocument old{run, packed.header["trajectory"]};
  old.header["summary"].erase("loads");
  old.trajectory.summary.loads.reset();
  old.trajectory.grip_forces.clear();
  old.trajectory.grip_moments.clear();
  old.trajectory.internal_force.clear();
  const PackedTrajectory old_packed = pack_trajectory(old);
  EXPECT_FALSE(old_packed.header["frames"].contains("loads"));
  EXPECT_EQ(old_packed.frames.size(), frames * plain_frame_bytes(robots));
  EXPECT_EQ(old_packed.frames.substr(0, grip_at), packed.frames.substr(0, grip_at));
}

// With a moving target r(t) and with obstacles the clearance follow the load
// columns; the contacts and those between frames, of any number per frame,
// go in the header with their frame; a run without them packs as before.
TEST(PackedTrajectoryTest, ReferenceAndClearanceFollowTheLoadsAndContactsGoInTheHeader) {
  auto [run, plain] = packed_run(test::box_scenario(), "packed-obstacles-test");
  const std::size_t robots = run.robot_count();
  const std::size_t frames = run.frame_count();
  ASSERT_LE(frames, kPackedBlockFrames);
  EXPECT_FALSE(plain.header["frames"].contains("reference"));
  EXPECT_FALSE(plain.header["frames"].contains("contacts"));
  EXPECT_FALSE(plain.header["frames"].contains("contacts_between"));
  TrajectoryDocument doc{run, plain.header["trajectory"]};
  Trajectory& tr = doc.trajectory;
  PayloadPart sphere;
  sphere.kind = PayloadPart::Kind::kSphere;
  sphere.radius = 0.5;
  tr.geometry.obstacles = {{"rock", sphere}};
  tr.summary.obstacles = ObstaclesSummary{};
  for (std::size_t k = 0; k < frames; ++k) {
    tr.reference_position.emplace_back(0.1 * static_cast<double>(k), 1.0, 2.0);
    tr.clearance.push_back(0.01 * static_cast<double>(k));
    tr.clearance_pair.push_back({0, kPayloadPart});
    tr.contacts.emplace_back();
    tr.contacts_between.emplace_back();
  }
  tr.contacts[3] = {{0, kPayloadPart, Vec3(1, 2, 3), Vec3::UnitX(), 1.0}, {0, 2, Vec3(4, 5, 6), Vec3::UnitY(), 2.0}};
  tr.contacts_between[1] = {{0, 1, Vec3(7, 8, 9), Vec3::UnitZ(), 3.0}};
  const PackedTrajectory packed = pack_trajectory(doc);
  EXPECT_EQ(packed.header["frames"]["reference"], true);
  EXPECT_EQ(packed.header["frames"]["contacts"],
            json::parse(R"([{"frame": 3, "obstacle": 0, "part": "payload", "point": [1, 2, 3]},
                            {"frame": 3, "obstacle": 0, "part": 2, "point": [4, 5, 6]}])"));
  EXPECT_EQ(packed.header["frames"]["contacts_between"],
            json::parse(R"([{"frame": 1, "obstacle": 0, "part": 1, "point": [7, 8, 9]}])"));
  const std::size_t reference_at = frames * (plain_frame_bytes(robots) + load_frame_bytes(run));
  const std::size_t clearance_at = reference_at + frames * 12;
  ASSERT_EQ(packed.frames.size(), clearance_at + frames * 4);
  for (std::size_t k = 0; k < frames; ++k) {
    ASSERT_EQ(float_at(packed, clearance_at + 4 * k), static_cast<float>(tr.clearance[k])) << k;
    for (std::size_t j = 0; j < 3; ++j)
      ASSERT_EQ(float_at(packed, reference_at + 4 * (3 * k + j)), static_cast<float>(tr.reference_position[k][j])) << k;
  }
  EXPECT_EQ(packed.frames.substr(0, reference_at), plain.frames);
}

}  // namespace
}  // namespace cot
