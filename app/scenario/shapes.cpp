#include "app/scenario/shapes.h"

#include <cmath>
#include <optional>

#include "app/scenario/mass_properties.h"

namespace cot {

double volume(const PrimitiveShape& shape) {
  struct Visitor {
    double operator()(const BoxShape& b) const { return b.size.prod(); }
    double operator()(const SphereShape& s) const { return 4.0 / 3.0 * M_PI * std::pow(s.radius, 3); }
    double operator()(const CylinderShape& c) const { return M_PI * c.radius * c.radius * c.length; }
    double operator()(const MeshShape& m) const { return mesh_moments(m.mesh).volume; }
  };
  return std::visit(Visitor{}, shape);
}

namespace {

// The leaf alternatives of Shape, as a PrimitiveShape; nullopt for a compound.
std::optional<PrimitiveShape> as_primitive(const Shape& shape) {
  return std::visit(
      [](const auto& s) -> std::optional<PrimitiveShape> {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, CompoundShape>)
          return std::nullopt;
        else
          return PrimitiveShape(s);
      },
      shape);
}

}  // namespace

double volume(const Shape& shape) {
  if (auto primitive = as_primitive(shape)) return volume(*primitive);
  double sum = 0.0;
  for (const auto& part : std::get<CompoundShape>(shape).parts) sum += volume(part.shape);
  return sum;
}

namespace {

void flatten_into(const Shape& shape, const Eigen::Isometry3d& X_PS, double mass, std::vector<Primitive>* out) {
  if (auto primitive = as_primitive(shape)) {
    out->push_back({std::move(*primitive), X_PS, mass});
    return;
  }
  const auto& parts = std::get<CompoundShape>(shape).parts;
  const double total_volume = volume(shape);
  for (const auto& part : parts) {
    const double part_mass = part.mass ? *part.mass : mass * volume(part.shape) / total_volume;
    flatten_into(part.shape, X_PS * part_pose(part), part_mass, out);
  }
}

}  // namespace

Eigen::Isometry3d part_pose(const CompoundPart& part) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation_from_rpy(part.orientation);
  X.translation() = part.position;
  return X;
}

std::vector<Primitive> flatten(const Shape& shape, double mass) {
  std::vector<Primitive> out;
  flatten_into(shape, Eigen::Isometry3d::Identity(), mass, &out);
  return out;
}

}  // namespace cot
