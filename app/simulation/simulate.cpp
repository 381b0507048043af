#include "app/simulation/simulate.h"

#include <cmath>

#include "app/trajectory/theory.h"
#include "physics/rigid_assembly.h"

namespace cot {

namespace {

controllers::Vector3 to_array(const Vec3& v) { return {v.x(), v.y(), v.z()}; }
Vec3 to_vec(const controllers::Vector3& a) { return {a[0], a[1], a[2]}; }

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
  for (const auto& robot : scenario.robots) {
    spec.parts.push_back({physics::CollisionBox{half_cube}, Eigen::Isometry3d(Eigen::Translation3d(robot.position))});
    geometry->robot_positions.push_back(robot.position);
    geometry->robot_grips.push_back(robot.grip);
  }
  geometry->payload_com = mass.payload.com;
  geometry->robot_size = scenario.robot_size;
  return spec;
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

}  // namespace

long long step_count(const SimulationSpec& simulation) {
  // The relative slack keeps 120 / 0.002 at 60000 steps despite rounding.
  return static_cast<long long>(std::ceil(simulation.duration / simulation.timestep * (1.0 - 1e-12)));
}

Trajectory simulate(const Scenario& scenario, const MassProperties& mass, const ControllerFactory& make_controller,
                    const SettleRule& settle_rule) {
  Trajectory tr;
  tr.name = scenario.name;
  tr.title = scenario.title;
  tr.target = scenario.target;
  physics::RigidAssembly body(body_spec(scenario, mass, &tr.geometry), initial_state(scenario.payload, mass));

  const std::size_t n = scenario.robots.size();
  std::vector<std::unique_ptr<controllers::Controller>> robot_controllers;
  for (std::size_t i = 0; i < n; ++i) robot_controllers.push_back(make_controller(scenario.controller));
  const auto* pd = std::get_if<controllers::PdGains>(&scenario.controller);

  const double dt = scenario.simulation.timestep;
  const long long steps = step_count(scenario.simulation);
  FrameSchedule schedule(scenario.simulation, steps);
  std::vector<Vec3> x(n), u(n);
  for (long long step = 0; step <= steps; ++step) {
    const double t = static_cast<double>(step) * dt;
    const physics::BodyState state = body.state();
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = state.X_WP * scenario.robots[i].position;
      controllers::RobotSensing sensing;
      sensing.time = t;
      sensing.position = to_array(x[i]);
      sensing.velocity = to_array(state.point_velocity(body.spec(), x[i]));
      sensing.target = to_array(scenario.target);
      u[i] = to_vec(robot_controllers[i]->compute(sensing));
    }

    if (schedule.due(step)) {
      const Eigen::Matrix3d R = state.X_WP.linear();
      Eigen::Quaterniond q(R);
      if (!tr.payload_orientation.empty() && q.dot(tr.payload_orientation.back()) < 0.0) q.coeffs() = -q.coeffs();
      const Vec3 O_W = state.X_WP * mass.payload.com;
      const Vec3 w_P = R.transpose() * state.w_W;
      Vec3 offsets = Vec3::Zero();
      for (const auto& xi : x) offsets += xi - scenario.target;
      tr.t.push_back(t);
      tr.payload_position.push_back(O_W);
      tr.payload_orientation.push_back(q);
      tr.payload_velocity.push_back(state.point_velocity(body.spec(), O_W));
      tr.payload_angular_velocity.push_back(w_P);
      tr.robot_positions.push_back(x);
      tr.robot_forces.push_back(u);
      tr.lyapunov.push_back(pd ? lyapunov_pd(pd->kp, n, offsets, mass.system.mass, state.v_WC, w_P, mass.system.inertia)
                               : std::nan(""));
    }
    if (step == steps) break;
    for (std::size_t i = 0; i < n; ++i) body.apply_force(u[i], x[i]);
    body.step(dt);
  }
  tr.summary.steps = steps;
  summarize(&tr, settle_rule);
  return tr;
}

}  // namespace cot
