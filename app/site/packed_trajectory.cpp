#include "app/site/packed_trajectory.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <vector>

#include "app/common/json_node.h"

namespace cot {

using nlohmann::json;

namespace {

constexpr const char* kTrajectoryFormat = "cotransport.trajectory/1";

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

  std::string take() { return std::move(bytes_); }

 private:
  std::string bytes_;
};

// Reads one column of `frames` with `count` rows. The hot loops check the
// values directly; only a failure builds a key path for the message.
class ColumnReader {
 public:
  ColumnReader(const JsonNode& frames, const char* key, std::size_t count) : node_(frames.at(key)), count_(count) {
    if (node_.array_size() != count) {
      node_.fail("must have frames.count = " + std::to_string(count) + " entries (has " +
                 std::to_string(node_.value().size()) + ")");
    }
  }

  // Rows of `width` numbers, as float32.
  std::vector<float> rows(std::size_t width) const {
    std::vector<float> out;
    out.reserve(count_ * width);
    for (std::size_t k = 0; k < count_; ++k) put_row(node_.value()[k], k, nullptr, width, out);
    return out;
  }

  // Rows of `outer` rows of `width` numbers (robots × xyz), as float32.
  std::vector<float> nested_rows(std::size_t outer, std::size_t width) const {
    std::vector<float> out;
    out.reserve(count_ * outer * width);
    for (std::size_t k = 0; k < count_; ++k) {
      const json& row = node_.value()[k];
      if (!row.is_array() || row.size() != outer) {
        node_.element(k).fail("must be an array of " + std::to_string(outer) + " entries, one per robot");
      }
      for (std::size_t i = 0; i < outer; ++i) put_row(row[i], k, &i, width, out);
    }
    return out;
  }

  // Single numbers per frame.
  std::vector<double> numbers() const {
    std::vector<double> out(count_);
    for (std::size_t k = 0; k < count_; ++k) out[k] = checked(node_.value()[k], k, nullptr, nullptr);
    return out;
  }

 private:
  void put_row(const json& row, std::size_t k, const std::size_t* i, std::size_t width, std::vector<float>& out) const {
    if (!row.is_array() || row.size() != width) {
      element(k, i).fail("must be an array of " + std::to_string(width) + " numbers");
    }
    for (std::size_t j = 0; j < width; ++j) out.push_back(static_cast<float>(checked(row[j], k, i, &j)));
  }

  double checked(const json& value, std::size_t k, const std::size_t* i, const std::size_t* j) const {
    if (value.is_number()) {
      const double x = value.get<double>();
      if (std::isfinite(x)) return x;
    }
    const JsonNode node = element(k, i);
    (j ? node.element(*j) : node).fail("must be a finite number");
  }

  JsonNode element(std::size_t k, const std::size_t* i) const {
    JsonNode node = node_.element(k);
    return i ? node.element(*i) : node;
  }

  JsonNode node_;
  std::size_t count_;
};

// The frames' columns, checked: counts, finite numbers, increasing times.
ViewerFrames read_viewer_frames(const JsonNode& root, std::size_t robot_count) {
  const JsonNode frames = root.at("frames");
  const double count_value = frames.at("count").number();
  if (count_value < 1 || count_value != std::floor(count_value)) frames.at("count").fail("must be a whole number >= 1");
  ViewerFrames out;
  out.count = static_cast<std::size_t>(count_value);
  out.robot_count = robot_count;
  out.t = ColumnReader(frames, "t", out.count).numbers();
  for (std::size_t k = 1; k < out.count; ++k) {
    if (!(out.t[k] > out.t[k - 1])) frames.at("t").element(k).fail("must be later than the frame before");
  }
  out.payload_position = ColumnReader(frames, "payload_position", out.count).rows(3);
  out.payload_orientation = ColumnReader(frames, "payload_orientation", out.count).rows(4);
  out.robot_positions = ColumnReader(frames, "robot_positions", out.count).nested_rows(robot_count, 3);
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

RunListing read_listing(const JsonNode& root, std::size_t robot_count) {
  const JsonNode summary = root.at("summary");
  RunListing listing;
  listing.name = root.at("name").string();
  listing.title = root.at("title").string();
  const double n = summary.at("robot_count").number();
  if (n != static_cast<double>(robot_count)) {
    summary.at("robot_count")
        .fail("must equal the number of robots in geometry.robots (" + std::to_string(robot_count) + ")");
  }
  listing.robot_count = static_cast<int>(robot_count);
  listing.final_time = summary.at("final_time").number();
  listing.final_error_norm = summary.at("final_error_norm").non_negative();
  listing.predicted_error_norm = summary.at("predicted_error_norm").non_negative();
  listing.settled = summary.at("settled").boolean();
  const JsonNode settling_time = summary.at("settling_time");
  if (!settling_time.value().is_null()) listing.settling_time = settling_time.number();
  return listing;
}

}  // namespace

PackedTrajectory pack_trajectory_file(const std::filesystem::path& trajectory_file) {
  const std::string file = trajectory_file.string();
  const json doc = read_json_file(file);
  const JsonNode root(doc, "", file);
  if (!doc.is_object()) root.fail("must be a JSON object (a cotransport trajectory)");
  const JsonNode format = root.at("format");
  if (!format.value().is_string() || format.value().get<std::string>() != kTrajectoryFormat) {
    format.fail(std::string("must be \"") + kTrajectoryFormat + "\" (not a trajectory of this version)");
  }

  const std::size_t robot_count = root.at("geometry").at("robots").array_size();
  PackedTrajectory packed;
  packed.listing = read_listing(root, robot_count);
  const ViewerFrames frames = read_viewer_frames(root, robot_count);
  packed.frames = pack_frames(frames);

  json trajectory = json::object();
  for (const auto& item : doc.items()) {
    if (item.key() != "frames") trajectory[item.key()] = item.value();
  }
  packed.header = {
      {"format", kPackedTrajectoryFormat},
      {"trajectory", std::move(trajectory)},
      {"frames",
       {
           {"count", frames.count},
           {"block_frames", kPackedBlockFrames},
           {"bytes", packed.frames.size()},
           {"payload_position_range", position_range(frames)},
       }},
  };
  return packed;
}

std::string pack_frames(const ViewerFrames& frames) {
  const std::size_t robot_values = frames.robot_count * 3;
  ByteWriter out(frames.count * (8 + 4 * (3 + 4 + robot_values)));
  for (std::size_t begin = 0; begin < frames.count; begin += kPackedBlockFrames) {
    const std::size_t end = std::min(begin + kPackedBlockFrames, frames.count);
    for (std::size_t k = begin; k < end; ++k) out.put_float64(frames.t[k]);
    out.put_float32s(frames.payload_position, begin * 3, end * 3);
    out.put_float32s(frames.payload_orientation, begin * 4, end * 4);
    out.put_float32s(frames.robot_positions, begin * robot_values, end * robot_values);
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
