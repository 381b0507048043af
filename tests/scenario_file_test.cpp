// Scenario loading: every field of the format, and every class of bad input
// rejected with a message naming the file, the key path and the value.

#include "app/scenario/scenario_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

class ScenarioFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("cotransport-scenario-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) {
    const auto path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  Scenario load(const json& document) { return load_scenario(write("s.json", document.dump())); }

  // Loading must fail with a message holding every one of `parts`.
  void expect_error(const json& document, std::initializer_list<std::string> parts) {
    expect_error_text(document.dump(), parts);
  }
  void expect_error_text(const std::string& text, std::initializer_list<std::string> parts) {
    const auto file = write("s.json", text);
    try {
      load_scenario(file);
      FAIL() << "no error for " << text.substr(0, 200);
    } catch (const InputError& e) {
      const std::string message = e.what();
      EXPECT_NE(message.find(file.string()), std::string::npos) << message;
      for (const auto& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    }
  }

  std::filesystem::path dir_;
};

TEST_F(ScenarioFileTest, LoadsTheSpecExampleWithDefaults) {
  json doc = test::box_scenario();
  doc.erase("simulation");
  doc["simulation"] = {{"duration", 120.0}};
  const Scenario s = load(doc);
  EXPECT_EQ(s.name, "test-box");
  EXPECT_EQ(s.title, "test-box");  // the name stands in for a missing title
  EXPECT_EQ(s.robots.size(), 3u);
  EXPECT_DOUBLE_EQ(s.simulation.timestep, 1.0 / 240.0);
  EXPECT_DOUBLE_EQ(s.simulation.output_rate, 30.0);
  EXPECT_TRUE(test::near(s.payload.velocity, Vec3::Zero(), 0.0));
  const auto& pd = std::get<controllers::PdGains>(s.controller);
  EXPECT_DOUBLE_EQ(pd.kp, 0.5);
  EXPECT_DOUBLE_EQ(pd.kd, 5.0);
  EXPECT_FALSE(s.expect);
}

TEST_F(ScenarioFileTest, ReadsEveryOptionalField) {
  json doc = test::box_scenario();
  doc["title"] = "<b>not markup</b>";
  doc["payload"]["inertia"] = {{2.0, 0.1, 0.0}, {0.1, 3.0, 0.0}, {0.0, 0.0, 4.0}};
  doc["payload"]["velocity"] = {0.1, 0.0, -0.2};
  doc["payload"]["angular_velocity"] = {0.0, 0.3, 0.0};
  doc["robots"][0]["grip"] = {0.6, 0.2, 0.0};
  doc["simulation"]["output_rate"] = 10.0;
  doc["expect"] = {{"final_error_norm", 0.1}, {"tolerance", 1e-6}, {"settled", true}, {"settling_time_max", 50.0}};
  const Scenario s = load(doc);
  EXPECT_EQ(s.title, "<b>not markup</b>");
  ASSERT_TRUE(s.payload.inertia);
  EXPECT_DOUBLE_EQ((*s.payload.inertia)(0, 1), 0.1);
  EXPECT_TRUE(test::near(s.payload.angular_velocity, Vec3(0, 0.3, 0), 0.0));
  ASSERT_TRUE(s.robots[0].grip);
  ASSERT_TRUE(s.expect);
  EXPECT_EQ(s.expect->settled, true);
  EXPECT_DOUBLE_EQ(*s.expect->settling_time_max, 50.0);
  // What we write back is a valid scenario that loads to the same thing.
  const Scenario again = load(json::parse(scenario_to_json(s).dump()));
  EXPECT_EQ(scenario_to_json(again).dump(), scenario_to_json(s).dump());
}

TEST_F(ScenarioFileTest, EveryShapeLoads) {
  write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const json shapes[] = {
      {{"type", "box"}, {"size", {1, 2, 3}}},
      {{"type", "sphere"}, {"radius", 0.5}},
      {{"type", "cylinder"}, {"radius", 0.3}, {"length", 1.0}, {"axis", "x"}},
      {{"type", "mesh"}, {"file", "tet.obj"}, {"scale", {2, 2, 2}}},
      {{"type", "compound"},
       {"parts",
        {{{"shape", {{"type", "sphere"}, {"radius", 0.2}}}, {"position", {1, 0, 0}}, {"mass", 12.0}},
         {{"shape", {{"type", "box"}, {"size", {1, 1, 1}}}},
          {"position", {0, 0, 0}},
          {"orientation", {0, 0, 1}},
          {"mass", 8.0}}}}},
  };
  for (const auto& shape : shapes) {
    json doc = test::box_scenario();
    doc["payload"]["shape"] = shape;
    EXPECT_NO_THROW(load(doc)) << shape.dump();
  }
}

TEST_F(ScenarioFileTest, InwardFacingMeshIsTurnedOutward) {
  write("inward.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 2 3\nf 1 4 2\nf 1 3 4\nf 2 4 3\n");
  json doc = test::box_scenario();
  doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "inward.obj"}};
  const Scenario s = load(doc);
  EXPECT_NEAR(volume(s.payload.shape), 1.0 / 6.0, 1e-15);
}

TEST_F(ScenarioFileTest, RejectsWrongFormatAndNames) {
  json doc = test::box_scenario();
  doc["format"] = "cotransport.scenario/2";
  expect_error(doc, {"format", "cotransport.scenario/2"});
  for (const std::string bad : {"../escape", "a/b", "", ".", "has space", "nul\u0001"}) {
    doc = test::box_scenario();
    doc["name"] = bad;
    expect_error(doc, {"name:", "letters, digits"});
  }
}

TEST_F(ScenarioFileTest, RejectsUnknownAndMissingKeys) {
  json doc = test::box_scenario();
  doc["payload"]["colour"] = "red";
  expect_error(doc, {"payload.colour", "unknown key"});
  doc = test::box_scenario();
  doc["robots"][1]["mass"] = 1.0;
  expect_error(doc, {"robots[1].mass", "unknown key"});
  doc = test::box_scenario();
  doc["payload"].erase("mass");
  expect_error(doc, {"payload.mass", "missing"});
  doc = test::box_scenario();
  doc.erase("target");
  expect_error(doc, {"target", "missing"});
}

TEST_F(ScenarioFileTest, RejectsWrongTypesRangesAndLengths) {
  struct Case {
    json::json_pointer pointer;
    json value;
    std::vector<std::string> expected;
  };
  const Case cases[] = {
      {json::json_pointer("/payload/mass"), -1.0, {"payload.mass", "must be > 0", "-1"}},
      {json::json_pointer("/payload/mass"), "heavy", {"payload.mass", "must be a number", "\"heavy\""}},
      {json::json_pointer("/payload/position"), {1.0, 2.0}, {"payload.position", "3 numbers", "[1.0,2.0]"}},
      {json::json_pointer("/payload/orientation/2"), "x", {"payload.orientation[2]", "must be a number"}},
      {json::json_pointer("/payload/shape/size/1"), 0.0, {"payload.shape.size[1]", "must be > 0"}},
      {json::json_pointer("/payload/shape/type"), "cone", {"payload.shape.type", "\"cone\""}},
      {json::json_pointer("/robot/size"), -0.3, {"robot.size", "must be > 0"}},
      {json::json_pointer("/robots"), json::array(), {"robots", "at least one"}},
      {json::json_pointer("/controller/kd"), 0.0, {"controller.kd", "must be > 0"}},
      {json::json_pointer("/controller/type"), "pid", {"controller.type", "\"pid\""}},
      {json::json_pointer("/simulation/timestep"), 2.0, {"simulation.timestep", "<= simulation.duration"}},
      {json::json_pointer("/simulation/duration"), 1e13, {"simulation.duration", "more than fits in memory"}},
      {json::json_pointer("/simulation/output_rate"), 1000.0, {"simulation.output_rate", "1 / simulation.timestep"}},
      {json::json_pointer("/payload/inertia"), {1.0, 1.0, 5.0}, {"payload.inertia", "I1 + I2 >= I3"}},
      {json::json_pointer("/payload/inertia"), {{1, 0, 0}, {0.5, 1, 0}, {0, 0, 1}}, {"payload.inertia", "symmetric"}},
      {json::json_pointer("/payload/inertia"),
       {{1, 2, 0}, {2, 1, 0}, {0, 0, 1}},
       {"payload.inertia", "positive definite"}},
      {json::json_pointer("/expect"), {{"final_error_norm", 0.1}}, {"expect.tolerance", "missing"}},
      {json::json_pointer("/title"), 7, {"title", "must be a string"}},
  };
  for (const auto& c : cases) {
    json doc = test::box_scenario();
    doc[c.pointer] = c.value;
    const auto file = write("s.json", doc.dump());
    try {
      load_scenario(file);
      ADD_FAILURE() << "no error for " << c.pointer.to_string() << " = " << c.value.dump();
    } catch (const InputError& e) {
      for (const auto& part : c.expected) EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  }
}

TEST_F(ScenarioFileTest, RejectsNonFiniteNumbersAndBrokenJson) {
  std::string text = test::box_scenario().dump();
  text.replace(text.find("20.0"), 4, "1e999");
  expect_error_text(text, {"must be finite", "1e999"});
  expect_error_text("{\"format\": ", {"not valid JSON"});
  expect_error_text("{\"a\": NaN}", {"not valid JSON"});
}

TEST_F(ScenarioFileTest, RejectsMissingOpenAndEmptyMeshes) {
  json doc = test::box_scenario();
  doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "nowhere.obj"}};
  expect_error(doc, {"payload.shape.file", "cannot open", "nowhere.obj"});
  write("open.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\n");
  doc["payload"]["shape"]["file"] = "open.obj";
  expect_error(doc, {"payload.shape.file", "not a closed surface", "hole"});
  write("flat.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nf 1 3 2\n");
  doc["payload"]["shape"]["file"] = "flat.obj";
  expect_error(doc, {"payload.shape.file", "encloses no volume"});
  write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n");
  doc["payload"]["shape"]["file"] = "bad.obj";
  expect_error(doc, {"payload.shape.file", "bad.obj:3", "does not exist"});
}

TEST_F(ScenarioFileTest, RejectsCompoundMassesThatDoNotAddUp) {
  json doc = test::box_scenario();
  const json sphere = {{"type", "sphere"}, {"radius", 0.2}};
  doc["payload"]["shape"] = {{"type", "compound"},
                             {"parts",
                              {{{"shape", sphere}, {"position", {1, 0, 0}}, {"mass", 5.0}},
                               {{"shape", sphere}, {"position", {-1, 0, 0}}, {"mass", 5.0}}}}};
  expect_error(doc, {"payload.shape.parts", "add up to 10", "payload.mass is 20"});
  doc["payload"]["shape"]["parts"][1].erase("mass");
  expect_error(doc, {"payload.shape.parts", "every part or for none"});
}

}  // namespace
}  // namespace cot
