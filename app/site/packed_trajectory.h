#pragma once
// The packed trajectory, cotransport.packed-trajectory/1 (docs/web-viewer.md):
// a trajectory file's facts with only the columns the web viewer draws, as
// base64 little-endian floats. It is what the site serves for each run and
// what a standalone page inlines: several times smaller than the nested
// arrays of the trajectory file, and read by the browser without a parse of
// every number.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/trajectory/trajectory_reader.h"

namespace cot {

inline constexpr const char* kPackedTrajectoryFormat = "cotransport.packed-trajectory/1";

// What the site's run list shows of one run (from the trajectory's summary).
struct RunListing {
  std::string name;
  std::string title;
  int robot_count = 0;
  double final_time = 0.0;
  double final_error_norm = 0.0;
  double predicted_error_norm = 0.0;
  bool settled = false;
  std::optional<double> settling_time;
};

struct PackedTrajectory {
  nlohmann::json document;  // cotransport.packed-trajectory/1
  RunListing listing;
};

// Packs a trajectory as read (trajectory_reader.h), or as a run wrote it.
PackedTrajectory pack_trajectory(const TrajectoryDocument& trajectory);

// `document` as JSON text that can sit inside <script type="application/json">:
// every '<' is written as \u003c (it only occurs inside strings), so no text
// in it can close the element or open a comment.
std::string json_for_script_element(const nlohmann::json& document);
// The same for JSON text already written.
std::string script_safe_json(const std::string& json_text);

// Standard base64 (RFC 4648, with padding).
std::string base64_encode(const unsigned char* bytes, std::size_t size);

}  // namespace cot
