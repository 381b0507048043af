#include "app/common/atomic_file.h"

#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace cot {

namespace {

constexpr const char* kPartialMarker = ".partial-";

// The process id in a temporary name made by temporary_path_for, or 0.
long writer_pid(const std::string& file_name) {
  if (file_name.empty() || file_name[0] != '.') return 0;
  const auto marker = file_name.rfind(kPartialMarker);
  if (marker == std::string::npos) return 0;
  const std::size_t digits = marker + std::string_view(kPartialMarker).size();
  std::size_t end = digits;
  while (end < file_name.size() && std::isdigit(static_cast<unsigned char>(file_name[end]))) ++end;
  if (end == digits || (end < file_name.size() && file_name[end] != '.')) return 0;
  return std::stol(file_name.substr(digits, end - digits));
}

}  // namespace

std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  const std::string stem = "." + target.stem().string() + kPartialMarker + std::to_string(::getpid());
  return target.parent_path() / (stem + target.extension().string());
}

int remove_stale_temporaries(const std::filesystem::path& folder) {
  int removed = 0;
  std::error_code error;
  for (const auto& entry : std::filesystem::directory_iterator(folder, error)) {
    const long pid = writer_pid(entry.path().filename().string());
    // kill(pid, 0) probes without signalling; ESRCH means no such process.
    if (pid <= 0 || !entry.is_regular_file() || ::kill(static_cast<pid_t>(pid), 0) == 0 || errno != ESRCH) continue;
    if (std::filesystem::remove(entry.path(), error)) ++removed;
  }
  return removed;
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  const auto temporary = temporary_path_for(target);
  try {
    write(temporary);
    std::error_code error;
    std::filesystem::rename(temporary, target, error);
    if (error) throw std::runtime_error(target.string() + ": cannot move finished file into place: " + error.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void write_text_atomically(const std::filesystem::path& target, std::string_view content) {
  write_atomically(target, [&](const std::filesystem::path& temporary) {
    std::ofstream out(temporary, std::ios::binary);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
    out.close();
    if (!out) throw std::runtime_error(target.string() + ": cannot write file");
  });
}

}  // namespace cot
