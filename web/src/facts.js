// The facts panel: one table row per fact, one column per run. Every value
// comes from the file and goes in as text; a list of values as a list.
// Runs with robot effects add theirs (docs/trajectory-format.md, `summary.effects`),
// runs with gripper loads theirs (`summary.loads`): the peaks and when;
// runs with a moving target its waypoints, runs with obstacles the least
// clearance, the contacts and the outcome (`summary.obstacles`).

import { formatNumber, formatMetres, shortNames } from './plots.js';
import { showsEnvelopes } from './robot_envelope.js';
import { faultMarks, thrustLimit } from './effects.js';

const FACTS = [
  ['Name', (run) => run.name],
  ['Robots N', (run) => String(run.robotCount)],
  ['Controller', (run) => describeController(run.scenario.controller)],
  ['Payload mass', (run) => kilograms(run.massProperties?.payload?.mass ?? run.scenario.payload?.mass)],
  ['Robot mass (each)', (run) => kilograms(run.scenario.robot?.mass)],
  ['System mass', (run) => kilograms(run.massProperties?.system?.mass)],
  ['Predicted |e_o*| = |ρ_o|/N', (run) => formatMetres(run.summary.predicted_error_norm)],
  ['Final |e_o|', (run) => formatMetres(run.summary.final_error_norm)],
  ['Settled', (run) => (run.summary.settled ? 'yes' : 'no')],
  ['Settling time', (run) => (typeof run.summary.settling_time === 'number' ? seconds(run.summary.settling_time) : '—')],
  ['Simulated time', (run) => seconds(run.t[run.count - 1])],
  ['Frames', (run) => String(run.count)],
];

// Rows for runs with robot effects; '—' in the column of a run without.
const EFFECT_FACTS = [
  ['Effects in force', (effects) => effects.in_force.join(', ') || 'none'],
  ['Prediction', (effects) => String(effects.prediction)],
  ['Thrust limit (robot frame)', (effects, run) => {
    const limit = thrustLimit(run);
    return limit ? `x ${newtons(limit[0])}, y ${newtons(limit[1])}, z ${newtons(limit[2])}` : 'none';
  }],
  ['Faults', (effects) => (effects.faults.length === 0 ? 'none' : effects.faults.map(describeFault))],
  ['Sensing noise, final window', (effects) => (effects.noise ? describeNoise(effects.noise) : 'none')],
];

// Per robot: peak |f| per axis of its own frame against its limit, the
// share of its control updates clipped, the impulse, and its fault.
function robotFacts(effects, run, i) {
  const thrust = effects.robots[i];
  if (!thrust) return '—';
  const limit = thrustLimit(run);
  const peak = thrust.peak_force.map((value, j) => `${'xyz'[j]} ${newtons(value)}${limit ? ` of ${formatNumber(limit[j])}` : ''}`);
  const facts = [`peak |f|: ${peak.join(', ')}`, `clipped: ${formatNumber(100 * thrust.clipped_share)} % of updates`,
    `impulse ∫|f| dt: ${formatNumber(thrust.impulse)} N·s`];
  for (const fault of faultMarks(run)) if (fault.robot === i) facts.push(`${fault.mode} from ${seconds(fault.time)}`);
  return facts;
}

// Rows for runs with gripper loads; '—' in the column of a run without.
const LOAD_FACTS = [
  ['Peak internal force ‖F_int‖', (loads) => `${newtons(loads.peak_internal_force)} at ${seconds(loads.peak_internal_force_time)}`],
  ['Final internal force', (loads) => (typeof loads.final_internal_force === 'number' ? newtons(loads.final_internal_force) : '—')],
  ['Grasp', (loads) => (loads.grasp ? `rank ${loads.grasp.rank}: ${loads.grasp.case}` : '—')],
  ['Steady-state grip forces', (loads) => String(loads.steady_state ?? '—')],
];

// Rows for runs with obstacles; '—' in the column of a run without.
const OBSTACLE_FACTS = [
  ['Outcome', (o) => String(o.outcome)],
  ['Least clearance', (o) => `${formatMetres(o.min_clearance)} at ${seconds(o.min_clearance_time)}`],
  ['Contacts', (o) => (typeof o.first_contact_time !== 'number' ? 'none'
    : [`first at ${seconds(o.first_contact_time)}`, `${o.contact_events} contact events`, `peak normal force ${newtons(o.peak_normal_force)}`,
      ...(typeof o.contact_impulse === 'number' ? [`impulse ${formatNumber(o.contact_impulse)} N·s`] : [])])],
  ['Safety clearance', (o, run) => (run.obstacles.safetyClearance === null ? 'no safety stage' : formatMetres(run.obstacles.safetyClearance))],
];

// "3 waypoints, linear: (0, 0, 0) at 0 s, …".
function describeReference(reference) {
  const points = reference.waypoints.map((w) => `(${w.position.map(formatNumber).join(', ')}) at ${seconds(w.time)}`);
  return [`${reference.waypoints.length} waypoint${reference.waypoints.length === 1 ? '' : 's'}, ${reference.interpolation}`, ...points];
}

// Per robot: its peak |F_i| and when, and its final |F_i| against the prediction.
function robotLoadFacts(loads, i) {
  const robot = loads.robots[i];
  if (!robot) return '—';
  const facts = [`peak |F|: ${newtons(robot.peak_grip_force)} at ${seconds(robot.peak_grip_force_time)}`];
  if (Array.isArray(robot.final_grip_force)) {
    const predicted = Array.isArray(robot.predicted_grip_force) ? ` (predicted ${newtons(Math.hypot(...robot.predicted_grip_force))})` : '';
    facts.push(`final |F|: ${newtons(Math.hypot(...robot.final_grip_force))}${predicted}`);
  }
  if (typeof robot.peak_grip_moment === 'number') facts.push(`peak |M|: ${formatNumber(robot.peak_grip_moment)} N·m at ${seconds(robot.peak_grip_moment_time)}`);
  return facts;
}

export function fillFacts(table, runs, runColors) {
  table.replaceChildren();
  if (runs.length > 1) {
    const head = table.createTHead().insertRow();
    head.append(document.createElement('th'));
    const names = shortNames(runs);
    runs.forEach((run, r) => {
      const th = document.createElement('th');
      th.textContent = names.get(run);
      th.title = run.title;
      th.style.borderBottomColor = runColors[r];
      head.append(th);
    });
  }
  const body = table.createTBody();
  const addRow = (label, valueOf) => {
    const row = body.insertRow();
    row.dataset.fact = label;
    const th = document.createElement('th');
    th.textContent = label;
    row.append(th);
    for (const run of runs) fillCell(row.insertCell(), valueOf(run));
  };
  for (const [label, valueOf] of FACTS) addRow(label, valueOf);
  addRow('Warnings', (run) => {
    const list = Array.isArray(run.summary.warnings) ? run.summary.warnings.map(String) : [];
    return list.length === 0 ? 'none' : list;
  });
  if (runs.some((run) => run.reference)) addRow('Moving target', (run) => (run.reference ? describeReference(run.reference) : 'fixed'));
  if (runs.some((run) => run.obstacles)) {
    for (const [label, valueOf] of OBSTACLE_FACTS) addRow(label, (run) => (run.obstacles ? valueOf(run.obstacles.summary, run) : '—'));
  }
  if (runs.some((run) => run.loads)) {
    const ofLoads = (valueOf) => (run) => (run.loads ? valueOf(run.loads.summary, run) : '—');
    for (const [label, valueOf] of LOAD_FACTS) addRow(label, ofLoads(valueOf));
    addRobotRows(addRow, runs.filter((run) => run.loads), 'grip force', ofLoads((loads, run) => teamLoadFacts(loads, run)),
      (i) => ofLoads((loads) => robotLoadFacts(loads, i)));
  }
  if (!runs.some((run) => run.summary.effects)) return;
  const ofEffects = (valueOf) => (run) => (run.summary.effects ? valueOf(run.summary.effects, run) : '—');
  for (const [label, valueOf] of EFFECT_FACTS) addRow(label, ofEffects(valueOf));
  addRobotRows(addRow, runs.filter((run) => run.summary.effects), 'thrust', ofEffects((effects, run) => teamThrustFacts(effects, run)),
    (i) => ofEffects((effects, run) => robotFacts(effects, run, i)));
}

// One row per robot (`robotValue(i)`), or, where a run's team is larger than
// the plots show robot by robot, one row for the team (`teamValue`): a
// thousand rows are a page nobody reads.
function addRobotRows(addRow, runs, what, teamValue, robotValue) {
  if (runs.some((run) => showsEnvelopes(run.robotCount))) {
    addRow(`Robots' ${what}`, teamValue);
    return;
  }
  const robots = Math.max(...runs.map((run) => run.robotCount));
  for (let i = 0; i < robots; i++) addRow(`Robot ${i} ${what}`, robotValue(i));
}

// A team's peak |F_i|: the largest and which robot, and the spread of the robots' peaks.
function teamLoadFacts(loads, run) {
  const peaks = loads.robots.map((robot) => robot.peak_grip_force);
  const top = largestAt(peaks);
  return [`largest peak |F|: ${newtons(peaks[top])}, robot ${top} at ${seconds(loads.robots[top].peak_grip_force_time)}`,
    `robots' peaks: ${spread(peaks, newtons)} (${run.robotCount} robots)`];
}

// A team's thrust: the largest peak |f| per axis and which robot, and the spread of the clipped shares.
function teamThrustFacts(effects, run) {
  const limit = thrustLimit(run);
  const peaks = [0, 1, 2].map((j) => {
    const values = effects.robots.map((robot) => robot.peak_force[j]);
    const top = largestAt(values);
    return `${'xyz'[j]} ${newtons(values[top])}${limit ? ` of ${formatNumber(limit[j])}` : ''} (robot ${top})`;
  });
  const shares = effects.robots.map((robot) => 100 * robot.clipped_share);
  const faults = faultMarks(run);
  return [`largest peak |f|: ${peaks.join(', ')}`, `clipped: ${spread(shares, (v) => `${formatNumber(v)} %`)} of updates`,
    `faults: ${faults.length === 0 ? 'none' : faults.length}`];
}

function largestAt(values) {
  return values.reduce((best, v, i) => (v > values[best] ? i : best), 0);
}

// "least 1 N, median 2 N, greatest 3 N".
function spread(values, format) {
  const sorted = [...values].sort((a, b) => a - b);
  const middle = sorted.length >> 1;
  const median = sorted.length % 2 === 1 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
  return `least ${format(sorted[0])}, median ${format(median)}, greatest ${format(sorted.at(-1))}`;
}

// A value as text, or a list of values as a list.
function fillCell(cell, value) {
  if (!Array.isArray(value)) {
    cell.textContent = value;
    return;
  }
  const ul = document.createElement('ul');
  for (const item of value) {
    const li = document.createElement('li');
    li.textContent = item;
    ul.append(li);
  }
  cell.append(ul);
}

// "robot 2 off at 60 s" (and when it acted, where that is another time).
function describeFault(fault) {
  const asked = `robot ${fault.robot} ${fault.mode} at ${seconds(fault.time)}`;
  if (typeof fault.acted_at !== 'number') return `${asked}: after the run's end, never acted`;
  return fault.acted_at === fault.time ? asked : `${asked} (acted at ${seconds(fault.acted_at)})`;
}

function describeNoise(noise) {
  const [start, end] = noise.window;
  return [`window ${seconds(start)} to ${seconds(end)}`, `|mean e_o| ${formatMetres(noise.error_mean_norm)}`,
    `mean e_o (${noise.error_mean.map(formatNumber).join(', ')}) m`, `σ of e_o (${noise.error_std.map(formatNumber).join(', ')}) m`];
}

// Gains in the order the paper writes them; others follow as given.
const GAIN_ORDER = ['kp', 'ki', 'kd'];

// "pd: kp = 0.5, kd = 2" from {"type": "pd", "kd": 2, "kp": 0.5}.
function describeController(controller) {
  if (!controller || typeof controller !== 'object') return '—';
  const rank = (key) => (GAIN_ORDER.includes(key) ? GAIN_ORDER.indexOf(key) : GAIN_ORDER.length);
  const gains = Object.entries(controller)
    .filter(([key]) => key !== 'type')
    .sort(([a], [b]) => rank(a) - rank(b))
    .map(([key, value]) => `${key} = ${typeof value === 'number' ? formatNumber(value) : JSON.stringify(value)}`);
  return `${controller.type ?? '?'}: ${gains.join(', ')}`;
}

function kilograms(value) {
  return typeof value === 'number' ? `${formatNumber(value)} kg` : '—';
}

function newtons(value) {
  return `${formatNumber(value)} N`;
}

function seconds(value) {
  return `${formatNumber(value)} s`;
}
