// Benchmark, not a test (docs/benchmarks.md, "Web viewer"): the viewer
// against two baselines in the same headless Chromium, loads alternating,
// each page opened from the site's index by a click as a user opens a run,
// timed from the click to <body data-first-frame> and <body data-ready> as
// the page sets them (a MutationObserver notes when):
//
// - teams (issue 24): a 1000-robot run (paper-2's box with 1000 robots
//   placed on its surface by area, as a campaign's `"robots": {"surface":
//   true}` places them; 30 s at 10 Hz) against the 4-robot paper-2 run as
//   shipped (120 s), and the frame rate each then plays at;
// - floor (issue 25): paper-5 (10 robots, the rock mesh) at 30 Hz for 1200 s
//   (36,001 frames) and 120 s (3,601 frames) against /work/shared/bench's
//   minimal-run.html on the long run, served from the same site folder
//   (the three.js build it imports copied beside it).
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/bench_floor.mjs [--repeats 7] [--only teams|floor]
//     [--minimal-run PATH/minimal-run.html] [--baseline-web DIR]
//
// --baseline-web DIR (what `node web/build.mjs --out DIR` writes from another
// checkout, say main's) adds the same viewer cases for that viewer, in a
// folder of its own beside the runs (their files linked into it), opened
// from its own index, in the same rounds.

import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, readdirSync, rmSync, symlinkSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { findChromium, launchChromium } from './browser.mjs';
import { serveFolder } from './static_server.mjs';
import { surfaceLayout } from './fixture.mjs';
import { BINARY, SOURCE, clickThrough, option, playbackRate } from './bench_pages.mjs';

const REPEATS = Number(option('--repeats', 7));
const ONLY = option('--only', null);
const MINIMAL_RUN = option('--minimal-run', '/work/shared/bench/minimal-run.html');
const BASELINE_WEB = option('--baseline-web', null);
const BASELINE = 'baseline';
const SCENARIOS = join(SOURCE, 'assets', 'scenarios');
const PAPER_2 = 'paper-2-box-4-asymmetric';
const TEAM = 'paper-2-box-1000-surface';
const LONG = 'paper-5-rock-10-uniform-20min';
const SHORT = 'paper-5-rock-10-uniform-2min';
const PLAY_SECONDS = 3;

const chromiumPath = findChromium();
if (!chromiumPath) throw new Error('no Chromium found (install Debian\'s chromium, or set COTRANSPORT_CHROMIUM)');
const scratch = mkdtempSync(join(tmpdir(), 'cotransport-bench-'));
const chromium = await launchChromium(chromiumPath);
const server = await serveFolder(scratch);
try {
  console.log(`machine: ${cpus().length} × ${cpus()[0].model}; ${execFileSync(chromiumPath, ['--version']).toString().trim()}; ` +
    `load average ${loadavg().map((v) => v.toFixed(1)).join(' ')}`);
  const viewer = (name, folder = '') => [folder, `viewer.html?run=${encodeURIComponent(`${name}.packed.json`)}`];
  // The viewer cases, and the baseline's after them.
  const withBaseline = (cases) => [...cases, ...(BASELINE_WEB ? cases.map(([label, name]) => [`baseline: ${label}`, name, `${BASELINE}/`]) : [])];
  const viewerCases = (cases) => withBaseline(cases).map(([label, name, folder]) => [label, ...viewer(name, folder)]);
  if (ONLY !== 'floor') {
    const paper2 = join(SCENARIOS, `${PAPER_2}.json`);
    const team = writeScenario(TEAM, teamScenario(JSON.parse(readFileSync(paper2, 'utf8'))));
    execFileSync(BINARY, ['run', paper2, team, '--no-video', '--quiet', '--out', scratch], { stdio: 'pipe' });
    linkBaseline();
    const results = await alternate(viewerCases([['paper-2 (4 robots)', PAPER_2], ['1000 robots', TEAM]]), true);
    for (let i = 0; i < results.length; i += 2) {
      console.log(`teams${i > 0 ? ', baseline' : ''}: 1000 robots / 4 robots, medians: first frame ${ratio(results[i + 1].firstFrame, results[i].firstFrame)}, ` +
        `data-ready ${ratio(results[i + 1].ready, results[i].ready)}`);
    }
  }
  if (ONLY !== 'teams') {
    const paper5 = JSON.parse(readFileSync(join(SCENARIOS, 'paper-5-rock-10-uniform.json'), 'utf8'));
    const runs = [[LONG, 1200], [SHORT, 120]].map(([name, duration]) => writeScenario(name, at30Hz(structuredClone(paper5), name, duration)));
    execFileSync(BINARY, ['run', ...runs, '--no-video', '--quiet', '--out', scratch], { stdio: 'pipe' });
    copyFileSync(MINIMAL_RUN, join(scratch, 'minimal-run.html'));
    for (const file of ['three.module.js', 'three.core.js']) copyFileSync(join(SOURCE, 'web', 'node_modules', 'three', 'build', file), join(scratch, file));
    linkBaseline();
    const [minimal, ...results] = await alternate([
      ['minimal-run.html, long run', '', `minimal-run.html?run=${encodeURIComponent(`${LONG}.packed.json`)}`],
      ...viewerCases([['viewer, long run (36,001 frames)', LONG], ['viewer, short run (3,601 frames)', SHORT]])]);
    for (let i = 0; i < results.length; i += 2) {
      const [long, short] = results.slice(i, i + 2);
      console.log(`floor${i > 0 ? ', baseline' : ''}, medians: first frame long/minimal ${ratio(long.firstFrame, minimal.firstFrame)} (goal ≤ 1.3), ` +
        `data-ready long/minimal's ${ratio(long.ready, minimal.ready)} (goal ≤ 1.5), ` +
        `first frame long/short ${ratio(long.firstFrame, short.firstFrame)} (goal ≤ 1.1)`);
    }
  }
  console.log(`load average after: ${loadavg().map((v) => v.toFixed(1)).join(' ')}`);
} finally {
  await chromium.close();
  await server.close();
  rmSync(scratch, { recursive: true, force: true });
}

// The baseline viewer's folder: its own pages and script, and every packed
// run of the scratch folder linked in.
function linkBaseline() {
  if (!BASELINE_WEB) return;
  const folder = join(scratch, BASELINE);
  mkdirSync(folder, { recursive: true });
  for (const file of ['index.html', 'viewer.html', 'viewer.js', 'style.css']) copyFileSync(join(BASELINE_WEB, file), join(folder, file));
  for (const file of readdirSync(scratch).filter((name) => /\.packed\.(json|bin)$/.test(name))) {
    if (!existsSync(join(folder, file))) symlinkSync(join(scratch, file), join(folder, file));
  }
}

function writeScenario(name, scenario) {
  const file = join(scratch, `${name}.json`);
  writeFileSync(file, JSON.stringify(scenario));
  return file;
}

// paper-2 with 1000 robots of 5 cm (40 g each, the team a fifth of the
// 4-robot team's mass) on its box's surface, 30 s at 10 frames per second.
function teamScenario(scenario) {
  const size = 0.05;
  Object.assign(scenario, { name: TEAM, title: 'Box payload, 1000 robots on its surface' });
  scenario.robot = { mass: 0.04, size };
  scenario.robots = surfaceLayout(1000, size);
  Object.assign(scenario.simulation, { duration: 30, output_rate: 10 });
  delete scenario.expect;  // the shipped run's checks are for its own team
  return scenario;
}

function at30Hz(scenario, name, duration) {
  scenario.name = name;
  scenario.simulation.duration = duration;
  scenario.simulation.output_rate = 30;
  scenario.payload.shape.file = resolve(SCENARIOS, scenario.payload.shape.file);
  delete scenario.expect;
  return scenario;
}

// Loads each case in turn, REPEATS rounds; prints and returns each case's
// medians { firstFrame, ready } (ms from the click), and with `playback` the
// frame rate each plays at after its last load.
async function alternate(cases, playback = false) {
  const times = cases.map(() => ({ firstFrame: [], ready: [] }));
  for (let round = 0; round < REPEATS; round++) {
    for (const [c, [label, folder, href]] of cases.entries()) {
      const { page, start } = await openFromIndex(folder, href);
      const marks = await page.waitForFunction(() => window.benchMarks.ready !== undefined || 'error' in document.body.dataset,
        null, { timeout: 120_000 }).then(() => page.evaluate(() => ({ ...window.benchMarks, error: document.body.dataset.error,
        origin: performance.timeOrigin })));
      if (marks.error) throw new Error(`${label}: ${marks.error}`);
      times[c].firstFrame.push(marks.origin + marks.firstFrame - start);
      times[c].ready.push(marks.origin + marks.ready - start);
      if (playback && round === REPEATS - 1) console.log(`${label}: playback ${await playbackRate(page, PLAY_SECONDS)} frames/s drawn`);
      await page.close();
    }
  }
  return cases.map(([label], c) => {
    console.log(`${label}: first frame ${summary(times[c].firstFrame)}, data-ready ${summary(times[c].ready)} (${REPEATS} loads)`);
    return { firstFrame: median(times[c].firstFrame), ready: median(times[c].ready) };
  });
}

// Opens the index of `folder` ('' or 'name/') in a new tab and clicks a link to `href` there;
// `start` is the click (epoch ms). The tab notes in window.benchMarks when
// <body> gets data-first-frame and data-ready.
async function openFromIndex(folder, href) {
  const page = await chromium.context.newPage();
  await page.addInitScript(() => {
    window.benchMarks = {};
    const note = () => {
      for (const [key, attribute] of [['firstFrame', 'firstFrame'], ['ready', 'ready']]) {
        if (attribute in document.body.dataset && window.benchMarks[key] === undefined) window.benchMarks[key] = performance.now();
      }
    };
    const watch = () => {
      new MutationObserver(note).observe(document.body, { attributes: true });
      note();
    };
    if (document.body) watch();
    else document.addEventListener('DOMContentLoaded', watch);
  });
  await page.goto(`${server.url}${folder}index.html`);
  await page.waitForLoadState('load');
  return { page, start: await clickThrough(page, href) };
}

function median(values) {
  return [...values].sort((a, b) => a - b)[values.length >> 1];
}

function summary(values) {
  const sorted = [...values].sort((a, b) => a - b);
  return `median ${Math.round(median(values))} ms (${Math.round(sorted[0])}–${Math.round(sorted.at(-1))})`;
}

function ratio(a, b) {
  return (a / b).toFixed(2);
}
