// What the viewer shows of a run's gripper loads (docs/trajectory-format.md,
// `summary.loads`), from its load columns (run.loads): each robot's |F_i|
// over time, the run's peak, the grip arrows' scale (as the video works it
// out: app/render/loads_overlay.cpp) and the colour of a robot by its load.

import look from '../look.json' with { type: 'json' };

// |F_i| of robot `i` at every frame.
export function gripForceMagnitudes(run, i) {
  const { count, robotCount } = run;
  const forces = run.loads.forces;
  const out = new Float32Array(count);
  for (let k = 0; k < count; k++) {
    const f = (k * robotCount + i) * 3;
    out[k] = Math.hypot(forces[f], forces[f + 1], forces[f + 2]);
  }
  return out;
}

// The largest |F_i| of any robot at any frame (N), as the summary gives it
// (known before the frames arrive).
export function peakGripForce(run) {
  return Math.max(0, ...run.loads.summary.robots.map((robot) => robot.peak_grip_force));
}

// Newtons per metre of grip arrow: the smallest 1, 2 or 5 × 10^k at least
// peak / (look.grip.peak_length × teamRadius), so that the run's largest
// force is drawn at most that long; 1 when no force acts.
export function gripNewtonsPerMetre(peak, teamRadius) {
  if (!(peak > 0)) return 1;
  const least = peak / (look.grip.peak_length * teamRadius);
  const decade = 10 ** Math.floor(Math.log10(least));
  for (const m of [1, 2, 5]) if (m * decade >= least * (1 - 1e-12)) return m * decade;
  return 10 * decade;
}

const LOAD_STOPS = look.grip.load_colors.map(rgbOf);

// The colour of a load `fraction` (0 to 1) of the run's peak: look.grip.load_colors
// evenly spaced from 0 to 1, blended linearly, as [r, g, b] from 0 to 1.
export function loadColour(fraction) {
  const x = Math.min(Math.max(fraction, 0), 1) * (LOAD_STOPS.length - 1);
  const j = Math.min(Math.floor(x), LOAD_STOPS.length - 2);
  const s = x - j;
  return [0, 1, 2].map((c) => LOAD_STOPS[j][c] * (1 - s) + LOAD_STOPS[j + 1][c] * s);
}

// The colour scale as a CSS gradient, for the key.
export function loadGradientCss() {
  return `linear-gradient(to right, ${look.grip.load_colors.join(', ')})`;
}

function rgbOf(hex) {
  return [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
}
