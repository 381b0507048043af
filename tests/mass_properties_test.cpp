// Mass properties from geometry: closed forms, and a voxel estimate for the
// shipped non-convex mesh.

#include "app/scenario/mass_properties.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "app/scenario/obj_mesh.h"
#include "box_mesh.h"
#include "test_support.h"

namespace cot {
namespace {

using test::near;

// Closed forms evaluated in double precision agree to rounding; 1e-12
// relative leaves room for the summation order.
constexpr double kExact = 1e-12;

TEST(MassProperties, BoxMatchesClosedForm) {
  const RigidMass m = primitive_mass(BoxShape{Vec3(1.2, 0.8, 0.4)}, 20.0);
  const Vec3 expected = 20.0 / 12.0 * Vec3(0.64 + 0.16, 1.44 + 0.16, 1.44 + 0.64);
  EXPECT_TRUE(near(m.inertia, Mat3(expected.asDiagonal()), kExact * 10));
  EXPECT_TRUE(near(m.com, Vec3::Zero(), 0.0));
}

TEST(MassProperties, SphereAndCylinderMatchClosedForms) {
  EXPECT_TRUE(near(primitive_mass(SphereShape{0.5}, 10.0).inertia, Mat3(Mat3::Identity() * 0.4 * 10.0 * 0.25), kExact));
  const RigidMass c = primitive_mass(CylinderShape{0.3, 1.2, 0}, 20.0);
  const double across = 20.0 * (3 * 0.09 + 1.44) / 12.0;
  EXPECT_TRUE(near(c.inertia, Mat3(Vec3(0.5 * 20.0 * 0.09, across, across).asDiagonal()), kExact * 10));
}

TEST(MassProperties, MeshOfABoxEqualsTheBox) {
  const Vec3 size(1.2, 0.8, 0.4);
  const TriangleMesh cube = test::box_mesh(size);
  ASSERT_FALSE(closed_surface_problem(cube));
  MeshShape mesh{"cube.obj", Vec3::Ones(), cube};
  EXPECT_NEAR(volume(PrimitiveShape(mesh)), size.prod(), kExact);
  const RigidMass from_mesh = primitive_mass(mesh, 20.0);
  const RigidMass from_box = primitive_mass(BoxShape{size}, 20.0);
  EXPECT_TRUE(near(from_mesh.inertia, from_box.inertia, kExact * 10));
  EXPECT_TRUE(near(from_mesh.com, Vec3::Zero(), kExact));
}

TEST(MassProperties, OffsetRotatedMeshGivesParallelAxisResult) {
  // The divergence theorem must not assume the origin is inside the solid.
  TriangleMesh cube = test::box_mesh(Vec3(1.0, 2.0, 3.0));
  const Mat3 R = rotation_from_rpy(Vec3(0.3, -0.5, 1.1));
  const Vec3 offset(4.0, -2.0, 7.0);
  for (auto& v : cube.vertices) v = R * v + offset;
  const RigidMass m = primitive_mass(MeshShape{"", Vec3::Ones(), cube}, 6.0);
  const RigidMass box = primitive_mass(BoxShape{Vec3(1.0, 2.0, 3.0)}, 6.0);
  EXPECT_TRUE(near(m.com, offset, 1e-12 * offset.norm() * 10));
  EXPECT_TRUE(near(m.inertia, R * box.inertia * R.transpose(), 1e-11));
}

TEST(MassProperties, CompoundOfTwoHalvesEqualsTheWhole) {
  CompoundShape halves;
  halves.parts.push_back({BoxShape{Vec3(0.6, 0.8, 0.4)}, Vec3(0.3, 0, 0), Vec3::Zero(), std::nullopt});
  halves.parts.push_back({BoxShape{Vec3(0.6, 0.8, 0.4)}, Vec3(-0.3, 0, 0), Vec3::Zero(), std::nullopt});
  const auto whole = compute_mass_properties(BoxShape{Vec3(1.2, 0.8, 0.4)}, 20.0, std::nullopt, 1.0, {Vec3::Zero()});
  const auto split = compute_mass_properties(halves, 20.0, std::nullopt, 1.0, {Vec3::Zero()});
  EXPECT_TRUE(near(split.payload.inertia, whole.payload.inertia, kExact * 10));
  EXPECT_TRUE(near(split.payload.com, Vec3::Zero(), kExact));
}

TEST(MassProperties, CompoundPartMassesMoveTheCentreOfMass) {
  CompoundShape dumbbell;
  dumbbell.parts.push_back({SphereShape{0.2}, Vec3(1.0, 0, 0), Vec3::Zero(), 3.0});
  dumbbell.parts.push_back({SphereShape{0.2}, Vec3(-1.0, 0, 0), Vec3::Zero(), 1.0});
  const auto m = compute_mass_properties(dumbbell, 4.0, std::nullopt, 1.0, {Vec3(0, 1, 0)});
  EXPECT_TRUE(near(m.payload.com, Vec3(0.5, 0, 0), kExact));
  // Parallel axis about O = (0.5, 0, 0): spheres at distances 0.5 and 1.5.
  const double Izz = 4.0 * 0.4 * 0.04 + 3.0 * 0.25 + 1.0 * 2.25;
  EXPECT_NEAR(m.payload.inertia(2, 2), Izz, kExact * 10);
  // The system adds the robot as a point mass (the paper's Eq. 1).
  EXPECT_NEAR(m.system.mass, 5.0, 0.0);
  EXPECT_TRUE(near(m.system.com, Vec3(0.4, 0.2, 0), kExact));
}

TEST(MassProperties, InertiaOverrideReplacesTheComputedOne) {
  const Mat3 given = Vec3(1.0, 2.0, 2.5).asDiagonal();
  const auto m = compute_mass_properties(SphereShape{0.5}, 10.0, given, 1.0, {Vec3(1, 0, 0)});
  EXPECT_TRUE(near(m.payload.inertia, given, 0.0));
}

// Volume and inertia of a closed mesh by voxel counting: rows along x, each
// classified by the parity of its crossings with the surface.
RigidMass voxel_estimate(const TriangleMesh& mesh, double mass, int resolution) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices) box.extend(v);
  const Vec3 lo = box.min(), size = box.sizes();
  const Vec3 h = size / resolution;
  double count = 0;
  Vec3 first = Vec3::Zero();
  Mat3 second = Mat3::Zero();
  std::vector<double> crossings;
  for (int j = 0; j < resolution; ++j) {
    for (int k = 0; k < resolution; ++k) {
      const double y = lo.y() + (j + 0.5) * h.y(), z = lo.z() + (k + 0.5) * h.z();
      crossings.clear();
      for (const auto& t : mesh.triangles) {
        const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
        // Barycentric coordinates of (y, z) in the triangle's yz projection.
        const double d = (b.y() - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (b.z() - a.z());
        if (d == 0) continue;
        const double u = ((y - a.y()) * (c.z() - a.z()) - (c.y() - a.y()) * (z - a.z())) / d;
        const double v = ((b.y() - a.y()) * (z - a.z()) - (y - a.y()) * (b.z() - a.z())) / d;
        if (u < 0 || v < 0 || u + v > 1) continue;
        crossings.push_back(a.x() + u * (b.x() - a.x()) + v * (c.x() - a.x()));
      }
      std::sort(crossings.begin(), crossings.end());
      for (int i = 0; i < resolution; ++i) {
        const double x = lo.x() + (i + 0.5) * h.x();
        const auto before = std::lower_bound(crossings.begin(), crossings.end(), x) - crossings.begin();
        if (before % 2 == 0) continue;
        const Vec3 p(x, y, z);
        count += 1;
        first += p;
        second += p * p.transpose();
      }
    }
  }
  const double cell = h.prod();
  RigidMass m;
  m.mass = mass;
  m.com = first / count;
  const Mat3 S = second * cell - count * cell * m.com * m.com.transpose();
  m.inertia = mass / (count * cell) * (S.trace() * Mat3::Identity() - S);
  return m;
}

TEST(MassProperties, ShippedNonConvexMeshAgreesWithVoxelEstimate) {
  TriangleMesh rock = read_obj(test::source_dir() / "assets" / "meshes" / "rock.obj");
  ASSERT_FALSE(closed_surface_problem(rock));
  const RigidMass exact = primitive_mass(MeshShape{"rock.obj", Vec3::Ones(), rock}, 30.0);
  const RigidMass voxels = voxel_estimate(rock, 30.0, 120);
  // A 120³ grid over a ~1.8 m body has 15 mm cells; boundary cells bias the
  // estimate by about (surface · h/2) / volume ≈ 1 %, so allow 2 % of the
  // largest moment and 2 mm of centre of mass.
  const double scale = exact.inertia.diagonal().maxCoeff();
  EXPECT_TRUE(near(voxels.inertia, exact.inertia, 0.02 * scale));
  EXPECT_TRUE(near(voxels.com, exact.com, 2e-3));
  // The rock is not a symmetric body: its centre of mass is off the origin.
  EXPECT_GT(exact.com.norm(), 0.01);
}

// Mass properties are checked to be physical before the integrator sees them.
TEST(MassProperties, InertiaProblemNamesWhatIsUnphysical) {
  EXPECT_FALSE(inertia_problem(Vec3(1.0, 2.0, 2.5).asDiagonal()));
  EXPECT_FALSE(inertia_problem(primitive_mass(BoxShape{Vec3(1.0, 2.0, 3.0)}, 5.0).inertia));
  const auto problem = [](const Mat3& I) { return inertia_problem(I).value_or("none"); };
  EXPECT_NE(problem(Vec3(1.0, -1.0, 1.0).asDiagonal()).find("not positive definite"), std::string::npos);
  EXPECT_NE(problem(Vec3(1.0, 1.0, 3.0).asDiagonal()).find("I1 + I2 >= I3"), std::string::npos);
  EXPECT_NE(problem(Vec3(1e-13, 1.0, 1.0).asDiagonal()).find("too far apart"), std::string::npos);
  Mat3 skewed = Mat3::Identity();
  skewed(0, 1) = 0.5;
  EXPECT_NE(problem(skewed).find("not symmetric"), std::string::npos);
  EXPECT_NE(problem(Vec3(1.0, std::nan(""), 1.0).asDiagonal()).find("not finite"), std::string::npos);
}

}  // namespace
}  // namespace cot
