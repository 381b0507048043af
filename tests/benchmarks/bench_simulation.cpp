// Benchmark: what a whole `cotransport run --no-video` costs against bare
// Bullet stepping the same body with the same forces, in the same process.
//
// This is the one file outside physics/ that includes Bullet: it is the
// baseline the product is measured against. Usage:
//   build/tests/bench_simulation [SCENARIO.json ...] [--repeat N]
// Prints ns per physics step for each stage and the ratio whole-run / bare.
//   build/tests/bench_simulation --effects [SCENARIO.json ...]
// Prints simulate()'s ns per step with no robot effects, with all of them at a
// 62.5 Hz controller and with all of them at the physics rate, and the ratios.
//   build/tests/bench_simulation --loads [SCENARIO.json ...]
// Prints simulate()'s ns per step, the ns per step of its grip-load work
// done again alone on the same run's frames, and what the run costs against
// the same run without that work; then writing its file with and without the
// load keys, and simulate + write against both without loads
// (docs/benchmarks.md, "Grip loads").
//   build/tests/bench_simulation --obstacles [SCENARIO.json ...]
// Prints simulate()'s ns per step with 0, 1, 10 and 100 sphere obstacles
// near the team's path (never touched) and the ratios to none
// (docs/benchmarks.md, "Obstacles").
//   build/tests/bench_simulation --bare SCENARIO.json
// Steps the scenario's body with bare Bullet once and exits: the baseline
// process to time a whole `cotransport run --no-video` process against
// (docs/benchmarks.md). It reads the scenario with our loader, which takes
// about a millisecond, to get the same body and forces.

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/scenario/scenario_file.h"
#include "app/simulation/simulate.h"
#include "app/trajectory/loads.h"
#include "app/trajectory/trajectory_json.h"
#include "physics/rigid_assembly.h"

namespace {

using cot::Vec3;

double best_seconds(int repeat, const std::function<void()>& work) {
  double best = 1e300;
  for (int i = 0; i < repeat; ++i) {
    const auto start = std::chrono::steady_clock::now();
    work();
    best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
  }
  return best;
}

// Bare Bullet: one compound body (payload box + robot cubes) in a zero-g
// world, the PD force computed inline and applied at each robot, one
// stepSimulation per step. No sensing structs, no controllers, no recording.
void bare_bullet(const cot::Scenario& s, const cot::MassProperties& m, long long steps) {
  btDefaultCollisionConfiguration configuration;
  btCollisionDispatcher dispatcher(&configuration);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &configuration);
  world.setGravity(btVector3(0, 0, 0));
  btCompoundShape compound;
  btBoxShape payload(btVector3(0.5, 0.5, 0.5));
  btBoxShape cube(btVector3(0.5 * s.robot_size, 0.5 * s.robot_size, 0.5 * s.robot_size));
  const Vec3 C = m.system.com;
  compound.addChildShape(btTransform(btQuaternion::getIdentity(), btVector3(-C.x(), -C.y(), -C.z())), &payload);
  std::vector<btVector3> r;
  for (const auto& robot : s.robots) {
    const Vec3 p = robot.position - C;
    r.emplace_back(p.x(), p.y(), p.z());
    compound.addChildShape(btTransform(btQuaternion::getIdentity(), r.back()), &cube);
  }
  const Vec3 I = m.system.inertia.diagonal();
  btRigidBody::btRigidBodyConstructionInfo info(m.system.mass, nullptr, &compound, btVector3(I.x(), I.y(), I.z()));
  info.m_startWorldTransform.setOrigin(
      btVector3(s.payload.position.x(), s.payload.position.y(), s.payload.position.z()));
  btRigidBody body(info);
  body.setFlags(BT_ENABLE_GYROSCOPIC_FORCE_IMPLICIT_BODY);
  body.forceActivationState(DISABLE_DEACTIVATION);
  world.addRigidBody(&body);
  const auto& pd = std::get<cot::controllers::PdGains>(s.controller);
  const btVector3 target(s.target.x(), s.target.y(), s.target.z());
  const double dt = s.simulation.timestep;
  for (long long n = 0; n < steps; ++n) {
    const btTransform& X = body.getCenterOfMassTransform();
    for (const auto& ri : r) {
      const btVector3 arm = X.getBasis() * ri;
      const btVector3 v = body.getLinearVelocity() + body.getAngularVelocity().cross(arm);
      body.applyForce(-pd.kd * v - pd.kp * (X.getOrigin() + arm - target), arm);
    }
    world.stepSimulation(dt, 0, dt);
  }
  world.removeRigidBody(&body);
}

// The cost per step of the robot effects: simulate() of a scenario as
// shipped, with every effect on at a 62.5 Hz controller, and with every
// effect on at the physics rate (the stack's worst case), in one process.
void effects_cost(const std::string& file, int repeat) {
  const nlohmann::json ideal = cot::read_json_file(file);
  nlohmann::json all_on = ideal;
  all_on["robot"]["inertia"] = "cube";
  all_on["robot"]["thrust_limit"] = {0.849, 0.406, 0.486};
  all_on["robot"]["sensing"] = {{"position_noise", 0.01}, {"velocity_noise", 0.002}, {"delay", 0.1}, {"seed", 7}};
  all_on["faults"] = {{{"robot", 1}, {"time", 0.5 * ideal["simulation"]["duration"].get<double>()}, {"mode", "off"}}};
  nlohmann::json every_step = all_on;
  all_on["controller"]["rate"] = 62.5;
  std::printf("%-34s %10s %8s\n", "effects (simulate only)", "ns/step", "ratio");
  double base = 0.0;
  for (const auto& [label, doc] : {std::pair<const char*, const nlohmann::json&>{"none (as shipped)", ideal},
                                   {"all, controller at 62.5 Hz", all_on},
                                   {"all, controller every step", every_step}}) {
    const cot::Scenario scenario = cot::parse_scenario(doc, file);
    const cot::MassProperties mass = cot::compute_mass_properties(scenario);
    const double seconds = best_seconds(repeat, [&] { cot::simulate(scenario, mass); });
    const double ns = 1e9 * seconds / static_cast<double>(cot::step_count(scenario.simulation));
    if (base == 0.0) base = ns;
    std::printf("%-34s %10.0f %8.2f\n", label, ns, ns / base);
  }
}

// The cost per step of the grip loads. simulate() records them at every
// frame (the body's accelerations, F_i, M_i and F_int) and summarizes them
// once; that work is done again here on the run's own frames, in the same
// process, and timed alone. simulate() without it takes the difference.
void loads_cost(const std::string& file, int repeat) {
  const cot::Scenario scenario = cot::load_scenario(file);
  const cot::MassProperties mass = cot::compute_mass_properties(scenario);
  const double sim = best_seconds(repeat, [&] { cot::simulate(scenario, mass); });
  const cot::Trajectory run = cot::simulate(scenario, mass);
  const cot::LoadsSummary& summary = *run.summary.loads;

  cot::physics::BodySpec spec;
  spec.mass = mass.system.mass;
  spec.p_PC_P = mass.system.com;
  spec.I_C_P = mass.system.inertia;
  std::vector<cot::Mat3> inertia;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) inertia.push_back(scenario.robot_inertia_P(i));
  const cot::LoadsModel model{summary.grip_points, summary.grip_point_sources};
  const auto& pd = std::get<cot::controllers::PdGains>(scenario.controller);
  cot::SteadyStateInputs inputs;
  inputs.kp = pd.kp;
  inputs.kd = pd.kd;
  for (std::size_t i = 0; i < scenario.robots.size(); ++i) inputs.active.push_back(i);

  cot::Trajectory again = run;
  const double loads = best_seconds(repeat, [&] {
    // Fresh columns, so that they grow as the run's do.
    again.grip_forces = {};
    again.grip_moments = {};
    again.internal_force = {};
    const cot::GripLoads grip(scenario.robot_mass, inertia, summary.grip_points, mass.payload.com);
    for (std::size_t k = 0; k < run.frame_count(); ++k) {
      cot::physics::BodyState state;
      state.X_WP = run.payload_pose(k);
      state.w_W = state.X_WP.linear() * run.payload_angular_velocity[k];
      const auto acc = cot::physics::accelerations(spec, state, run.robot_forces[k], run.robot_positions[k]);
      grip.record({state.X_WP, state.com_position(spec), acc.a_WC, acc.alpha_W, state.w_W}, run.robot_positions[k],
                  run.robot_forces[k], &again);
    }
    cot::summarize_loads(again, model, inputs);
  });
  // Writing the file: the load columns are about as many numbers as the
  // robot columns. A trajectory without them is written as before loads.
  cot::Trajectory without = run;
  without.grip_forces = {};
  without.grip_moments = {};
  without.internal_force = {};
  without.summary.loads.reset();
  const auto out_dir = std::filesystem::temp_directory_path() / "cotransport-bench-loads";
  std::filesystem::create_directories(out_dir);
  const double write = best_seconds(repeat, [&] { cot::write_trajectory_file(out_dir, run, scenario, mass); });
  const double write_without =
      best_seconds(repeat, [&] { cot::write_trajectory_file(out_dir, without, scenario, mass); });
  std::filesystem::remove_all(out_dir);
  const double per_step = 1e9 / static_cast<double>(cot::step_count(scenario.simulation));
  std::printf("%-28.28s %10.0f %10.1f %8.3f %10.0f %10.0f %8.3f\n", scenario.name.c_str(), sim * per_step,
              loads * per_step, sim / (sim - loads), write * per_step, write_without * per_step,
              (sim + write) / (sim - loads + write_without));
}

// The cost per step of obstacles the team never touches: Bullet's broadphase
// and, at each recorded frame, the clearance. Spheres of 0.3 m on a 1 m
// grid in the plane 3 m above the team's start, the first `count` of a
// 10 × 10 grid; the runs are otherwise the scenario's.
void obstacles_cost(const std::string& file, int repeat) {
  const nlohmann::json base = cot::read_json_file(file);
  const Vec3 start = cot::parse_scenario(base, file).payload.position;
  std::printf("%-28s %10s %10s %8s\n", "scenario", "obstacles", "ns/step", "ratio");
  double none = 0.0;
  for (const int count : {0, 1, 10, 100}) {
    nlohmann::json doc = base;
    if (count > 0) doc["obstacles"] = nlohmann::json::array();
    for (int k = 0; k < count; ++k)
      doc["obstacles"].push_back(
          {{"shape", {{"type", "sphere"}, {"radius", 0.3}}},
           {"position", {start.x() - 4.5 + (k % 10), start.y() - 4.5 + (k / 10), start.z() + 3.0}}});
    const cot::Scenario scenario = cot::parse_scenario(doc, file);
    const cot::MassProperties mass = cot::compute_mass_properties(scenario);
    const double seconds = best_seconds(repeat, [&] { cot::simulate(scenario, mass); });
    const double ns = 1e9 * seconds / static_cast<double>(cot::step_count(scenario.simulation));
    if (count == 0) none = ns;
    std::printf("%-28.28s %10d %10.0f %8.2f\n", scenario.name.c_str(), count, ns, ns / none);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> files;
  int repeat = 5;
  bool bare_only = false;
  bool effects = false;
  bool loads = false;
  bool obstacles = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--repeat" && i + 1 < argc)
      repeat = std::stoi(argv[++i]);
    else if (arg == "--bare")
      bare_only = true;
    else if (arg == "--effects")
      effects = true;
    else if (arg == "--loads")
      loads = true;
    else if (arg == "--obstacles")
      obstacles = true;
    else
      files.push_back(arg);
  }
  if (bare_only) {
    for (const auto& file : files) {
      const cot::Scenario scenario = cot::load_scenario(file);
      bare_bullet(scenario, cot::compute_mass_properties(scenario), cot::step_count(scenario.simulation));
    }
    return 0;
  }
  if (files.empty()) {
    const auto dir = std::filesystem::path(COTRANSPORT_SOURCE_DIR_FOR_BENCH) / "assets" / "scenarios";
    files = {(dir / "paper-2-box-4-asymmetric.json").string(), (dir / "paper-5-rock-10-uniform.json").string()};
  }
  if (effects) {
    for (const auto& file : files) effects_cost(file, repeat);
    return 0;
  }
  if (obstacles) {
    for (const auto& file : files) obstacles_cost(file, repeat);
    return 0;
  }
  if (loads) {
    std::printf("%-28s %10s %10s %8s %10s %10s %8s\n", "scenario", "sim ns", "loads ns", "ratio", "write ns", "w/o ns",
                "ratio");
    for (const auto& file : files) loads_cost(file, repeat);
    return 0;
  }
  const auto out_dir = std::filesystem::temp_directory_path() / "cotransport-bench";
  std::filesystem::create_directories(out_dir);
  std::printf("%-28s %6s %10s %10s %10s %10s %8s\n", "scenario", "steps", "bare ns", "loop ns", "sim ns", "run ns",
              "run/bare");
  for (const auto& file : files) {
    const cot::Scenario scenario = cot::load_scenario(file);
    const cot::MassProperties mass = cot::compute_mass_properties(scenario);
    const long long steps = cot::step_count(scenario.simulation);

    const double bare = best_seconds(repeat, [&] { bare_bullet(scenario, mass, steps); });
    // The physics loop alone: our RigidAssembly, inline PD, no recording.
    const double loop = best_seconds(repeat, [&] {
      cot::physics::BodySpec spec;
      spec.mass = mass.system.mass;
      spec.p_PC_P = mass.system.com;
      spec.I_C_P = mass.system.inertia;
      cot::physics::BodyState start;
      start.X_WP.translation() = scenario.payload.position;
      cot::physics::RigidAssembly body(spec, start);
      const auto& pd = std::get<cot::controllers::PdGains>(scenario.controller);
      for (long long n = 0; n < steps; ++n) {
        const auto state = body.state();
        for (const auto& robot : scenario.robots) {
          const Vec3 x = state.X_WP * robot.position;
          body.apply_force(-pd.kd * state.point_velocity(spec, x) - pd.kp * (x - scenario.target), x);
        }
        body.step(scenario.simulation.timestep);
      }
    });
    const double sim = best_seconds(repeat, [&] { cot::simulate(scenario, mass); });
    // The whole of `run --no-video`: load, mass properties, simulate, write.
    const double run = best_seconds(repeat, [&] {
      const cot::Scenario s = cot::load_scenario(file);
      const cot::MassProperties m = cot::compute_mass_properties(s);
      cot::write_trajectory_file(out_dir, cot::simulate(s, m), s, m);
    });
    const double per_step = 1e9 / static_cast<double>(steps);
    std::printf("%-28.28s %6lld %10.0f %10.0f %10.0f %10.0f %8.2f\n", scenario.name.c_str(), steps, bare * per_step,
                loop * per_step, sim * per_step, run * per_step, run / bare);
  }
  std::filesystem::remove_all(out_dir);
  return 0;
}
