#pragma once
// Writing the trajectory file, cotransport.trajectory/1
// (docs/trajectory-format.md); trajectory_reader.h reads it.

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

// Every key of the file but "frames", as trajectory_file_text writes them.
nlohmann::ordered_json trajectory_header_json(const Trajectory& trajectory, const Scenario& scenario,
                                              const MassProperties& mass);

// A time as the file's `t` column holds it (9 decimals): the step loop
// records frame times so, and every time taken from a frame (settling,
// peaks) is then one, 56.3 and not 56.300000000000004.
double time_as_written(double seconds);

// `trajectory` as a reader of its file gets it back (trajectory_reader.h):
// the frames rounded to the file's decimals, so that what is made from a run
// in memory (the site's packed run) is what would be made from its file.
// A new frame column is rounded here as it is written. Taken by value: a
// caller done with its run moves it in and saves copying megabytes.
Trajectory trajectory_as_written(Trajectory trajectory);

}  // namespace cot
