// The payload's surface: nearest points by hand for every shape, a mesh of a
// box against the box, the shipped non-convex rock as the loader loads it,
// and a compound whose parts overlap.

#include "app/scenario/payload_surface.h"

#include <gtest/gtest.h>

#include <cmath>

#include "app/common/random.h"
#include "app/scenario/obj_mesh.h"
#include "app/scenario/scenario_file.h"
#include "test_support.h"

namespace cot {
namespace {

using test::near;

// Hand cases are sums and products of a few exact decimals and one square
// root: 1e-12 is a thousand times their rounding.
constexpr double kHand = 1e-12;

void expect_surface_point(const Shape& shape, const Vec3& p, const Vec3& point, const Vec3& normal) {
  SCOPED_TRACE("p = " + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()));
  const SurfacePoint s = nearest_surface_point(shape, p);
  EXPECT_TRUE(near(s.point, point, kHand));
  EXPECT_TRUE(near(s.normal, normal.normalized(), kHand));
}

TriangleMesh box_mesh(const Vec3& size) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.push_back(
        0.5 * Vec3((i & 1) ? size.x() : -size.x(), (i & 2) ? size.y() : -size.y(), (i & 4) ? size.z() : -size.z()));
  // Outward, counter-clockwise faces of the box with corner bits (x, y, z).
  m.triangles = {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}};
  return m;
}

// The shipped rock as a scenario file loads it (scaled, oriented outward).
MeshShape loaded_rock() {
  nlohmann::json doc = test::box_scenario();
  doc["payload"]["shape"] = {{"type", "mesh"}, {"file", "../meshes/rock.obj"}, {"scale", 0.8}};
  return std::get<MeshShape>(parse_scenario(doc, test::scenarios_dir() / "surface-test.json").payload.shape);
}

Vec3 uniform_in_box(Random& random, const Vec3& half) {
  return Vec3(random.uniform(), random.uniform(), random.uniform()).cwiseProduct(2.0 * half) - half;
}

TEST(NearestSurfacePoint, BoxFacesEdgesCornersAndInside) {
  const Shape box = BoxShape{Vec3(2.0, 1.0, 0.5)};
  expect_surface_point(box, Vec3(3.0, 0.1, 0.1), Vec3(1.0, 0.1, 0.1), Vec3(1, 0, 0));
  expect_surface_point(box, Vec3(2.0, 1.5, 0.0), Vec3(1.0, 0.5, 0.0), Vec3(1, 1, 0));          // edge
  expect_surface_point(box, Vec3(2.0, -1.5, -1.25), Vec3(1.0, -0.5, -0.25), Vec3(1, -1, -1));  // corner
  expect_surface_point(box, Vec3(0.3, 0.5, 0.1), Vec3(0.3, 0.5, 0.1), Vec3(0, 1, 0));          // on a face
  expect_surface_point(box, Vec3(1.0, 0.5, 0.0), Vec3(1.0, 0.5, 0.0), Vec3(1, 0, 0));          // on an edge: first axis
  expect_surface_point(box, Vec3(0.9, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3(1, 0, 0));          // inside
  expect_surface_point(box, Vec3(0.0, 0.0, -0.2), Vec3(0.0, 0.0, -0.25), Vec3(0, 0, -1));      // inside
}

TEST(NearestSurfacePoint, SphereOutsideInsideAndCentre) {
  const Shape sphere = SphereShape{0.5};
  expect_surface_point(sphere, Vec3(0.0, 3.0, 4.0), Vec3(0.0, 0.3, 0.4), Vec3(0, 0.6, 0.8));
  expect_surface_point(sphere, Vec3(0.1, 0.0, 0.0), Vec3(0.5, 0.0, 0.0), Vec3(1, 0, 0));
  expect_surface_point(sphere, Vec3::Zero(), Vec3(0.0, 0.0, 0.5), Vec3(0, 0, 1));
}

TEST(NearestSurfacePoint, CylinderSideCapRimAndInside) {
  const Shape cylinder = CylinderShape{0.3, 1.2, 0};  // along x, caps at x = ±0.6
  expect_surface_point(cylinder, Vec3(0.2, 0.0, 1.0), Vec3(0.2, 0.0, 0.3), Vec3(0, 0, 1));      // side
  expect_surface_point(cylinder, Vec3(1.0, 0.1, 0.0), Vec3(0.6, 0.1, 0.0), Vec3(1, 0, 0));      // cap
  expect_surface_point(cylinder, Vec3(-1.0, 0.0, 0.7), Vec3(-0.6, 0.0, 0.3), Vec3(-1, 0, 1));   // rim
  expect_surface_point(cylinder, Vec3(0.55, 0.0, 0.0), Vec3(0.6, 0.0, 0.0), Vec3(1, 0, 0));     // inside, near the cap
  expect_surface_point(cylinder, Vec3(0.0, -0.25, 0.0), Vec3(0.0, -0.3, 0.0), Vec3(0, -1, 0));  // inside, near the side
  expect_surface_point(cylinder, Vec3::Zero(), Vec3(0.0, 0.3, 0.0), Vec3(0, 1, 0));             // on the axis
}

TEST(NearestSurfacePoint, MeshOfABoxAgreesWithTheBox) {
  const Vec3 size(1.2, 0.8, 0.4);
  const Shape box = BoxShape{size};
  const Shape mesh = MeshShape{"box.obj", Vec3::Ones(), box_mesh(size)};
  Random random({7});
  for (int i = 0; i < 2000; ++i) {
    // Inside and outside, one in eight inside.
    const Vec3 p = uniform_in_box(random, size);
    const SurfacePoint expected = nearest_surface_point(box, p), actual = nearest_surface_point(mesh, p);
    ASSERT_TRUE(near(actual.point, expected.point, kHand)) << p.transpose();
    ASSERT_TRUE(near(actual.normal, expected.normal, kHand)) << p.transpose();
  }
}

TEST(NearestSurfacePoint, NonConvexRockIsReachedAlongTheNormalAndNothingIsNearer) {
  const MeshShape rock = loaded_rock();
  const Shape shape = rock;
  Random random({8});
  int inside = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 p = uniform_in_box(random, Vec3::Constant(0.7));
    const SurfacePoint s = nearest_surface_point(shape, p);
    const double distance = (p - s.point).norm();
    const bool outside = winding_number(rock.mesh, p) < 0.5;
    inside += !outside;
    // p = q ± d·n: outside along the outward normal, inside against it
    // (faces, edges and corners alike). 1e-12 m: rounding of unit vectors
    // times distances below a metre.
    EXPECT_TRUE(near(p, s.point + (outside ? distance : -distance) * s.normal, kHand)) << p.transpose();
    EXPECT_NEAR(s.normal.norm(), 1.0, kHand);
    // Nothing on the mesh is nearer: no vertex, no triangle's centroid.
    for (const auto& t : rock.mesh.triangles) {
      const Vec3 centroid = (rock.mesh.vertices[t[0]] + rock.mesh.vertices[t[1]] + rock.mesh.vertices[t[2]]) / 3.0;
      ASSERT_LE(distance, (p - centroid).norm() + kHand);
      ASSERT_LE(distance, (p - rock.mesh.vertices[t[0]]).norm() + kHand);
    }
    // The point is on the surface: its own nearest point is itself.
    EXPECT_TRUE(near(nearest_surface_point(shape, s.point).point, s.point, kHand));
  }
  EXPECT_GT(inside, 10);  // both sides were tried
}

// A 2 m cube with a sphere of radius 0.5 sunk 0.2 into its +x face.
Shape cube_and_sphere() {
  CompoundShape c;
  c.parts.push_back({BoxShape{Vec3(2.0, 2.0, 2.0)}, Vec3::Zero(), Vec3::Zero(), std::nullopt});
  c.parts.push_back({SphereShape{0.5}, Vec3(1.3, 0.0, 0.0), Vec3::Zero(), std::nullopt});
  c.parts.push_back({BoxShape{Vec3(1.0, 1.0, 1.0)}, Vec3(0.0, 3.0, 0.0), Vec3(0.0, 0.0, M_PI / 4), std::nullopt});
  return c;
}

TEST(NearestSurfacePoint, CompoundTakesTheNearestPartInItsPose) {
  const Shape shape = cube_and_sphere();
  expect_surface_point(shape, Vec3(3.0, 0.0, 0.0), Vec3(1.8, 0.0, 0.0), Vec3(1, 0, 0));    // the sphere
  expect_surface_point(shape, Vec3(1.2, 0.0, 2.0), Vec3(1.0, 0.0, 1.0), Vec3(0.2, 0, 1));  // the cube's edge
  // The third part, turned 45° about z, shows an edge along +y.
  expect_surface_point(shape, Vec3(0.0, 5.0, 0.3), Vec3(0.0, 3.0 + std::sqrt(0.5), 0.3), Vec3(0, 1, 0));
}

TEST(NearestSurfacePoint, CompoundPointFromOutsideIsNeverInsideAnotherPart) {
  const Shape shape = cube_and_sphere();
  const auto strictly_inside = [](const Vec3& q) {
    // 1e-9 m: well above the rounding of a point on the other part's surface.
    return q.cwiseAbs().maxCoeff() < 1.0 - 1e-9 || (q - Vec3(1.3, 0, 0)).norm() < 0.5 - 1e-9;
  };
  Random random({9});
  int tried = 0;
  while (tried < 500) {
    // Around the seam where the sphere enters the cube.
    const Vec3 p = Vec3(1.0, 0.0, 0.0) + uniform_in_box(random, Vec3::Constant(0.8));
    if (p.cwiseAbs().maxCoeff() <= 1.0 || (p - Vec3(1.3, 0, 0)).norm() <= 0.5) continue;
    ++tried;
    EXPECT_FALSE(strictly_inside(nearest_surface_point(shape, p).point)) << p.transpose();
  }
}

TEST(NearestSurfacePoint, CompoundPointFromInsideMayLieInsideAnotherPart) {
  // Documented (docs/payload-surface.md): inside the payload, the nearest
  // point of any part is taken, here the cube's face under the sphere.
  expect_surface_point(cube_and_sphere(), Vec3(0.95, 0.0, 0.0), Vec3(1.0, 0.0, 0.0), Vec3(1, 0, 0));
}

}  // namespace
}  // namespace cot
