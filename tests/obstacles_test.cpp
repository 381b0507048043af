// Obstacles (docs/obstacles.md): contacts and distances against closed
// forms, the scenario keys and their bad input, and what a run records.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <optional>
#include <random>

#include "app/analysis/regression.h"
#include "app/scenario/scenario_file.h"
#include "app/simulation/physics_obstacles.h"
#include "app/simulation/simulate.h"
#include "physics/rigid_assembly.h"
#include "recording_controller.h"
#include "scenario_file_fixture.h"
#include "test_support.h"

namespace cot {
namespace {

using Eigen::Vector3d;
using nlohmann::json;

constexpr double kDt = 1.0 / 240.0;

Eigen::Isometry3d at(const Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

// A body of one shape at `position` moving at `velocity`, with the inertia
// of a sphere of radius 0.2 (the shape decides only what touches).
physics::BodySpec one_part_body(const physics::CollisionGeometry& geometry, double mass, double inertia = 0.016) {
  physics::BodySpec spec;
  spec.mass = mass;
  spec.I_C_P = Eigen::Matrix3d::Identity() * inertia;
  spec.parts.push_back({geometry, Eigen::Isometry3d::Identity()});
  return spec;
}

physics::BodyState moving(const Vector3d& position, const Vector3d& velocity) {
  physics::BodyState s;
  s.X_WP = at(position);
  s.v_WC = velocity;
  return s;
}

// A wall: a box 0.2 thick in x whose face toward the origin is at x = 0.9.
physics::Obstacle wall() { return {physics::CollisionBox{Vector3d(0.1, 3.0, 3.0)}, at(Vector3d(1.0, 0.0, 0.0))}; }

constexpr double kRadius = 0.2;
constexpr double kSpeed = 0.5;
// The sphere starts 0.7 m from the wall's face: it touches at t = 1.4 s.
constexpr double kTouchTime = (0.9 - kRadius) / kSpeed;

struct Impact {
  double first_contact = -1.0;  // start of the first step with a contact
  double exit_speed = 0.0;      // v_x once the contact is over
  double deepest = 0.0;         // largest penetration at any step
};

Impact head_on(double restitution) {
  physics::RigidAssembly body(one_part_body(physics::CollisionSphere{kRadius}, 1.0),
                              moving(Vector3d::Zero(), Vector3d(kSpeed, 0, 0)), {wall()}, {restitution, 0.5});
  Impact out;
  for (int step = 0; step < 960; ++step) {  // 4 s
    out.deepest = std::max(out.deepest, -body.clearance().distance);
    body.step(kDt);
    if (out.first_contact < 0.0 && !body.contacts().empty()) out.first_contact = step * kDt;
  }
  out.exit_speed = body.state().v_WC.x();
  return out;
}

// Head-on at v: leaves at e·v. Tolerance 2 % of v ("within a few per cent"
// of the spec): the impulse is exact for one contact point; what remains is
// the split impulse's push-out, which adds no speed.
TEST(ObstaclePhysics, HeadOnImpactLeavesAtRestitutionTimesSpeed) {
  for (const double e : {0.0, 0.5, 1.0}) {
    const Impact impact = head_on(e);
    EXPECT_NEAR(impact.exit_speed, -e * kSpeed, 0.02 * kSpeed) << "e = " << e;
  }
}

// The first contact is the step in which the gap closes: Bullet pushes only
// once the sphere is touching or inside, so the first contact step starts
// within one step after the touch time.
TEST(ObstaclePhysics, FirstContactComesWhenTheGeometrySays) {
  const Impact impact = head_on(0.5);
  EXPECT_GE(impact.first_contact, kTouchTime - kDt);
  EXPECT_LE(impact.first_contact, kTouchTime + kDt);
}

// Nothing sinks in beyond the documented tolerance: one step's approach
// (v·dt) plus the collision margin.
TEST(ObstaclePhysics, NothingSinksInBeyondOneStepAndTheMargin) {
  for (const double e : {0.0, 0.5, 1.0}) {
    const Impact impact = head_on(e);
    EXPECT_GT(impact.deepest, 0.0) << "the test should reach the wall";
    EXPECT_LE(impact.deepest, kSpeed * kDt + physics::kCollisionMargin) << "e = " << e;
  }
}

// The clearance against closed forms at every step of a pass that never
// touches: sphere–box (centre to face minus radius) and box–box faces.
// Tolerance 1e-6 m: GJK's convergence in double precision; faces are exact
// (Bullet keeps a box's margin inside it).
TEST(ObstaclePhysics, ClearanceEqualsTheAnalyticDistance) {
  const Vector3d v(0.1, 0.2, 0.0);
  struct Case {
    physics::CollisionGeometry geometry;
    double half_width;  // extent toward the wall
  };
  for (const Case& c : {Case{physics::CollisionSphere{kRadius}, kRadius},
                        Case{physics::CollisionBox{Vector3d(0.25, 0.3, 0.2)}, 0.25}}) {
    physics::RigidAssembly body(one_part_body(c.geometry, 1.0), moving(Vector3d::Zero(), v), {wall()});
    for (int step = 0; step < 600; ++step) {
      const double x = body.state().X_WP.translation().x();
      const physics::Clearance clearance = body.clearance();
      ASSERT_NEAR(clearance.distance, 0.9 - x - c.half_width, 1e-6) << "step " << step;
      EXPECT_EQ(clearance.obstacle, 0);
      EXPECT_EQ(clearance.part, 0);
      body.step(kDt);
    }
  }
}

// Momentum: over the run, m·Δv = Σ thrust·dt + Σ recorded contact impulse.
// A box pushed into the wall, bouncing and resting there. Tolerance 1e-9
// N·s: both sides sum the same impulses in another order.
TEST(ObstaclePhysics, MomentumChangeIsThrustPlusContactImpulse) {
  const double mass = 3.0;
  physics::RigidAssembly body(one_part_body(physics::CollisionBox{Vector3d(0.2, 0.2, 0.2)}, mass, 0.08),
                              moving(Vector3d(0.3, 0.0, 0.0), Vector3d(0.2, 0.05, 0.0)), {wall()}, {0.5, 0.4});
  const Vector3d p0 = mass * body.state().v_WC;
  Vector3d impulse = Vector3d::Zero();
  std::size_t contact_steps = 0;
  const Vector3d thrust(2.0, 0.5, 0.0);
  for (int step = 0; step < 720; ++step) {
    body.apply_force(thrust, body.state().com_position(body.spec()));
    body.step(kDt);
    impulse += thrust * kDt;
    for (const auto& c : body.contacts()) impulse += c.impulse_W;
    contact_steps += body.contacts().empty() ? 0 : 1;
  }
  EXPECT_GT(contact_steps, 100u);
  const Vector3d p1 = mass * body.state().v_WC;
  EXPECT_LT((p1 - p0 - impulse).norm(), 1e-9);
}

// Friction: a box sliding along the wall at v0, pressed into it with N,
// slows at μ·N/m: v(t) = v0 − μ·N·t/m. Tolerance 1 % of v0: the sliding
// friction of a face contact is Coulomb's exactly; what remains is the
// first step, before the normal force has built up.
TEST(ObstaclePhysics, SlidingAlongAWallSlowsAsFrictionSays) {
  const double mass = 2.0, normal_force = 10.0, v0 = 1.0;
  for (const double mu : {0.1, 0.3}) {
    // Touching the face, so the contact holds from the start; a large
    // inertia keeps the friction's moment from tipping it.
    physics::RigidAssembly body(one_part_body(physics::CollisionBox{Vector3d(0.2, 0.2, 0.2)}, mass, 100.0),
                                moving(Vector3d(0.9 - 0.2, 0.0, 0.0), Vector3d(0.0, v0, 0.0)), {wall()}, {0.0, mu});
    const double t_end = 0.5;
    for (int step = 0; step < static_cast<int>(t_end / kDt); ++step) {
      body.apply_force(Vector3d(normal_force, 0, 0), body.state().com_position(body.spec()));
      body.step(kDt);
    }
    EXPECT_NEAR(body.state().v_WC.y(), v0 - mu * normal_force * t_end / mass, 0.01 * v0) << "mu = " << mu;
  }
}

// The clearance prunes pairs by bounds that use what it measured at earlier
// frames (docs/obstacles.md): a tumbling body of three parts among 30
// obstacles gets, at every step, the least distance that a fresh body at the
// same state (nothing remembered) finds. Tolerance 1e-6 m: GJK's
// convergence, which its remembered starting direction may change.
TEST(ObstaclePhysics, RememberedBoundsGiveTheSameClearanceAsAFreshBody) {
  physics::BodySpec spec = one_part_body(physics::CollisionBox{Vector3d(0.3, 0.1, 0.2)}, 2.0, 0.05);
  spec.parts.push_back({physics::CollisionSphere{0.15}, at(Vector3d(0.5, 0.0, 0.0))});
  spec.parts.push_back({physics::CollisionCylinder{0.1, 0.3, 2}, at(Vector3d(-0.4, 0.2, 0.0))});
  std::vector<physics::Obstacle> obstacles;
  for (int k = 0; k < 30; ++k) {
    const Vector3d p(-3.0 + 0.6 * (k % 10), 1.2 + 0.5 * (k / 10), 0.3 * (k % 3));
    obstacles.push_back(k % 2 ? physics::Obstacle{physics::CollisionSphere{0.2}, at(p)}
                              : physics::Obstacle{physics::CollisionBox{Vector3d(0.2, 0.1, 0.3)}, at(p)});
  }
  physics::BodyState start = moving(Vector3d(-3.0, 0.0, 0.0), Vector3d(1.0, 0.05, 0.0));
  start.w_W = Vector3d(0.3, 0.5, 2.0);
  physics::RigidAssembly body(spec, start, obstacles);
  std::size_t leaders = 0;
  int last = -1;
  for (int step = 0; step < 1200; ++step) {
    const physics::Clearance remembered = body.clearance();
    const physics::Clearance fresh = physics::RigidAssembly(spec, body.state(), obstacles).clearance();
    ASSERT_NEAR(remembered.distance, fresh.distance, 1e-6) << "step " << step;
    if (fresh.obstacle != last) ++leaders;
    last = fresh.obstacle;
    body.step(kDt);
  }
  EXPECT_GT(leaders, 5u) << "the nearest obstacle should change along the way";
}

TEST(ObstaclePhysics, NearestPointsAreWithinRangeAndNearestFirst) {
  physics::RigidAssembly body(one_part_body(physics::CollisionSphere{0.1}, 1.0),
                              moving(Vector3d(-5, 0, 0), Vector3d::Zero()),
                              {wall(),
                               {physics::CollisionSphere{0.5}, at(Vector3d(0, 1.5, 0))},
                               {physics::CollisionSphere{0.5}, at(Vector3d(0, -9, 0))}});
  const auto points = body.nearest_points(Vector3d(0.2, 0.0, 0.0), 2.0);
  ASSERT_EQ(points.size(), 2u);  // the far sphere is out of range
  EXPECT_EQ(points[0].obstacle, 0);
  EXPECT_NEAR(points[0].distance, 0.7, 1e-6);
  EXPECT_NEAR((points[0].point_W - Vector3d(0.9, 0, 0)).norm(), 0.0, 1e-6);
  EXPECT_EQ(points[1].obstacle, 1);
  EXPECT_NEAR(points[1].distance, std::hypot(0.2, 1.5) - 0.5, 1e-6);
}

// Range sensing asks a tree of the obstacles' boxes which are near: the
// points must be exactly those of a scan of every obstacle, which is built
// here from one assembly per obstacle (nothing there to prune). Random boxes,
// spheres and cylinders, and ranges set to an obstacle's own distance and
// one representable step either side of it, where the pruning must neither
// drop the obstacle at the boundary nor keep the one just beyond.
TEST(ObstaclePhysics, NearestPointsEqualAScanOfEveryObstacle) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> coordinate(-20.0, 20.0), size(0.05, 2.0);
  const physics::BodySpec probe = one_part_body(physics::CollisionSphere{0.01}, 1.0);
  const physics::BodyState far_away = moving(Vector3d(500, 500, 500), Vector3d::Zero());
  for (int layout = 0; layout < 8; ++layout) {
    std::vector<physics::Obstacle> obstacles;
    for (int k = 0; k < 60; ++k) {
      const Vector3d centre(coordinate(rng), coordinate(rng), coordinate(rng));
      if (k % 3 == 0)
        obstacles.push_back({physics::CollisionBox{Vector3d(size(rng), size(rng), size(rng))}, at(centre)});
      else if (k % 3 == 1)
        obstacles.push_back({physics::CollisionSphere{size(rng)}, at(centre)});
      else
        obstacles.push_back({physics::CollisionCylinder{size(rng), size(rng), k % 2}, at(centre)});
    }
    const physics::RigidAssembly world(probe, far_away, obstacles);
    for (int query = 0; query < 10; ++query) {
      const Vector3d p(coordinate(rng), coordinate(rng), coordinate(rng));
      std::vector<physics::NearestPoint> each;
      for (std::size_t k = 0; k < obstacles.size(); ++k) {
        const auto one = physics::RigidAssembly(probe, far_away, {obstacles[k]}).nearest_points(p, 1e9);
        ASSERT_EQ(one.size(), 1u);
        each.push_back({static_cast<int>(k), one[0].point_W, one[0].distance});
      }
      const double boundary = each[static_cast<std::size_t>(query) % each.size()].distance;
      for (const double range : {1.0, 8.0, boundary, std::nextafter(boundary, 0.0), std::nextafter(boundary, 1e9)}) {
        std::vector<physics::NearestPoint> scan;
        for (const auto& point : each)
          if (point.distance <= range) scan.push_back(point);
        std::stable_sort(scan.begin(), scan.end(),
                         [](const auto& a, const auto& c) { return a.distance < c.distance; });
        const auto pruned = world.nearest_points(p, range);
        ASSERT_EQ(pruned.size(), scan.size()) << "layout " << layout << ", query " << query << ", range " << range;
        for (std::size_t i = 0; i < scan.size(); ++i) {
          EXPECT_EQ(pruned[i].obstacle, scan[i].obstacle);
          EXPECT_EQ(pruned[i].distance, scan[i].distance);  // bit for bit: the same GJK run
          EXPECT_EQ(pruned[i].point_W, scan[i].point_W);
        }
      }
    }
  }
}

// A mesh obstacle collides as its convex hull's vertices alone, not as every
// vertex of the mesh: a unit cube's surface sampled on a grid of 11 × 11
// points a face (602 vertices, every one on the hull, 8 of them its
// corners) collides as 8 points. Only the vertices matter here.
TEST(ObstaclePhysics, AMeshObstacleCollidesAsItsHullsVertices) {
  TriangleMesh dense;
  constexpr int kDivisions = 10;
  for (int i = 0; i <= kDivisions; ++i)
    for (int j = 0; j <= kDivisions; ++j)
      for (int k = 0; k <= kDivisions; ++k)
        if (i == 0 || j == 0 || k == 0 || i == kDivisions || j == kDivisions || k == kDivisions)
          dense.vertices.push_back(Vector3d(i, j, k) / kDivisions - Vector3d::Constant(0.5));
  ASSERT_EQ(dense.vertices.size(), 602u);
  Scenario scenario;
  scenario.obstacles.push_back({"dense", MeshShape{"dense-cube.obj", Vector3d::Ones(), dense}, Vector3d(3, 0, 0), {}});
  TeamGeometry geometry;
  const std::vector<physics::Obstacle> obstacles = physics_obstacles(scenario, &geometry);
  ASSERT_EQ(obstacles.size(), 1u);
  const auto& hull = std::get<physics::CollisionHull>(obstacles[0].geometry);
  EXPECT_EQ(hull.points.size(), 8u);
  EXPECT_EQ(hull.points.size(), physics::convex_hull(dense.vertices).vertices.size());
  for (const Vector3d& p : hull.points) EXPECT_EQ(p.cwiseAbs(), Vector3d::Constant(0.5)) << p.transpose();
}

// ---- the scenario keys ----

// Loading fails, or the start-of-run check, naming the file and every part.
class ObstacleScenarioTest : public test::ScenarioFileFixture {
 protected:
  Scenario load_checked(const std::filesystem::path& file) override {
    Scenario s = load_scenario(file);
    check_obstacles_clear(s, compute_mass_properties(s));
    return s;
  }
};

// The box team of test_support sits around (2, 1.5, 1); this wall is clear of it.
json with_wall() {
  json doc = test::box_scenario();
  doc["obstacles"] = json::array(
      {{{"name", "wall"}, {"shape", {{"type", "box"}, {"size", {0.2, 6, 6}}}}, {"position", {4.0, 1.5, 1.0}}}});
  return doc;
}

TEST_F(ObstacleScenarioTest, ReadsAndEchoesEveryKey) {
  json doc = with_wall();
  doc["obstacles"].push_back(
      {{"shape", {{"type", "sphere"}, {"radius", 0.5}}}, {"position", {-3, 0, 0}}, {"orientation", {0, 0, 0.3}}});
  doc["contact"] = {{"restitution", 0.3}};
  doc["robot"]["sensing"] = {{"range", 2.5}};
  doc["safety"] = {{"type", "barrier"}, {"clearance", 0.3}, {"rate", 1.0}};
  const Scenario s = load_scenario(write(doc));
  ASSERT_EQ(s.obstacles.size(), 2u);
  EXPECT_EQ(s.obstacles[0].name, "wall");
  EXPECT_EQ(s.obstacles[1].name, "obstacle-1");
  EXPECT_DOUBLE_EQ(s.obstacles[1].orientation.z(), 0.3);
  EXPECT_DOUBLE_EQ(s.contact->restitution, 0.3);
  EXPECT_DOUBLE_EQ(s.contact->friction, 0.5);
  EXPECT_DOUBLE_EQ(*s.sensing_range(), 2.5);
  EXPECT_DOUBLE_EQ(s.safety->mass, 9.58);  // robot.mass by default
  const json echo = json::parse(scenario_to_json(s).dump());
  EXPECT_EQ(echo["obstacles"][1]["name"], "obstacle-1");
  EXPECT_EQ(echo["contact"]["friction"], 0.5);
  EXPECT_EQ(echo["robot"]["sensing"]["range"], 2.5);
  EXPECT_EQ(echo["safety"]["mass"], 9.58);
  // The echo loads again to the same scenario.
  const Scenario again = parse_scenario(echo, dir_ / "s.json");
  EXPECT_EQ(again.obstacles[1].name, "obstacle-1");
}

TEST_F(ObstacleScenarioTest, RefusesEachBadInputNamingItsKey) {
  json doc = with_wall();
  doc["obstacles"][0]["position"] = {2.0, 1.5, 1.0};  // through the payload
  expect_error(doc, {"obstacles[0]", "\"wall\" overlaps the body at t = 0", "the payload"});

  doc = with_wall();
  // Robot 0's cube spans x 2.68..3.0, y 1.54..1.86 unturned; the payload ends at x = 2.6.
  doc["obstacles"][0]["position"] = {2.95, 1.5, 1.0};
  doc["payload"]["orientation"] = {0, 0, 0};
  doc["obstacles"][0]["shape"]["size"] = {0.2, 0.2, 0.2};
  expect_error(doc, {"obstacles[0]", "overlaps the body at t = 0", "robot 0"});

  doc = with_wall();
  doc["obstacles"].push_back(doc["obstacles"][0]);
  doc["obstacles"][1]["position"] = {-4, 0, 0};
  expect_error(doc, {"obstacles[1].name", "\"wall\" is also the name of obstacles[0]"});

  doc = with_wall();
  doc["obstacles"].push_back(
      {{"name", "obstacle-0"}, {"shape", {{"type", "sphere"}, {"radius", 0.5}}}, {"position", {-4, 0, 0}}});
  doc["obstacles"][0].erase("name");
  expect_error(doc, {"obstacles[1].name", "\"obstacle-0\" is also the name of obstacles[0]"});

  doc = with_wall();
  doc["safety"] = {{"type", "barrier"}, {"clearance", 0.3}, {"rate", 1.0}};
  expect_error(doc, {"safety", "needs robot.sensing.range"});

  const auto range_case = [&](const std::function<void(json&)>& edit, const std::string& key) {
    json d = with_wall();
    d["robot"]["sensing"] = {{"range", 2.0}};
    d["safety"] = {{"type", "barrier"}, {"clearance", 0.3}, {"rate", 1.0}};
    d["contact"] = {{"restitution", 0.5}, {"friction", 0.5}};
    edit(d);
    expect_error(d, {key});
  };
  range_case([](json& d) { d["contact"]["restitution"] = 1.5; }, "contact.restitution");
  range_case([](json& d) { d["contact"]["restitution"] = -0.1; }, "contact.restitution");
  range_case([](json& d) { d["contact"]["friction"] = -0.1; }, "contact.friction");
  range_case([](json& d) { d["robot"]["sensing"]["range"] = 0; }, "robot.sensing.range");
  range_case([](json& d) { d["safety"]["clearance"] = 0; }, "safety.clearance");
  range_case([](json& d) { d["safety"]["rate"] = -1; }, "safety.rate");
  range_case([](json& d) { d["safety"]["mass"] = 0; }, "safety.mass");
  range_case([](json& d) { d["safety"]["type"] = "potential"; }, "safety.type");
  range_case(
      [](json& d) {
        d["obstacles"][0]["shape"] = {{"type", "compound"}, {"parts", json::array()}};
      },
      "obstacles[0].shape.type");
  range_case([](json& d) { d["obstacles"][0]["shape"]["size"] = {0, 1, 1}; }, "obstacles[0].shape.size");
  range_case([](json& d) { d["obstacles"][0]["name"] = "a wall"; }, "obstacles[0].name");
  range_case([](json& d) { d["obstacles"][0]["colour"] = "red"; }, "obstacles[0].colour");
}

// Just clear of the payload at t = 0 is not an overlap (both sides of the
// threshold: 1 mm apart loads, 1 mm inside is refused above).
TEST_F(ObstacleScenarioTest, AnObstacleJustClearOfTheBodyLoads) {
  json doc = with_wall();
  doc["payload"]["orientation"] = {0, 0, 0};
  doc["robots"] = json::array({{{"position", {0.0, 0.0, 0.0}}}});
  // The box payload's +x face is at 2.6; the wall's near face 1 mm beyond it.
  doc["obstacles"][0]["position"] = {2.6 + 0.1 + 0.001, 1.5, 1.0};
  const Scenario s = load_scenario(write(doc));
  EXPECT_NO_THROW(check_obstacles_clear(s, compute_mass_properties(s)));
  doc["obstacles"][0]["position"] = {2.6 + 0.1 - 0.001, 1.5, 1.0};
  expect_error(doc, {"obstacles[0]", "overlaps"});
}

// Exactly on the payload's face (measured 1e-16 m either side) is touching,
// refused as an overlap is; 1e-5 m clear (beyond GJK's 1e-6 m) loads.
TEST_F(ObstacleScenarioTest, AnObstacleTouchingTheBodyIsRefused) {
  json doc = with_wall();
  doc["payload"]["orientation"] = {0, 0, 0};
  doc["robots"] = json::array({{{"position", {0.0, 0.0, 0.0}}}});
  doc["obstacles"][0]["position"] = {2.6 + 0.1, 1.5, 1.0};
  expect_error(doc, {"obstacles[0]", "\"wall\"", "the body at t = 0 (the payload"});
  doc["obstacles"][0]["position"] = {2.6 + 0.1 + 1e-5, 1.5, 1.0};
  const Scenario s = load_scenario(write(doc));
  EXPECT_NO_THROW(check_obstacles_clear(s, compute_mass_properties(s)));
}

// ---- what a run records ----

// One robot at the centre of a sphere payload, driven to a target beside a
// long box: the clearance is (0.5 − y_O) − 0.3, the sphere's, at every frame.
json passing_scenario() {
  return json::parse(R"({
    "format": "cotransport.scenario/1",
    "name": "obstacle-pass",
    "payload": {"shape": {"type": "sphere", "radius": 0.3}, "mass": 2.0, "position": [0, 0, 0]},
    "robot": {"mass": 1.0, "size": 0.1},
    "robots": [{"position": [0, 0, 0]}],
    "controller": {"type": "pd", "kp": 1.0, "kd": 3.0},
    "target": [2.0, 0.15, 0.0],
    "simulation": {"duration": 20.0, "timestep": 0.004},
    "obstacles": [{"name": "shelf", "shape": {"type": "box", "size": [20, 1, 1]}, "position": [0, 1.0, 0]}]
  })");
}

// Tolerance 1e-6 m: GJK's convergence in double precision (the frames are
// compared in memory, before the file's 6 decimals).
TEST_F(ObstacleScenarioTest, RecordedClearanceEqualsTheAnalyticDistanceAtEveryFrame) {
  const Scenario s = load_scenario(write(passing_scenario()));
  const Trajectory tr = simulate(s, compute_mass_properties(s));
  ASSERT_EQ(tr.clearance.size(), tr.frame_count());
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    ASSERT_NEAR(tr.clearance[k], 0.5 - tr.payload_position[k].y() - 0.3, 1e-6) << "frame " << k;
    EXPECT_EQ(tr.clearance_pair[k].part, kPayloadPart);
    EXPECT_TRUE(tr.contacts[k].empty());
  }
  ASSERT_TRUE(tr.summary.obstacles);
  EXPECT_FALSE(tr.summary.obstacles->first_contact_time);
  EXPECT_EQ(tr.summary.obstacles->outcome, "reached");
  EXPECT_TRUE(tr.summary.has_prediction);
  EXPECT_NEAR(tr.summary.obstacles->min_clearance, 0.05, 1e-3);
}

// The same team driven straight into the shelf: contacts recorded, the run
// ends in contact, so no prediction, and it is blocked. (Driven at it
// aslant, to (2, 1, 0), it still rolls along the shelf at 1e-4 m/s at the
// end: moving.)
TEST_F(ObstacleScenarioTest, ARunThatEndsInContactIsBlockedAndPredictsNothing) {
  json doc = passing_scenario();
  doc["target"] = {0.0, 1.0, 0.0};
  const Scenario s = load_scenario(write(doc));
  const Trajectory tr = simulate(s, compute_mass_properties(s));
  ASSERT_TRUE(tr.summary.obstacles);
  const ObstaclesSummary& o = *tr.summary.obstacles;
  EXPECT_TRUE(o.first_contact_time);
  EXPECT_GE(o.contact_events, 1);
  EXPECT_TRUE(o.ends_in_contact);
  EXPECT_EQ(o.outcome, "blocked");
  EXPECT_DOUBLE_EQ(o.min_clearance, 0.0);
  EXPECT_FALSE(tr.summary.has_prediction);
  // The warning that says so has its code, as every warning has.
  ASSERT_FALSE(tr.summary.warnings.empty());
  EXPECT_EQ(tr.summary.warning_codes.size(), tr.summary.warnings.size());
  EXPECT_EQ(tr.summary.warning_codes.back(), "ends_in_contact");
  // At rest against the shelf, the contact force balances the PD pull: kp·(1.0 − 0.2).
  const auto& last = tr.contacts[tr.frame_count() - 2];
  ASSERT_FALSE(last.empty());
  double total = 0.0;
  for (const auto& c : last) {
    total += c.force;
    EXPECT_NEAR(c.normal.y(), -1.0, 1e-6);
  }
  EXPECT_NEAR(total, 1.0 * (1.0 - 0.2), 1e-3);
}

// Which robot touched: robot 1's cube leads the team into the wall (its
// face 0.1 m ahead of the payload's), so every contact, the first contact
// pair and the least clearance name robot 1, never its neighbours 0 (at the
// back) or 2 (at the centre, inside the payload: nothing turns), as a part
// index shifted by one would, nor the payload.
TEST_F(ObstacleScenarioTest, AContactNamesTheRobotThatTouched) {
  json doc = passing_scenario();
  doc["robots"] = json::array({{{"position", {-0.35, 0, 0}}}, {{"position", {0.35, 0, 0}}}, {{"position", {0, 0, 0}}}});
  doc["target"] = {2.0, 0.0, 0.0};
  doc["obstacles"] = json::array(
      {{{"name", "wall"}, {"shape", {{"type", "box"}, {"size", {0.2, 4, 4}}}}, {"position", {1.1, 0.0, 0.0}}}});
  const Scenario s = load_scenario(write(doc));
  const Trajectory tr = simulate(s, compute_mass_properties(s));
  const ObstaclesSummary& o = *tr.summary.obstacles;
  ASSERT_TRUE(o.first_contact_pair);
  EXPECT_EQ(o.first_contact_pair->part, 1);
  EXPECT_EQ(o.min_clearance_pair.part, 1);
  EXPECT_TRUE(o.ends_in_contact);
  std::size_t contacts = 0;
  for (const auto& frame : tr.contacts)
    for (const auto& c : frame) {
      EXPECT_EQ(c.part, 1);
      ++contacts;
    }
  EXPECT_GT(contacts, 0u);
  EXPECT_EQ(tr.clearance_pair.front().part, 1);  // 0.6 m off at t = 0, robot 1 nearest
}

// `blocked` needs an obstacle (docs/obstacles.md): the team of the shelf
// scenario with its one robot off from t = 0 rests where it starts, 0.2 m
// from the shelf (0.5 − 0.3), out of contact and not on its target. Without
// sensing nothing stops it: it has not arrived, "moving". With a range, each
// side of 0.2 m; the safety stage's clearance counts where it is wider.
TEST_F(ObstacleScenarioTest, BlockedNeedsContactOrAnObstacleWithinSensingRange) {
  const auto outcome = [&](std::optional<double> range, std::optional<double> safety_clearance) {
    json doc = passing_scenario();
    doc["simulation"]["duration"] = 2.0;
    doc["faults"] = {{{"robot", 0}, {"time", 0.0}, {"mode", "off"}}};
    if (range) doc["robot"]["sensing"] = {{"range", *range}};
    if (safety_clearance) doc["safety"] = {{"type", "barrier"}, {"clearance", *safety_clearance}, {"rate", 1.0}};
    const Scenario s = load_scenario(write(doc));
    const Trajectory tr = simulate(s, compute_mass_properties(s));
    EXPECT_NEAR(tr.clearance.back(), 0.2, 1e-9);
    EXPECT_FALSE(tr.summary.settled);
    return tr.summary.obstacles->outcome;
  };
  EXPECT_EQ(outcome(std::nullopt, std::nullopt), "moving");
  EXPECT_EQ(outcome(0.21, std::nullopt), "blocked");
  EXPECT_EQ(outcome(0.19, std::nullopt), "moving");
  EXPECT_EQ(outcome(0.1, 0.21), "blocked");
  EXPECT_EQ(outcome(0.1, 0.19), "moving");
}

// The outcome's rest is the settle rule's (1e-4 m/s, 1e-4 rad/s), not ten
// times it: the same team, near the shelf in range, drifting at 5e-4 is
// "moving", at 5e-5 at rest and "blocked" (no force acts: the speeds hold).
TEST_F(ObstacleScenarioTest, TheOutcomesRestIsTheSettleRules) {
  const auto outcome = [&](const char* key, double speed) {
    json doc = passing_scenario();
    doc["simulation"]["duration"] = 2.0;
    doc["faults"] = {{{"robot", 0}, {"time", 0.0}, {"mode", "off"}}};
    doc["robot"]["sensing"] = {{"range", 0.25}};
    doc["payload"][key] = {speed, 0.0, 0.0};
    const Scenario s = load_scenario(write(doc));
    return simulate(s, compute_mass_properties(s)).summary.obstacles->outcome;
  };
  EXPECT_EQ(outcome("velocity", 5e-4), "moving");
  EXPECT_EQ(outcome("velocity", 5e-5), "blocked");
  EXPECT_EQ(outcome("angular_velocity", 5e-4), "moving");
  EXPECT_EQ(outcome("angular_velocity", 5e-5), "blocked");
}

// The shipped obstacle scenarios meet their `expect` blocks (and the
// theory, where a run ends out of contact), as `verify` checks them.
TEST(ObstacleScenarios, EveryShippedObstacleScenarioMeetsItsExpect) {
  std::size_t count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(test::scenarios_dir())) {
    if (entry.path().filename().string().rfind("obstacle-", 0) != 0) continue;
    SCOPED_TRACE(entry.path().string());
    const Scenario s = load_scenario(entry.path());
    ASSERT_TRUE(s.expect);
    EXPECT_NE(s.title, s.name);
    const Trajectory tr = simulate(s, compute_mass_properties(s));
    for (const Check& c : check_run(tr, s.expect, 1e-6)) EXPECT_TRUE(c.passed) << c.name << ": " << c.detail;
    const ObstaclesSummary& o = *tr.summary.obstacles;
    std::printf("%s: |e_o| %.9g, outcome %s, clearance %.4f at %.2f s, %lld contact events, peak %.4g N\n",
                s.name.c_str(), tr.summary.final_error_norm, o.outcome.c_str(), o.min_clearance, o.min_clearance_time,
                o.contact_events, o.peak_normal_force);
    ++count;
  }
  EXPECT_EQ(count, 4u);
}

// The shipped wall hit lasts a physics step or two, far less than the
// frames' spacing: its frame still records it, in contacts_between of the
// frame whose interval holds the first contact, and not in its contacts
// (those of the step after each frame, which its loads include: every frame
// of this run has none). Times to 1e-9 s (the frames' times are written to
// 1e-9 s).
TEST(ObstacleScenarios, AnImpactShorterThanAFrameIsRecordedInItsFrame) {
  const Scenario s = load_scenario(test::scenarios_dir() / "obstacle-wall-contact.json");
  const Trajectory tr = simulate(s, compute_mass_properties(s));
  ASSERT_TRUE(tr.summary.obstacles && tr.summary.obstacles->first_contact_time);
  const double first = *tr.summary.obstacles->first_contact_time;
  ASSERT_EQ(tr.contacts.size(), tr.frame_count());
  ASSERT_EQ(tr.contacts_between.size(), tr.frame_count());
  for (std::size_t k = 0; k < tr.frame_count(); ++k) EXPECT_TRUE(tr.contacts[k].empty()) << "frame " << k;
  std::size_t k = 0;
  while (k < tr.frame_count() && tr.contacts_between[k].empty()) ++k;
  ASSERT_LT(k + 1, tr.frame_count()) << "no frame records a contact between frames";
  EXPECT_LE(tr.t[k], first + 1e-9);
  EXPECT_GT(tr.t[k + 1], first);
  EXPECT_GT(tr.contacts_between[k].front().force, 0.0);
  EXPECT_EQ(&tr.shown_contacts(k), &tr.contacts_between[k]);
}

// Frames at every step (output_rate = 1 / timestep): each frame's contacts
// are its own step's and nothing lies between frames. The contacts match the
// run's physics as the obstacle summary sums it over every step: the first
// contact at the first frame with any, the contact events (a pair touching
// that did not the step before), the peak force and the total normal impulse
// (to 1e-9 relative: a sum of the same doubles, in the same order, after the
// frames' forces were divided by the timestep and multiplied back).
TEST(ObstacleScenarios, FramesAtEveryStepRecordEachStepsContactsAndNoneBetween) {
  json doc = read_json_file((test::scenarios_dir() / "obstacle-wall-contact.json").string());
  doc["simulation"] = {{"duration", 4.0}, {"timestep", 0.002}, {"output_rate", 500}};
  doc.erase("expect");
  const Scenario s = parse_scenario(doc, test::scenarios_dir() / "inline.json");
  const Trajectory tr = simulate(s, compute_mass_properties(s));
  ASSERT_EQ(tr.frame_count(), 2001u) << "a frame at every step";
  ASSERT_TRUE(tr.summary.obstacles && tr.summary.obstacles->first_contact_time);
  const ObstaclesSummary& o = *tr.summary.obstacles;
  ASSERT_EQ(tr.contacts.size(), tr.frame_count());
  ASSERT_EQ(tr.contacts_between.size(), tr.frame_count());
  std::optional<double> first;
  long long events = 0;
  double impulse = 0.0, peak = 0.0;
  for (std::size_t k = 0; k < tr.frame_count(); ++k) {
    EXPECT_TRUE(tr.contacts_between[k].empty()) << "frame " << k;
    double total = 0.0;
    for (const ContactRecord& c : tr.contacts[k]) {
      total += c.force;
      impulse += c.force * 0.002;
      // The pair of c among [begin, end): touching then.
      const auto pair_among = [&c](auto begin, auto end) {
        return std::any_of(begin, end,
                           [&c](const ContactRecord& p) { return p.obstacle == c.obstacle && p.part == c.part; });
      };
      const bool before = k > 0 && pair_among(tr.contacts[k - 1].begin(), tr.contacts[k - 1].end());
      const bool again = pair_among(tr.contacts[k].begin(), tr.contacts[k].begin() + (&c - tr.contacts[k].data()));
      if (!before && !again) ++events;
    }
    if (!tr.contacts[k].empty() && !first) first = tr.t[k];
    peak = std::max(peak, total);
  }
  ASSERT_TRUE(first);
  EXPECT_NEAR(*first, *o.first_contact_time, 1e-9);
  EXPECT_EQ(events, o.contact_events);
  EXPECT_GT(o.contact_events, 0);
  EXPECT_NEAR(peak, o.peak_normal_force, 1e-9 * o.peak_normal_force);
  EXPECT_NEAR(impulse, o.contact_impulse, 1e-9 * o.contact_impulse);
}

// ---- the safety stage in a run ----

// One robot at the centre of a small sphere payload, driven through a
// sphere obstacle's place (a little off its centre line, so it can go round).
json barrier_scenario(bool with_stage) {
  json doc = json::parse(R"({
    "format": "cotransport.scenario/1",
    "name": "barrier",
    "payload": {"shape": {"type": "sphere", "radius": 0.2}, "mass": 2.0, "position": [0, 0, 0]},
    "robot": {"mass": 1.0, "size": 0.1, "sensing": {"range": 2.0}},
    "robots": [{"position": [0, 0, 0]}],
    "controller": {"type": "pd", "kp": 1.0, "kd": 3.0},
    "target": [4.0, 0.0, 0.0],
    "simulation": {"duration": 30.0, "timestep": 0.004},
    "obstacles": [{"name": "rock", "shape": {"type": "sphere", "radius": 0.5}, "position": [2.0, 0.1, 0]}]
  })");
  // The body's whole mass: the stage's nominal model is then exact for a
  // robot at the centre of mass.
  if (with_stage) doc["safety"] = {{"type", "barrier"}, {"clearance", 0.8}, {"rate", 1.0}, {"mass", 3.0}};
  return doc;
}

// Range sensing reaches the controller through cot_sensing: the nearest
// point of the rock's surface from the robot's own (here exact) position,
// world frame; with no range the controller sees no obstacle. Tolerance
// 1e-6 m: GJK's convergence, as for the clearance.
TEST_F(ObstacleScenarioTest, TheControllerSeesTheNearestObstaclePointsInRange) {
  std::vector<std::unique_ptr<test::Recorder>> recorders;
  const Scenario sensing = load_scenario(write(barrier_scenario(false)));
  simulate(sensing, compute_mass_properties(sensing), test::recording_factory(&recorders));
  const Vec3 rock(2.0, 0.1, 0.0);
  std::size_t seen = 0;
  for (const controllers::Sensing& s : recorders.at(0)->seen) {
    const Vec3 x(s.position[0], s.position[1], s.position[2]);
    const double surface = (x - rock).norm() - 0.5;
    if (surface > 2.0 + 1e-6) {
      EXPECT_EQ(s.obstacle_count, 0) << "t = " << s.time;
      continue;
    }
    if (surface < 2.0 - 1e-6) {
      ASSERT_EQ(s.obstacle_count, 1) << "t = " << s.time;
      const Vec3 expected = rock + 0.5 * (x - rock).normalized();
      const Vec3 point(s.obstacle_points[0][0], s.obstacle_points[0][1], s.obstacle_points[0][2]);
      EXPECT_LT((point - expected).norm(), 1e-6) << "t = " << s.time;
      ++seen;
    }
  }
  EXPECT_GT(seen, 100u);

  json doc = barrier_scenario(false);
  doc["robot"].erase("sensing");
  recorders.clear();
  const Scenario blind = load_scenario(write(doc));
  simulate(blind, compute_mass_properties(blind), test::recording_factory(&recorders));
  ASSERT_FALSE(recorders.at(0)->seen.empty());
  for (const controllers::Sensing& s : recorders.at(0)->seen) ASSERT_EQ(s.obstacle_count, 0);
}

// With the stage the robot's centre keeps 0.8 m from the rock's surface
// (tolerance 1 mm: the zero-order hold over one 4 ms step), and the body
// never touches; without it the same run collides.
TEST_F(ObstacleScenarioTest, TheSafetyStageKeepsItsClearanceAndWithoutItTheRunCollides) {
  const Scenario guarded = load_scenario(write(barrier_scenario(true)));
  const Trajectory tr = simulate(guarded, compute_mass_properties(guarded));
  const Vec3 rock(2.0, 0.1, 0.0);
  double least = 1e9;
  for (std::size_t k = 0; k < tr.frame_count(); ++k)
    least = std::min(least, (tr.robot_positions[k][0] - rock).norm() - 0.5);
  EXPECT_GE(least, 0.8 - 1e-3);
  EXPECT_LT(least, 0.8 + 0.05) << "the stage should have had to act";
  EXPECT_FALSE(tr.summary.obstacles->first_contact_time);

  const Scenario bare = load_scenario(write(barrier_scenario(false)));
  const Trajectory hit = simulate(bare, compute_mass_properties(bare));
  EXPECT_TRUE(hit.summary.obstacles->first_contact_time);
  EXPECT_GE(hit.summary.obstacles->contact_events, 1);
}

// A robot whose centre starts inside its safety clearance is named, with
// its distance; just outside it, nothing is said.
TEST_F(ObstacleScenarioTest, ARobotStartingInsideItsClearanceIsWarned) {
  const auto start = [&](double distance) {
    json doc = test::box_scenario();
    doc["payload"]["orientation"] = {0.0, 0.0, 0.0};
    doc["robot"]["sensing"] = {{"range", 2.5}};
    doc["safety"] = {{"type", "barrier"}, {"clearance", 0.8}, {"rate", 1.0}};
    // Robot 0 is at (2.84, 1.7, 1.0): the rock's surface `distance` above it.
    doc["obstacles"] = json::array({{{"name", "rock"},
                                     {"shape", {{"type", "sphere"}, {"radius", 0.3}}},
                                     {"position", {2.84, 1.7, 1.3 + distance}}}});
    const Scenario s = load_scenario(write(doc));
    return simulate(s, compute_mass_properties(s)).summary;
  };
  // The run's other warnings (a second is too short to settle) are the theory's.
  const auto clearance_warnings = [](const Summary& s) {
    std::vector<std::string> found;
    for (std::size_t i = 0; i < s.warnings.size(); ++i)
      if (s.warning_codes.at(i) == "inside_clearance") found.push_back(s.warnings[i]);
    return found;
  };
  const std::vector<std::string> inside = clearance_warnings(start(0.79));
  ASSERT_EQ(inside.size(), 1u);
  EXPECT_NE(inside[0].find("robot 0 starts 0.79 m from obstacle \"rock\", inside its safety clearance of 0.8 m"),
            std::string::npos)
      << inside[0];
  EXPECT_TRUE(clearance_warnings(start(0.81)).empty());
}

}  // namespace
}  // namespace cot
