#pragma once
// The safety stage of a robot's stack (docs/obstacles.md, "Safety stage"):
// between its controller and its actuator, it changes the commanded force as
// little as possible so that a second-order control barrier function holds
// for the robot's distance to every obstacle point it senses.
//
// For a sensed point p, with d = |x − p|, n = (x − p)/d, h = d − clearance:
//   ḣ = n·v,   ḧ = n·a + vᵀ·∇²d·v ≥ n·a,   nominal model a = u/m
// (d is the distance to a convex obstacle, re-sensed at every update, and
// its Hessian is positive semidefinite), and the stage asks
// n·u/m + 2λ·ḣ + λ²·h ≥ 0 (both roots of the decay at −λ), a half-space
// n·u ≥ b of forces, which implies ḧ + 2λ·ḣ + λ²·h ≥ 0. It returns the force nearest to the
// controller's in all of them: the minimum-norm correction, found exactly by
// an active-set search over at most three active constraints (forces are 3D).

#include <vector>

#include "app/scenario/scenario.h"

namespace cot {

// One half-space n·u ≥ b of allowed forces.
struct BarrierConstraint {
  Vec3 normal = Vec3::Zero();
  double bound = 0.0;
};

// The constraint of one sensed point for a robot at x moving at v.
BarrierConstraint barrier_constraint(const SafetySpec& safety, const Vec3& x, const Vec3& v, const Vec3& point);

// argmin |u − u_nominal|² over the forces in every half-space. When they
// have no common force (points on opposite sides closer than the clearance
// allows), the nearest force that meets the most violated one alone.
Vec3 nearest_allowed_force(const Vec3& u_nominal, const std::vector<BarrierConstraint>& constraints);

// The stage: the force a robot at x moving at v (as it senses them) may ask
// for instead of u, given the obstacle points it senses.
Vec3 safe_force(const SafetySpec& safety, const Vec3& u, const Vec3& x, const Vec3& v, const std::vector<Vec3>& points);

}  // namespace cot
