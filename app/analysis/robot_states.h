#pragma once
// Which robots push, from the frames' robot states: what both the
// measurements and a law's theory count over.

#include <optional>
#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

// Whether robot i still pushes at frame k (every robot, in a run without effects).
bool active_at(const Trajectory& trajectory, std::size_t frame, std::size_t robot);

// The centroid of the robots active at frame k; empty when none is.
std::optional<Vec3> active_centroid(const Trajectory& trajectory, std::size_t frame);

// The robots at the last frame: those pushing, and those `stuck`.
struct FinalStates {
  std::vector<std::size_t> active;
  std::vector<std::size_t> stuck;
};
FinalStates final_states(const Trajectory& trajectory);

// Robot indices as text, "0, 2, 3", for messages.
std::string robot_list(const std::vector<std::size_t>& robots);

}  // namespace cot
