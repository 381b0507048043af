// The campaign report's data (web/src/report_data.js) in Node.js: reading
// summary.json and results.csv with their error messages, percentiles as
// numpy takes them, the curves of error against N, histograms, and kept
// trials' links that stay inside the folder.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { runNameProblem } from '../../web/src/run_names.js';
import {
  N_AXIS, axisChoices, columnStats, defaultAxis, errorCurves, histogram, keptFileHref, keptViewerHref, parseResults,
  percentile, readSummary,
} from '../../web/src/report_data.js';

const stats = (median) => ({ final_error_norm: { count: 2, mean: median, median, p5: median / 2, p95: median * 2, max: median * 3 } });
const summaryOf = (cells, gridKeys = ['robots.count', 'controller.kp']) => ({
  format: 'cotransport.campaign-summary/1', grid_keys: gridKeys, columns: ['final_error_norm'], cells,
});

test('percentiles interpolate between closest ranks, as numpy.percentile does by default', () => {
  // numpy.percentile([1, 2, 3, 4], [5, 50, 95]) = [1.15, 2.5, 3.85]; exact to rounding (1e-12).
  const sorted = [1, 2, 3, 4];
  for (const [p, expected] of [[5, 1.15], [50, 2.5], [95, 3.85], [0, 1], [100, 4]]) {
    assert.ok(Math.abs(percentile(sorted, p) - expected) < 1e-12, `p${p}`);
  }
  assert.deepEqual(columnStats([null, 3, 1, null, 2]), { count: 3, mean: 2, median: 2, p5: 1.1, p95: 2.9, max: 3 });
  assert.deepEqual(columnStats([null]), { count: 0, mean: null, median: null, p5: null, p95: null, max: null });
});

test('summary.json: the format and every key the report reads are checked, naming the key path', () => {
  const good = summaryOf([{ cell: 0, grid: { 'robots.count': 2, 'controller.kp': 0.3 }, N: 2, settled_fraction: 1,
    stats: stats(0.1), theory: null, kept: [] }]);
  assert.equal(readSummary(JSON.stringify(good)).cells.length, 1);
  const broken = (change) => {
    const copy = structuredClone(good);
    change(copy);
    return () => readSummary(JSON.stringify(copy));
  };
  assert.throws(() => readSummary('{"format": '), /^Error: summary\.json: not valid JSON/);
  assert.throws(broken((s) => { s.format = 'x/2'; }), /summary\.json: format is "x\/2"; this report reads "cotransport\.campaign-summary\/1" only/);
  assert.throws(broken((s) => { delete s.cells; }), /summary\.json: cells is undefined, not a list/);
  assert.throws(broken((s) => { delete s.cells[0].grid['controller.kp']; }), /summary\.json: cells\[0\]\.grid has no "controller\.kp"/);
  assert.throws(broken((s) => { s.cells[0].stats.final_error_norm.p95 = 'high'; }),
    /summary\.json: cells\[0\]\.stats\.final_error_norm\.p95 is "high", not a number or null/);
  assert.throws(broken((s) => { s.cells[0].N = 2.5; }), /summary\.json: cells\[0\]\.N is 2\.5/);
  assert.throws(broken((s) => { s.cells[0].theory = 3; }), /summary\.json: cells\[0\]\.theory is neither null nor/);
});

test('results.csv: numbers, empty fields as null, quoted fields; a short row names its line', () => {
  const { header, rows } = parseResults('cell,trial,note,settling_time\n0,1,"a, ""b""",\r\n1,0,x,12.5\n');
  assert.deepEqual(header, ['cell', 'trial', 'note', 'settling_time']);
  assert.deepEqual(rows, [{ cell: 0, trial: 1, note: 'a, "b"', settling_time: null }, { cell: 1, trial: 0, note: 'x', settling_time: 12.5 }]);
  assert.throws(() => parseResults('cell,trial,N\n0,0,2\n0,1\n'), /^Error: results\.csv: line 3 has 2 fields, the header 3$/);
  assert.throws(() => parseResults('trial,N\n'), /results\.csv: the header has no "cell" column/);
  assert.throws(() => parseResults(''), /results\.csv: empty/);
});

test('error against N: one curve per value of the other grid keys, points at each N, gaps where a curve has none', () => {
  const cell = (i, N, kp, median, theory) => ({ cell: i, grid: { 'robots.count': N, 'controller.kp': kp }, N,
    settled_fraction: 1, stats: stats(median), theory: theory === null ? null : { predicted_error_norm_mean: theory } });
  const { xs, curves } = errorCurves(summaryOf([cell(0, 4, 0.3, 0.2, 0.19), cell(1, 2, 0.3, 0.4, 0.41), cell(2, 4, 0.5, 0.1, null)]), []);
  assert.deepEqual(xs, [2, 4]);
  assert.deepEqual(curves.map((c) => c.label), ['controller.kp = 0.3', 'controller.kp = 0.5']);
  assert.deepEqual(curves[0].median, [0.4, 0.2]);
  assert.deepEqual(curves[0].p95, [0.8, 0.4]);
  assert.deepEqual(curves[0].theory, [0.41, 0.19]);
  assert.deepEqual(curves[1].median, [null, 0.1]);
  assert.deepEqual(curves[1].theory, [null, null]);

  // N drawn per trial (cells' N null): a curve per cell from its rows, grouped by N.
  const drawn = summaryOf([{ cell: 0, grid: {}, N: null, settled_fraction: 1, stats: {}, theory: null }], []);
  const rows = [[3, 0.3, 0.31], [5, 0.2, null], [3, 0.5, 0.29], [5, 0.4, null]].map(([N, error, predicted], trial) => ({
    cell: 0, trial, N, final_error_norm: error, predicted_error_norm: predicted }));
  const byTrial = errorCurves(drawn, rows);
  assert.deepEqual(byTrial.xs, [3, 5]);
  assert.equal(byTrial.curves[0].label, 'all trials');
  assert.deepEqual(byTrial.curves[0].median, [0.4, 0.30000000000000004]);
  assert.deepEqual(byTrial.curves[0].theory, [0.3, null]);
});

test('the x axis: N where it varies, else the first numeric grid key, else the first key; any grid key may be picked', () => {
  const cell = (i, grid, N = 4) => ({ cell: i, grid, N, settled_fraction: 1, stats: stats(0.1 * (i + 1)), theory: { predicted_error_norm_mean: 0.1 } });
  // A kp sweep at one N: the cells all at N = 4, so kp.
  const kp = summaryOf([0.1, 0.3, 1, 3].map((value, i) => cell(i, { 'controller.kp': value })), ['controller.kp']);
  assert.deepEqual(axisChoices(kp), [N_AXIS, 'controller.kp']);
  assert.equal(defaultAxis(kp, []), 'controller.kp');
  // N varies between cells: N, even where another key comes first.
  const both = summaryOf([cell(0, { 'controller.kp': 0.3, 'robots.count': 2 }, 2), cell(1, { 'controller.kp': 0.3, 'robots.count': 4 }, 4)],
    ['controller.kp', 'robots.count']);
  assert.deepEqual(axisChoices(both), [N_AXIS, 'controller.kp']);
  assert.equal(defaultAxis(both, []), N_AXIS);
  // N drawn per trial varies between a cell's trials: N.
  const drawn = summaryOf([cell(0, { 'controller.kp': 0.3 }, null)], ['controller.kp']);
  assert.equal(defaultAxis(drawn, [{ cell: 0, N: 3 }, { cell: 0, N: 5 }]), N_AXIS);
  assert.equal(defaultAxis(drawn, [{ cell: 0, N: 3 }, { cell: 0, N: 3 }]), 'controller.kp');
  // The first key whose values are all numbers, past one of text; else the first key; else N.
  const shapes = summaryOf([cell(0, { 'payload.shape.type': 'box', 'controller.kd': 2 }), cell(1, { 'payload.shape.type': 'sphere', 'controller.kd': 5 })],
    ['payload.shape.type', 'controller.kd']);
  assert.equal(defaultAxis(shapes, []), 'controller.kd');
  const text = summaryOf([cell(0, { 'payload.shape.type': 'box' }), cell(1, { 'payload.shape.type': 'sphere' })], ['payload.shape.type']);
  assert.equal(defaultAxis(text, []), 'payload.shape.type');
  assert.equal(defaultAxis(summaryOf([cell(0, {})], []), []), N_AXIS);

  // Against kp: a point per cell at its kp, one curve, the cells' statistics; log where kp spans a decade.
  const curves = errorCurves(kp, [], 'controller.kp');
  assert.deepEqual(curves.xs, [0.1, 0.3, 1, 3]);
  assert.equal(curves.labels, null);
  assert.equal(curves.logX, true);
  assert.deepEqual(curves.curves.map((c) => c.label), ['all trials']);
  assert.deepEqual(curves.curves[0].median, kp.cells.map((c) => c.stats.final_error_norm.median));
  assert.deepEqual(curves.curves[0].theory, [0.1, 0.1, 0.1, 0.1]);
  // Against N, the same campaign piles every cell at N = 4 (what the plot did before it picked its axis).
  assert.deepEqual(errorCurves(kp, [], N_AXIS).xs, [4]);
  // Both sides of a decade: 0.2 to 1.99 is linear, 0.2 to 2 logarithmic; a value 0 or below never is.
  const span = (values) => errorCurves(summaryOf(values.map((v, i) => cell(i, { k: v })), ['k']), [], 'k').logX;
  assert.equal(span([0.2, 1.99]), false);
  assert.equal(span([0.2, 2]), true);
  assert.equal(span([0, 2, 20]), false);
  assert.equal(span([5]), false);
  // Against kp with N in the grid: a curve per N.
  const perN = errorCurves(both, [], 'controller.kp');
  assert.deepEqual(perN.xs, [0.3]);
  assert.deepEqual(perN.curves.map((c) => c.label), ['robots.count = 2', 'robots.count = 4']);
  // A key of text: by place, labelled with the values.
  const byShape = errorCurves(text, [], 'payload.shape.type');
  assert.deepEqual(byShape.xs, [0, 1]);
  assert.deepEqual(byShape.labels, ['box', 'sphere']);
  assert.equal(byShape.logX, false);
  assert.deepEqual(byShape.curves[0].median, [0.1, 0.2]);
});

test('histograms: every value in one bin, ⌈√n⌉ bins from 5 to 40', () => {
  const values = Array.from({ length: 100 }, (_, i) => i / 99);
  const { edges, counts } = histogram([...values, null]);
  assert.equal(counts.length, 10);
  assert.equal(edges.length, 11);
  assert.equal(counts.reduce((a, b) => a + b, 0), 100);
  assert.equal(edges[0], 0);
  assert.equal(edges[10], 1);
  assert.equal(histogram([0.2, 0.2]).counts.reduce((a, b) => a + b, 0), 2);
  assert.equal(histogram([1, 2]).counts.length, 5);
  assert.deepEqual(histogram([null]), { edges: [], counts: [] });
});

test('kept trials link into trials/ only', () => {
  assert.equal(keptViewerHref('trials/viewer.html?run=box-c0-t17.packed.json'), 'trials/viewer.html?run=box-c0-t17.packed.json');
  for (const bad of ['javascript:alert(1)', '//evil.example/trials/viewer.html', '../trials/viewer.html?run=a',
    'trials/../../viewer.html?run=a', 'trials/other.html?run=a', 'trials/viewer.html#x', null, 3,
    // The probe's defect 22: the page is right, the run it opens is elsewhere.
    'trials/viewer.html?run=https://evil.example/x.packed.json', 'trials/viewer.html?run=//evil.example/x.packed.json',
    'trials/viewer.html?run=data:application/json,{}', 'trials/viewer.html?run=../x.packed.json',
    'trials/viewer.html?run=a.packed.json&run=http%3A%2F%2Fevil.example%2Fb.json', 'trials/viewer.html?other=a',
    'trials/viewer.html']) {
    assert.equal(keptViewerHref(bad), null, String(bad));
  }
  assert.equal(keptFileHref('trials/box-c0-t17.trajectory.json'), 'trials/box-c0-t17.trajectory.json');
  assert.equal(keptFileHref('trials/a b.json'), 'trials/a%20b.json');
  for (const bad of ['box.trajectory.json', 'trials/../x.json', 'trials/.hidden', 'trials/', 'javascript:x']) {
    assert.equal(keptFileHref(bad), null, bad);
  }
});

test('the viewer opens run files of its own folder only', () => {
  for (const good of ['box-c0-t17.packed.json', 'paper-2.trajectory.json', 'a b.json', 'kp-0.5.packed.json']) {
    assert.equal(runNameProblem(good), null, good);
  }
  for (const bad of ['https://evil.example/x.json', '//evil.example/x.json', 'data:application/json,{}',
    'javascript:alert(1)', '../x.json', 'sub/x.json', '/etc/passwd', 'a\\b.json', '.hidden.json', 'x.json?y', 'x#y',
    'a\nb', '', null, 3]) {
    assert.match(runNameProblem(bad) ?? '(accepted)', /must/, String(bad));
  }
});
