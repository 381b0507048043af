#include "app/render/scene_mesh.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace cot::render {
namespace {

// Every triangle of a convex shape about the origin must wind
// counter-clockwise seen from outside, and its stored normals must agree.
void expect_outward(const Mesh& mesh, const char* shape) {
  ASSERT_EQ(mesh.positions.size() % 3, 0u);
  ASSERT_EQ(mesh.normals.size(), mesh.positions.size());
  for (std::size_t i = 0; i < mesh.positions.size(); i += 3) {
    const Eigen::Vector3f a = mesh.positions[i], b = mesh.positions[i + 1], c = mesh.positions[i + 2];
    const Eigen::Vector3f face = (b - a).cross(c - a);
    const Eigen::Vector3f centroid = (a + b + c) / 3.0f;
    ASSERT_GT(face.dot(centroid), 0.0f) << shape << " triangle " << i / 3 << " faces inwards";
    for (int k = 0; k < 3; ++k)
      ASSERT_GT(mesh.normals[i + k].dot(face), 0.0f) << shape << " triangle " << i / 3 << " normal " << k;
  }
}

TEST(SceneMesh, ConvexShapesFaceOutwards) {
  expect_outward(box_mesh(Vec3(1.2, 0.8, 0.4)), "box");
  expect_outward(sphere_mesh(0.5), "sphere");
  for (int axis = 0; axis < 3; ++axis) expect_outward(cylinder_mesh(0.3, 1.5, axis), "cylinder");
}

TEST(SceneMesh, BoxHasTheRequestedExtent) {
  const Mesh box = box_mesh(Vec3(1.2, 0.8, 0.4));
  Eigen::Vector3f high = Eigen::Vector3f::Constant(-1e9f);
  for (const auto& p : box.positions) high = high.cwiseMax(p);
  EXPECT_NEAR(high.x(), 0.6f, 1e-6f);
  EXPECT_NEAR(high.y(), 0.4f, 1e-6f);
  EXPECT_NEAR(high.z(), 0.2f, 1e-6f);
  EXPECT_EQ(box.vertex_count(), 36u);
}

TEST(SceneMesh, CylinderLiesAlongItsAxis) {
  const Mesh cylinder = cylinder_mesh(0.25, 2.0, 0);
  float longest = 0.0f, widest = 0.0f;
  for (const auto& p : cylinder.positions) {
    longest = std::max(longest, std::abs(p.x()));
    widest = std::max(widest, std::hypot(p.y(), p.z()));
  }
  EXPECT_NEAR(longest, 1.0f, 1e-6f);
  EXPECT_NEAR(widest, 0.25f, 1e-6f);
}

TEST(SceneMesh, PayloadPartsArePosedInThePayloadFrame) {
  PayloadPart sphere;
  sphere.kind = PayloadPart::Kind::kSphere;
  sphere.radius = 0.1;
  sphere.position = Vec3(2.0, 0.0, 0.0);
  const Mesh mesh = payload_mesh({sphere});
  for (const auto& p : mesh.positions) ASSERT_NEAR((p - Eigen::Vector3f(2, 0, 0)).norm(), 0.1f, 1e-6f);
}

TEST(SceneMesh, MeshTrianglesAreCheckedAgainstTheVertices) {
  EXPECT_THROW(triangle_mesh({Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}, {{0, 1, 3}}), std::invalid_argument);
  const Mesh ok = triangle_mesh({Vec3::Zero(), Vec3::UnitX(), Vec3::UnitY()}, {{0, 1, 2}});
  EXPECT_TRUE(ok.normals[0].isApprox(Eigen::Vector3f::UnitZ()));
}

}  // namespace
}  // namespace cot::render
