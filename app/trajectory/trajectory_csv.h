#pragma once
// A trajectory's frames as CSV (docs/csv-export.md): one row per frame, one
// column per number, named with its quantity, axis and unit
// (`payload_position_x_m`, `robot0_thrust_x_N`), for MATLAB, Python or a
// spreadsheet. Numbers are the trajectory's own, in shortest round-trip form,
// so a number read back from a file's export equals the one in the file as
// the trajectory reader read it.

#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "app/trajectory/trajectory.h"

namespace cot {

// The names of the columns `trajectory` exports, in order: the columns of
// quantities it holds (robot effects and loads only where recorded).
std::vector<std::string> trajectory_csv_header(const Trajectory& trajectory);

// Writes the header and one row per frame to `out`.
void write_trajectory_csv(std::ostream& out, const Trajectory& trajectory);

// Writes the same to `target` atomically (atomic_file.h).
// @throws std::runtime_error naming the file and the system's reason.
void write_trajectory_csv_file(const std::filesystem::path& target, const Trajectory& trajectory);

}  // namespace cot
