#include "app/site/packed_trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "app/trajectory/measures.h"

namespace cot {

using nlohmann::json;

namespace {

// Little-endian bytes of the values, whatever the machine's byte order.
class ByteWriter {
 public:
  explicit ByteWriter(std::size_t size) { bytes_.reserve(size); }

  void put_float32(float value) {
    std::uint32_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<char>(bits >> (8 * i)));
  }

  void put_float64(double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<char>(bits >> (8 * i)));
  }

  void put_float32s(const std::vector<float>& values, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) put_float32(values[i]);
  }

  void put_bytes(const std::vector<std::uint8_t>& values, std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) bytes_.push_back(static_cast<char>(values[i]));
  }

  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// The columns the viewer draws, from a trajectory as read or as a run wrote it.
ViewerFrames viewer_frames(const Trajectory& tr) {
  ViewerFrames out;
  out.count = tr.frame_count();
  out.robot_count = tr.robot_count();
  out.t = tr.t;
  out.payload_position.reserve(out.count * 3);
  out.payload_orientation.reserve(out.count * 4);
  out.robot_positions.reserve(out.count * out.robot_count * 3);
  const auto put = [](const auto& values, int size, std::vector<float>& column) {
    for (int c = 0; c < size; ++c) column.push_back(static_cast<float>(values[c]));
  };
  for (std::size_t k = 0; k < out.count; ++k) {
    put(tr.payload_position[k], 3, out.payload_position);
    put(tr.payload_orientation[k].coeffs(), 4, out.payload_orientation);  // [x, y, z, w]
    for (const Vec3& p : tr.robot_positions[k]) put(p, 3, out.robot_positions);
  }
  if (!tr.internal_force.empty()) {
    out.grip_forces.reserve(out.count * out.robot_count * 3);
    for (std::size_t k = 0; k < out.count; ++k)
      for (const Vec3& f : tr.grip_forces[k]) put(f, 3, out.grip_forces);
    for (const double f : tr.internal_force) out.internal_force.push_back(static_cast<float>(f));
  }
  for (const Vec3& r : tr.reference_position) put(r, 3, out.reference_position);
  for (const double c : tr.clearance) out.clearance.push_back(static_cast<float>(c));
  if (tr.robot_states.empty()) return out;
  out.robot_forces.reserve(out.count * out.robot_count * 3);
  out.robot_states.reserve(out.count * out.robot_count);
  out.robot_clipped.reserve(out.count * out.robot_count);
  for (std::size_t k = 0; k < out.count; ++k) {
    for (const Vec3& f : tr.robot_forces[k]) put(f, 3, out.robot_forces);
    out.robot_states.insert(out.robot_states.end(), tr.robot_states[k].begin(), tr.robot_states[k].end());
    out.robot_clipped.insert(out.robot_clipped.end(), tr.robot_clipped[k].begin(), tr.robot_clipped[k].end());
  }
  return out;
}

// The box around the payload's positions, {"min": [x, y, z], "max": [x, y, z]}:
// the viewer frames its camera with it before all frames have arrived.
json position_range(const ViewerFrames& frames) {
  std::array<float, 3> low, high;
  low.fill(std::numeric_limits<float>::infinity());
  high.fill(-std::numeric_limits<float>::infinity());
  for (std::size_t k = 0; k < frames.count; ++k) {
    for (std::size_t j = 0; j < 3; ++j) {
      low[j] = std::min(low[j], frames.payload_position[k * 3 + j]);
      high[j] = std::max(high[j], frames.payload_position[k * 3 + j]);
    }
  }
  return {{"min", low}, {"max", high}};
}

// The run list shows the final time as the summary has it (full precision),
// not as the last frame's rounded t.
RunListing read_listing(const TrajectoryDocument& doc) {
  const Trajectory& tr = doc.trajectory;
  RunListing listing;
  listing.name = tr.name;
  listing.title = tr.title;
  listing.robot_count = static_cast<int>(tr.robot_count());
  listing.final_time = doc.header.at("summary").at("final_time").get<double>();
  for (const Measure* m : measures_shown(kInListing)) listing.measures[m->name] = measure_json(m->value(tr));
  return listing;
}

}  // namespace

PackedTrajectory pack_trajectory(const TrajectoryDocument& doc) {
  PackedTrajectory packed;
  packed.listing = read_listing(doc);
  const ViewerFrames frames = viewer_frames(doc.trajectory);
  packed.frames = pack_frames(frames);
  packed.header = {
      {"format", kPackedTrajectoryFormat},
      {"trajectory", doc.header},
      {"frames",
       {
           {"count", frames.count},
           {"block_frames", kPackedBlockFrames},
           {"bytes", packed.frames.size()},
           {"payload_position_range", position_range(frames)},
       }},
  };
  // Only with effects (loads), so that a run without them keeps its header's bytes.
  if (frames.has_robot_effects()) packed.header["frames"]["robot_effects"] = true;
  if (frames.has_loads()) packed.header["frames"]["loads"] = true;
  if (!frames.reference_position.empty()) packed.header["frames"]["reference"] = true;
  // The contacts are few and of any number per frame: in the header, where
  // they are, with what the viewer draws of them.
  if (doc.trajectory.summary.obstacles) {
    const auto listed = [](const std::vector<std::vector<ContactRecord>>& frames) {
      json contacts = json::array();
      for (std::size_t k = 0; k < frames.size(); ++k)
        for (const ContactRecord& c : frames[k])
          contacts.push_back(
              {{"frame", k},
               {"obstacle", c.obstacle},
               {"part", c.part == kPayloadPart ? json("payload") : json(c.part)},
               {"point",
                {static_cast<float>(c.point.x()), static_cast<float>(c.point.y()), static_cast<float>(c.point.z())}}});
      return contacts;
    };
    packed.header["frames"]["contacts"] = listed(doc.trajectory.contacts);
    packed.header["frames"]["contacts_between"] = listed(doc.trajectory.contacts_between);
  }
  return packed;
}

std::string pack_frames(const ViewerFrames& frames) {
  const std::size_t robots = frames.robot_count;
  const std::size_t robot_values = robots * 3;
  const bool effects = frames.has_robot_effects();
  const bool loads = frames.has_loads();
  const bool reference = !frames.reference_position.empty();
  const bool clearance = !frames.clearance.empty();
  const std::size_t frame_bytes = 8 + 4 * (3 + 4 + robot_values) + (loads ? 4 * (robot_values + 1) : 0) +
                                  (reference ? 12 : 0) + (clearance ? 4 : 0) +
                                  (effects ? 4 * robot_values + 2 * robots : 0);
  ByteWriter out(frames.count * frame_bytes);
  for (std::size_t begin = 0; begin < frames.count; begin += kPackedBlockFrames) {
    const std::size_t end = std::min(begin + kPackedBlockFrames, frames.count);
    for (std::size_t k = begin; k < end; ++k) out.put_float64(frames.t[k]);
    out.put_float32s(frames.payload_position, begin * 3, end * 3);
    out.put_float32s(frames.payload_orientation, begin * 4, end * 4);
    out.put_float32s(frames.robot_positions, begin * robot_values, end * robot_values);
    // Before the one-byte columns, so that every float32 column of the last,
    // shorter block still starts on a 4-byte boundary.
    if (loads) {
      out.put_float32s(frames.grip_forces, begin * robot_values, end * robot_values);
      out.put_float32s(frames.internal_force, begin, end);
    }
    if (reference) out.put_float32s(frames.reference_position, begin * 3, end * 3);
    if (clearance) out.put_float32s(frames.clearance, begin, end);
    if (!effects) continue;
    out.put_float32s(frames.robot_forces, begin * robot_values, end * robot_values);
    out.put_bytes(frames.robot_states, begin * robots, end * robots);
    out.put_bytes(frames.robot_clipped, begin * robots, end * robots);
  }
  return out.take();
}

std::string packed_script_elements(const PackedTrajectory& packed) {
  const auto* bytes = reinterpret_cast<const unsigned char*>(packed.frames.data());
  return "<script type=\"application/json\" id=\"cotransport-run\">" + json_for_script_element(packed.header) +
         "</script>\n<script type=\"application/octet-stream\" id=\"cotransport-frames\">" +
         base64_encode(bytes, packed.frames.size()) + "</script>";
}

std::string json_for_script_element(const json& document) {
  return script_safe_json(document.dump(-1, ' ', false, json::error_handler_t::replace));
}

std::string script_safe_json(const std::string& text) {
  std::string out;
  out.reserve(text.size() + text.size() / 64);
  for (const char c : text) {
    if (c == '<')
      out += "\\u003c";
    else
      out += c;
  }
  return out;
}

std::string base64_encode(const unsigned char* bytes, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 3 <= size; i += 3) {
    const std::uint32_t v = (std::uint32_t{bytes[i]} << 16) | (std::uint32_t{bytes[i + 1]} << 8) | bytes[i + 2];
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += kAlphabet[(v >> 6) & 63];
    out += kAlphabet[v & 63];
  }
  if (const std::size_t rest = size - i; rest > 0) {
    std::uint32_t v = std::uint32_t{bytes[i]} << 16;
    if (rest == 2) v |= std::uint32_t{bytes[i + 1]} << 8;
    out += kAlphabet[(v >> 18) & 63];
    out += kAlphabet[(v >> 12) & 63];
    out += rest == 2 ? kAlphabet[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

}  // namespace cot
