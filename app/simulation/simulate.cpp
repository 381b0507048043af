#include "app/simulation/simulate.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>

#include "app/analysis/grip_loads.h"
#include "app/analysis/measure.h"
#include "app/common/json_node.h"
#include "app/common/number_text.h"
#include "app/common/worker_pool.h"
#include "app/scenario/payload_surface.h"
#include "app/scenario/world.h"
#include "app/simulation/obstacle_record.h"
#include "app/simulation/physics_obstacles.h"
#include "app/simulation/robot_stack.h"
#include "app/theory/law_theory.h"
#include "app/trajectory/trajectory_json.h"
#include "physics/rigid_assembly.h"

namespace cot {

namespace {

Eigen::Isometry3d pose(const Vec3& position, const Vec3& rpy) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = rotation_from_rpy(rpy);
  X.translation() = position;
  return X;
}

// What Bullet collides with for one payload leaf.
physics::CollisionGeometry collision_geometry(const PrimitiveShape& shape) {
  struct Visitor {
    physics::CollisionGeometry operator()(const BoxShape& b) const { return physics::CollisionBox{0.5 * b.size}; }
    physics::CollisionGeometry operator()(const SphereShape& s) const { return physics::CollisionSphere{s.radius}; }
    physics::CollisionGeometry operator()(const CylinderShape& c) const {
      return physics::CollisionCylinder{c.radius, 0.5 * c.length, c.axis};
    }
    physics::CollisionGeometry operator()(const MeshShape& m) const { return physics::CollisionHull{m.mesh.vertices}; }
  };
  return std::visit(Visitor{}, shape);
}

// What the renderer and the viewer draw for one payload leaf.
PayloadPart drawing_part(const Primitive& leaf) {
  PayloadPart part;
  struct Visitor {
    PayloadPart& p;
    void operator()(const BoxShape& b) const {
      p.kind = PayloadPart::Kind::kBox;
      p.size = b.size;
    }
    void operator()(const SphereShape& s) const {
      p.kind = PayloadPart::Kind::kSphere;
      p.radius = s.radius;
    }
    void operator()(const CylinderShape& c) const {
      p.kind = PayloadPart::Kind::kCylinder;
      p.radius = c.radius;
      p.length = c.length;
      p.axis = c.axis;
    }
    void operator()(const MeshShape& m) const {
      p.kind = PayloadPart::Kind::kMesh;
      p.vertices = m.mesh.vertices;
      p.triangles = m.mesh.triangles;
    }
  };
  std::visit(Visitor{part}, leaf.shape);
  part.position = leaf.X_PS.translation();
  part.orientation = Eigen::Quaterniond(leaf.X_PS.linear()).normalized();
  return part;
}

physics::BodySpec body_spec(const Scenario& scenario, const MassProperties& mass, TeamGeometry* geometry) {
  physics::BodySpec spec;
  spec.mass = mass.system.mass;
  spec.p_PC_P = mass.system.com;
  spec.I_C_P = mass.system.inertia;
  for (const auto& leaf : flatten(scenario.payload.shape, scenario.payload.mass)) {
    spec.parts.push_back({collision_geometry(leaf.shape), leaf.X_PS});
    geometry->payload_parts.push_back(drawing_part(leaf));
  }
  const Vec3 half_cube = Vec3::Constant(0.5 * scenario.robot_size);
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const RobotSpec& robot = scenario.robots[i];
    Eigen::Isometry3d X_PB = Eigen::Isometry3d::Identity();
    X_PB.linear() = scenario.robot_rotation(i);
    X_PB.translation() = robot.position;
    spec.parts.push_back({physics::CollisionBox{half_cube}, X_PB});
    geometry->robot_positions.push_back(robot.position);
    geometry->robot_grips.push_back(robot.grip);
    geometry->robot_orientations.push_back(Eigen::Quaterniond(X_PB.linear()).normalized());
  }
  geometry->payload_com = mass.payload.com;
  geometry->robot_size = scenario.robot_size;
  geometry->thrust_limit = scenario.thrust_limit;
  return spec;
}

physics::ContactMaterial contact_material(const Scenario& scenario) {
  const ContactSpec c = scenario.contact.value_or(ContactSpec{});
  return {c.restitution, c.friction};
}

// Closer than this at t = 0 is touching: GJK's distances converge to about
// 1e-6 m, so an obstacle placed exactly on a face measures 1e-16 m either side.
constexpr double kTouchingDistance = 1e-6;  // m

// Bad input, not a run: an obstacle the body starts inside or touching.
void check_clear_at_start(const Scenario& scenario, const physics::RigidAssembly& body, std::size_t payload_leaves) {
  const physics::Clearance c = body.clearance();
  if (c.obstacle < 0 || c.distance > kTouchingDistance) return;
  const int part = c.part - static_cast<int>(payload_leaves);
  const std::string where = part < 0 ? std::string("the payload") : "robot " + std::to_string(part);
  throw InputError(scenario.source.string() + ": obstacles[" + std::to_string(c.obstacle) + "]: \"" +
                   scenario.obstacles[static_cast<std::size_t>(c.obstacle)].name +
                   (c.distance > 0.0
                        ? "\" touches the body at t = 0 (" + where + ", " + short_number_text(c.distance) +
                              " m apart, within " + short_number_text(kTouchingDistance) +
                              " m): it must start clear of it"
                        : "\" overlaps the body at t = 0 (" + where + ", " + std::to_string(-c.distance) + " m deep)"));
}

// A robot whose centre starts within the safety clearance of an obstacle
// is pushed away by its stage before it does anything else, and may hold
// the team off: the run says so rather than ending `blocked` without a word.
std::vector<std::string> inside_clearance_warnings(const Scenario& scenario, const physics::RigidAssembly& body) {
  std::vector<std::string> warnings;
  if (!scenario.safety) return warnings;
  const double clearance = scenario.safety->clearance;
  const Eigen::Isometry3d X_WP = body.state().X_WP;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) {
    const std::vector<physics::NearestPoint> near = body.nearest_points(X_WP * scenario.robots[i].position, clearance);
    if (near.empty() || near.front().distance >= clearance) continue;
    char text[400];
    std::snprintf(text, sizeof text,
                  "robot %zu starts %.3g m from obstacle \"%s\", inside its safety clearance of %.3g m: its safety "
                  "stage pushes it away first, which can hold the team off",
                  i, near.front().distance,
                  scenario.obstacles[static_cast<std::size_t>(near.front().obstacle)].name.c_str(), clearance);
    warnings.push_back(text);
  }
  return warnings;
}

physics::BodyState initial_state(const PayloadSpec& payload, const MassProperties& mass) {
  physics::BodyState s;
  s.X_WP = pose(payload.position, payload.orientation);
  const Eigen::Matrix3d R = s.X_WP.linear();
  s.w_W = R * payload.angular_velocity;
  // The scenario gives the velocity of O; the body moves with that of C.
  s.v_WC = payload.velocity + s.w_W.cross(R * (mass.system.com - mass.payload.com));
  return s;
}

// Frame k is recorded after step round(k / (output_rate · timestep)).
class FrameSchedule {
 public:
  FrameSchedule(const SimulationSpec& sim, long long last_step)
      : steps_per_frame_(1.0 / (sim.output_rate * sim.timestep)), last_step_(last_step) {}
  bool due(long long step) {
    if (step != next_step() && step != last_step_) return false;
    while (next_step() <= step) ++next_frame_;
    return true;
  }

 private:
  long long next_step() const { return std::llround(static_cast<double>(next_frame_) * steps_per_frame_); }
  double steps_per_frame_;
  long long last_step_;
  long long next_frame_ = 0;
};

std::vector<std::string> effects_in_force(const Scenario& scenario) {
  std::vector<std::string> names;
  if (scenario.robot_inertia.kind != RobotInertia::Kind::kPoint) names.push_back("robot_inertia");
  if (scenario.thrust_limit) names.push_back("thrust_limit");
  if (scenario.control_period_steps() > 1) names.push_back("control_rate");
  if (scenario.sensing && scenario.sensing->delay > 0.0) names.push_back("sensing_delay");
  if (scenario.sensing && (scenario.sensing->position_noise > 0.0 || scenario.sensing->velocity_noise > 0.0))
    names.push_back("sensing_noise");
  if (!scenario.faults.empty()) names.push_back("faults");
  return names;
}

void record_robot_effects(const std::vector<RobotStack>& robots, Trajectory* tr) {
  std::vector<Vec3> commanded;
  std::vector<std::uint8_t> states, clipped;
  for (const auto& robot : robots) {
    commanded.push_back(robot.commanded_W());
    states.push_back(static_cast<std::uint8_t>(robot.actuator().state()));
    clipped.push_back(robot.actuator().clipped() ? 1 : 0);
  }
  tr->robot_commanded_forces.push_back(std::move(commanded));
  tr->robot_states.push_back(std::move(states));
  tr->robot_clipped.push_back(std::move(clipped));
}

// Where each robot holds the payload, in P: its `grip`, else the point of
// the payload's surface nearest to its centre.
LoadsModel grip_points(const Scenario& scenario) {
  LoadsModel model;
  for (const auto& robot : scenario.robots) {
    model.grip_points_P.push_back(robot.grip ? *robot.grip
                                             : nearest_surface_point(scenario.payload.shape, robot.position).point);
    model.grip_point_sources.push_back(robot.grip ? "scenario" : "nearest surface point");
  }
  return model;
}

GripLoads grip_loads(const Scenario& scenario, const MassProperties& mass) {
  std::vector<Mat3> inertia;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) inertia.push_back(scenario.robot_inertia_P(i));
  return GripLoads(scenario.robot_mass, std::move(inertia), grip_points(scenario), mass.payload.com);
}

// What the step loop recorded of the effects in force (`in_force`:
// effects_in_force(scenario)); empty for the ideal model.
std::optional<EffectsSummary> effects_summary(const Scenario& scenario, const std::vector<RobotStack>& robots,
                                              std::vector<std::string> in_force) {
  if (in_force.empty()) return std::nullopt;
  EffectsSummary e;
  e.in_force = std::move(in_force);
  for (const auto& fault : scenario.faults) {
    const auto& actuator = robots[fault.robot].actuator();
    std::optional<double> acted_at = actuator.fault_time();
    if (acted_at) acted_at = time_as_written(*acted_at);
    e.faults.push_back({fault.robot, fault_mode_name(fault.mode), fault.time, acted_at});
  }
  const auto share = [](long long count, long long updates) {
    return updates ? static_cast<double>(count) / static_cast<double>(updates) : 0.0;
  };
  e.axis_clipped_share = Vec3::Zero();
  const double control_period = static_cast<double>(scenario.control_period_steps()) * scenario.simulation.timestep;
  long long most = 0;  // the clipped updates of e.most_clipped
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const ThrustRecord& r = robots[i].record();
    e.robots.push_back({r.peak_B, share(r.clipped, r.updates), r.impulse});
    for (int a = 0; a < 3; ++a) {
      (*e.axis_clipped_share)[a] = std::max((*e.axis_clipped_share)[a], share(r.axis_clipped[a], r.updates));
      if (r.axis_clipped[a] > most) {
        most = r.axis_clipped[a];
        e.most_clipped = MostClipped{i, a, share(most, r.updates), static_cast<double>(most) * control_period};
      }
    }
  }
  return e;
}

// What a law's theory needs that the frames do not hold.
TeamModel team_model(const Scenario& scenario, const MassProperties& mass) {
  TeamModel model;
  model.controller = scenario.controller;
  model.mass = mass.system.mass;
  model.com = mass.system.com;
  model.inertia = mass.system.inertia;
  model.duration = scenario.simulation.duration;
  if (scenario.sensing) {
    model.position_noise = scenario.sensing->position_noise;
    model.velocity_noise = scenario.sensing->velocity_noise;
    model.control_lag = scenario.sensing->delay;
  }
  model.control_lag += static_cast<double>(scenario.control_period_steps()) * scenario.simulation.timestep;
  return model;
}

// What acts on each robot besides its grip (world): its thrust and its
// actuator torque `tau` (empty for thrust-only robots), and each contact on
// its cube, a force c = impulse / dt at the contact point p, which also has
// the moment (p − x_i) × c about the robot's centre. `torques` is sized n
// once a cube has a contact, else it is `tau` as it was.
struct RobotExternalLoads {
  std::vector<Vec3> forces, torques;
};

RobotExternalLoads robot_external_loads(const std::vector<Vec3>& thrusts, const std::vector<Vec3>& tau,
                                        const std::vector<Vec3>& x, const std::vector<physics::Contact>& contacts,
                                        const ObstacleRecord& record, double dt) {
  RobotExternalLoads out{thrusts, tau};
  for (const auto& c : contacts) {
    const int robot = record.part_of(c.part);
    if (robot == kPayloadPart) continue;
    const auto i = static_cast<std::size_t>(robot);
    const Vec3 force = c.impulse_W / dt;
    out.forces[i] += force;
    if (out.torques.empty()) out.torques.assign(thrusts.size(), Vec3::Zero());
    out.torques[i] += (c.point_W - x[i]).cross(force);
  }
  return out;
}

// The body's accelerations under the thrusts f at x, the torques tau and
// the step's contact forces (impulse / dt at each contact's point); out of
// contact, nearly every frame, f and x as they are, uncopied.
physics::BodyAccelerations body_accelerations(const physics::BodySpec& spec, const physics::BodyState& state,
                                              const std::vector<Vec3>& f, const std::vector<Vec3>& x,
                                              const std::vector<Vec3>& tau,
                                              const std::vector<physics::Contact>& contacts, double dt) {
  if (contacts.empty()) return physics::accelerations(spec, state, f, x, tau);
  std::vector<Vec3> forces = f, points = x;
  for (const auto& c : contacts) {
    forces.push_back(c.impulse_W / dt);
    points.push_back(c.point_W);
  }
  return physics::accelerations(spec, state, forces, points, tau);
}

// summary.obstacles, and no prediction for a run that ends in contact: the
// theory's equilibrium has no obstacle pushing.
void summarize_obstacles(const Scenario& scenario, const ObstacleRecord& record, Trajectory* tr) {
  Summary& s = tr->summary;
  s.obstacles = record.summary();
  if (s.obstacles->ends_in_contact) {
    s.has_prediction = false;
    if (s.effects) s.effects->prediction = "none: the run ends in contact with an obstacle";
    if (s.loads) {
      s.loads->steady_state = "none: the run ends in contact with an obstacle";
      for (auto& robot : s.loads->robots) {
        robot.predicted_grip_force.reset();
        robot.steady_state_tolerance.reset();
      }
    }
    s.warnings.push_back("the run ends in contact with obstacle \"" +
                         tr->geometry.obstacles[static_cast<std::size_t>(record.last_step().front().obstacle)].name +
                         "\": the theory's prediction holds only out of contact, and none is made");
    s.warning_codes.push_back(kEndsInContactCode);
  }
  s.obstacles->outcome = obstacle_outcome(*tr, scenario);
}

// A controller that cannot go on stops the run, naming the robot (a
// plug-in's message names its library).
[[noreturn]] void controller_failed(const Scenario& scenario, std::size_t robot,
                                    const controllers::ControllerError& e) {
  throw LawError(scenario.source.string() + ": controller (" + controllers::describe(scenario.controller) +
                 "): robot " + std::to_string(robot) + ": " + e.what());
}

// The body left the world (±kWorldLimit) or its state stopped being finite
// before `step`, under the last step's thrusts `f` and torques `tau`. A
// plug-in's command is named as the cause (the robot whose command was the
// largest); a built-in law's gains are bounded, so it is the file's values.
[[noreturn]] void motion_failed(const Scenario& scenario, const physics::BodyState& state, const std::vector<Vec3>& f,
                                const std::vector<Vec3>& tau, double t, long long step) {
  const std::string what = state.is_finite() ? "the body left the world (±" + short_number_text(kWorldLimit) + " m)"
                                             : "the simulated state stopped being finite";
  const std::string when = " at t = " + std::to_string(t) + " s (step " + std::to_string(step) + ")";
  if (scenario.controller.type == "plugin") {
    const auto size = [&](std::size_t i) { return std::max(f[i].norm(), tau.empty() ? 0.0 : tau[i].norm()); };
    std::size_t robot = 0;
    for (std::size_t i = 1; i < f.size(); ++i)
      if (!(size(i) <= size(robot))) robot = i;
    std::string command = "a force of " + short_number_text(f[robot].norm()) + " N";
    if (!tau.empty()) command += " and a torque of " + short_number_text(tau[robot].norm()) + " N m";
    throw LawError(scenario.source.string() + ": controller (" + controllers::describe(scenario.controller) +
                   "): robot " + std::to_string(robot) + ": " + what + when + " under the plug-in's command of " +
                   command);
  }
  throw InputError(scenario.source.string() + ": " + what + when +
                   ": the values in the file make the motion blow up; lower simulation.timestep, the gains "
                   "or the initial speeds");
}

}  // namespace

std::vector<physics::Obstacle> physics_obstacles(const Scenario& scenario, TeamGeometry* geometry) {
  std::vector<physics::Obstacle> out;
  for (const auto& o : scenario.obstacles) {
    const Eigen::Isometry3d X_WS = obstacle_pose(o);
    PayloadPart shape = drawing_part({o.shape, X_WS, 0.0});
    if (const auto* mesh = std::get_if<MeshShape>(&o.shape)) {
      physics::HullMesh hull = physics::convex_hull(mesh->mesh.vertices);
      out.push_back({physics::CollisionHull{hull.vertices}, X_WS});
      shape.vertices = std::move(hull.vertices);
      shape.triangles = std::move(hull.triangles);
    } else {
      out.push_back({collision_geometry(o.shape), X_WS});
    }
    geometry->obstacles.push_back({o.name, std::move(shape)});
  }
  return out;
}

void check_obstacles_clear(const Scenario& scenario, const MassProperties& mass) {
  if (scenario.obstacles.empty()) return;
  TeamGeometry geometry;
  physics::RigidAssembly body(body_spec(scenario, mass, &geometry), initial_state(scenario.payload, mass),
                              physics_obstacles(scenario, &geometry), contact_material(scenario));
  check_clear_at_start(scenario, body, geometry.payload_parts.size());
}

Trajectory simulate(const Scenario& scenario, const MassProperties& mass, const ControllerFactory& make_controller,
                    const SettleRule& settle_rule, const StepProgress& progress) {
  Trajectory tr;
  tr.name = scenario.name;
  tr.title = scenario.title;
  tr.target = scenario.target;
  if (scenario.path)
    tr.reference = Reference{interpolation_name(scenario.path->interpolation()), scenario.path->waypoints()};
  const bool records_rotation = scenario.path && scenario.path->rotates();
  physics::BodySpec spec = body_spec(scenario, mass, &tr.geometry);
  physics::RigidAssembly body(std::move(spec), initial_state(scenario.payload, mass),
                              physics_obstacles(scenario, &tr.geometry), contact_material(scenario));
  const bool obstacles = !scenario.obstacles.empty();
  const std::size_t payload_leaves = tr.geometry.payload_parts.size();
  if (obstacles) check_clear_at_start(scenario, body, payload_leaves);
  const std::vector<std::string> start_warnings = inside_clearance_warnings(scenario, body);
  ObstacleRecord obstacle_record(payload_leaves);

  const double dt = scenario.simulation.timestep;
  const long long period = scenario.control_period_steps();
  const long long delay = scenario.sensing_delay_steps();
  const std::size_t n = scenario.robots.size();
  std::vector<std::string> in_force = effects_in_force(scenario);
  const bool effects = !in_force.empty();
  std::vector<RobotStack> robots;
  robots.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    try {
      note_law_call(i, 0.0);
      robots.emplace_back(i, scenario, make_controller(scenario.controller), delay, effects);
    } catch (const controllers::ControllerError& e) {
      controller_failed(scenario, i, e);
    }
  }
  const bool wrench = scenario.actuation == Actuation::kWrench;
  const bool grip_sensing = scenario.sensing && scenario.sensing->grip;

  if (const auto range = scenario.sensing_range())
    for (auto& robot : robots)
      robot.sense_obstacles([&body, range = *range](const Vec3& position) {
        std::vector<Vec3> points;
        for (const auto& p : body.nearest_points(position, range)) {
          if (points.size() == kMaxSensedObstacles) break;
          points.push_back(p.point_W);
        }
        return points;
      });

  const long long steps = step_count(scenario.simulation);
  FrameSchedule schedule(scenario.simulation, steps);
  const GripLoads loads = grip_loads(scenario, mass);
  std::vector<Vec3> x(n), f(n), tau;
  if (wrench) tau.resize(n);
  // The grip sensors' readings: F_i, M_i of the last completed step, robot
  // frame (zero before the first step).
  std::vector<GripReading> grip(grip_sensing ? n : 0);
  std::vector<Vec3> grip_F, grip_M;
  // The controllers update at every `period`-th step, from step 0 (counted,
  // not taken modulo: a division per step).
  long long next_update = 0;
  for (long long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    const physics::BodyState state = body.state();
    if (!state.is_finite() || state.X_WP.translation().cwiseAbs().maxCoeff() > kWorldLimit)
      motion_failed(scenario, state, f, tau, t, step);
    const Eigen::Matrix3d R = state.X_WP.linear();
    const Eigen::Quaterniond q_WP = Eigen::Quaterniond(R).normalized();
    const Vec3 x_C = state.com_position(body.spec());
    for (std::size_t i = 0; i < n; ++i) {
      // Through a local: reading x[i] back just after storing it stalled
      // the loop (the store and the load of a Vec3 do not line up).
      const Vec3 x_i = state.X_WP * scenario.robots[i].position;
      x[i] = x_i;
      robots[i].observe(x_i, state.point_velocity(x_C, x_i), R, q_WP, state.w_W);
    }
    if (step == next_update) {
      next_update += period;
      // r(t), once per update: every robot is given the same reference.
      const ReferenceState reference = scenario.reference(t);
      for (std::size_t i = 0; i < n; ++i) {
        try {
          note_law_call(i, t);
          robots[i].control(t, reference, R, grip_sensing ? &grip[i] : nullptr);
        } catch (const controllers::ControllerError& e) {
          controller_failed(scenario, i, e);
        }
      }
    }
    const double step_length = step < steps ? dt : 0.0;
    for (std::size_t i = 0; i < n; ++i) f[i] = robots[i].step_force(R, step_length);
    if (wrench)
      for (std::size_t i = 0; i < n; ++i) tau[i] = robots[i].step_torque(R);
    const bool frame_due = schedule.due(step);
    if (frame_due) {
      Eigen::Quaterniond q(R);
      if (!tr.payload_orientation.empty() && q.dot(tr.payload_orientation.back()) < 0.0) q.coeffs() = -q.coeffs();
      const Vec3 O_W = state.X_WP * mass.payload.com;
      tr.t.push_back(time_as_written(t));
      tr.payload_position.push_back(O_W);
      tr.payload_orientation.push_back(q);
      tr.payload_velocity.push_back(state.point_velocity(body.spec(), O_W));
      tr.payload_angular_velocity.push_back(R.transpose() * state.w_W);
      tr.robot_positions.push_back(x);
      tr.robot_forces.push_back(f);
      if (scenario.path) {
        // r(t) at the frame's own time: what e_o is measured against.
        const ReferenceState r = scenario.path->at(t);
        tr.reference_position.push_back(r.position);
        if (records_rotation) tr.reference_rotation.push_back(r.rotation);
      }
      if (wrench) tr.robot_torques.push_back(tau);
      if (effects) record_robot_effects(robots, &tr);
      if (obstacles) obstacle_record.frame(t, body.clearance(), &tr);
    }
    if (progress && (step % kProgressSteps == 0 || step == steps)) progress(step, steps);
    if (step < steps) {
      for (std::size_t i = 0; i < n; ++i) body.apply_force(f[i], x[i]);
      for (const Vec3& torque : tau) body.apply_torque(torque);
      body.step(dt);
      if (obstacles) obstacle_record.step(t, dt, body.contacts());
      // Where a frame's own step had no contacts, those of the first step
      // before the next frame that had any, apart from its own (which its
      // loads include): an impact shorter than the frames' spacing still shows.
      if (obstacles && !frame_due && !tr.contacts.empty() && tr.contacts.back().empty() &&
          tr.contacts_between.back().empty())
        tr.contacts_between.back() = obstacle_record.last_step();
    }
    if (frame_due || grip_sensing) {
      // The loads come from the body's accelerations during the step from
      // this state: under the thrusts f, the torques and, once it is taken,
      // the step's contact forces (none after the last step).
      const std::vector<physics::Contact> none;
      const std::vector<physics::Contact>& contacts = obstacles && step < steps ? body.contacts() : none;
      const physics::BodyAccelerations acc = body_accelerations(body.spec(), state, f, x, tau, contacts, dt);
      const BodyMotion motion{state.X_WP, x_C, acc.a_WC, acc.alpha_W, state.w_W};
      // The robots' own torques stay `tau` (applied above, recorded as
      // frames.robot_torques); only the loads add the cube contacts' moments.
      const std::optional<RobotExternalLoads> touched =
          contacts.empty() ? std::nullopt
                           : std::optional(robot_external_loads(f, tau, x, contacts, obstacle_record, dt));
      const std::vector<Vec3>& external_forces = touched ? touched->forces : f;
      const std::vector<Vec3>& external_torques = touched ? touched->torques : tau;
      if (grip_sensing) {
        // What each gripper feels during this step, read at the next update.
        loads.compute(motion, x, external_forces, external_torques, &grip_F, &grip_M);
        for (std::size_t i = 0; i < n; ++i) {
          const Mat3 R_BW = robots[i].attitude(R).transpose();
          grip[i] = {R_BW * grip_F[i], R_BW * grip_M[i]};
        }
      }
      if (frame_due) {
        loads.record(motion, x, external_forces, external_torques, &tr);
        if (obstacles) {
          tr.contacts.push_back(step < steps ? obstacle_record.last_step() : std::vector<ContactRecord>{});
          tr.contacts_between.emplace_back();
        }
      }
    }
    if (step == steps) break;
  }
  tr.summary.steps = steps;
  measure(&tr, settle_rule, effects_summary(scenario, robots, std::move(in_force)), loads);
  predict(team_model(scenario, mass), &tr);
  for (const auto& warning : start_warnings) {
    tr.summary.warnings.push_back(warning);
    tr.summary.warning_codes.push_back(kInsideClearanceCode);
  }
  if (obstacles) summarize_obstacles(scenario, obstacle_record, &tr);
  return tr;
}

}  // namespace cot
