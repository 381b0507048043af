// Scenario loading: every field of the format, and every class of bad input
// rejected with a message naming the file, the key path and the value.

#include "app/scenario/scenario_file.h"

#include <gtest/gtest.h>

#include <fstream>

#include "app/scenario/obj_mesh.h"
#include "app/scenario/payload_surface.h"
#include "scenario_file_fixture.h"
#include "test_support.h"

namespace cot {
namespace {

using nlohmann::json;

using ScenarioFileTest = test::ScenarioFileFixture;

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
  const double kp = s.controller.gain("kp"), kd = s.controller.gain("kd");
  EXPECT_DOUBLE_EQ(kp, 0.5);
  EXPECT_DOUBLE_EQ(kd, 5.0);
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
  doc["expect"] = {{"final_error_norm", 0.1},   {"tolerance", 1e-6},     {"settled", true},
                   {"settling_time_max", 50.0}, {"max_grip_force", 2.5}, {"max_internal_force", 4.0}};
  const Scenario s = load(doc);
  EXPECT_EQ(s.title, "<b>not markup</b>");
  ASSERT_TRUE(s.payload.inertia);
  EXPECT_DOUBLE_EQ((*s.payload.inertia)(0, 1), 0.1);
  EXPECT_TRUE(test::near(s.payload.angular_velocity, Vec3(0, 0.3, 0), 0.0));
  ASSERT_TRUE(s.robots[0].grip);
  ASSERT_TRUE(s.expect);
  EXPECT_EQ(s.expect->settled, true);
  EXPECT_DOUBLE_EQ(*s.expect->settling_time_max, 50.0);
  EXPECT_EQ(s.expect->max_grip_force, 2.5);
  EXPECT_EQ(s.expect->max_internal_force, 4.0);
  EXPECT_EQ(scenario_to_json(s)["expect"]["max_internal_force"], 4.0);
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
  for (const std::string& bad : std::vector<std::string>{"../escape", "a/b", "", ".", "..", "...", ".hidden",
                                                         "has space", "nul\u0001", "a\\b", std::string(101, 'a')}) {
    doc = test::box_scenario();
    doc["name"] = bad;
    expect_error(doc, {"name:", "letters, digits"});
  }
}

TEST_F(ScenarioFileTest, NamesMayHoldDotsAfterTheFirstCharacter) {
  // Output files are <name>.trajectory.json and the like in the output
  // folder: without '/' and a leading '.', no name can reach another folder
  // or hide its files.
  for (const std::string& good : std::vector<std::string>{"kp-0.5", "a.b.c", "x..y", "v1.", std::string(100, 'a')}) {
    json doc = test::box_scenario();
    doc["name"] = good;
    EXPECT_EQ(load(doc).name, good);
  }
}

// The probe's defect 5: a 100,000-character title took 73 s to render, cut
// one byte at a time on every frame. Titles are at most 256 bytes.
TEST_F(ScenarioFileTest, TitlesAreAtMost256Bytes) {
  json doc = test::box_scenario();
  doc["title"] = std::string(254, 't') + "é";  // 256 bytes
  EXPECT_EQ(load(doc).title.size(), 256u);
  doc["title"] = std::string(257, 't');
  expect_error(doc, {"title: must be at most 256 bytes"});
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
      {json::json_pointer("/simulation/duration"), 1e5, {"simulation.duration", "more than fits in memory"}},
      {json::json_pointer("/simulation/output_rate"), 1000.0, {"simulation.output_rate", "1 / simulation.timestep"}},
      {json::json_pointer("/payload/inertia"), {1.0, 1.0, 5.0}, {"payload.inertia", "I1 + I2 >= I3"}},
      {json::json_pointer("/payload/inertia"), {1.0, 1.0, 1e-13}, {"payload.inertia", "too far apart"}},
      {json::json_pointer("/payload/inertia"), {{1, 0, 0}, {0.5, 1, 0}, {0, 0, 1}}, {"payload.inertia", "symmetric"}},
      {json::json_pointer("/payload/inertia"),
       {{1, 2, 0}, {2, 1, 0}, {0, 0, 1}},
       {"payload.inertia", "positive definite"}},
      {json::json_pointer("/expect"), {{"final_error_norm", 0.1}}, {"expect.tolerance", "missing"}},
      {json::json_pointer("/title"), 7, {"title", "must be a string"}},
      {json::json_pointer("/expect"),
       {{"final_error_norm", 0.1}, {"tolerance", 1e-6}, {"max_grip_force", -2.0}},
       {"s.json", "expect.max_grip_force", "must be > 0", "-2"}},
      {json::json_pointer("/expect"),
       {{"final_error_norm", 0.1}, {"tolerance", 1e-6}, {"max_grip_force", 0.0}},
       {"s.json", "expect.max_grip_force", "must be > 0"}},
      {json::json_pointer("/expect"),
       {{"final_error_norm", 0.1}, {"tolerance", 1e-6}, {"max_internal_force", "a lot"}},
       {"s.json", "expect.max_internal_force", "must be a number", "\"a lot\""}},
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

// Probe defect 10: finite but extreme values used to pass the loader and
// fail in physics ("inertia tensor is not symmetric/positive definite")
// with no key; each is now refused at its key with the documented range.
TEST_F(ScenarioFileTest, RejectsExtremeValuesAtTheirKeys) {
  struct Case {
    json::json_pointer pointer;
    json value;
    std::string expected;
  };
  const Case cases[] = {
      {json::json_pointer("/robot/mass"), 1e308, "robot.mass: must be in [1e-06, 1e+09]"},
      {json::json_pointer("/robot/mass"), 1e-300, "robot.mass: must be in [1e-06, 1e+09]"},
      {json::json_pointer("/payload/mass"), 1e300, "payload.mass: must be in [1e-06, 1e+09]"},
      {json::json_pointer("/payload/shape/size"),
       {1e300, 1.0, 1.0},
       "payload.shape.size[0]: must be in [1e-06, 10000]"},
      {json::json_pointer("/payload/position"), {1e9, 0.0, 0.0}, "payload.position[0]: must be in [-1e+06, 1e+06]"},
      {json::json_pointer("/target/2"), -1e15, "target[2]: must be in [-1e+06, 1e+06]"},
      {json::json_pointer("/robots/1/position"), {1e9, 0.0, 0.0}, "robots[1].position[0]: must be in [-10000, 10000]"},
      {json::json_pointer("/robots/0/grip/1"), 1e15, "robots[0].grip[1]: must be in [-10000, 10000]"},
      {json::json_pointer("/payload/velocity"), {1e300, 0.0, 0.0}, "payload.velocity[0]: must be in [-10000, 10000]"},
      {json::json_pointer("/payload/angular_velocity"),
       {0.0, 1e4, 0.0},
       "payload.angular_velocity[1]: must be in [-1000, 1000]"},
      {json::json_pointer("/payload/orientation"),
       {0.0, 1e300, 0.0},
       "payload.orientation[1]: must be in [-1000, 1000]"},
      {json::json_pointer("/payload/inertia"), {1e300, 1e300, 1e300}, "payload.inertia[0]: must be in [-1e+20, 1e+20]"},
      {json::json_pointer("/controller/kp"), 1e308, "controller.kp: must be <= 1e+09"},
      {json::json_pointer("/controller/kd"), 1e308, "controller.kd: must be <= 1e+09"},
  };
  for (const auto& c : cases) {
    json doc = test::box_scenario();
    doc["robots"][0]["grip"] = {0.6, 0.2, 0.0};
    doc[c.pointer] = c.value;
    expect_error(doc, {c.expected});
  }
  write("tet.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  json mesh_doc = test::box_scenario();
  mesh_doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "tet.obj"}, {"scale", 1e5}};
  expect_error(mesh_doc, {"payload.shape.file", "vertex coordinate beyond ±10000 m once scaled"});
  mesh_doc["payload"]["shape"]["scale"] = {1.0, 1e300, 1.0};
  expect_error(mesh_doc, {"payload.shape.scale[1]: must be in [1e-06, 1e+06]"});

  // In range, but together a team whose inertia the integrator cannot use:
  // a heavy robot far out on a tiny payload, all robots on one line.
  json doc = test::box_scenario();
  doc["payload"]["shape"]["size"] = {1e-6, 1e-6, 1e-6};
  doc["payload"]["mass"] = 1e-6;
  doc["robot"]["mass"] = 1e9;
  doc["robots"] = {{{"position", {1e4, 0, 0}}}, {{"position", {-1e4, 0, 0}}}};
  expect_error(doc, {"robots: with robot.mass and the payload", "team inertia about C", "too far apart"});
}

TEST_F(ScenarioFileTest, RejectsTimingsWithNoSaneFrameSchedule) {
  struct Case {
    json simulation;
    std::string expected;
  };
  const Case cases[] = {
      // Probe defect 4: the frame schedule's step numbers overflowed.
      {{{"duration", 10.0}, {"output_rate", 1e-17}}, "simulation.output_rate: must be >= 1 / simulation.duration"},
      {{{"duration", 1e-300}, {"timestep", 1e-300}}, "simulation.timestep: must be in [1e-06, 1e+06]"},
      // Probe defect 8: frame times, written to 1 ns, all rounded to 0.
      {{{"duration", 1e-10}, {"timestep", 1e-10}}, "simulation.timestep: must be in [1e-06, 1e+06]"},
      // 1e9 steps: the documented cap is 1e8.
      {{{"duration", 1e5}, {"timestep", 1e-4}, {"output_rate", 1e-3}}, "simulation.duration: needs 1e+09 steps"},
      {{{"duration", 1e7}}, "simulation.duration: must be <= 1e+06"},
  };
  for (const auto& c : cases) {
    json doc = test::box_scenario();
    doc["simulation"] = c.simulation;
    expect_error(doc, {c.expected});
  }
  json doc = test::box_scenario();
  doc["simulation"] = {{"duration", 1e-6}, {"timestep", 1e-6}, {"output_rate", 1e6}};
  EXPECT_NO_THROW(load(doc));
}

TEST_F(ScenarioFileTest, RejectsNonFiniteNumbersAndBrokenJson) {
  std::string text = test::box_scenario().dump();
  text.replace(text.find("20.0"), 4, "1e999");
  expect_error_text(text, {"payload.mass: must be a number within double range", "1e999"});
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

// Probe defect 9: /dev/zero was read until memory ran out.
TEST_F(ScenarioFileTest, RejectsMeshFilesThatAreNotRegularOrTooLarge) {
  json doc = test::box_scenario();
  doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "/dev/zero"}};
  expect_error(doc, {"payload.shape.file", "not a regular file"});
  doc["payload"]["shape"]["file"] = ".";
  expect_error(doc, {"payload.shape.file", "not a regular file"});
  const auto huge = write("huge.obj", "");
  std::filesystem::resize_file(huge, kMaxMeshFileBytes + 1);  // sparse: costs no disk
  doc["payload"]["shape"]["file"] = "huge.obj";
  expect_error(doc, {"payload.shape.file", "more than the limit of " + std::to_string(kMaxMeshFileBytes)});
}

// An OBJ cube from (lo, lo, lo) to (hi, hi, hi), its vertices numbered from
// `first`, faces wound outward or inward.
std::string obj_cube(double lo, double hi, int first, bool outward) {
  std::string text;
  for (int i = 0; i < 8; ++i)
    text += "v " + std::to_string(i & 1 ? hi : lo) + " " + std::to_string(i & 2 ? hi : lo) + " " +
            std::to_string(i & 4 ? hi : lo) + "\n";
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    text += "f";
    for (int k = 0; k < 4; ++k) text += " " + std::to_string(first + q[outward ? k : 3 - k]);
    text += "\n";
  }
  return text;
}

// Probe defect 7: separate pieces wound differently gave a centre of mass
// outside both and negative moments; overlapping pieces counted twice.
TEST_F(ScenarioFileTest, MeshPiecesMustBoundOneSolid) {
  json doc = test::box_scenario();
  doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "pieces.obj"}};
  const auto load_pieces = [&](const std::string& obj) {
    write("pieces.obj", obj);
    return load(doc);
  };
  // Two separate outward cubes, and a cube with an inward cavity, are solids.
  EXPECT_NEAR(volume(load_pieces(obj_cube(0, 1, 1, true) + obj_cube(2, 3, 9, true)).payload.shape), 2.0, 1e-12);
  EXPECT_NEAR(volume(load_pieces(obj_cube(0, 3, 1, true) + obj_cube(1, 2, 9, false)).payload.shape), 26.0, 1e-12);
  // The same, both wound inward, is turned outward as a whole.
  EXPECT_NEAR(volume(load_pieces(obj_cube(0, 1, 1, false) + obj_cube(2, 3, 9, false)).payload.shape), 2.0, 1e-12);

  write("pieces.obj", obj_cube(0, 2, 1, true) + obj_cube(3, 4, 9, false));
  expect_error(doc, {"payload.shape.file", "the piece with vertex 9 is wound inward but lies inside no other piece"});
  write("pieces.obj", obj_cube(0, 3, 1, true) + obj_cube(1, 2, 9, true));
  expect_error(doc,
               {"payload.shape.file", "the piece with vertex 9 lies inside another piece and is wound the same way"});
  write("pieces.obj", obj_cube(0, 2, 1, true) + obj_cube(1, 3, 9, true));
  expect_error(doc, {"payload.shape.file", "the piece with vertex 1 and the piece with vertex 9 cross each other"});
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

// `robots: {"surface": {...}}` places the team as a campaign's surface
// placement does, from the same sampler and a stream of the seed: 200
// robots with no list written out, each centre robot.size/2 off the
// surface, its grip on it; the echo lists them.
TEST_F(ScenarioFileTest, RobotsCanBePlacedOnThePayloadSurfaceFromASeedAndACount) {
  json doc = test::box_scenario();
  doc["robots"] = {{"surface", {{"count", 200}, {"seed", 7}}}};
  const Scenario s = load(doc);
  ASSERT_EQ(s.robots.size(), 200u);
  Random random({7});
  const std::vector<RobotSpec> expected =
      place_robots_on_surface(SurfaceSampler(s.payload.shape), 200, s.robot_size, random);
  for (std::size_t i = 0; i < 200; ++i) {
    EXPECT_EQ(s.robots[i].position, expected[i].position) << i;
    ASSERT_TRUE(s.robots[i].grip);
    // 1e-12 m: the nearest point is found by the same arithmetic in another order.
    const SurfacePoint nearest = nearest_surface_point(s.payload.shape, s.robots[i].position);
    EXPECT_NEAR((nearest.point - *s.robots[i].grip).norm(), 0.0, 1e-12) << i;
    EXPECT_NEAR((s.robots[i].position - *s.robots[i].grip).norm(), 0.5 * s.robot_size, 1e-12) << i;
  }
  EXPECT_EQ(scenario_to_json(s)["robots"].size(), 200u);
  doc["robots"]["surface"]["seed"] = 8;
  EXPECT_NE(load(doc).robots[0].position, s.robots[0].position);
  doc["robots"]["surface"].erase("seed");  // default 0
  EXPECT_EQ(load(doc).robots.size(), 200u);
  doc["robots"]["surface"]["count"] = 1000;  // the most
  EXPECT_EQ(load(doc).robots.size(), 1000u);
  doc["robots"]["surface"]["count"] = 1001;
  expect_error(doc, {"robots.surface.count", "1001"});
  doc["robots"]["surface"]["count"] = 0;
  expect_error(doc, {"robots.surface.count", "got 0"});
  doc["robots"]["surface"]["count"] = 2.5;
  expect_error(doc, {"robots.surface.count: must be a whole number of robots"});
  doc["robots"] = {{"surface", {{"count", 3}, {"colour", 1}}}};
  expect_error(doc, {"robots.surface", "colour"});
}

}  // namespace
}  // namespace cot
