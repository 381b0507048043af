#pragma once
// The payload's surface, in the payload frame P: the point nearest to a
// robot (where a robot has no `grip`) and points drawn uniformly by area
// (random placements in campaigns). What each shape does, and how compounds
// and non-convex meshes are treated: docs/payload-surface.md.

#include "app/scenario/shapes.h"

namespace cot {

struct SurfacePoint {
  Vec3 point = Vec3::Zero();    // on the surface, payload frame
  Vec3 normal = Vec3::UnitZ();  // unit, pointing out of the payload
};

// The point of the payload's surface nearest to `p_P`. For a point outside
// the payload it is exact for every shape; the normal is the face's where
// the point lies inside a face, and the unit direction from the point
// towards `p_P` at an edge, corner or rim (the only direction along which
// `p_P` is reached). A compound gives the nearest over its parts.
SurfacePoint nearest_surface_point(const Shape& shape, const Vec3& p_P);

}  // namespace cot
