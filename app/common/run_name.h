#pragma once
// A run's name becomes file names (<name>.trajectory.json, <name>.mp4, ...)
// in the output folder, so every command that takes one from a file's
// contents, or from a file's name, holds it to one rule: 1 to 100 letters,
// digits, '-', '_' or '.', not starting with '.' (no hidden files, no "." or
// ".."), so that no name can reach outside the folder or hide in it.

#include <cstddef>
#include <string>

namespace cot {

// The rule, for error messages.
inline constexpr const char* kRunNameRule = "must be 1 to 100 letters, digits, '-', '_' or '.', not starting with '.'";

bool is_valid_run_name(const std::string& name);

// A run's title is free text for people, shown whole in the viewer and on
// one line of the video, fitted to its width: at most this many bytes, so
// that fitting it stays cheap and a page shows it whole.
inline constexpr std::size_t kMaxTitleBytes = 256;
inline constexpr const char* kTitleRule = "must be at most 256 bytes";

}  // namespace cot
