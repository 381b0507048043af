// Writes the files of a campaign folder as docs/campaign-format.md lays them
// out (results.csv and summary.json), for the report's browser test: made-up
// trials whose error falls with N, with the statistics worked out here as the
// format defines them. The values are made up; the layout of the files is not.

import { writeFileSync } from 'node:fs';
import { join } from 'node:path';

// Options: name, title, grid (key path → values; the cells are their product
// in the order written), trials (per cell), drawnN (robots.count drawn per
// trial from these values instead of fixed per cell), theory (false: no
// predictions, theory null), columns (the summarized columns), kept
// (cell → [{trial, name}] of trials kept, their files made by the caller),
// outcomes (cell → the shares summary.json gives a campaign with obstacles),
// failures (cell → the counts of failed trials by kind), warnings (cell →
// each warning code's share of its trials).
// Returns the summary written.
export function writeCampaign(folder, { name = 'fixture', title = 'Fixture campaign', grid = {}, trials = 10,
  drawnN = null, baseN = 4, theory = true, columns = ['final_error_norm', 'predicted_error_norm', 'settling_time'],
  kept = {}, outcomes = null, failures = null, warnings = null } = {}) {
  const gridKeys = Object.keys(grid);
  const cells = cartesian(gridKeys.map((key) => grid[key]));
  const random = generator(7);
  const rows = [];
  cells.forEach((values, cell) => {
    const kp = values[gridKeys.indexOf('controller.kp')] ?? 0.5;
    for (let trial = 0; trial < trials; trial++) {
      const N = drawnN ? drawnN[Math.floor(random() * drawnN.length)] : values[gridKeys.indexOf('robots.count')] ?? baseN;
      const predicted = (0.25 / Math.sqrt(N)) * (0.6 + 0.8 * random());
      const finalError = predicted * (1 + 0.1 * (random() - 0.5));
      const settled = random() < 0.5 + kp;
      const direction = [0.6, -0.48, 0.64];
      rows.push({
        cell, trial, ...Object.fromEntries(gridKeys.map((key, j) => [key, values[j]])),
        'payload.position.0': 1 + 2 * random(), N,
        'final_error.0': direction[0] * finalError, 'final_error.1': direction[1] * finalError,
        'final_error.2': direction[2] * finalError, final_error_norm: finalError,
        predicted_error_norm: theory ? predicted : null,
        settled: settled ? 1 : 0, settling_time: settled ? 20 + 40 * random() : null,
      });
    }
  });
  const header = Object.keys(rows[0]);
  const text = (value) => (value === null ? '' : String(value));  // JavaScript's numbers are shortest round-trip
  writeFileSync(join(folder, 'results.csv'),
    [header.join(','), ...rows.map((row) => header.map((key) => text(row[key])).join(','))].join('\n') + '\n');

  const summary = {
    format: 'cotransport.campaign-summary/1', name, title, seed: 1, trials,
    plan_hash: '0123456789abcdef0123456789abcdef', grid_keys: gridKeys, columns,
    cells: cells.map((values, cell) => {
      const own = rows.filter((row) => row.cell === cell);
      const predictions = own.map((row) => row.predicted_error_norm).filter((v) => v !== null);
      return {
        cell, grid: Object.fromEntries(gridKeys.map((key, j) => [key, values[j]])),
        N: drawnN ? null : own[0].N, count: own.length,
        ...(failures ? { failures: failures[cell] } : {}),
        settled_fraction: own.filter((row) => row.settled).length / own.length,
        stats: Object.fromEntries(columns.map((column) => [column, stats(own.map((row) => row[column]))])),
        theory: predictions.length ? { predicted_error_norm_mean: mean(predictions) } : null,
        ...(warnings ? { warnings: warnings[cell] } : {}),
        ...(outcomes ? { outcomes: outcomes[cell] } : {}),
        kept: (kept[cell] ?? []).map(({ trial, name: run }) => ({
          trial, name: run, trajectory: `trials/${run}.trajectory.json`,
          viewer: `trials/viewer.html?run=${encodeURIComponent(`${run}.packed.json`)}`,
          by: 'final_error_norm', value: own[trial].final_error_norm,
        })),
      };
    }),
  };
  writeFileSync(join(folder, 'summary.json'), JSON.stringify(summary, null, 2));
  return summary;
}

function cartesian(lists) {
  return lists.reduce((products, list) => products.flatMap((p) => list.map((v) => [...p, v])), [[]]);
}

// A small deterministic generator (an LCG's top bits), so the fixture is the same every run.
function generator(seed) {
  let state = seed >>> 0;
  return () => {
    state = (Math.imul(state, 1664525) + 1013904223) >>> 0;
    return state / 2 ** 32;
  };
}

const mean = (values) => values.reduce((sum, v) => sum + v, 0) / values.length;

// Count, mean, median, p5, p95 and max of the non-empty values; percentiles by
// linear interpolation between closest ranks (numpy's default).
function stats(values) {
  const sorted = values.filter((v) => v !== null).sort((a, b) => a - b);
  if (sorted.length === 0) return { count: 0, mean: null, median: null, p5: null, p95: null, max: null };
  const at = (q) => {
    const h = (sorted.length - 1) * q;
    const lo = Math.floor(h);
    return sorted[lo] + (h - lo) * ((sorted[Math.ceil(h)] ?? sorted[lo]) - sorted[lo]);
  };
  return { count: sorted.length, mean: mean(sorted), median: at(0.5), p5: at(0.05), p95: at(0.95), max: sorted[sorted.length - 1] };
}
