// What the campaign report draws, worked out from the campaign's files
// (docs/campaign-format.md): summary.json read and checked, results.csv
// parsed, the curves of final error against N or a grid key, and histograms. No DOM here,
// so that Node.js tests it.

import { runNameProblem } from './run_names.js';

export const SUMMARY_FORMAT = 'cotransport.campaign-summary/1';
export const GRID_N_KEY = 'robots.count';

const isObject = (value) => value !== null && typeof value === 'object' && !Array.isArray(value);
const isNumberOrNull = (value) => value === null || (typeof value === 'number' && Number.isFinite(value));

function fail(path, what) {
  throw new Error(`summary.json: ${path} ${what}`);
}

// summary.json's text, parsed and checked as far as the report reads it.
// @throws Error naming the key path and the bad value.
export function readSummary(text) {
  let summary;
  try {
    summary = JSON.parse(text);
  } catch (error) {
    throw new Error(`summary.json: not valid JSON (${error.message})`);
  }
  if (!isObject(summary)) throw new Error('summary.json: not a JSON object');
  if (summary.format !== SUMMARY_FORMAT) {
    fail('format', `is ${JSON.stringify(summary.format)}; this report reads "${SUMMARY_FORMAT}" only`);
  }
  for (const key of ['grid_keys', 'columns', 'cells']) {
    if (!Array.isArray(summary[key])) fail(key, `is ${JSON.stringify(summary[key])}, not a list`);
  }
  if (summary.cells.length === 0) fail('cells', 'is empty');
  summary.cells.forEach((cell, i) => {
    const at = `cells[${i}]`;
    if (!isObject(cell)) fail(at, 'is not an object');
    if (!Number.isInteger(cell.cell)) fail(`${at}.cell`, `is ${JSON.stringify(cell.cell)}, not an integer`);
    if (!isObject(cell.grid)) fail(`${at}.grid`, 'is not an object');
    for (const key of summary.grid_keys) if (!(key in cell.grid)) fail(`${at}.grid`, `has no ${JSON.stringify(key)}`);
    if (cell.N !== null && !Number.isInteger(cell.N)) fail(`${at}.N`, `is ${JSON.stringify(cell.N)}, not an integer or null`);
    if (cell.failures !== undefined && (!isObject(cell.failures) ||
        !Object.values(cell.failures).every((n) => Number.isInteger(n) && n >= 0))) {
      fail(`${at}.failures`, `is ${JSON.stringify(cell.failures)}, not counts by kind`);
    }
    if (!isNumberOrNull(cell.settled_fraction)) fail(`${at}.settled_fraction`, `is ${JSON.stringify(cell.settled_fraction)}, not a number`);
    if (!isObject(cell.stats)) fail(`${at}.stats`, 'is not an object');
    for (const [column, stats] of Object.entries(cell.stats)) {
      for (const name of STAT_NAMES) {
        if (!isObject(stats) || !isNumberOrNull(stats[name])) {
          fail(`${at}.stats.${column}.${name}`, `is ${JSON.stringify(stats?.[name])}, not a number or null`);
        }
      }
    }
    if (cell.theory !== null && cell.theory !== undefined &&
        (!isObject(cell.theory) || !isNumberOrNull(cell.theory.predicted_error_norm_mean))) {
      fail(`${at}.theory`, 'is neither null nor {"predicted_error_norm_mean": number or null}');
    }
    if (cell.warnings !== undefined) {
      if (!isObject(cell.warnings)) fail(`${at}.warnings`, 'is not an object of warning code → share');
      for (const [code, share] of Object.entries(cell.warnings)) {
        if (typeof share !== 'number') fail(`${at}.warnings.${code}`, `is ${JSON.stringify(share)}, not a number`);
      }
    }
    if (!Array.isArray(cell.kept ?? [])) fail(`${at}.kept`, 'is not a list');
  });
  return summary;
}

// The statistics summary.json gives per column, in the order the table shows them.
export const STAT_NAMES = ['count', 'mean', 'median', 'p5', 'p95', 'max'];

// results.csv's text as { header, rows }: each row an object by column name,
// numbers as numbers, empty fields as null, anything else as its text.
// Fields may be quoted as RFC 4180 quotes them.
// @throws Error naming the line when a row's length differs from the header's.
export function parseResults(text, file = 'results.csv') {
  const records = csvRecords(text);
  if (records.length === 0) throw new Error(`${file}: empty, not even a header`);
  const header = records[0];
  for (const column of ['cell', 'trial']) {
    if (!header.includes(column)) throw new Error(`${file}: the header has no "${column}" column`);
  }
  const rows = records.slice(1).map((fields, i) => {
    if (fields.length !== header.length) {
      throw new Error(`${file}: line ${i + 2} has ${fields.length} fields, the header ${header.length}`);
    }
    const row = {};
    header.forEach((name, j) => { row[name] = fieldValue(fields[j]); });
    return row;
  });
  return { header, rows };
}

function fieldValue(text) {
  if (text === '') return null;
  const number = Number(text);
  return Number.isFinite(number) && text.trim() === text ? number : text;
}

function csvRecords(text) {
  const records = [];
  let fields = [];
  let field = '';
  let quoted = false;
  for (let i = 0; i < text.length; i++) {
    const c = text[i];
    if (quoted) {
      if (c === '"' && text[i + 1] === '"') { field += '"'; i++; }
      else if (c === '"') quoted = false;
      else field += c;
    } else if (c === '"') quoted = true;
    else if (c === ',') { fields.push(field); field = ''; }
    else if (c === '\n' || c === '\r') {
      if (c === '\r' && text[i + 1] === '\n') i++;
      fields.push(field);
      records.push(fields);
      fields = [];
      field = '';
    } else field += c;
  }
  if (field !== '' || fields.length > 0) {
    fields.push(field);
    records.push(fields);
  }
  return records;
}

// The p-th percentile (0..100) of ascending `sorted` values, by linear
// interpolation between the closest ranks (numpy's default), as summary.json's.
export function percentile(sorted, p) {
  const rank = (p / 100) * (sorted.length - 1);
  const below = Math.floor(rank);
  const above = Math.min(below + 1, sorted.length - 1);
  return sorted[below] + (sorted[above] - sorted[below]) * (rank - below);
}

// summary.json's statistics of `values` (nulls left out): every one null when none is left.
export function columnStats(values) {
  const sorted = values.filter((v) => v !== null).sort((a, b) => a - b);
  if (sorted.length === 0) return { count: 0, mean: null, median: null, p5: null, p95: null, max: null };
  return {
    count: sorted.length,
    mean: sorted.reduce((sum, v) => sum + v, 0) / sorted.length,
    median: percentile(sorted, 50),
    p5: percentile(sorted, 5),
    p95: percentile(sorted, 95),
    max: sorted[sorted.length - 1],
  };
}

// "robots.count = 4, controller.kp = 0.3" for the `keys` of a cell's grid.
export function gridLabel(cell, keys) {
  return keys.map((key) => `${key} = ${cell.grid[key]}`).join(', ');
}

// The x axis of the headline plot is N (each trial's robots) or a grid key.
export const N_AXIS = 'N';

// The x axes the headline plot offers: N, then every grid key but
// robots.count (which is N), in the plan's order.
export function axisChoices(summary) {
  return [N_AXIS, ...summary.grid_keys.filter((key) => key !== GRID_N_KEY)];
}

// The x axis the headline plot opens with: N where it varies (between cells,
// or between the trials of a cell where it is drawn), else the first grid key
// whose values are all numbers, else the first grid key, else N.
export function defaultAxis(summary, rows) {
  const counts = new Set([...summary.cells.map((cell) => cell.N), ...rows.map((row) => row.N)].filter((n) => n !== null && n !== undefined));
  if (counts.size > 1) return N_AXIS;
  const keys = axisChoices(summary).slice(1);
  return keys.find((key) => numericKey(summary, key)) ?? keys[0] ?? N_AXIS;
}

function numericKey(summary, key) {
  return summary.cells.every((cell) => typeof cell.grid[key] === 'number' && Number.isFinite(cell.grid[key]));
}

// The curves of the plot of final error against the axis `axis` (N_AXIS or a
// grid key): { xs, labels, logX, curves }. xs are the axis's values in
// ascending order, or for a grid key of other values (text, lists) their
// places 0, 1, … in the order of the cells, which `labels` names (null for
// numbers); logX says whether the axis should be logarithmic: numbers, all
// positive, spanning a decade or more. One curve per value of the other grid
// keys (one curve with no other keys), each { label, median, p5, p95, mean,
// theory }: arrays along xs, null where the curve has no point. Against a
// grid key, and against N where the cells fix it (summary.cells[].N), the
// points are the cells' statistics; against N drawn per trial, each cell is a
// curve whose points are the statistics of its trials with that N in results.csv.
export function errorCurves(summary, rows, axis = N_AXIS) {
  const perCell = axis !== N_AXIS || summary.cells.every((cell) => cell.N !== null);
  const otherKeys = summary.grid_keys.filter((key) => key !== axis && !(axis === N_AXIS && perCell && key === GRID_N_KEY));
  const numeric = axis === N_AXIS || numericKey(summary, axis);
  const categories = numeric ? null : [...new Set(summary.cells.map((cell) => JSON.stringify(cell.grid[axis])))];
  const xOf = (cell) => {
    if (axis === N_AXIS) return cell.N;
    return numeric ? cell.grid[axis] : categories.indexOf(JSON.stringify(cell.grid[axis]));
  };
  const points = [];  // { curve, x, stats, theory }
  for (const cell of summary.cells) {
    const curve = otherKeys.length === 0 ? 'all trials' : gridLabel(cell, otherKeys);
    if (perCell) {
      points.push({ curve, x: xOf(cell), stats: cell.stats.final_error_norm, theory: cell.theory?.predicted_error_norm_mean ?? null });
      continue;
    }
    const byN = new Map();
    for (const row of rows) {
      if (row.cell !== cell.cell || row.N === null) continue;
      if (!byN.has(row.N)) byN.set(row.N, []);
      byN.get(row.N).push(row);
    }
    for (const [N, trials] of byN) {
      const predicted = columnStats(trials.map((row) => row.predicted_error_norm ?? null));
      points.push({ curve, x: N, stats: columnStats(trials.map((row) => row.final_error_norm ?? null)), theory: predicted.mean });
    }
  }
  const xs = [...new Set(points.map((point) => point.x))].sort((a, b) => a - b);
  const curves = [];
  for (const point of points) {
    let curve = curves.find((c) => c.label === point.curve);
    if (!curve) {
      curve = { label: point.curve, ...Object.fromEntries(['median', 'p5', 'p95', 'mean', 'theory'].map((k) => [k, xs.map(() => null)])) };
      curves.push(curve);
    }
    const at = xs.indexOf(point.x);
    for (const name of ['median', 'p5', 'p95', 'mean']) curve[name][at] = point.stats?.[name] ?? null;
    curve.theory[at] = point.theory;
  }
  const logX = numeric && xs.length > 1 && xs[0] > 0 && xs[xs.length - 1] / xs[0] >= 10;
  const labels = categories && categories.map((text) => {
    const value = JSON.parse(text);
    return typeof value === 'string' ? value : text;
  });
  return { xs, labels, logX, curves };
}

// A histogram of `values` (nulls left out): { edges, counts }, with
// ⌈√n⌉ bins (5 to 40) of equal width from the least value to the greatest.
export function histogram(values) {
  const present = values.filter((v) => v !== null);
  if (present.length === 0) return { edges: [], counts: [] };
  let low = Math.min(...present);
  let high = Math.max(...present);
  if (low === high) {  // one value: one bin around it
    const half = Math.abs(low) * 0.05 || 0.5;
    [low, high] = [low - half, high + half];
  }
  const bins = Math.min(40, Math.max(5, Math.ceil(Math.sqrt(present.length))));
  const width = (high - low) / bins;
  const edges = Array.from({ length: bins + 1 }, (_, i) => (i === bins ? high : low + i * width));
  const counts = new Array(bins).fill(0);
  for (const v of present) counts[Math.min(bins - 1, Math.floor((v - low) / width))]++;
  return { edges, counts };
}

// The link of a kept trial into the viewer of trials/ (summary.json's
// kept[].viewer), or null unless it is exactly that page with a query of
// run files of that folder (run_names.js): no name in summary.json may make a
// link that leaves the folder, runs script or has the viewer fetch elsewhere.
export function keptViewerHref(link) {
  if (typeof link !== 'string') return null;
  const base = 'http://campaign.invalid/folder/';
  let url;
  try {
    url = new URL(link, base);
  } catch {
    return null;
  }
  if (url.origin !== 'http://campaign.invalid' || url.pathname !== '/folder/trials/viewer.html' || url.hash !== '') return null;
  // The viewer opens only runs of its own folder: so must the link.
  const params = [...url.searchParams];
  if (params.length === 0 || params.some(([key, value]) => key !== 'run' || runNameProblem(value) !== null)) return null;
  return 'trials/viewer.html' + url.search;
}

// The link of a kept trial's trajectory file, "trials/<name>", or null
// unless it is one file in trials/.
export function keptFileHref(path) {
  if (typeof path !== 'string' || !path.startsWith('trials/')) return null;
  const name = path.slice('trials/'.length);
  if (name === '' || name.includes('/') || name.includes('\\') || name.startsWith('.')) return null;
  return 'trials/' + encodeURIComponent(name);
}
