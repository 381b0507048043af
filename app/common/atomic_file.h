#pragma once
// Outputs appear whole or not at all: write beside the target under a
// temporary name, then rename over it (atomic within one file system).
// Temporaries are created exclusively (O_CREAT | O_EXCL | O_NOFOLLOW, under a
// name no other process can guess in advance), so a file or link planted
// under that name is never written through.

#include <filesystem>
#include <functional>
#include <string_view>
#include <vector>

namespace cot {

// Calls `write(temporary_path)` with a new empty file of its own beside
// `target`, then renames it to `target`. If `write` throws, the temporary
// file is removed and the exception passes on.
// @throws std::runtime_error naming the file and the system's reason when
// the temporary cannot be created or moved into place.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path& temporary)>& write);

// Writes `content` to `target` atomically.
// @throws std::runtime_error naming the file and the system's reason (a full
// disk, a folder that cannot be written) when it cannot be written.
void write_text_atomically(const std::filesystem::path& target, std::string_view content);

// The same for text that `produce` hands to the sink piece by piece: for
// outputs of megabytes, which then never sit whole in memory. If `produce`
// throws, the temporary is removed and the exception passes on.
using TextSink = std::function<void(std::string_view)>;
void write_text_atomically(const std::filesystem::path& target, const std::function<void(const TextSink&)>& produce);

// Writes `content` to `target` atomically unless `target` exists already:
// of processes racing to create one file, exactly one does, whole, and the
// others write nothing. Returns false where `target` was there.
// @throws std::runtime_error as write_text_atomically.
bool write_text_exclusively(const std::filesystem::path& target, std::string_view content);

// Creates a new empty temporary file for `target` and returns its path: same
// folder, hidden, same extension (so that writers that pick a format by
// extension, like OpenCV, still work), marked with this process's id.
// @throws std::runtime_error naming the folder and the system's reason.
std::filesystem::path create_temporary_for(const std::filesystem::path& target);

// Removes temporaries in `folder` left by a process that no longer runs (one
// killed mid-write cannot clean up after itself); returns how many.
// Temporaries of live processes, and every other file, are left alone.
int remove_stale_temporaries(const std::filesystem::path& folder);

// Creates `folder` and its parents when missing.
// @throws std::runtime_error naming the folder and the system's reason.
void create_output_folder(const std::filesystem::path& folder);

// A command's output folder, created (as create_output_folder does) for the
// time the command runs: a command that fails before writing anything into
// it leaves no empty folder behind. When it goes, each folder it created
// that is still empty is removed, deepest first; others stay as they are.
class CreatedFolder {
 public:
  explicit CreatedFolder(const std::filesystem::path& folder);
  ~CreatedFolder();
  CreatedFolder(const CreatedFolder&) = delete;
  CreatedFolder& operator=(const CreatedFolder&) = delete;

 private:
  std::vector<std::filesystem::path> created_;  // deepest first
};

}  // namespace cot
