// Browser test of the campaign report (index.html of a campaign folder,
// docs/campaign-format.md#report) in Debian's headless Chromium: a real tiny
// campaign that the binary runs (N × kp, robots placed at random on the
// surface, a kept trial per cell), and
// fixture campaigns (campaign_fixture.mjs) whose report the binary writes: a
// sweep of N × kp, one cell with no theory and no kept trials, N drawn per
// trial, and broken summaries.
//
//   COTRANSPORT_BINARY=build/cotransport COTRANSPORT_REPORT_WRITER=build/tests/web/write_campaign_report \
//     node tests/web/campaign_report.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import look from '../../web/look.json' with { type: 'json' };
import { findChromiumOrSkip, openPage, pixelsDiffering, siteInChromium } from './browser.mjs';
import { writeCampaign } from './campaign_fixture.mjs';
import { formatNumber, RUN_COLORS } from '../../web/src/plots.js';
import { gridLabel } from '../../web/src/report_data.js';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const WRITER = process.env.COTRANSPORT_REPORT_WRITER ?? join(SOURCE, 'build', 'tests', 'web', 'write_campaign_report');
const MARKUP_TITLE = 'Tiny <b>bold</b> sweep <img src=x onerror="window.__injected=1">';
const KP = [0.3, 0.5];
const SWEEP_GRID = { 'robots.count': [2, 4, 6], 'controller.kp': KP };
const TRIALS = 12;
// A kp sweep at one N, spanning more than a decade.
const KP_SWEEP = [0.1, 0.3, 1, 3];
// A canvas of a drawn plot has thousands of non-white pixels (axes, grid,
// curves); an empty one only its axes' few hundred.
const DRAWN_PIXELS = 2000;

// The real campaign: the paper's box for 2 s at dt 0.01 (trials take
// milliseconds) with N robots placed at random on its surface, placed and
// turned at random, the worst trial of each cell kept.
const SHORT_BOX = {
  format: 'cotransport.scenario/1', name: 'short-box',
  payload: { shape: { type: 'box', size: [1.2, 0.8, 0.4] }, mass: 20.0, position: [2.0, 1.5, 1.0] },
  robot: { mass: 9.58, size: 0.32 },
  robots: [{ position: [0.84, 0.2, 0.0], grip: [0.6, 0.2, 0.0] }, { position: [-0.84, 0.0, 0.0], grip: [-0.6, 0.0, 0.0] },
    { position: [0.3, 0.64, 0.0], grip: [0.3, 0.4, 0.0] }, { position: [0.0, -0.64, 0.1], grip: [0.0, -0.4, 0.1] }],
  controller: { type: 'pd', kp: 0.5, kd: 5.0 },
  target: [0.0, 0.0, 0.0],
  simulation: { duration: 2.0, timestep: 0.01, output_rate: 10.0 },
};
const PLAN = {
  format: 'cotransport.campaign/1', name: 'tiny', title: MARKUP_TITLE, scenario: 'short-box.json', seed: 3, trials: 6,
  grid: { 'robots.count': [2, 4], 'controller.kp': KP },
  random: { robots: { surface: true }, 'payload.position': { uniform: [[1, 1, 0], [3, 2, 2]] }, 'payload.orientation': { rotation: 'uniform' } },
  keep: { worst: 1, by: 'final_error_norm' },
};

const summaries = {};
const served = siteInChromium(findChromiumOrSkip(), (root) => {
  const folder = (name) => {
    mkdirSync(join(root, name));
    return join(root, name);
  };
  const plans = folder('plans');
  writeFileSync(join(plans, 'short-box.json'), JSON.stringify(SHORT_BOX));
  writeFileSync(join(plans, 'tiny.json'), JSON.stringify(PLAN));
  execFileSync(BINARY, ['campaign', join(plans, 'tiny.json'), '--out', join(root, 'real'), '--jobs', '2', '--quiet'], { stdio: 'pipe' });
  summaries.real = JSON.parse(readFileSync(join(root, 'real', 'summary.json'), 'utf8'));

  summaries.sweep = writeCampaign(folder('sweep'), { name: 'sweep', grid: SWEEP_GRID, trials: TRIALS });
  summaries.one = writeCampaign(folder('one-cell'), { name: 'one', title: 'One cell', trials: 7, theory: false,
    columns: ['final_error_norm'] });
  summaries.drawn = writeCampaign(folder('drawn-n'), { name: 'drawn', grid: { 'controller.kp': KP },
    trials: 30, drawnN: [3, 5, 8] });
  summaries.kp = writeCampaign(folder('kp-sweep'), { name: 'kp', grid: { 'controller.kp': KP_SWEEP }, trials: TRIALS });
  summaries.obstacles = writeCampaign(folder('obstacles'), { name: 'obstacles', grid: { 'safety.clearance': [0.8, 0.01] },
    trials: 5, outcomes: [{ reached: 1, blocked: 0, moving: 0, collided: 0 }, { reached: 0.6, blocked: 0.2, moving: 0.2, collided: 1 }],
    warnings: [{ slow_to_settle: 0, inside_clearance: 0, not_settled: 0 }, { slow_to_settle: 0.2, inside_clearance: 0, not_settled: 0.4 }] });
  const none = { signal: 0, exit: 0, timeout: 0, out_of_memory: 0, error: 0 };
  summaries.failures = writeCampaign(folder('failures'), { name: 'failures', grid: { 'controller.kp': [0.3, 0.5] },
    trials: 5, failures: [none, { ...none, signal: 2, timeout: 1 }] });
  for (const name of ['sweep', 'one-cell', 'drawn-n', 'kp-sweep', 'obstacles', 'failures']) execFileSync(WRITER, [join(root, name)], { stdio: 'pipe' });
  // Broken campaigns: the report's files with no summary.json, or one of another format.
  for (const [name, summary] of [['no-summary', null], ['bad-format', '{"format": "cotransport.campaign-summary/9"}']]) {
    const broken = folder(name);
    for (const file of ['index.html', 'report.js', 'style.css', 'results.csv']) copyFileSync(join(root, 'sweep', file), join(broken, file));
    if (summary) writeFileSync(join(broken, 'summary.json'), summary);
  }
});

const openReport = (name) => openPage(served.chromium.context, `${served.server.url}${name}/`);

// The report's uPlot charts as data: series labels and data columns.
const charts = (page) => page.evaluate(() => Object.fromEntries(Object.entries(window.cotransportReport.charts)
  .filter(([, u]) => u).map(([name, u]) => [name, { labels: u.series.map((s) => s.label), data: u.data.map((c) => [...c]) }])));

async function drawnPixels(page, selector) {
  const shot = await page.locator(`${selector} canvas`).screenshot();
  return pixelsDiffering(page, shot, [255, 255, 255]);
}

describe('the campaign report', () => {
  test('a real campaign: ready, the title as text, its plots drawn', async () => {
    const summary = summaries.real;
    const page = await openReport('real');
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.deepEqual(page.scriptErrors, []);
    // The title shows literally and runs nothing.
    assert.equal(await page.textContent('h1'), MARKUP_TITLE);
    assert.equal(await page.locator('h1 b, h1 img').count(), 0);
    assert.equal(await page.evaluate(() => window.__injected), undefined);
    assert.equal(await page.title(), `${MARKUP_TITLE} · cotransport campaign`);

    const { error, settled, histogram } = await charts(page);
    assert.deepEqual(error.data[0], PLAN.grid['robots.count']);
    assert.equal(error.labels.length, 1 + KP.length * 5);  // per kp: median, p5, p95, mean, theory
    for (const kp of KP) {
      const cells = summary.cells.filter((cell) => cell.grid['controller.kp'] === kp);
      const curve = (what) => error.data[error.labels.indexOf(`controller.kp = ${kp}: ${what}`)];
      assert.deepEqual(curve('median'), cells.map((cell) => cell.stats.final_error_norm.median));
      assert.deepEqual(curve('theory, mean |ρ_o|/N'), cells.map((cell) => cell.theory.predicted_error_norm_mean));
    }
    assert.deepEqual(settled.data[1], summary.cells.map((cell) => cell.settled_fraction));
    assert.equal(histogram.data[1].reduce((sum, v) => sum + v, 0), PLAN.trials * summary.cells.length);
    for (const plot of ['#error-plot', '#settled-plot', '#histogram-plot']) {
      assert.ok(await drawnPixels(page, plot) > DRAWN_PIXELS, plot);
    }
    // Two seconds are too short to settle.
    assert.equal(await page.textContent('#settling-plot .note'), 'No trial settled.');
    await page.close();
  });

  test('a sweep of N × kp: error against N with theory and bands, one curve per kp, with a legend', async () => {
    const summary = summaries.sweep;
    const page = await openReport('sweep');
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const { error } = await charts(page);
    assert.deepEqual(error.data[0], [2, 4, 6]);
    assert.equal(error.labels.length, 1 + KP.length * 5);
    for (const kp of KP) {
      const cells = summary.cells.filter((cell) => cell.grid['controller.kp'] === kp);
      const curve = (what) => error.data[error.labels.indexOf(`controller.kp = ${kp}: ${what}`)];
      for (const what of ['median', 'p5', 'p95', 'mean']) {
        assert.deepEqual(curve(what), cells.map((cell) => cell.stats.final_error_norm[what]), what);
      }
      assert.deepEqual(curve('theory, mean |ρ_o|/N'), cells.map((cell) => cell.theory.predicted_error_norm_mean));
    }
    // The p5-p95 band of each curve.
    assert.equal(await page.evaluate(() => window.cotransportReport.charts.error.bands.length), KP.length);
    assert.ok((await page.textContent('#error-plot .u-legend')).includes('controller.kp = 0.5: theory'));
    assert.ok(await drawnPixels(page, '#error-plot') > DRAWN_PIXELS);
    // On logarithmic axes, the same curves.
    await page.check('#error-log');
    assert.deepEqual(await page.evaluate(() => ['x', 'y'].map((s) => window.cotransportReport.charts.error.scales[s].distr)), [3, 3]);
    assert.deepEqual((await charts(page)).error.data, error.data);
    assert.ok(await drawnPixels(page, '#error-plot') > DRAWN_PIXELS);
    await page.close();
  });

  test('a kp sweep at one N plots against kp, on a logarithmic axis; the picker puts any grid key or N on x', async () => {
    const summary = summaries.kp;
    const page = await openReport('kp-sweep');
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.deepEqual(page.scriptErrors, []);
    assert.equal(await page.inputValue('#error-axis'), 'controller.kp');
    assert.deepEqual(await page.locator('#error-axis option').evaluateAll((options) => options.map((o) => o.value)), ['N', 'controller.kp']);
    assert.equal(await page.textContent('#error-heading'), 'Final error against controller.kp');
    const { error } = await charts(page);
    assert.deepEqual(error.data[0], KP_SWEEP);
    assert.equal(error.labels.length, 1 + 5);  // one curve: median, p5, p95, mean, theory
    assert.deepEqual(error.data[error.labels.indexOf('median')], summary.cells.map((cell) => cell.stats.final_error_norm.median));
    assert.deepEqual(error.data[error.labels.indexOf('theory, mean |ρ_o|/N')], summary.cells.map((cell) => cell.theory.predicted_error_norm_mean));
    // 0.1 to 3 spans a decade: logarithmic in x, linear in y until asked.
    const distr = () => page.evaluate(() => ['x', 'y'].map((s) => window.cotransportReport.charts.error.scales[s].distr));
    assert.deepEqual(await distr(), [3, 1]);
    assert.ok(await drawnPixels(page, '#error-plot') > DRAWN_PIXELS);
    // The median, the mean and the theory each in a colour of its own, the latter two from look.json.
    const strokes = await page.evaluate(() => Object.fromEntries(window.cotransportReport.charts.error.series.slice(1)
      .map((s) => [s.label, s._stroke ?? (typeof s.stroke === 'function' ? s.stroke() : s.stroke)])));
    assert.equal(strokes.median, RUN_COLORS[0]);
    assert.equal(strokes.mean, look.report.mean_color);
    assert.equal(strokes['theory, mean |ρ_o|/N'], look.report.theory_color);
    assert.equal(new Set([strokes.median, strokes.mean, strokes['theory, mean |ρ_o|/N']]).size, 3);
    // N picked: every cell at N = 4, as the plot drew a kp sweep before it picked its axis.
    await page.selectOption('#error-axis', 'N');
    assert.equal(await page.textContent('#error-heading'), 'Final error against N');
    assert.deepEqual((await charts(page)).error.data[0], [4]);
    assert.equal((await charts(page)).error.labels.length, 1 + KP_SWEEP.length * 5);  // a curve per kp
    await page.close();
  });

  test('a sweep of N × kp opens against N; the picker plots it against kp, a curve per N', async () => {
    const page = await openReport('sweep');
    assert.equal(await page.inputValue('#error-axis'), 'N');
    await page.selectOption('#error-axis', 'controller.kp');
    const { error } = await charts(page);
    assert.deepEqual(error.data[0], KP);
    assert.ok(error.labels.includes('robots.count = 6: median'));
    // 0.3 to 0.5 is no decade: linear.
    assert.deepEqual(await page.evaluate(() => window.cotransportReport.charts.error.scales.x.distr), 1);
    await page.close();
  });

  test('settled share and settling time per cell, and histograms that follow the pick', async () => {
    const summary = summaries.sweep;
    const page = await openReport('sweep');
    const { settled, settling, histogram } = await charts(page);
    assert.deepEqual(settled.data[1], summary.cells.map((cell) => cell.settled_fraction));
    assert.deepEqual(settling.data[1], summary.cells.map((cell) => cell.stats.settling_time.median));
    assert.deepEqual(settling.data[3], summary.cells.map((cell) => cell.stats.settling_time.p95));
    assert.ok(await drawnPixels(page, '#settled-plot') > DRAWN_PIXELS);
    assert.ok(await drawnPixels(page, '#settling-plot') > DRAWN_PIXELS);
    // Each cell whose point stands for fewer than all its trials says how many
    // (a median of 1 trial of 800 looked like the others'); kp = 0.5 settles every trial.
    const caption = await page.textContent('#settling-counts');
    const partial = summary.cells.filter((cell) => cell.stats.settling_time.count !== cell.count);
    assert.ok(partial.length > 0 && partial.length < summary.cells.length, caption);
    for (const cell of summary.cells) {
      const said = `${gridLabel(cell, summary.grid_keys)}: ${cell.stats.settling_time.count} of ${cell.count} trials`;
      assert.equal(caption.includes(said), partial.includes(cell), `${said} in ${caption}`);
    }

    const total = (chart) => chart.data[1].reduce((sum, v) => sum + v, 0);
    assert.equal(total(histogram), TRIALS * summary.cells.length);
    assert.ok(await drawnPixels(page, '#histogram-plot') > DRAWN_PIXELS);
    await page.selectOption('#histogram-pick', 'cell:4');
    assert.equal(total((await charts(page)).histogram), TRIALS);
    await page.selectOption('#histogram-pick', 'N:4');
    assert.equal(total((await charts(page)).histogram), 2 * TRIALS);  // two cells have N = 4
    await page.close();
  });

  test('the statistics table holds summary.json\'s numbers', async () => {
    const summary = summaries.real;
    const page = await openReport('real');
    const table = await page.evaluate(() => [...document.querySelectorAll('#stats tbody tr')].map((tr) => ({
      cell: tr.dataset.cell, column: tr.dataset.column,
      stats: Object.fromEntries([...tr.querySelectorAll('td[data-stat]')].map((td) => [td.dataset.stat, [td.dataset.value, td.textContent]])),
    })));
    // Columns with no value in any cell (here the robot effects' figures) are named below, not tabled.
    const shown = summary.columns.filter((column) => summary.cells.some((cell) => cell.stats[column].count > 0));
    const empty = summary.columns.filter((column) => !shown.includes(column));
    assert.ok(shown.includes('final_error_norm') && empty.includes('max_peak_thrust'));
    assert.equal(await page.textContent('#stats-empty'), `No values in any cell, so not shown: ${empty.join(', ')}.`);
    assert.equal(table.length, summary.cells.length * shown.length);
    for (const cell of summary.cells) {
      for (const column of shown) {
        const row = table.find((r) => r.cell === String(cell.cell) && r.column === column);
        assert.ok(row, `a row for cell ${cell.cell}, ${column}`);
        for (const [name, value] of Object.entries(cell.stats[column])) {
          assert.equal(row.stats[name][0], value === null ? '' : String(value), `cell ${cell.cell} ${column} ${name}`);
          assert.equal(row.stats[name][1], value === null ? '—' : name === 'count' ? String(value) : formatNumber(value));
        }
      }
    }
    // Each cell's own figures, its warning shares among them (a real campaign's summary has them).
    const figures = await page.evaluate(() => [...document.querySelectorAll('#stats td[data-field]')].map((td) => [td.dataset.field, td.dataset.value]));
    assert.deepEqual(figures, summary.cells.flatMap((cell) => [['cell', String(cell.cell)],
      ...summary.grid_keys.map((key) => [`grid.${key}`, String(cell.grid[key])]),
      ['N', String(cell.N)], ['count', String(cell.count)], ['settled_fraction', String(cell.settled_fraction)],
      ['warnings', JSON.stringify(cell.warnings)]]));
    await page.close();
  });

  test('each cell\'s warning shares are shown, the codes no trial has left out; a summary without them, no such column', async () => {
    const page = await openReport('obstacles');
    const shown = await page.evaluate(() => [...document.querySelectorAll('#stats td[data-field="warnings"]')]
      .map((td) => [td.textContent, td.dataset.value]));
    assert.deepEqual(shown, [
      ['none', JSON.stringify(summaries.obstacles.cells[0].warnings)],
      ['slow_to_settle 20 %, not_settled 40 %', JSON.stringify(summaries.obstacles.cells[1].warnings)]]);
    assert.ok((await page.textContent('#stats thead')).includes('Warnings'));
    await page.close();
    const plain = await openReport('sweep');
    assert.equal(await plain.locator('#stats td[data-field="warnings"]').count(), 0);
    await plain.close();
  });

  test('a campaign with obstacles shows each cell\'s outcome shares; one without, no such column', async () => {
    const page = await openReport('obstacles');
    const shown = await page.evaluate(() => [...document.querySelectorAll('#stats td[data-field="outcomes"]')]
      .map((td) => [td.textContent, td.dataset.value]));
    assert.deepEqual(shown, [
      ['reached 100 %, blocked 0 %, moving 0 %; collided 0 %', JSON.stringify(summaries.obstacles.cells[0].outcomes)],
      ['reached 60 %, blocked 20 %, moving 20 %; collided 100 %', JSON.stringify(summaries.obstacles.cells[1].outcomes)]]);
    assert.ok((await page.textContent('#stats thead')).includes('Outcomes'));
    await page.close();
    const plain = await openReport('sweep');
    assert.equal(await plain.locator('#stats td[data-field="outcomes"]').count(), 0);
    assert.ok(!(await plain.textContent('#stats thead')).includes('Outcomes'));
    await plain.close();
  });

  test('a campaign with failed trials shows each cell\'s failures by kind; one without, no such column', async () => {
    const page = await openReport('failures');
    const shown = await page.evaluate(() => [...document.querySelectorAll('#stats td[data-field="failures"]')]
      .map((td) => [td.textContent, td.dataset.value]));
    assert.deepEqual(shown, [
      ['0', JSON.stringify(summaries.failures.cells[0].failures)],
      ['3: signal 2, timeout 1', JSON.stringify(summaries.failures.cells[1].failures)]]);
    assert.ok((await page.textContent('#stats thead')).includes('Failed'));
    await page.close();
    const plain = await openReport('sweep');
    assert.equal(await plain.locator('#stats td[data-field="failures"]').count(), 0);
    assert.ok(!(await plain.textContent('#stats thead')).includes('Failed'));
    await plain.close();
  });

  test('a kept trial\'s link opens it in the viewer, which becomes ready', async () => {
    const kept = summaries.real.cells[1].kept[0];
    const page = await openReport('real');
    assert.equal(await page.locator('#kept a', { hasText: /^trial / }).count(), summaries.real.cells.length);
    const link = page.locator('#kept a', { hasText: `trial ${kept.trial} (${kept.name})` });
    assert.equal(await link.getAttribute('href'), kept.viewer);
    await Promise.all([page.waitForURL(/trials\/viewer\.html/), link.click()]);
    await page.waitForSelector('body[data-ready], body[data-error]', { timeout: 30_000 });
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.equal(await page.evaluate(() => window.cotransportViewer.runs[0].name), kept.name);
    await page.close();
  });

  test('one cell with no theory, no kept trials and one summarized column', async () => {
    const summary = summaries.one;
    const page = await openReport('one-cell');
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.deepEqual(page.scriptErrors, []);
    const { error, settled, settling, histogram } = await charts(page);
    assert.deepEqual(error.data[0], [4]);
    assert.deepEqual(error.labels, ['N', 'median', 'p5', 'p95', 'mean']);  // no theory curve
    assert.deepEqual(error.data[1], [summary.cells[0].stats.final_error_norm.median]);
    assert.deepEqual(settled.data[1], [summary.cells[0].settled_fraction]);
    assert.equal(settling, undefined);
    assert.equal(await page.textContent('#settling-plot .note'), 'No settling_time statistics to draw.');
    assert.equal(histogram.labels[1], 'trials');  // no theory line
    assert.match(await page.textContent('#kept'), /No trials were kept/);
    assert.equal(await page.locator('#stats tbody tr').count(), 1);
    await page.close();
  });

  test('N drawn per trial: one curve per cell, its points the trials of each N', async () => {
    const page = await openReport('drawn-n');
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const { error } = await charts(page);
    assert.deepEqual(error.data[0], [3, 5, 8]);
    assert.equal(error.labels.length, 1 + 2 * 5);
    assert.ok(error.labels.includes('controller.kp = 0.3: median'));
    assert.ok(error.data[1].every((v) => v > 0));
    await page.close();
  });

  test('a missing or invalid summary.json, or a page from disk: data-error with a message naming the file', async () => {
    for (const [name, expected] of [['no-summary', /^summary\.json: cannot be fetched \(HTTP 404/],
      ['bad-format', /^summary\.json: format is "cotransport\.campaign-summary\/9"; this report reads "cotransport\.campaign-summary\/1" only$/]]) {
      const page = await openReport(name);
      assert.match(await page.getAttribute('body', 'data-error') ?? '', expected, name);
      assert.equal(await page.getAttribute('body', 'data-ready'), null);
      assert.match(await page.textContent('#message'), expected);
      await page.close();
    }
    // Opened from disk, where a page may not fetch: it says to serve the folder.
    const fromDisk = await openPage(served.chromium.context, pathToFileURL(join(served.site, 'real', 'index.html')).href);
    assert.match(await fromDisk.getAttribute('body', 'data-error'), /^summary\.json: cannot be fetched \(.*\): a page opened from disk cannot fetch files; serve this folder/);
    await fromDisk.close();
  });
});
