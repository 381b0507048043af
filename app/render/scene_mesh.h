#pragma once
// Triangle meshes of what the scene draws, built on the CPU: the payload's
// parts, and unit shapes for the robots and their arms. Positions and
// normals per corner (no index buffer), ready to upload.

#include <Eigen/Core>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot::render {

struct Mesh {
  std::vector<Eigen::Vector3f> positions;  // three per triangle, counter-clockwise from outside
  std::vector<Eigen::Vector3f> normals;    // one per position

  void append(const Mesh& other, const Eigen::Isometry3d& transform);
  std::size_t vertex_count() const { return positions.size(); }
};

// Box of edges `size`, centred on the origin, flat faces.
Mesh box_mesh(const Vec3& size);
// Sphere of `radius` about the origin, smooth.
Mesh sphere_mesh(double radius, int segments = 32, int rings = 16);
// Cylinder of `radius` and `length` along `axis` (0 = x, 1 = y, 2 = z),
// centred on the origin, smooth sides and flat caps.
Mesh cylinder_mesh(double radius, double length, int axis, int segments = 40);
// The triangles as given, each with its own flat normal (irregular meshes
// have no reliable smoothing groups). @throws std::invalid_argument for an
// index out of range.
Mesh triangle_mesh(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles);

// The whole payload in its frame P: every part, posed.
Mesh payload_mesh(const std::vector<PayloadPart>& parts);

}  // namespace cot::render
