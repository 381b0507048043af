// Writes trajectory files that follow docs/trajectory-format.md exactly, for
// the browser tests and the load benchmark: a box payload carried by N robots
// on its faces, moving to the target along a damped curve while it turns
// back to level. The motion is made up; the layout of the file is not.

import { writeFileSync } from 'node:fs';

const BOX = [1.2, 0.8, 0.4];
const ROBOT_SIZE = 0.32;

// Options: name, title, robots (N), frames (K), rate (Hz), start ([x, y, z] of O at t = 0),
// meshPart (also give the payload a small mesh part on top, to draw a mesh),
// effects (robot effects as docs/trajectory-format.md writes them: a thrust
// limit the forces are clipped to, robot 1 turned in the payload, and robot 0
// off from the middle frame; see addEffects), loads (gripper loads laid out
// as docs/trajectory-format.md writes them, with made-up values; see addLoads),
// obstacles (a sphere beside the path, its clearance and a contact; see
// addObstacles), reference (a moving target from the start to the target; see addReference),
// surface (robots drawn uniformly by area over the box's surface, as a campaign's
// `"robots": {"surface": true}` places them, instead of around its sides; see
// surfaceLayout), robotSize (m).
export function makeTrajectory({ name = 'fixture', title = 'Fixture run', robots = 4, frames = 301, rate = 30,
  start = [2.0, 1.5, 1.0], meshPart = true, effects = false, loads = false, obstacles = false, reference = false,
  surface = false, robotSize = ROBOT_SIZE } = {}) {
  const timestep = 0.002;
  const stepsPerFrame = Math.round(1 / (rate * timestep));
  const robotPoints = surface ? surfaceLayout(robots, robotSize) : robotLayout(robots, robotSize);
  const rho = robotPoints.reduce((sum, p) => sum.map((s, j) => s + p.position[j]), [0, 0, 0]);
  const predicted = rho.map((v) => -v / robots);
  const target = [0, 0, 0];
  const columns = { t: [], payload_position: [], payload_orientation: [], payload_velocity: [],
    payload_angular_velocity: [], robot_positions: [], robot_forces: [], lyapunov: [] };
  const duration = (frames - 1) * stepsPerFrame * timestep;
  for (let k = 0; k < frames; k++) {
    const t = k * stepsPerFrame * timestep;
    const decay = Math.exp(-6 * t / duration);
    const swing = Math.cos(3 * Math.PI * t / duration);
    const position = start.map((s, j) => target[j] + predicted[j] + (s - predicted[j]) * decay * swing);
    const euler = [0.39 * decay, 0.31 * decay * swing, 0.52 * decay];
    const q = quaternionFromEuler(euler);
    // Velocities by finite difference and the PD forces they give: made up, but
    // with as many digits as real ones, so the file has a real file's size.
    const previous = k > 0 ? columns.payload_position[k - 1] : position;
    const dt = stepsPerFrame * timestep;
    const velocity = position.map((v, j) => (v - previous[j]) / dt);
    const robotPositions = robotPoints.map((p) => add(position, rotate(q, p.position)));
    columns.t.push(round(t, 9));
    columns.payload_position.push(position.map((v) => round(v, 6)));
    columns.payload_orientation.push(q.map((v) => round(v, 9)));
    columns.payload_velocity.push(velocity.map((v) => round(v, 6)));
    columns.payload_angular_velocity.push(euler.map((v) => round(-v / duration, 6)));
    columns.robot_positions.push(robotPositions.map((x) => x.map((v) => round(v, 6))));
    columns.robot_forces.push(robotPositions.map((x) => x.map((v, j) => round(-2 * velocity[j] - 0.5 * (v - target[j]), 6))));
    columns.lyapunov.push(round(decay, 9));
  }
  const last = columns.payload_position[frames - 1];
  const finalError = last.map((v, j) => v - target[j]);
  const norm = (v) => Math.hypot(...v);
  const doc = {
    format: 'cotransport.trajectory/1',
    name,
    title,
    summary: {
      robot_count: robots, steps: (frames - 1) * stepsPerFrame, final_time: duration,
      final_error: finalError, final_error_norm: norm(finalError),
      predicted_error: predicted, predicted_error_norm: norm(rho) / robots, rho_o: rho,
      final_orientation: [0, 0, 0], settled: false, settling_time: null,
      settle_rule: { speed: 1e-4, angular_speed: 1e-4, centroid_error: 1e-4, position_band: 1e-3, angle_band: 1e-3 },
      warnings: robots === 1 ? ['one robot: rotation about any axis through the robot is undamped'] : [],
    },
    scenario: {
      format: 'cotransport.scenario/1', name, title,
      payload: { shape: { type: 'box', size: BOX }, mass: 20, position: start, orientation: [0.39, 0.31, 0.52],
        velocity: [0, 0, 0], angular_velocity: [0, 0, 0] },
      robot: { mass: 9.58, size: robotSize },
      robots: robotPoints.map((p) => ({ position: p.position, grip: p.grip })),
      controller: { type: 'pd', kp: 0.5, kd: 2 },
      target,
      simulation: { duration, timestep, output_rate: rate },
    },
    mass_properties: {
      payload: { mass: 20, center_of_mass: [0, 0, 0], inertia: [[1.33, 0, 0], [0, 2.67, 0], [0, 0, 3.47]] },
      system: { mass: 20 + 9.58 * robots, center_of_mass: rho.map((v) => v * 9.58 / (20 + 9.58 * robots)),
        inertia: [[1, 0, 0], [0, 1, 0], [0, 0, 1]] },
    },
    geometry: {
      payload_com: [0, 0, 0],
      robot_size: robotSize,
      robots: robotPoints.map((p) => ({ position: p.position, grip: p.grip })),
      payload_parts: [
        { type: 'box', size: BOX, position: [0, 0, 0], orientation: [0, 0, 0, 1] },
        ...(meshPart ? [{ type: 'mesh', position: [0, 0, BOX[2] / 2], orientation: [0, 0, 0, 1],
          vertices: [[-0.2, -0.2, 0], [0.2, -0.2, 0], [0.2, 0.2, 0], [-0.2, 0.2, 0], [0, 0, 0.25]],
          triangles: [[0, 2, 1], [0, 3, 2], [0, 1, 4], [1, 2, 4], [2, 3, 4], [3, 0, 4]] }] : []),
      ],
    },
    frames: { count: frames, ...columns },
  };
  if (effects) addEffects(doc);
  if (loads) addLoads(doc);
  if (obstacles) addObstacles(doc);
  if (reference) addReference(doc);
  return doc;
}

// The obstacle of a run with obstacles: a sphere off the path, its safety clearance (m),
// and the frames [from, to) in which the payload touches it.
export const FIXTURE_OBSTACLE = { name: 'rock', type: 'sphere', radius: 0.3, position: [1.2, -1.0, 0.2], orientation: [0, 0, 0, 1] };
export const FIXTURE_SAFETY_CLEARANCE = 0.25;
export const fixtureContactFrames = (count) => [Math.floor(count / 3), Math.floor(count / 3) + 4];
// The frame whose interval holds a short impact, shorter than the frames'
// spacing: in its frames.contacts_between, not its contacts.
export const fixtureImpactFrame = (count) => Math.floor(count * 0.9);

// Adds a sphere obstacle to `doc`: a clearance that is the distance of O to
// its surface less 0.5 m (made up, at least 0), a contact at the sphere's
// point nearest O in the frames fixtureContactFrames gives (and the clearance
// 0 there), a short impact there between frame fixtureImpactFrame and the
// next, a safety stage, and the summary of them.
function addObstacles(doc) {
  const { frames } = doc;
  const o = FIXTURE_OBSTACLE;
  doc.geometry.obstacles = [o];
  doc.scenario.obstacles = [{ name: o.name, shape: { type: 'sphere', radius: o.radius }, position: o.position, orientation: [0, 0, 0] }];
  doc.scenario.safety = { type: 'barrier', clearance: FIXTURE_SAFETY_CLEARANCE, rate: 1 };
  const [from, to] = fixtureContactFrames(frames.count);
  frames.clearance = [];
  frames.clearance_pair = [];
  const impact = fixtureImpactFrame(frames.count);
  frames.contacts = [];
  frames.contacts_between = [];
  for (let k = 0; k < frames.count; k++) {
    const away = frames.payload_position[k].map((v, j) => v - o.position[j]);
    const distance = Math.hypot(...away);
    const touching = k >= from && k < to;
    frames.clearance.push(touching ? 0 : round(Math.max(distance - o.radius - 0.5, 0), 6));
    frames.clearance_pair.push({ obstacle: 0, part: 'payload' });
    const normal = away.map((v) => v / distance);
    const contact = (force) => [{ obstacle: 0, part: 'payload', point: o.position.map((v, j) => round(v + o.radius * normal[j], 6)),
      normal: normal.map((v) => round(v, 6)), force }];
    frames.contacts.push(touching ? contact(2.5) : []);
    frames.contacts_between.push(k === impact ? contact(40) : []);
  }
  const least = frames.clearance.reduce((best, v, k) => (v < frames.clearance[best] ? k : best), 0);
  const pair = { obstacle: 0, part: 'payload' };
  doc.summary.obstacles = { min_clearance: frames.clearance[least], min_clearance_time: frames.t[least], min_clearance_pair: pair,
    first_contact_time: frames.t[from], first_contact_pair: pair, contact_events: 2, peak_normal_force: 40,
    peak_normal_force_time: frames.t[impact], contact_impulse: 0.4, ends_in_contact: false, outcome: 'blocked' };
}

// Makes `doc`'s target a moving one: three waypoints, linear, from O's start
// at t = 0 up through a point 0.6 m above the middle of the way (off the
// payload's straight path, so that the reference path shows beside it) to
// the target at the end; and r(t) per frame.
function addReference(doc) {
  const { frames } = doc;
  const start = frames.payload_position[0], end = doc.scenario.target, duration = frames.t[frames.count - 1];
  const middle = start.map((v, j) => (v + end[j]) / 2 + (j === 2 ? 0.6 : 0));
  const waypoints = [{ time: 0, position: start }, { time: duration / 2, position: middle }, { time: duration, position: end }];
  doc.reference = { interpolation: 'linear', waypoints };
  doc.scenario.target = { waypoints, interpolation: 'linear' };
  frames.reference_position = frames.t.map((t) => {
    const [a, b] = t < duration / 2 ? [waypoints[0], waypoints[1]] : [waypoints[1], waypoints[2]];
    const s = (t - a.time) / (b.time - a.time);
    return a.position.map((v, j) => round(v + (b.position[j] - v) * s, 6));
  });
}

// Adds gripper loads to `doc`, synthetic: each robot's grip force is its
// applied force (as if the robots did not accelerate), the internal force the
// spread of the grip forces about their mean; the summary's peaks are the
// frames' own, so that a test can check them.
function addLoads(doc) {
  const { frames, geometry } = doc;
  const robots = geometry.robots.length;
  frames.grip_forces = frames.robot_forces.map((row) => row.map((f) => [...f]));
  frames.grip_moments = frames.robot_forces.map((row) => row.map(() => [0, 0, 0]));
  frames.internal_force = frames.grip_forces.map((row) => {
    const mean = [0, 1, 2].map((j) => row.reduce((sum, f) => sum + f[j], 0) / robots);
    return round(Math.sqrt(row.reduce((sum, f) => sum + f.reduce((s, v, j) => s + (v - mean[j]) ** 2, 0), 0)), 6);
  });
  const peakOf = (values) => values.reduce((best, v, k) => (v > values[best] ? k : best), 0);
  const peakInternal = peakOf(frames.internal_force);
  doc.summary.loads = {
    grip_points: geometry.robots.map((robot) => robot.grip),
    grip_point_sources: geometry.robots.map(() => 'scenario'),
    grasp: { rank: 6, case: 'full rank' },
    robots: geometry.robots.map((_, i) => {
      const magnitudes = frames.grip_forces.map((row) => Math.hypot(...row[i]));
      const k = peakOf(magnitudes);
      const final = frames.grip_forces[frames.count - 1][i];
      return { peak_grip_force: magnitudes[k], peak_grip_force_time: frames.t[k], peak_grip_moment: 0, peak_grip_moment_time: 0,
        final_grip_force: final, predicted_grip_force: i === 0 ? null : final.map((v) => 1.1 * v),
        steady_state_tolerance: i === 0 ? null : 0.05, internal_share: 1 / robots };
    }),
    peak_internal_force: frames.internal_force[peakInternal], peak_internal_force_time: frames.t[peakInternal],
    final_internal_force: frames.internal_force[frames.count - 1],
    steady_state: 'F_i* = −kp·R_final·(p_i − p̄), p̄ the centroid of the active robots',
  };
}

// The thrust limit (N, per axis of each robot's frame) of a run with effects.
export const FIXTURE_THRUST_LIMIT = [0.8, 0.4, 0.5];
// Robot 1's frame in the payload: a quarter turn about z, [x, y, z, w].
export const FIXTURE_ROBOT_TURN = [0, 0, Math.SQRT1_2, Math.SQRT1_2];

// Adds robot effects to `doc`: its forces, as commanded, clipped per axis of
// each robot's own frame to FIXTURE_THRUST_LIMIT (marked clipped where that
// changed them); robot 1 turned by FIXTURE_ROBOT_TURN; robot 0 off (state 1,
// no force) from the middle frame on; and the summary of those effects.
function addEffects(doc) {
  const { frames, geometry } = doc;
  const limit = FIXTURE_THRUST_LIMIT;
  geometry.thrust_limit = limit;
  geometry.robots[1].orientation = FIXTURE_ROBOT_TURN;
  const faultFrame = Math.floor(frames.count / 2);
  const faultTime = frames.t[faultFrame];
  frames.robot_commanded_forces = frames.robot_forces;
  frames.robot_forces = [];
  frames.robot_states = [];
  frames.robot_clipped = [];
  for (let k = 0; k < frames.count; k++) {
    const q = frames.payload_orientation[k];
    const states = [], clipped = [], applied = [];
    frames.robot_commanded_forces[k].forEach((force, i) => {
      const off = i === 0 && k >= faultFrame;
      const turn = geometry.robots[i].orientation ?? [0, 0, 0, 1];
      // f_B = R_PBᵀ·R_WPᵀ·f_W, clipped, and back: f_W = R_WP·R_PB·f_B.
      const inRobot = rotate(conjugate(turn), rotate(conjugate(q), force));
      const held = inRobot.map((v, j) => Math.max(-limit[j], Math.min(limit[j], v)));
      const wasClipped = held.some((v, j) => v !== inRobot[j]);
      states.push(off ? 1 : 0);
      clipped.push(!off && wasClipped ? 1 : 0);
      applied.push(off ? [0, 0, 0] : rotate(q, rotate(turn, held)).map((v) => round(v, 6)));
    });
    frames.robot_forces.push(applied);
    frames.robot_states.push(states);
    frames.robot_clipped.push(clipped);
  }
  const robots = geometry.robots.length;
  doc.summary.effects = {
    in_force: ['thrust_limit', 'faults'],
    prediction: 'active robots (1 off)',
    faults: [{ robot: 0, mode: 'off', time: faultTime, acted_at: faultTime }],
    robots: Array.from({ length: robots }, (_, i) => ({ peak_force: limit.map((v) => v * (i + 1) / robots), clipped_share: 0.25 * (i % 5), impulse: 3.5 + i })),
  };
}

function conjugate([x, y, z, w]) {
  return [-x, -y, -z, w];
}

export function writeTrajectory(path, options) {
  writeFileSync(path, JSON.stringify(makeTrajectory(options)));
}

// Robots around the box's side faces, centres just outside, grips on the faces;
// the layout is lopsided on purpose so that ρ_o ≠ 0.
function robotLayout(count, robotSize) {
  const half = BOX.map((v) => v / 2);
  const out = [];
  for (let i = 0; i < count; i++) {
    const angle = (2 * Math.PI * i) / count + 0.3;
    const c = Math.cos(angle), s = Math.sin(angle);
    // Scale the direction to reach the box side it points at.
    const reach = Math.min(half[0] / Math.abs(c || 1e-9), half[1] / Math.abs(s || 1e-9));
    const grip = [c * reach, s * reach, (i % 3 - 1) * 0.1];
    const outward = Math.abs(c) * half[1] > Math.abs(s) * half[0] ? [Math.sign(c), 0, 0] : [0, Math.sign(s), 0];
    const gap = robotSize / 2 + 0.08;
    out.push({ grip, position: grip.map((v, j) => v + outward[j] * gap) });
  }
  return out;
}

// Robots on the box's surface as app/scenario/payload_surface.cpp's
// place_robots_on_surface puts them: grips drawn uniformly by area (a face
// chosen by its area, then a point uniform in it), each centre robotSize/2
// out along the face's normal. From a fixed seed, so the file is the same
// every time.
export function surfaceLayout(count, robotSize) {
  const half = BOX.map((v) => v / 2);
  const faces = [];
  for (let axis = 0; axis < 3; axis++) {
    for (const sign of [1, -1]) faces.push({ axis, sign, area: BOX[(axis + 1) % 3] * BOX[(axis + 2) % 3] });
  }
  const total = faces.reduce((sum, face) => sum + face.area, 0);
  let state = 12345;
  const uniform = () => {  // a 32-bit linear congruential generator (Numerical Recipes'): the same numbers everywhere
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    return state / 4294967296;
  };
  return Array.from({ length: count }, () => {
    let pick = uniform() * total;
    const face = faces.find((f) => (pick -= f.area) < 0) ?? faces.at(-1);
    const grip = [0, 1, 2].map((j) => (j === face.axis ? face.sign * half[j] : (2 * uniform() - 1) * half[j]));
    const position = grip.map((v, j) => (j === face.axis ? v + face.sign * robotSize / 2 : v));
    return { grip: grip.map((v) => round(v, 6)), position: position.map((v) => round(v, 6)) };
  });
}

// R = Rz(ψ)·Ry(θ)·Rx(φ) as [x, y, z, w].
function quaternionFromEuler([roll, pitch, yaw]) {
  const [cr, sr] = [Math.cos(roll / 2), Math.sin(roll / 2)];
  const [cp, sp] = [Math.cos(pitch / 2), Math.sin(pitch / 2)];
  const [cy, sy] = [Math.cos(yaw / 2), Math.sin(yaw / 2)];
  return [sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy];
}

function rotate([x, y, z, w], v) {
  // v + 2w(q×v) + 2q×(q×v)
  const u = [y * v[2] - z * v[1], z * v[0] - x * v[2], x * v[1] - y * v[0]];
  const uu = [y * u[2] - z * u[1], z * u[0] - x * u[2], x * u[1] - y * u[0]];
  return v.map((vj, j) => vj + 2 * w * u[j] + 2 * uu[j]);
}

function add(a, b) {
  return a.map((v, j) => v + b[j]);
}

// Rounded to `digits` decimals, as the format rounds frames.
function round(value, digits) {
  return Number(value.toFixed(digits));
}
