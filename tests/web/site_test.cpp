// The site export and the videos beside its runs: the schedule of a video's
// sidecar reaches the run list and the packed run (and so the viewer); a
// video without one is listed as before; a broken sidecar is refused.

#include "app/site/site.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "app/common/json_node.h"
#include "app/render/video_sidecar.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/trajectory_json.h"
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
  render::VideoSchedule schedule;
  schedule.file = "test-box.mp4";
  schedule.codec = "h264";
  schedule.width = 320;
  schedule.height = 180;
  schedule.fps = 30;
  schedule.frames = 31;
  schedule.first_time = 0.0;
  schedule.last_time = 1.0;
  render::write_video_sidecar(render::video_sidecar_path(dir_, "test-box"), schedule);
  write_site(dir_);
  EXPECT_EQ(listed_run()["video_schedule"], json::parse(kSchedule));
}

TEST_F(SiteVideoTest, AVideoWithoutSidecarIsListedWithNoSchedule) {
  write("test-box.webm", "the video's bytes");
  write_site(dir_);
  EXPECT_EQ(listed_run()["video"], "test-box.webm");
  EXPECT_TRUE(listed_run()["video_schedule"].is_null());
  EXPECT_TRUE(packed_run()["video_schedule"].is_null());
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
    try {
      write_site(dir_);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& error) {
      EXPECT_EQ(std::string(error.what()).rfind(file + ": " + problem, 0), 0u)
          << "message: " << error.what() << "\nexpected it to start with: " << file << ": " << problem;
    }
  }
}

}  // namespace
}  // namespace cot
