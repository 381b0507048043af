// What the campaign report draws, worked out from the campaign's files
// (docs/campaign-format.md): summary.json read and checked, results.csv
// parsed, the curves of final error against N, and histograms. No DOM here,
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

// The curves of the plot of final error against N: { xs, curves }, xs the
// values of N in ascending order, and one curve per value of the grid keys
// other than robots.count (one curve with no other keys), each
// { label, median, p5, p95, mean, theory }: arrays along xs, null where the
// curve has no point. Where the cells fix N (summary.cells[].N) the points are
// the cells' statistics; where N is drawn per trial, each cell is a curve
// whose points are the statistics of its trials with that N in results.csv.
export function errorCurves(summary, rows) {
  const perCell = summary.cells.every((cell) => cell.N !== null);
  const otherKeys = summary.grid_keys.filter((key) => !(perCell && key === GRID_N_KEY));
  const points = [];  // { curve, N, stats, theory }
  for (const cell of summary.cells) {
    const curve = otherKeys.length === 0 ? 'all trials' : gridLabel(cell, otherKeys);
    if (perCell) {
      points.push({ curve, N: cell.N, stats: cell.stats.final_error_norm, theory: cell.theory?.predicted_error_norm_mean ?? null });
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
      points.push({ curve, N, stats: columnStats(trials.map((row) => row.final_error_norm ?? null)), theory: predicted.mean });
    }
  }
  const xs = [...new Set(points.map((point) => point.N))].sort((a, b) => a - b);
  const curves = [];
  for (const point of points) {
    let curve = curves.find((c) => c.label === point.curve);
    if (!curve) {
      curve = { label: point.curve, ...Object.fromEntries(['median', 'p5', 'p95', 'mean', 'theory'].map((k) => [k, xs.map(() => null)])) };
      curves.push(curve);
    }
    const at = xs.indexOf(point.N);
    for (const name of ['median', 'p5', 'p95', 'mean']) curve[name][at] = point.stats?.[name] ?? null;
    curve.theory[at] = point.theory;
  }
  return { xs, curves };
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
