// Starts Debian's Chromium headless through playwright-core (never a
// downloaded browser), with WebGL in software (SwiftShader) and none of the
// background traffic that a closed network refuses; and what the browser
// tests do with its pages.

import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createRequire } from 'node:module';
import { after, before } from 'node:test';
import { serveFolder } from './static_server.mjs';

// playwright-core is installed under web/ (npm ci --prefix web).
const require = createRequire(new URL('../../web/package.json', import.meta.url));

const CANDIDATES = [process.env.COTRANSPORT_CHROMIUM, '/usr/bin/chromium', '/usr/bin/chromium-browser'];

// The Chromium executable, or null when none is installed.
export function findChromium() {
  return CANDIDATES.find((path) => path && existsSync(path)) ?? null;
}

// The Chromium executable for a browser test; when none is installed the test
// skips (see skipTest).
export function findChromiumOrSkip() {
  const path = findChromium();
  if (!path) skipTest('no Chromium found (install Debian\'s chromium, or set COTRANSPORT_CHROMIUM)');
  return path;
}

// Ends a test that this machine cannot run: exit 77, which its CTest
// SKIP_RETURN_CODE reports as skipped, or exit 1 (a failure) where
// COTRANSPORT_REQUIRE_ALL_TESTS is set to anything but "" or "0", as .ci/run
// sets it: CI must never pass a test it did not run.
export function skipTest(reason) {
  const required = process.env.COTRANSPORT_REQUIRE_ALL_TESTS;
  if (required && required !== '0') {
    console.error(`FAIL: ${reason} (COTRANSPORT_REQUIRE_ALL_TESTS is set, so this test may not skip)`);
    process.exit(1);
  }
  console.log(`SKIP: ${reason}`);
  process.exit(77);
}

// Resolves to { browser context, close() }; every launch gets a fresh profile folder.
export async function launchChromium(executablePath) {
  const { chromium } = require('playwright-core');
  const profile = mkdtempSync(join(tmpdir(), 'cotransport-chromium-'));
  const args = [
    // WebGL and compositing both in SwiftShader, as a browser with a GPU does
    // both on it. Not --disable-gpu: its software compositor reads every
    // WebGL frame back, and its first present took 0.7-1.2 s longer here.
    '--headless', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--disable-quic', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync',
    // Files opened from file:// may read other local files only with this; the standalone test
    // opens one page from disk and must work without it, so it is not passed.
  ];
  if (process.getuid?.() === 0) args.push('--no-sandbox');  // Chromium refuses to start sandboxed as root
  const context = await chromium.launchPersistentContext(profile, {
    executablePath,
    headless: true,
    args,
    viewport: { width: 1280, height: 900 },
  });
  return {
    context,
    close: async () => {
      await context.close();
      rmSync(profile, { recursive: true, force: true });
    },
  };
}

// A site for the tests of one file: before them, a fresh folder that
// `prepare(folder)` fills, served on 127.0.0.1, and Chromium; after them, all
// gone. Returns { site, server, chromium }, filled in before the first test.
export function siteInChromium(chromiumPath, prepare) {
  const state = { site: null, server: null, chromium: null };
  before(async () => {
    state.site = mkdtempSync(join(tmpdir(), 'cotransport-site-'));
    await prepare(state.site);
    state.server = await serveFolder(state.site);
    state.chromium = await launchChromium(chromiumPath);
  });
  after(async () => {
    await state.chromium?.close();
    await state.server?.close();
    if (state.site) rmSync(state.site, { recursive: true, force: true });
  });
  return state;
}

// How long a page may take to load its runs.
export const LOAD_TIMEOUT_MS = 30_000;

// Opens `url` in `context` and waits until the page is ready or has failed (or for `until`);
// collects script errors for the test to check.
export async function openPage(context, url, until = 'body[data-ready], body[data-error]') {
  const page = await context.newPage();
  const errors = [];
  page.on('pageerror', (error) => errors.push(error.message));
  page.scriptErrors = errors;
  await page.goto(url);
  await page.waitForSelector(until, { timeout: LOAD_TIMEOUT_MS });
  return page;
}

// A pixel counts as different when its R, G and B differ by more than this in
// sum: screenshots of the same picture round colours by a few levels, while
// anything drawn differs from the white background by far more (the faintest,
// the grid's 0xdedede lines, by 99).
const PIXEL_DIFFERENCE = 24;

// Pixels of the screenshot `png` that differ from `reference`: another
// screenshot of the same size, or one colour [r, g, b]. The browser decodes both.
export function pixelsDiffering(page, png, reference) {
  return countPixels(page, png, reference, false);
}

// Pixels of the screenshot `png` within PIXEL_DIFFERENCE of the colour [r, g, b].
export function pixelsNear(page, png, colour) {
  return countPixels(page, png, colour, true);
}

async function countPixels(page, png, reference, near) {
  const other = Buffer.isBuffer(reference) ? reference.toString('base64') : reference;
  return page.evaluate(async ([a, b, threshold, near]) => {
    const decode = async (base64) => {
      const image = new Image();
      image.src = 'data:image/png;base64,' + base64;
      await image.decode();
      const canvas = new OffscreenCanvas(image.width, image.height);
      const context = canvas.getContext('2d');
      context.drawImage(image, 0, 0);
      return context.getImageData(0, 0, image.width, image.height).data;
    };
    const x = await decode(a);
    const y = typeof b === 'string' ? await decode(b) : null;
    let count = 0;
    for (let i = 0; i < x.length; i += 4) {
      const [r, g, bl] = y ? [y[i], y[i + 1], y[i + 2]] : b;
      const differs = Math.abs(x[i] - r) + Math.abs(x[i + 1] - g) + Math.abs(x[i + 2] - bl) > threshold;
      if (differs !== near) count++;
    }
    return count;
  }, [png.toString('base64'), other, PIXEL_DIFFERENCE, near]);
}
