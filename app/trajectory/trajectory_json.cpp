#include "app/trajectory/trajectory_json.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "app/common/atomic_file.h"
#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"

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
  if (e.noise)
    out["noise"] = {{"window", ordered_json::array({e.noise->window_start, e.noise->window_end})},
                    {"error_mean", vec(e.noise->error_mean)},
                    {"error_mean_norm", e.noise->error_mean_norm},
                    {"error_std", vec(e.noise->error_std)}};
  return out;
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
  if (s.effects) out["effects"] = effects_json(*s.effects);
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

ordered_json geometry_json(const TeamGeometry& g) {
  ordered_json parts = ordered_json::array();
  for (const auto& p : g.payload_parts) {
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
    parts.push_back(part);
  }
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
  return out;
}

// Frames are most of a run's output. They are written straight into one
// string, one line per column so the file stays readable and diffable, each
// number rounded to a fixed count of decimals and printed exactly (0.3, not
// 0.30000000000000004) with integer arithmetic, which keeps writing cheap.
class FrameWriter {
 public:
  void number(double x, int digits) {
    static const long long kPowers[] = {1, 10, 100, 1000, 10000, 100000, 1000000, 10000000, 100000000, 1000000000};
    const long long scale = kPowers[digits];
    const double scaled = std::round(x * static_cast<double>(scale));
    char buffer[40];
    char* end = buffer;
    if (!(std::abs(scaled) < 9e18)) {  // beyond 64 bits: shortest round-trip form
      end = std::to_chars(buffer, buffer + sizeof buffer, x).ptr;
    } else {
      long long n = static_cast<long long>(scaled);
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
  template <class Element>
  void column(const char* key, std::size_t count, Element&& element, bool last = false) {
    text_ += "    \"";
    text_ += key;
    text_ += "\": [";
    for (std::size_t k = 0; k < count; ++k) {
      if (k) text_ += ',';
      element(k);
    }
    text_ += last ? "]\n" : "],\n";
  }
  std::string& text() { return text_; }

 private:
  std::string text_;
};

std::string frames_text(const Trajectory& tr) {
  const std::size_t count = tr.frame_count();
  FrameWriter w;
  // About 10 bytes a number: reserve once rather than grow a megabyte string.
  w.text().reserve(count * (18 + 6 * tr.robot_count()) * 10);
  w.text() += "{\n    \"count\": " + std::to_string(count) + ",\n";
  w.column("t", count, [&](std::size_t k) { w.number(tr.t[k], kTimeDigits); });
  w.column("payload_position", count, [&](std::size_t k) { w.vector(tr.payload_position[k]); });
  w.column("payload_orientation", count,
           [&](std::size_t k) { w.numbers(tr.payload_orientation[k].coeffs().data(), 4, kQuaternionDigits); });
  w.column("payload_velocity", count, [&](std::size_t k) { w.vector(tr.payload_velocity[k]); });
  w.column("payload_angular_velocity", count, [&](std::size_t k) { w.vector(tr.payload_angular_velocity[k]); });
  const auto robots = [&](const char* key, const std::vector<std::vector<Vec3>>& column) {
    w.column(key, count, [&](std::size_t k) {
      w.text() += '[';
      for (std::size_t i = 0; i < column[k].size(); ++i) {
        if (i) w.text() += ',';
        w.vector(column[k][i]);
      }
      w.text() += ']';
    });
  };
  robots("robot_positions", tr.robot_positions);
  robots("robot_forces", tr.robot_forces);
  if (!tr.robot_states.empty()) {
    const auto flags = [&](const char* key, const std::vector<std::vector<std::uint8_t>>& column) {
      w.column(key, count, [&](std::size_t k) {
        w.text() += '[';
        for (std::size_t i = 0; i < column[k].size(); ++i) {
          if (i) w.text() += ',';
          w.text() += static_cast<char>('0' + column[k][i]);
        }
        w.text() += ']';
      });
    };
    robots("robot_commanded_forces", tr.robot_commanded_forces);
    flags("robot_states", tr.robot_states);
    flags("robot_clipped", tr.robot_clipped);
  }
  w.column(
      "lyapunov", count,
      [&](std::size_t k) {
        if (std::isfinite(tr.lyapunov[k]))
          w.number(tr.lyapunov[k], kEnergyDigits);
        else
          w.text() += "null";
      },
      true);
  return w.text() + "  }";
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

std::string trajectory_file_text(const Trajectory& tr, const Scenario& scenario, const MassProperties& mass) {
  const ordered_json mass_json = {{"payload", rigid_mass_json(mass.payload)}, {"system", rigid_mass_json(mass.system)}};
  std::string text = "{\n";
  text += "  \"format\": " + json(kTrajectoryFormat).dump() + ",\n";
  text += "  \"name\": " + json(tr.name).dump() + ",\n";
  text += "  \"title\": " + json(tr.title).dump() + ",\n";
  text += "  \"summary\": " + pretty(summary_json(tr), 1) + ",\n";
  text += "  \"scenario\": " + pretty(scenario_to_json(scenario), 1) + ",\n";
  text += "  \"mass_properties\": " + pretty(mass_json, 1) + ",\n";
  text += "  \"geometry\": " + geometry_json(tr.geometry).dump() + ",\n";
  text += "  \"frames\": " + frames_text(tr) + "\n";
  return text + "}\n";
}

std::filesystem::path write_trajectory_file(const std::filesystem::path& out_dir, const Trajectory& tr,
                                            const Scenario& scenario, const MassProperties& mass) {
  const auto path = out_dir / (tr.name + ".trajectory.json");
  write_text_atomically(path, trajectory_file_text(tr, scenario, mass));
  return path;
}

namespace {

std::vector<Vec3> vec3_list(const JsonNode& node) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < node.array_size(); ++k) out.push_back(node.element(k).vec3());
  return out;
}

// frames.<key>, which must hold one entry per frame.
JsonNode frame_column(const JsonNode& frames, const char* key, std::size_t count) {
  const JsonNode column = frames.at(key);
  if (column.array_size() != count) column.fail("must have " + std::to_string(count) + " entries (frames.count)");
  return column;
}

// frames.<key>[k] for every frame, each a list of one vector per robot.
std::vector<std::vector<Vec3>> robot_column(const JsonNode& frames, const char* key, std::size_t count,
                                            std::size_t robots) {
  const JsonNode column = frame_column(frames, key, count);
  std::vector<std::vector<Vec3>> out;
  for (std::size_t k = 0; k < count; ++k) {
    const JsonNode frame = column.element(k);
    if (frame.array_size() != robots) frame.fail("must have one entry per robot (" + std::to_string(robots) + ")");
    out.push_back(vec3_list(frame));
  }
  return out;
}

Eigen::Quaterniond quaternion(const JsonNode& node) {
  if (node.array_size() != 4) node.fail("must be a quaternion [x, y, z, w]");
  const Eigen::Quaterniond q(node.element(3).number(), node.element(0).number(), node.element(1).number(),
                             node.element(2).number());
  if (std::abs(q.norm() - 1.0) > 1e-6) node.fail("must be a unit quaternion");
  return q.normalized();
}

PayloadPart read_part(const JsonNode& node) {
  PayloadPart p;
  const JsonNode type = node.at("type");
  const std::string kind = type.string();
  if (kind == "box") {
    p.kind = PayloadPart::Kind::kBox;
    p.size = node.at("size").positive_vec3();
  } else if (kind == "sphere") {
    p.kind = PayloadPart::Kind::kSphere;
    p.radius = node.at("radius").positive();
  } else if (kind == "cylinder") {
    p.kind = PayloadPart::Kind::kCylinder;
    p.radius = node.at("radius").positive();
    p.length = node.at("length").positive();
    const JsonNode axis = node.at("axis");
    const std::string a = axis.string();
    if (a != "x" && a != "y" && a != "z") axis.fail("must be \"x\", \"y\" or \"z\"");
    p.axis = a[0] - 'x';
  } else if (kind == "mesh") {
    p.kind = PayloadPart::Kind::kMesh;
    const JsonNode vertices = node.at("vertices");
    p.vertices = vec3_list(vertices);
    const JsonNode triangles = node.at("triangles");
    for (std::size_t k = 0; k < triangles.array_size(); ++k) {
      const JsonNode tri = triangles.element(k);
      if (tri.array_size() != 3) tri.fail("must be 3 vertex indices");
      std::array<int, 3> t{};
      for (int c = 0; c < 3; ++c) {
        const double index = tri.element(c).number();
        if (index < 0 || index >= static_cast<double>(p.vertices.size()) || index != std::floor(index))
          tri.element(c).fail("must be an index into vertices");
        t[c] = static_cast<int>(index);
      }
      p.triangles.push_back(t);
    }
  } else {
    type.fail("must be one of \"box\", \"sphere\", \"cylinder\", \"mesh\"");
  }
  p.position = node.at("position").vec3();
  p.orientation = quaternion(node.at("orientation"));
  return p;
}

}  // namespace

Trajectory read_trajectory_file(const std::filesystem::path& file) {
  const std::string name = file.string();
  const json document = read_json_file(name);
  const JsonNode root(document, "", name);
  const JsonNode format = root.at("format");
  if (format.string() != kTrajectoryFormat) format.fail(std::string("must be \"") + kTrajectoryFormat + "\"");

  Trajectory tr;
  tr.name = root.at("name").string();
  tr.title = root.at("title").string();
  tr.target = root.at("scenario").at("target").vec3();

  const JsonNode geometry = root.at("geometry");
  tr.geometry.payload_com = geometry.at("payload_com").vec3();
  tr.geometry.robot_size = geometry.at("robot_size").positive();
  const JsonNode robots = geometry.at("robots");
  if (robots.array_size() == 0) robots.fail("must list at least one robot");
  for (std::size_t i = 0; i < robots.array_size(); ++i) {
    const JsonNode robot = robots.element(i);
    tr.geometry.robot_positions.push_back(robot.at("position").vec3());
    const JsonNode grip = robot.at("grip");
    tr.geometry.robot_grips.push_back(grip.value().is_null() ? std::nullopt : std::optional<Vec3>(grip.vec3()));
  }
  const JsonNode parts = geometry.at("payload_parts");
  for (std::size_t i = 0; i < parts.array_size(); ++i) tr.geometry.payload_parts.push_back(read_part(parts.element(i)));

  const JsonNode frames = root.at("frames");
  const double count_value = frames.at("count").number();
  if (count_value < 1 || count_value != std::floor(count_value)) frames.at("count").fail("must be a whole number >= 1");
  const auto count = static_cast<std::size_t>(count_value);
  const JsonNode t = frame_column(frames, "t", count);
  for (std::size_t k = 0; k < count; ++k) tr.t.push_back(t.element(k).number());
  tr.payload_position = vec3_list(frame_column(frames, "payload_position", count));
  tr.payload_velocity = vec3_list(frame_column(frames, "payload_velocity", count));
  tr.payload_angular_velocity = vec3_list(frame_column(frames, "payload_angular_velocity", count));
  const JsonNode orientation = frame_column(frames, "payload_orientation", count);
  for (std::size_t k = 0; k < count; ++k) tr.payload_orientation.push_back(quaternion(orientation.element(k)));
  tr.robot_positions = robot_column(frames, "robot_positions", count, tr.robot_count());
  tr.robot_forces = robot_column(frames, "robot_forces", count, tr.robot_count());
  const JsonNode lyapunov = frame_column(frames, "lyapunov", count);
  for (std::size_t k = 0; k < count; ++k) {
    const JsonNode v = lyapunov.element(k);
    tr.lyapunov.push_back(v.value().is_null() ? std::nan("") : v.number());
  }

  const JsonNode summary = root.at("summary");
  Summary& s = tr.summary;
  s.steps = static_cast<long long>(summary.at("steps").non_negative());
  s.final_error = summary.at("final_error").vec3();
  s.final_error_norm = summary.at("final_error_norm").non_negative();
  s.predicted_error = summary.at("predicted_error").vec3();
  s.predicted_error_norm = summary.at("predicted_error_norm").non_negative();
  s.rho_o = summary.at("rho_o").vec3();
  s.final_orientation = summary.at("final_orientation").vec3();
  s.settled = summary.at("settled").boolean();
  const JsonNode settling_time = summary.at("settling_time");
  if (!settling_time.value().is_null()) s.settling_time = settling_time.non_negative();
  const JsonNode rule = summary.at("settle_rule");
  s.settle_rule = {rule.at("speed").positive(), rule.at("angular_speed").positive(),
                   rule.at("centroid_error").positive(), rule.at("position_band").positive(),
                   rule.at("angle_band").positive()};
  const JsonNode warnings = summary.at("warnings");
  for (std::size_t i = 0; i < warnings.array_size(); ++i) s.warnings.push_back(warnings.element(i).string());
  return tr;
}

}  // namespace cot
