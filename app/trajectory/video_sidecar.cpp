#include "app/trajectory/video_sidecar.h"

#include <cmath>
#include <limits>

#include "app/common/atomic_file.h"
#include "app/common/json_node.h"

namespace cot {

namespace {

// Whole numbers up to `largest` (frame sizes and rates must fit an int).
long long whole_number_at_least_one(const JsonNode& node, double largest) {
  const double x = node.number();
  if (x < 1.0 || x != std::floor(x) || x > largest) node.fail("must be a whole number >= 1");
  return static_cast<long long>(x);
}

int int_at_least_one(const JsonNode& node) {
  return static_cast<int>(whole_number_at_least_one(node, std::numeric_limits<int>::max()));
}

// A name in the sidecar's own folder: the site links to it, so no path may lead elsewhere.
std::string file_name_in_folder(const JsonNode& node) {
  const std::string name = node.string();
  if (name.empty() || name == "." || name == ".." || name.find('/') != std::string::npos ||
      name.find('\\') != std::string::npos)
    node.fail("must be the name of a file in the sidecar's folder");
  return name;
}

}  // namespace

std::filesystem::path video_sidecar_path(const std::filesystem::path& folder, const std::string& run_name) {
  return folder / (run_name + ".video.json");
}

nlohmann::ordered_json video_schedule_json(const VideoSchedule& schedule) {
  return {
      {"file", schedule.file},
      {"codec", schedule.codec},
      {"width", schedule.width},
      {"height", schedule.height},
      {"fps", schedule.fps},
      {"frames", schedule.frames},
      {"first_time", schedule.first_time},
      {"last_time", schedule.last_time},
  };
}

void write_video_sidecar(const std::filesystem::path& sidecar_file, const VideoSchedule& schedule) {
  nlohmann::ordered_json document = {{"format", kVideoSidecarFormat}};
  document.update(video_schedule_json(schedule));
  write_text_atomically(sidecar_file, document.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

VideoSchedule read_video_sidecar(const std::filesystem::path& sidecar_file) {
  const std::string file = sidecar_file.string();
  const nlohmann::json document = read_json_file(file);
  const JsonNode root(document, "", file);
  if (!document.is_object()) root.fail("must be a JSON object (a cotransport video sidecar)");
  const JsonNode format = root.at("format");
  if (!format.value().is_string() || format.value().get<std::string>() != kVideoSidecarFormat)
    format.fail(std::string("must be \"") + kVideoSidecarFormat + "\"");

  VideoSchedule schedule;
  schedule.file = file_name_in_folder(root.at("file"));
  schedule.codec = root.at("codec").string();
  schedule.width = int_at_least_one(root.at("width"));
  schedule.height = int_at_least_one(root.at("height"));
  schedule.fps = int_at_least_one(root.at("fps"));
  // Beyond 2^53 frames a double no longer holds every whole number.
  schedule.frames = whole_number_at_least_one(root.at("frames"), 9007199254740992.0);
  schedule.first_time = root.at("first_time").number();
  schedule.last_time = root.at("last_time").number();
  if (schedule.last_time < schedule.first_time) root.at("last_time").fail("must be >= first_time");
  // Frames between equal times would all show one moment: no clock could follow them.
  if (schedule.frames > 1 && schedule.last_time == schedule.first_time)
    root.at("last_time").fail("must be > first_time when there is more than one frame");
  return schedule;
}

}  // namespace cot
