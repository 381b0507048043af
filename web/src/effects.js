// What the viewer shows of a run's robot effects (docs/scenario-format.md,
// "Robot effects"), from its effect columns (run.effects) and its summary:
// the faults that acted and when, each robot's state at a frame, and its
// thrust in its own frame, where its limits apply.

import look from '../look.json' with { type: 'json' };

export const ROBOT_STATES = ['active', 'off', 'stuck'];

// The faults that took effect during the run, each { robot, mode, time }, at
// the control update it acted at (a fault asked for after the run's end never
// acted, and is not marked), in time order.
// A fault's colour in the look, by its mode ("off" or "stuck").
export function faultColour(mode) {
  return mode === 'stuck' ? look.failed.stuck_color : look.failed.off_color;
}

export function faultMarks(run) {
  const faults = run.summary.effects?.faults;
  if (!Array.isArray(faults)) return [];
  return faults
    .filter((fault) => typeof fault.acted_at === 'number')
    .map((fault) => ({ robot: fault.robot, mode: fault.mode, time: fault.acted_at }))
    .sort((a, b) => a.time - b.time);
}

// The thrust limit [fx, fy, fz] (N) along each robot's own axes, or null.
export function thrustLimit(run) {
  const limit = run.geometry.thrust_limit;
  return Array.isArray(limit) && limit.length === 3 ? limit : null;
}

// Robot `i`'s applied thrust in its own frame B at every frame, as three
// columns (x, y, z): f_B = R_PBᵀ·R_WPᵀ·f_W, with R_WP the payload's
// orientation at the frame and R_PB the robot's fixed orientation in the
// payload (geometry.robots[i].orientation; identity when not given).
export function robotFrameThrust(run, i) {
  const { count, robotCount, orientation } = run;
  const forces = run.effects.forces;
  const robotOrientation = run.geometry.robots[i].orientation ?? [0, 0, 0, 1];
  const columns = [new Float32Array(count), new Float32Array(count), new Float32Array(count)];
  const inPayload = [0, 0, 0], inRobot = [0, 0, 0];
  for (let k = 0; k < count; k++) {
    const f = k * robotCount * 3 + i * 3;
    rotateByInverse(orientation, k * 4, forces[f], forces[f + 1], forces[f + 2], inPayload);
    rotateByInverse(robotOrientation, 0, inPayload[0], inPayload[1], inPayload[2], inRobot);
    for (let j = 0; j < 3; j++) columns[j][k] = inRobot[j];
  }
  return columns;
}

// Rᵀ·v for the unit quaternion q = [x, y, z, w] at q[offset]: v turned by the
// conjugate quaternion, v + 2w'(u×v) + 2u×(u×v) with u = −(x, y, z), w' = w.
function rotateByInverse(q, offset, vx, vy, vz, out) {
  const x = -q[offset], y = -q[offset + 1], z = -q[offset + 2], w = q[offset + 3];
  const cx = y * vz - z * vy, cy = z * vx - x * vz, cz = x * vy - y * vx;
  out[0] = vx + 2 * (w * cx + y * cz - z * cy);
  out[1] = vy + 2 * (w * cy + z * cx - x * cz);
  out[2] = vz + 2 * (w * cz + x * cy - y * cx);
}
