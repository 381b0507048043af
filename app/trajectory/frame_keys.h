#pragma once
// The keys of a trajectory file's `frames`, in the order a file holds them,
// as the writer (trajectory_json.cpp) and the reader (trajectory_reader.cpp)
// each list them; a test holds both to docs/trajectory-format.md's table.

#include <string>
#include <vector>

namespace cot {

std::vector<std::string> written_frame_keys();
std::vector<std::string> read_frame_keys();

}  // namespace cot
