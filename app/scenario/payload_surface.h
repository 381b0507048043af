#pragma once
// The payload's surface, in the payload frame P: the point nearest to a
// robot (where a robot has no `grip`) and points drawn uniformly by area
// (random placements in campaigns). What each shape does, and how compounds
// and non-convex meshes are treated: docs/payload-surface.md.

#include <cstddef>
#include <variant>
#include <vector>

#include "app/common/random.h"
#include "app/scenario/scenario.h"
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

// Points drawn uniformly by area over the payload's outer surface: every
// face of a box, a sphere, a cylinder's side and caps, a mesh's triangles
// (not a cavity's), and a compound's parts, where surface that lies inside
// another part is not surface and is never drawn. Built once per shape;
// each draw picks a patch (a face, a triangle, a cap...) from a cumulative
// area table, O(log patches), then a point in it. Only +, −, ×, ÷ and √ are
// used (no trigonometry, no std:: distributions), so one Random stream
// gives the same points on every machine (the build turns off fused multiply-adds).
class SurfaceSampler {
 public:
  explicit SurfaceSampler(const Shape& shape);

  // The area drawn from: the parts' outer surfaces summed. Where a
  // compound's parts overlap, the covered surface (never drawn) counts too.
  double area() const { return cumulative_area_.back(); }

  // Const and without hidden state: one sampler can serve every worker
  // thread, each drawing from its own Random.
  // @throws std::runtime_error for a compound whose parts cover one another
  // so nearly completely that 100000 draws in a row were covered.
  SurfacePoint sample(Random& random) const;

  // The patches, in the payload frame.
  struct Rectangle {
    Vec3 centre, half_u, half_v, normal;  // half edges
  };
  struct Triangle {
    Vec3 a, ab, ac, normal;
  };
  struct Disc {
    Vec3 centre, u, v, normal;  // u, v: orthogonal radius vectors
  };
  struct CylinderSide {
    Vec3 centre, u, v, half_axis;  // u, v: orthogonal radius vectors; half_axis: centre to a cap
  };
  struct Sphere {
    Vec3 centre, u, v, w;  // orthogonal radius vectors
  };
  using Patch = std::variant<Rectangle, Triangle, Disc, CylinderSide, Sphere>;

 private:
  bool on_outer_surface(const SurfacePoint& s, std::size_t leaf) const;

  std::vector<Primitive> leaves_;
  std::vector<Patch> patches_;
  std::vector<std::size_t> patch_leaf_;
  std::vector<double> cumulative_area_;  // patches_[0..i] together
  double covered_margin_ = 0.0;          // how far off the surface "inside another part" is tested
};

// The most robots a placement on the surface makes (a scenario's
// `robots.surface.count`, a campaign's `robots.count`).
inline constexpr std::size_t kMaxSurfaceRobots = 1000;

// `count` robots on the surface, drawn from `random` one after the other:
// each centre robot_size/2 out along the normal, its grip the surface point.
std::vector<RobotSpec> place_robots_on_surface(const SurfaceSampler& sampler, std::size_t count, double robot_size,
                                               Random& random);

}  // namespace cot
