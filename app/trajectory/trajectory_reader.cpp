#include "app/trajectory/trajectory_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/common/json_node.h"
#include "app/common/number_text.h"
#include "app/common/run_name.h"
#include "app/scenario/world.h"
#include "app/trajectory/frame_keys.h"
#include "app/trajectory/trajectory_json.h"

namespace cot {

using nlohmann::json;

namespace {

// The largest magnitude of a frame's number: well within a 32-bit float's.
constexpr double kMaxFrameValue = 1e30;

// One entry of a frame column, frames.<key>[frame] or
// frames.<key>[frame][robot], in the frame's element `entry` as read. Columns
// hold most of a file's numbers, so an entry is checked on its raw value;
// its key path is built only for an error.
class Cell {
 public:
  Cell(const json& value, const json& entry, const std::string& column_path, std::size_t frame,
       std::optional<std::size_t> robot, const std::string& file)
      : value_(value), entry_(entry), column_path_(column_path), frame_(frame), robot_(robot), file_(file) {}

  const json& value() const { return value_; }

  // A finite number: the cell itself, or its element `component`. Within
  // ±kMaxFrameValue too: the site packs frames as 32-bit floats, and one
  // beyond their range would reach the viewer as null.
  double number(std::optional<std::size_t> component = std::nullopt) const {
    const json& v = component ? value_[*component] : value_;
    if (v.is_number()) {
      const double x = v.get<double>();
      if (std::abs(x) <= kMaxFrameValue) return x;
      if (std::isfinite(x)) fail("must be within ±" + short_number_text(kMaxFrameValue), component);
    }
    fail("must be a finite number", component);
  }

  // An array of exactly `size` numbers.
  void expect_numbers(std::size_t size) const {
    if (!value_.is_array() || value_.size() != size) fail("must be an array of " + std::to_string(size) + " numbers");
  }

  [[noreturn]] void fail(const std::string& problem, std::optional<std::size_t> component = std::nullopt) const {
    const JsonNode entry(entry_, column_path_ + "[" + std::to_string(frame_) + "]", file_);
    const JsonNode cell = robot_ ? entry.element(*robot_) : entry;
    (component ? cell.element(*component) : cell).fail(problem);
  }

 private:
  const json& value_;
  const json& entry_;
  const std::string& column_path_;
  std::size_t frame_;
  std::optional<std::size_t> robot_;
  const std::string& file_;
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

// A point in the world (docs/scenario-format.md): within ±kWorldLimit.
Vec3 world_point(const Cell& cell) {
  const Vec3 p = vec3(cell);
  for (std::size_t c = 0; c < 3; ++c)
    if (std::abs(p[static_cast<Eigen::Index>(c)]) > kWorldLimit)
      cell.fail("must be within the world, ±" + short_number_text(kWorldLimit) + " m", c);
  return p;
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

// One frame's entry of a column, as parsed: `entry` is frames.<key>[frame].
struct FrameEntry {
  const json& entry;
  const std::string& column_path;  // "frames.<key>"
  std::size_t frame;
  std::size_t robots;  // in the geometry
  const std::string& file;
};

// How a column goes into a Trajectory: room for its frames, then each entry.
struct ColumnReader {
  std::function<void(Trajectory&, std::size_t frames)> reserve;
  std::function<void(const FrameEntry&, Trajectory&)> read;
};

// A column with one entry per frame, read into `member`.
template <class Element>
ColumnReader per_frame(std::vector<Element> Trajectory::*member, Element (*read)(const Cell&)) {
  return {[member](Trajectory& tr, std::size_t frames) { (tr.*member).reserve(frames); },
          [member, read](const FrameEntry& e, Trajectory& tr) {
            (tr.*member).push_back(read(Cell(e.entry, e.entry, e.column_path, e.frame, {}, e.file)));
          }};
}

// A column with, per frame, one entry per robot, read into `member`.
template <class Element>
ColumnReader per_robot(std::vector<std::vector<Element>> Trajectory::*member, Element (*read)(const Cell&)) {
  return {[member](Trajectory& tr, std::size_t frames) { (tr.*member).reserve(frames); },
          [member, read](const FrameEntry& e, Trajectory& tr) {
            if (!e.entry.is_array() || e.entry.size() != e.robots)
              JsonNode(e.entry, e.column_path + "[" + std::to_string(e.frame) + "]", e.file)
                  .fail("must have one entry per robot (" + std::to_string(e.robots) + ")");
            std::vector<Element>& robots = (tr.*member).emplace_back();
            robots.reserve(e.robots);
            for (std::size_t i = 0; i < e.robots; ++i)
              robots.push_back(read(Cell(e.entry[i], e.entry, e.column_path, e.frame, i, e.file)));
          }};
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

// The obstacle columns: their cells are objects, read through JsonNode
// (a run has few contacts; the key path comes for free).
ColumnReader clearance_pair_column() {
  return {[](Trajectory& tr, std::size_t frames) { tr.clearance_pair.reserve(frames); },
          [](const FrameEntry& e, Trajectory& tr) {
            const JsonNode cell(e.entry, e.column_path + "[" + std::to_string(e.frame) + "]", e.file);
            tr.clearance_pair.push_back(read_pair(cell, e.robots, tr.geometry.obstacles.size()));
          }};
}

ColumnReader contacts_column(std::vector<std::vector<ContactRecord>> Trajectory::*column) {
  return {[column](Trajectory& tr, std::size_t frames) { (tr.*column).reserve(frames); },
          [column](const FrameEntry& e, Trajectory& tr) {
            const JsonNode list(e.entry, e.column_path + "[" + std::to_string(e.frame) + "]", e.file);
            const double last_obstacle = static_cast<double>(tr.geometry.obstacles.size()) - 1.0;
            std::vector<ContactRecord>& contacts = (tr.*column).emplace_back();
            for (std::size_t c = 0; c < list.array_size(); ++c) {
              const JsonNode entry = list.element(c);
              entry.expect_object({"obstacle", "part", "point", "normal", "force"});
              ContactRecord r;
              r.obstacle = static_cast<int>(whole_number(entry.at("obstacle"), 0, last_obstacle));
              r.part = part_index(entry.at("part"), e.robots);
              r.point = entry.at("point").vec3_in(-kWorldLimit, kWorldLimit);
              r.normal = entry.at("normal").vec3();
              r.force = entry.at("force").non_negative();
              contacts.push_back(r);
            }
          }};
}

// Which files have a column: all, or only those whose summary has
// `effects` (robot effects in force) or `loads` (every run since loads), or
// `obstacles`; those with a top-level `reference`, or one of whose waypoints
// has a rotation; or those that happen to (robot torques: the scenario's
// actuation decides, which the reader does not interpret); or those with
// obstacles written since the column existed.
enum class Written {
  kAlways,
  kWithEffects,
  kWithLoads,
  kWithReference,
  kWithRotation,
  kWithObstacles,
  kIfPresent,
  kIfPresentWithObstacles
};

bool if_present(Written written) {
  return written == Written::kIfPresent || written == Written::kIfPresentWithObstacles;
}

struct FrameColumn {
  const char* key;
  ColumnReader read;
  Written written = Written::kAlways;
};

// Every column of `frames`, in the order written. A new column is one line.
const std::vector<FrameColumn>& frame_columns() {
  static const std::vector<FrameColumn> columns = {
      {"t", per_frame(&Trajectory::t, number)},
      {"payload_position", per_frame(&Trajectory::payload_position, world_point)},
      {"payload_orientation", per_frame(&Trajectory::payload_orientation, unit_quaternion)},
      {"payload_velocity", per_frame(&Trajectory::payload_velocity, vec3)},
      {"payload_angular_velocity", per_frame(&Trajectory::payload_angular_velocity, vec3)},
      {"robot_positions", per_robot(&Trajectory::robot_positions, world_point)},
      {"robot_forces", per_robot(&Trajectory::robot_forces, vec3)},
      {"robot_commanded_forces", per_robot(&Trajectory::robot_commanded_forces, vec3), Written::kWithEffects},
      {"robot_states", per_robot(&Trajectory::robot_states, small_whole<2>), Written::kWithEffects},
      {"robot_clipped", per_robot(&Trajectory::robot_clipped, small_whole<1>), Written::kWithEffects},
      {"lyapunov", per_frame(&Trajectory::lyapunov, number_or_null)},
      {"grip_forces", per_robot(&Trajectory::grip_forces, vec3), Written::kWithLoads},
      {"grip_moments", per_robot(&Trajectory::grip_moments, vec3), Written::kWithLoads},
      {"internal_force", per_frame(&Trajectory::internal_force, non_negative_number), Written::kWithLoads},
      {"reference_position", per_frame(&Trajectory::reference_position, world_point), Written::kWithReference},
      {"reference_rotation", per_frame(&Trajectory::reference_rotation, unit_quaternion), Written::kWithRotation},
      {"robot_torques", per_robot(&Trajectory::robot_torques, vec3), Written::kIfPresent},
      {"clearance", per_frame(&Trajectory::clearance, non_negative_number), Written::kWithObstacles},
      {"clearance_pair", clearance_pair_column(), Written::kWithObstacles},
      {"contacts", contacts_column(&Trajectory::contacts), Written::kWithObstacles},
      {"contacts_between", contacts_column(&Trajectory::contacts_between), Written::kIfPresentWithObstacles},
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
  if (node.find("clipped_share_x")) {
    Vec3 shares;
    for (int a = 0; a < 3; ++a) {
      const JsonNode share = node.at((std::string("clipped_share_") + char('x' + a)).c_str());
      shares[a] = share.non_negative();
      if (shares[a] > 1.0) share.fail("must be a share from 0 to 1");
    }
    e.axis_clipped_share = shares;
  }
  if (const auto most = node.find("most_clipped")) {
    MostClipped m;
    m.robot = static_cast<std::size_t>(whole_number(most->at("robot"), 0, static_cast<double>(robot_count - 1)));
    const JsonNode axis = most->at("axis");
    const std::string a = axis.string();
    if (a != "x" && a != "y" && a != "z") axis.fail("must be \"x\", \"y\" or \"z\"");
    m.axis = a[0] - 'x';
    const JsonNode share = most->at("share");
    m.share = share.non_negative();
    if (m.share > 1.0) share.fail("must be a share from 0 to 1");
    m.seconds = most->at("time").non_negative();
    e.most_clipped = m;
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
    if (const auto norm_std = noise->find("error_norm_std")) n.error_norm_std = norm_std->non_negative();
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
  if (const auto count = node.find("contact_episodes")) {
    o.contact_episodes = static_cast<long long>(whole_number(*count, 0, 9e15));
    const JsonNode episodes = node.at("episodes");
    for (std::size_t k = 0; k < episodes.array_size(); ++k) {
      const JsonNode e = episodes.element(k);
      e.expect_object({"obstacle", "part", "start", "duration", "impulse", "mean_force"});
      ContactEpisode episode;
      episode.pair = {static_cast<int>(whole_number(e.at("obstacle"), 0, static_cast<double>(obstacle_count) - 1)),
                      part_index(e.at("part"), robot_count)};
      episode.start = e.at("start").non_negative();
      episode.duration = e.at("duration").positive();
      episode.impulse = e.at("impulse").non_negative();
      episode.mean_force = e.at("mean_force").non_negative();
      o.episodes.push_back(episode);
    }
  }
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
  for (std::size_t k = 0; k < node.array_size(); ++k) out.push_back(node.element(k).vec3_in(-kWorldLimit, kWorldLimit));
  return out;
}

// A payload part or an obstacle: its kind under "type", the kind's shape
// keys and the pose. Every length and coordinate within the world
// (±kWorldLimit), so that what the viewer is given it can draw.
PayloadPart read_part(const JsonNode& node) {
  PayloadPart p;
  const JsonNode type = node.at("type");
  const std::string kind = type.string();
  if (kind == "box") {
    p.kind = PayloadPart::Kind::kBox;
    p.size = node.at("size").positive_vec3_at_most(kWorldLimit);
  } else if (kind == "sphere") {
    p.kind = PayloadPart::Kind::kSphere;
    p.radius = node.at("radius").positive_at_most(kWorldLimit);
  } else if (kind == "cylinder") {
    p.kind = PayloadPart::Kind::kCylinder;
    p.radius = node.at("radius").positive_at_most(kWorldLimit);
    p.length = node.at("length").positive_at_most(kWorldLimit);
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
  p.position = node.at("position").vec3_in(-kWorldLimit, kWorldLimit);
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

void read_summary(const JsonNode& summary, Trajectory& tr) {
  const JsonNode robot_count = summary.at("robot_count");
  if (robot_count.number() != static_cast<double>(tr.robot_count()))
    robot_count.fail("must equal the number of robots in geometry.robots (" + std::to_string(tr.robot_count()) + ")");
  summary.at("final_time").number();  // the site lists it from the file
  for (const auto& key : summary_keys()) key.read(summary.at(key.key), tr.summary);
  if (const auto codes = summary.find("warning_codes")) {
    if (codes->array_size() != tr.summary.warnings.size())
      codes->fail("must have one code per entry of summary.warnings (" + std::to_string(tr.summary.warnings.size()) +
                  ")");
    for (std::size_t i = 0; i < codes->array_size(); ++i)
      tr.summary.warning_codes.push_back(codes->element(i).string());
  }
  if (const auto effects = summary.find("effects")) tr.summary.effects = read_effects(*effects, tr.robot_count());
  if (const auto loads = summary.find("loads")) tr.summary.loads = read_loads(*loads, tr.robot_count());
  const auto obstacles = summary.find("obstacles");
  if (obstacles.has_value() != !tr.geometry.obstacles.empty())
    (obstacles ? *obstacles : summary)
        .fail(obstacles ? "must be left out exactly when geometry.obstacles is"
                        : "must have \"obstacles\" exactly when geometry has obstacles");
  if (obstacles) tr.summary.obstacles = read_obstacles(*obstacles, tr.robot_count(), tr.geometry.obstacles.size());
  const auto optional_number = [](const JsonNode& n) {
    return n.value().is_null() ? std::nullopt : std::optional<double>(n.number());
  };
  if (const auto tracking = summary.find("tracking")) {
    TrackingSummary t;
    t.moving_time = tracking->at("moving_time").non_negative();
    t.error_mean = tracking->at("error_mean").non_negative();
    t.error_max = tracking->at("error_max").non_negative();
    t.error_max_time = tracking->at("error_max_time").non_negative();
    t.lag = tracking->at("lag").number();
    t.lag_time = tracking->at("lag_time").non_negative();
    t.speed = tracking->at("speed").non_negative();
    t.predicted_lag = optional_number(tracking->at("predicted_lag"));
    tr.summary.tracking = t;
  }
  if (const auto attitude = summary.find("attitude")) {
    AttitudeSummary a;
    a.final_error = attitude->at("final_error").non_negative();
    a.predicted_final_error = optional_number(attitude->at("predicted_final_error"));
    tr.summary.attitude = a;
  }
}

// The header: every key but "frames", checked and read into `tr`; it
// says how to read the frames (the robots, and which columns there are).
void read_header(const json& header, const std::string& file, Trajectory& tr) {
  const JsonNode root(header, "", file);
  if (!header.is_object()) root.fail("must be a JSON object (a cotransport trajectory)");
  const JsonNode format = root.at("format");
  if (!format.value().is_string() || format.value().get<std::string>() != kTrajectoryFormat)
    format.fail(std::string("must be \"") + kTrajectoryFormat + "\" (not a trajectory of this version)");
  const JsonNode name = root.at("name");
  tr.name = name.string();
  if (!is_valid_run_name(tr.name)) name.fail(kRunNameRule);
  const JsonNode title = root.at("title");
  tr.title = title.string();
  if (tr.title.size() > kMaxTitleBytes) title.fail(kTitleRule);
  if (const auto reference = root.find("reference")) {
    tr.reference = read_reference(*reference);
    tr.target = tr.reference->waypoints.back().position;
  } else {
    tr.target = root.at("scenario").at("target").vec3();
  }
  // The safety stage's clearance, for the clearance plot; the scenario reader checked it when the run was made.
  if (const auto safety = root.at("scenario").find("safety"))
    if (const auto clearance = safety->find("clearance")) tr.safety_clearance = clearance->positive();
  tr.geometry = read_geometry(root.at("geometry"));
  read_summary(root.at("summary"), tr);
}

// Whether the header is whole in `document`, read as far as the frames.
bool has_header(const json& document) {
  for (const char* key : {"format", "name", "title", "scenario", "geometry", "summary"})
    if (!document.contains(key)) return false;
  // A moving target's file has its `reference` too, which says which
  // columns there are (cotransport writes it after the title).
  const json& scenario = document["scenario"];
  const bool moving = scenario.is_object() && scenario.contains("target") && scenario["target"].is_object();
  return !moving || document.contains("reference");
}

// Reads the frame columns entry by entry as the parser meets them, so that
// a file costs its Trajectory and its header, not a document of it all
// (about 20 bytes of memory per byte of numbers). Files cotransport writes
// have their frames last, after the header that says how to read them:
// one reading. A file with its frames first is read twice, the first time
// for the header alone.
class FrameStream : public ArrayStream {
 public:
  FrameStream(const std::string& file, Trajectory& tr) : file_(file), tr_(tr) {}

  bool header_read() const { return header_read_; }
  bool skipped() const { return skipped_; }
  void start_second_reading() {
    header_read_ = true;
    second_reading_ = true;
    skipped_ = false;
    sizes_.clear();
  }

  bool streams(const json& document, const std::string& section, const std::string& key) override {
    if (section != "frames") {
      // Read once already: the second reading keeps only the frames.
      column_ = nullptr;
      return second_reading_;
    }
    if (!header_read_ && !skipped_) {
      if (has_header(document))
        read_header(document, file_, tr_);
      else
        skipped_ = true;
      header_read_ = !skipped_;
    }
    column_ = nullptr;
    if (header_read_) {
      for (const auto& column : frame_columns())
        if (key == column.key && expected(column)) column_ = &column;
      column_path_ = "frames." + key;
      if (column_) column_->read.reserve(tr_, expected_frames(document));
    }
    return true;  // frame columns are never kept in the document; others are not read
  }

  void element(const std::string& key, std::size_t index, json&& value) override {
    sizes_[key] = index + 1;
    if (column_) column_->read.read(FrameEntry{value, column_path_, index, tr_.robot_count(), file_}, tr_);
  }

  // The checks that need every column: frames.count, each column's length
  // and t increasing.
  void finish(const JsonNode& frames) const {
    // 2^53: beyond it a double no longer holds every whole number.
    const auto count = static_cast<std::size_t>(whole_number(frames.at("count"), 1, 9007199254740992.0));
    for (const auto& column : frame_columns()) {
      if (!expected(column) || (if_present(column.written) && !frames.find(column.key))) continue;
      const JsonNode node = frames.at(column.key);
      node.array_size();  // must be an array
      const auto size = sizes_.find(column.key);
      const std::size_t entries = size == sizes_.end() ? 0 : size->second;
      if (entries != count)
        node.fail("must have frames.count = " + std::to_string(count) + " entries (has " + std::to_string(entries) +
                  ")");
    }
    for (std::size_t k = 1; k < count; ++k) {
      if (!(tr_.t[k] > tr_.t[k - 1]))
        JsonNode(json(tr_.t[k]), "frames.t[" + std::to_string(k) + "]", file_)
            .fail("must be later than the frame before");
    }
  }

 private:
  // kIfPresent columns are read where they appear, and checked only then.
  bool expected(const FrameColumn& column) const {
    const bool rotation = tr_.reference && std::any_of(tr_.reference->waypoints.begin(), tr_.reference->waypoints.end(),
                                                       [](const Waypoint& w) { return w.rotation.has_value(); });
    return !(column.written == Written::kWithEffects && !tr_.summary.effects) &&
           !(column.written == Written::kWithLoads && !tr_.summary.loads) &&
           !(column.written == Written::kWithReference && !tr_.reference) &&
           !(column.written == Written::kWithRotation && !rotation) &&
           !((column.written == Written::kWithObstacles || column.written == Written::kIfPresentWithObstacles) &&
             !tr_.summary.obstacles);
  }

  // frames.count where it comes first and is a count, to make room once; at
  // most the frames the file could hold (every frame has 15 + 6 N numbers,
  // each of at least two bytes), so that a false count costs no more than
  // the frames would.
  std::size_t expected_frames(const json& document) const {
    const auto frames = document.find("frames");
    if (frames == document.end() || !frames->is_object()) return 0;
    const auto count = frames->find("count");
    if (count == frames->end() || !count->is_number_unsigned()) return 0;
    std::error_code error;
    const std::uintmax_t bytes = std::filesystem::file_size(file_, error);
    const std::uintmax_t most = bytes / (2 * (15 + 6 * tr_.robot_count()));
    return error ? 0 : static_cast<std::size_t>(std::min<std::uintmax_t>(count->get<std::uint64_t>(), most));
  }

  const std::string& file_;
  Trajectory& tr_;
  bool header_read_ = false;
  bool skipped_ = false;  // frames came before the header: not read
  bool second_reading_ = false;
  const FrameColumn* column_ = nullptr;  // the column being read, or null for one not read
  std::string column_path_;
  std::map<std::string, std::size_t> sizes_;  // entries per frames array
};

}  // namespace

TrajectoryDocument read_trajectory_document(const std::filesystem::path& file) {
  const std::string file_name = file.string();
  TrajectoryDocument doc;
  FrameStream frames(file_name, doc.trajectory);
  doc.header = read_json_file(file_name, frames);
  if (!frames.header_read()) {
    // The frames came before the header that says how to read them (or
    // there were none): the header now, the frames in a second reading.
    read_header(doc.header, file_name, doc.trajectory);
    if (frames.skipped()) {
      frames.start_second_reading();
      read_json_file(file_name, frames);
    }
  }
  frames.finish(JsonNode(doc.header, "", file_name).at("frames"));
  // A file with obstacles written before frames.contacts_between: none between frames.
  Trajectory& tr = doc.trajectory;
  if (tr.summary.obstacles) tr.contacts_between.resize(tr.frame_count());
  doc.header.erase("frames");  // only the count is left of it: the columns were read into the trajectory
  return doc;
}

std::vector<std::string> read_frame_keys() {
  std::vector<std::string> keys;
  for (const FrameColumn& column : frame_columns()) keys.emplace_back(column.key);
  return keys;
}

Trajectory read_trajectory_file(const std::filesystem::path& file) {
  return std::move(read_trajectory_document(file).trajectory);
}

}  // namespace cot
