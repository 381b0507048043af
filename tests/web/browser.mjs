// Starts Debian's Chromium headless through playwright-core (never a
// downloaded browser), with WebGL in software (SwiftShader) and none of the
// background traffic that a closed network refuses.

import { existsSync, mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { createRequire } from 'node:module';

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
