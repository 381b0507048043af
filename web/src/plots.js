// The paper's figures: payload position (x, y, z) and orientation (φ, θ, ψ)
// against time, and |e_o| with the level the theory predicts. Each plot has a
// time cursor that follows playback; a click on a plot seeks there.

import uPlot from 'uplot';

const COMPONENT_COLORS = ['#d62728', '#2ca02c', '#1f77b4'];
// Compared runs differ by line style on the component plots.
const RUN_DASHES = [[], [8, 4], [2, 3], [12, 3, 3, 3], [4, 6], [1, 6]];
const CLICK_SLOP_PX = 3;

export class Plots {
  // `runColors` are CSS colours, one per run; `onSeek(time)` is called on a click.
  constructor(container, runs, runColors, onSeek) {
    this.container = container;
    this.charts = [];
    const compare = runs.length > 1;
    const label = (run, text) => (compare ? `${text} · ${run.title}` : text);
    const x = sharedTime(runs);
    const aligned = (columns) => alignColumns(runs, x, columns);

    // Three components per run: told apart by colour, the runs by line style.
    const componentSeries = (names) => runs.flatMap((run, r) => names.map((name, j) => ({
      label: label(run, name), stroke: COMPONENT_COLORS[j], dash: RUN_DASHES[r % RUN_DASHES.length] })));

    this.addChart('Payload position', 'm', aligned((run) => componentColumns(run.position, run.count)),
      componentSeries(['x', 'y', 'z']), x, onSeek);
    this.addChart('Payload orientation', 'rad', aligned((run) => componentColumns(run.euler, run.count)),
      componentSeries(['φ (roll)', 'θ (pitch)', 'ψ (yaw)']), x, onSeek);
    this.addChart('Position error |e_o| and predicted |e_o*|', 'm',
      aligned((run) => [run.errorNorm, new Float32Array(run.count).fill(run.summary.predicted_error_norm)]),
      runs.flatMap((run, r) => [
        { label: label(run, '|e_o|'), stroke: runColors[r] },
        { label: label(run, `predicted ${formatMetres(run.summary.predicted_error_norm)}`), stroke: runColors[r], dash: [6, 4] },
      ]), x, onSeek);
  }

  addChart(title, unit, columns, series, x, onSeek) {
    const box = document.createElement('figure');
    box.className = 'plot';
    const caption = document.createElement('figcaption');
    caption.textContent = title;
    box.append(caption);
    this.container.append(box);
    const chart = { u: null, line: null, time: 0 };
    const options = {
      width: this.plotWidth(),
      height: 190,
      scales: { x: { time: false } },
      axes: [{ label: 't (s)' }, { label: unit, size: 60 }],
      series: [{ label: 't (s)' }, ...series.map((s) => ({ width: 1.5, spanGaps: true, ...s }))],
      cursor: { drag: { x: true, y: false } },
      legend: { live: true },
      hooks: { setScale: [() => this.placeCursor(chart)] },
    };
    const u = new uPlot(options, [x, ...columns], box);
    const line = document.createElement('div');
    line.className = 'time-cursor';
    u.over.append(line);
    Object.assign(chart, { u, line });
    listenForClicks(u, onSeek);
    this.charts.push(chart);
  }

  plotWidth() {
    return Math.max(this.container.clientWidth - 8, 240);
  }

  setTime(time) {
    for (const chart of this.charts) {
      chart.time = time;
      this.placeCursor(chart);
    }
  }

  placeCursor(chart) {
    if (!chart.u) return;  // uPlot sets its first scale before the constructor returns
    const left = chart.u.valToPos(chart.time, 'x');
    const inside = left >= 0 && left <= chart.u.over.clientWidth;
    chart.line.style.display = inside ? '' : 'none';
    chart.line.style.transform = `translateX(${left}px)`;
  }

  resize() {
    const width = this.plotWidth();
    for (const chart of this.charts) chart.u.setSize({ width, height: chart.u.height });
  }

  destroy() {
    for (const chart of this.charts) chart.u.destroy();
    this.container.replaceChildren();
  }
}

// A click (not a drag, which zooms) on the plot area seeks to the time under it.
function listenForClicks(u, onSeek) {
  let downX = null;
  u.over.addEventListener('mousedown', (event) => { downX = event.clientX; });
  u.over.addEventListener('mouseup', (event) => {
    if (downX !== null && Math.abs(event.clientX - downX) <= CLICK_SLOP_PX) {
      const left = event.clientX - u.over.getBoundingClientRect().left;
      onSeek(u.posToVal(left, 'x'));
    }
    downX = null;
  });
}

function componentColumns(values, count) {
  const columns = [new Float32Array(count), new Float32Array(count), new Float32Array(count)];
  for (let k = 0; k < count; k++) {
    columns[0][k] = values[k * 3];
    columns[1][k] = values[k * 3 + 1];
    columns[2][k] = values[k * 3 + 2];
  }
  return columns;
}

// The time axis every plot uses: the runs' own when they share it, else the
// sorted union of their times.
function sharedTime(runs) {
  const first = runs[0].t;
  if (runs.every((run) => sameValues(run.t, first))) return first;
  const all = new Set();
  for (const run of runs) for (const t of run.t) all.add(t);
  return Float64Array.from(all).sort();
}

// Each run's columns on the shared time axis; times a run lacks are gaps (null).
function alignColumns(runs, x, columnsOf) {
  const out = [];
  for (const run of runs) {
    const columns = columnsOf(run);
    if (run.t === x || sameValues(run.t, x)) {
      out.push(...columns);
      continue;
    }
    const indexOfTime = new Map();
    x.forEach((t, i) => indexOfTime.set(t, i));
    for (const column of columns) {
      const aligned = new Array(x.length).fill(null);
      for (let k = 0; k < run.count; k++) aligned[indexOfTime.get(run.t[k])] = column[k];
      out.push(aligned);
    }
  }
  return out;
}

function sameValues(a, b) {
  if (a.length !== b.length) return false;
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

export function formatMetres(value) {
  return `${formatNumber(value)} m`;
}

// Four significant digits; exponent form for very small or large values.
export function formatNumber(value) {
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude < 1e-3 || magnitude >= 1e5) return value.toExponential(3);
  return String(Number(value.toPrecision(4)));
}
