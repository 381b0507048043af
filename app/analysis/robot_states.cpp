#include "app/analysis/robot_states.h"

namespace cot {

bool active_at(const Trajectory& tr, std::size_t k, std::size_t i) {
  return tr.robot_states.empty() || tr.robot_states[k][i] == static_cast<std::uint8_t>(RobotState::kActive);
}

std::optional<Vec3> active_centroid(const Trajectory& tr, std::size_t k) {
  Vec3 sum = Vec3::Zero();
  std::size_t count = 0;
  for (std::size_t i = 0; i < tr.robot_count(); ++i) {
    if (!active_at(tr, k, i)) continue;
    sum += tr.robot_positions[k][i];
    ++count;
  }
  if (count == 0) return std::nullopt;
  return sum / static_cast<double>(count);
}

FinalStates final_states(const Trajectory& tr) {
  FinalStates states;
  const std::size_t last = tr.frame_count() - 1;
  for (std::size_t i = 0; i < tr.robot_count(); ++i) {
    if (active_at(tr, last, i))
      states.active.push_back(i);
    else if (tr.robot_states[last][i] == static_cast<std::uint8_t>(RobotState::kStuck))
      states.stuck.push_back(i);
  }
  return states;
}

std::string robot_list(const std::vector<std::size_t>& robots) {
  std::string text;
  for (const auto i : robots) text += (text.empty() ? "" : ", ") + std::to_string(i);
  return text;
}

}  // namespace cot
