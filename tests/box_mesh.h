#pragma once
// A triangle mesh of a box, for tests that compare a mesh with the shape.

#include "app/scenario/shapes.h"

namespace cot::test {

// A closed, outward-oriented mesh of the axis-aligned box of edge lengths
// `size` centred on the origin: 8 corners, 12 triangles.
inline TriangleMesh box_mesh(const Vec3& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(
        0.5 * Vec3((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(), (i & 4) ? size.z() : -size.z()));
  // Outward, counter-clockwise faces of the box with corner bits (x, y, z).
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

}  // namespace cot::test
