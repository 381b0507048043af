#include "app/scenario/payload_surface.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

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

}  // namespace cot
