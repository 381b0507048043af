// The body integrated without Bullet's world (physics::Stepping): the same
// bits as the world step, step after step, and the world wherever a contact
// point reaches its solver. Every comparison here is exact (bit for bit,
// −0 and +0 told apart): the shortcut's promise is identity, not closeness.

#include <gtest/gtest.h>

#include <array>
#include <cstring>
#include <functional>
#include <string>
#include <vector>

#include "physics/rigid_assembly.h"

namespace cot {
namespace {

using Eigen::Vector3d;
using physics::StepPath;
using physics::Stepping;

Eigen::Isometry3d at(const Vector3d& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = p;
  return X;
}

bool same_bits(const double* a, const double* b, std::size_t n) { return std::memcmp(a, b, n * sizeof(double)) == 0; }

// Where two states differ in any bit, what differs; empty where none does.
std::string difference(const physics::BodyState& a, const physics::BodyState& b) {
  std::string out;
  if (!same_bits(a.X_WP.matrix().data(), b.X_WP.matrix().data(), 16)) out += " pose";
  if (!same_bits(a.v_WC.data(), b.v_WC.data(), 3)) out += " velocity";
  if (!same_bits(a.w_W.data(), b.w_W.data(), 3)) out += " angular velocity";
  return out;
}

// Where paper-2's four robots sit on its box, in P.
const std::vector<Vector3d> kRobots = {Vector3d(0.8, 0.2, 0.0), Vector3d(-0.8, 0.0, 0.0), Vector3d(0.3, 0.6, 0.0),
                                       Vector3d(0.0, -0.6, 0.1)};

// A team-like body: a box with four cubes, its centre of mass off P's
// origin and an inertia with products (as robots' own inertia gives), so
// Bullet's principal frame is turned against P.
physics::BodySpec team_body() {
  physics::BodySpec spec;
  spec.mass = 58.32;
  spec.p_PC_P = Vector3d(0.05, 0.03, 0.01);
  spec.I_C_P << 4.1, 0.3, -0.2,  //
      0.3, 9.7, 0.15,            //
      -0.2, 0.15, 12.2;
  spec.parts.push_back({physics::CollisionBox{Vector3d(0.6, 0.4, 0.2)}, Eigen::Isometry3d::Identity()});
  for (const Vector3d& p : kRobots) spec.parts.push_back({physics::CollisionBox{Vector3d::Constant(0.16)}, at(p)});
  return spec;
}

// What acts on the body at a step: forces at points and pure torques.
using Loads = std::function<void(long step, const physics::BodyState&, physics::RigidAssembly&)>;

// Steps the same body both ways for `steps` steps under `loads`, and
// reports the first step whose state or contacts differ in any bit, and
// how many steps the shortcut took each way.
struct Comparison {
  long first_difference = -1;
  std::string what;
  std::array<long, 3> paths{};  // indexed by StepPath
  long steps_with_contacts = 0;
};

long count(const Comparison& c, StepPath path) { return c.paths[static_cast<std::size_t>(path)]; }

std::string contact_difference(const std::vector<physics::Contact>& a, const std::vector<physics::Contact>& b) {
  if (a.size() != b.size()) return " contact count";
  for (std::size_t k = 0; k < a.size(); ++k)
    if (a[k].obstacle != b[k].obstacle || a[k].part != b[k].part ||
        !same_bits(a[k].impulse_W.data(), b[k].impulse_W.data(), 3) ||
        !same_bits(a[k].point_W.data(), b[k].point_W.data(), 3))
      return " contact " + std::to_string(k);
  return "";
}

Comparison compare(const physics::BodySpec& spec, const physics::BodyState& initial,
                   const std::vector<physics::Obstacle>& obstacles, long steps, double dt, const Loads& loads) {
  physics::RigidAssembly shortcut(spec, initial, obstacles, {}, Stepping::kBodyAloneWhereClear);
  physics::RigidAssembly world(spec, initial, obstacles, {}, Stepping::kWorld);
  Comparison out;
  for (long n = 0; n < steps; ++n) {
    loads(n, shortcut.state(), shortcut);
    loads(n, world.state(), world);
    const StepPath path = shortcut.step(dt);
    ++out.paths[static_cast<std::size_t>(path)];
    EXPECT_EQ(world.step(dt), StepPath::kWorld);
    if (!shortcut.contacts().empty()) {
      ++out.steps_with_contacts;
      EXPECT_EQ(path, StepPath::kWorld) << "step " << n;
    }
    const std::string what =
        difference(shortcut.state(), world.state()) + contact_difference(shortcut.contacts(), world.contacts());
    if (!what.empty()) {
      out.first_difference = n;
      out.what = what;
      return out;
    }
  }
  return out;
}

const Loads kNoLoads = [](long, const physics::BodyState&, physics::RigidAssembly&) {};

// PD forces at four robot points toward the origin, as paper-2's team.
void pd_forces(const physics::BodyState& s, physics::RigidAssembly& body) {
  for (const Vector3d& p : kRobots) {
    const Vector3d x = s.X_WP * p;
    body.apply_force(-5.0 * s.point_velocity(body.spec(), x) - 0.5 * x, x);
  }
}

physics::BodyState spinning_start() {
  physics::BodyState s;
  s.X_WP = at(Vector3d(2.0, 1.5, 1.0));
  s.X_WP.linear() = Eigen::AngleAxisd(0.5, Vector3d(0.3, 0.2, 0.9).normalized()).toRotationMatrix();
  s.v_WC = Vector3d(0.1, -0.2, 0.05);
  // Fast about no principal axis: the gyroscopic term matters at every step.
  s.w_W = Vector3d(1.5, -2.0, 3.0);
  return s;
}

TEST(BodyAlone, ForceFreeSpinIsBitIdenticalToTheWorldStep) {
  const Comparison c = compare(team_body(), spinning_start(), {}, 20000, 0.002, kNoLoads);
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
  EXPECT_EQ(c.paths, (std::array<long, 3>{c.paths[0], 0, 0}));
}

TEST(BodyAlone, PdForcesAtRobotPointsAreBitIdenticalToTheWorldStep) {
  const Comparison c = compare(team_body(), spinning_start(), {}, 50000, 0.002,
                               [](long, const physics::BodyState& s, physics::RigidAssembly& b) { pd_forces(s, b); });
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
  EXPECT_EQ(c.paths, (std::array<long, 3>{c.paths[0], 0, 0}));
}

TEST(BodyAlone, WrenchRobotsTorquesAreBitIdenticalToTheWorldStep) {
  // Forces and pure torques (`actuation: "wrench"`), changing every step.
  const auto loads = [](long n, const physics::BodyState& s, physics::RigidAssembly& b) {
    pd_forces(s, b);
    const double t = 0.002 * static_cast<double>(n);
    b.apply_torque(Vector3d(0.3 * std::sin(t), -0.2 * std::cos(0.7 * t), 0.1) - 2.0 * s.w_W);
    b.apply_torque(Vector3d(-0.05, 0.02 * t, 0.0));
  };
  const Comparison c = compare(team_body(), spinning_start(), {}, 50000, 0.002, loads);
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
  EXPECT_EQ(c.paths, (std::array<long, 3>{c.paths[0], 0, 0}));
}

TEST(BodyAlone, SignedZeroVelocityComesOutAsTheWorldWritesIt) {
  // A body at rest whose velocities start as −0: Bullet's solver writes
  // (v + 0) + impulse back, which is +0.
  physics::BodyState s;
  s.v_WC = Vector3d(-0.0, -0.0, -0.0);
  s.w_W = Vector3d(-0.0, -0.0, -0.0);
  const Comparison c =
      compare(team_body(), s, {}, 10, 0.002, [](long, const physics::BodyState&, physics::RigidAssembly&) {});
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
}

// A sphere of radius 0.2 and a wall whose face toward it is at x = 0.9.
physics::BodySpec ball() {
  physics::BodySpec spec;
  spec.mass = 2.0;
  spec.I_C_P = Eigen::Matrix3d::Identity() * 0.032;
  spec.parts.push_back({physics::CollisionSphere{0.2}, Eigen::Isometry3d::Identity()});
  return spec;
}
physics::Obstacle wall() { return {physics::CollisionBox{Vector3d(0.1, 3.0, 3.0)}, at(Vector3d(1.0, 0.0, 0.0))}; }

physics::BodyState ball_at(double x, double vx) {
  physics::BodyState s;
  s.X_WP = at(Vector3d(x, 0.0, 0.0));
  s.v_WC = Vector3d(vx, 0.0, 0.0);
  s.w_W = Vector3d(0.0, 0.3, 0.2);
  return s;
}

TEST(BodyAlone, ObstacleFarAwayLeavesEveryStepToTheBodyAlone) {
  const Comparison c = compare(ball(), ball_at(-5.0, 0.0), {wall()}, 2000, 1.0 / 240.0, kNoLoads);
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
  // The first steps go through collision detection while Bullet settles
  // the new obstacle into its static tree.
  EXPECT_GE(count(c, StepPath::kBodyAlone), 1980);
  EXPECT_EQ(count(c, StepPath::kWorld), 0);
}

TEST(BodyAlone, ImpactGoesThroughTheWorldAndTheWholeApproachAndReboundAreBitIdentical) {
  // 0.5 m/s toward the wall from 0.7 m, pushed on throughout: it touches at
  // about 1.3 s and stays (restitution 0, friction 0.5).
  const auto push = [](long, const physics::BodyState& s, physics::RigidAssembly& b) {
    b.apply_force(Vector3d(0.4, 0.05, 0.0), s.com_position(b.spec()));
  };
  const Comparison c = compare(ball(), ball_at(0.0, 0.5), {wall()}, 720, 1.0 / 240.0, push);
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
  EXPECT_GT(c.steps_with_contacts, 100);
  EXPECT_GT(count(c, StepPath::kBodyAlone), 150);  // most of the approach
  EXPECT_GT(count(c, StepPath::kBodyAloneAfterCollisionDetection), 0);
  EXPECT_GE(count(c, StepPath::kWorld), c.steps_with_contacts);
}

TEST(BodyAlone, PassingBetweenObstaclesTouchingBothAtOnceIsBitIdentical) {
  // A turning box pushed along x between pairs of spheres that each reach
  // 2 cm into its path from both sides: two manifolds begin in the same
  // step, again and again, with stretches apart from everything between.
  physics::BodySpec spec;
  spec.mass = 5.0;
  spec.I_C_P = Eigen::Vector3d(0.3, 0.3, 0.3).asDiagonal();
  spec.parts.push_back({physics::CollisionBox{Vector3d::Constant(0.3)}, Eigen::Isometry3d::Identity()});
  std::vector<physics::Obstacle> spheres;
  for (const double x : {1.5, 3.0, 4.5})
    for (const double y : {-0.48, 0.48}) spheres.push_back({physics::CollisionSphere{0.2}, at(Vector3d(x, y, 0.0))});
  spheres.push_back({physics::CollisionSphere{0.2}, at(Vector3d(3.0, 5.0, 0.0))});  // never near
  physics::BodyState s;
  s.v_WC = Vector3d(1.0, 0.0, 0.0);
  s.w_W = Vector3d(0.2, 0.0, 0.0);
  const auto push = [](long, const physics::BodyState& state, physics::RigidAssembly& b) {
    b.apply_force(Vector3d(3.0, 0.0, 0.0), state.com_position(b.spec()));
  };
  const Comparison c = compare(spec, s, spheres, 1440, 1.0 / 240.0, push);
  EXPECT_EQ(c.first_difference, -1) << "step " << c.first_difference << ":" << c.what;
  EXPECT_GT(c.steps_with_contacts, 10);
  EXPECT_GT(count(c, StepPath::kBodyAlone), 100);
}

// The thresholds. Collision detection is left out while the body's box
// over the step stays inside its broadphase leaf, which Bullet grows by a
// margin (0.05 m) each time it moves it; the solver acts on a contact point
// at distance 0 or less. Far from the wall, stepped until Bullet has
// settled the wall into its static tree, then 20 steps:
std::array<long, 3> paths_far_away(double speed) {
  physics::RigidAssembly body(ball(), ball_at(-5.0, speed), {wall()});
  for (int n = 0; n < 10; ++n) body.step(1.0 / 240.0);
  std::array<long, 3> paths{};
  for (int n = 0; n < 20; ++n) ++paths[static_cast<std::size_t>(body.step(1.0 / 240.0))];
  return paths;
}

TEST(BodyAlone, BodyInsideItsBroadphaseLeafLeavesOutCollisionDetection) {
  EXPECT_EQ(paths_far_away(0.0), (std::array<long, 3>{20, 0, 0}));  // at rest, turning
}

TEST(BodyAlone, BodyLeavingItsBroadphaseLeafEveryStepGoesThroughCollisionDetection) {
  // 30 m/s: 0.125 m a step, more than the leaf's margin.
  EXPECT_EQ(paths_far_away(30.0), (std::array<long, 3>{0, 20, 0}));
}

// Just apart, the manifold has a point but the solver would not act on it.
TEST(BodyAlone, JustApartFromTheWallTheBodyStepsAloneAfterCollisionDetection) {
  physics::RigidAssembly body(ball(), ball_at(0.9 - 0.2 - 0.001, 0.0), {wall()});
  EXPECT_EQ(body.step(1.0 / 240.0), StepPath::kBodyAloneAfterCollisionDetection);
  EXPECT_TRUE(body.contacts().empty());
  EXPECT_GT(body.clearance().distance, 0.0);
}

TEST(BodyAlone, JustInsideTheWallTheWorldSolvesTheContact) {
  // Moving into the wall at 0.1 m/s: the solver's normal impulse stops it.
  physics::RigidAssembly body(ball(), ball_at(0.9 - 0.2 + 0.001, 0.1), {wall()});
  EXPECT_EQ(body.step(1.0 / 240.0), StepPath::kWorld);
  ASSERT_FALSE(body.contacts().empty());
  EXPECT_LE(body.state().v_WC.x(), 0.0);
}

}  // namespace
}  // namespace cot
