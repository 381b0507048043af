#include "app/scenario/scenario_file.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "app/common/json_node.h"
#include "app/common/number_text.h"
#include "app/common/run_name.h"
#include "app/scenario/mass_properties.h"
#include "app/scenario/obj_mesh.h"
#include "app/scenario/payload_surface.h"
#include "app/scenario/world.h"
#include "controllers/registry.h"

namespace cot {

using nlohmann::json;
using nlohmann::ordered_json;

namespace {

// Trajectory storage above this many numbers would not fit comfortably in
// memory (8 bytes each) nor in a JSON file (≈10 bytes each): ~1 GB.
constexpr double kMaxRecordedValues = 1e8;

// Ranges of what a scenario may give (docs/scenario-format.md, "Limits").
// They keep every derived quantity (inertia m·r², V, forces) far from
// overflow, and refuse here, naming the key, what would otherwise fail deep
// in physics with no key.
constexpr double kMinMass = 1e-6, kMaxMass = 1e9;      // kg
constexpr double kMinLength = 1e-6, kMaxLength = 1e4;  // m: sizes, radii, positions in the payload frame
constexpr double kMaxWorldCoordinate = kWorldLimit;    // m: payload.position, target
constexpr double kMaxAngle = 1e3;                      // rad: orientations
constexpr double kMaxSpeed = 1e4;                      // m/s
constexpr double kMaxAngularSpeed = 1e3;               // rad/s
constexpr double kMaxGain = 1e9;                       // kp (N/m), kd (N·s/m)
constexpr double kMaxInertiaEntry = 1e20;              // kg·m²
// Bullet clamps a contact's combined friction to 10.
constexpr double kMaxFriction = 10.0;
constexpr double kMinMeshScale = 1e-6, kMaxMeshScale = 1e6;
// Frame times are written to 1 ns; a microsecond step keeps frames apart.
constexpr double kMinTimestep = 1e-6;  // s
constexpr double kMaxDuration = 1e6;   // s
constexpr double kMaxSteps = 1e8;
// Robot effects (docs/scenario-format.md, "Limits"): like the ranges above,
// wide for any robot, and far enough from overflow that a force, a drawn
// sensing error or an inertia never leaves double range.
constexpr double kMaxThrust = 1e9;               // N, along each robot axis
constexpr double kMaxPositionNoise = 1e4;        // m: within the team's own size limit
constexpr double kMaxVelocityNoise = kMaxSpeed;  // m/s
// Counts that every step or every written file pays for: a tour of 10⁶
// waypoints took 2 GB and wrote 300 MB for 500 steps; each obstacle is a
// distance bound per body part at every frame.
constexpr std::size_t kMaxWaypoints = 10000;
constexpr std::size_t kMaxObstacles = 1000;

// An array of at most `most` elements, checked before any is read.
void check_count(const JsonNode& list, std::size_t most, const char* what) {
  if (list.array_size() > most)
    list.fail("lists " + std::to_string(list.array_size()) + " " + what + ", more than " + std::to_string(most));
}

// An optional vector whose elements lie within ±`max_abs`; zero when absent.
Vec3 optional_vec3(const JsonNode& parent, const char* key, double max_abs) {
  const auto node = parent.find(key);
  return node ? node->vec3_in(-max_abs, max_abs) : Vec3::Zero();
}

class Loader {
 public:
  explicit Loader(std::filesystem::path source) : source_(std::move(source)), file_(source_.string()) {}

  Scenario load(const json& document) {
    const JsonNode root(document, "", file_);
    root.expect_object({"format", "name", "title", "payload", "robot", "robots", "controller", "target", "simulation",
                        "faults", "expect", "obstacles", "contact", "safety"});
    Scenario s;
    s.source = source_;
    const JsonNode format = root.at("format");
    if (format.string() != kScenarioFormat) format.fail(std::string("must be \"") + kScenarioFormat + "\"");
    s.name = parse_name(root.at("name"));
    s.title = s.name;
    if (auto title = root.find("title")) {
      s.title = title->string();
      if (s.title.size() > kMaxTitleBytes) title->fail(kTitleRule);
    }

    const JsonNode robot = root.at("robot");
    robot.expect_object({"mass", "size", "inertia", "thrust_limit", "actuation", "torque_limit", "sensing"});
    s.robot_mass = robot.at("mass").number_in(kMinMass, kMaxMass);
    s.robot_size = robot.at("size").number_in(kMinLength, kMaxLength);
    if (auto inertia = robot.find("inertia")) s.robot_inertia = parse_robot_inertia(*inertia);
    if (auto limit = robot.find("thrust_limit")) s.thrust_limit = limit->positive_vec3_at_most(kMaxThrust);
    if (auto actuation = robot.find("actuation")) {
      const std::string a = actuation->string();
      if (a == "wrench")
        s.actuation = Actuation::kWrench;
      else if (a != "force")
        actuation->fail("must be \"force\" or \"wrench\"");
    }
    if (auto limit = robot.find("torque_limit")) {
      if (s.actuation != Actuation::kWrench)
        limit->fail("needs robot.actuation \"wrench\": a robot that only pushes makes no torque to limit");
      s.torque_limit = limit->positive_vec3();
    }

    const JsonNode robots = root.at("robots");
    s.payload = parse_payload(root.at("payload"));
    if (robots.value().is_object()) {
      s.robots = parse_surface_robots(robots, s);
    } else {
      if (robots.array_size() == 0) robots.fail("must list at least one robot");
      for (std::size_t i = 0; i < robots.array_size(); ++i) {
        const JsonNode r = robots.element(i);
        r.expect_object({"position", "grip", "orientation"});
        RobotSpec spec;
        spec.position = r.at("position").vec3_in(-kMaxLength, kMaxLength);
        if (auto grip = r.find("grip")) spec.grip = grip->vec3_in(-kMaxLength, kMaxLength);
        if (auto orientation = r.find("orientation")) spec.orientation = orientation->vec3_in(-kMaxAngle, kMaxAngle);
        s.robots.push_back(spec);
      }
    }

    const JsonNode controller = root.at("controller");
    s.controller = parse_controller(controller, s.actuation);
    s.simulation = parse_simulation(root.at("simulation"), s.robots.size());
    parse_target(root.at("target"), s.simulation.timestep, &s);
    // Rates and delays are checked against the timestep, so after it.
    if (auto rate = controller.find("rate")) {
      s.control_rate = rate->positive();
      whole_steps(*rate, 1.0 / *s.control_rate, s.simulation, 1, "its period 1/rate");
    }
    if (auto sensing = robot.find("sensing")) s.sensing = parse_sensing(*sensing, s.simulation);
    if (auto faults = root.find("faults")) s.faults = parse_faults(*faults, s.robots.size());
    if (auto expect = root.find("expect")) s.expect = parse_expect(*expect);
    if (auto obstacles = root.find("obstacles")) s.obstacles = parse_obstacles(*obstacles);
    if (auto contact = root.find("contact")) s.contact = parse_contact(*contact);
    if (s.expect && s.expect->outcome && s.obstacles.empty())
      root.at("expect").at("outcome").fail("needs obstacles: only a run with obstacles has an outcome");
    if (auto safety = root.find("safety")) {
      if (!s.sensing_range())
        safety->fail("needs robot.sensing.range: the stage keeps the robot clear of the obstacle points it senses");
      s.safety = parse_safety(*safety, s.robot_mass);
    }
    check_team_inertia(s, robots);
    return s;
  }

 private:
  // `robots: {"surface": {"count": N, "seed": S}}`: N robots drawn by area
  // on the payload's surface from the stream Random({S}), placed as a
  // campaign's `random.robots: {"surface": true}` places them (the same
  // sampler), so a large team needs no list written out.
  static std::vector<RobotSpec> parse_surface_robots(const JsonNode& node, const Scenario& s) {
    node.expect_object({"surface"});
    const JsonNode surface = node.at("surface");
    surface.expect_object({"count", "seed"});
    const JsonNode count = surface.at("count");
    const double n = count.number_in(1.0, static_cast<double>(kMaxSurfaceRobots));
    if (n != std::floor(n)) count.fail("must be a whole number of robots");
    Random random({surface.find("seed") ? surface.at("seed").unsigned_integer() : 0});
    try {
      return place_robots_on_surface(SurfaceSampler(s.payload.shape), static_cast<std::size_t>(n), s.robot_size,
                                     random);
    } catch (const std::runtime_error& e) {
      surface.fail(e.what());
    }
  }

  static std::string parse_name(const JsonNode& node) {
    // The name becomes file names: the one rule every command holds them to.
    const std::string name = node.string();
    if (!is_valid_run_name(name)) node.fail(kRunNameRule);
    return name;
  }

  // Keys within their ranges can still combine into a team whose inertia
  // the integrator cannot use (robots far out on a tiny payload): say so
  // here, where a key can be named.
  static void check_team_inertia(const Scenario& s, const JsonNode& robots) {
    if (auto problem = inertia_problem(compute_mass_properties(s).system.inertia))
      robots.fail("with robot.mass and the payload, these robot positions give a team inertia about C that " +
                  *problem);
  }

  PayloadSpec parse_payload(const JsonNode& node) {
    node.expect_object({"shape", "mass", "inertia", "position", "orientation", "velocity", "angular_velocity"});
    PayloadSpec p;
    const JsonNode mass = node.at("mass");
    p.mass = mass.number_in(kMinMass, kMaxMass);
    p.shape = parse_shape(node.at("shape"), p.mass, mass);
    if (auto inertia = node.find("inertia")) p.inertia = parse_inertia(*inertia);
    p.position = node.at("position").vec3_in(-kMaxWorldCoordinate, kMaxWorldCoordinate);
    p.orientation = optional_vec3(node, "orientation", kMaxAngle);
    p.velocity = optional_vec3(node, "velocity", kMaxSpeed);
    p.angular_velocity = optional_vec3(node, "angular_velocity", kMaxAngularSpeed);
    return p;
  }

  // `mass` is what this shape weighs; `mass_node` is where that came from,
  // for the message when compound part masses do not add up to it.
  Shape parse_shape(const JsonNode& node, double mass, const JsonNode& mass_node) {
    if (!node.value().is_object()) node.fail("must be an object");
    const JsonNode type_node = node.at("type");
    const std::string type = type_node.string();
    if (type == "box") {
      node.expect_object({"type", "size"});
      return BoxShape{node.at("size").vec3_in(kMinLength, kMaxLength)};
    }
    if (type == "sphere") {
      node.expect_object({"type", "radius"});
      return SphereShape{node.at("radius").number_in(kMinLength, kMaxLength)};
    }
    if (type == "cylinder") {
      node.expect_object({"type", "radius", "length", "axis"});
      CylinderShape c{node.at("radius").number_in(kMinLength, kMaxLength),
                      node.at("length").number_in(kMinLength, kMaxLength), 2};
      if (auto axis = node.find("axis")) {
        const std::string a = axis->string();
        if (a != "x" && a != "y" && a != "z") axis->fail("must be \"x\", \"y\" or \"z\"");
        c.axis = a[0] - 'x';
      }
      return c;
    }
    if (type == "mesh") {
      node.expect_object({"type", "file", "scale"});
      return parse_mesh(node);
    }
    if (type == "compound") {
      node.expect_object({"type", "parts"});
      return parse_compound(node.at("parts"), mass, mass_node);
    }
    type_node.fail("must be one of \"box\", \"sphere\", \"cylinder\", \"mesh\", \"compound\"");
  }

  MeshShape parse_mesh(const JsonNode& node) {
    MeshShape m;
    const JsonNode file = node.at("file");
    m.file = file.string();
    if (auto scale = node.find("scale"))
      m.scale = scale->value().is_number() ? Vec3::Constant(scale->number_in(kMinMeshScale, kMaxMeshScale))
                                           : scale->vec3_in(kMinMeshScale, kMaxMeshScale);
    const auto resolved = source_.parent_path() / m.file;
    try {
      m.mesh = read_obj(resolved);
    } catch (const std::runtime_error& e) {
      file.fail(std::string("cannot load mesh: ") + e.what());
    }
    if (auto problem = closed_surface_problem(m.mesh))
      file.fail("mesh " + resolved.string() + " is not a closed surface: " + *problem);
    for (auto& v : m.mesh.vertices) {
      v = v.cwiseProduct(m.scale);
      if (!(v.cwiseAbs().maxCoeff() <= kMaxLength))
        file.fail("mesh " + resolved.string() + " has a vertex coordinate beyond ±" + short_number_text(kMaxLength) +
                  " m once scaled");
    }
    const double v = mesh_moments(m.mesh).volume;
    // Faces wound clockwise from outside give a negative volume: flip them.
    if (v < 0.0) flip_orientation(&m.mesh);
    const Eigen::AlignedBox3d bounds = [&] {
      Eigen::AlignedBox3d b;
      for (const auto& p : m.mesh.vertices) b.extend(p);
      return b;
    }();
    if (std::abs(v) <= 1e-9 * bounds.volume()) file.fail("mesh " + resolved.string() + " encloses no volume");
    if (auto problem = pieces_problem(m.mesh)) file.fail("mesh " + resolved.string() + ": " + *problem);
    if (auto problem = inertia_problem(primitive_mass(m, 1.0).inertia))
      file.fail("mesh " + resolved.string() + " gives an inertia that " + *problem);
    return m;
  }

  CompoundShape parse_compound(const JsonNode& parts, double mass, const JsonNode& mass_node) {
    if (parts.array_size() == 0) parts.fail("must list at least one part");
    CompoundShape c;
    std::size_t with_mass = 0;
    double mass_sum = 0.0;
    for (std::size_t i = 0; i < parts.array_size(); ++i) {
      const JsonNode part = parts.element(i);
      part.expect_object({"shape", "position", "orientation", "mass"});
      if (auto m = part.find("mass")) {
        ++with_mass;
        mass_sum += m->number_in(kMinMass, kMaxMass);
      }
    }
    if (with_mass != 0 && with_mass != parts.array_size())
      parts.fail("give a mass for every part or for none (" + std::to_string(with_mass) + " of " +
                 std::to_string(parts.array_size()) + " have one)");
    if (with_mass != 0 && std::isnan(mass))
      parts.fail("a nested compound can give part masses only when its own part gives a mass");
    if (with_mass != 0 && std::abs(mass_sum - mass) > 1e-9 * mass)
      parts.fail("part masses add up to " + json(mass_sum).dump() + " but " + mass_node.path() + " is " +
                 json(mass).dump());
    for (std::size_t i = 0; i < parts.array_size(); ++i) {
      const JsonNode part = parts.element(i);
      CompoundPart p;
      p.position = part.at("position").vec3_in(-kMaxLength, kMaxLength);
      p.orientation = optional_vec3(part, "orientation", kMaxAngle);
      const auto given_mass = part.find("mass");
      if (given_mass) p.mass = given_mass->number();
      // NaN: a part without a mass gets a share by volume, not known while parsing.
      p.shape =
          parse_shape(part.at("shape"), given_mass ? *p.mass : std::nan(""), given_mass ? *given_mass : mass_node);
      c.parts.push_back(std::move(p));
    }
    return c;
  }

  static Mat3 parse_inertia(const JsonNode& node) {
    Mat3 I = Mat3::Zero();
    const std::size_t n = node.array_size();
    if (n == 3 && node.element(0).value().is_number()) {
      I = node.vec3_in(-kMaxInertiaEntry, kMaxInertiaEntry).asDiagonal();
    } else if (n == 3) {
      for (int r = 0; r < 3; ++r) I.row(r) = node.element(r).vec3_in(-kMaxInertiaEntry, kMaxInertiaEntry).transpose();
    } else {
      node.fail("must be [Ixx, Iyy, Izz] or a 3x3 array");
    }
    if (auto problem = inertia_problem(I))
      node.fail("must be a symmetric positive definite inertia, but it " + *problem);
    return I;
  }

  controllers::ControllerConfig parse_controller(const JsonNode& node, Actuation actuation) const {
    if (!node.value().is_object()) node.fail("must be an object");
    const JsonNode type_node = node.at("type");
    const controllers::ControllerType* type = controllers::find_controller_type(type_node.string());
    if (!type) type_node.fail("must be " + controllers::controller_type_names());
    std::vector<std::string> keys = {"type"};
    keys.insert(keys.end(), type->gains.begin(), type->gains.end());
    keys.emplace_back("rate");
    if (type->name == "plugin") keys.insert(keys.end(), {"library", "params"});
    node.expect_object(keys);
    controllers::ControllerConfig config;
    config.type = std::string(type->name);
    for (std::string_view gain : type->gains)
      config.gains.emplace_back(gain, node.at(std::string(gain).c_str()).positive_at_most(kMaxGain));
    if (type->needs_wrench && actuation != Actuation::kWrench)
      type_node.fail("needs robot.actuation \"wrench\": the law returns torques, and these robots only push");
    if (config.type == "plugin") {
      const JsonNode library = node.at("library");
      config.library = library.string();
      if (config.library.empty()) library.fail("must name a shared library");
      config.library_path = library_path(library);
      const JsonNode params = node.at("params");
      if (!params.value().is_object()) params.fail("must be an object");
      // Keys sorted, no spaces: what the plug-in's create() receives.
      config.params = params.value().dump();
    }
    return config;
  }

  // Resolved against the scenario's folder, as meshes are, and always with a
  // slash ("./libctl.so"): dlopen searches LD_LIBRARY_PATH and the system for
  // a bare name. A FIFO or a folder would block or fail dlopen mid-command,
  // so it must be a regular file now, before anything runs.
  std::string library_path(const JsonNode& library) const {
    const std::filesystem::path folder = source_.parent_path().empty() ? "." : source_.parent_path();
    const std::string path = (folder / library.string()).string();
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (!std::filesystem::exists(status)) library.fail("library " + path + " does not exist");
    if (!std::filesystem::is_regular_file(status)) library.fail("library " + path + " is not a regular file");
    return path;
  }

  // `[x, y, z]`, or `{"waypoints": [...], "interpolation": ...}`: then
  // `target` is the last waypoint's position. Waypoints closer than one
  // physics step would ask for a target velocity the steps cannot follow
  // (1e-300 s apart: infinite), so they are refused.
  static void parse_target(const JsonNode& node, double timestep, Scenario* s) {
    if (node.value().is_array()) {
      s->target = node.vec3_in(-kMaxWorldCoordinate, kMaxWorldCoordinate);
      return;
    }
    if (!node.value().is_object())
      node.fail("must be [x, y, z] or {\"waypoints\": [...], \"interpolation\": \"linear\" or \"step\"}");
    node.expect_object({"waypoints", "interpolation"});
    Interpolation interpolation = Interpolation::kLinear;
    if (auto kind = node.find("interpolation")) {
      const std::string k = kind->string();
      if (k == "step")
        interpolation = Interpolation::kStep;
      else if (k != "linear")
        kind->fail("must be \"linear\" or \"step\"");
    }
    const JsonNode list = node.at("waypoints");
    if (list.array_size() == 0) list.fail("must list at least one waypoint");
    check_count(list, kMaxWaypoints, "waypoints");
    std::vector<Waypoint> waypoints;
    for (std::size_t i = 0; i < list.array_size(); ++i) {
      const JsonNode w = list.element(i);
      w.expect_object({"time", "position", "rotation"});
      Waypoint waypoint;
      const JsonNode time = w.at("time");
      waypoint.time = time.number_in(0.0, kMaxDuration);
      if (!waypoints.empty() && !(waypoint.time > waypoints.back().time))
        time.fail("must be later than the previous waypoint's time (" + json(waypoints.back().time).dump() +
                  "): waypoint times increase strictly");
      // Within 1e-9 relative, as whole_steps: 0.3 − 0.2 is 0.1 less a rounding.
      if (!waypoints.empty() && waypoint.time - waypoints.back().time < timestep * (1.0 - 1e-9))
        time.fail("must be at least simulation.timestep (" + json(timestep).dump() +
                  " s) after the previous waypoint's time (" + json(waypoints.back().time).dump() + ")");
      waypoint.position = w.at("position").vec3_in(-kMaxWorldCoordinate, kMaxWorldCoordinate);
      if (auto rotation = w.find("rotation")) waypoint.rotation = rotation->vec3_in(-kMaxAngle, kMaxAngle);
      waypoints.push_back(waypoint);
    }
    s->target = waypoints.back().position;
    s->path = ReferencePath(std::move(waypoints), interpolation);
  }

  static RobotInertia parse_robot_inertia(const JsonNode& node) {
    if (node.value().is_string()) {
      const std::string kind = node.string();
      if (kind == "point") return {RobotInertia::Kind::kPoint, Vec3::Zero()};
      if (kind == "cube") return {RobotInertia::Kind::kCube, Vec3::Zero()};
      node.fail("must be \"point\", \"cube\" or [Ixx, Iyy, Izz]");
    }
    if (!node.value().is_array()) node.fail("must be \"point\", \"cube\" or [Ixx, Iyy, Izz]");
    const Vec3 moments = node.positive_vec3_at_most(kMaxInertiaEntry);
    // Any real body has I1 + I2 >= I3 for its principal moments.
    if (moments.sum() - moments.maxCoeff() < moments.maxCoeff() * (1.0 - 1e-9))
      node.fail("is not a physical inertia: principal moments violate I1 + I2 >= I3");
    return {RobotInertia::Kind::kMoments, moments};
  }

  // `seconds` must be a whole number of physics steps, within 1e-9
  // relative (the loop counts steps, never adds times), from `fewest` to the
  // run's steps: a period of 0 steps would divide by zero, and a period or a
  // delay longer than the run would only cost memory and overflow counts.
  static void whole_steps(const JsonNode& node, double seconds, const SimulationSpec& simulation, long long fewest,
                          const char* what) {
    const double steps = seconds / simulation.timestep;
    const double run = static_cast<double>(step_count(simulation));
    const std::string in_steps = " (" + json(seconds).dump() + " s is " + json(steps).dump() +
                                 " steps of simulation.timestep " + json(simulation.timestep).dump() + " s";
    if (!(steps <= run * (1.0 + 1e-9)))
      node.fail(std::string("must make ") + what + " at most the run" + in_steps + "; the run is " + json(run).dump() +
                " steps)");
    const double whole = std::round(steps);
    if (std::abs(steps - whole) > 1e-9 * std::max(steps, 1.0))
      node.fail(std::string("must make ") + what + " a whole number of physics steps" + in_steps + ")");
    if (whole < static_cast<double>(fewest))
      node.fail(std::string("must make ") + what + " at least " + std::to_string(fewest) + " physics step" + in_steps +
                ")");
  }

  static SensingSpec parse_sensing(const JsonNode& node, const SimulationSpec& simulation) {
    node.expect_object({"position_noise", "velocity_noise", "delay", "seed", "grip", "range"});
    SensingSpec s;
    if (auto sigma = node.find("position_noise")) s.position_noise = sigma->number_in(0.0, kMaxPositionNoise);
    if (auto sigma = node.find("velocity_noise")) s.velocity_noise = sigma->number_in(0.0, kMaxVelocityNoise);
    if (auto delay = node.find("delay")) {
      s.delay = delay->non_negative();
      whole_steps(*delay, s.delay, simulation, 0, "it");
    }
    if (auto seed = node.find("seed")) s.seed = seed->unsigned_integer();
    if (auto grip = node.find("grip")) s.grip = grip->boolean();
    if (auto range = node.find("range")) s.range = range->positive_at_most(kMaxLength);
    return s;
  }

  std::vector<ObstacleSpec> parse_obstacles(const JsonNode& node) {
    check_count(node, kMaxObstacles, "obstacles");
    std::vector<ObstacleSpec> obstacles;
    for (std::size_t j = 0; j < node.array_size(); ++j) {
      const JsonNode o = node.element(j);
      o.expect_object({"name", "shape", "position", "orientation"});
      ObstacleSpec spec;
      const auto name = o.find("name");
      spec.name = name ? parse_name(*name) : "obstacle-" + std::to_string(j);
      for (std::size_t k = 0; k < obstacles.size(); ++k)
        if (obstacles[k].name == spec.name)
          (name ? *name : o)
              .fail("\"" + spec.name + "\" is also the name of " + node.path() + "[" + std::to_string(k) +
                    "] (obstacle names must differ)");
      const JsonNode shape = o.at("shape");
      if (shape.value().is_object() && shape.value().contains("type") && shape.value()["type"] == "compound")
        shape.at("type").fail("must be one of \"box\", \"sphere\", \"cylinder\", \"mesh\" (an obstacle is one shape)");
      spec.shape = std::visit(
          [](auto&& leaf) -> PrimitiveShape {
            if constexpr (std::is_same_v<std::decay_t<decltype(leaf)>, CompoundShape>)
              throw std::logic_error("compound obstacle");  // refused above
            else
              return leaf;
          },
          parse_shape(shape, 1.0, shape));
      spec.position = o.at("position").vec3_in(-kMaxWorldCoordinate, kMaxWorldCoordinate);
      spec.orientation = optional_vec3(o, "orientation", kMaxAngle);
      obstacles.push_back(std::move(spec));
    }
    return obstacles;
  }

  static ContactSpec parse_contact(const JsonNode& node) {
    node.expect_object({"restitution", "friction"});
    ContactSpec c;
    if (auto e = node.find("restitution")) c.restitution = e->number_in(0.0, 1.0);
    if (auto mu = node.find("friction")) c.friction = mu->number_in(0.0, kMaxFriction);
    return c;
  }

  static SafetySpec parse_safety(const JsonNode& node, double robot_mass) {
    node.expect_object({"type", "clearance", "rate", "mass"});
    const JsonNode type = node.at("type");
    if (type.string() != "barrier") type.fail("must be \"barrier\"");
    SafetySpec s;
    s.clearance = node.at("clearance").positive_at_most(kMaxLength);
    s.rate = node.at("rate").positive_at_most(kMaxAngularSpeed);
    s.mass = node.find("mass") ? node.at("mass").number_in(kMinMass, kMaxMass) : robot_mass;
    return s;
  }

  static std::vector<FaultSpec> parse_faults(const JsonNode& node, std::size_t robot_count) {
    std::vector<FaultSpec> faults;
    for (std::size_t j = 0; j < node.array_size(); ++j) {
      const JsonNode f = node.element(j);
      f.expect_object({"robot", "time", "mode"});
      FaultSpec fault;
      const JsonNode robot = f.at("robot");
      const std::uint64_t index = robot.unsigned_integer();
      if (index >= robot_count)
        robot.fail("must name a robot from 0 to " + std::to_string(robot_count - 1) + " (robots has " +
                   std::to_string(robot_count) + ")");
      for (const auto& earlier : faults)
        if (earlier.robot == index) robot.fail("names a robot that already has a fault (one fault per robot)");
      fault.robot = static_cast<std::size_t>(index);
      fault.time = f.at("time").number_in(0.0, kMaxDuration);
      const JsonNode mode = f.at("mode");
      const std::string m = mode.string();
      if (m == "off")
        fault.mode = FaultMode::kOff;
      else if (m == "stuck")
        fault.mode = FaultMode::kStuck;
      else
        mode.fail("must be \"off\" or \"stuck\"");
      faults.push_back(fault);
    }
    return faults;
  }

  static SimulationSpec parse_simulation(const JsonNode& node, std::size_t robot_count) {
    node.expect_object({"duration", "timestep", "output_rate"});
    SimulationSpec s;
    const JsonNode duration = node.at("duration");
    s.duration = duration.positive_at_most(kMaxDuration);
    if (auto dt = node.find("timestep")) {
      s.timestep = dt->number_in(kMinTimestep, kMaxDuration);
      if (s.timestep > s.duration) dt->fail("must be <= simulation.duration (" + json(s.duration).dump() + ")");
    }
    if (s.duration / s.timestep > kMaxSteps)
      duration.fail("needs " + short_number_text(std::ceil(s.duration / s.timestep)) +
                    " steps of simulation.timestep, more than the limit of " + short_number_text(kMaxSteps));
    if (auto rate = node.find("output_rate")) {
      s.output_rate = rate->positive();
      if (s.output_rate * s.timestep > 1.0 + 1e-12)
        rate->fail("must be <= 1 / simulation.timestep (" + json(1.0 / s.timestep).dump() + ")");
      // Below one frame per run the frame schedule's step numbers overflow.
      if (s.output_rate * s.duration < 1.0)
        rate->fail("must be >= 1 / simulation.duration (" + json(1.0 / s.duration).dump() +
                   "): at least one frame between the first and the last");
    }
    const double frames = std::floor(s.duration * s.output_rate) + 2.0;
    // Per frame: 18 numbers of the payload and V, 6 per robot (position,
    // force) and 6 more with its grip loads, and the internal force.
    const double values = frames * (19.0 + 12.0 * static_cast<double>(robot_count));
    if (values > kMaxRecordedValues)
      duration.fail("would record " + json(frames).dump() + " frames of " + std::to_string(robot_count) +
                    " robots, more than fits in memory; shorten the run or lower simulation.output_rate");
    return s;
  }

  static ExpectSpec parse_expect(const JsonNode& node) {
    node.expect_object({"final_error_norm", "tolerance", "settled", "settling_time_max", "max_grip_force",
                        "max_internal_force", "outcome"});
    ExpectSpec e;
    e.final_error_norm = node.at("final_error_norm").non_negative();
    e.tolerance = node.at("tolerance").positive();
    if (auto settled = node.find("settled")) e.settled = settled->boolean();
    if (auto t = node.find("settling_time_max")) e.settling_time_max = t->positive();
    if (auto f = node.find("max_grip_force")) e.max_grip_force = f->positive();
    if (auto f = node.find("max_internal_force")) e.max_internal_force = f->positive();
    if (auto outcome = node.find("outcome")) {
      e.outcome = outcome->string();
      if (*e.outcome != "reached" && *e.outcome != "blocked" && *e.outcome != "moving")
        outcome->fail("must be \"reached\", \"blocked\" or \"moving\"");
    }
    return e;
  }

  std::filesystem::path source_;
  std::string file_;
};

ordered_json vec_json(const Vec3& v) { return ordered_json::array({v.x(), v.y(), v.z()}); }

ordered_json shape_to_json(const Shape& shape) {
  struct Visitor {
    ordered_json operator()(const BoxShape& b) const { return {{"type", "box"}, {"size", vec_json(b.size)}}; }
    ordered_json operator()(const SphereShape& s) const { return {{"type", "sphere"}, {"radius", s.radius}}; }
    ordered_json operator()(const CylinderShape& c) const {
      return {{"type", "cylinder"},
              {"radius", c.radius},
              {"length", c.length},
              {"axis", std::string(1, char('x' + c.axis))}};
    }
    ordered_json operator()(const MeshShape& m) const {
      return {{"type", "mesh"}, {"file", m.file}, {"scale", vec_json(m.scale)}};
    }
    ordered_json operator()(const CompoundShape& c) const {
      ordered_json parts = ordered_json::array();
      for (const auto& p : c.parts) {
        ordered_json part = {{"shape", shape_to_json(p.shape)},
                             {"position", vec_json(p.position)},
                             {"orientation", vec_json(p.orientation)}};
        if (p.mass) part["mass"] = *p.mass;
        parts.push_back(part);
      }
      return {{"type", "compound"}, {"parts", parts}};
    }
  };
  return std::visit(Visitor{}, shape);
}

ordered_json target_to_json(const Scenario& s) {
  if (!s.path) return vec_json(s.target);
  ordered_json waypoints = ordered_json::array();
  for (const auto& w : s.path->waypoints()) {
    ordered_json waypoint = {{"time", w.time}, {"position", vec_json(w.position)}};
    if (w.rotation) waypoint["rotation"] = vec_json(*w.rotation);
    waypoints.push_back(waypoint);
  }
  return {{"waypoints", waypoints}, {"interpolation", interpolation_name(s.path->interpolation())}};
}

}  // namespace

Scenario parse_scenario(const json& document, const std::filesystem::path& source) {
  return Loader(source).load(document);
}

Scenario load_scenario(const std::filesystem::path& file) {
  return parse_scenario(read_json_file(file.string()), file);
}

ordered_json scenario_to_json(const Scenario& s) {
  ordered_json payload = {
      {"shape", shape_to_json(s.payload.shape)},  {"mass", s.payload.mass},
      {"position", vec_json(s.payload.position)}, {"orientation", vec_json(s.payload.orientation)},
      {"velocity", vec_json(s.payload.velocity)}, {"angular_velocity", vec_json(s.payload.angular_velocity)}};
  if (s.payload.inertia) {
    const Mat3& I = *s.payload.inertia;
    payload["inertia"] = ordered_json::array({vec_json(I.row(0)), vec_json(I.row(1)), vec_json(I.row(2))});
  }
  ordered_json robots = ordered_json::array();
  for (const auto& r : s.robots) {
    ordered_json robot = {{"position", vec_json(r.position)}};
    if (r.grip) robot["grip"] = vec_json(*r.grip);
    if (r.orientation) robot["orientation"] = vec_json(*r.orientation);
    robots.push_back(robot);
  }
  // Effect keys are echoed only when the file has them, so that a scenario
  // without effects gives the bytes it gave before they existed.
  ordered_json robot = {{"mass", s.robot_mass}, {"size", s.robot_size}};
  switch (s.robot_inertia.kind) {
    case RobotInertia::Kind::kPoint:
      break;
    case RobotInertia::Kind::kCube:
      robot["inertia"] = "cube";
      break;
    case RobotInertia::Kind::kMoments:
      robot["inertia"] = vec_json(s.robot_inertia.moments);
      break;
  }
  if (s.thrust_limit) robot["thrust_limit"] = vec_json(*s.thrust_limit);
  if (s.actuation == Actuation::kWrench) robot["actuation"] = "wrench";
  if (s.torque_limit) robot["torque_limit"] = vec_json(*s.torque_limit);
  if (s.sensing) {
    robot["sensing"] = {{"position_noise", s.sensing->position_noise},
                        {"velocity_noise", s.sensing->velocity_noise},
                        {"delay", s.sensing->delay},
                        {"seed", s.sensing->seed}};
    if (s.sensing->grip) robot["sensing"]["grip"] = true;
    if (s.sensing->range) robot["sensing"]["range"] = *s.sensing->range;
  }
  ordered_json controller = {{"type", s.controller.type}};
  for (const auto& [gain, value] : s.controller.gains) controller[gain] = value;
  if (s.controller.type == "plugin")
    controller.update({{"library", s.controller.library}, {"params", ordered_json::parse(s.controller.params)}});
  // A Python law (docs/python.md): not a type a scenario file may name, but
  // the trajectory of a run made with one says which law ran.
  if (s.controller.type == "python")
    controller.update({{"class", s.controller.library}, {"params", ordered_json::parse(s.controller.params)}});
  if (s.control_rate) controller["rate"] = *s.control_rate;
  ordered_json out = {{"format", kScenarioFormat},
                      {"name", s.name},
                      {"title", s.title},
                      {"payload", payload},
                      {"robot", robot},
                      {"robots", robots},
                      {"controller", controller},
                      {"target", target_to_json(s)},
                      {"simulation",
                       {{"duration", s.simulation.duration},
                        {"timestep", s.simulation.timestep},
                        {"output_rate", s.simulation.output_rate}}}};
  if (!s.faults.empty()) {
    ordered_json faults = ordered_json::array();
    for (const auto& f : s.faults)
      faults.push_back({{"robot", f.robot}, {"time", f.time}, {"mode", fault_mode_name(f.mode)}});
    out["faults"] = faults;
  }
  if (s.expect) {
    ordered_json e = {{"final_error_norm", s.expect->final_error_norm}, {"tolerance", s.expect->tolerance}};
    if (s.expect->settled) e["settled"] = *s.expect->settled;
    if (s.expect->settling_time_max) e["settling_time_max"] = *s.expect->settling_time_max;
    if (s.expect->max_grip_force) e["max_grip_force"] = *s.expect->max_grip_force;
    if (s.expect->max_internal_force) e["max_internal_force"] = *s.expect->max_internal_force;
    if (s.expect->outcome) e["outcome"] = *s.expect->outcome;
    out["expect"] = e;
  }
  if (!s.obstacles.empty()) {
    ordered_json obstacles = ordered_json::array();
    for (const auto& o : s.obstacles)
      obstacles.push_back({{"name", o.name},
                           {"shape", shape_to_json(std::visit([](auto&& leaf) -> Shape { return leaf; }, o.shape))},
                           {"position", vec_json(o.position)},
                           {"orientation", vec_json(o.orientation)}});
    out["obstacles"] = obstacles;
  }
  if (s.contact) out["contact"] = {{"restitution", s.contact->restitution}, {"friction", s.contact->friction}};
  if (s.safety)
    out["safety"] = {
        {"type", "barrier"}, {"clearance", s.safety->clearance}, {"rate", s.safety->rate}, {"mass", s.safety->mass}};
  return out;
}

}  // namespace cot
