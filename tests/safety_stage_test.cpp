// The safety stage's exact solve (docs/obstacles.md, "Safety stage") against
// closed forms and an independent solver.

#include "app/simulation/safety_stage.h"

#include <gtest/gtest.h>

#include <random>

namespace cot {
namespace {

// The projection of u0 onto an intersection of half-spaces by Dykstra's
// alternating projections: slow, but it converges to the same point by
// another road.
Vec3 dykstra(const Vec3& u0, const std::vector<BarrierConstraint>& constraints) {
  Vec3 u = u0;
  std::vector<Vec3> increments(constraints.size(), Vec3::Zero());
  for (int sweep = 0; sweep < 200000; ++sweep) {
    for (std::size_t j = 0; j < constraints.size(); ++j) {
      const Vec3 y = u + increments[j];
      const BarrierConstraint& c = constraints[j];
      const double gap = c.bound - c.normal.dot(y);
      const Vec3 projected = gap > 0.0 ? Vec3(y + gap * c.normal) : y;
      increments[j] = y - projected;
      u = projected;
    }
  }
  return u;
}

TEST(SafetyStage, LeavesAnAllowedForceAlone) {
  const Vec3 u0(1, 2, 3);
  EXPECT_EQ(nearest_allowed_force(u0, {{Vec3(1, 0, 0), 0.5}}), u0);
  EXPECT_EQ(nearest_allowed_force(u0, {}), u0);
}

// One constraint: the closed form u0 + (b − n·u0)·n.
TEST(SafetyStage, OneConstraintIsTheClosedForm) {
  const Vec3 n = Vec3(1, 2, -1).normalized();
  const Vec3 u0(0.3, -1, 2);
  const double b = 2.0;
  const Vec3 u = nearest_allowed_force(u0, {{n, b}});
  EXPECT_LT((u - (u0 + (b - n.dot(u0)) * n)).norm(), 1e-12);
}

// Up to 8 random constraints with a common force: the active-set point equals
// Dykstra's projection. Tolerance 1e-6 N: Dykstra's convergence.
TEST(SafetyStage, SeveralConstraintsMatchAnIndependentSolver) {
  std::mt19937 gen(7);
  std::normal_distribution<double> normal;
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int m = 1 + trial % 8;
    std::vector<BarrierConstraint> constraints;
    // Bounds that the force (0, 0, 0) meets with room, so they have a common force.
    for (int j = 0; j < m; ++j)
      constraints.push_back({Vec3(normal(gen), normal(gen), normal(gen)).normalized(), -0.2 - std::abs(normal(gen))});
    const Vec3 u0 = 3.0 * Vec3(normal(gen), normal(gen), normal(gen));
    const Vec3 u = nearest_allowed_force(u0, constraints);
    for (const auto& c : constraints) EXPECT_GE(c.normal.dot(u), c.bound - 1e-9);
    EXPECT_LT((u - dykstra(u0, constraints)).norm(), 1e-6) << "trial " << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 30);
}

// The barrier of one point: at rest at the clearance the stage asks for no
// pull toward the point (b = 0), and approaching it at λ·h asks for none
// either: −m·(2λ·ḣ + λ²·h) = 0 at ḣ = −λ·h/2.
TEST(SafetyStage, BarrierConstraintOfOnePoint) {
  const SafetySpec safety{0.5, 2.0, 3.0};
  const Vec3 point(0, 0, 0);
  const BarrierConstraint rest = barrier_constraint(safety, Vec3(0.5, 0, 0), Vec3::Zero(), point);
  EXPECT_NEAR(rest.bound, 0.0, 1e-15);
  EXPECT_LT((rest.normal - Vec3(1, 0, 0)).norm(), 1e-15);
  const BarrierConstraint approach = barrier_constraint(safety, Vec3(1.5, 0, 0), Vec3(-1, 0, 0), point);
  // h = 1, ḣ = −1: −m·(2λ·(−1) + λ²·1) = −3·(−4 + 4) = 0
  EXPECT_NEAR(approach.bound, 0.0, 1e-12);
  // Passing sideways counts no help from the turn of n (the safe side for a
  // convex obstacle): only the distance left, −m·λ²·h.
  const BarrierConstraint passing = barrier_constraint(safety, Vec3(1.0, 0, 0), Vec3(0, 2, 0), point);
  EXPECT_NEAR(passing.bound, -3.0 * (4.0 * 0.5), 1e-12);
}

}  // namespace
}  // namespace cot
