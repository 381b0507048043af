#pragma once
// Payload geometry as the scenario format describes it, in the payload frame P.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "app/common/rotation.h"

namespace cot {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

struct BoxShape {
  Vec3 size = Vec3::Ones();  // full edge lengths
};
struct SphereShape {
  double radius = 1.0;
};
struct CylinderShape {
  double radius = 1.0;
  double length = 1.0;
  int axis = 2;  // 0 = x, 1 = y, 2 = z
};
struct MeshShape {
  std::string file;  // as written in the scenario
  Vec3 scale = Vec3::Ones();
  TriangleMesh mesh;  // loaded, scaled, outward-oriented, closed
};

struct CompoundPart;
struct CompoundShape {
  std::vector<CompoundPart> parts;
};

using Shape = std::variant<BoxShape, SphereShape, CylinderShape, MeshShape, CompoundShape>;
using PrimitiveShape = std::variant<BoxShape, SphereShape, CylinderShape, MeshShape>;

struct CompoundPart {
  Shape shape;
  Vec3 position = Vec3::Zero();
  Vec3 orientation = Vec3::Zero();  // roll, pitch, yaw
  std::optional<double> mass;
};

// Pose of a compound part in its compound's frame.
Eigen::Isometry3d part_pose(const CompoundPart& part);

// A compound flattened to its leaves, each with its pose in P and its mass.
struct Primitive {
  PrimitiveShape shape;
  Eigen::Isometry3d X_PS = Eigen::Isometry3d::Identity();
  double mass = 0.0;
};

// Volume of a primitive (exact; a mesh by the divergence theorem).
double volume(const PrimitiveShape& shape);
double volume(const Shape& shape);

// Flattens `shape` carrying `mass`: compound part masses are used where given
// and the mass is split by volume where not. The scenario loader has checked
// that a compound's part masses are all given or all absent, and add up.
std::vector<Primitive> flatten(const Shape& shape, double mass);

}  // namespace cot
