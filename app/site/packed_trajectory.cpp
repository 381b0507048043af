#include "app/site/packed_trajectory.h"

#include <cstdint>
#include <cstring>
#include <vector>

namespace cot {

using nlohmann::json;

namespace {

// Little-endian bytes of the values, whatever the machine's byte order.
class ByteWriter {
 public:
  explicit ByteWriter(std::size_t reserve) { bytes_.reserve(reserve); }

  void put_float32(double value) {
    const float f = static_cast<float>(value);
    std::uint32_t bits;
    std::memcpy(&bits, &f, sizeof bits);
    for (int i = 0; i < 4; ++i) bytes_.push_back(static_cast<unsigned char>(bits >> (8 * i)));
  }

  void put_float64(double value) {
    std::uint64_t bits;
    std::memcpy(&bits, &value, sizeof bits);
    for (int i = 0; i < 8; ++i) bytes_.push_back(static_cast<unsigned char>(bits >> (8 * i)));
  }

  std::string base64() const { return base64_encode(bytes_.data(), bytes_.size()); }

 private:
  std::vector<unsigned char> bytes_;
};

// Base64 of `count` rows of `width` numbers each, as little-endian float32;
// `row(k, out)` puts row k.
template <class PutRow>
std::string pack_rows(std::size_t count, std::size_t width, PutRow&& row) {
  ByteWriter out(count * width * 4);
  for (std::size_t k = 0; k < count; ++k) row(k, out);
  return out.base64();
}

void put_vec3(const Vec3& v, ByteWriter& out) {
  for (int c = 0; c < 3; ++c) out.put_float32(v[c]);
}

// Base64 of the values as little-endian float64.
std::string pack_float64(const std::vector<double>& values) {
  ByteWriter out(values.size() * 8);
  for (const double value : values) out.put_float64(value);
  return out.base64();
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
  listing.final_error_norm = tr.summary.final_error_norm;
  listing.predicted_error_norm = tr.summary.predicted_error_norm;
  listing.settled = tr.summary.settled;
  listing.settling_time = tr.summary.settling_time;
  return listing;
}

}  // namespace

PackedTrajectory pack_trajectory(const TrajectoryDocument& doc) {
  const Trajectory& tr = doc.trajectory;
  const std::size_t count = tr.frame_count();
  const std::size_t robots = tr.robot_count();
  PackedTrajectory packed;
  packed.listing = read_listing(doc);
  packed.document = {
      {"format", kPackedTrajectoryFormat},
      {"trajectory", doc.header},
      {"frames",
       {
           {"count", count},
           {"t", pack_float64(tr.t)},
           {"payload_position",
            pack_rows(count, 3, [&](std::size_t k, ByteWriter& out) { put_vec3(tr.payload_position[k], out); })},
           {"payload_orientation", pack_rows(count, 4,
                                             [&](std::size_t k, ByteWriter& out) {
                                               const auto& q = tr.payload_orientation[k];  // [x, y, z, w]
                                               for (int c = 0; c < 4; ++c) out.put_float32(q.coeffs()[c]);
                                             })},
           {"robot_positions", pack_rows(count, robots * 3,
                                         [&](std::size_t k, ByteWriter& out) {
                                           for (const Vec3& p : tr.robot_positions[k]) put_vec3(p, out);
                                         })},
       }},
  };
  return packed;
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
