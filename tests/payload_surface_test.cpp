// The payload's surface (docs/payload-surface.md): nearest points by hand
// for every shape, a mesh of a box against the box, the shipped non-convex
// rock as the loader loads it, and compounds; draws uniform by area, per
// face, per triangle group and per visible part, within binomial bounds;
// determinism; robots placed on the surface.

#include "app/scenario/payload_surface.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "app/common/random.h"
#include "app/scenario/mass_properties.h"
#include "app/scenario/obj_mesh.h"
#include "app/scenario/scenario_file.h"
#include "box_mesh.h"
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
  const Shape mesh = MeshShape{"box.obj", Vec3::Ones(), test::box_mesh(size)};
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

// --- Sampling by area ------------------------------------------------------

// Draws per share test. A share p of n draws has a binomial standard
// deviation sqrt(p(1 − p)/n); the tests allow 5 of them. A correct sampler
// passes that for a given seed with probability 1 − 6e-7 per share, so a
// change of seed or of the draw order does not make it fail, while the
// samplers that are wrong in the usual ways miss by 40σ and more (each test
// says by how much).
constexpr int kDraws = 60000;

::testing::AssertionResult share_matches(const std::string& what, int count, double expected_share) {
  const double share = static_cast<double>(count) / kDraws;
  const double bound = 5.0 * std::sqrt(expected_share * (1.0 - expected_share) / kDraws);
  if (std::abs(share - expected_share) <= bound) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << what << ": share " << share << ", expected " << expected_share << " ± "
                                       << bound;
}

// Counts the draws in each group that `group_of` names (empty: none).
std::map<std::string, int> draw_groups(const SurfaceSampler& sampler, std::uint64_t seed,
                                       const std::function<std::string(const SurfacePoint&)>& group_of) {
  Random random({seed});
  std::map<std::string, int> counts;
  for (int i = 0; i < kDraws; ++i) ++counts[group_of(sampler.sample(random))];
  return counts;
}

// The face of an axis-aligned box a point with that normal lies on.
std::string face_name(const SurfacePoint& s) {
  for (int k = 0; k < 3; ++k)
    if (std::abs(std::abs(s.normal[k]) - 1.0) < 1e-12) return std::string(s.normal[k] > 0 ? "+" : "-") + "xyz"[k];
  return "not a face normal";
}

// Every draw lies on the shape's surface with the surface's normal there:
// the nearest surface point to it is itself, up to rounding (1e-12 on
// shapes of a few metres: a thousand roundings).
void expect_draws_on_surface(const Shape& shape, int draws) {
  const SurfaceSampler sampler(shape);
  Random random({99});
  for (int i = 0; i < draws; ++i) {
    const SurfacePoint s = sampler.sample(random);
    const SurfacePoint nearest = nearest_surface_point(shape, s.point);
    ASSERT_TRUE(near(nearest.point, s.point, kHand)) << i;
    ASSERT_TRUE(near(nearest.normal, s.normal, kHand)) << i;
    ASSERT_NEAR(s.normal.norm(), 1.0, kHand);
  }
}

TEST(SurfaceSampler, BoxFacesAreDrawnByArea) {
  // Faces of 8, 4 and 2 m², two of each: shares 2/7, 1/7 and 1/14. A
  // sampler uniform per face rather than per area gives 1/6 each, 0.095
  // off the small faces' 1/14, where 5σ is 0.0053 (90σ).
  const SurfaceSampler sampler(BoxShape{Vec3(1.0, 2.0, 4.0)});
  EXPECT_NEAR(sampler.area(), 28.0, kHand);
  const auto counts = draw_groups(sampler, 1, face_name);
  const std::map<std::string, double> area = {{"+x", 8}, {"-x", 8}, {"+y", 4}, {"-y", 4}, {"+z", 2}, {"-z", 2}};
  for (const auto& [face, a] : area) {
    EXPECT_TRUE(share_matches(face, counts.count(face) ? counts.at(face) : 0, a / 28.0));
  }
  expect_draws_on_surface(BoxShape{Vec3(1.0, 2.0, 4.0)}, 2000);
}

TEST(SurfaceSampler, SphereIsUniformByArea) {
  // Archimedes: the cap above z = r/2 has a quarter of the area. Angles
  // drawn uniformly (θ, φ) would put a third there: 0.083 off, 47σ.
  const double r = 0.5;
  const SurfaceSampler sampler(SphereShape{r});
  EXPECT_NEAR(sampler.area(), M_PI, kHand);
  const auto counts = draw_groups(sampler, 2, [&](const SurfacePoint& s) {
    EXPECT_NEAR(s.point.norm(), r, kHand);
    return s.point.z() > 0.5 * r ? "cap" : "rest";
  });
  EXPECT_TRUE(share_matches("cap", counts.at("cap"), 0.25));
  expect_draws_on_surface(SphereShape{r}, 2000);
}
TEST(SurfaceSampler, CylinderSideAndCapsAreDrawnByArea) {
  // Side 2πrL, caps πr² each: with r = 0.3, L = 1.2 the side has
  // L/(L + r) = 0.8. One patch in three would be 0.47 off (260σ). Inside a
  // cap, the disc r < R/2 has a quarter of its area; a radius drawn
  // uniformly would put half there (0.25 off, 36σ on the caps' fifth).
  const double radius = 0.3, length = 1.2;
  const Shape shape = CylinderShape{radius, length, 1};
  const SurfaceSampler sampler(shape);
  EXPECT_NEAR(sampler.area(), 2 * M_PI * radius * length + 2 * M_PI * radius * radius, kHand);
  int near_axis = 0;
  const auto counts = draw_groups(sampler, 3, [&](const SurfacePoint& s) -> std::string {
    if (std::abs(s.normal.y()) < 0.5) return "side";
    near_axis += std::hypot(s.point.x(), s.point.z()) < 0.5 * radius;
    return s.normal.y() > 0 ? "+cap" : "-cap";
  });
  EXPECT_TRUE(share_matches("side", counts.at("side"), 0.8));
  EXPECT_TRUE(share_matches("+cap", counts.at("+cap"), 0.1));
  EXPECT_TRUE(share_matches("-cap", counts.at("-cap"), 0.1));
  EXPECT_TRUE(share_matches("caps within r/2 (of all draws)", near_axis, 0.25 * 0.2));
  expect_draws_on_surface(shape, 2000);
}

// An L-shaped prism, 0.5 m high: the L (0,0)–(2,0)–(2,1)–(1,1)–(1,2)–(0,2)
// in x, y, 3 m² at top and bottom, with two inner walls of 0.5 m² at the
// reflex corner (1, 1). 20 triangles of four sizes; 10 m² in all.
TriangleMesh l_prism() {
  const double corners[6][2] = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  TriangleMesh m;
  for (const double z : {0.0, 0.5})
    for (const auto& c : corners) m.vertices.emplace_back(c[0], c[1], z);
  // Top and bottom as fans from the reflex corner, which sees all of the L.
  for (const auto& t : std::vector<std::array<int, 3>>{{3, 4, 5}, {3, 5, 0}, {3, 0, 1}, {3, 1, 2}}) {
    m.triangles.push_back({t[0] + 6, t[1] + 6, t[2] + 6});
    m.triangles.push_back({t[0], t[2], t[1]});
  }
  for (int i = 0; i < 6; ++i) {
    const int j = (i + 1) % 6;
    m.triangles.push_back({i, j, j + 6});
    m.triangles.push_back({i, j + 6, i + 6});
  }
  return m;
}

TEST(SurfaceSampler, NonConvexMeshIsDrawnByAreaIncludingItsInnerWalls) {
  const TriangleMesh mesh = l_prism();
  ASSERT_FALSE(closed_surface_problem(mesh));
  ASSERT_NEAR(mesh_moments(mesh).volume, 1.5, kHand);  // outward
  const Shape shape = MeshShape{"l.obj", Vec3::Ones(), mesh};
  const SurfaceSampler sampler(shape);
  EXPECT_NEAR(sampler.area(), 10.0, kHand);
  // One triangle in 20 drawn uniformly would give the top 4/20 rather than
  // 3/10 (0.1 off, 53σ) and each inner wall 1/10 rather than 1/20 (56σ).
  const auto counts = draw_groups(sampler, 4, [](const SurfacePoint& s) {
    const std::string face = face_name(s);
    if (face == "+x" && std::abs(s.point.x() - 1.0) < 1e-12) return std::string("inner +x");
    if (face == "+y" && std::abs(s.point.y() - 1.0) < 1e-12) return std::string("inner +y");
    return face;
  });
  const std::map<std::string, double> area = {{"+z", 3},   {"-z", 3}, {"+x", 0.5},       {"-x", 1},
                                              {"+y", 0.5}, {"-y", 1}, {"inner +x", 0.5}, {"inner +y", 0.5}};
  for (const auto& [group, a] : area) EXPECT_TRUE(share_matches(group, counts.at(group), a / 10.0));
  // Uniform inside each triangle: within 0.5 m of the reflex corner (1, 1)
  // lies three quarters of a disc, 0.589 m² or 0.196 of the top. The top's
  // four triangles all start at that corner; without the square root a
  // draw crowds it and the share is 0.44 (83σ of the top's draws).
  int top = 0, near_corner = 0;
  Random random({10});
  for (int i = 0; i < kDraws; ++i) {
    const SurfacePoint s = sampler.sample(random);
    if (face_name(s) != "+z") continue;
    ++top;
    near_corner += std::hypot(s.point.x() - 1.0, s.point.y() - 1.0) < 0.5;
  }
  const double corner_share = 0.75 * M_PI * 0.25 / 3.0;
  EXPECT_NEAR(static_cast<double>(near_corner) / top, corner_share,
              5.0 * std::sqrt(corner_share * (1.0 - corner_share) / top));
  expect_draws_on_surface(shape, 2000);
}

TEST(SurfaceSampler, RockTrianglesAreDrawnByArea) {
  // The rock's 1280 triangles differ up to fourfold in area: those at or
  // above the median area hold 0.574 of it. One triangle in 1280 drawn
  // uniformly would give them 0.5 (37σ). A draw's triangle is the one whose
  // normal it carries (the rock has no two faces in one plane).
  const MeshShape rock = loaded_rock();
  std::vector<Vec3> normals;
  std::vector<double> areas;
  for (const auto& t : rock.mesh.triangles) {
    const Vec3& a = rock.mesh.vertices[t[0]];
    const Vec3 n = (rock.mesh.vertices[t[1]] - a).cross(rock.mesh.vertices[t[2]] - a);
    normals.push_back(n.normalized());
    areas.push_back(0.5 * n.norm());
  }
  std::vector<double> sorted = areas;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double median = sorted[sorted.size() / 2];
  double large_area = 0.0, total_area = 0.0;
  for (const double a : areas) {
    total_area += a;
    large_area += a >= median ? a : 0.0;
  }
  const auto counts = draw_groups(SurfaceSampler(rock), 14, [&](const SurfacePoint& s) {
    std::size_t best = 0;
    for (std::size_t i = 1; i < normals.size(); ++i)
      if (normals[i].dot(s.normal) > normals[best].dot(s.normal)) best = i;
    EXPECT_GT(normals[best].dot(s.normal), 1.0 - 1e-12);
    return areas[best] >= median ? "large" : "small";
  });
  EXPECT_TRUE(share_matches("triangles of at least the median area", counts.at("large"), large_area / total_area));
}

TEST(SurfaceSampler, MeshCavityWallsAreNeverDrawn) {
  // A 2 m cube with a 1 m cubic cavity (a second piece wound inward), and a
  // 0.4 m cube floating in the cavity, which no robot reaches either.
  TriangleMesh mesh = test::box_mesh(Vec3::Constant(2.0));
  const auto add_piece = [&](TriangleMesh piece) {
    const int offset = static_cast<int>(mesh.vertices.size());
    mesh.vertices.insert(mesh.vertices.end(), piece.vertices.begin(), piece.vertices.end());
    for (auto t : piece.triangles) mesh.triangles.push_back({t[0] + offset, t[1] + offset, t[2] + offset});
  };
  TriangleMesh cavity = test::box_mesh(Vec3::Ones());
  flip_orientation(&cavity);
  add_piece(cavity);
  add_piece(test::box_mesh(Vec3::Constant(0.4)));
  ASSERT_FALSE(closed_surface_problem(mesh));
  ASSERT_FALSE(pieces_problem(mesh));
  const SurfaceSampler sampler(MeshShape{"cavity.obj", Vec3::Ones(), mesh});
  EXPECT_NEAR(sampler.area(), 24.0, kHand);
  Random random({13});
  for (int i = 0; i < 2000; ++i) ASSERT_NEAR(sampler.sample(random).point.cwiseAbs().maxCoeff(), 1.0, kHand);
}

TEST(SurfaceSampler, RockDrawsLieOnItsSurfaceWithOutwardNormals) {
  const MeshShape rock = loaded_rock();
  const SurfaceSampler sampler(rock);
  double area = 0.0;
  for (const auto& t : rock.mesh.triangles)
    area += 0.5 * (rock.mesh.vertices[t[1]] - rock.mesh.vertices[t[0]])
                      .cross(rock.mesh.vertices[t[2]] - rock.mesh.vertices[t[0]])
                      .norm();
  EXPECT_NEAR(sampler.area(), area, kHand);
  expect_draws_on_surface(rock, 300);
  // 1 µm out along the normal is outside, 1 µm in is inside: the rock has
  // no feature that thin, and its winding number is 0 or 1 to 1e-6 there.
  Random random({5});
  for (int i = 0; i < 300; ++i) {
    const SurfacePoint s = sampler.sample(random);
    ASSERT_NEAR(winding_number(rock.mesh, s.point + 1e-6 * s.normal), 0.0, 1e-3) << i;
    ASSERT_NEAR(winding_number(rock.mesh, s.point - 1e-6 * s.normal), 1.0, 1e-3) << i;
  }
}

CompoundPart part(const Shape& shape, const Vec3& position) { return {shape, position, Vec3::Zero(), std::nullopt}; }

TEST(SurfaceSampler, CompoundNeverDrawsSurfaceInsideAnotherPart) {
  // A 2 m cube and a 1 m cube at x = 1.2, sunk 0.3 m into its +x face. Seen
  // from outside: the big cube's 24 m² less the 1 m² the small one covers,
  // and the small cube's far face and 0.7 m of each side: 1 + 4·0.7 = 3.8
  // m², 26.8 m² in all. Drawing every part's whole surface would give the
  // small cube 6/30 = 0.2 rather than 3.8/26.8 = 0.142 (41σ).
  CompoundShape c;
  c.parts = {part(BoxShape{Vec3(2, 2, 2)}, Vec3::Zero()), part(BoxShape{Vec3(1, 1, 1)}, Vec3(1.2, 0, 0))};
  const SurfaceSampler sampler(c);
  EXPECT_NEAR(sampler.area(), 30.0, kHand);  // the parts' surfaces summed, covered ones included
  const auto counts = draw_groups(sampler, 6, [](const SurfacePoint& s) {
    // 1e-9 m: far above the rounding of a point on either cube's faces.
    const Vec3 small = s.point - Vec3(1.2, 0, 0);
    const bool in_big = s.point.cwiseAbs().maxCoeff() < 1.0 - 1e-9, in_small = small.cwiseAbs().maxCoeff() < 0.5 - 1e-9;
    if (in_big || in_small) return std::string("covered");
    if (s.point.x() > 1.0 + 1e-9) return std::string("small cube");
    return face_name(s) == "+x" ? std::string("big cube +x") : std::string("big cube, other faces");
  });
  EXPECT_EQ(counts.count("covered"), 0u);
  EXPECT_TRUE(share_matches("small cube", counts.at("small cube"), 3.8 / 26.8));
  EXPECT_TRUE(share_matches("big cube +x", counts.at("big cube +x"), 3.0 / 26.8));
  expect_draws_on_surface(c, 2000);
}

TEST(SurfaceSampler, CompoundFacesPressedTogetherOrSharedAreDrawnAsOnce) {
  // Two 2 × 1 × 1 boxes overlapping by half along x, their y and z faces
  // in the same planes: the union is a 3 × 1 × 1 box. Coplanar faces drawn
  // from both parts would give x in [0, 1] half the top's draws rather
  // than a third.
  CompoundShape shared;
  shared.parts = {part(BoxShape{Vec3(2, 1, 1)}, Vec3::Zero()), part(BoxShape{Vec3(2, 1, 1)}, Vec3(1, 0, 0))};
  int top = 0, top_middle = 0;
  const auto counts = draw_groups(SurfaceSampler(shared), 7, [&](const SurfacePoint& s) {
    if (face_name(s) == "+z") {
      ++top;
      top_middle += s.point.x() > 0.0 && s.point.x() < 1.0;
    }
    return face_name(s) + (std::abs(s.point.x()) < 1.0 && face_name(s)[1] == 'x' ? " inside" : "");
  });
  EXPECT_EQ(counts.count("+x inside") + counts.count("-x inside"), 0u);
  for (const char* face : {"+x", "-x"}) EXPECT_TRUE(share_matches(face, counts.at(face), 1.0 / 14.0));
  for (const char* face : {"+y", "-y", "+z", "-z"}) EXPECT_TRUE(share_matches(face, counts.at(face), 3.0 / 14.0));
  // A third of the top, within 5σ of the top's own draws.
  EXPECT_NEAR(static_cast<double>(top_middle) / top, 1.0 / 3.0, 5.0 * std::sqrt(2.0 / 9.0 / top));

  // Two unit cubes face to face at x = 0.5: the faces pressed together are
  // inside the payload and never drawn; the union is a 2 × 1 × 1 box.
  CompoundShape touching;
  touching.parts = {part(BoxShape{Vec3::Ones()}, Vec3::Zero()), part(BoxShape{Vec3::Ones()}, Vec3(1, 0, 0))};
  const auto touching_counts = draw_groups(SurfaceSampler(touching), 8, [](const SurfacePoint& s) {
    return face_name(s) + (std::abs(s.point.x() - 0.5) < 1e-9 ? " pressed" : "");
  });
  EXPECT_EQ(touching_counts.count("+x pressed") + touching_counts.count("-x pressed"), 0u);
  EXPECT_TRUE(share_matches("+x", touching_counts.at("+x"), 0.1));
  EXPECT_TRUE(share_matches("+y", touching_counts.at("+y"), 0.2));
}

TEST(SurfaceSampler, SameStreamGivesTheSamePoints) {
  CompoundShape c;
  c.parts = {part(BoxShape{Vec3(1, 2, 3)}, Vec3::Zero()), part(SphereShape{0.7}, Vec3(0.5, 0, 1.5)),
             part(CylinderShape{0.2, 2.0, 0}, Vec3(0, 1, 0)),
             part(MeshShape{"l.obj", Vec3::Ones(), l_prism()}, Vec3(0, 0, -2))};
  const SurfaceSampler a(c), b(c);
  Random ra({11, 3}), rb({11, 3}), other({11, 4});
  bool differs = false;
  for (int i = 0; i < 500; ++i) {
    const SurfacePoint pa = a.sample(ra), pb = b.sample(rb), po = a.sample(other);
    ASSERT_EQ(pa.point, pb.point);
    ASSERT_EQ(pa.normal, pb.normal);
    differs |= pa.point != po.point;
  }
  EXPECT_TRUE(differs);
  // The first two points of one stream on each part alone (box, sphere,
  // cylinder, mesh), bit for bit. Drawing uses +, −, ×, ÷ and √ only, which
  // IEEE 754 rounds exactly, so these are the values on any machine that
  // does not fuse multiply-adds (x86-64 builds do not).
  const std::vector<std::pair<Vec3, Vec3>> expected = {
      {Vec3(-0x1.b2857b46809dp-4, 0x1p+0, -0x1.a43298d1d76dcp-1), Vec3(0x0p+0, 0x1p+0, 0x0p+0)},
      {Vec3(-0x1p-1, -0x1.acc72e1de45c6p-1, -0x1.17a95b573123ap+0), Vec3(-0x1p+0, 0x0p+0, 0x0p+0)},
      {Vec3(-0x1.ec922d5629319p-3, -0x1.3d8e47433f044p-1, 0x1.be3965a601d41p-3),
       Vec3(-0x1.5fd620621d6c9p-2, -0x1.c5a6aef25a062p-1, 0x1.3ebb489b25e0ap-2)},
      {Vec3(0x1.14b887b53b2efp-2, -0x1.abeb244e4706cp-2, 0x1.f818c6aeb082ep-2),
       Vec3(0x1.8b50c1de548c4p-2, -0x1.31a7f55c7be04p-1, 0x1.6811b27cc738fp-1)},
      {Vec3(-0x1.97a6972e17df8p-3, -0x1.282ea38e23247p-4, -0x1.7de43f6bc3162p-3),
       Vec3(0x0p+0, -0x1.723a4c71abed8p-2, -0x1.dd5d4f46b3dbap-1)},
      {Vec3(0x1.ac5e89297a5d8p-3, -0x1.4c826bab4373cp-4, -0x1.765769a56c7c5p-3),
       Vec3(0x0p+0, -0x1.9fa306961450bp-2, -0x1.d3ed440ec79b6p-1)},
      {Vec3(0x1.79d158dc305e7p+0, 0x1.a00734c60272ap-1, 0x0p+0), Vec3(0x0p+0, 0x0p+0, -0x1p+0)},
      {Vec3(0x1.3526a02f5ce9p+0, 0x1.6e09cd9508b58p-1, 0x0p+0), Vec3(0x0p+0, 0x0p+0, -0x1p+0)},
  };
  std::size_t k = 0;
  for (const CompoundPart& p : c.parts) {
    const SurfaceSampler sampler(p.shape);
    Random golden({2026});
    for (int i = 0; i < 2; ++i, ++k) {
      const SurfacePoint g = sampler.sample(golden);
      EXPECT_EQ(g.point, expected[k].first) << k;
      EXPECT_EQ(g.normal, expected[k].second) << k;
    }
  }
}

TEST(PlaceRobotsOnSurface, CentresSitHalfARobotOutAlongTheNormalAndGripTheSurface) {
  const Shape shape = cube_and_sphere();
  const SurfaceSampler sampler(shape);
  Random random({12}), same({12});
  const double size = 0.32;
  const std::vector<RobotSpec> robots = place_robots_on_surface(sampler, 50, size, random);
  ASSERT_EQ(robots.size(), 50u);
  for (const RobotSpec& robot : robots) {
    const SurfacePoint s = sampler.sample(same);  // the draws place_robots_on_surface made, in order
    ASSERT_TRUE(robot.grip);
    EXPECT_TRUE(near(*robot.grip, s.point, 0.0));
    EXPECT_TRUE(near(robot.position, s.point + 0.5 * size * s.normal, kHand));
    EXPECT_FALSE(robot.orientation);
  }
  EXPECT_TRUE(place_robots_on_surface(sampler, 0, size, random).empty());
}
}  // namespace
}  // namespace cot
