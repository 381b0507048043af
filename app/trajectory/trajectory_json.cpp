#include "app/trajectory/trajectory_json.h"

#include <algorithm>
#include <cmath>

#include "app/common/atomic_file.h"
#include "app/common/json_node.h"
#include "app/scenario/scenario_file.h"

namespace cot {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// Frames carry what a viewer or a plot needs; the summary keeps full precision.
constexpr double kPositionStep = 1e-6;
constexpr double kQuaternionStep = 1e-9;
constexpr double kTimeStep = 1e-9;
constexpr double kEnergyStep = 1e-9;

double rounded(double x, double step) {
  const double r = std::round(x / step) * step;
  return r == 0.0 ? 0.0 : r;  // no "-0.0"
}

ordered_json vec(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }
ordered_json vec(const Vec3& v, double step) {
  return ordered_json::array({rounded(v.x(), step), rounded(v.y(), step), rounded(v.z(), step)});
}
ordered_json mat(const Eigen::Matrix3d& m) { return ordered_json::array({vec(m.row(0)), vec(m.row(1)), vec(m.row(2))}); }
ordered_json quat(const Eigen::Quaterniond& q) { return ordered_json::array({q.x(), q.y(), q.z(), q.w()}); }

ordered_json summary_json(const Trajectory& tr) {
  const Summary& s = tr.summary;
  return {{"robot_count", tr.robot_count()},
          {"steps", s.steps},
          {"final_time", tr.t.back()},
          {"final_error", vec(s.final_error)},
          {"final_error_norm", s.final_error_norm},
          {"predicted_error", vec(s.predicted_error)},
          {"predicted_error_norm", s.predicted_error_norm},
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
}

ordered_json rigid_mass_json(const RigidMass& m) {
  return {{"mass", m.mass}, {"center_of_mass", vec(m.com)}, {"inertia", mat(m.inertia)}};
}

const char* kind_name(PayloadPart::Kind kind) {
  switch (kind) {
    case PayloadPart::Kind::kBox: return "box";
    case PayloadPart::Kind::kSphere: return "sphere";
    case PayloadPart::Kind::kCylinder: return "cylinder";
    case PayloadPart::Kind::kMesh: return "mesh";
  }
  return "";
}

ordered_json geometry_json(const TeamGeometry& g) {
  ordered_json parts = ordered_json::array();
  for (const auto& p : g.payload_parts) {
    ordered_json part = {{"type", kind_name(p.kind)}};
    switch (p.kind) {
      case PayloadPart::Kind::kBox: part["size"] = vec(p.size); break;
      case PayloadPart::Kind::kSphere: part["radius"] = p.radius; break;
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
  for (std::size_t i = 0; i < g.robot_positions.size(); ++i)
    robots.push_back({{"position", vec(g.robot_positions[i])},
                      {"grip", g.robot_grips[i] ? vec(*g.robot_grips[i]) : ordered_json(nullptr)}});
  return {{"payload_com", vec(g.payload_com)}, {"robot_size", g.robot_size}, {"robots", robots}, {"payload_parts", parts}};
}

// One line per column, so the file stays readable and diffable.
std::string frames_text(const Trajectory& tr) {
  auto column = [&](const char* key, auto&& element) {
    ordered_json values = ordered_json::array();
    for (std::size_t k = 0; k < tr.frame_count(); ++k) values.push_back(element(k));
    return std::string("    \"") + key + "\": " + values.dump();
  };
  auto per_robot = [&](const std::vector<std::vector<Vec3>>& column_of) {
    return [&](std::size_t k) {
      ordered_json robots = ordered_json::array();
      for (const auto& v : column_of[k]) robots.push_back(vec(v, kPositionStep));
      return robots;
    };
  };
  const std::vector<std::string> lines = {
      "    \"count\": " + std::to_string(tr.frame_count()),
      column("t", [&](std::size_t k) { return rounded(tr.t[k], kTimeStep); }),
      column("payload_position", [&](std::size_t k) { return vec(tr.payload_position[k], kPositionStep); }),
      column("payload_orientation",
             [&](std::size_t k) {
               const auto& q = tr.payload_orientation[k];
               return ordered_json::array({rounded(q.x(), kQuaternionStep), rounded(q.y(), kQuaternionStep),
                                           rounded(q.z(), kQuaternionStep), rounded(q.w(), kQuaternionStep)});
             }),
      column("payload_velocity", [&](std::size_t k) { return vec(tr.payload_velocity[k], kPositionStep); }),
      column("payload_angular_velocity",
             [&](std::size_t k) { return vec(tr.payload_angular_velocity[k], kPositionStep); }),
      column("robot_positions", per_robot(tr.robot_positions)),
      column("robot_forces", per_robot(tr.robot_forces)),
      column("lyapunov",
             [&](std::size_t k) {
               return std::isfinite(tr.lyapunov[k]) ? ordered_json(rounded(tr.lyapunov[k], kEnergyStep))
                                                    : ordered_json(nullptr);
             }),
  };
  std::string text = "{\n";
  for (std::size_t i = 0; i < lines.size(); ++i) text += lines[i] + (i + 1 < lines.size() ? ",\n" : "\n");
  return text + "  }";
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
    return !v.is_structured() || (v.is_array() && std::none_of(v.begin(), v.end(), [](const ordered_json& w) {
                                    return w.is_structured();
                                  }));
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

std::vector<Vec3> vec3_list(const JsonNode& node, std::size_t expected, bool check_size = true) {
  if (check_size && node.array_size() != expected)
    node.fail("must have " + std::to_string(expected) + " entries (frames.count)");
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < node.array_size(); ++k) out.push_back(node.element(k).vec3());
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
    p.vertices = vec3_list(vertices, 0, false);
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
  const JsonNode t = frames.at("t");
  if (t.array_size() != count) t.fail("must have " + std::to_string(count) + " entries (frames.count)");
  for (std::size_t k = 0; k < count; ++k) tr.t.push_back(t.element(k).number());
  tr.payload_position = vec3_list(frames.at("payload_position"), count);
  tr.payload_velocity = vec3_list(frames.at("payload_velocity"), count);
  tr.payload_angular_velocity = vec3_list(frames.at("payload_angular_velocity"), count);
  const JsonNode orientation = frames.at("payload_orientation");
  if (orientation.array_size() != count) orientation.fail("must have " + std::to_string(count) + " entries (frames.count)");
  for (std::size_t k = 0; k < count; ++k) tr.payload_orientation.push_back(quaternion(orientation.element(k)));
  for (const char* key : {"robot_positions", "robot_forces"}) {
    const JsonNode column = frames.at(key);
    if (column.array_size() != count) column.fail("must have " + std::to_string(count) + " entries (frames.count)");
    auto& target = std::string(key) == "robot_positions" ? tr.robot_positions : tr.robot_forces;
    for (std::size_t k = 0; k < count; ++k) target.push_back(vec3_list(column.element(k), tr.robot_count()));
  }
  const JsonNode lyapunov = frames.at("lyapunov");
  if (lyapunov.array_size() != count) lyapunov.fail("must have " + std::to_string(count) + " entries (frames.count)");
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
  s.settle_rule = {rule.at("speed").positive(), rule.at("angular_speed").positive(), rule.at("centroid_error").positive(),
                   rule.at("position_band").positive(), rule.at("angle_band").positive()};
  const JsonNode warnings = summary.at("warnings");
  for (std::size_t i = 0; i < warnings.array_size(); ++i) s.warnings.push_back(warnings.element(i).string());
  return tr;
}

}  // namespace cot
