#pragma once
// The one reader of trajectory files (cotransport.trajectory/1,
// docs/trajectory-format.md): the renderer, the site, and every command that
// takes a trajectory read it here, so all of them accept and refuse the same
// files with the same message (file, key path, bad value). The format's
// columns and summary keys are each one line in trajectory_reader.cpp.

#include <filesystem>
#include <nlohmann/json.hpp>

#include "app/trajectory/trajectory.h"

namespace cot {

// A trajectory file as read and checked.
struct TrajectoryDocument {
  Trajectory trajectory;
  // Every key of the file but "frames", as written: what the site passes on
  // to the viewer.
  nlohmann::json header;
};

// Reads and checks `file`: the format string; a name that is a valid run
// name (run_name.h), as file names are made from it; the geometry (unit
// quaternions, mesh indices into its vertices); frames.count, a whole number,
// and every column with that many entries, of finite numbers (V may be
// null), one entry per robot where per robot, with t increasing; the summary,
// with robot_count equal to the robots in the geometry.
// @throws InputError naming the file and the key path of the first problem.
TrajectoryDocument read_trajectory_document(const std::filesystem::path& file);

// The trajectory alone, as read_trajectory_document checks it.
Trajectory read_trajectory_file(const std::filesystem::path& file);

}  // namespace cot
