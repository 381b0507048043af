// What a plot draws of a long run: per pixel column, only the frames that
// shape the line there (the first and last of the column, and each series'
// least and greatest value in it). A canvas line through those frames is the
// same picture as through every frame, at a fraction of the cost: a 36,001-frame
// run on a 900-pixel plot draws at most a few thousand points per series.
// The frames kept are the run's own (times and values unchanged); the plots'
// legends read the nearest frame from the full columns, not from these.

// Below this many frames per pixel column every frame is drawn: the
// envelope's four points per column would save nothing.
const FRAMES_PER_COLUMN_TO_THIN = 4;

// The indices of `x` (ascending times) to draw for the time window [lo, hi]
// on `columns` pixel columns: those of the frames inside it that are the
// first, the last, or a series' extreme of their column, with the frames just
// outside it so that the lines run to the edges. `series` are value arrays
// parallel to `x`; null or NaN values (gaps) are never extremes.
export function envelopeIndices(x, series, lo, hi, columns) {
  const first = Math.max(lowerBound(x, lo) - 1, 0);
  const last = Math.min(lowerBound(x, hi, true), x.length - 1);
  const count = last - first + 1;
  if (count <= 0) return new Uint32Array(0);
  if (count <= FRAMES_PER_COLUMN_TO_THIN * columns || !(hi > lo)) return range(first, last);

  const keep = new Uint8Array(count);
  const width = hi - lo;
  const columnOf = (k) => Math.min(Math.max(Math.floor(((x[k] - lo) / width) * columns), -1), columns);
  keep[0] = 1;
  keep[count - 1] = 1;
  const least = new Int32Array(series.length), greatest = new Int32Array(series.length);
  let column = columnOf(first), start = first;
  const closeColumn = (end) => {
    keep[start - first] = 1;
    keep[end - first] = 1;
    for (let s = 0; s < series.length; s++) {
      if (least[s] >= 0) keep[least[s] - first] = 1;
      if (greatest[s] >= 0) keep[greatest[s] - first] = 1;
    }
  };
  least.fill(-1);
  greatest.fill(-1);
  for (let k = first; k <= last; k++) {
    const c = columnOf(k);
    if (c !== column) {
      closeColumn(k - 1);
      column = c;
      start = k;
      least.fill(-1);
      greatest.fill(-1);
    }
    for (let s = 0; s < series.length; s++) {
      const v = series[s][k];
      if (v === null || v === undefined || Number.isNaN(v)) continue;
      if (least[s] < 0 || v < series[s][least[s]]) least[s] = k;
      if (greatest[s] < 0 || v > series[s][greatest[s]]) greatest[s] = k;
    }
  }
  closeColumn(last);

  let kept = 0;
  for (let j = 0; j < count; j++) kept += keep[j];
  const out = new Uint32Array(kept);
  for (let j = 0, n = 0; j < count; j++) if (keep[j]) out[n++] = first + j;
  return out;
}

// `indices` (ascending) with the run's first and last frame of `count`
// added: a chart's data then always spans the whole run, and uPlot, which
// resets a zoom to its data's range, resets it to the whole run.
export function withRunEnds(indices, count) {
  if (count === 0) return indices;
  const out = [];
  if (indices[0] !== 0) out.push(0);
  out.push(...indices);
  if (out[out.length - 1] !== count - 1) out.push(count - 1);
  return out.length === indices.length ? indices : Uint32Array.from(out);
}

// uPlot data ([x, ...series]) of only the frames at `indices`; gaps stay null.
export function pick(data, indices) {
  if (indices.length === data[0].length) return data;
  return data.map((column) => {
    const out = column instanceof Float64Array || column instanceof Float32Array
      ? new column.constructor(indices.length) : new Array(indices.length);
    for (let j = 0; j < indices.length; j++) out[j] = column[indices[j]];
    return out;
  });
}

// The index of the frame nearest to time t (ascending `x`; -1 when empty).
export function nearestIndex(x, t) {
  if (x.length === 0) return -1;
  const k = lowerBound(x, t);
  if (k === 0) return 0;
  if (k === x.length) return x.length - 1;
  return t - x[k - 1] <= x[k] - t ? k - 1 : k;
}

// The first index whose time is ≥ t (> t with `after`).
function lowerBound(x, t, after = false) {
  let lo = 0, hi = x.length;
  while (lo < hi) {
    const mid = (lo + hi) >>> 1;
    if (after ? x[mid] <= t : x[mid] < t) lo = mid + 1;
    else hi = mid;
  }
  return lo;
}

function range(first, last) {
  const out = new Uint32Array(last - first + 1);
  for (let j = 0; j < out.length; j++) out[j] = first + j;
  return out;
}
