#include "app/common/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>
#include <system_error>

namespace cot {

std::filesystem::path temporary_path_for(const std::filesystem::path& target) {
  const std::string stem = "." + target.stem().string() + ".partial-" + std::to_string(::getpid());
  return target.parent_path() / (stem + target.extension().string());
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
