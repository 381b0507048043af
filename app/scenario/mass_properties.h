#pragma once
// Exact mass properties from geometry at uniform density.

#include <optional>
#include <string>
#include <vector>

#include "app/scenario/shapes.h"

namespace cot {

struct RigidMass {
  double mass = 0.0;
  Vec3 com = Vec3::Zero();      // in the frame the body is described in
  Mat3 inertia = Mat3::Zero();  // about com, axes of that frame
};

// Mass properties of a primitive of the given mass, in its own frame.
RigidMass primitive_mass(const PrimitiveShape& shape, double mass);
// Sum of bodies, each already expressed in a common frame.
RigidMass combine(const std::vector<RigidMass>& bodies);
// A rigid body moved by X (its com and inertia re-expressed in the outer frame).
RigidMass transformed(const RigidMass& body, const Eigen::Isometry3d& X);

// Why `inertia` cannot be a rigid body's inertia tensor for the integrator:
// not finite, not symmetric, a principal moment <= 0, principal moments
// that break I1 + I2 >= I3 (every real mass distribution keeps it), or a
// smallest moment below kMinPrincipalMomentRatio of the largest (the
// eigen-decomposition's error, ~1e-16 of the largest, would swamp it);
// nullopt when it can.
inline constexpr double kMinPrincipalMomentRatio = 1e-12;
std::optional<std::string> inertia_problem(const Mat3& inertia);

// Volume, centroid and second moment ∫ x xᵀ dV of a closed, outward-oriented
// triangle mesh, by the divergence theorem over origin-apex tetrahedra.
struct MeshMoments {
  double volume = 0.0;
  Vec3 centroid = Vec3::Zero();
  Mat3 second_moment = Mat3::Zero();  // about the origin
};
MeshMoments mesh_moments(const TriangleMesh& mesh);

// The payload, and the payload with the robots (point masses, the paper's
// model, unless they have an inertia of their own), both in the payload frame P.
struct MassProperties {
  RigidMass payload;  // com = O, inertia about O
  RigidMass system;   // com = C, inertia about C (the paper's J, Eq. 1)
};

// `inertia_override` replaces the payload's computed inertia about O.
// `robot_inertias`: each robot's own inertia about its centre in P's axes,
// one per robot, or empty for point-mass robots.
MassProperties compute_mass_properties(const Shape& shape, double payload_mass,
                                       const std::optional<Mat3>& inertia_override, double robot_mass,
                                       const std::vector<Vec3>& robot_positions,
                                       const std::vector<Mat3>& robot_inertias = {});

}  // namespace cot
