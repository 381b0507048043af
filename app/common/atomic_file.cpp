#include "app/common/atomic_file.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <system_error>

namespace cot {

namespace {

constexpr const char* kPartialMarker = ".partial-";

// The process id in a temporary name made by create_temporary_for, or 0.
long writer_pid(const std::string& file_name) {
  if (file_name.empty() || file_name[0] != '.') return 0;
  const auto marker = file_name.rfind(kPartialMarker);
  if (marker == std::string::npos) return 0;
  const std::size_t digits = marker + std::string_view(kPartialMarker).size();
  std::size_t end = digits;
  while (end < file_name.size() && std::isdigit(static_cast<unsigned char>(file_name[end]))) ++end;
  if (end == digits || (end < file_name.size() && file_name[end] != '.' && file_name[end] != '-')) return 0;
  return std::stol(file_name.substr(digits, end - digits));
}

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what, int error) {
  throw std::runtime_error(file.string() + ": " + what + ": " + std::strerror(error));
}

// Removes `path` if it is there; for clean-up after a failure, which must not throw.
void remove_quietly(const std::filesystem::path& path) {
  std::error_code ignored;
  std::filesystem::remove(path, ignored);
}

// Opens a new temporary for `target`, created by this call alone; returns
// its descriptor and sets `path`.
int open_temporary(const std::filesystem::path& target, std::filesystem::path& path) {
  static std::mt19937_64 random{std::random_device{}()};
  static constexpr char kLetters[] = "abcdefghijklmnopqrstuvwxyz0123456789";
  int error = EEXIST;
  for (int attempt = 0; attempt < 100 && error == EEXIST; ++attempt) {
    std::string tag(8, 'x');
    for (char& c : tag) c = kLetters[random() % (sizeof kLetters - 1)];
    path = target.parent_path() / ("." + target.stem().string() + kPartialMarker + std::to_string(::getpid()) + "-" +
                                   tag + target.extension().string());
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd >= 0) return fd;
    error = errno;
  }
  fail(target, "cannot create a temporary file beside it", error);
}

}  // namespace

std::filesystem::path create_temporary_for(const std::filesystem::path& target) {
  std::filesystem::path path;
  ::close(open_temporary(target, path));
  return path;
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

void create_output_folder(const std::filesystem::path& folder) {
  std::error_code error;
  std::filesystem::create_directories(folder, error);
  if (error) throw std::runtime_error(folder.string() + ": cannot create folder: " + error.message());
  if (!std::filesystem::is_directory(folder, error)) throw std::runtime_error(folder.string() + ": not a folder");
}

CreatedFolder::CreatedFolder(const std::filesystem::path& folder) {
  std::error_code error;
  for (auto missing = folder; !missing.empty() && !std::filesystem::exists(missing, error);
       missing = missing.parent_path()) {
    created_.push_back(missing);
    if (missing == missing.parent_path()) break;
  }
  create_output_folder(folder);
}

CreatedFolder::~CreatedFolder() {
  std::error_code error;  // a folder with files in it is not removed: that is the point
  for (const auto& folder : created_) std::filesystem::remove(folder, error);
}

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  const auto temporary = create_temporary_for(target);
  try {
    write(temporary);
    std::error_code error;
    std::filesystem::rename(temporary, target, error);
    if (error) throw std::runtime_error(target.string() + ": cannot move finished file into place: " + error.message());
  } catch (...) {
    remove_quietly(temporary);
    throw;
  }
}

namespace {

// Writes what `produce` gives into a new temporary for `target`, then
// `publish(temporary)` returns 0 or an errno; the temporary is removed
// unless publishing moved it. Returns the errno of the publication where
// it is `tolerated`, 0 on success; @throws on any other failure.
int write_and_publish(const std::filesystem::path& target, const std::function<void(const TextSink&)>& produce,
                      const std::function<int(const std::filesystem::path&)>& publish, int tolerated) {
  std::filesystem::path temporary;
  const int fd = open_temporary(target, temporary);
  int error = 0;
  const TextSink sink = [&](std::string_view piece) {
    for (std::size_t done = 0; done < piece.size() && error == 0;) {
      const ssize_t n = ::write(fd, piece.data() + done, piece.size() - done);
      if (n > 0)
        done += static_cast<std::size_t>(n);
      else if (errno != EINTR)
        error = errno;
    }
  };
  try {
    produce(sink);
  } catch (...) {
    ::close(fd);
    remove_quietly(temporary);
    throw;
  }
  if (::close(fd) != 0 && error == 0) error = errno;  // a full disk may only show here (NFS, quotas)
  if (error != 0) {
    remove_quietly(temporary);
    fail(target, "cannot write file", error);
  }
  error = publish(temporary);
  remove_quietly(temporary);  // after a link, or a failed rename
  if (error != 0 && error != tolerated) fail(target, "cannot write file", error);
  return error;
}

}  // namespace

void write_text_atomically(const std::filesystem::path& target, const std::function<void(const TextSink&)>& produce) {
  write_and_publish(
      target, produce,
      [&](const std::filesystem::path& temporary) {
        return ::rename(temporary.c_str(), target.c_str()) == 0 ? 0 : errno;
      },
      0);
}

bool write_text_exclusively(const std::filesystem::path& target, std::string_view content) {
  // link(2), unlike rename(2), fails where the name is taken: of two
  // processes, one creates the file, whole, and the other learns it lost.
  const int error = write_and_publish(
      target, [&](const TextSink& sink) { sink(content); },
      [&](const std::filesystem::path& temporary) {
        return ::link(temporary.c_str(), target.c_str()) == 0 ? 0 : errno;
      },
      EEXIST);
  return error == 0;
}

void write_text_atomically(const std::filesystem::path& target, std::string_view content) {
  write_text_atomically(target, [&](const TextSink& sink) { sink(content); });
}

}  // namespace cot
