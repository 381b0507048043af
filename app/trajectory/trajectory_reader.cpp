#include "app/trajectory/trajectory_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/common/json_node.h"
#include "app/common/run_name.h"
#include "app/trajectory/trajectory_json.h"

namespace cot {

using nlohmann::json;

namespace {

// One entry of a frame column, frames.<key>[frame] or
// frames.<key>[frame][robot]. Columns hold most of a file's numbers, so an
// entry is checked on its raw value; its key path is built only for an error.
class Cell {
 public:
  Cell(const json& value, const JsonNode& column, std::size_t frame, std::optional<std::size_t> robot)
      : value_(value), column_(column), frame_(frame), robot_(robot) {}

  const json& value() const { return value_; }

  // A finite number: the cell itself, or its element `component`.
  double number(std::optional<std::size_t> component = std::nullopt) const {
    const json& v = component ? value_[*component] : value_;
    if (v.is_number()) {
      const double x = v.get<double>();
      if (std::isfinite(x)) return x;
    }
    fail("must be a finite number", component);
  }

  // An array of exactly `size` numbers.
  void expect_numbers(std::size_t size) const {
    if (!value_.is_array() || value_.size() != size) fail("must be an array of " + std::to_string(size) + " numbers");
  }

  [[noreturn]] void fail(const std::string& problem, std::optional<std::size_t> component = std::nullopt) const {
    const JsonNode entry = column_.element(frame_);
    const JsonNode cell = robot_ ? entry.element(*robot_) : entry;
    (component ? cell.element(*component) : cell).fail(problem);
  }

 private:
  const json& value_;
  const JsonNode& column_;
  std::size_t frame_;
  std::optional<std::size_t> robot_;
};

// A whole number in [low, high], as a count or an index must be.
double whole_number(const JsonNode& node, double low, double high) {
  const double x = node.number();
  if (x < low || x > high || x != std::floor(x)) {
    node.fail("must be a whole number from " + std::to_string(static_cast<long long>(low)) + " to " +
              std::to_string(static_cast<long long>(high)));
  }
  return x;
}

// A quaternion [x, y, z, w] may be off unit length by rounding (9 decimals).
constexpr double kQuaternionNormTolerance = 1e-6;

// The kinds of entry a column holds.
double number(const Cell& cell) { return cell.number(); }

double non_negative_number(const Cell& cell) {
  const double x = cell.number();
  if (x < 0.0) cell.fail("must be >= 0");
  return x;
}

double number_or_null(const Cell& cell) { return cell.value().is_null() ? std::nan("") : cell.number(); }

Vec3 vec3(const Cell& cell) {
  cell.expect_numbers(3);
  return {cell.number(0), cell.number(1), cell.number(2)};
}

// A small whole number from 0 to `high`, as a robot state or a flag is.
template <int high>
std::uint8_t small_whole(const Cell& cell) {
  const double x = cell.number();
  if (x < 0 || x > high || x != std::floor(x)) cell.fail("must be a whole number from 0 to " + std::to_string(high));
  return static_cast<std::uint8_t>(x);
}

Eigen::Quaterniond unit_quaternion(const Cell& cell) {
  cell.expect_numbers(4);
  const Eigen::Quaterniond q(cell.number(3), cell.number(0), cell.number(1), cell.number(2));
  if (!(std::abs(q.norm() - 1.0) <= kQuaternionNormTolerance)) cell.fail("must be a unit quaternion [x, y, z, w]");
  return q.normalized();
}

// A body part as frames and summary write it: "payload" or a robot index.
int part_index(const JsonNode& node, std::size_t robot_count) {
  if (node.value().is_string()) {
    if (node.string() != "payload") node.fail("must be \"payload\" or a robot index");
    return kPayloadPart;
  }
  return static_cast<int>(whole_number(node, 0, static_cast<double>(robot_count) - 1));
}

ClearancePair read_pair(const JsonNode& node, std::size_t robot_count, std::size_t obstacle_count) {
  node.expect_object({"obstacle", "part"});
  return {static_cast<int>(whole_number(node.at("obstacle"), 0, static_cast<double>(obstacle_count) - 1)),
          part_index(node.at("part"), robot_count)};
}

// What a column reader needs: the frames object, the frame count, the robot count.
struct FramesContext {
  const JsonNode& frames;
  std::size_t count;
  std::size_t robots;
  std::size_t obstacles;
};

using ColumnReader = std::function<void(const JsonNode& column, const FramesContext&, Trajectory&)>;

// A column with one entry per frame, read into `member`.
template <class Element>
ColumnReader per_frame(std::vector<Element> Trajectory::*member, Element (*read)(const Cell&)) {
  return [member, read](const JsonNode& column, const FramesContext& frames, Trajectory& tr) {
    std::vector<Element>& out = tr.*member;
    out.reserve(frames.count);
    for (std::size_t k = 0; k < frames.count; ++k) out.push_back(read(Cell(column.value()[k], column, k, {})));
  };
}

// A column with, per frame, one entry per robot, read into `member`.
template <class Element>
ColumnReader per_robot(std::vector<std::vector<Element>> Trajectory::*member, Element (*read)(const Cell&)) {
  return [member, read](const JsonNode& column, const FramesContext& frames, Trajectory& tr) {
    std::vector<std::vector<Element>>& out = tr.*member;
    out.reserve(frames.count);
    for (std::size_t k = 0; k < frames.count; ++k) {
      const json& row = column.value()[k];
      if (!row.is_array() || row.size() != frames.robots)
        column.element(k).fail("must have one entry per robot (" + std::to_string(frames.robots) + ")");
      std::vector<Element>& robots = out.emplace_back();
      robots.reserve(frames.robots);
      for (std::size_t i = 0; i < frames.robots; ++i) robots.push_back(read(Cell(row[i], column, k, i)));
    }
  };
}

// The obstacle columns: their cells are objects, read through JsonNode
// (a run has few contacts; the key path comes for free).
void read_clearance_pair(const JsonNode& column, const FramesContext& frames, Trajectory& tr) {
  for (std::size_t k = 0; k < frames.count; ++k)
    tr.clearance_pair.push_back(read_pair(column.element(k), frames.robots, frames.obstacles));
}

void read_contacts(const JsonNode& column, const FramesContext& frames, Trajectory& tr) {
  for (std::size_t k = 0; k < frames.count; ++k) {
    const JsonNode list = column.element(k);
    std::vector<ContactRecord>& contacts = tr.contacts.emplace_back();
    for (std::size_t c = 0; c < list.array_size(); ++c) {
      const JsonNode entry = list.element(c);
      entry.expect_object({"obstacle", "part", "point", "normal", "force"});
      ContactRecord r;
      r.obstacle = static_cast<int>(whole_number(entry.at("obstacle"), 0, static_cast<double>(frames.obstacles) - 1));
      r.part = part_index(entry.at("part"), frames.robots);
      r.point = entry.at("point").vec3();
      r.normal = entry.at("normal").vec3();
      r.force = entry.at("force").non_negative();
      contacts.push_back(r);
    }
  }
}

// Which files have a column: all, or only those whose summary has
// `effects` (robot effects in force), `loads` (every run since loads) or
// `obstacles` (runs with obstacles); those with a top-level `reference`, or
// one of whose waypoints has a rotation; or those that happen to (robot
// torques: the scenario's actuation decides, which the reader does not interpret).
enum class Written { kAlways, kWithEffects, kWithLoads, kWithObstacles, kWithReference, kWithRotation, kIfPresent };

struct FrameColumn {
  const char* key;
  ColumnReader read;
  Written written = Written::kAlways;
};

// Every column of `frames`, in the order written. A new column is one line.
const std::vector<FrameColumn>& frame_columns() {
  static const std::vector<FrameColumn> columns = {
      {"t", per_frame(&Trajectory::t, number)},
      {"payload_position", per_frame(&Trajectory::payload_position, vec3)},
      {"payload_orientation", per_frame(&Trajectory::payload_orientation, unit_quaternion)},
      {"payload_velocity", per_frame(&Trajectory::payload_velocity, vec3)},
      {"payload_angular_velocity", per_frame(&Trajectory::payload_angular_velocity, vec3)},
      {"robot_positions", per_robot(&Trajectory::robot_positions, vec3)},
      {"robot_forces", per_robot(&Trajectory::robot_forces, vec3)},
      {"robot_commanded_forces", per_robot(&Trajectory::robot_commanded_forces, vec3), Written::kWithEffects},
      {"robot_states", per_robot(&Trajectory::robot_states, small_whole<2>), Written::kWithEffects},
      {"robot_clipped", per_robot(&Trajectory::robot_clipped, small_whole<1>), Written::kWithEffects},
      {"reference_position", per_frame(&Trajectory::reference_position, vec3), Written::kWithReference},
      {"reference_rotation", per_frame(&Trajectory::reference_rotation, unit_quaternion), Written::kWithRotation},
      {"robot_torques", per_robot(&Trajectory::robot_torques, vec3), Written::kIfPresent},
      {"lyapunov", per_frame(&Trajectory::lyapunov, number_or_null)},
      {"grip_forces", per_robot(&Trajectory::grip_forces, vec3), Written::kWithLoads},
      {"grip_moments", per_robot(&Trajectory::grip_moments, vec3), Written::kWithLoads},
      {"internal_force", per_frame(&Trajectory::internal_force, non_negative_number), Written::kWithLoads},
      {"clearance", per_frame(&Trajectory::clearance, non_negative_number), Written::kWithObstacles},
      {"clearance_pair", read_clearance_pair, Written::kWithObstacles},
      {"contacts", read_contacts, Written::kWithObstacles},
  };
  return columns;
}

using SummaryReader = std::function<void(const JsonNode& value, Summary&)>;

// A summary key read by one of JsonNode's checked getters into `member`.
template <class Value>
SummaryReader field(Value Summary::*member, Value (JsonNode::*read)() const) {
  return [member, read](const JsonNode& node, Summary& s) { s.*member = (node.*read)(); };
}

struct SummaryKey {
  const char* key;
  SummaryReader read;
};

// Every key of `summary` that a Trajectory holds. A new key is one line.
const std::vector<SummaryKey>& summary_keys() {
  static const std::vector<SummaryKey> keys = {
      {"steps", [](const JsonNode& n, Summary& s) { s.steps = static_cast<long long>(whole_number(n, 0, 9e15)); }},
      {"final_error", field(&Summary::final_error, &JsonNode::vec3)},
      {"final_error_norm", field(&Summary::final_error_norm, &JsonNode::non_negative)},
      // null where the theory predicts nothing (robot effects: a stuck robot, none active).
      {"predicted_error",
       [](const JsonNode& n, Summary& s) {
         s.has_prediction = !n.value().is_null();
         if (s.has_prediction) s.predicted_error = n.vec3();
       }},
      {"predicted_error_norm",
       [](const JsonNode& n, Summary& s) {
         if (n.value().is_null() == s.has_prediction) n.fail("must be null exactly when summary.predicted_error is");
         if (s.has_prediction) s.predicted_error_norm = n.non_negative();
       }},
      {"rho_o", field(&Summary::rho_o, &JsonNode::vec3)},
      {"final_orientation", field(&Summary::final_orientation, &JsonNode::vec3)},
      {"settled", field(&Summary::settled, &JsonNode::boolean)},
      {"settling_time",
       [](const JsonNode& n, Summary& s) {
         if (!n.value().is_null()) s.settling_time = n.non_negative();
       }},
      {"settle_rule",
       [](const JsonNode& n, Summary& s) {
         s.settle_rule = {n.at("speed").positive(), n.at("angular_speed").positive(), n.at("centroid_error").positive(),
                          n.at("position_band").positive(), n.at("angle_band").positive()};
       }},
      {"warnings",
       [](const JsonNode& n, Summary& s) {
         for (std::size_t i = 0; i < n.array_size(); ++i) s.warnings.push_back(n.element(i).string());
       }},
  };
  return keys;
}

EffectsSummary read_effects(const JsonNode& node, std::size_t robot_count) {
  EffectsSummary e;
  const JsonNode in_force = node.at("in_force");
  for (std::size_t i = 0; i < in_force.array_size(); ++i) e.in_force.push_back(in_force.element(i).string());
  e.prediction = node.at("prediction").string();
  const JsonNode faults = node.at("faults");
  for (std::size_t j = 0; j < faults.array_size(); ++j) {
    const JsonNode f = faults.element(j);
    FaultEvent event;
    event.robot = static_cast<std::size_t>(whole_number(f.at("robot"), 0, static_cast<double>(robot_count - 1)));
    const JsonNode mode = f.at("mode");
    event.mode = mode.string();
    if (event.mode != "off" && event.mode != "stuck") mode.fail("must be \"off\" or \"stuck\"");
    event.time = f.at("time").non_negative();
    const JsonNode acted = f.at("acted_at");
    if (!acted.value().is_null()) event.acted_at = acted.non_negative();
    e.faults.push_back(event);
  }
  const JsonNode robots = node.at("robots");
  if (robots.array_size() != robot_count)
    robots.fail("must have one entry per robot (" + std::to_string(robot_count) + ")");
  for (std::size_t i = 0; i < robot_count; ++i) {
    const JsonNode r = robots.element(i);
    RobotThrust thrust;
    const JsonNode peak = r.at("peak_force");
    thrust.peak_force = peak.vec3();
    if (thrust.peak_force.minCoeff() < 0.0) peak.fail("must be >= 0 on every axis");
    const JsonNode share = r.at("clipped_share");
    thrust.clipped_share = share.non_negative();
    if (thrust.clipped_share > 1.0) share.fail("must be a share from 0 to 1");
    thrust.impulse = r.at("impulse").non_negative();
    e.robots.push_back(thrust);
  }
  if (const auto noise = node.find("noise")) {
    const JsonNode window = noise->at("window");
    if (window.array_size() != 2) window.fail("must be [start, end]");
    NoiseStatistics n;
    n.window_start = window.element(0).number();
    n.window_end = window.element(1).number();
    n.error_mean = noise->at("error_mean").vec3();
    n.error_mean_norm = noise->at("error_mean_norm").non_negative();
    n.error_std = noise->at("error_std").vec3();
    e.noise = n;
  }
  return e;
}

LoadsSummary read_loads(const JsonNode& node, std::size_t robot_count) {
  const auto per_robot = [&](const JsonNode& list) {
    if (list.array_size() != robot_count)
      list.fail("must have one entry per robot (" + std::to_string(robot_count) + ")");
    return list;
  };
  const auto optional_vec3 = [](const JsonNode& n) {
    return n.value().is_null() ? std::nullopt : std::optional<Vec3>(n.vec3());
  };
  LoadsSummary l;
  const JsonNode points = per_robot(node.at("grip_points"));
  const JsonNode sources = per_robot(node.at("grip_point_sources"));
  for (std::size_t i = 0; i < robot_count; ++i) {
    l.grip_points.push_back(points.element(i).vec3());
    l.grip_point_sources.push_back(sources.element(i).string());
  }
  const JsonNode grasp = node.at("grasp");
  l.grasp_rank = static_cast<int>(whole_number(grasp.at("rank"), 0, 6));
  l.grasp_case = grasp.at("case").string();
  const JsonNode robots = per_robot(node.at("robots"));
  for (std::size_t i = 0; i < robot_count; ++i) {
    const JsonNode r = robots.element(i);
    RobotLoads loads;
    loads.peak_grip_force = r.at("peak_grip_force").non_negative();
    loads.peak_grip_force_time = r.at("peak_grip_force_time").non_negative();
    loads.peak_grip_moment = r.at("peak_grip_moment").non_negative();
    loads.peak_grip_moment_time = r.at("peak_grip_moment_time").non_negative();
    loads.final_grip_force = r.at("final_grip_force").vec3();
    loads.predicted_grip_force = optional_vec3(r.at("predicted_grip_force"));
    const JsonNode tolerance = r.at("steady_state_tolerance");
    if (tolerance.value().is_null() != !loads.predicted_grip_force)
      tolerance.fail("must be null exactly when predicted_grip_force is");
    if (loads.predicted_grip_force) loads.steady_state_tolerance = tolerance.positive();
    const JsonNode share = r.at("internal_share");
    loads.internal_share = share.non_negative();
    if (loads.internal_share > 1.0 + 1e-12) share.fail("must be a share from 0 to 1");
    l.robots.push_back(loads);
  }
  l.peak_internal_force = node.at("peak_internal_force").non_negative();
  l.peak_internal_force_time = node.at("peak_internal_force_time").non_negative();
  l.final_internal_force = node.at("final_internal_force").non_negative();
  l.steady_state = node.at("steady_state").string();
  return l;
}

ObstaclesSummary read_obstacles(const JsonNode& node, std::size_t robot_count, std::size_t obstacle_count) {
  ObstaclesSummary o;
  o.min_clearance = node.at("min_clearance").non_negative();
  o.min_clearance_time = node.at("min_clearance_time").non_negative();
  o.min_clearance_pair = read_pair(node.at("min_clearance_pair"), robot_count, obstacle_count);
  const JsonNode first = node.at("first_contact_time");
  const JsonNode first_pair = node.at("first_contact_pair");
  if (first.value().is_null() != first_pair.value().is_null())
    first_pair.fail("must be null exactly when first_contact_time is");
  if (!first.value().is_null()) {
    o.first_contact_time = first.non_negative();
    o.first_contact_pair = read_pair(first_pair, robot_count, obstacle_count);
  }
  o.contact_events = static_cast<long long>(whole_number(node.at("contact_events"), 0, 9e15));
  o.peak_normal_force = node.at("peak_normal_force").non_negative();
  o.peak_normal_force_time = node.at("peak_normal_force_time").non_negative();
  o.contact_impulse = node.at("contact_impulse").non_negative();
  o.ends_in_contact = node.at("ends_in_contact").boolean();
  const JsonNode outcome = node.at("outcome");
  o.outcome = outcome.string();
  if (o.outcome != "reached" && o.outcome != "blocked" && o.outcome != "moving")
    outcome.fail("must be \"reached\", \"blocked\" or \"moving\"");
  return o;
}

// The top-level `reference` of a moving target: waypoints at increasing times.
Reference read_reference(const JsonNode& node) {
  Reference r;
  const JsonNode interpolation = node.at("interpolation");
  r.interpolation = interpolation.string();
  if (r.interpolation != "linear" && r.interpolation != "step") interpolation.fail("must be \"linear\" or \"step\"");
  const JsonNode waypoints = node.at("waypoints");
  if (waypoints.array_size() == 0) waypoints.fail("must list at least one waypoint");
  for (std::size_t j = 0; j < waypoints.array_size(); ++j) {
    const JsonNode w = waypoints.element(j);
    Waypoint waypoint;
    const JsonNode time = w.at("time");
    waypoint.time = time.non_negative();
    if (j > 0 && !(waypoint.time > r.waypoints.back().time)) time.fail("must be later than the waypoint before");
    waypoint.position = w.at("position").vec3();
    if (const auto rotation = w.find("rotation")) waypoint.rotation = rotation->vec3();
    r.waypoints.push_back(waypoint);
  }
  return r;
}

// A geometry quaternion (not a frame column): the same rule as the frames'.
Eigen::Quaterniond geometry_quaternion(const JsonNode& node) {
  if (node.array_size() != 4) node.fail("must be a unit quaternion [x, y, z, w]");
  const Eigen::Quaterniond q(node.element(3).number(), node.element(0).number(), node.element(1).number(),
                             node.element(2).number());
  if (!(std::abs(q.norm() - 1.0) <= kQuaternionNormTolerance)) node.fail("must be a unit quaternion [x, y, z, w]");
  return q.normalized();
}

std::vector<Vec3> vec3_list(const JsonNode& node) {
  std::vector<Vec3> out;
  for (std::size_t k = 0; k < node.array_size(); ++k) out.push_back(node.element(k).vec3());
  return out;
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
    p.vertices = vec3_list(node.at("vertices"));
    const JsonNode triangles = node.at("triangles");
    for (std::size_t k = 0; k < triangles.array_size(); ++k) {
      const JsonNode tri = triangles.element(k);
      if (tri.array_size() != 3) tri.fail("must be 3 vertex indices");
      std::array<int, 3> t{};
      for (std::size_t c = 0; c < 3; ++c) {
        const JsonNode index = tri.element(c);
        if (p.vertices.empty()) index.fail("must be an index into vertices, which are empty");
        t[c] = static_cast<int>(whole_number(index, 0, static_cast<double>(p.vertices.size() - 1)));
      }
      p.triangles.push_back(t);
    }
  } else {
    type.fail("must be one of \"box\", \"sphere\", \"cylinder\", \"mesh\"");
  }
  p.position = node.at("position").vec3();
  p.orientation = geometry_quaternion(node.at("orientation"));
  return p;
}

TeamGeometry read_geometry(const JsonNode& geometry) {
  TeamGeometry g;
  g.payload_com = geometry.at("payload_com").vec3();
  g.robot_size = geometry.at("robot_size").positive();
  const JsonNode robots = geometry.at("robots");
  if (robots.array_size() == 0) robots.fail("must list at least one robot");
  for (std::size_t i = 0; i < robots.array_size(); ++i) {
    const JsonNode robot = robots.element(i);
    g.robot_positions.push_back(robot.at("position").vec3());
    const JsonNode grip = robot.at("grip");
    g.robot_grips.push_back(grip.value().is_null() ? std::nullopt : std::optional<Vec3>(grip.vec3()));
    const auto orientation = robot.find("orientation");
    g.robot_orientations.push_back(orientation ? geometry_quaternion(*orientation) : Eigen::Quaterniond::Identity());
  }
  const JsonNode parts = geometry.at("payload_parts");
  for (std::size_t i = 0; i < parts.array_size(); ++i) g.payload_parts.push_back(read_part(parts.element(i)));
  if (const auto limit = geometry.find("thrust_limit")) g.thrust_limit = limit->positive_vec3();
  if (const auto obstacles = geometry.find("obstacles")) {
    for (std::size_t k = 0; k < obstacles->array_size(); ++k) {
      const JsonNode o = obstacles->element(k);
      const JsonNode name = o.at("name");
      g.obstacles.push_back({name.string(), read_part(o)});
      if (!is_valid_run_name(g.obstacles.back().name)) name.fail(kRunNameRule);
    }
  }
  return g;
}

void read_frames(const JsonNode& frames, Trajectory& tr) {
  // 2^53: beyond it a double no longer holds every whole number.
  const auto count = static_cast<std::size_t>(whole_number(frames.at("count"), 1, 9007199254740992.0));
  const FramesContext context{frames, count, tr.robot_count(), tr.geometry.obstacles.size()};
  const bool rotation = tr.reference && std::any_of(tr.reference->waypoints.begin(), tr.reference->waypoints.end(),
                                                    [](const Waypoint& w) { return w.rotation.has_value(); });
  for (const auto& column : frame_columns()) {
    if ((column.written == Written::kWithEffects && !tr.summary.effects) ||
        (column.written == Written::kWithLoads && !tr.summary.loads) ||
        (column.written == Written::kWithObstacles && !tr.summary.obstacles) ||
        (column.written == Written::kWithReference && !tr.reference) ||
        (column.written == Written::kWithRotation && !rotation) ||
        (column.written == Written::kIfPresent && !frames.find(column.key)))
      continue;
    const JsonNode node = frames.at(column.key);
    if (node.array_size() != count)
      node.fail("must have frames.count = " + std::to_string(count) + " entries (has " +
                std::to_string(node.value().size()) + ")");
    column.read(node, context, tr);
  }
  for (std::size_t k = 1; k < count; ++k) {
    if (!(tr.t[k] > tr.t[k - 1])) frames.at("t").element(k).fail("must be later than the frame before");
  }
}

void read_summary(const JsonNode& summary, Trajectory& tr) {
  const JsonNode robot_count = summary.at("robot_count");
  if (robot_count.number() != static_cast<double>(tr.robot_count()))
    robot_count.fail("must equal the number of robots in geometry.robots (" + std::to_string(tr.robot_count()) + ")");
  summary.at("final_time").number();  // the site lists it from the file
  for (const auto& key : summary_keys()) key.read(summary.at(key.key), tr.summary);
  if (const auto effects = summary.find("effects")) tr.summary.effects = read_effects(*effects, tr.robot_count());
  if (const auto loads = summary.find("loads")) tr.summary.loads = read_loads(*loads, tr.robot_count());
  if (const auto obstacles = summary.find("obstacles")) {
    if (tr.geometry.obstacles.empty()) obstacles->fail("needs geometry.obstacles");
    tr.summary.obstacles = read_obstacles(*obstacles, tr.robot_count(), tr.geometry.obstacles.size());
  }
}

}  // namespace

TrajectoryDocument read_trajectory_document(const std::filesystem::path& file) {
  const std::string file_name = file.string();
  TrajectoryDocument doc;
  doc.header = read_json_file(file_name);
  const JsonNode root(doc.header, "", file_name);
  if (!doc.header.is_object()) root.fail("must be a JSON object (a cotransport trajectory)");
  const JsonNode format = root.at("format");
  if (!format.value().is_string() || format.value().get<std::string>() != kTrajectoryFormat)
    format.fail(std::string("must be \"") + kTrajectoryFormat + "\" (not a trajectory of this version)");

  Trajectory& tr = doc.trajectory;
  const JsonNode name = root.at("name");
  tr.name = name.string();
  if (!is_valid_run_name(tr.name)) name.fail(kRunNameRule);
  tr.title = root.at("title").string();
  if (const auto reference = root.find("reference")) {
    tr.reference = read_reference(*reference);
    tr.target = tr.reference->waypoints.back().position;
  } else {
    tr.target = root.at("scenario").at("target").vec3();
  }
  // The safety stage's clearance, for the clearance plot; the scenario reader
  // checked it when the run was made.
  if (const auto safety = root.at("scenario").find("safety"))
    if (const auto clearance = safety->find("clearance")) tr.safety_clearance = clearance->positive();
  tr.geometry = read_geometry(root.at("geometry"));
  read_summary(root.at("summary"), tr);
  read_frames(root.at("frames"), tr);
  doc.header.erase("frames");  // read into the trajectory; a second copy would double the memory
  return doc;
}

Trajectory read_trajectory_file(const std::filesystem::path& file) {
  return std::move(read_trajectory_document(file).trajectory);
}

}  // namespace cot
