// The facts panel: one table row per fact, one column per run. Every value
// comes from the file and goes in as text.

import { formatNumber, formatMetres } from './plots.js';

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

export function fillFacts(table, runs, runColors) {
  table.replaceChildren();
  if (runs.length > 1) {
    const head = table.createTHead().insertRow();
    head.append(document.createElement('th'));
    runs.forEach((run, r) => {
      const th = document.createElement('th');
      th.textContent = run.title;
      th.style.borderBottomColor = runColors[r];
      head.append(th);
    });
  }
  const body = table.createTBody();
  for (const [label, valueOf] of FACTS) {
    const row = body.insertRow();
    const th = document.createElement('th');
    th.textContent = label;
    row.append(th);
    for (const run of runs) row.insertCell().textContent = valueOf(run);
  }
  const warnings = body.insertRow();
  const th = document.createElement('th');
  th.textContent = 'Warnings';
  warnings.append(th);
  for (const run of runs) {
    const cell = warnings.insertCell();
    const list = Array.isArray(run.summary.warnings) ? run.summary.warnings : [];
    if (list.length === 0) {
      cell.textContent = 'none';
      continue;
    }
    const ul = document.createElement('ul');
    for (const warning of list) {
      const li = document.createElement('li');
      li.textContent = String(warning);
      ul.append(li);
    }
    cell.append(ul);
  }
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

function seconds(value) {
  return `${formatNumber(value)} s`;
}
