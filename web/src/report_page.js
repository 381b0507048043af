// The campaign report (index.html of a campaign folder,
// docs/campaign-format.md#report): fetches summary.json and results.csv
// beside it and shows final error against N or a grid key with the theory's curve and
// percentile bands, settled share and settling time per cell, histograms of
// final error, the statistics per cell, and the kept trials, which open in
// the viewer of trials/. Text from the files goes in with textContent only.

import uPlot from 'uplot';
import look from '../look.json' with { type: 'json' };
import { RUN_COLORS, drawDashedVerticals, formatNumber } from './plots.js';
import { withCpuCanvases } from './cpu_canvas.js';
import {
  N_AXIS, STAT_NAMES, axisChoices, columnStats, defaultAxis, errorCurves, gridLabel, histogram, keptFileHref,
  keptViewerHref, parseResults, readSummary,
} from './report_data.js';

const PLOT_HEIGHT = 280;
const BAR_COLOR = '#377eb8';
// The headline plot's x axis has a tick per value up to this many values.
const MAX_VALUE_TICKS = 12;
// Cell labels on an axis turn when there are more than this many.
const UPRIGHT_CELL_LABELS = 8;
// The settling plot's caption names at most this many cells whose point stands for fewer than all their trials.
const MAX_LISTED_CELLS = 6;

export async function startReport() {
  try {
    const [summaryText, resultsText] = await Promise.all([fetchText('summary.json'), fetchText('results.csv')]);
    const summary = readSummary(summaryText);
    const results = parseResults(resultsText);
    performance.mark('cotransport:data-in');
    window.cotransportReport = new Report(summary, results);
    performance.mark('cotransport:ready');
    document.body.dataset.ready = '';
  } catch (error) {
    const message = document.getElementById('message');
    message.textContent = error.message;
    message.className = 'error';
    message.hidden = false;
    document.body.dataset.error = error.message;
  }
}

async function fetchText(file) {
  let response;
  try {
    response = await fetch(file);
  } catch (error) {
    const hint = location.protocol === 'file:'
      ? ': a page opened from disk cannot fetch files; serve this folder (for example `python3 -m http.server` here) and open it there'
      : '';
    throw new Error(`${file}: cannot be fetched (${error.message})${hint}`);
  }
  if (!response.ok) throw new Error(`${file}: cannot be fetched (HTTP ${response.status} ${response.statusText})`);
  return response.text();
}

class Report {
  constructor(summary, results) {
    this.summary = summary;
    this.results = results;
    this.charts = {};
    const title = summary.title || summary.name || 'cotransport campaign';
    document.title = `${title} · cotransport campaign`;
    document.getElementById('title').textContent = title;
    document.getElementById('campaign-facts').textContent = factsLine(summary);
    // Shown before the plots are made, which take their width from it.
    document.getElementById('report').hidden = false;
    this.errorPlot(document.getElementById('error-plot'), document.getElementById('error-log'),
      document.getElementById('error-axis'), document.getElementById('error-heading'));
    this.settledPlot(document.getElementById('settled-plot'));
    this.settlingPlot(document.getElementById('settling-plot'));
    this.histogramPicker(document.getElementById('histogram-pick'), document.getElementById('histogram-plot'));
    fillStatsTable(document.getElementById('stats'), document.getElementById('stats-empty'), summary);
    fillKept(document.getElementById('kept'), summary);
    window.addEventListener('resize', () => this.resize());
  }

  // Final error against the axis picked (N where it varies, else the plan's
  // first numeric grid key; axisChoices offers the others). Logarithmic on x
  // where the axis spans a decade, and on both axes when asked (a power law
  // of N is a line) and every value is positive.
  errorPlot(box, logBox, axisPick, heading) {
    const choices = axisChoices(this.summary);
    for (const key of choices) axisPick.append(option(key, key === N_AXIS ? 'N (robots)' : key));
    axisPick.disabled = choices.length === 1;
    axisPick.value = defaultAxis(this.summary, this.results.rows);
    const draw = () => {
      this.charts.error?.destroy();
      this.charts.error = null;
      const axis = axisPick.value;
      heading.textContent = `Final error against ${axis}`;
      this.charts.error = this.errorChart(box, logBox, axis);
    };
    logBox.addEventListener('change', draw);
    axisPick.addEventListener('change', draw);
    draw();
  }

  errorChart(box, logBox, axis) {
    const { xs, labels, logX, curves } = errorCurves(this.summary, this.results.rows, axis);
    box.replaceChildren();
    if (!curves.some((curve) => curve.median.some((v) => v !== null))) {
      logBox.disabled = true;
      note(box, 'No final_error_norm statistics to draw.');
      return null;
    }
    const series = [];
    const data = [xs];
    const bands = [];
    const whiskers = [];  // [p5, p95] series of each curve, drawn as whiskers where there is one x
    curves.forEach((curve, i) => {
      const color = RUN_COLORS[i % RUN_COLORS.length];
      const name = (what) => (curves.length === 1 ? what : `${curve.label}: ${what}`);
      const first = series.length + 1;  // uPlot's index of this curve's median; 0 is x
      series.push(
        { label: name('median'), stroke: color, width: 2, points: { show: true, size: 6 } },
        { label: name('p5'), stroke: withAlpha(color, 0.45), width: 1 },
        { label: name('p95'), stroke: withAlpha(color, 0.45), width: 1 },
        { label: name('mean'), stroke: look.report.mean_color, paths: () => null, points: { show: true, size: 8, fill: '#fff' } });
      data.push(curve.median, curve.p5, curve.p95, curve.mean);
      bands.push({ series: [first + 2, first + 1], fill: withAlpha(color, 0.13) });
      whiskers.push([first + 1, first + 2, color]);
      if (curve.theory.some((v) => v !== null)) {
        series.push({ label: name('theory, mean |ρ_o|/N'), stroke: look.report.theory_color, width: 1.5, dash: [6, 4], points: { show: true, size: 5 } });
        data.push(curve.theory);
      }
    });
    const numeric = labels === null;
    const positive = numeric && xs.every((x) => x > 0) && data.slice(1).every((column) => column.every((v) => v === null || v > 0));
    logBox.disabled = !positive;
    const log = positive && logBox.checked;
    const logXAxis = logX || log;
    const text = (x) => (numeric ? formatNumber(x) : labels[x] ?? '');
    // A tick per value where they are few; where many, uPlot's own ticks.
    const ticks = !numeric || xs.length <= MAX_VALUE_TICKS
      ? { splits: () => xs, filter: (u, splits) => splits, values: (u, splits) => splits.map(text) }
      : {};
    return makeChart(box, {
      scales: { x: { time: false, ...(logXAxis ? { distr: 3, range: ratioPaddedRange } : { range: numeric ? paddedRange : categoryRange }) }, y: log ? { distr: 3 } : {} },
      axes: [{ label: axis === N_AXIS ? 'N (robots)' : axis, ...ticks }, { label: 'final |e_o| (m)', size: 70 }],
      series: [{ label: axis, value: (u, x) => (x === null ? '—' : text(x)) }, ...series.map((s) => ({ spanGaps: true, ...s }))],
      bands,
      hooks: { draw: xs.length === 1 ? [(u) => whiskers.forEach(([low, high, color]) => drawWhiskers(u, low, high, color))] : [] },
    }, data);
  }

  settledPlot(box) {
    const { cells } = this.summary;
    this.charts.settled = makeChart(box, {
      scales: { x: { time: false, range: () => [-0.5, cells.length - 0.5] }, y: { range: [0, 1] } },
      axes: [cellAxis(this.summary), { label: 'share of trials settled', size: 60 }],
      series: [{ label: 'cell' }, {
        label: 'settled share', stroke: BAR_COLOR, fill: withAlpha(BAR_COLOR, 0.6),
        paths: uPlot.paths.bars({ size: [0.6, 80] }), points: { show: false },
      }],
    }, [cells.map((_, i) => i), cells.map((cell) => cell.settled_fraction)]);
  }

  settlingPlot(box) {
    const { cells } = this.summary;
    const stat = (name) => cells.map((cell) => cell.stats.settling_time?.[name] ?? null);
    const median = stat('median');
    if (median.every((v) => v === null)) {
      note(box, this.summary.columns.includes('settling_time') ? 'No trial settled.' : 'No settling_time statistics to draw.');
      return;
    }
    const hidden = { paths: () => null, points: { show: false } };
    // A point stands for the trials of its cell that settled, which may be 1 of 800.
    const settled = stat('count');
    const of = (i) => `${settled[i] ?? 0} of ${cells[i].count ?? '?'} trials`;
    this.charts.settling = makeChart(box, {
      scales: { x: { time: false, range: () => [-0.5, cells.length - 0.5] } },
      axes: [cellAxis(this.summary), { label: 'settling time (s)', size: 60 }],
      series: [{ label: 'cell' },
        { label: 'median', stroke: BAR_COLOR, paths: () => null, points: { show: true, size: 8, fill: BAR_COLOR },
          value: (u, v, s, i) => (v === null ? '—' : `${formatNumber(v)} s (${of(i)})`) },
        { label: 'p5', stroke: BAR_COLOR, ...hidden },
        { label: 'p95', stroke: BAR_COLOR, ...hidden }],
      hooks: { draw: [(u) => drawWhiskers(u, 2, 3, BAR_COLOR)] },
    }, [cells.map((_, i) => i), median, stat('p5'), stat('p95')]);
    const partial = cells.map((cell, i) => i).filter((i) => median[i] !== null && settled[i] !== cells[i].count);
    const caption = document.createElement('p');
    caption.className = 'note';
    caption.id = 'settling-counts';
    const name = (cell) => (this.summary.grid_keys.length ? gridLabel(cell, this.summary.grid_keys) : `cell ${cell.cell}`);
    const listed = partial.slice(0, MAX_LISTED_CELLS).map((i) => `${name(cells[i])}: ${of(i)}`);
    if (partial.length > MAX_LISTED_CELLS) listed.push(`${partial.length - MAX_LISTED_CELLS} more cells`);
    caption.textContent = partial.length === 0
      ? 'Each point stands for every trial of its cell.'
      : `Each point stands for the trials of its cell that settled: ${listed.join('; ')}.`;
    box.append(caption);
  }

  histogramPicker(select, box) {
    const { rows } = this.results;
    if (!this.results.header.includes('final_error_norm')) {
      select.disabled = true;
      note(box, 'results.csv has no final_error_norm column.');
      return;
    }
    select.append(option('all', `all ${rows.length} trials`));
    const perCell = document.createElement('optgroup');
    perCell.label = 'one cell';
    for (const cell of this.summary.cells) {
      const label = this.summary.grid_keys.length ? `cell ${cell.cell}: ${gridLabel(cell, this.summary.grid_keys)}` : `cell ${cell.cell}`;
      perCell.append(option(`cell:${cell.cell}`, label));
    }
    const perN = document.createElement('optgroup');
    perN.label = 'one N';
    const robotCounts = [...new Set(rows.map((row) => row.N).filter((n) => n !== null && n !== undefined))].sort((a, b) => a - b);
    for (const N of robotCounts) perN.append(option(`N:${N}`, `N = ${N}`));
    if (this.summary.cells.length > 1) select.append(perCell);
    if (robotCounts.length > 1) select.append(perN);
    this.pickHistogram = (value) => {
      select.value = value;
      this.charts.histogram?.destroy();
      box.replaceChildren();
      this.charts.histogram = histogramChart(box, rows.filter(rowFilter(value)));
    };
    select.addEventListener('change', () => this.pickHistogram(select.value));
    this.pickHistogram('all');
  }

  resize() {
    for (const chart of Object.values(this.charts).filter(Boolean)) {
      chart.setSize({ width: plotWidth(chart.root.parentElement), height: chart.height });
    }
  }
}

function factsLine(summary) {
  const parts = [];
  if (summary.name) parts.push(summary.name);
  parts.push(`${summary.cells.length} ${summary.cells.length === 1 ? 'cell' : 'cells'}`);
  if (summary.trials !== undefined) parts.push(`${summary.trials} trials per cell`);
  if (summary.seed !== undefined) parts.push(`seed ${summary.seed}`);
  if (summary.grid_keys.length) parts.push(`grid: ${summary.grid_keys.join(' × ')}`);
  if (summary.plan_hash) parts.push(`plan ${String(summary.plan_hash).slice(0, 12)}`);
  return parts.join(' · ');
}

function makeChart(box, options, data) {
  return withCpuCanvases(() => new uPlot({ width: plotWidth(box), height: PLOT_HEIGHT, legend: { live: true }, ...options }, data, box));
}

function plotWidth(box) {
  return Math.max(box.clientWidth - 4, 240);
}

function note(box, text) {
  const p = document.createElement('p');
  p.className = 'note';
  p.textContent = text;
  box.replaceChildren(p);
}

function option(value, text) {
  const element = document.createElement('option');
  element.value = value;
  element.textContent = text;
  return element;
}

// "#rrggbb" with an alpha channel.
function withAlpha(hex, alpha) {
  return hex + Math.round(alpha * 255).toString(16).padStart(2, '0');
}

// Room beside the outermost points, so none sits on the frame.
function paddedRange(u, min, max) {
  const pad = Math.max(0.5, (max - min) * 0.05);
  return [min - pad, max + pad];
}

// Half a place beside the first and last of values shown by their place.
function categoryRange(u, min, max) {
  return [min - 0.5, max + 0.5];
}

// The same on a logarithmic axis, which has no room below 0.
function ratioPaddedRange(u, min, max) {
  return [min / 1.15, max * 1.15];
}

// The x axis of a per-cell plot: one tick per cell, labelled with its grid values.
function cellAxis(summary) {
  const { cells, grid_keys: keys } = summary;
  const many = cells.length > UPRIGHT_CELL_LABELS;
  const label = (cell) => (keys.length ? keys.map((key) => String(cell.grid[key])).join(' · ') : `cell ${cell.cell}`);
  return {
    label: keys.length ? keys.join(' · ') : 'cell',
    splits: () => cells.map((_, i) => i),
    values: (u, splits) => splits.map((i) => (cells[i] ? label(cells[i]) : '')),
    rotate: many ? -60 : 0,
    size: many ? 90 : 50,
  };
}

// A vertical line per x from series `low` to series `high`.
function drawWhiskers(u, low, high, color) {
  const { ctx } = u;
  ctx.save();
  ctx.strokeStyle = color;
  ctx.lineWidth = 2 * uPlot.pxRatio;
  const cap = 5 * uPlot.pxRatio;
  u.data[0].forEach((x, i) => {
    const [a, b] = [u.data[low][i], u.data[high][i]];
    if (a === null || b === null) return;
    const left = u.valToPos(x, 'x', true);
    const [top, bottom] = [u.valToPos(b, 'y', true), u.valToPos(a, 'y', true)];
    ctx.beginPath();
    ctx.moveTo(left, top);
    ctx.lineTo(left, bottom);
    ctx.moveTo(left - cap, top);
    ctx.lineTo(left + cap, top);
    ctx.moveTo(left - cap, bottom);
    ctx.lineTo(left + cap, bottom);
    ctx.stroke();
  });
  ctx.restore();
}

function rowFilter(value) {
  if (value.startsWith('cell:')) return (row) => row.cell === Number(value.slice('cell:'.length));
  if (value.startsWith('N:')) return (row) => row.N === Number(value.slice('N:'.length));
  return () => true;
}

// The histogram of the rows' final error, with the theory's mean |ρ_o|/N over
// the same trials as a dashed line where they have predictions.
function histogramChart(box, rows) {
  const { edges, counts } = histogram(rows.map((row) => row.final_error_norm));
  if (counts.length === 0) {
    note(box, 'No final_error_norm values among these trials.');
    return null;
  }
  const theory = columnStats(rows.map((row) => row.predicted_error_norm ?? null)).mean;
  const centres = counts.map((_, i) => (edges[i] + edges[i + 1]) / 2);
  const low = Math.min(edges[0], theory ?? Infinity);
  const high = Math.max(edges[edges.length - 1], theory ?? -Infinity);
  const pad = (high - low) * 0.03;
  return makeChart(box, {
    scales: { x: { time: false, range: () => [low - pad, high + pad] }, y: { range: (u, min, max) => [0, Math.max(1, max) * 1.05] } },
    axes: [{ label: 'final |e_o| (m)' }, { label: 'trials', size: 50 }],
    series: [{ label: 'final |e_o| (bin centre)' }, {
      label: theory === null ? 'trials' : `trials (dashed: theory, mean |ρ_o|/N = ${formatNumber(theory)} m)`,
      stroke: BAR_COLOR, fill: withAlpha(BAR_COLOR, 0.6), paths: uPlot.paths.bars({ size: [1, Infinity], gap: 1 }),
      points: { show: false },
    }],
    hooks: { draw: [(u) => drawDashedVerticals(u, theory === null ? [] : [{ x: theory, color: look.report.theory_color }])] },
  }, [centres, counts]);
}

// One row per cell and summarized column; the cell's own figures span its
// rows. Columns with no value in any cell (an effect no trial had) are named
// below the table instead.
function fillStatsTable(table, emptyNote, summary) {
  const keys = summary.grid_keys;
  const listed = summary.columns.length ? summary.columns : Object.keys(summary.cells[0].stats);
  const hasValues = (column) => summary.cells.some((cell) => (cell.stats[column]?.count ?? 0) > 0);
  const shown = listed.filter(hasValues);
  const empty = listed.filter((column) => !hasValues(column));
  if (empty.length) {
    emptyNote.textContent = `No values in any cell, so not shown: ${empty.join(', ')}.`;
    emptyNote.hidden = false;
  }
  // Campaigns with obstacles: each cell's shares of the outcomes (summary.json's `outcomes`).
  const withOutcomes = summary.cells.some((cell) => cell.outcomes);
  // Campaigns where a trial failed (its law crashed, exited, hung, ran out of memory or reported an error):
  // each cell's counts by kind (summary.json's `failures`).
  const withFailures = summary.cells.some((cell) => failureCount(cell.failures) > 0);
  // Each cell's shares of the trials with each warning code (summary.json's `warnings`).
  const withWarnings = summary.cells.some((cell) => cell.warnings);
  const head = table.tHead.insertRow();
  for (const text of ['Cell', ...keys, 'N', 'Trials', ...(withFailures ? ['Failed'] : []), 'Settled',
    ...(withWarnings ? ['Warnings'] : []),
    ...(withOutcomes ? ['Outcomes'] : []), 'Column', ...STAT_NAMES]) {
    const th = document.createElement('th');
    th.textContent = text;
    head.append(th);
  }
  const body = table.tBodies[0];
  for (const cell of summary.cells) {
    const columns = shown.filter((column) => column in cell.stats);
    const rows = Math.max(columns.length, 1);
    const tr = body.insertRow();
    tr.dataset.cell = String(cell.cell);
    // The cell's own figures, marked with their key in summary.json (data-field).
    const spanning = (field, text, value) => {
      const td = numberCell(tr, text, value);
      td.rowSpan = rows;
      td.dataset.field = field;
    };
    spanning('cell', String(cell.cell), cell.cell);
    for (const key of keys) spanning(`grid.${key}`, String(cell.grid[key]), cell.grid[key]);
    spanning('N', cell.N === null ? 'drawn' : String(cell.N), cell.N);
    spanning('count', cell.count === undefined ? '—' : String(cell.count), cell.count ?? null);
    if (withFailures) spanning('failures', failuresText(cell.failures), cell.failures ? JSON.stringify(cell.failures) : null);
    spanning('settled_fraction', cell.settled_fraction === null ? '—' : `${Number((cell.settled_fraction * 100).toFixed(1))} %`,
      cell.settled_fraction);
    if (withWarnings) spanning('warnings', warningsText(cell.warnings), cell.warnings ? JSON.stringify(cell.warnings) : null);
    if (withOutcomes) spanning('outcomes', outcomesText(cell.outcomes), cell.outcomes ? JSON.stringify(cell.outcomes) : null);
    columns.forEach((column, i) => {
      const line = i === 0 ? tr : body.insertRow();
      line.dataset.cell = String(cell.cell);
      line.dataset.column = column;
      const name = line.insertCell();
      name.textContent = column;
      name.className = 'name';
      for (const name of STAT_NAMES) {
        const value = cell.stats[column][name];
        const td = numberCell(line, value === null ? '—' : name === 'count' ? String(value) : formatNumber(value), value);
        td.dataset.stat = name;
      }
    });
  }
}

function failureCount(failures) {
  return failures ? Object.values(failures).reduce((sum, n) => sum + n, 0) : 0;
}

// "3: signal 2, timeout 1" (the kinds with any), or "0".
export function failuresText(failures) {
  const total = failureCount(failures);
  if (total === 0) return '0';
  const kinds = Object.entries(failures).filter(([, n]) => n > 0).map(([kind, n]) => `${kind} ${n}`);
  return `${total}: ${kinds.join(', ')}`;
}

// "slow_to_settle 30 %, not_settled 40 %": the codes some trial of the cell
// has, in summary.json's order; "none" where no trial has one, a dash for a
// cell without the key.
export function warningsText(warnings) {
  if (!warnings) return '—';
  const held = Object.entries(warnings).filter(([, share]) => share > 0);
  if (held.length === 0) return 'none';
  return held.map(([code, share]) => `${code} ${Number((share * 100).toFixed(1))} %`).join(', ');
}

// "reached 90 %, blocked 10 %, moving 0 %; collided 20 %", or a dash for a cell without obstacles.
export function outcomesText(outcomes) {
  if (!outcomes) return '—';
  const share = (name) => `${name} ${Number((outcomes[name] * 100).toFixed(1))} %`;
  return `${['reached', 'blocked', 'moving'].map(share).join(', ')}; ${share('collided')}`;
}

// A table cell showing `text`, with the exact value in data-value (and its tooltip).
function numberCell(row, text, value) {
  const td = row.insertCell();
  td.textContent = text;
  td.dataset.value = value === null || value === undefined ? '' : String(value);
  td.title = td.dataset.value;
  return td;
}

function fillKept(box, summary) {
  const cells = summary.cells.filter((cell) => (cell.kept ?? []).length > 0);
  if (cells.length === 0) {
    note(box, 'No trials were kept (a plan\'s "keep" keeps the trajectories of the worst trials of each cell).');
    return;
  }
  const intro = document.createElement('p');
  const list = document.createElement('a');
  list.href = 'trials/index.html';
  list.textContent = 'the viewer\'s list of them';
  intro.append('Each opens in the viewer; also ', list, '.');
  box.append(intro);
  for (const cell of cells) {
    const heading = document.createElement('h3');
    heading.textContent = summary.grid_keys.length ? `Cell ${cell.cell}: ${gridLabel(cell, summary.grid_keys)}` : `Cell ${cell.cell}`;
    const ul = document.createElement('ul');
    ul.className = 'kept';
    for (const kept of cell.kept) ul.append(keptItem(kept));
    box.append(heading, ul);
  }
}

function keptItem(kept) {
  const li = document.createElement('li');
  const viewer = keptViewerHref(kept.viewer);
  const name = `trial ${kept.trial} (${kept.name})`;
  if (viewer) {
    const open = document.createElement('a');
    open.href = viewer;
    open.textContent = name;
    li.append(open);
  } else {
    li.append(`${name}: its viewer link ${JSON.stringify(kept.viewer)} does not lead to trials/viewer.html, so it is not linked`);
  }
  if (kept.by !== undefined && typeof kept.value === 'number') li.append(` · ${kept.by} = ${formatNumber(kept.value)}`);
  const file = keptFileHref(kept.trajectory);
  if (file) {
    const link = document.createElement('a');
    link.href = file;
    link.textContent = 'trajectory file';
    li.append(' · ', link);
  }
  return li;
}
