// Browser tests of what the viewer shows of gripper loads, on the site of a
// short copy of the paper-2 scenario that the binary runs (20 of its 120 s:
// the grip forces' peaks are in the first seconds): grip-force arrows at the
// grip points, with their toggle; robots coloured by load; the internal-force
// and grip-force plots with the timeline's cursor; the peaks in the facts;
// and the same run with its load keys removed, as a file from before loads,
// still opening. In Debian's headless Chromium, as viewer.test.mjs.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/viewer_loads.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { findChromiumOrSkip, openPage, pixelsDiffering, pixelsNear, siteInChromium } from './browser.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const RUN = 'paper-2-box-4-short';
const OLD = 'paper-2-box-4-before-loads';
const LOOK = JSON.parse(readFileSync(join(SOURCE, 'web', 'look.json'), 'utf8'));
// Screenshots keep the arrows' unlit colour to a few levels; four arrows of
// this scene cover hundreds of pixels.
const ARROW_PIXELS = 50;

const served = siteInChromium(findChromiumOrSkip(), (site) => {
  const scenario = JSON.parse(readFileSync(join(SOURCE, 'assets', 'scenarios', 'paper-2-box-4-asymmetric.json'), 'utf8'));
  Object.assign(scenario, { name: RUN, title: 'Box payload, four robots, asymmetric (20 s)' });
  scenario.simulation.duration = 20;
  delete scenario.expect;  // the paper's final error is for 120 s
  const file = join(site, `${RUN}.json`);
  writeFileSync(file, JSON.stringify(scenario));
  execFileSync(BINARY, ['run', file, '--no-video', '--out', site], { stdio: 'pipe' });
  // The same run as a file written before loads existed: no load keys.
  const old = JSON.parse(readFileSync(join(site, `${RUN}.trajectory.json`), 'utf8'));
  Object.assign(old, { name: OLD, title: 'Before loads' });
  delete old.summary.loads;
  for (const key of ['grip_forces', 'grip_moments', 'internal_force']) delete old.frames[key];
  writeFileSync(join(site, `${OLD}.trajectory.json`), JSON.stringify(old));
  execFileSync(BINARY, ['site', site], { stdio: 'pipe' });
});

const trajectory = (name) => JSON.parse(readFileSync(join(served.site, `${name}.trajectory.json`), 'utf8'));
const openRun = (name) => openPage(served.chromium.context, `${served.server.url}viewer.html?run=${encodeURIComponent(`${name}.packed.json`)}`);
const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));
// As the viewer writes numbers (plots.js formatNumber), for the values here (1e-3 to 1e5).
const shown = (value) => String(Number(value.toPrecision(4)));

// Seeks to frame `k` and resolves once the scene has drawn it.
async function showFrame(page, k) {
  await page.evaluate((frame) => new Promise((resolve) => {
    window.cotransportViewer.seekFrame(frame);
    requestAnimationFrame(() => requestAnimationFrame(resolve));
  }), k);
}

// Ticks or unticks a toggle and resolves once the scene has drawn it.
async function setToggle(page, id, checked) {
  await page.setChecked(`#${id}`, checked);
  await page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));
}

// The scene without the key over it (whose swatches hold the arrows' colour).
const sceneShot = (page) => page.locator('#scene').screenshot({ style: '#effects-key { visibility: hidden; }' });

describe('gripper loads in the viewer', () => {
  test('grip arrows at the grip points, to the scale in the key, turned off and on; robots coloured by load', async () => {
    const doc = trajectory(RUN);
    const loads = doc.summary.loads;
    const page = await openRun(RUN);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    // A frame in the first seconds, where the forces are large.
    const k = doc.frames.t.findIndex((t) => t >= 2);
    await showFrame(page, k);
    const scale = await page.evaluate(() => window.cotransportViewer.scene.gripNewtonsPerMetre);
    assert.match(scale.toExponential(), /^[125]e[-+]\d+$/, `a round scale: ${scale}`);
    assert.match(await page.textContent('#effects-key'), new RegExp(`grip force, 1 m = ${shown(scale)} N`));
    const peak = Math.max(...loads.robots.map((robot) => robot.peak_grip_force));
    assert.match(await page.textContent('#effects-key'), new RegExp(`robot load \\|F_i\\|, 0 to the run's peak \\(${shown(peak)} N\\)`));

    const arrows = await page.evaluate(() => window.cotransportViewer.gripArrows(0));
    assert.equal(arrows.length, 4);
    arrows.forEach((arrow, i) => {
      const force = Math.hypot(...doc.frames.grip_forces[k][i]);
      // Float32 forces: the length is |F_i| / scale to ~1e-7 relative.
      assert.ok(Math.abs(arrow.length - force / scale) < 1e-5, `arrow ${i}: ${arrow.length} m for ${force} N`);
      assert.ok(arrow.visible, `arrow ${i} shown`);
      assert.equal(arrow.color, LOOK.grip.color);
      // Robots are coloured by their share of the peak: none is the plain robot colour while it carries a load.
      assert.notEqual(arrow.robotColor, LOOK.robot.color, `robot ${i} coloured by its load`);
    });
    // The arrow starts at the grip point: g_i (payload frame) posed with the payload at that frame.
    const gripPixel = await page.evaluate((point) => {
      const { scene } = window.cotransportViewer;
      const payload = scene.runViews[0].payload;  // posed as the payload frame P
      scene.root.updateMatrixWorld();
      return scene.canvasPixel(payload.localToWorld(payload.position.clone().set(...point)));
    }, loads.grip_points[0]);
    assert.ok(Math.hypot(gripPixel[0] - arrows[0].from[0], gripPixel[1] - arrows[0].from[1]) < 1, `arrow 0 from ${arrows[0].from}, grip at ${gripPixel}`);

    const on = await sceneShot(page);
    assert.ok(await pixelsNear(page, on, rgb(LOOK.grip.color)) > ARROW_PIXELS, 'no grip arrow on screen');
    await setToggle(page, 'grip-arrows', false);
    assert.ok((await page.evaluate(() => window.cotransportViewer.gripArrows(0))).every((arrow) => !arrow.visible));
    const off = await sceneShot(page);
    assert.ok(await pixelsDiffering(page, off, on) > ARROW_PIXELS, 'the toggle changed nothing on screen');
    assert.ok(await pixelsNear(page, off, rgb(LOOK.grip.color)) < ARROW_PIXELS / 5, 'grip arrows left on screen');
    await setToggle(page, 'grip-arrows', true);
    assert.ok(await pixelsDiffering(page, await sceneShot(page), on) < ARROW_PIXELS / 5, 'the arrows did not come back');

    // Load colours off: the robots in the plain robot colour.
    await setToggle(page, 'load-colours', false);
    assert.ok((await page.evaluate(() => window.cotransportViewer.gripArrows(0))).every((arrow) => arrow.robotColor === LOOK.robot.color));
    await setToggle(page, 'load-colours', true);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the internal-force plot and a grip-force plot per robot, their cursors on the timeline; the peaks in the facts', async () => {
    const doc = trajectory(RUN);
    const loads = doc.summary.loads;
    const page = await openRun(RUN);
    const charts = await page.evaluate(() => window.cotransportViewer.plots.charts
      .filter((c) => c.kind === 'internal-force' || c.kind === 'grip-force')
      .map((c) => ({ kind: c.kind, robot: c.robot, caption: c.u.root.parentElement.querySelector('figcaption').textContent,
        values: Array.from(c.data[1]) })));
    assert.deepEqual(charts.map((c) => c.kind), ['internal-force', 'grip-force', 'grip-force', 'grip-force', 'grip-force']);
    assert.match(charts[0].caption, /^Internal force ‖F_int‖/);
    // Float32 in the packed run: 1e-6 of values below 10 N.
    charts[0].values.forEach((v, k) => assert.ok(Math.abs(v - doc.frames.internal_force[k]) < 1e-5, `‖F_int‖ at frame ${k}`));
    charts.slice(1).forEach((chart, i) => {
      assert.equal(chart.robot, i);
      assert.equal(chart.caption, `Robot ${i} grip force |F_i|`);
      const k = doc.frames.count - 1;
      assert.ok(Math.abs(chart.values[k] - Math.hypot(...doc.frames.grip_forces[k][i])) < 1e-5, `|F_${i}| at the last frame`);
    });

    // The slider moves the cursor of the internal-force plot to the frame's time.
    const cursorAt = () => page.evaluate(() => {
      const chart = window.cotransportViewer.plots.charts.find((c) => c.kind === 'internal-force');
      return { left: Number(/translateX\((-?[\d.]+)px\)/.exec(chart.line.style.transform)[1]), now: chart.u.valToPos(window.cotransportViewer.clock.time, 'x') };
    });
    const before = await cursorAt();
    for (const k of [Math.floor(doc.frames.count / 3), doc.frames.count - 1]) {
      await page.locator('#scrubber').fill(String(k));
      const cursor = await cursorAt();
      assert.equal(await page.evaluate(() => window.cotransportViewer.clock.time), doc.frames.t[k]);
      assert.ok(Math.abs(cursor.left - cursor.now) < 0.5, `cursor at ${cursor.left} px, the time at ${cursor.now} px`);
      assert.ok(cursor.left > before.left + 10, 'the cursor did not move');
    }

    const facts = await page.textContent('#facts');
    assert.ok(facts.includes(`Peak internal force ‖F_int‖${shown(loads.peak_internal_force)} N at ${shown(loads.peak_internal_force_time)} s`), facts);
    loads.robots.forEach((robot, i) => {
      const peak = `Robot ${i} grip forcepeak |F|: ${shown(robot.peak_grip_force)} N at ${shown(robot.peak_grip_force_time)} s`;
      assert.ok(facts.includes(peak), `${peak} in ${facts}`);
    });
    assert.ok(facts.includes(`Grasprank ${loads.grasp.rank}: ${loads.grasp.case}`));
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a file from before loads opens as before: no load arrows, toggles, plots or facts, and no error', async () => {
    const page = await openRun(OLD);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.equal(await page.getAttribute('body', 'data-ready'), '');
    assert.deepEqual(await page.evaluate(() => window.cotransportViewer.gripArrows(0)), []);
    assert.ok(await page.locator('#grip-arrows-control').isHidden());
    assert.ok(await page.locator('#load-colours-control').isHidden());
    assert.ok(await page.locator('#effects-key').isHidden());
    const kinds = await page.evaluate(() => window.cotransportViewer.plots.charts.map((c) => c.kind ?? null));
    assert.deepEqual(kinds, [null, null, 'error']);
    assert.ok(!(await page.textContent('#facts')).includes('internal force'));
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });
});
