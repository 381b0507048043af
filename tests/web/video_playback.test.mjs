// The video that `cotransport run` renders plays in Debian's Chromium and
// follows the viewer: H.264 in MP4 decoded by the browser, not a fixture.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/video_playback.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { after, before, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { findChromiumOrSkip, launchChromium } from './browser.mjs';
import { serveFolder } from './static_server.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const NAME = 'paper-2-box-4-asymmetric';
const TIMEOUT_MS = 30_000;

const chromiumPath = findChromiumOrSkip();

let site;
let server;
let chromium;
let schedule;

before(async () => {
  site = mkdtempSync(join(tmpdir(), 'cotransport-video-'));
  // Small and fast: 120 s at 40x is a 3 s video of 91 frames.
  execFileSync(BINARY, ['run', join(SOURCE, 'assets', 'scenarios', `${NAME}.json`), '--out', site,
    '--size', '320x180', '--speed', '40', '--quiet'], { stdio: 'pipe' });
  schedule = JSON.parse(readFileSync(join(site, `${NAME}.video.json`), 'utf8'));
  server = await serveFolder(site);
  chromium = await launchChromium(chromiumPath);
});

after(async () => {
  await chromium?.close();
  await server?.close();
  if (site) rmSync(site, { recursive: true, force: true });
});

test('the rendered H.264 video decodes in Chromium and shows the frame of the 3D time', async () => {
  assert.equal(schedule.file, `${NAME}.mp4`);
  assert.equal(schedule.codec, 'h264');
  const page = await chromium.context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  await page.goto(`${server.url}viewer.html?run=${NAME}.packed.json`);
  await page.waitForSelector('body[data-ready]', { timeout: TIMEOUT_MS });
  await page.waitForFunction(() => document.getElementById('video').readyState >= 2, null, { timeout: TIMEOUT_MS });

  const video = await page.evaluate(() => {
    const v = document.getElementById('video');
    return { canPlay: v.canPlayType('video/mp4; codecs="avc1.640028"'), width: v.videoWidth, height: v.videoHeight, duration: v.duration };
  });
  assert.notEqual(video.canPlay, '');
  assert.equal(video.width, 320);
  assert.equal(video.height, 180);
  // The container says how long it plays: frames / fps, to within one frame.
  assert.ok(Math.abs(video.duration - schedule.frames / schedule.fps) <= 1 / schedule.fps, `duration ${video.duration}`);

  // To the last frame: the video must be there too, and show a decoded picture.
  await page.locator('#scrubber').evaluate((input) => {
    input.value = input.max;
    input.dispatchEvent(new Event('input', { bubbles: true }));
  });
  await page.waitForFunction(() => !document.getElementById('video').seeking, null, { timeout: TIMEOUT_MS });
  const shown = await page.evaluate(() => {
    const v = document.getElementById('video');
    const canvas = document.createElement('canvas');
    canvas.width = v.videoWidth;
    canvas.height = v.videoHeight;
    const context = canvas.getContext('2d');
    context.drawImage(v, 0, 0);
    const pixels = context.getImageData(0, 0, canvas.width, canvas.height).data;
    const levels = new Set();
    for (let i = 0; i < pixels.length; i += 4 * 97) levels.add(pixels[i] >> 4);
    return { currentTime: v.currentTime, levels: levels.size };
  });
  const frame = Math.floor(shown.currentTime * schedule.fps);
  assert.equal(frame, schedule.frames - 1, `the video shows frame ${frame} at the 3D's last frame`);
  // A blank or undecoded frame has one or two grey levels; the scene, its
  // overlay and the inset plot have many.
  assert.ok(shown.levels >= 6, `only ${shown.levels} distinct levels in the decoded frame`);
  assert.deepEqual(errors, []);
  await page.close();
});
