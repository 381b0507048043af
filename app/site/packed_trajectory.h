#pragma once
// The packed trajectory, cotransport.packed-trajectory/2 (docs/web-viewer.md):
// what the web viewer draws of a run, quick to fetch and to read. Two parts:
// - a small JSON header: the trajectory's facts without its frames, the
//   frame count and the layout of the frames;
// - the frames as binary little-endian floats, in blocks of
//   kPackedBlockFrames frames, each block holding its frames' columns, so
//   that the viewer draws the first frame as soon as the first block has
//   arrived, however long the run.
// The site serves them as <name>.packed.json and <name>.packed.bin; a
// standalone page inlines the header and the frames as base64.
//
// Reading and checking the trajectory file's frames is kept apart from
// laying out their bytes (pack_frames, from ViewerFrames).

#include <cstddef>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/trajectory/trajectory_reader.h"

namespace cot {

inline constexpr const char* kPackedTrajectoryFormat = "cotransport.packed-trajectory/2";
// Frames per block: 1024 frames of a 10-robot run are 160 kB, a fraction of
// a second of any run at 30 Hz. A multiple of 4, so that every block starts
// on an 8-byte boundary (also after a run's one-byte robot state and clipped
// columns) and its float64 times can be read in place.
inline constexpr std::size_t kPackedBlockFrames = 1024;
static_assert(kPackedBlockFrames % 4 == 0, "blocks of uint8 columns must end on 8-byte boundaries");

// What the site's run list shows of one run (from the trajectory's summary).
struct RunListing {
  std::string name;
  std::string title;
  int robot_count = 0;
  double final_time = 0.0;
  // The measures the list shows (kInListing, app/trajectory/measures.h), by
  // name in the registry's order; null where a run has none.
  nlohmann::ordered_json measures = nlohmann::ordered_json::object();
};

// The columns the viewer draws, frame after frame.
struct ViewerFrames {
  std::size_t count = 0;
  std::size_t robot_count = 0;
  std::vector<double> t;                   // count, increasing
  std::vector<float> payload_position;     // count × 3
  std::vector<float> payload_orientation;  // count × 4 (x, y, z, w)
  std::vector<float> robot_positions;      // count × robot_count × 3
  // With gripper loads only (empty in runs written before them, and then not
  // packed, so that such a run keeps its bytes): each robot's grip force F_i
  // (world, N) and the internal force ‖F_int‖ (N).
  std::vector<float> grip_forces;     // count × robot_count × 3
  std::vector<float> internal_force;  // count
  // With robot effects only (empty otherwise, and then not packed, so that a
  // run without effects keeps its bytes): the applied forces (world, N), each
  // robot's RobotState and whether its thrust was clipped.
  std::vector<float> robot_forces;          // count × robot_count × 3
  std::vector<std::uint8_t> robot_states;   // count × robot_count
  std::vector<std::uint8_t> robot_clipped;  // count × robot_count, 0 or 1
  // With a moving target only: r(t) (world, m); with obstacles only: the
  // clearance (m). Empty otherwise, and then not packed.
  std::vector<float> reference_position;  // count × 3
  std::vector<float> clearance;           // count
  bool has_robot_effects() const { return !robot_states.empty(); }
  bool has_loads() const { return !internal_force.empty(); }
};

struct PackedTrajectory {
  nlohmann::json header;  // cotransport.packed-trajectory/2 without frames.file, which the writer sets
  std::string frames;     // the frame blocks (pack_frames)
  RunListing listing;
};

// Packs a trajectory as read (trajectory_reader.h), or as a run wrote it.
PackedTrajectory pack_trajectory(const TrajectoryDocument& trajectory);

// The frame blocks: for each block of up to kPackedBlockFrames frames, its
// times (float64), payload positions, payload orientations and robot
// positions (float32), with loads the grip forces and internal forces
// (float32), with a moving target r(t) (float32), with obstacles the
// clearance (float32), and with robot effects the robot forces (float32),
// states and clipped flags (uint8), each column whole before the next.
std::string pack_frames(const ViewerFrames& frames);

// The packed run as a standalone page inlines it: the header in
// <script type="application/json" id="cotransport-run"> and the frames as
// base64 in <script type="application/octet-stream" id="cotransport-frames">.
std::string packed_script_elements(const PackedTrajectory& packed);

// `document` as JSON text that can sit inside <script type="application/json">:
// every '<' is written as \u003c (it only occurs inside strings), so no text
// in it can close the element or open a comment.
std::string json_for_script_element(const nlohmann::json& document);
// The same for JSON text already written.
std::string script_safe_json(const std::string& json_text);

// Standard base64 (RFC 4648, with padding).
std::string base64_encode(const unsigned char* bytes, std::size_t size);

}  // namespace cot
