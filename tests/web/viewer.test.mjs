// Browser tests of the web viewer and the site that `cotransport` writes, in
// Debian's headless Chromium (WebGL in software). The site is made of real
// runs: the test runs three shipped paper scenarios through the binary.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/viewer.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { after, before, describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync, spawnSync } from 'node:child_process';
import { copyFileSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { LOAD_TIMEOUT_MS, findChromiumOrSkip, launchChromium, openPage, pixelsDiffering } from './browser.mjs';
import { serveFolder } from './static_server.mjs';
import { makeTrajectory } from './fixture.mjs';
import { runFromDocument, runFromPacked } from '../../web/src/trajectory.js';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const SCENARIOS = ['paper-2-box-4-asymmetric', 'paper-3-box-6-asymmetric', 'paper-4-box-8-symmetric'];
const MARKUP_TITLE = '<img src=x onerror="window.__injected=1"></script><script>window.__injected=2</script>';
// A run whose video follows the 3D: the fixture video (20 frames at 10 fps)
// with a sidecar written as if the renderer had made it from this run.
const SYNCED = 'synced';
const SYNCED_TITLE = 'Video that follows the clock';
const LONG_RUN = 'long-run.json';

const chromiumPath = findChromiumOrSkip();

let site;     // folder the binary wrote
let server;   // serves `site` on 127.0.0.1
let chromium;
let syncedSchedule;  // the synced run's sidecar, less its format

before(async () => {
  site = mkdtempSync(join(tmpdir(), 'cotransport-site-'));
  const scenarios = SCENARIOS.map((name) => join(SOURCE, 'assets', 'scenarios', `${name}.json`));
  execFileSync(BINARY, ['run', ...scenarios, '--no-video', '--standalone', '--out', site], { stdio: 'pipe' });
  // A run whose title holds markup, and a video beside the first run.
  writeFileSync(join(site, 'markup.trajectory.json'), JSON.stringify(makeTrajectory({ name: 'markup', title: MARKUP_TITLE })));
  copyFileSync(join(HERE, 'fixtures', 'tiny.webm'), join(site, `${SCENARIOS[0]}.webm`));
  const synced = makeTrajectory({ name: SYNCED, title: SYNCED_TITLE });
  writeFileSync(join(site, `${SYNCED}.trajectory.json`), JSON.stringify(synced));
  copyFileSync(join(HERE, 'fixtures', 'tiny.webm'), join(site, `${SYNCED}.webm`));
  syncedSchedule = { file: `${SYNCED}.webm`, codec: 'vp9', width: 96, height: 64, fps: 10, frames: 20,
    first_time: synced.frames.t[0], last_time: synced.frames.t[synced.frames.count - 1] };
  writeFileSync(join(site, `${SYNCED}.video.json`), JSON.stringify({ format: 'cotransport.video/1', ...syncedSchedule }));
  execFileSync(BINARY, ['site', site, '--standalone'], { stdio: 'pipe' });
  // Files the viewer must refuse with a message; not *.trajectory.json, so the site does not list them.
  const wrongVersion = makeTrajectory({ name: 'v2' });
  wrongVersion.format = 'cotransport.trajectory/2';
  writeFileSync(join(site, 'other-version.json'), JSON.stringify(wrongVersion));
  writeFileSync(join(site, 'broken.json'), '{"format": "cotransport.trajectory/1", "frames": [');
  writeFileSync(join(site, 'not-a-trajectory.json'), JSON.stringify({ hello: 'world' }));
  // A long run, opened by its file name (not listed): 20,001 frames.
  writeFileSync(join(site, LONG_RUN), JSON.stringify(makeTrajectory({ name: 'long', frames: 20001 })));
  const shortColumn = makeTrajectory({ name: 'short' });
  shortColumn.frames.payload_position.pop();
  writeFileSync(join(site, 'short-column.json'), JSON.stringify(shortColumn));
  server = await serveFolder(site);
  chromium = await launchChromium(chromiumPath);
});

after(async () => {
  await chromium?.close();
  await server?.close();
  if (site) rmSync(site, { recursive: true, force: true });
});

const open = (url, until) => openPage(chromium.context, url, until);

// The plots of a run: the paper's three, and with gripper loads the internal
// force and each robot's grip force.
const plotCount = (doc) => 3 + (doc.summary.loads ? 1 + doc.summary.robot_count : 0);

// The viewer with no run chosen shows a hint instead.
const NO_RUN_HINT = '#message.info';
const viewerUrl = (...runs) => server.url + 'viewer.html?' + runs.map((r) => 'run=' + encodeURIComponent(r)).join('&');
const packed = (name) => `${name}.packed.json`;
const trajectory = (name) => JSON.parse(readFileSync(join(site, `${name}.trajectory.json`), 'utf8'));

// Pixels of an element's screenshot that differ from `background`.
async function pixelsUnlike(page, selector, background = [255, 255, 255]) {
  return pixelsDiffering(page, await page.locator(selector).screenshot(), background);
}

// Moves the slider to frame `k` as a user's drag does: its value, then an input event.
async function scrubTo(page, k) {
  await page.locator('#scrubber').evaluate((input, frame) => {
    input.value = String(frame);
    input.dispatchEvent(new Event('input', { bubbles: true }));
  }, k);
}

const state = (page) => page.evaluate(() => ({
  time: window.cotransportViewer.clock.time,
  playing: window.cotransportViewer.clock.playing,
  position: window.cotransportViewer.payloadPosition(0),
  readout: document.getElementById('time-readout').textContent,
}));

function assertClose(actual, expected, tolerance, what) {
  actual.forEach((value, i) => {
    assert.ok(Math.abs(value - expected[i]) <= tolerance, `${what}[${i}]: ${value} vs ${expected[i]} (tolerance ${tolerance})`);
  });
}

describe('site written by cotransport', () => {
  test('index lists every run, titles as text, and compares the picked ones', async () => {
    const page = await open(server.url + 'index.html');
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const titles = await page.locator('#runs tbody tr td:nth-child(2) a').allTextContents();
    const expected = [...SCENARIOS.map((name) => trajectory(name).title), MARKUP_TITLE, SYNCED_TITLE].sort();
    assert.deepEqual([...titles].sort(), expected);
    assert.equal(await page.locator('#runs img').count(), 0, 'the markup title made an element');
    assert.equal(await page.evaluate(() => window.__injected), undefined, 'a title ran a script');
    const manifest = JSON.parse(readFileSync(join(site, 'runs.json'), 'utf8'));
    assert.equal(manifest.runs.length, 5);
    const listed = (name) => manifest.runs.find((run) => run.name === name);
    assert.equal(listed(SCENARIOS[0]).video, `${SCENARIOS[0]}.webm`);
    assert.equal(listed(SCENARIOS[0]).video_schedule, null, 'a video without a sidecar has no schedule');
    assert.equal(listed(SYNCED).video, `${SYNCED}.webm`);
    assert.deepEqual(listed(SYNCED).video_schedule, syncedSchedule);
    assert.deepEqual(JSON.parse(readFileSync(join(site, packed(SYNCED)), 'utf8')).video_schedule, syncedSchedule);

    assert.ok(await page.locator('#compare').isDisabled());
    await page.locator(`input[value="${packed(SCENARIOS[0])}"]`).check();
    await page.locator(`input[value="${packed(SCENARIOS[2])}"]`).check();
    assert.ok(await page.locator('#compare').isEnabled());
    await page.locator('#compare').click();
    await page.waitForSelector('body[data-ready], body[data-error]', { timeout: LOAD_TIMEOUT_MS });
    assert.equal(await page.evaluate(() => window.cotransportViewer.runs.map((run) => run.name).join(',')),
      `${SCENARIOS[0]},${SCENARIOS[2]}`);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the packed run (header and frames file) reads back as the trajectory file does', () => {
    for (const name of SCENARIOS) {
      const header = JSON.parse(readFileSync(join(site, packed(name)), 'utf8'));
      assert.equal(header.frames.file, `${name}.packed.bin`);
      const run = runFromPacked(header, new Uint8Array(readFileSync(join(site, header.frames.file))), name);
      const reference = runFromDocument(trajectory(name), name);
      for (const column of ['t', 'position', 'robots', 'errorNorm']) {
        assert.deepEqual(run[column], reference[column], `${name}: ${column}`);
      }
      // The site packs the quaternion the one reader normalized (its file has
      // 9 decimals), so a component may land one float32 step (< 1e-7 at
      // |q| <= 1) from the file's own digits rounded to float32.
      assertClose(run.orientation, reference.orientation, 1e-7, `${name}: orientation`);
      // Euler angles from those quaternions: a few times that step.
      assertClose(run.euler, reference.euler, 1e-6, `${name}: euler`);
      assert.deepEqual(run.positionRange, reference.positionRange, `${name}: positionRange`);
    }
  });

  test('a run opened from the index draws its first frame before the rest of its frames arrive', async () => {
    const name = SCENARIOS[0];
    const doc = trajectory(name);
    const header = JSON.parse(readFileSync(join(site, packed(name)), 'utf8'));
    const frameBytes = header.frames.bytes / header.frames.count;
    assert.ok(header.frames.count > 2 * header.frames.block_frames, 'the run has too few frames for this test');
    // The server sends the first block and a bit, then waits.
    const release = server.hold(header.frames.file, header.frames.block_frames * frameBytes + 100);
    const page = await open(server.url + 'index.html');
    await page.getByRole('link', { name: doc.title, exact: true }).click();
    await page.waitForSelector('body[data-first-frame], body[data-error]', { timeout: LOAD_TIMEOUT_MS });
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.equal(await page.getAttribute('body', 'data-ready'), null, 'ready before its frames arrived');
    assert.equal(await page.evaluate(() => window.cotransportViewer.primary.loadedCount), header.frames.block_frames);
    assert.ok(await pixelsUnlike(page, '#scene') > 2000, 'the first frame is all background');
    assertClose(await page.evaluate(() => window.cotransportViewer.payloadPosition(0)), doc.frames.payload_position[0], 1e-5,
      'payload at frame 0');
    assert.ok(await page.locator('#play').isDisabled(), 'Play is offered before the run has arrived');
    assert.equal(await page.textContent('#time-readout'), `loading ${header.frames.count} frames…`);

    release();
    await page.waitForSelector('body[data-ready]', { timeout: LOAD_TIMEOUT_MS });
    assert.ok(await page.locator('#play').isEnabled());
    assert.equal(await page.locator('.plot').count(), plotCount(doc));
    assert.match(await page.textContent('#facts'), new RegExp(`Simulated time${doc.frames.t[header.frames.count - 1]} s`));
    const last = header.frames.count - 1;
    await page.evaluate((k) => window.cotransportViewer.seekFrame(k), last);
    assertClose((await state(page)).position, doc.frames.payload_position[last], 1e-5, 'payload at the last frame');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('without WebGL the page says so in data-error', async () => {
    const page = await chromium.context.newPage();
    await page.addInitScript(() => {
      const getContext = HTMLCanvasElement.prototype.getContext;
      HTMLCanvasElement.prototype.getContext = function (type, ...rest) {
        return type.startsWith('webgl') ? null : getContext.call(this, type, ...rest);
      };
    });
    await page.goto(viewerUrl(packed(SCENARIOS[0])));
    await page.waitForSelector('body[data-error], body[data-ready]', { timeout: LOAD_TIMEOUT_MS });
    const error = await page.getAttribute('body', 'data-error');
    assert.match(error ?? '', /^WebGL cannot start in this browser, and the 3D scene needs it \(.*Error creating WebGL context\.\)/);
    assert.equal(await page.textContent('#message'), error);
    assert.equal(await page.getAttribute('body', 'data-first-frame'), null);
    await page.close();
  });

  test('a run opens: 3D scene drawn, facts, plots and the video beside it', async () => {
    const name = SCENARIOS[0];
    const page = await open(viewerUrl(packed(name)));
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const doc = trajectory(name);
    assert.equal(await page.textContent('#run-title'), doc.title);
    assert.ok(await pixelsUnlike(page, '#scene') > 2000, 'the 3D canvas is all background');
    const facts = await page.textContent('#facts');
    assert.match(facts, new RegExp(`Robots N${doc.summary.robot_count}`));
    assert.match(facts, /Settledyes/);
    assert.match(facts, /kp = 0\.5, kd = 5/);
    assert.equal(await page.locator('.plot').count(), plotCount(doc));
    for (let i = 1; i <= 3; i++) assert.ok(await pixelsUnlike(page, `.plot:nth-child(${i}) canvas`) > 500, `plot ${i} is empty`);
    // The webm beside the trajectory plays in the page; the server answered its range requests.
    await page.waitForFunction(() => !document.getElementById('video').hidden, null, { timeout: LOAD_TIMEOUT_MS });
    assert.ok(await page.evaluate(() => document.getElementById('video').duration) > 1.5);
    // With no sidecar it plays on its own, with its own controls.
    assert.equal(await page.evaluate(() => document.getElementById('video').controls), true);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a run the site lists without a video asks for none (no 404s), and one with a video still gets it', async () => {
    const videoRequests = async (name) => {
      const page = await chromium.context.newPage();
      const asked = [];
      page.on('request', (request) => {
        if (/\.(mp4|webm)$/.test(new URL(request.url()).pathname)) asked.push(new URL(request.url()).pathname);
      });
      await page.goto(viewerUrl(packed(name)));
      await page.waitForSelector('body[data-ready], body[data-error]', { timeout: LOAD_TIMEOUT_MS });
      assert.equal(await page.getAttribute('body', 'data-error'), null);
      // The viewer sets the video's source before it is ready: none set means none asked for.
      const source = await page.getAttribute('#video', 'src');
      if (source !== null) await page.waitForFunction(() => !document.getElementById('video').hidden, null, { timeout: LOAD_TIMEOUT_MS });
      await page.close();
      return { source, asked: [...new Set(asked)] };
    };
    const manifest = JSON.parse(readFileSync(join(site, 'runs.json'), 'utf8'));
    assert.equal(manifest.runs.find((run) => run.name === SCENARIOS[1]).video, null);
    assert.deepEqual(await videoRequests(SCENARIOS[1]), { source: null, asked: [] });
    const withVideo = await videoRequests(SCENARIOS[0]);
    assert.deepEqual(withVideo.asked, [`/${SCENARIOS[0]}.webm`]);
  });

  test('scrubbing moves the payload, frame-accurately, and the plot cursors follow', async () => {
    const name = SCENARIOS[1];
    const doc = trajectory(name);
    const page = await open(viewerUrl(packed(name)));
    const cursorX = () => page.$$eval('.time-cursor', (lines) => lines.map((line) => line.getBoundingClientRect().left));
    const shotBefore = await page.locator('#scene').screenshot();
    const cursorsBefore = await cursorX();
    const start = await state(page);
    assertClose(start.position, doc.frames.payload_position[0], 1e-5, 'payload at frame 0');

    const k = 900;
    await scrubTo(page, k);
    const moved = await state(page);
    assert.equal(moved.time, doc.frames.t[k]);
    assertClose(moved.position, doc.frames.payload_position[k], 1e-5, `payload at frame ${k}`);
    assert.match(moved.readout, new RegExp(`frame ${k} of ${doc.frames.count - 1}`));
    await page.evaluate(() => new Promise(requestAnimationFrame));
    assert.ok(await pixelsDiffering(page, shotBefore, await page.locator('#scene').screenshot()) > 200, 'the picture did not change');
    const cursorsAfter = await cursorX();
    assert.equal(cursorsAfter.length, plotCount(doc));
    cursorsAfter.forEach((x, i) => assert.ok(x > cursorsBefore[i] + 20, `cursor ${i} stayed at ${x}`));

    // Keys: one frame back, then to the last frame.
    await page.locator('#scene').click();
    await page.keyboard.press('ArrowLeft');
    assert.equal((await state(page)).time, doc.frames.t[k - 1]);
    await page.keyboard.press('End');
    const end = await state(page);
    assert.equal(end.time, doc.frames.t[doc.frames.count - 1]);
    assertClose(end.position, doc.frames.payload_position[doc.frames.count - 1], 1e-5, 'payload at the last frame');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the video follows the 3D time: scrubbing, keys, seeking, playing and pausing', async () => {
    const { fps, frames, first_time: first, last_time: last } = syncedSchedule;
    const step = (last - first) / (frames - 1);  // simulated seconds from one video frame to the next
    const page = await open(viewerUrl(packed(SYNCED)));
    await page.waitForFunction(() => !document.getElementById('video').hidden, null, { timeout: LOAD_TIMEOUT_MS });
    assert.equal(await page.evaluate(() => document.getElementById('video').controls), false, 'the viewer\'s controls drive the video');
    const read = () => page.evaluate(() => {
      const video = document.getElementById('video');
      return { time: window.cotransportViewer.clock.time, currentTime: video.currentTime, paused: video.paused, playbackRate: video.playbackRate };
    });
    // The frame on screen at currentTime is the one nearest the 3D's time, so
    // it shows that time to within half a video frame; paused, the video sits
    // in the middle of that frame's time on screen.
    const assertShowsTheTime = async (what) => {
      const now = await read();
      const shown = Math.floor(now.currentTime * fps);
      const nearest = Math.min(Math.max(Math.round((now.time - first) / step), 0), frames - 1);
      assert.equal(shown, nearest, `${what}: the video at ${now.currentTime} s shows frame ${shown}, the 3D at t = ${now.time} s needs frame ${nearest}`);
      assert.ok(Math.abs(first + shown * step - now.time) <= step / 2 + 1e-9, `${what}: frame ${shown} is more than half a frame from t = ${now.time}`);
      assert.ok(now.paused, `${what}: the video plays while the 3D is paused`);
      assert.ok(Math.abs(now.currentTime - (shown + 0.5) / fps) < 0.25 / fps, `${what}: the video at ${now.currentTime} s is not mid-frame`);
    };
    await assertShowsTheTime('on opening');
    const count = trajectory(SYNCED).frames.count;
    for (const k of [37, 150, 151, count - 2, 0]) {
      await scrubTo(page, k);
      await assertShowsTheTime(`scrubbed to frame ${k}`);
    }
    await page.locator('#scene').click();
    for (const key of ['End', 'ArrowLeft', 'Home', 'ArrowRight', 'Shift+ArrowRight']) {
      await page.keyboard.press(key);
      await assertShowsTheTime(`after ${key}`);
    }
    for (const time of [2.3, first + 7.5 * step, last / 2]) {
      await page.evaluate((t) => window.cotransportViewer.seek(t), time);
      await assertShowsTheTime(`seeked to t = ${time}`);
    }

    // Playing at 1× plays the video at 1 / (simulated seconds per video second); Space pauses both.
    const before = await read();
    await page.keyboard.press(' ');
    await page.waitForTimeout(800);
    const playing = await read();
    assert.ok(!playing.paused, 'the video did not play with the 3D');
    assert.ok(Math.abs(playing.playbackRate - 1 / (step * fps)) < 1e-9, `playbackRate ${playing.playbackRate}`);
    assert.ok(playing.currentTime > before.currentTime, 'the video did not move');
    await page.keyboard.press(' ');
    await assertShowsTheTime('paused after playing');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the |e_o| plot turns to a log scale and back, where the predicted level stands clear of the floor', async () => {
    const name = SCENARIOS[0];
    const doc = trajectory(name);
    const page = await open(viewerUrl(packed(name)));
    const toggle = page.locator('.plot', { hasText: 'Position error' }).getByLabel('log scale');
    assert.equal(await toggle.count(), 1);
    // Height of the predicted level above the plot's floor, as a share of the
    // plot's height, the scale's kind, and the shape of the chart.
    const level = doc.summary.predicted_error_norm;
    const look = () => page.evaluate((value) => {
      const chart = window.cotransportViewer.plots.charts.find((c) => c.kind === 'error');
      const u = chart.u;
      return { share: 1 - u.valToPos(value, 'y') / u.over.clientHeight, distr: u.scales.y.distr,
        plots: document.querySelectorAll('.plot').length };
    }, level);
    const linear = await look();
    assert.equal(linear.distr, 1);
    // |e_o| starts at metres and the prediction is 0.09 m: near the floor.
    assert.ok(linear.share < 0.1, `predicted level at ${linear.share} of the linear axis`);
    const before = await page.locator('.plot', { hasText: 'Position error' }).locator('canvas').screenshot();
    await toggle.check();
    const log = await look();
    assert.equal(log.distr, 3);
    // A log axis gives each decade the same height: the level stands clear (0.2 here, against 0.03).
    assert.ok(log.share > 0.15 && log.share > 3 * linear.share,
      `predicted level at ${log.share} of the log axis, ${linear.share} of the linear one`);
    assert.equal(log.plots, linear.plots, 'the chart was added, not replaced');
    const after = await page.locator('.plot', { hasText: 'Position error' }).locator('canvas').screenshot();
    assert.ok(await pixelsDiffering(page, before, after) > 200, 'the plot did not change');
    // The cursor and seeking still work on the new axis.
    await scrubTo(page, 100);
    assert.equal(await page.locator('.time-cursor').count(), linear.plots);
    await toggle.uncheck();
    assert.equal((await look()).distr, 1);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a long run\'s plots draw a few of its frames per pixel column; the legend and a zoom read every frame', async () => {
    const doc = JSON.parse(readFileSync(join(site, LONG_RUN), 'utf8'));
    const frames = doc.frames.count;
    const page = await open(viewerUrl(LONG_RUN));
    const drawn = () => page.evaluate(() => {
      const chart = window.cotransportViewer.plots.charts.find((c) => c.kind === 'error');
      return { drawn: Array.from(chart.u.data[0]), all: chart.data[0].length, columns: chart.u.bbox.width };
    });
    const whole = await drawn();
    assert.equal(whole.all, frames);
    // Every plot draws on a CPU-backed canvas (web/src/cpu_canvas.js), the scene's canvas stays WebGL.
    assert.deepEqual(await page.evaluate(() => window.cotransportViewer.plots.charts
      .map(({ u }) => u.ctx.getContextAttributes().willReadFrequently)), Array(3).fill(true));
    assert.ok(await page.evaluate(() => String(HTMLCanvasElement.prototype.getContext).includes('[native code]')), 'getContext left patched');
    // At most the first, last and two extremes of each series per device pixel column (two series here).
    assert.ok(whole.drawn.length <= 6 * (whole.columns + 2) && whole.drawn.length < frames / 2,
      `${whole.drawn.length} of ${frames} frames drawn on ${whole.columns} columns`);
    const times = new Set(doc.frames.t);
    assert.ok(whole.drawn.every((t) => times.has(t)), 'a drawn point is not a frame');
    assert.equal(whole.drawn[0], doc.frames.t[0]);
    assert.equal(whole.drawn.at(-1), doc.frames.t[frames - 1]);

    // The legend under the pointer gives the nearest frame's |e_o|, recomputed here from the file.
    const over = page.locator('.plot', { hasText: 'Position error' }).locator('.u-over');
    await over.scrollIntoViewIfNeeded();
    const box = await over.boundingBox();
    await page.mouse.move(box.x + 0.37 * box.width, box.y + box.height / 2);
    const read = await page.evaluate(() => {
      const { u } = window.cotransportViewer.plots.charts.find((c) => c.kind === 'error');
      return { time: u.posToVal(u.cursor.left, 'x'), values: [...u.root.querySelectorAll('.u-legend .u-value')].map((e) => e.textContent) };
    });
    let k = 0;
    for (let j = 1; j < frames; j++) if (Math.abs(doc.frames.t[j] - read.time) < Math.abs(doc.frames.t[k] - read.time)) k = j;
    const error = Math.hypot(...doc.frames.payload_position[k].map((v, j) => v - doc.scenario.target[j]));
    // Four significant digits, of a float32: within 1e-3 relative.
    assert.ok(Math.abs(parseFloat(read.values[1]) - error) <= 1e-3 * error, `legend ${read.values[1]}, frame ${k}: ${error}`);
    assert.equal(parseFloat(read.values[0]), Number(doc.frames.t[k].toPrecision(4)));

    // Zoomed to 150 frames, every frame of the window is drawn, and the one
    // either side, with the run's first and last (so that a reset restores the whole run).
    const [a, b] = [10000, 10150];
    await page.evaluate(([lo, hi]) => window.cotransportViewer.plots.charts.find((c) => c.kind === 'error').u
      .setScale('x', { min: lo, max: hi }), [doc.frames.t[a], doc.frames.t[b]]);
    await page.evaluate(() => new Promise(requestAnimationFrame));
    const t = doc.frames.t;
    assert.deepEqual((await drawn()).drawn, [t[0], ...t.slice(a - 1, b + 2), t[frames - 1]]);
    // The |e_o| line is drawn across the whole window: in its first and last twentieth.
    const inkAtEdges = () => page.evaluate((colour) => {
      const { u } = window.cotransportViewer.plots.charts.find((c) => c.kind === 'error');
      const { left, top, width, height } = u.bbox;
      return [0.03, 0.97].map((share) => {
        const column = u.ctx.getImageData(Math.round(left + share * width), top, 1, height).data;
        let count = 0;
        for (let i = 0; i < column.length; i += 4) {
          if (Math.abs(column[i] - colour[0]) + Math.abs(column[i + 1] - colour[1]) + Math.abs(column[i + 2] - colour[2]) < 60) count++;
        }
        return count;
      });
    }, [0xe4, 0x1a, 0x1c]);
    (await inkAtEdges()).forEach((count, i) => assert.ok(count > 0, `no |e_o| line at the window's ${i ? 'right' : 'left'} edge`));
    // A double click resets the zoom to the whole run, drawn as before.
    await over.dblclick();
    await page.evaluate(() => new Promise(requestAnimationFrame));
    const reset = await drawn();
    assert.deepEqual(await page.evaluate(() => { const { u } = window.cotransportViewer.plots.charts.find((c) => c.kind === 'error'); return [u.scales.x.min, u.scales.x.max]; }),
      [t[0], t[frames - 1]]);
    assert.deepEqual(reset.drawn, whole.drawn);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('space plays and pauses; a click on a plot seeks there', async () => {
    const page = await open(viewerUrl(packed(SCENARIOS[0])));
    await page.locator('#scene').click();
    await page.keyboard.press(' ');
    // Plays on: past 0.2 s of the run within 10 s (0.6 s at 1× on a quiet
    // machine; a loaded one delays the browser's frames, not the clock's rule).
    await page.waitForFunction(() => window.cotransportViewer.clock.time > 0.2, null, { timeout: 10_000 }).catch(() => {});
    const playing = await state(page);
    assert.ok(playing.playing && playing.time > 0.2, `played to t = ${playing.time}`);
    await page.keyboard.press(' ');
    const paused = await state(page);
    await page.waitForTimeout(300);
    assert.equal((await state(page)).time, paused.time);

    const over = page.locator('.plot:nth-child(1) .u-over');
    const box = await over.boundingBox();
    await over.click({ position: { x: box.width / 2, y: box.height / 2 } });
    const duration = trajectory(SCENARIOS[0]).summary.final_time;
    const seeked = await state(page);
    assert.ok(Math.abs(seeked.time - duration / 2) < duration / 50, `clicked the middle, got t = ${seeked.time}`);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('comparing two runs shows both in one scene and on the same plots', async () => {
    const [a, b] = [SCENARIOS[0], SCENARIOS[1]];
    const page = await open(viewerUrl(packed(a), packed(b)));
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    // Each run's short name, which the plots and the facts use, with its title once.
    assert.deepEqual(await page.locator('#legend div').allTextContents(), [a, b].map((name) => `${name}: ${trajectory(name).title}`));
    assert.equal(await page.locator('#facts thead th').count(), 3);
    const series = await page.evaluate(() => window.cotransportViewer.plots.charts.map((chart) => chart.u.series.length));
    // time + (x, y, z) per run; time + (|e_o|, predicted) per run; time + ‖F_int‖ per run
    assert.deepEqual(series.slice(0, 4), [7, 7, 5, 3]);
    await page.evaluate(() => window.cotransportViewer.seekFrame(300));
    const positions = await page.evaluate(() => [0, 1].map((i) => window.cotransportViewer.payloadPosition(i)));
    assertClose(positions[0], trajectory(a).frames.payload_position[300], 1e-5, 'first run');
    assertClose(positions[1], trajectory(b).frames.payload_position[300], 1e-5, 'second run');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a title holding markup is shown as text and runs no script', async () => {
    const page = await open(viewerUrl(packed('markup')));
    assert.equal(await page.textContent('#run-title'), MARKUP_TITLE);
    assert.equal(await page.title(), `${MARKUP_TITLE} · cotransport`);
    assert.equal(await page.locator('img').count(), 0);
    assert.equal(await page.evaluate(() => window.__injected), undefined);
    await page.close();

    const standalone = await open(pathToFileURL(join(site, 'markup.html')).href);
    assert.equal(await standalone.getAttribute('body', 'data-error'), null);
    assert.equal(await standalone.textContent('#run-title'), MARKUP_TITLE);
    assert.equal(await standalone.locator('img').count(), 0);
    assert.equal(await standalone.evaluate(() => window.__injected), undefined);
    await standalone.close();
  });

  test('the standalone file works from file:// with no server', async () => {
    const name = SCENARIOS[2];
    const page = await open(pathToFileURL(join(site, `${name}.html`)).href);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.equal(await page.textContent('#run-title'), trajectory(name).title);
    assert.ok(await page.locator('#index-link').isHidden());
    assert.ok(await pixelsUnlike(page, '#scene') > 2000, 'the 3D canvas is all background');
    await page.evaluate(() => window.cotransportViewer.seekFrame(1200));
    assertClose((await state(page)).position, trajectory(name).frames.payload_position[1200], 1e-5, 'payload at frame 1200');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a trajectory file opens from the file picker and by drag and drop', async () => {
    const name = SCENARIOS[1];
    const file = join(site, `${name}.trajectory.json`);
    const page = await open(server.url + 'viewer.html', NO_RUN_HINT);
    assert.equal(await page.getAttribute('body', 'data-ready'), null);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    await page.setInputFiles('#file-input', file);
    await page.waitForSelector('body[data-ready]', { timeout: LOAD_TIMEOUT_MS });
    assert.equal(await page.textContent('#run-title'), trajectory(name).title);

    const text = readFileSync(join(site, `${SCENARIOS[0]}.trajectory.json`), 'utf8');
    const dataTransfer = await page.evaluateHandle(([content, fileName]) => {
      const transfer = new DataTransfer();
      transfer.items.add(new File([content], fileName, { type: 'application/json' }));
      return transfer;
    }, [text, `${SCENARIOS[0]}.trajectory.json`]);
    await page.dispatchEvent('body', 'drop', { dataTransfer });
    await page.waitForFunction((title) => document.getElementById('run-title').textContent === title && 'ready' in document.body.dataset,
      trajectory(SCENARIOS[0]).title, { timeout: LOAD_TIMEOUT_MS });
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a bad file gets a clear message on the page', async () => {
    const cases = [
      ['broken.json', /broken\.json: not valid JSON/],
      ['other-version.json', /other-version\.json: format is "cotransport\.trajectory\/2"; this viewer reads "cotransport\.trajectory\/1" only/],
      ['not-a-trajectory.json', /not-a-trajectory\.json: not a cotransport trajectory: "format" is missing/],
      ['short-column.json', /short-column\.json: frames\.payload_position has 300 entries, expected frames\.count = 301/],
      ['missing.json', /missing\.json: HTTP 404/],
      // The probe's defect 22: a run= elsewhere is refused, not fetched.
      ['https://evil.example/x.packed.json', /^run="https:\/\/evil\.example\/x\.packed\.json": must be the name of a run file in this folder/],
      ['//evil.example/x.packed.json', /^run="\/\/evil\.example\/x\.packed\.json": must be the name of a run file in this folder/],
      ['data:application/json,{}', /^run="data:application\/json,\{\}": must be the name of a run file in this folder/],
    ];
    for (const [file, expected] of cases) {
      const page = await open(viewerUrl(file));
      const error = await page.getAttribute('body', 'data-error');
      assert.match(error ?? '', expected, file);
      assert.equal(await page.textContent('#message'), error);
      assert.ok(await page.locator('#message').isVisible(), `${file}: message hidden`);
      assert.equal(await page.getAttribute('body', 'data-ready'), null);
      assert.deepEqual(page.scriptErrors, []);
      await page.close();
    }
    // Through the file picker too, and a good file afterwards clears the message.
    const page = await open(server.url + 'viewer.html', NO_RUN_HINT);
    await page.setInputFiles('#file-input', join(site, 'other-version.json'));
    await page.waitForSelector('body[data-error]');
    assert.match(await page.textContent('#message'), /^other-version\.json: format is/);
    // A packed run's header needs its frames file picked with it.
    await page.setInputFiles('#file-input', join(site, packed(SCENARIOS[0])));
    await page.waitForFunction(() => /frames are in/.test(document.body.dataset.error ?? ''));
    assert.equal(await page.textContent('#message'),
      `${packed(SCENARIOS[0])}: a packed run's frames are in "${SCENARIOS[0]}.packed.bin": open that file with it, or the run's .trajectory.json`);
    await page.setInputFiles('#file-input', [join(site, packed(SCENARIOS[0])), join(site, `${SCENARIOS[0]}.packed.bin`)]);
    await page.waitForSelector('body[data-ready]', { timeout: LOAD_TIMEOUT_MS });
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.ok(await page.locator('#message').isHidden());
    assert.equal(await page.textContent('#run-title'), trajectory(SCENARIOS[0]).title);
    await page.close();
  });
});

describe('cotransport site', () => {
  test('leaves a broken trajectory out with a warning naming the file; exit 2 only for no folder', () => {
    const folder = mkdtempSync(join(tmpdir(), 'cotransport-bad-site-'));
    try {
      writeFileSync(join(folder, 'bad.trajectory.json'), JSON.stringify({ format: 'cotransport.trajectory/9' }));
      const result = spawnSync(BINARY, ['site', folder], { encoding: 'utf8' });
      assert.equal(result.status, 0, result.stderr);
      assert.match(result.stderr, /warning: site: left out .*bad\.trajectory\.json: format: must be "cotransport\.trajectory\/1"/);
      assert.match(result.stdout, /site: 0 runs listed/);
      const missing = spawnSync(BINARY, ['site', join(folder, 'nowhere')], { encoding: 'utf8' });
      assert.equal(missing.status, 2);
      assert.match(missing.stderr, /nowhere: not a folder/);
      assert.equal(spawnSync(BINARY, ['site', '--help']).status, 0);
      assert.equal(spawnSync(BINARY, ['site']).status, 2);
    } finally {
      rmSync(folder, { recursive: true, force: true });
    }
  });

  test('lists an empty folder as no runs', () => {
    const folder = mkdtempSync(join(tmpdir(), 'cotransport-empty-site-'));
    try {
      mkdirSync(folder, { recursive: true });
      execFileSync(BINARY, ['site', folder], { stdio: 'pipe' });
      assert.deepEqual(JSON.parse(readFileSync(join(folder, 'runs.json'), 'utf8')).runs, []);
    } finally {
      rmSync(folder, { recursive: true, force: true });
    }
  });
});
