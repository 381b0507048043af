#pragma once
// Outputs appear whole or not at all: write beside the target under a
// temporary name, then rename over it (atomic within one file system).

#include <filesystem>
#include <functional>
#include <string_view>

namespace cot {

// Calls `write(temporary_path)`, then renames the temporary file to `target`.
// If `write` throws, the temporary file is removed and the exception passes on.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

// Writes `content` to `target` atomically.
// @throws std::runtime_error naming the file when it cannot be written.
void write_text_atomically(const std::filesystem::path& target, std::string_view content);

// The temporary name used for `target`: same folder, hidden, same extension
// (so that writers that pick a format by extension, like OpenCV, still work).
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

// Removes temporaries in `folder` left by a process that no longer runs (one
// killed mid-write cannot clean up after itself); returns how many.
// Temporaries of live processes, and every other file, are left alone.
int remove_stale_temporaries(const std::filesystem::path& folder);

}  // namespace cot
