#include "app/trajectory/trajectory_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>

#include "app/common/atomic_file.h"
#include "app/scenario/scenario_file.h"
#include "app/trajectory/frame_keys.h"

namespace cot {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// Frames carry what a viewer or a plot needs, in decimal places; the
// summary keeps full precision.
constexpr int kPositionDigits = 6;  // m, m/s, rad/s, N
constexpr int kQuaternionDigits = 9;
constexpr int kTimeDigits = 9;    // s
constexpr int kEnergyDigits = 9;  // J

ordered_json vec(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }
ordered_json mat(const Eigen::Matrix3d& m) {
  return ordered_json::array({vec(m.row(0)), vec(m.row(1)), vec(m.row(2))});
}
ordered_json quat(const Eigen::Quaterniond& q) { return ordered_json::array({q.x(), q.y(), q.z(), q.w()}); }

ordered_json effects_json(const EffectsSummary& e) {
  ordered_json faults = ordered_json::array();
  for (const auto& f : e.faults)
    faults.push_back({{"robot", f.robot},
                      {"mode", f.mode},
                      {"time", f.time},
                      {"acted_at", f.acted_at ? ordered_json(*f.acted_at) : ordered_json(nullptr)}});
  ordered_json robots = ordered_json::array();
  for (const auto& r : e.robots)
    robots.push_back({{"peak_force", vec(r.peak_force)}, {"clipped_share", r.clipped_share}, {"impulse", r.impulse}});
  ordered_json out = {{"in_force", e.in_force}, {"prediction", e.prediction}, {"faults", faults}, {"robots", robots}};
  if (e.axis_clipped_share) {
    out["clipped_share_x"] = e.axis_clipped_share->x();
    out["clipped_share_y"] = e.axis_clipped_share->y();
    out["clipped_share_z"] = e.axis_clipped_share->z();
  }
  if (e.most_clipped)
    out["most_clipped"] = {{"robot", e.most_clipped->robot},
                           {"axis", std::string(1, char('x' + e.most_clipped->axis))},
                           {"share", e.most_clipped->share},
                           {"time", e.most_clipped->seconds}};
  if (e.noise) {
    out["noise"] = {{"window", ordered_json::array({e.noise->window_start, e.noise->window_end})},
                    {"error_mean", vec(e.noise->error_mean)},
                    {"error_mean_norm", e.noise->error_mean_norm},
                    {"error_std", vec(e.noise->error_std)}};
    if (e.noise->error_norm_std) out["noise"]["error_norm_std"] = *e.noise->error_norm_std;
  }
  return out;
}

ordered_json loads_json(const LoadsSummary& l) {
  const auto optional = [](const auto& value) { return value ? ordered_json(*value) : ordered_json(nullptr); };
  ordered_json points = ordered_json::array();
  for (const auto& g : l.grip_points) points.push_back(vec(g));
  ordered_json robots = ordered_json::array();
  for (const auto& r : l.robots)
    robots.push_back(
        {{"peak_grip_force", r.peak_grip_force},
         {"peak_grip_force_time", r.peak_grip_force_time},
         {"peak_grip_moment", r.peak_grip_moment},
         {"peak_grip_moment_time", r.peak_grip_moment_time},
         {"final_grip_force", vec(r.final_grip_force)},
         {"predicted_grip_force", r.predicted_grip_force ? vec(*r.predicted_grip_force) : ordered_json(nullptr)},
         {"steady_state_tolerance", optional(r.steady_state_tolerance)},
         {"internal_share", r.internal_share}});
  return {{"grip_points", points},
          {"grip_point_sources", l.grip_point_sources},
          {"grasp", {{"rank", l.grasp_rank}, {"case", l.grasp_case}}},
          {"robots", robots},
          {"peak_internal_force", l.peak_internal_force},
          {"peak_internal_force_time", l.peak_internal_force_time},
          {"final_internal_force", l.final_internal_force},
          {"steady_state", l.steady_state}};
}

// "payload" or the robot's index, as frames and summary write a body part.
ordered_json part_name(int part) { return part == kPayloadPart ? ordered_json("payload") : ordered_json(part); }

ordered_json pair_json(const ClearancePair& p) { return {{"obstacle", p.obstacle}, {"part", part_name(p.part)}}; }

ordered_json obstacles_json(const ObstaclesSummary& o) {
  const auto optional = [](const auto& value, auto&& to_json) {
    return value ? ordered_json(to_json(*value)) : ordered_json(nullptr);
  };
  ordered_json episodes = ordered_json::array();
  for (const auto& e : o.episodes) {
    ordered_json episode = pair_json(e.pair);
    episode.update(
        {{"start", e.start}, {"duration", e.duration}, {"impulse", e.impulse}, {"mean_force", e.mean_force}});
    episodes.push_back(episode);
  }
  return {{"min_clearance", o.min_clearance},
          {"min_clearance_time", o.min_clearance_time},
          {"min_clearance_pair", pair_json(o.min_clearance_pair)},
          {"first_contact_time", optional(o.first_contact_time, [](double t) { return t; })},
          {"first_contact_pair", optional(o.first_contact_pair, pair_json)},
          {"contact_events", o.contact_events},
          {"peak_normal_force", o.peak_normal_force},
          {"peak_normal_force_time", o.peak_normal_force_time},
          {"contact_impulse", o.contact_impulse},
          {"contact_episodes", o.contact_episodes},
          {"episodes", episodes},
          {"ends_in_contact", o.ends_in_contact},
          {"outcome", o.outcome}};
}

ordered_json summary_json(const Trajectory& tr) {
  const Summary& s = tr.summary;
  const auto or_null = [&](const ordered_json& value) { return s.has_prediction ? value : ordered_json(nullptr); };
  ordered_json out = {{"robot_count", tr.robot_count()},
                      {"steps", s.steps},
                      {"final_time", tr.t.back()},
                      {"final_error", vec(s.final_error)},
                      {"final_error_norm", s.final_error_norm},
                      {"predicted_error", or_null(vec(s.predicted_error))},
                      {"predicted_error_norm", or_null(s.predicted_error_norm)},
                      {"rho_o", vec(s.rho_o)},
                      {"final_orientation", vec(s.final_orientation)},
                      {"settled", s.settled},
                      {"settling_time", s.settling_time ? ordered_json(*s.settling_time) : ordered_json(nullptr)},
                      {"settle_rule",
                       {{"speed", s.settle_rule.speed},
                        {"angular_speed", s.settle_rule.angular_speed},
                        {"centroid_error", s.settle_rule.centroid_error},
                        {"position_band", s.settle_rule.position_band},
                        {"angle_band", s.settle_rule.angle_band}}},
                      {"warnings", s.warnings}};
  // Only with warnings, so that a run without any keeps its bytes.
  if (!s.warning_codes.empty()) out["warning_codes"] = s.warning_codes;
  if (s.effects) out["effects"] = effects_json(*s.effects);
  if (s.loads) out["loads"] = loads_json(*s.loads);
  if (s.obstacles) out["obstacles"] = obstacles_json(*s.obstacles);
  const auto number_or_null = [](const std::optional<double>& x) {
    return x ? ordered_json(*x) : ordered_json(nullptr);
  };
  if (const auto& t = s.tracking)
    out["tracking"] = {{"moving_time", t->moving_time},
                       {"error_mean", t->error_mean},
                       {"error_max", t->error_max},
                       {"error_max_time", t->error_max_time},
                       {"lag", t->lag},
                       {"lag_time", t->lag_time},
                       {"speed", t->speed},
                       {"predicted_lag", number_or_null(t->predicted_lag)}};
  if (const auto& a = s.attitude)
    out["attitude"] = {{"final_error", a->final_error},
                       {"predicted_final_error", number_or_null(a->predicted_final_error)}};
  return out;
}

ordered_json rigid_mass_json(const RigidMass& m) {
  return {{"mass", m.mass}, {"center_of_mass", vec(m.com)}, {"inertia", mat(m.inertia)}};
}

const char* kind_name(PayloadPart::Kind kind) {
  switch (kind) {
    case PayloadPart::Kind::kBox:
      return "box";
    case PayloadPart::Kind::kSphere:
      return "sphere";
    case PayloadPart::Kind::kCylinder:
      return "cylinder";
    case PayloadPart::Kind::kMesh:
      return "mesh";
  }
  return "";
}

// A shape posed in its frame (P for a payload part, the world for an obstacle).
ordered_json part_json(const PayloadPart& p) {
  ordered_json part = {{"type", kind_name(p.kind)}};
  switch (p.kind) {
    case PayloadPart::Kind::kBox:
      part["size"] = vec(p.size);
      break;
    case PayloadPart::Kind::kSphere:
      part["radius"] = p.radius;
      break;
    case PayloadPart::Kind::kCylinder:
      part["radius"] = p.radius;
      part["length"] = p.length;
      part["axis"] = std::string(1, char('x' + p.axis));
      break;
    case PayloadPart::Kind::kMesh: {
      ordered_json vertices = ordered_json::array();
      for (const auto& v : p.vertices) vertices.push_back(vec(v));
      part["vertices"] = vertices;
      part["triangles"] = p.triangles;
      break;
    }
  }
  part["position"] = vec(p.position);
  part["orientation"] = quat(p.orientation);
  return part;
}

ordered_json geometry_json(const TeamGeometry& g) {
  ordered_json parts = ordered_json::array();
  for (const auto& p : g.payload_parts) parts.push_back(part_json(p));
  ordered_json robots = ordered_json::array();
  for (std::size_t i = 0; i < g.robot_positions.size(); ++i) {
    ordered_json robot = {{"position", vec(g.robot_positions[i])},
                          {"grip", g.robot_grips[i] ? vec(*g.robot_grips[i]) : ordered_json(nullptr)}};
    // Only turned robots carry an orientation, so that other files keep their bytes.
    const Eigen::Quaterniond& q = g.robot_orientations[i];
    if (q.coeffs() != Eigen::Quaterniond::Identity().coeffs()) robot["orientation"] = quat(q);
    robots.push_back(robot);
  }
  ordered_json out = {
      {"payload_com", vec(g.payload_com)}, {"robot_size", g.robot_size}, {"robots", robots}, {"payload_parts", parts}};
  if (g.thrust_limit) out["thrust_limit"] = vec(*g.thrust_limit);
  if (!g.obstacles.empty()) {
    ordered_json obstacles = ordered_json::array();
    for (const auto& o : g.obstacles) {
      ordered_json entry = {{"name", o.name}};
      entry.update(part_json(o.shape));
      obstacles.push_back(entry);
    }
    out["obstacles"] = obstacles;
  }
  return out;
}

ordered_json reference_json(const Reference& r) {
  ordered_json waypoints = ordered_json::array();
  for (const auto& w : r.waypoints) {
    ordered_json waypoint = {{"time", w.time}, {"position", vec(w.position)}};
    if (w.rotation) waypoint["rotation"] = vec(*w.rotation);
    waypoints.push_back(waypoint);
  }
  return {{"interpolation", r.interpolation}, {"waypoints", waypoints}};
}

// Frames are most of a run's output. They are written straight into one
// string, one line per column so the file stays readable and diffable, each
// number rounded to a fixed count of decimals and printed exactly (0.3, not
// 0.30000000000000004) with integer arithmetic, which keeps writing cheap.
constexpr long long kPowers[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};

// x · 10^digits rounded to a whole number, which the file holds as that many
// decimals; nothing beyond 64 bits, where it holds x's shortest round-trip form.
std::optional<long long> fixed_decimals(double x, int digits) {
  const double scaled = x * static_cast<double>(kPowers[digits]);
  if (!(std::abs(scaled) < 9e18)) return std::nullopt;
  // std::round (half away from zero) without its library call, which was a
  // tenth of writing a trajectory: the cast truncates exactly, and the
  // fraction a double leaves after truncation is itself exact.
  long long n = static_cast<long long>(scaled);
  const double fraction = scaled - static_cast<double>(n);
  if (fraction >= 0.5)
    ++n;
  else if (fraction <= -0.5)
    --n;
  return n;
}

class FrameWriter {
 public:
  // With a sink, the text goes to it in pieces of about kPieceBytes.
  explicit FrameWriter(const TextSink* sink = nullptr) : sink_(sink) {}
  // Hands what is written so far to the sink (no-op without one).
  void flush() {
    if (!sink_) return;
    (*sink_)(text_);
    text_.clear();
  }
  void number(double x, int digits) {
    const long long scale = kPowers[digits];
    const std::optional<long long> fixed = fixed_decimals(x, digits);
    char buffer[40];
    char* end = buffer;
    if (!fixed) {
      end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    } else {
      long long n = *fixed;
      if (n < 0) {
        *end++ = '-';
        n = -n;
      }
      end = std::to_chars(end, buffer + sizeof buffer, n / scale).ptr;
      long long fraction = n % scale;
      if (fraction != 0) {
        int width = digits;
        for (; fraction % 10 == 0; fraction /= 10) --width;
        *end++ = '.';
        for (int d = width - 1; d >= 0; --d, fraction /= 10) end[d] = static_cast<char>('0' + fraction % 10);
        end += width;
      }
    }
    text_.append(buffer, end);
  }
  void numbers(const double* values, int count, int digits) {
    text_ += '[';
    for (int c = 0; c < count; ++c) {
      if (c) text_ += ',';
      number(values[c], digits);
    }
    text_ += ']';
  }
  void vector(const Vec3& v) { numbers(v.data(), 3, kPositionDigits); }
  // A column of `count` entries; columns are separated by ",\n" and the
  // frames object's end adds the last newline.
  template <class Element>
  void column(const char* key, std::size_t count, Element&& element) {
    if (columns_++) text_ += ",\n";
    text_ += "    \"";
    text_ += key;
    text_ += "\": [";
    for (std::size_t k = 0; k < count; ++k) {
      if (k) text_ += ',';
      element(k);
      if (sink_ && text_.size() >= kPieceBytes) flush();
    }
    text_ += ']';
  }
  std::string& text() { return text_; }

 private:
  static constexpr std::size_t kPieceBytes = 1 << 18;
  const TextSink* sink_;
  std::string text_;
  int columns_ = 0;
};

// What a reader of the file gets back for `x` written with `digits`: the
// decimal n / 10^digits, which division of the two exact doubles rounds the
// same way as parsing it (both give the nearest double). Adding 0.0 makes
// -0.0 the "0" the file holds.
double as_written(double x, int digits) {
  const std::optional<long long> fixed = fixed_decimals(x, digits);
  return fixed ? static_cast<double>(*fixed) / static_cast<double>(kPowers[digits]) + 0.0 : x;
}

Vec3 as_written(const Vec3& v) {
  return {as_written(v.x(), kPositionDigits), as_written(v.y(), kPositionDigits), as_written(v.z(), kPositionDigits)};
}

Eigen::Quaterniond as_written(Eigen::Quaterniond q) {
  for (int c = 0; c < 4; ++c) q.coeffs()[c] = as_written(q.coeffs()[c], kQuaternionDigits);
  return q.normalized();  // as the reader does
}

// How one kind of entry is written, and what a reader gets back for it.
template <class Element>
struct EntryFormat {
  void (*write)(FrameWriter&, const Element&);
  void (*round)(Element&);  // null where writing keeps it exact
};

template <int digits>
constexpr EntryFormat<double> kDecimals = {[](FrameWriter& w, const double& x) { w.number(x, digits); },
                                           [](double& x) { x = as_written(x, digits); }};
// V is null once no robot is active.
constexpr EntryFormat<double> kEnergy = {
    [](FrameWriter& w, const double& x) {
      if (std::isfinite(x))
        w.number(x, kEnergyDigits);
      else
        w.text() += "null";
    },
    [](double& x) { x = std::isfinite(x) ? as_written(x, kEnergyDigits) : std::nan(""); }};
constexpr EntryFormat<Vec3> kVector = {[](FrameWriter& w, const Vec3& v) { w.vector(v); },
                                       [](Vec3& v) { v = as_written(v); }};
constexpr EntryFormat<Eigen::Quaterniond> kQuaternion = {
    [](FrameWriter& w, const Eigen::Quaterniond& q) { w.numbers(q.coeffs().data(), 4, kQuaternionDigits); },
    [](Eigen::Quaterniond& q) { q = as_written(q); }};
constexpr EntryFormat<std::uint8_t> kFlag = {
    [](FrameWriter& w, const std::uint8_t& x) { w.text() += static_cast<char>('0' + x); }, nullptr};

// "payload" or the robot's index, as frames write a body part.
void write_part(FrameWriter& w, int part) {
  w.text() += part == kPayloadPart ? std::string("\"payload\"") : std::to_string(part);
}
constexpr EntryFormat<ClearancePair> kPair = {[](FrameWriter& w, const ClearancePair& pair) {
                                                w.text() +=
                                                    "{\"obstacle\":" + std::to_string(pair.obstacle) + ",\"part\":";
                                                write_part(w, pair.part);
                                                w.text() += '}';
                                              },
                                              nullptr};
constexpr EntryFormat<std::vector<ContactRecord>> kContacts = {
    [](FrameWriter& w, const std::vector<ContactRecord>& list) {
      w.text() += '[';
      for (std::size_t c = 0; c < list.size(); ++c) {
        const ContactRecord& r = list[c];
        if (c) w.text() += ',';
        w.text() += "{\"obstacle\":" + std::to_string(r.obstacle) + ",\"part\":";
        write_part(w, r.part);
        w.text() += ",\"point\":";
        w.vector(r.point);
        w.text() += ",\"normal\":";
        w.vector(r.normal);
        w.text() += ",\"force\":";
        w.number(r.force, kPositionDigits);
        w.text() += '}';
      }
      w.text() += ']';
    },
    [](std::vector<ContactRecord>& list) {
      for (ContactRecord& c : list) {
        c.point = as_written(c.point);
        c.normal = as_written(c.normal);
        c.force = as_written(c.force, kPositionDigits);
      }
    }};

// A column of `frames` as written: its key, whether a trajectory has it, one
// frame's entry, and the column as a reader gets it back.
struct WrittenColumn {
  const char* key;
  std::function<bool(const Trajectory&)> written;
  std::function<void(const Trajectory&, FrameWriter&, std::size_t frame)> write;
  std::function<void(Trajectory&)> round;
};

bool always(const Trajectory&) { return true; }
bool with_effects(const Trajectory& tr) { return !tr.robot_states.empty(); }
bool with_loads(const Trajectory& tr) { return !tr.grip_forces.empty(); }
bool with_obstacles(const Trajectory& tr) { return !tr.clearance.empty(); }
// Where the column has entries.
template <class Column>
std::function<bool(const Trajectory&)> if_present(Column Trajectory::*member) {
  return [member](const Trajectory& tr) { return !(tr.*member).empty(); };
}

// A column with one entry per frame in `member`.
template <class Element>
WrittenColumn per_frame(const char* key, std::vector<Element> Trajectory::*member, EntryFormat<Element> format,
                        std::function<bool(const Trajectory&)> written = always) {
  return {key, std::move(written),
          [member, format](const Trajectory& tr, FrameWriter& w, std::size_t k) { format.write(w, (tr.*member)[k]); },
          [member, format](Trajectory& tr) {
            if (format.round)
              for (Element& x : tr.*member) format.round(x);
          }};
}

// A column with, per frame, one entry per robot in `member`.
template <class Element>
WrittenColumn per_robot(const char* key, std::vector<std::vector<Element>> Trajectory::*member,
                        EntryFormat<Element> format, std::function<bool(const Trajectory&)> written = always) {
  return {key, std::move(written),
          [member, format](const Trajectory& tr, FrameWriter& w, std::size_t k) {
            const std::vector<Element>& robots = (tr.*member)[k];
            w.text() += '[';
            for (std::size_t i = 0; i < robots.size(); ++i) {
              if (i) w.text() += ',';
              format.write(w, robots[i]);
            }
            w.text() += ']';
          },
          [member, format](Trajectory& tr) {
            if (format.round)
              for (auto& robots : tr.*member)
                for (Element& x : robots) format.round(x);
          }};
}

// Every column of `frames`, in the order written (docs/trajectory-format.md;
// trajectory_reader.cpp reads them). The columns of moving targets, wrench
// robots and obstacles come last, and only where they are, so that other
// files keep their bytes. A new column is one entry.
const std::vector<WrittenColumn>& written_columns() {
  static const std::vector<WrittenColumn> columns = {
      per_frame("t", &Trajectory::t, kDecimals<kTimeDigits>),
      per_frame("payload_position", &Trajectory::payload_position, kVector),
      per_frame("payload_orientation", &Trajectory::payload_orientation, kQuaternion),
      per_frame("payload_velocity", &Trajectory::payload_velocity, kVector),
      per_frame("payload_angular_velocity", &Trajectory::payload_angular_velocity, kVector),
      per_robot("robot_positions", &Trajectory::robot_positions, kVector),
      per_robot("robot_forces", &Trajectory::robot_forces, kVector),
      per_robot("robot_commanded_forces", &Trajectory::robot_commanded_forces, kVector, with_effects),
      per_robot("robot_states", &Trajectory::robot_states, kFlag, with_effects),
      per_robot("robot_clipped", &Trajectory::robot_clipped, kFlag, with_effects),
      per_frame("lyapunov", &Trajectory::lyapunov, kEnergy),
      per_robot("grip_forces", &Trajectory::grip_forces, kVector, with_loads),
      per_robot("grip_moments", &Trajectory::grip_moments, kVector, with_loads),
      per_frame("internal_force", &Trajectory::internal_force, kDecimals<kPositionDigits>, with_loads),
      per_frame("reference_position", &Trajectory::reference_position, kVector,
                if_present(&Trajectory::reference_position)),
      per_frame("reference_rotation", &Trajectory::reference_rotation, kQuaternion,
                if_present(&Trajectory::reference_rotation)),
      per_robot("robot_torques", &Trajectory::robot_torques, kVector, if_present(&Trajectory::robot_torques)),
      per_frame("clearance", &Trajectory::clearance, kDecimals<kPositionDigits>, with_obstacles),
      per_frame("clearance_pair", &Trajectory::clearance_pair, kPair, with_obstacles),
      per_frame("contacts", &Trajectory::contacts, kContacts, with_obstacles),
      // None where a trajectory made in memory has none: written, and read
      // back, as [] at every frame.
      {"contacts_between", with_obstacles,
       [](const Trajectory& tr, FrameWriter& w, std::size_t k) {
         kContacts.write(w, k < tr.contacts_between.size() ? tr.contacts_between[k] : std::vector<ContactRecord>{});
       },
       [](Trajectory& tr) {
         if (!tr.contacts.empty()) tr.contacts_between.resize(tr.contacts.size());
         for (auto& list : tr.contacts_between) kContacts.round(list);
       }},
  };
  return columns;
}

// The frames object, into `w`.
void write_frames(const Trajectory& tr, FrameWriter& w) {
  const std::size_t count = tr.frame_count();
  w.text() += "{\n    \"count\": " + std::to_string(count) + ",\n";
  for (const WrittenColumn& column : written_columns())
    if (column.written(tr)) w.column(column.key, count, [&](std::size_t k) { column.write(tr, w, k); });
  w.text() += "\n  }";
}

// Pretty-prints objects one key per line but keeps arrays of numbers (and
// arrays of those, like a 3x3 matrix) on one line: readable and short.
std::string pretty(const ordered_json& value, int depth) {
  const std::string indent(2 * (depth + 1), ' ');
  if (value.is_object() && !value.empty()) {
    std::string text = "{\n";
    std::size_t i = 0;
    for (const auto& item : value.items()) {
      text += indent + json(item.key()).dump() + ": " + pretty(item.value(), depth + 1);
      text += ++i < value.size() ? ",\n" : "\n";
    }
    return text + std::string(2 * depth, ' ') + "}";
  }
  const bool flat = !value.is_array() || std::all_of(value.begin(), value.end(), [](const ordered_json& v) {
    return !v.is_structured() ||
           (v.is_array() && std::none_of(v.begin(), v.end(), [](const ordered_json& w) { return w.is_structured(); }));
  });
  if (flat) return value.dump();
  std::string text = "[\n";
  for (std::size_t i = 0; i < value.size(); ++i)
    text += indent + pretty(value[i], depth + 1) + (i + 1 < value.size() ? ",\n" : "\n");
  return text + std::string(2 * depth, ' ') + "]";
}

}  // namespace

nlohmann::ordered_json trajectory_header_json(const Trajectory& tr, const Scenario& scenario,
                                              const MassProperties& mass) {
  ordered_json header = {
      {"format", kTrajectoryFormat},
      {"name", tr.name},
      {"title", tr.title},
  };
  if (tr.reference) header["reference"] = reference_json(*tr.reference);
  header["summary"] = summary_json(tr);
  header["scenario"] = scenario_to_json(scenario);
  header["mass_properties"] = {{"payload", rigid_mass_json(mass.payload)}, {"system", rigid_mass_json(mass.system)}};
  header["geometry"] = geometry_json(tr.geometry);
  return header;
}

namespace {

// The whole file, handed to `sink` in pieces: the header, then the frames.
void write_trajectory_text(const Trajectory& tr, const Scenario& scenario, const MassProperties& mass,
                           const TextSink* sink, std::string* text) {
  FrameWriter w(sink);
  w.text() = "{\n";
  const ordered_json header = trajectory_header_json(tr, scenario, mass);
  for (const auto& item : header.items()) {
    // The geometry (long lists of mesh vertices) on one line; the rest for people to read.
    const std::string value = item.key() == "geometry" ? item.value().dump() : pretty(item.value(), 1);
    w.text() += "  " + json(item.key()).dump() + ": " + value + ",\n";
  }
  // Without a sink the frames are most of one string: reserve it once (about
  // 10 bytes a number) rather than grow a megabyte string.
  if (!sink) w.text().reserve(w.text().size() + tr.frame_count() * (19 + 12 * tr.robot_count()) * 10);
  w.text() += "  \"frames\": ";
  write_frames(tr, w);
  w.text() += "\n}\n";
  if (sink)
    w.flush();
  else
    *text = std::move(w.text());
}

}  // namespace

double time_as_written(double seconds) { return as_written(seconds, kTimeDigits); }

std::string trajectory_file_text(const Trajectory& tr, const Scenario& scenario, const MassProperties& mass) {
  std::string text;
  write_trajectory_text(tr, scenario, mass, nullptr, &text);
  return text;
}

Trajectory trajectory_as_written(Trajectory out) {
  for (const WrittenColumn& column : written_columns()) column.round(out);
  return out;
}

std::vector<std::string> written_frame_keys() {
  std::vector<std::string> keys;
  for (const WrittenColumn& column : written_columns()) keys.emplace_back(column.key);
  return keys;
}

std::filesystem::path write_trajectory_file(const std::filesystem::path& out_dir, const Trajectory& tr,
                                            const Scenario& scenario, const MassProperties& mass) {
  const auto path = out_dir / (tr.name + ".trajectory.json");
  // In pieces: the file is megabytes, and building it whole first costs a
  // page fault for every 4 kB of it.
  write_text_atomically(path, [&](const TextSink& sink) { write_trajectory_text(tr, scenario, mass, &sink, nullptr); });
  return path;
}

}  // namespace cot
