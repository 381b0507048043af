#include "app/scenario/scenario.h"

namespace cot {

std::vector<Vec3> Scenario::robot_positions() const {
  std::vector<Vec3> out;
  for (const auto& r : robots) out.push_back(r.position);
  return out;
}

MassProperties compute_mass_properties(const Scenario& s) {
  return compute_mass_properties(s.payload.shape, s.payload.mass, s.payload.inertia, s.robot_mass, s.robot_positions());
}

}  // namespace cot
