// Benchmark, not a test (docs/benchmarks.md, "Web viewer"): how long a
// 20-minute run at 30 Hz with 10 robots (36,000 frames) takes to open and
// show its first frame in headless Chromium, and the frame rate it then
// plays at. It writes such a trajectory, lets `cotransport site --standalone`
// build the site around it, and times, from navigation start to
// `<body data-ready>` (the first frame drawn and presented):
//   - the site's viewer loading the packed run (what index.html links to),
//   - the standalone page opened from file://,
//   - the viewer loading the trajectory file itself (?run=<name>.trajectory.json).
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/bench_load.mjs [--repeats 5]

import { execFileSync } from 'node:child_process';
import { mkdtempSync, rmSync, statSync, writeFileSync } from 'node:fs';
import { tmpdir, cpus } from 'node:os';
import { join, resolve, dirname } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { findChromium, launchChromium } from './browser.mjs';
import { serveFolder } from './static_server.mjs';
import { makeTrajectory } from './fixture.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const BINARY = process.env.COTRANSPORT_BINARY ?? join(resolve(HERE, '..', '..'), 'build', 'cotransport');
const repeatsFlag = process.argv.indexOf('--repeats');
const REPEATS = repeatsFlag > 0 ? Number(process.argv[repeatsFlag + 1]) : 5;
const NAME = 'long-10-robots';
const FRAMES = 36_001;  // 0 … 1200 s at 30 Hz
const PLAY_SECONDS = 3;

const chromiumPath = findChromium();
if (!chromiumPath) throw new Error('no Chromium found (install Debian\'s chromium, or set COTRANSPORT_CHROMIUM)');

const folder = mkdtempSync(join(tmpdir(), 'cotransport-bench-'));
const server = await serveFolder(folder);
const chromium = await launchChromium(chromiumPath);
try {
  writeFileSync(join(folder, `${NAME}.trajectory.json`),
    JSON.stringify(makeTrajectory({ name: NAME, title: '20 minutes, 10 robots', robots: 10, frames: FRAMES })));
  const siteStart = performance.now();
  execFileSync(BINARY, ['site', folder, '--standalone'], { stdio: 'pipe' });
  const siteSeconds = (performance.now() - siteStart) / 1000;

  const megabytes = (file) => (statSync(join(folder, file)).size / 1e6).toFixed(1);
  console.log(`machine: ${cpus().length} × ${cpus()[0].model}; ${execFileSync(chromiumPath, ['--version']).toString().trim()}`);
  console.log(`frames: ${FRAMES}, robots: 10`);
  console.log(`files: trajectory ${megabytes(`${NAME}.trajectory.json`)} MB, packed ${megabytes(`${NAME}.packed.json`)} MB, ` +
    `standalone ${megabytes(`${NAME}.html`)} MB (viewer.js ${megabytes('viewer.js')} MB)`);
  console.log(`cotransport site --standalone: ${siteSeconds.toFixed(2)} s`);

  const cases = [
    ['site viewer, packed run', `${server.url}viewer.html?run=${NAME}.packed.json`],
    ['standalone page from file://', pathToFileURL(join(folder, `${NAME}.html`)).href],
    ['site viewer, trajectory file', `${server.url}viewer.html?run=${NAME}.trajectory.json`],
  ];
  for (const [label, url] of cases) {
    const times = [];
    let steps = null;
    for (let i = 0; i < REPEATS; i++) {
      const page = await chromium.context.newPage();
      await page.goto(url);
      await page.waitForSelector('body[data-ready], body[data-error]', { timeout: 60_000 });
      const result = await page.evaluate(() => ({
        error: document.body.dataset.error,
        marks: Object.fromEntries(performance.getEntriesByType('mark').map((m) => [m.name.replace('cotransport:', ''), m.startTime])),
      }));
      if (result.error) throw new Error(`${label}: ${result.error}`);
      times.push(result.marks.ready);
      steps = result.marks;
      if (i === REPEATS - 1) console.log(`${label}: playback ${await playbackRate(page)} frames/s drawn`);
      await page.close();
    }
    times.sort((a, b) => a - b);
    const steps_ = Object.entries(steps).map(([k, v]) => `${k} ${Math.round(v)}`).join(', ');
    console.log(`${label}: data-ready median ${Math.round(times[times.length >> 1])} ms ` +
      `(min ${Math.round(times[0])}, max ${Math.round(times[times.length - 1])}, ${REPEATS} loads); last load: ${steps_}`);
  }
} finally {
  await chromium.close();
  await server.close();
  rmSync(folder, { recursive: true, force: true });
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
