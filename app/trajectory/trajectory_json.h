#pragma once
// The trajectory file, cotransport.trajectory/1 (docs/trajectory-format.md).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "app/scenario/mass_properties.h"
#include "app/scenario/scenario.h"
#include "app/trajectory/trajectory.h"

namespace cot {

inline constexpr const char* kTrajectoryFormat = "cotransport.trajectory/1";

// The whole file as text: byte-identical for identical inputs.
std::string trajectory_file_text(const Trajectory& trajectory, const Scenario& scenario, const MassProperties& mass);

// Writes `<out_dir>/<name>.trajectory.json` atomically and returns its path.
std::filesystem::path write_trajectory_file(const std::filesystem::path& out_dir, const Trajectory& trajectory,
                                            const Scenario& scenario, const MassProperties& mass);

// Reads what the renderer and the checks need back from a trajectory file
// (name, title, target, geometry, frames, summary).
// @throws InputError naming the file and the field for anything malformed.
Trajectory read_trajectory_file(const std::filesystem::path& file);

}  // namespace cot
