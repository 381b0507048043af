// What the viewer's benchmarks (bench_load.mjs, bench_floor.mjs) share:
// their options, the source tree and binary, opening a link from the index
// as a user does, and timing playback.

import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

export const SOURCE = resolve(dirname(fileURLToPath(import.meta.url)), '..', '..');
export const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');

// The value after `--name` on the command line, or `fallback`.
export function option(name, fallback) {
  const at = process.argv.indexOf(name);
  return at > 0 ? process.argv[at + 1] : fallback;
}

// Clicks the index's link to `target` in `page` (one put into the page
// where it has none) and resolves, once the page has left the index, to the
// click's time (epoch ms).
export async function clickThrough(page, target) {
  const start = await page.evaluate((target) => {
    let link = [...document.querySelectorAll('#runs a')].find((a) => a.getAttribute('href') === target);
    if (!link) {
      link = document.createElement('a');
      link.href = target;
      document.body.append(link);
    }
    const now = performance.timeOrigin + performance.now();
    link.click();
    return now;
  }, target);
  await page.waitForURL((url) => !url.pathname.endsWith('index.html'));
  return start;
}

// Plays the viewer in `page` for `seconds` and resolves to the display
// frames per second that drew the scene (text, one decimal).
export function playbackRate(page, seconds) {
  return page.evaluate(async (seconds) => {
    const viewer = window.cotransportViewer;
    const renderer = viewer.scene.renderer;
    const drawnBefore = renderer.info.render.frame;
    viewer.togglePlay();
    const start = performance.now();
    await new Promise((done) => setTimeout(done, seconds * 1000));
    viewer.togglePlay();
    return ((renderer.info.render.frame - drawnBefore) / ((performance.now() - start) / 1000)).toFixed(1);
  }, seconds);
}
