#include "app/site/site.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "app/common/atomic_file.h"
#include "app/common/json_node.h"
#include "app/common/run_name.h"
#include "app/site/embedded_viewer.h"
#include "app/site/packed_trajectory.h"
#include "app/trajectory/trajectory_json.h"
#include "app/trajectory/video_sidecar.h"

namespace cot {

namespace fs = std::filesystem;
using nlohmann::json;
// The run list keeps its keys in the order written, for people reading runs.json.
using nlohmann::ordered_json;

namespace {

constexpr std::string_view kTrajectorySuffix = ".trajectory.json";
constexpr const char* kManifestFormat = "cotransport.site-manifest/1";
// The comments in the pages where their data goes; each occurs once (web/build.mjs checks the templates).
constexpr std::string_view kManifestMarker = "<!--cotransport:manifest-->";
constexpr std::string_view kRunMarker = "<!--cotransport:run-->";
constexpr const char* kVideoExtensions[] = {".mp4", ".webm"};
// The viewer files every site holds, as built from web/.
constexpr const char* kViewerFiles[] = {"viewer.html", "viewer.js", "style.css"};
// Runs whose standalone page `<name>.html` would overwrite a page of the site.
constexpr const char* kReservedRunNames[] = {"index", "viewer"};

// `page` with `marker` replaced by `content`.
std::string insert_at_marker(std::string_view page, std::string_view marker, std::string_view content) {
  const auto at = page.find(marker);
  if (at == std::string_view::npos) throw std::logic_error("viewer page template lacks " + std::string(marker));
  std::string out;
  out.reserve(page.size() + content.size());
  out.append(page.substr(0, at)).append(content).append(page.substr(at + marker.size()));
  return out;
}

// "box-4" for ".../box-4.trajectory.json".
std::string run_stem(const fs::path& trajectory_file) {
  const std::string name = trajectory_file.filename().string();
  return name.substr(0, name.size() - kTrajectorySuffix.size());
}

// A trajectory file's name, and not hidden: a temporary file of an atomic write in progress.
bool is_trajectory_name(const std::string& name) {
  return name.size() > kTrajectorySuffix.size() &&
         name.compare(name.size() - kTrajectorySuffix.size(), kTrajectorySuffix.size(), kTrajectorySuffix) == 0 &&
         name[0] != '.';
}

std::vector<fs::path> trajectory_files(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw InputError(folder.string() + ": not a folder");
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (entry.is_regular_file() && is_trajectory_name(entry.path().filename().string())) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::string standalone_page(const PackedTrajectory& packed) {
  return insert_at_marker(embedded_viewer_file("standalone.html"), kRunMarker, packed_script_elements(packed));
}

bool is_reserved(const std::string& stem) {
  return std::any_of(std::begin(kReservedRunNames), std::end(kReservedRunNames),
                     [&](const char* name) { return stem == name; });
}

// The file name of `path` when it exists, else null.
json existing_file_name(const fs::path& path) {
  std::error_code error;
  return fs::is_regular_file(path, error) ? json(path.filename().string()) : json(nullptr);
}

// True when both files exist and `file` was last written before `reference`.
bool older_than(const fs::path& file, const fs::path& reference) {
  std::error_code error;
  const auto file_time = fs::last_write_time(file, error);
  if (error) return false;
  const auto reference_time = fs::last_write_time(reference, error);
  return !error && file_time < reference_time;
}

// An existing standalone page older than its run or its video's sidecar shows
// stale data: a run simulated again, or a video rendered again with another schedule.
bool standalone_out_of_date(const fs::path& trajectory_file) {
  const fs::path page = standalone_path_for(trajectory_file);
  const fs::path sidecar = video_sidecar_path(trajectory_file.parent_path(), run_stem(trajectory_file));
  return older_than(page, trajectory_file) || older_than(page, sidecar);
}

struct RunVideo {
  json file = nullptr;              // its file name, or null when the run has none
  ordered_json schedule = nullptr;  // video_schedule_json of its sidecar, or null
};

// The run's video: the one its sidecar names, with the schedule the viewer
// follows, when that file is there; else <stem>.mp4 or <stem>.webm with no
// schedule (rendered before sidecars, put there by hand, or the sidecar's
// video since deleted), which plays on its own.
RunVideo find_run_video(const fs::path& trajectory_file) {
  const fs::path folder = trajectory_file.parent_path();
  const std::string stem = run_stem(trajectory_file);
  RunVideo video;
  std::error_code error;
  const fs::path sidecar = video_sidecar_path(folder, stem);
  if (fs::is_regular_file(sidecar, error)) {
    const VideoSchedule schedule = read_video_sidecar(sidecar);
    // The index links to it: a plain file name of the folder, like the run's own.
    if (is_valid_run_name(schedule.file) && fs::is_regular_file(folder / schedule.file, error)) {
      video.file = schedule.file;
      video.schedule = video_schedule_json(schedule);
      return video;
    }
  }
  for (const char* extension : kVideoExtensions) {
    video.file = existing_file_name(folder / (stem + extension));
    if (!video.file.is_null()) break;
  }
  return video;
}

// The packed run with its video's schedule (null when it has none), which
// the viewer needs to follow the video, its video file (null when there is
// none, so that the viewer asks for no video that is not there), and the
// name of its frames file.
PackedTrajectory pack_run(const TrajectoryDocument& run, const std::string& frames_file, const RunVideo& video) {
  PackedTrajectory packed = pack_trajectory(run);
  packed.header["video_schedule"] = video.schedule;
  packed.header["video"] = video.file;
  packed.header["frames"]["file"] = frames_file;
  return packed;
}

ordered_json manifest_entry(const RunListing& listing, const fs::path& trajectory_file, const RunVideo& video) {
  const std::string stem = run_stem(trajectory_file);
  ordered_json entry = {
      {"name", listing.name},
      {"title", listing.title},
      {"robot_count", listing.robot_count},
      {"final_time", listing.final_time},
  };
  for (const auto& [name, value] : listing.measures.items()) entry[name] = value;
  entry.update(ordered_json{
      {"trajectory", trajectory_file.filename().string()},
      {"packed", stem + ".packed.json"},
      {"video", video.file},
      {"video_schedule", video.schedule},
      {"standalone", is_reserved(stem) ? json(nullptr) : existing_file_name(standalone_path_for(trajectory_file))},
  });
  return entry;
}

// Writes the run's packed data (and its standalone page, when asked for or
// out of date) and returns its entry in the run list.
// @throws InputError when its file name is not a run name, or its video sidecar is not valid.
ordered_json write_run_files(const fs::path& folder, const TrajectoryDocument& run, const fs::path& trajectory_file,
                             const SiteOptions& options) {
  const std::string stem = run_stem(trajectory_file);
  // The stem names the run's files and the index links to them.
  if (!is_valid_run_name(stem)) throw InputError(trajectory_file.string() + ": file name: " + kRunNameRule);
  const RunVideo video = find_run_video(trajectory_file);
  const std::string frames_file = stem + ".packed.bin";
  const PackedTrajectory packed = pack_run(run, frames_file, video);
  // The frames first: a header never names frames that are not there yet.
  write_text_atomically(folder / frames_file, packed.frames);
  write_text_atomically(folder / (stem + ".packed.json"), json_for_script_element(packed.header));
  if (options.standalone || (!is_reserved(stem) && standalone_out_of_date(trajectory_file)))
    write_text_atomically(standalone_path_for(trajectory_file), standalone_page(packed));
  return manifest_entry(packed.listing, trajectory_file, video);
}

// The viewer, then the run list: written last, so the list never names a run
// whose files are not there yet.
void write_run_list(const fs::path& folder, const ordered_json& runs) {
  for (const char* name : kViewerFiles) write_text_atomically(folder / name, embedded_viewer_file(name));
  const ordered_json manifest = {{"format", kManifestFormat}, {"runs", runs}};
  const std::string manifest_text = manifest.dump(2, ' ', false, json::error_handler_t::replace);
  write_text_atomically(folder / "runs.json", manifest_text + "\n");
  const std::string inlined =
      "<script type=\"application/json\" id=\"cotransport-manifest\">" + script_safe_json(manifest_text) + "</script>";
  write_text_atomically(folder / "index.html",
                        insert_at_marker(embedded_viewer_file("index.html"), kManifestMarker, inlined));
}

// An exclusive lock on a folder for as long as it lives (flock on the folder
// itself, so nothing is left behind): one process at a time changes its run list.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& folder) : fd_(::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC)) {
    if (fd_ < 0) throw std::runtime_error(folder.string() + ": cannot open folder: " + std::strerror(errno));
    while (::flock(fd_, LOCK_EX) != 0) {
      if (errno == EINTR) continue;
      const int error = errno;
      ::close(fd_);
      throw std::runtime_error(folder.string() + ": cannot lock folder: " + std::strerror(error));
    }
  }
  ~FolderLock() { ::close(fd_); }  // closing releases the lock
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  int fd_;
};

// The entries of the folder's runs.json, or nothing when it is missing or
// not a run list this build writes (then the site is rebuilt whole).
std::optional<ordered_json> read_run_list(const fs::path& folder) {
  std::error_code error;
  if (!fs::is_regular_file(folder / "runs.json", error)) return std::nullopt;
  try {
    std::ifstream in(folder / "runs.json", std::ios::binary);
    const ordered_json manifest = ordered_json::parse(in);
    if (!manifest.is_object() || manifest.value("format", "") != kManifestFormat) return std::nullopt;
    const ordered_json& runs = manifest.at("runs");
    if (!runs.is_array()) return std::nullopt;
    for (const auto& entry : runs)
      if (!entry.is_object() || !entry.contains("trajectory") || !entry["trajectory"].is_string()) return std::nullopt;
    return runs;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// The run a command has just written and packed: its trajectory file and
// its entry in the run list.
struct WrittenRun {
  fs::path trajectory_file;
  ordered_json entry;
};

// `written`, when given, is listed with its entry as it is: reading its
// file back and packing it again would only cost (a third of a whole
// `run` of a long scenario into a new folder).
SiteResult rebuild_site(const fs::path& folder, const SiteOptions& options, const WrittenRun* written = nullptr) {
  SiteResult result;
  ordered_json runs = ordered_json::array();
  for (const auto& file : trajectory_files(folder)) {
    try {
      if (written && file.filename() == written->trajectory_file.filename())
        runs.push_back(written->entry);
      else
        runs.push_back(write_run_files(folder, read_trajectory_document(file), file, options));
    } catch (const InputError& e) {
      result.skipped.push_back(e.what());
    }
  }
  write_run_list(folder, runs);
  result.listed = runs.size();
  return result;
}

}  // namespace

std::string_view embedded_viewer_file(std::string_view name) {
  for (const auto& file : embedded_viewer_files()) {
    if (file.name == name) return file.content;
  }
  // Only a build that left a file out of web/build.mjs gets here.
  throw std::logic_error("the viewer built into this binary has no " + std::string(name));
}

fs::path standalone_path_for(const fs::path& trajectory_file) {
  const std::string stem = run_stem(trajectory_file);
  if (is_reserved(stem)) {
    throw InputError(trajectory_file.string() + ": a run named \"" + stem + "\" can have no standalone page: " + stem +
                     ".html is the site's own page (rename the scenario)");
  }
  return trajectory_file.parent_path() / (stem + ".html");
}

SiteResult write_site(const fs::path& folder, const SiteOptions& options) {
  std::error_code error;
  if (!fs::is_directory(folder, error)) throw InputError(folder.string() + ": not a folder");
  const FolderLock lock(folder);
  return rebuild_site(folder, options);
}

SiteResult update_site(const fs::path& folder, const TrajectoryDocument& run, const fs::path& trajectory_file,
                       const SiteOptions& options) {
  // Packed outside the lock: it is the slow part, and only this run's files.
  const ordered_json entry = write_run_files(folder, run, trajectory_file, options);
  const FolderLock lock(folder);
  std::optional<ordered_json> listed = read_run_list(folder);
  if (!listed) {
    const WrittenRun written{trajectory_file, entry};
    return rebuild_site(folder, options, &written);
  }
  const std::string name = trajectory_file.filename().string();
  ordered_json runs = ordered_json::array();
  for (auto& other : *listed) {
    const std::string other_name = other["trajectory"].get<std::string>();
    std::error_code error;
    // Another run's entry stays while its trajectory is there, as rebuilding would find it.
    if (other_name != name && is_trajectory_name(other_name) && is_valid_run_name(run_stem(other_name)) &&
        fs::is_regular_file(folder / other_name, error))
      runs.push_back(std::move(other));
  }
  runs.push_back(entry);
  // In file-name order, as write_site lists them.
  std::sort(runs.begin(), runs.end(), [](const ordered_json& a, const ordered_json& b) {
    return a["trajectory"].get<std::string>() < b["trajectory"].get<std::string>();
  });
  write_run_list(folder, runs);
  return SiteResult{runs.size(), {}};
}

SiteResult update_site(const fs::path& folder, Trajectory trajectory, const Scenario& scenario,
                       const MassProperties& mass, const fs::path& trajectory_file, const SiteOptions& options) {
  // The header first, then the frames are rounded in place.
  json header = trajectory_header_json(trajectory, scenario, mass);
  const TrajectoryDocument written{trajectory_as_written(std::move(trajectory)), std::move(header)};
  return update_site(folder, written, trajectory_file, options);
}

}  // namespace cot
