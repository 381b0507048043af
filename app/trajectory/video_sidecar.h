#pragma once
// The sidecar of a rendered video, `<name>.video.json` (cotransport.video/1,
// docs/rendering.md): the frame schedule the video was made with, so that a
// viewer can show the video frame of any simulated time. The renderer writes
// it once the video is in place; the site reads it. It needs nothing of the
// renderer (no EGL, no OpenCV), so it belongs to the trajectory layer, which
// both may use.

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace cot {

inline constexpr const char* kVideoSidecarFormat = "cotransport.video/1";

struct VideoSchedule {
  std::string file;   // the video's file name, in the sidecar's folder ("<name>.mp4")
  std::string codec;  // as ffprobe names it: "h264" or "vp9"
  int width = 0;
  int height = 0;
  int fps = 0;
  // Frame j shows first_time + j·(last_time − first_time)/(frames − 1).
  long long frames = 0;
  double first_time = 0.0;
  double last_time = 0.0;
};

// `<folder>/<run_name>.video.json`.
std::filesystem::path video_sidecar_path(const std::filesystem::path& folder, const std::string& run_name);

// Every field of `schedule` in the documented order, without "format": what
// the site passes on to the viewer.
nlohmann::ordered_json video_schedule_json(const VideoSchedule& schedule);

// Writes the sidecar atomically; the same schedule gives the same bytes.
void write_video_sidecar(const std::filesystem::path& sidecar_file, const VideoSchedule& schedule);

// Reads and checks a sidecar.
// @throws InputError naming the file and the field when it is not a valid cotransport.video/1.
VideoSchedule read_video_sidecar(const std::filesystem::path& sidecar_file);

}  // namespace cot
