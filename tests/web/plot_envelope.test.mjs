// What a plot draws of a long run (web/src/plot_envelope.js), in Node.js:
// every frame of a short window; of a long one, per pixel column the first,
// the last and each series' extremes, checked against a brute-force
// recomputation over every frame; gaps; the frames just outside the window;
// the nearest frame the legend reads.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { envelopeIndices, nearestIndex, pick, withRunEnds } from '../../web/src/plot_envelope.js';

const times = (count, dt = 1 / 30) => Float64Array.from({ length: count }, (_, k) => k * dt);
// A made-up signal with structure at every scale: a slow swing, a fast wiggle
// and spikes, so that a column's extremes are seldom its first or last frame.
const signal = (x, phase) => Float64Array.from(x, (t, k) => Math.sin(0.05 * t + phase) + 0.3 * Math.sin(7.1 * t * (1 + phase))
  + (k % 997 === 0 ? 2 : 0));

// Per column, the frames of [lo, hi] in it, by the same rule (a frame's column is floor of its share of the window).
function columnsOf(x, lo, hi, columns) {
  const out = new Map();
  x.forEach((t, k) => {
    if (t < lo || t > hi) return;
    const c = Math.min(Math.floor(((t - lo) / (hi - lo)) * columns), columns);
    if (!out.has(c)) out.set(c, []);
    out.get(c).push(k);
  });
  return out;
}

const extremes = (values, frames) => {
  const defined = frames.filter((k) => values[k] !== null && !Number.isNaN(values[k]));
  return defined.length === 0 ? null : [Math.min(...defined.map((k) => values[k])), Math.max(...defined.map((k) => values[k]))];
};

test('a window of at most four frames per pixel column is drawn whole', () => {
  const x = times(400);
  const kept = envelopeIndices(x, [signal(x, 0)], x[0], x[399], 100);
  assert.deepEqual(Array.from(kept), Array.from({ length: 400 }, (_, k) => k));
  // One frame more than four per column is thinned.
  const y = times(401);
  assert.ok(envelopeIndices(y, [signal(y, 0)], y[0], y[400], 100).length < 401);
});

test('each pixel column keeps its first and last frame and every series\' least and greatest value', () => {
  const x = times(36001);
  const series = [signal(x, 0), signal(x, 1.3), new Float32Array(x.length).fill(0.09)];
  const columns = 900;
  const kept = envelopeIndices(x, series, x[0], x[x.length - 1], columns);
  const keptSet = new Set(kept);
  // At most the first, the last and two per series in each column: 8 × 901 here, against 36,001.
  assert.ok(kept.length <= (2 + 2 * series.length) * (columns + 1), `kept ${kept.length}`);
  assert.ok(kept.length < x.length / 4, `kept ${kept.length} of ${x.length}`);
  for (let j = 1; j < kept.length; j++) assert.ok(kept[j] > kept[j - 1], 'ascending, no repeats');
  for (const [c, frames] of columnsOf(x, x[0], x[x.length - 1], columns)) {
    assert.ok(keptSet.has(frames[0]) && keptSet.has(frames[frames.length - 1]), `column ${c}: ends`);
    const keptFrames = frames.filter((k) => keptSet.has(k));
    series.forEach((values, s) => {
      // Exact: the kept frames carry the values themselves.
      assert.deepEqual(extremes(values, keptFrames), extremes(values, frames), `column ${c}, series ${s}`);
    });
  }
});

test('a zoomed window keeps the frames just outside it, so its lines reach the edges', () => {
  const x = times(36001);
  const values = signal(x, 0.4);
  const lo = 400.02, hi = 700.01;
  const kept = envelopeIndices(x, [values], lo, hi, 300);
  const before = x.findIndex((t) => t >= lo) - 1;
  const after = x.findIndex((t) => t > hi);
  assert.equal(kept[0], before);
  assert.equal(kept[kept.length - 1], after);
  assert.ok(kept.slice(1, -1).every((k) => x[k] >= lo && x[k] <= hi), 'the rest inside the window');
  for (const [c, frames] of columnsOf(x, lo, hi, 300)) {
    assert.deepEqual(extremes(values, frames.filter((k) => kept.includes(k))), extremes(values, frames), `column ${c}`);
  }
  // A window past the run's end: the last frame, as the line's start.
  assert.deepEqual(Array.from(envelopeIndices(x, [values], 2000, 2100, 300)), [36000]);
});

test('gaps (null) are never a column\'s extreme; a column of gaps keeps its ends', () => {
  const x = times(8000);
  const values = Array.from(signal(x, 0.2));
  for (let k = 2000; k < 3000; k++) values[k] = null;
  values[5000] = null;
  const kept = envelopeIndices(x, [values], x[0], x[x.length - 1], 200);
  for (const [c, frames] of columnsOf(x, x[0], x[x.length - 1], 200)) {
    const keptFrames = frames.filter((k) => kept.includes(k));
    assert.deepEqual(extremes(values, keptFrames), extremes(values, frames), `column ${c}`);
    assert.ok(keptFrames.includes(frames[0]) && keptFrames.includes(frames[frames.length - 1]), `column ${c}: ends`);
  }
});

test('pick keeps the columns\' kinds and their gaps', () => {
  const data = [Float64Array.of(0, 1, 2, 3), Float32Array.of(5, 6, 7, 8), [null, 1, null, 3]];
  const picked = pick(data, Uint32Array.of(0, 2, 3));
  assert.ok(picked[0] instanceof Float64Array && picked[1] instanceof Float32Array && Array.isArray(picked[2]));
  assert.deepEqual(picked.map((c) => Array.from(c)), [[0, 2, 3], [5, 7, 8], [null, null, 3]]);
  // Every frame kept: the same data, not a copy.
  assert.equal(pick(data, Uint32Array.of(0, 1, 2, 3)), data);
});

test('the nearest frame to a time: the earlier on a tie, the ends outside the run', () => {
  const x = Float64Array.of(0, 1, 2, 4);
  for (const [t, expected] of [[-5, 0], [0, 0], [0.49, 0], [0.5, 0], [0.51, 1], [3, 2], [3.01, 3], [9, 3]]) {
    assert.equal(nearestIndex(x, t), expected, `t = ${t}`);
  }
  assert.equal(nearestIndex(new Float64Array(0), 1), -1);
});

test('the run\'s first and last frame are added where a window leaves them out, once', () => {
  const ends = (indices, count) => Array.from(withRunEnds(Uint32Array.from(indices), count));
  assert.deepEqual(ends([4, 5, 6], 10), [0, 4, 5, 6, 9]);
  assert.deepEqual(ends([0, 5, 9], 10), [0, 5, 9]);
  assert.deepEqual(ends([0, 5], 10), [0, 5, 9]);
  assert.deepEqual(ends([], 10), [0, 9]);
  assert.deepEqual(ends([], 1), [0]);
  assert.deepEqual(ends([], 0), []);
});
