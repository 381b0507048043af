#pragma once
// Exact mass properties from geometry at uniform density.

#include <optional>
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
