// Benchmark, not a test (docs/benchmarks.md, "Web viewer"): how long a run
// takes to open as a user opens it, from the click on its title in the
// site's index to its first frame (<body data-first-frame>) and to the whole
// page (<body data-ready>: every frame in, plots drawn), in headless Chromium.
// Two runs of paper-5 (10 robots, the rock mesh), simulated by the binary:
//   - long: a copy of the scenario with duration 1200 s at 30 Hz (36,001 frames),
//   - short: the scenario as shipped (150 s, 4,501 frames),
// so that the first frame of both can be compared: it should not depend on
// the run's length. Also the long run's standalone page from file://, and
// the frame rate the long run then plays at.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/bench_load.mjs [--repeats 5] [--baseline OTHER_BINARY]
//
// --baseline runs the same cases, in the same browser, on a site written by
// another build (say, of the main branch).
//
// Times are to when the browser has presented the drawing (with a software
// renderer most of the drawing happens at that paint): this viewer marks
// first-frame and ready once a frame has passed after the present. An older
// viewer, with no data-first-frame, set data-ready one frame before its
// present; for it the benchmark notes when the frame after the next one
// starts (two requestAnimationFrame callbacks) after data-ready appears, and
// counts that as both its first frame and its ready.

import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir, cpus } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { findChromium, launchChromium } from './browser.mjs';
import { serveFolder } from './static_server.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const option = (name, fallback) => {
  const at = process.argv.indexOf(name);
  return at > 0 ? process.argv[at + 1] : fallback;
};
const REPEATS = Number(option('--repeats', 5));
const BASELINE = option('--baseline', null);
const SCENARIO = join(SOURCE, 'assets', 'scenarios', 'paper-5-rock-10-uniform.json');
const SHORT = 'paper-5-rock-10-uniform';
const LONG = 'paper-5-rock-10-uniform-20min';
const PLAY_SECONDS = 3;

const chromiumPath = findChromium();
if (!chromiumPath) throw new Error('no Chromium found (install Debian\'s chromium, or set COTRANSPORT_CHROMIUM)');

const scratch = mkdtempSync(join(tmpdir(), 'cotransport-bench-'));
const chromium = await launchChromium(chromiumPath);
const servers = [];
try {
  const longScenario = join(scratch, `${LONG}.json`);
  writeFileSync(longScenario, JSON.stringify(longCopy(JSON.parse(readFileSync(SCENARIO, 'utf8')))));
  console.log(`machine: ${cpus().length} × ${cpus()[0].model}; ${execFileSync(chromiumPath, ['--version']).toString().trim()}`);
  const builds = [['this build', BINARY], ...(BASELINE ? [['baseline', BASELINE]] : [])];
  for (const [label, binary] of builds) {
    const folder = join(scratch, label.replace(/ /g, '-'));
    mkdirSync(folder);
    const start = performance.now();
    execFileSync(binary, ['run', longScenario, SCENARIO, '--no-video', '--standalone', '--quiet', '--out', folder], { stdio: 'pipe' });
    console.log(`${label} (${binary}): cotransport run --no-video --standalone of both: ${((performance.now() - start) / 1000).toFixed(2)} s`);
    const megabytes = (file) => {
      try {
        return (statSync(join(folder, file)).size / 1e6).toFixed(2);
      } catch {
        return '-';
      }
    };
    for (const name of [LONG, SHORT]) {
      const frames = JSON.parse(readFileSync(join(folder, `${name}.trajectory.json`), 'utf8')).frames.count;
      console.log(`  ${name}: ${frames} frames; trajectory ${megabytes(`${name}.trajectory.json`)} MB, ` +
        `packed header ${megabytes(`${name}.packed.json`)} MB + frames ${megabytes(`${name}.packed.bin`)} MB, ` +
        `standalone ${megabytes(`${name}.html`)} MB`);
    }
    console.log(`  viewer.js ${megabytes('viewer.js')} MB`);
    const server = await serveFolder(folder);
    servers.push(server);
    await timeCase(`${label}: long run from the index`, () => openFromIndex(server.url, LONG), true);
    await timeCase(`${label}: short run from the index`, () => openFromIndex(server.url, SHORT));
    await timeCase(`${label}: long run's standalone page from file://`, () => openPage(pathToFileURL(join(folder, `${LONG}.html`)).href));
  }
} finally {
  await chromium.close();
  for (const server of servers) await server.close();
  rmSync(scratch, { recursive: true, force: true });
}

// The scenario made 20 minutes long at 30 frames per second, its mesh found from anywhere.
function longCopy(scenario) {
  scenario.name = LONG;
  scenario.title += ' (20 minutes)';
  scenario.simulation.duration = 1200;
  scenario.simulation.output_rate = 30;
  scenario.payload.shape.file = resolve(dirname(SCENARIO), scenario.payload.shape.file);
  return scenario;
}

// Loads REPEATS times; prints the medians (min–max) of first frame and ready.
async function timeCase(label, load, measurePlayback = false) {
  const firstFrames = [], readies = [];
  let last = null;
  for (let i = 0; i < REPEATS; i++) {
    const { page, start } = await load();
    await page.waitForSelector('body[data-ready], body[data-error]', { timeout: 60_000 });
    await page.waitForFunction(() => typeof window.benchPresented.ready === 'number' || 'error' in document.body.dataset);
    last = await page.evaluate(() => ({
      error: document.body.dataset.error,
      origin: performance.timeOrigin,
      presented: window.benchPresented,
      marks: Object.fromEntries(performance.getEntriesByType('mark').map((m) => [m.name.replace('cotransport:', ''), m.startTime])),
    }));
    if (last.error) throw new Error(`${label}: ${last.error}`);
    // Milliseconds from `start` (epoch ms) to a time of this page.
    const since = (time) => last.origin + time - start;
    const marked = 'first-frame' in last.marks;
    firstFrames.push(since(marked ? last.marks['first-frame'] : last.presented.ready));
    readies.push(since(marked ? last.marks.ready : last.presented.ready));
    last.offset = last.origin - start;
    if (measurePlayback && i === REPEATS - 1) console.log(`${label}: playback ${await playbackRate(page)} frames/s drawn`);
    await page.close();
  }
  const steps = Object.entries(last.marks).map(([k, v]) => `${k} ${Math.round(v + last.offset)}`).join(', ');
  console.log(`${label}: first frame ${summary(firstFrames)}, data-ready ${summary(readies)} (${REPEATS} loads); ` +
    `last load, ms from the start: ${steps}`);
}

function summary(times) {
  const sorted = [...times].sort((a, b) => a - b);
  return `median ${Math.round(sorted[sorted.length >> 1])} ms (${Math.round(sorted[0])}–${Math.round(sorted[sorted.length - 1])})`;
}

// A new tab that notes, in window.benchPresented.ready, when the frame after
// the one that follows <body data-ready> starts (see above).
async function newPage() {
  const page = await chromium.context.newPage();
  await page.addInitScript(() => {
    window.benchPresented = {};
    const notePresented = () => {
      if (!('ready' in document.body.dataset) || 'ready' in window.benchPresented) return;
      window.benchPresented.ready = null;
      requestAnimationFrame(() => requestAnimationFrame(() => { window.benchPresented.ready = performance.now(); }));
    };
    document.addEventListener('DOMContentLoaded', () => {
      new MutationObserver(notePresented).observe(document.body, { attributes: true });
      notePresented();
    });
  });
  return page;
}

// Opens the index, then clicks the run's title as a user does; `start` is the click.
async function openFromIndex(siteUrl, name) {
  const page = await newPage();
  await page.goto(`${siteUrl}index.html`);
  await page.waitForFunction(() => typeof window.benchPresented.ready === 'number');
  const start = await page.evaluate((packed) => {
    const link = [...document.querySelectorAll('#runs a')].find((a) => a.getAttribute('href') === `viewer.html?run=${packed}`);
    const now = performance.timeOrigin + performance.now();
    link.click();
    return now;
  }, encodeURIComponent(`${name}.packed.json`));
  await page.waitForURL(/viewer\.html/);
  return { page, start };
}

// Opens `url` directly; `start` is the navigation's start.
async function openPage(url) {
  const page = await newPage();
  await page.goto(url);
  return { page, start: await page.evaluate(() => performance.timeOrigin) };
}

// Plays for PLAY_SECONDS and counts the display frames that drew the scene.
async function playbackRate(page) {
  return page.evaluate(async (seconds) => {
    const viewer = window.cotransportViewer;
    const renderer = viewer.scene.renderer;
    const drawnBefore = renderer.info.render.frame;
    viewer.togglePlay();
    const start = performance.now();
    await new Promise((done) => setTimeout(done, seconds * 1000));
    viewer.togglePlay();
    return ((renderer.info.render.frame - drawnBefore) / ((performance.now() - start) / 1000)).toFixed(1);
  }, PLAY_SECONDS);
}
