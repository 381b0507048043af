#include "app/scenario/mass_properties.h"

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>

namespace cot {

namespace {

// Inertia about the origin of a point mass at p: m (|p|² I − p pᵀ).
Mat3 point_inertia(double mass, const Vec3& p) {
  return mass * (p.squaredNorm() * Mat3::Identity() - p * p.transpose());
}

std::string moments_text(const Vec3& m) {
  char text[96];
  std::snprintf(text, sizeof text, "%.6g, %.6g, %.6g", m(0), m(1), m(2));
  return text;
}

}  // namespace

std::optional<std::string> inertia_problem(const Mat3& inertia) {
  if (!inertia.allFinite()) return "is not finite";
  if (!inertia.isApprox(inertia.transpose(), 1e-12 * inertia.norm())) return "is not symmetric";
  const Vec3 principal = Eigen::SelfAdjointEigenSolver<Mat3>(inertia).eigenvalues();  // ascending
  const std::string moments = " (principal moments " + moments_text(principal) + ")";
  if (!(principal(0) > 0.0)) return "is not positive definite" + moments;
  if (principal(0) + principal(1) < principal(2) * (1.0 - 1e-9))
    return "is not a physical inertia: principal moments violate I1 + I2 >= I3" + moments;
  if (principal(0) < kMinPrincipalMomentRatio * principal(2))
    return "has principal moments too far apart: the smallest is below 1e-12 of the largest" + moments;
  return std::nullopt;
}

MeshMoments mesh_moments(const TriangleMesh& mesh) {
  // Covariance of the canonical tetrahedron (0, e1, e2, e3), ∫ x xᵀ dV / det.
  static const Mat3 kCanonical = (Mat3() << 2, 1, 1, 1, 2, 1, 1, 1, 2).finished() / 120.0;
  MeshMoments m;
  Vec3 first_moment = Vec3::Zero();
  for (const auto& tri : mesh.triangles) {
    Mat3 A;
    A.col(0) = mesh.vertices[tri[0]];
    A.col(1) = mesh.vertices[tri[1]];
    A.col(2) = mesh.vertices[tri[2]];
    const double det = A.determinant();
    m.volume += det / 6.0;
    first_moment += det / 24.0 * (A.col(0) + A.col(1) + A.col(2));
    m.second_moment += det * A * kCanonical * A.transpose();
  }
  if (m.volume != 0.0) m.centroid = first_moment / m.volume;
  return m;
}

RigidMass primitive_mass(const PrimitiveShape& shape, double mass) {
  struct Visitor {
    double mass;
    RigidMass operator()(const BoxShape& b) const {
      const Vec3 s2 = b.size.cwiseProduct(b.size);
      return {mass, Vec3::Zero(), mass / 12.0 * Vec3(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal()};
    }
    RigidMass operator()(const SphereShape& s) const {
      return {mass, Vec3::Zero(), 0.4 * mass * s.radius * s.radius * Mat3::Identity()};
    }
    RigidMass operator()(const CylinderShape& c) const {
      const double across = mass * (3.0 * c.radius * c.radius + c.length * c.length) / 12.0;
      Vec3 d = Vec3::Constant(across);
      d[c.axis] = 0.5 * mass * c.radius * c.radius;
      return {mass, Vec3::Zero(), d.asDiagonal()};
    }
    RigidMass operator()(const MeshShape& s) const {
      const MeshMoments mm = mesh_moments(s.mesh);
      const Mat3 S = mm.second_moment - mm.volume * mm.centroid * mm.centroid.transpose();
      const double density = mass / mm.volume;
      return {mass, mm.centroid, density * (S.trace() * Mat3::Identity() - S)};
    }
  };
  return std::visit(Visitor{mass}, shape);
}

RigidMass transformed(const RigidMass& body, const Eigen::Isometry3d& X) {
  const Mat3 R = X.linear();
  return {body.mass, X * body.com, R * body.inertia * R.transpose()};
}

RigidMass combine(const std::vector<RigidMass>& bodies) {
  RigidMass total;
  for (const auto& b : bodies) {
    total.mass += b.mass;
    total.com += b.mass * b.com;
  }
  total.com /= total.mass;
  for (const auto& b : bodies) total.inertia += b.inertia + point_inertia(b.mass, b.com - total.com);
  return total;
}

MassProperties compute_mass_properties(const Shape& shape, double payload_mass,
                                       const std::optional<Mat3>& inertia_override, double robot_mass,
                                       const std::vector<Vec3>& robot_positions,
                                       const std::vector<Mat3>& robot_inertias) {
  std::vector<RigidMass> parts;
  for (const auto& leaf : flatten(shape, payload_mass))
    parts.push_back(transformed(primitive_mass(leaf.shape, leaf.mass), leaf.X_PS));
  MassProperties out;
  out.payload = combine(parts);
  if (inertia_override) out.payload.inertia = *inertia_override;

  std::vector<RigidMass> system{out.payload};
  for (std::size_t i = 0; i < robot_positions.size(); ++i)
    system.push_back({robot_mass, robot_positions[i], robot_inertias.empty() ? Mat3::Zero() : robot_inertias[i]});
  out.system = combine(system);
  return out;
}

}  // namespace cot
