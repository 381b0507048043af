#include "app/render/scene_mesh.h"

#include <cmath>
#include <stdexcept>
#include <string>

namespace cot::render {
namespace {

using Vec3f = Eigen::Vector3f;

void add_triangle(Mesh& mesh, const Vec3f& a, const Vec3f& b, const Vec3f& c, const Vec3f& na, const Vec3f& nb,
                  const Vec3f& nc) {
  mesh.positions.insert(mesh.positions.end(), {a, b, c});
  mesh.normals.insert(mesh.normals.end(), {na, nb, nc});
}

void add_flat_triangle(Mesh& mesh, const Vec3f& a, const Vec3f& b, const Vec3f& c) {
  const Vec3f n = (b - a).cross(c - a).normalized();
  add_triangle(mesh, a, b, c, n, n, n);
}

}  // namespace

void Mesh::append(const Mesh& other, const Eigen::Isometry3d& transform) {
  const Eigen::Isometry3f X = transform.cast<float>();
  for (std::size_t i = 0; i < other.positions.size(); ++i) {
    positions.push_back(X * other.positions[i]);
    normals.push_back((X.linear() * other.normals[i]).normalized());
  }
}

Mesh box_mesh(const Vec3& size) {
  Mesh mesh;
  const Vec3f h = (0.5 * size).cast<float>();
  // Each face: its outward axis and two in-plane axes with u × v = normal.
  for (int axis = 0; axis < 3; ++axis) {
    for (const float sign : {-1.0f, 1.0f}) {
      Vec3f n = Vec3f::Zero();
      n[axis] = sign;
      Vec3f u = Vec3f::Zero(), v = Vec3f::Zero();
      u[(axis + 1) % 3] = 1.0f;
      v[(axis + 2) % 3] = 1.0f;
      if (sign < 0) std::swap(u, v);
      const Vec3f c = n.cwiseProduct(h);
      const Vec3f du = u.cwiseProduct(h), dv = v.cwiseProduct(h);
      const Vec3f p00 = c - du - dv, p10 = c + du - dv, p11 = c + du + dv, p01 = c - du + dv;
      add_triangle(mesh, p00, p10, p11, n, n, n);
      add_triangle(mesh, p00, p11, p01, n, n, n);
    }
  }
  return mesh;
}

Mesh sphere_mesh(double radius, int segments, int rings) {
  Mesh mesh;
  const auto point = [&](int ring, int segment) {
    const double polar = M_PI * ring / rings;
    const double azimuth = 2.0 * M_PI * segment / segments;
    return Vec3f(static_cast<float>(std::sin(polar) * std::cos(azimuth)),
                 static_cast<float>(std::sin(polar) * std::sin(azimuth)), static_cast<float>(std::cos(polar)));
  };
  const float r = static_cast<float>(radius);
  for (int ring = 0; ring < rings; ++ring) {
    for (int s = 0; s < segments; ++s) {
      const Vec3f a = point(ring, s), b = point(ring + 1, s), c = point(ring + 1, s + 1), d = point(ring, s + 1);
      if (ring > 0) add_triangle(mesh, r * a, r * b, r * d, a, b, d);
      if (ring < rings - 1) add_triangle(mesh, r * d, r * b, r * c, d, b, c);
    }
  }
  return mesh;
}

Mesh cylinder_mesh(double radius, double length, int axis, int segments) {
  if (axis < 0 || axis > 2) throw std::invalid_argument("cylinder axis must be 0, 1 or 2, got " + std::to_string(axis));
  Mesh mesh;
  const float r = static_cast<float>(radius), h = static_cast<float>(0.5 * length);
  // Built along z, then the axes are permuted so that z lands on `axis`.
  const auto place = [axis](const Vec3f& p) {
    Vec3f q;
    q[(axis + 1) % 3] = p.x();
    q[(axis + 2) % 3] = p.y();
    q[axis] = p.z();
    return q;
  };
  const Vec3f top = place(Vec3f(0, 0, 1)), bottom = place(Vec3f(0, 0, -1));
  for (int s = 0; s < segments; ++s) {
    const double a0 = 2.0 * M_PI * s / segments, a1 = 2.0 * M_PI * (s + 1) / segments;
    const Vec3f n0 = place(Vec3f(static_cast<float>(std::cos(a0)), static_cast<float>(std::sin(a0)), 0));
    const Vec3f n1 = place(Vec3f(static_cast<float>(std::cos(a1)), static_cast<float>(std::sin(a1)), 0));
    const Vec3f b0 = r * n0 - h * top, b1 = r * n1 - h * top, t0 = r * n0 + h * top, t1 = r * n1 + h * top;
    add_triangle(mesh, b0, b1, t1, n0, n1, n1);
    add_triangle(mesh, b0, t1, t0, n0, n1, n0);
    add_triangle(mesh, h * top, t0, t1, top, top, top);
    add_triangle(mesh, h * bottom, b1, b0, bottom, bottom, bottom);
  }
  return mesh;
}

Mesh triangle_mesh(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles) {
  Mesh mesh;
  const int count = static_cast<int>(vertices.size());
  for (const auto& t : triangles) {
    for (const int i : t)
      if (i < 0 || i >= count)
        throw std::invalid_argument("mesh triangle index " + std::to_string(i) + " out of range (" +
                                    std::to_string(count) + " vertices)");
    add_flat_triangle(mesh, vertices[t[0]].cast<float>(), vertices[t[1]].cast<float>(), vertices[t[2]].cast<float>());
  }
  return mesh;
}

Mesh payload_mesh(const std::vector<PayloadPart>& parts) {
  Mesh mesh;
  for (const auto& part : parts) {
    Eigen::Isometry3d X_PF = Eigen::Isometry3d::Identity();
    X_PF.linear() = part.orientation.normalized().toRotationMatrix();
    X_PF.translation() = part.position;
    switch (part.kind) {
      case PayloadPart::Kind::kBox:
        mesh.append(box_mesh(part.size), X_PF);
        break;
      case PayloadPart::Kind::kSphere:
        mesh.append(sphere_mesh(part.radius), X_PF);
        break;
      case PayloadPart::Kind::kCylinder:
        mesh.append(cylinder_mesh(part.radius, part.length, part.axis), X_PF);
        break;
      case PayloadPart::Kind::kMesh:
        mesh.append(triangle_mesh(part.vertices, part.triangles), X_PF);
        break;
    }
  }
  return mesh;
}

}  // namespace cot::render
