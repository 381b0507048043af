// Benchmark, not a test (docs/benchmarks.md, "Web viewer"): how long a run
// takes to open as a user opens it, from the click on its title in the
// site's index to its first frame (<body data-first-frame>) and to the whole
// page (<body data-ready>: every frame in, plots drawn), in headless Chromium,
// against a baseline in the same browser: a minimal three.js page (12 lit
// boxes on a canvas the size of the viewer's, drawn by the three.js the
// viewer bundles) opened from the same index the same way.
// Two runs of paper-5 (10 robots, the rock mesh) at 30 Hz, simulated by the binary:
//   - long: a copy of the scenario with duration 1200 s (36,001 frames),
//   - short: the same with duration 120 s (3,601 frames),
// so that the first frame of both can be compared: it should not depend on
// the run's length. Also the long run's standalone page from file://, and
// the frame rate the long run then plays at. Prints each time as a ratio to
// the minimal page's first frame.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/bench_load.mjs [--repeats 5] [--baseline OTHER_BINARY]
//
// --baseline runs the same cases, in the same browser, on a site written by
// another build (say, of the main branch).
//
// Times are to when the browser has presented the drawing (with a software
// renderer most of the drawing happens at that paint): this viewer and the
// minimal page mark first-frame and ready once a frame has passed after the
// present. An older viewer, with no data-first-frame, set data-ready one
// frame before its present; for it the benchmark notes when the frame after
// the next one starts (two requestAnimationFrame callbacks) after data-ready
// appears, and counts that as both its first frame and its ready.

import { execFileSync } from 'node:child_process';
import { mkdirSync, mkdtempSync, readFileSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir, cpus } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { pathToFileURL } from 'node:url';
import { findChromium, launchChromium } from './browser.mjs';
import { serveFolder } from './static_server.mjs';
import { BINARY, SOURCE, clickThrough, option, playbackRate } from './bench_pages.mjs';

const REPEATS = Number(option('--repeats', 5));
const BASELINE = option('--baseline', null);
const SCENARIO = join(SOURCE, 'assets', 'scenarios', 'paper-5-rock-10-uniform.json');
const SHORT = 'paper-5-rock-10-uniform-2min';
const LONG = 'paper-5-rock-10-uniform-20min';
const MINIMAL = 'minimal-three.html';
const PLAY_SECONDS = 3;

const chromiumPath = findChromium();
if (!chromiumPath) throw new Error('no Chromium found (install Debian\'s chromium, or set COTRANSPORT_CHROMIUM)');

const scratch = mkdtempSync(join(tmpdir(), 'cotransport-bench-'));
const chromium = await launchChromium(chromiumPath);
const servers = [];
try {
  const scenarios = [[LONG, 1200, ' (20 minutes)'], [SHORT, 120, ' (2 minutes)']].map(([name, duration, suffix]) => {
    const file = join(scratch, `${name}.json`);
    writeFileSync(file, JSON.stringify(copyAt30Hz(JSON.parse(readFileSync(SCENARIO, 'utf8')), name, duration, suffix)));
    return file;
  });
  console.log(`machine: ${cpus().length} × ${cpus()[0].model}; ${execFileSync(chromiumPath, ['--version']).toString().trim()}`);
  const builds = [['this build', BINARY], ...(BASELINE ? [['baseline', BASELINE]] : [])];
  for (const [label, binary] of builds) {
    const folder = join(scratch, label.replace(/ /g, '-'));
    mkdirSync(folder);
    const start = performance.now();
    execFileSync(binary, ['run', ...scenarios, '--no-video', '--standalone', '--quiet', '--out', folder], { stdio: 'pipe' });
    await writeMinimalPage(folder);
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
    const size = await viewerCanvasSize(server.url, SHORT);
    const minimal = await timeCase(`${label}: minimal three.js page (${size.width}×${size.height}) from the index`,
      () => openFromIndex(server.url, null, `${MINIMAL}?width=${size.width}&height=${size.height}`));
    const long = await timeCase(`${label}: long run from the index`, () => openFromIndex(server.url, LONG), true);
    const short = await timeCase(`${label}: short run from the index`, () => openFromIndex(server.url, SHORT));
    await timeCase(`${label}: long run's standalone page from file://`, () => openPage(pathToFileURL(join(folder, `${LONG}.html`)).href));
    const ratio = (a, b) => (a / b).toFixed(2);
    console.log(`${label}: medians as ratios — first frame long/minimal ${ratio(long.firstFrame, minimal.firstFrame)}, ` +
      `short/minimal ${ratio(short.firstFrame, minimal.firstFrame)}, long/short ${ratio(long.firstFrame, short.firstFrame)}; ` +
      `data-ready long/minimal ${ratio(long.ready, minimal.firstFrame)}, short/minimal ${ratio(short.ready, minimal.firstFrame)}`);
  }
} finally {
  await chromium.close();
  for (const server of servers) await server.close();
  rmSync(scratch, { recursive: true, force: true });
}

// The scenario made `duration` seconds long at 30 frames per second, its mesh found from anywhere.
function copyAt30Hz(scenario, name, duration, suffix) {
  scenario.name = name;
  scenario.title += suffix;
  scenario.simulation.duration = duration;
  scenario.simulation.output_rate = 30;
  scenario.payload.shape.file = resolve(dirname(SCENARIO), scenario.payload.shape.file);
  delete scenario.expect;  // the shipped run's checks are for its own length
  return scenario;
}

// The baseline page: 12 lit boxes drawn once by the three.js the viewer
// bundles (web/node_modules, bundled by the viewer's esbuild), on a canvas
// of ?width=&height= CSS pixels; marks as the viewer does.
async function writeMinimalPage(folder) {
  const { build } = await import(pathToFileURL(join(SOURCE, 'web', 'node_modules', 'esbuild', 'lib', 'main.js')).href);
  const source = `
    import * as THREE from 'three';
    const query = new URLSearchParams(location.search);
    const canvas = document.getElementById('scene');
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    renderer.setPixelRatio(window.devicePixelRatio);
    renderer.setSize(Number(query.get('width')), Number(query.get('height')));
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0xffffff);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, -2, 5);
    scene.add(sun);
    const material = new THREE.MeshLambertMaterial({ color: 0x9ecae1 });
    for (let i = 0; i < 12; i++) {
      const box = new THREE.Mesh(new THREE.BoxGeometry(0.6, 0.4, 0.3), material);
      box.position.set((i % 4) - 1.5, Math.floor(i / 4) - 1, 0);
      scene.add(box);
    }
    const camera = new THREE.PerspectiveCamera(40, canvas.clientWidth / canvas.clientHeight, 0.1, 100);
    camera.position.set(3, -5, 4);
    camera.lookAt(0, 0, 0);
    renderer.render(scene, camera);
    performance.mark('cotransport:first-frame-drawn');
    requestAnimationFrame(() => requestAnimationFrame(() => {
      performance.mark('cotransport:first-frame');
      performance.mark('cotransport:ready');
      document.body.dataset.firstFrame = '';
      document.body.dataset.ready = '';
    }));`;
  await build({ stdin: { contents: source, resolveDir: join(SOURCE, 'web'), loader: 'js' }, bundle: true, minify: true,
    format: 'iife', outfile: join(folder, 'minimal-three.js'), logLevel: 'error' });
  writeFileSync(join(folder, MINIMAL), '<!doctype html><html><head><meta charset="utf-8"><title>minimal three.js</title>' +
    '<link rel="icon" href="data:,"></head><body style="margin:0"><canvas id="scene"></canvas>' +
    '<script src="minimal-three.js"></script></body></html>');
}

// The CSS size of the viewer's scene canvas with a run open.
async function viewerCanvasSize(siteUrl, name) {
  const { page } = await openFromIndex(siteUrl, name);
  await page.waitForSelector('body[data-ready], body[data-error]', { timeout: 60_000 });
  const size = await page.evaluate(() => {
    const canvas = document.getElementById('scene');
    return { width: canvas.clientWidth, height: canvas.clientHeight };
  });
  await page.close();
  return size;
}

// Loads REPEATS times; prints the medians (min–max) of first frame and ready,
// and returns the medians.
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
    if (measurePlayback && i === REPEATS - 1) console.log(`${label}: playback ${await playbackRate(page, PLAY_SECONDS)} frames/s drawn`);
    await page.close();
  }
  const steps = Object.entries(last.marks).map(([k, v]) => `${k} ${Math.round(v + last.offset)}`).join(', ');
  console.log(`${label}: first frame ${summary(firstFrames)}, data-ready ${summary(readies)} (${REPEATS} loads); ` +
    `last load, ms from the start: ${steps}`);
  return { firstFrame: median(firstFrames), ready: median(readies) };
}

function median(times) {
  return [...times].sort((a, b) => a - b)[times.length >> 1];
}

function summary(times) {
  const sorted = [...times].sort((a, b) => a - b);
  return `median ${Math.round(median(times))} ms (${Math.round(sorted[0])}–${Math.round(sorted[sorted.length - 1])})`;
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

// Opens the index, then clicks the run's title as a user does, or (with
// `href`) a link to that page put into the index; `start` is the click.
async function openFromIndex(siteUrl, name, href = null) {
  const page = await newPage();
  await page.goto(`${siteUrl}index.html`);
  await page.waitForFunction(() => typeof window.benchPresented.ready === 'number');
  const start = await clickThrough(page, href ?? `viewer.html?run=${encodeURIComponent(`${name}.packed.json`)}`);
  return { page, start };
}

// Opens `url` directly; `start` is the navigation's start.
async function openPage(url) {
  const page = await newPage();
  await page.goto(url);
  return { page, start: await page.evaluate(() => performance.timeOrigin) };
}
