// The paper's figures: payload position (x, y, z) and orientation (φ, θ, ψ)
// against time, and |e_o| with the level the theory predicts; for runs with
// gripper loads, the internal force ‖F_int‖ and each robot's grip force |F_i|
// against its predicted steady state; for a run with robot effects, each
// robot's thrust in its own frame against its limits; for runs with
// obstacles, the clearance against the safety stage's. A moving target's
// |e_o| is to its reference r(t). A team of more than 12 robots gets, instead
// of a plot per robot, one plot of each per-robot series across the robots
// (least, median, greatest, and one robot picked in the caption;
// robot_envelope.js). Compared runs are labelled by their short names.
// Each plot has a time cursor that follows playback, and the times the runs'
// faults acted as dashed lines; a click on a plot seeks there.

import uPlot from 'uplot';
import look from '../look.json' with { type: 'json' };
import { faultColour, faultMarks, robotFrameThrust, thrustLimit } from './effects.js';
import { gripForceMagnitudes } from './loads.js';
import { envelopeIndices, nearestIndex, pick, withRunEnds } from './plot_envelope.js';
import { withCpuCanvases } from './cpu_canvas.js';
import { acrossRobots, showsEnvelopes } from './robot_envelope.js';

const COMPONENT_COLORS = ['#d62728', '#2ca02c', '#1f77b4'];
// One colour per run compared (the path's first), or per curve of the campaign report.
export const RUN_COLORS = ['#e41a1c', '#377eb8', '#4daf4a', '#984ea3', '#ff7f00', '#a65628', '#f781bf', '#666666'];
// Compared runs differ by line style on the component plots.
const RUN_DASHES = [[], [8, 4], [2, 3], [12, 3, 3, 3], [4, 6], [1, 6]];
const CLICK_SLOP_PX = 3;
// The robot picked on an envelope plot, drawn over the envelope.
const CHOSEN_ROBOT_COLOR = '#222222';
// An envelope's fill: its colour (#rrggbb) at this opacity (hex).
const BAND_ALPHA = '30';

export class Plots {
  // `runColors` are CSS colours, one per run; `onSeek(time)` is called on a click.
  constructor(container, runs, runColors, onSeek) {
    this.container = container;
    this.charts = [];
    // Every run's faults, marked on every plot.
    this.faults = runs.flatMap(faultMarks);
    // Compared runs are told apart by their short names: a title repeated in
    // every legend entry makes each legend many lines long.
    const compare = runs.length > 1;
    const names = shortNames(runs);
    const label = (run, text) => (compare ? `${text} · ${names.get(run)}` : text);
    this.ofRun = (run) => (compare ? ` (${names.get(run)})` : '');
    const x = sharedTime(runs);
    const aligned = (columns) => alignColumns(runs, x, columns);

    // Three components per run: told apart by colour, the runs by line style.
    const componentSeries = (names) => runs.flatMap((run, r) => names.map((name, j) => ({
      label: label(run, name), stroke: COMPONENT_COLORS[j], dash: RUN_DASHES[r % RUN_DASHES.length] })));

    this.addChart('Payload position', 'm', aligned((run) => componentColumns(run.position, run.count)),
      componentSeries(['x', 'y', 'z']), x, onSeek);
    this.addChart('Payload orientation', 'rad', aligned((run) => componentColumns(run.euler, run.count)),
      componentSeries(['φ (roll)', 'θ (pitch)', 'ψ (yaw)']), x, onSeek);
    // No predicted level where the theory predicts none (robot effects).
    const predicted = (run) => run.summary.predicted_error_norm;
    const toReference = runs.some((run) => run.reference) ? ' (to the reference r(t) of a moving target)' : '';
    const errorChart = this.addChart(`Position error |e_o|${toReference} and predicted |e_o*|`, 'm',
      aligned((run) => [run.errorNorm, ...(predicted(run) === null ? [] : [new Float32Array(run.count).fill(predicted(run))])]),
      runs.flatMap((run, r) => [
        { label: label(run, '|e_o|'), stroke: runColors[r] },
        ...(predicted(run) === null ? [] : [
          { label: label(run, `predicted ${formatMetres(predicted(run))}`), stroke: runColors[r], dash: [6, 4] }]),
      ]), x, onSeek, { logToggle: true });
    errorChart.kind = 'error';

    // The clearance of every run with obstacles on one plot, each run's safety clearance dashed:
    // the stage's distance of each robot's centre to what it senses, not the body's, as the label says.
    const withObstacles = runs.map((run, r) => ({ run, r })).filter(({ run }) => run.obstacles);
    if (withObstacles.length > 0) {
      const colour = (r) => (compare ? runColors[r] : look.clearance.color);
      const safety = (run) => run.obstacles.safetyClearance;
      const chart = this.addChart('Clearance to the obstacles, and the safety clearance', 'm',
        alignColumns(withObstacles.map(({ run }) => run), x, (run) => [run.obstacles.clearance,
          ...(safety(run) === null ? [] : [new Float32Array(run.count).fill(safety(run))])]),
        withObstacles.flatMap(({ run, r }) => [{ label: label(run, 'clearance'), stroke: colour(r) },
          ...(safety(run) === null ? [] : [{ label: label(run, `safety clearance ${formatMetres(safety(run))} (robot centres)`),
            stroke: compare ? runColors[r] : look.safety_clearance.color, dash: [6, 4] }])]), x, onSeek, { fromZero: true });
      chart.kind = 'clearance';
    }
    // ‖F_int‖ of every run with loads on one plot; per run and robot |F_i|,
    // with its predicted steady state dashed where the run predicts one.
    const withLoads = runs.map((run, r) => ({ run, r })).filter(({ run }) => run.loads);
    if (withLoads.length > 0) {
      const chart = this.addChart('Internal force ‖F_int‖ (the squeeze that does not move the payload)', 'N',
        alignColumns(withLoads.map(({ run }) => run), x, (run) => [run.loads.internal]),
        withLoads.map(({ run, r }) => ({ label: label(run, '‖F_int‖'), stroke: compare ? runColors[r] : look.grip.color })), x, onSeek,
        { fromZero: true });
      chart.kind = 'internal-force';
    }
    for (const { run, r } of withLoads) {
      if (showsEnvelopes(run.robotCount)) {
        this.addGripEnvelope(run, r, label, x, onSeek);
        continue;
      }
      const dash = RUN_DASHES[r % RUN_DASHES.length];
      for (let i = 0; i < run.robotCount; i++) {
        const { columns, series } = gripForceSeries(run, i, (text) => label(run, text), look.grip.color, dash);
        const chart = this.addChart(`Robot ${i} grip force |F_i|`, 'N', alignColumns([run], x, () => columns), series, x, onSeek,
          { fromZero: true });
        Object.assign(chart, { kind: 'grip-force', run: r, robot: i });
      }
    }

    // Per robot, f_B against ±limit per axis (dashed, the axis's colour).
    runs.forEach((run, r) => {
      if (!run.effects) return;
      if (showsEnvelopes(run.robotCount)) {
        this.addThrustEnvelopes(run, r, label, x, onSeek);
        return;
      }
      const limit = thrustLimit(run);
      const dash = RUN_DASHES[r % RUN_DASHES.length];
      for (let i = 0; i < run.robotCount; i++) {
        const columns = robotFrameThrust(run, i);
        const series = ['x', 'y', 'z'].map((axis, j) => ({ label: label(run, `f_${axis}`), stroke: COMPONENT_COLORS[j], dash }));
        if (limit) {
          for (const sign of [1, -1]) {
            limit.forEach((value, j) => {
              columns.push(new Float32Array(run.count).fill(sign * value));
              series.push(limitSeries(label(run, `${sign > 0 ? '+' : '−'}limit ${'xyz'[j]} ${formatNumber(value)} N`), COMPONENT_COLORS[j]));
            });
          }
        }
        const chart = this.addChart(`Robot ${i} thrust in its own frame${limit ? ', against its limits' : ''}`, 'N',
          alignColumns([run], x, () => columns), series, x, onSeek);
        Object.assign(chart, { kind: 'thrust', run: r, robot: i, limit });
      }
    });
  }

  // A large team's |F_i|: the least, median and greatest across its robots
  // at each frame, and one robot picked in the caption with its predicted
  // steady state.
  addGripEnvelope(run, r, label, x, onSeek) {
    const spread = acrossRobots(run.robotCount, run.count, (i) => gripForceMagnitudes(run, i));
    const chosen = (i) => gripForceSeries(run, i, (text) => label(run, `robot ${i} ${text}`), CHOSEN_ROBOT_COLOR, []);
    const chart = this.addChart(`Grip force |F_i| across the ${run.robotCount} robots${this.ofRun(run)}`, 'N',
      alignColumns([run], x, () => [spread.max, spread.median, spread.min]), envelopeSeries(label(run, '|F_i|'), look.grip.color),
      x, onSeek, { fromZero: true, band: look.grip.color, chosen: chosenRobot(run, x, chosen) });
    Object.assign(chart, { kind: 'grip-force-envelope', run: r });
  }

  // A large team's thrust f_B, one plot per axis: the least, median and
  // greatest across its robots at each frame, ±limit dashed, and one robot
  // picked in the caption.
  addThrustEnvelopes(run, r, label, x, onSeek) {
    const limit = thrustLimit(run);
    const thrusts = Array.from({ length: run.robotCount }, (_, i) => robotFrameThrust(run, i));
    ['x', 'y', 'z'].forEach((axis, j) => {
      const spread = acrossRobots(run.robotCount, run.count, (i) => thrusts[i][j]);
      const columns = [spread.max, spread.median, spread.min];
      const series = envelopeSeries(label(run, `f_${axis}`), COMPONENT_COLORS[j]);
      if (limit) {
        for (const sign of [1, -1]) {
          columns.push(new Float32Array(run.count).fill(sign * limit[j]));
          series.push(limitSeries(label(run, `${sign > 0 ? '+' : '−'}limit ${formatNumber(limit[j])} N`), COMPONENT_COLORS[j]));
        }
      }
      const chosen = (i) => ({ columns: [thrusts[i][j]], series: [{ label: label(run, `robot ${i} f_${axis}`), stroke: CHOSEN_ROBOT_COLOR }] });
      const chart = this.addChart(`Thrust f_${axis} in the robots' own frames across the ${run.robotCount} robots` +
        `${limit ? ', against its limit' : ''}${this.ofRun(run)}`, 'N',
        alignColumns([run], x, () => columns), series, x, onSeek, { band: COMPONENT_COLORS[j], chosen: chosenRobot(run, x, chosen) });
      Object.assign(chart, { kind: 'thrust-envelope', run: r, axis: j, limit });
    });
  }

  // `fromZero`: a y axis from 0, for magnitudes (forces), so that a small
  // change does not look like a large one. `logToggle`: a "log scale" box in
  // the caption that redraws the chart on a logarithmic y axis (|e_o| falls
  // by decades: on a linear axis the predicted level sits on the floor).
  // `band`: a colour to fill between the first and the third series (an
  // envelope's greatest and least). `chosen`: the series of one robot of a
  // team, { robotCount, of(i) → { columns, series } }, drawn after the others,
  // with a box in the caption to pick the robot (robot 0 at first).
  addChart(title, unit, columns, series, x, onSeek, { fromZero = false, logToggle = false, band = null, chosen = null } = {}) {
    const box = document.createElement('figure');
    box.className = 'plot';
    const caption = document.createElement('figcaption');
    caption.textContent = title;
    box.append(caption);
    this.container.append(box);
    // `data`: every frame, what the legend reads; the chart draws only the
    // frames that shape each pixel column of the time window shown (plot_envelope.js).
    const chart = { u: null, line: null, time: 0, log: false, robot: 0, data: null, series: null };
    const choose = (robot) => {
      const extra = chosen ? chosen.of(robot) : { columns: [], series: [] };
      Object.assign(chart, { robot, data: [x, ...columns, ...extra.columns], series: [...series, ...extra.series] });
    };
    choose(0);
    const linearY = fromZero ? { y: { range: (u, min, max) => [0, max > 0 ? 1.08 * max : 1] } } : {};
    // uPlot reads a scale's kind once: a change of axis is a new chart in the same place.
    const build = () => {
      chart.u?.destroy();
      const full = chart.log ? positiveOnly(chart.data) : chart.data;
      const drawn = (lo, hi) => pick(full, withRunEnds(envelopeIndices(x, full.slice(1), lo, hi,
        Math.ceil(this.plotWidth() * uPlot.pxRatio)), x.length));
      // The legend gives the frame nearest the cursor's time, from every frame.
      const frameValue = (u, raw, seriesIndex) => {
        if (raw === null || raw === undefined || u.cursor.left < 0) return '--';
        const value = full[seriesIndex][nearestIndex(x, u.posToVal(u.cursor.left, 'x'))];
        return value === null || value === undefined ? '--' : formatNumber(value);
      };
      let shown = [x[0], x[x.length - 1]];
      // A zoom, or a new width, draws the frames of the window shown at the
      // new density. New data keeps the scale (false) and uPlot finds the
      // frames in view again only when a scale is set: the same one, here.
      chart.redraw = () => {
        chart.u.setData(drawn(...shown), false);
        chart.u.setScale('x', { min: shown[0], max: shown[1] });
      };
      const options = {
        width: this.plotWidth(),
        height: 190,
        scales: { x: { time: false }, ...(chart.log ? { y: { distr: 3, log: 10 } } : linearY) },
        axes: [{ label: 't (s)' }, { label: unit, size: 60 }],
        series: [{ label: 't (s)', value: frameValue },
          ...chart.series.map((s) => ({ width: 1.5, spanGaps: true, value: frameValue, ...s }))],
        ...(band ? { bands: [{ series: [1, 3], fill: band + BAND_ALPHA }] } : {}),
        cursor: { drag: { x: true, y: false } },
        legend: { live: true },
        hooks: {
          setScale: [(u, key) => {
            if (key === 'x' && chart.u === u && (u.scales.x.min !== shown[0] || u.scales.x.max !== shown[1])) {
              shown = [u.scales.x.min, u.scales.x.max];
              // After this hook: uPlot drops a scale set while it sets scales.
              queueMicrotask(() => chart.u === u && chart.redraw());
            }
            this.placeCursor(chart);
          }],
          draw: [(u) => drawFaultMarks(u, this.faults)],
        },
      };
      const u = withCpuCanvases(() => new uPlot(options, drawn(...shown), box));
      const line = document.createElement('div');
      line.className = 'time-cursor';
      u.over.append(line);
      Object.assign(chart, { u, line });
      listenForClicks(u, onSeek);
      this.placeCursor(chart);
    };
    if (logToggle) {
      const toggle = document.createElement('label');
      toggle.className = 'log-toggle';
      const checkbox = document.createElement('input');
      checkbox.type = 'checkbox';
      checkbox.addEventListener('change', () => {
        chart.log = checkbox.checked;
        build();
      });
      toggle.append(checkbox, document.createTextNode(' log scale'));
      caption.append(' ', toggle);
    }
    if (chosen) {
      const picker = document.createElement('label');
      picker.className = 'robot-choice';
      const input = document.createElement('input');
      Object.assign(input, { type: 'number', min: '0', max: String(chosen.robotCount - 1), step: '1', value: '0' });
      input.addEventListener('change', () => {
        const robot = Math.round(Number(input.value));
        if (!(robot >= 0 && robot < chosen.robotCount)) {
          input.value = String(chart.robot);
          return;
        }
        choose(robot);
        build();
      });
      picker.append(document.createTextNode('robot shown '), input);
      caption.append(' · ', picker);
    }
    build();
    this.charts.push(chart);
    return chart;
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
    for (const chart of this.charts) {
      chart.u.setSize({ width, height: chart.u.height });
      chart.redraw();
    }
  }

  destroy() {
    for (const chart of this.charts) chart.u.destroy();
    this.container.replaceChildren();
  }
}

// The chosen robot of an envelope plot: `seriesOf(i)` gives its { columns,
// series }, aligned here to `x`.
function chosenRobot(run, x, seriesOf) {
  return {
    robotCount: run.robotCount,
    of: (i) => {
      const { columns, series } = seriesOf(i);
      return { columns: alignColumns([run], x, () => columns), series };
    },
  };
}

// Robot `i`'s |F_i| and, where the run predicts one, its steady state
// dashed: { columns, series }, labelled by `label(text)`.
function gripForceSeries(run, i, label, stroke, dash) {
  const columns = [gripForceMagnitudes(run, i)];
  const series = [{ label: label('|F_i|'), stroke, dash }];
  const predicted = run.loads.summary.robots[i].predicted_grip_force;
  if (Array.isArray(predicted)) {
    const level = Math.hypot(...predicted);
    columns.push(new Float32Array(run.count).fill(level));
    series.push({ label: label(`predicted steady state ${formatNumber(level)} N`), stroke, dash: [6, 4], width: 1 });
  }
  return { columns, series };
}

// An envelope's series, for columns [max, median, min], labelled `what`.
function envelopeSeries(what, stroke) {
  return [{ label: `max ${what}`, stroke, width: 1 }, { label: `median ${what}`, stroke, width: 2 },
    { label: `min ${what}`, stroke, width: 1 }];
}

// A ±limit line, dashed, thin.
function limitSeries(label, stroke) {
  return { label, stroke, dash: [5, 4], width: 1 };
}

// Each run's short name, for labels: its `name`, numbered where two runs
// compared have the same (a run opened twice).
export function shortNames(runs) {
  const seen = new Map();
  const names = new Map();
  for (const run of runs) {
    const n = (seen.get(run.name) ?? 0) + 1;
    seen.set(run.name, n);
    names.set(run, n === 1 ? run.name : `${run.name} (${n})`);
  }
  return names;
}

// The faults' times as dashed vertical lines in their state's colour.
function drawFaultMarks(u, faults) {
  drawDashedVerticals(u, faults.map((fault) => ({
    x: fault.time, color: faultColour(fault.mode) })));
}

// A dashed vertical line across the plot at each mark's x ({x, color}) inside it.
export function drawDashedVerticals(u, marks) {
  if (marks.length === 0) return;
  const { ctx, bbox } = u;
  ctx.save();
  ctx.lineWidth = 2 * uPlot.pxRatio;
  ctx.setLineDash([6 * uPlot.pxRatio, 4 * uPlot.pxRatio]);
  for (const mark of marks) {
    const left = u.valToPos(mark.x, 'x', true);
    if (left < bbox.left || left > bbox.left + bbox.width) continue;
    ctx.strokeStyle = mark.color;
    ctx.beginPath();
    ctx.moveTo(left, bbox.top);
    ctx.lineTo(left, bbox.top + bbox.height);
    ctx.stroke();
  }
  ctx.restore();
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

// The columns (after the time) with values a log axis cannot show (zero or
// below) left out as gaps.
function positiveOnly([x, ...columns]) {
  return [x, ...columns.map((column) => Array.from(column, (v) => (v > 0 ? v : null)))];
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

// null (no prediction) reads "none".
export function formatMetres(value) {
  return value === null ? 'none' : `${formatNumber(value)} m`;
}

// Four significant digits; exponent form for very small or large values.
export function formatNumber(value) {
  if (value === 0) return '0';
  const magnitude = Math.abs(value);
  if (magnitude < 1e-3 || magnitude >= 1e5) return value.toExponential(3);
  return String(Number(value.toPrecision(4)));
}
