#pragma once
// Input files are opened only when they are regular files of bounded size,
// so a path like /dev/zero or a FIFO is refused instead of read for ever.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <system_error>

namespace cot {

// Why `file` cannot be read as an input of at most `max_bytes`; nullopt when it can.
inline std::optional<std::string> input_file_problem(const std::filesystem::path& file, std::uintmax_t max_bytes) {
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (error) return "cannot open file: " + error.message();
  if (!std::filesystem::is_regular_file(status)) return "cannot open file: not a regular file";
  const std::uintmax_t bytes = std::filesystem::file_size(file, error);
  if (error) return "cannot open file: " + error.message();
  if (bytes > max_bytes)
    return "file is " + std::to_string(bytes) + " bytes, more than the limit of " + std::to_string(max_bytes);
  return std::nullopt;
}

}  // namespace cot
