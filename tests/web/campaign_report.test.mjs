// Browser test of the campaign report (index.html of a campaign folder,
// docs/campaign-format.md#report) in Debian's headless Chromium: a real tiny
// campaign that the binary runs (two cells of kp, a kept trial each), and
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
import { fileURLToPath } from 'node:url';
import { findChromiumOrSkip, openPage, pixelsDiffering, siteInChromium } from './browser.mjs';
import { writeCampaign } from './campaign_fixture.mjs';
import { formatNumber } from '../../web/src/plots.js';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const WRITER = process.env.COTRANSPORT_REPORT_WRITER ?? join(SOURCE, 'build', 'tests', 'web', 'write_campaign_report');
const MARKUP_TITLE = 'Tiny <b>bold</b> sweep <img src=x onerror="window.__injected=1">';
const KP = [0.3, 0.5];
const SWEEP_GRID = { 'robots.count': [2, 4, 6], 'controller.kp': KP };
const TRIALS = 12;
// A canvas of a drawn plot has thousands of non-white pixels (axes, grid,
// curves); an empty one only its axes' few hundred.
const DRAWN_PIXELS = 2000;

// The real campaign: the paper's box for 2 s at dt 0.01 (trials take
// milliseconds), placed and turned at random, the worst trial of each cell kept.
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
  grid: { 'controller.kp': KP },
  random: { 'payload.position': { uniform: [[1, 1, 0], [3, 2, 2]] }, 'payload.orientation': { rotation: 'uniform' } },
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
  for (const name of ['sweep', 'one-cell', 'drawn-n']) execFileSync(WRITER, [join(root, name)], { stdio: 'pipe' });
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
    assert.deepEqual(error.data[0], [4]);  // the base scenario's four robots
    assert.equal(error.labels.length, 1 + KP.length * 5);  // per kp: median, p5, p95, mean, theory
    for (const [c, kp] of KP.entries()) {
      const curve = (what) => error.data[error.labels.indexOf(`controller.kp = ${kp}: ${what}`)];
      assert.deepEqual(curve('median'), [summary.cells[c].stats.final_error_norm.median]);
      assert.deepEqual(curve('theory, mean |ρ_o|/N'), [summary.cells[c].theory.predicted_error_norm_mean]);
    }
    assert.deepEqual(settled.data[1], summary.cells.map((cell) => cell.settled_fraction));
    assert.equal(histogram.data[1].reduce((sum, v) => sum + v, 0), PLAN.trials * KP.length);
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

  test('settled share and settling time per cell, and histograms that follow the pick', async () => {
    const summary = summaries.sweep;
    const page = await openReport('sweep');
    const { settled, settling, histogram } = await charts(page);
    assert.deepEqual(settled.data[1], summary.cells.map((cell) => cell.settled_fraction));
    assert.deepEqual(settling.data[1], summary.cells.map((cell) => cell.stats.settling_time.median));
    assert.deepEqual(settling.data[3], summary.cells.map((cell) => cell.stats.settling_time.p95));
    assert.ok(await drawnPixels(page, '#settled-plot') > DRAWN_PIXELS);
    assert.ok(await drawnPixels(page, '#settling-plot') > DRAWN_PIXELS);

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
    assert.equal(table.length, summary.cells.length * summary.columns.length);
    for (const cell of summary.cells) {
      for (const column of summary.columns) {
        const row = table.find((r) => r.cell === String(cell.cell) && r.column === column);
        assert.ok(row, `a row for cell ${cell.cell}, ${column}`);
        for (const [name, value] of Object.entries(cell.stats[column])) {
          assert.equal(row.stats[name][0], value === null ? '' : String(value), `cell ${cell.cell} ${column} ${name}`);
          assert.equal(row.stats[name][1], value === null ? '—' : name === 'count' ? String(value) : formatNumber(value));
        }
      }
    }
    // Each cell's own figures.
    const figures = await page.evaluate(() => [...document.querySelectorAll('#stats td[data-field]')].map((td) => [td.dataset.field, td.dataset.value]));
    assert.deepEqual(figures, summary.cells.flatMap((cell) => [['cell', String(cell.cell)],
      ...summary.grid_keys.map((key) => [`grid.${key}`, String(cell.grid[key])]),
      ['N', String(cell.N)], ['count', String(cell.count)], ['settled_fraction', String(cell.settled_fraction)]]));
    await page.close();
  });

  test('a kept trial\'s link opens it in the viewer, which becomes ready', async () => {
    const kept = summaries.real.cells[1].kept[0];
    const page = await openReport('real');
    assert.equal(await page.locator('#kept a', { hasText: /^trial / }).count(), KP.length);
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

  test('a missing or invalid summary.json: data-error with a message naming it', async () => {
    for (const [name, expected] of [['no-summary', /^summary\.json: cannot be fetched \(HTTP 404/],
      ['bad-format', /^summary\.json: format is "cotransport\.campaign-summary\/9"; this report reads "cotransport\.campaign-summary\/1" only$/]]) {
      const page = await openReport(name);
      assert.match(await page.getAttribute('body', 'data-error') ?? '', expected, name);
      assert.equal(await page.getAttribute('body', 'data-ready'), null);
      assert.match(await page.textContent('#message'), expected);
      await page.close();
    }
  });
});
