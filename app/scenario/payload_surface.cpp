#include "app/scenario/payload_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "app/scenario/obj_mesh.h"

namespace cot {

namespace {

// A point this close to the surface, relative to the shape's size, counts as
// on it: about 1e7 times the rounding of one pose transform, and far below
// any distance that matters to a robot. Off the surface by less than this,
// the direction to the point is rounding noise, so the face normal is used.
constexpr double kOnSurface = 1e-9;

SurfacePoint nearest_on(const BoxShape& box, const Vec3& p) {
  const Vec3 half = 0.5 * box.size;
  const Vec3 q = p.cwiseMax(-half).cwiseMin(half);
  const Vec3 offset = p - q;
  if (offset.norm() > kOnSurface * half.maxCoeff()) return {q, offset.normalized()};
  // On or inside the box: the face with the smallest gap (the first on a tie).
  Eigen::Index k = 0;
  (half - q.cwiseAbs()).minCoeff(&k);
  const double side = q[k] < 0.0 ? -1.0 : 1.0;
  SurfacePoint s{q, Vec3::Zero()};
  s.point[k] = side * half[k];
  s.normal[k] = side;
  return s;
}

SurfacePoint nearest_on(const SphereShape& sphere, const Vec3& p) {
  const double r = p.norm();
  const Vec3 n = r > 0.0 ? Vec3(p / r) : Vec3::UnitZ();  // the centre: every point is nearest; take +z
  return {sphere.radius * n, n};
}

SurfacePoint nearest_on(const CylinderShape& cylinder, const Vec3& p) {
  const Vec3 axis = Vec3::Unit(cylinder.axis);
  const double half = 0.5 * cylinder.length;
  const double a = p[cylinder.axis];
  Vec3 radial = p;
  radial[cylinder.axis] = 0.0;
  const double r = radial.norm();
  // On the axis every side point is equally near: take the next coordinate axis.
  const Vec3 out = r > 0.0 ? Vec3(radial / r) : Vec3::Unit((cylinder.axis + 1) % 3);
  // The solid is a disc times an interval, so its nearest point clamps each.
  const double qr = std::min(r, cylinder.radius), qa = std::clamp(a, -half, half);
  const Vec3 q = qr * out + qa * axis;
  const Vec3 offset = p - q;
  if (offset.norm() > kOnSurface * std::max(cylinder.radius, half)) return {q, offset.normalized()};
  // On or inside: the side or the cap, whichever is nearer (the side on a tie).
  if (cylinder.radius - qr <= half - std::abs(qa)) return {cylinder.radius * out + qa * axis, out};
  const double side = qa < 0.0 ? -1.0 : 1.0;
  return {qr * out + side * half * axis, side * axis};
}

// The point of triangle (a, b, c) nearest to p (Ericson, Real-Time Collision
// Detection, 5.1.5), and whether it lies inside the triangle rather than on
// an edge or a corner.
struct TrianglePoint {
  Vec3 point;
  bool inside_face = false;
};

TrianglePoint nearest_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {a};
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {b};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return {a + d1 / (d1 - d3) * ab};
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {c};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return {a + d2 / (d2 - d6) * ac};
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return {b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b)};
  const double scale = 1.0 / (va + vb + vc);
  return {a + vb * scale * ab + vc * scale * ac, true};
}

SurfacePoint nearest_on(const MeshShape& shape, const Vec3& p) {
  const TriangleMesh& mesh = shape.mesh;
  double best = std::numeric_limits<double>::infinity();
  TrianglePoint nearest;
  Vec3 area_normal = Vec3::Zero();
  double longest_edge = 0.0;
  for (const auto& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const Vec3 n = (b - a).cross(c - a);
    if (n.squaredNorm() == 0.0) continue;  // no area: its points are on its neighbours' edges
    const TrianglePoint candidate = nearest_on_triangle(p, a, b, c);
    const double d2 = (p - candidate.point).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = candidate;
      area_normal = n;
      longest_edge = std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()});
    }
  }
  if (!std::isfinite(best)) throw std::invalid_argument("mesh " + shape.file + " has no triangle with an area");
  const Vec3 face_normal = area_normal.normalized();
  const double distance = std::sqrt(best);
  if (nearest.inside_face || distance <= kOnSurface * longest_edge) return {nearest.point, face_normal};
  // At an edge or corner the faces around it disagree; the direction to p
  // does not, pointing out of the solid where p is outside it.
  const Vec3 towards_p = (p - nearest.point) / distance;
  return {nearest.point, winding_number(mesh, p) < 0.5 ? towards_p : Vec3(-towards_p)};
}

SurfacePoint nearest_on(const PrimitiveShape& shape, const Vec3& p_S) {
  return std::visit([&](const auto& s) { return nearest_on(s, p_S); }, shape);
}

}  // namespace

SurfacePoint nearest_surface_point(const Shape& shape, const Vec3& p_P) {
  // A compound's surface is the part of its leaves' surfaces that no other
  // leaf covers. For p outside the payload the nearest leaf point is never
  // covered: were it inside another leaf, points of that leaf nearer to p
  // would lie on the segment towards p. So the nearest over the leaves is
  // exact there (docs/payload-surface.md says what happens inside).
  SurfacePoint nearest;
  double best = std::numeric_limits<double>::infinity();
  for (const Primitive& leaf : flatten(shape, 1.0)) {
    const SurfacePoint s_S = nearest_on(leaf.shape, leaf.X_PS.inverse() * p_P);
    const Vec3 q_P = leaf.X_PS * s_S.point;
    const double d2 = (p_P - q_P).squaredNorm();
    if (d2 < best) {
      best = d2;
      nearest = {q_P, leaf.X_PS.linear() * s_S.normal};
    }
  }
  return nearest;
}

namespace {

using Patch = SurfaceSampler::Patch;

// A point uniform in the unit disc, by rejection from the square (π/4 of
// the pairs are kept), and never the centre, so that it has a direction.
Eigen::Vector2d uniform_in_unit_disc(Random& random) {
  while (true) {
    const Eigen::Vector2d p(2.0 * random.uniform() - 1.0, 2.0 * random.uniform() - 1.0);
    const double s = p.squaredNorm();
    if (s > 0.0 && s < 1.0) return p;
  }
}

SurfacePoint draw(const SurfaceSampler::Rectangle& r, Random& random) {
  const double s = 2.0 * random.uniform() - 1.0, t = 2.0 * random.uniform() - 1.0;
  return {r.centre + s * r.half_u + t * r.half_v, r.normal};
}

SurfacePoint draw(const SurfaceSampler::Triangle& t, Random& random) {
  // sqrt(u) makes the density grow linearly away from a, as the triangle's
  // width does (Osada et al. 2002, Eq. 1).
  const double s = std::sqrt(random.uniform()), w = random.uniform();
  return {t.a + s * (1.0 - w) * t.ab + s * w * t.ac, t.normal};
}

SurfacePoint draw(const SurfaceSampler::Disc& d, Random& random) {
  const Eigen::Vector2d p = uniform_in_unit_disc(random);
  return {d.centre + p.x() * d.u + p.y() * d.v, d.normal};
}

SurfacePoint draw(const SurfaceSampler::CylinderSide& c, Random& random) {
  // A point uniform in the disc has a direction uniform in angle.
  const Eigen::Vector2d p = uniform_in_unit_disc(random).normalized();
  const Vec3 radial = p.x() * c.u + p.y() * c.v;
  const double along = 2.0 * random.uniform() - 1.0;
  return {c.centre + radial + along * c.half_axis, radial.normalized()};
}

SurfacePoint draw(const SurfaceSampler::Sphere& s, Random& random) {
  // Marsaglia (1972): from a point (x, y) in the unit disc with r² = s,
  // (2x√(1−s), 2y√(1−s), 1−2s) is uniform on the unit sphere.
  const Eigen::Vector2d p = uniform_in_unit_disc(random);
  const double r2 = p.squaredNorm(), k = 2.0 * std::sqrt(1.0 - r2);
  const Vec3 radial = k * p.x() * s.u + k * p.y() * s.v + (1.0 - 2.0 * r2) * s.w;
  return {s.centre + radial, radial.normalized()};
}

// The patches of a leaf placed at X_PS, each with its area.
struct AreaPatch {
  Patch patch;
  double area = 0.0;
};

std::vector<AreaPatch> patches_of(const BoxShape& box, const Eigen::Isometry3d& X) {
  const Mat3 R = X.linear();
  const Vec3 half = 0.5 * box.size;
  std::vector<AreaPatch> out;
  for (int k = 0; k < 3; ++k) {
    const int i = (k + 1) % 3, j = (k + 2) % 3;
    for (const double side : {1.0, -1.0}) {
      const Vec3 normal = side * R.col(k);
      out.push_back({SurfaceSampler::Rectangle{X.translation() + half[k] * normal, half[i] * R.col(i),
                                               half[j] * R.col(j), normal},
                     4.0 * half[i] * half[j]});
    }
  }
  return out;
}

std::vector<AreaPatch> patches_of(const SphereShape& sphere, const Eigen::Isometry3d& X) {
  const Mat3 R = sphere.radius * X.linear();
  return {{SurfaceSampler::Sphere{X.translation(), R.col(0), R.col(1), R.col(2)},
           4.0 * M_PI * sphere.radius * sphere.radius}};
}

std::vector<AreaPatch> patches_of(const CylinderShape& cylinder, const Eigen::Isometry3d& X) {
  const Mat3 R = X.linear();
  const Vec3 axis = R.col(cylinder.axis);
  const Vec3 u = cylinder.radius * R.col((cylinder.axis + 1) % 3), v = cylinder.radius * R.col((cylinder.axis + 2) % 3);
  const Vec3 half_axis = 0.5 * cylinder.length * axis;
  const double cap_area = M_PI * cylinder.radius * cylinder.radius;
  return {
      {SurfaceSampler::CylinderSide{X.translation(), u, v, half_axis}, 2.0 * M_PI * cylinder.radius * cylinder.length},
      {SurfaceSampler::Disc{X.translation() + half_axis, u, v, axis}, cap_area},
      {SurfaceSampler::Disc{X.translation() - half_axis, u, v, -axis}, cap_area}};
}

std::vector<AreaPatch> patches_of(const MeshShape& shape, const Eigen::Isometry3d& X) {
  std::vector<AreaPatch> out;
  // A cavity's walls are surface too, but no robot reaches them.
  for (const int i : outer_triangles(shape.mesh)) {
    const auto& t = shape.mesh.triangles[i];
    const Vec3 a = X * shape.mesh.vertices[t[0]];
    const Vec3 ab = X * shape.mesh.vertices[t[1]] - a, ac = X * shape.mesh.vertices[t[2]] - a;
    const Vec3 n = ab.cross(ac);
    const double twice_area = n.norm();
    if (twice_area > 0.0) out.push_back({SurfaceSampler::Triangle{a, ab, ac, n / twice_area}, 0.5 * twice_area});
  }
  return out;
}

// Whether `p_P` is inside `leaf` or on its surface.
bool contains(const Primitive& leaf, const Vec3& p_P) {
  const Vec3 p = leaf.X_PS.inverse() * p_P;
  struct Visitor {
    const Vec3& p;
    bool operator()(const BoxShape& b) const { return (p.cwiseAbs() - 0.5 * b.size).maxCoeff() <= 0.0; }
    bool operator()(const SphereShape& s) const { return p.norm() <= s.radius; }
    bool operator()(const CylinderShape& c) const {
      Vec3 radial = p;
      radial[c.axis] = 0.0;
      return radial.norm() <= c.radius && std::abs(p[c.axis]) <= 0.5 * c.length;
    }
    bool operator()(const MeshShape& m) const {
      Eigen::AlignedBox3d bounds;
      for (const auto& v : m.mesh.vertices) bounds.extend(v);
      return bounds.contains(p) && winding_number(m.mesh, p) >= 0.5;
    }
  };
  return std::visit(Visitor{p}, leaf.shape);
}

constexpr int kMaxCoveredDraws = 100000;

}  // namespace

SurfaceSampler::SurfaceSampler(const Shape& shape) : leaves_(flatten(shape, 1.0)) {
  double sum = 0.0;
  for (std::size_t i = 0; i < leaves_.size(); ++i) {
    const auto patches = std::visit([&](const auto& s) { return patches_of(s, leaves_[i].X_PS); }, leaves_[i].shape);
    for (const AreaPatch& p : patches) {
      patches_.push_back(p.patch);
      patch_leaf_.push_back(i);
      cumulative_area_.push_back(sum += p.area);
    }
  }
  if (patches_.empty()) throw std::invalid_argument("the payload's surface has no area");
  // The square root of the area is a length of the payload's size; see kOnSurface.
  covered_margin_ = kOnSurface * std::sqrt(area());
}

bool SurfaceSampler::on_outer_surface(const SurfacePoint& s, std::size_t leaf) const {
  // Just outside the surface must be outside every other part, or the point
  // is covered by it (overlapping parts, or faces pressed together). Where
  // parts share a face the same way round (coplanar faces), just inside is
  // inside both: the part listed first keeps that face.
  const Vec3 outside = s.point + covered_margin_ * s.normal, inside = s.point - covered_margin_ * s.normal;
  for (std::size_t j = 0; j < leaves_.size(); ++j) {
    if (j == leaf) continue;
    if (contains(leaves_[j], outside) || (j < leaf && contains(leaves_[j], inside))) return false;
  }
  return true;
}

SurfacePoint SurfaceSampler::sample(Random& random) const {
  for (int draw_count = 0; draw_count < kMaxCoveredDraws; ++draw_count) {
    const auto pick = std::upper_bound(cumulative_area_.begin(), cumulative_area_.end(), random.uniform() * area());
    const std::size_t i = std::min<std::size_t>(pick - cumulative_area_.begin(), patches_.size() - 1);
    const SurfacePoint s = std::visit([&](const auto& patch) { return draw(patch, random); }, patches_[i]);
    if (leaves_.size() == 1 || on_outer_surface(s, patch_leaf_[i])) return s;
  }
  throw std::runtime_error("the payload's parts cover one another: " + std::to_string(kMaxCoveredDraws) +
                           " points drawn on their surfaces in a row were all inside another part");
}

std::vector<RobotSpec> place_robots_on_surface(const SurfaceSampler& sampler, std::size_t count, double robot_size,
                                               Random& random) {
  std::vector<RobotSpec> robots;
  robots.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    const SurfacePoint s = sampler.sample(random);
    RobotSpec robot;
    robot.position = s.point + 0.5 * robot_size * s.normal;
    robot.grip = s.point;
    robots.push_back(robot);
  }
  return robots;
}

}  // namespace cot
