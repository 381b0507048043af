// Browser tests of what the viewer shows of robot effects, on the site of two
// shipped Astrobee scenarios that the binary runs: the thrust-limits run
// (thrust plots with their limit lines, arrows, clipped arrows in the warning
// colour) and the fault run (the fault's time marked, the failed robot
// marked after it). In Debian's headless Chromium, as viewer.test.mjs.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/viewer_effects.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { findChromiumOrSkip, openPage, pixelsDiffering, pixelsNear, siteInChromium } from './browser.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const LIMITS = 'astrobee-2-box-4-limits';
const FAULT = 'astrobee-3-box-6-fault';
const LOOK = JSON.parse(readFileSync(join(SOURCE, 'web', 'look.json'), 'utf8'));
// Screenshots keep the arrows' unlit colours to a few levels; an arrow of a
// run's scene covers hundreds of pixels, its antialiased edges some more.
const ARROW_PIXELS = 50;

const served = siteInChromium(findChromiumOrSkip(), (site) => {
  const scenarios = [LIMITS, FAULT].map((name) => join(SOURCE, 'assets', 'scenarios', `${name}.json`));
  execFileSync(BINARY, ['run', ...scenarios, '--no-video', '--out', site], { stdio: 'pipe' });
});

const trajectory = (name) => JSON.parse(readFileSync(join(served.site, `${name}.trajectory.json`), 'utf8'));
const openRun = (name) => openPage(served.chromium.context, `${served.server.url}viewer.html?run=${encodeURIComponent(`${name}.packed.json`)}`);
const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));

// Seeks to frame `k` and resolves once the scene has drawn it.
async function showFrame(page, k) {
  await page.evaluate((frame) => new Promise((resolve) => {
    window.cotransportViewer.seekFrame(frame);
    requestAnimationFrame(() => requestAnimationFrame(resolve));
  }), k);
}

// The scene without the key over it (whose swatches hold the arrows' colours).
const sceneShot = (page) => page.locator('#scene').screenshot({ style: '#effects-key { visibility: hidden; }' });

describe('robot effects in the viewer', () => {
  test('the limits run: thrust plots with limit lines, arrows drawn, clipped ones in the warning colour', async () => {
    const doc = trajectory(LIMITS);
    const limit = doc.geometry.thrust_limit;
    const page = await openRun(LIMITS);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    // Robots in their plain colour, so that only the effects' colours are on screen.
    await page.setChecked('#load-colours', false);

    // One thrust plot per robot, with ±limit per axis as lines at those values.
    const plots = await page.evaluate(() => window.cotransportViewer.plots.charts.filter((c) => c.kind === 'thrust').map((c) => ({
      robot: c.robot, caption: c.u.root.parentElement.querySelector('figcaption').textContent,
      labels: c.u.series.map((s) => s.label),
      lines: c.u.series.map((s, j) => (s.label.includes('limit') ? [c.data[j][0], c.data[j][c.data[j].length - 1]] : null)).filter(Boolean),
    })));
    assert.deepEqual(plots.map((p) => p.robot), [0, 1, 2, 3]);
    for (const plot of plots) {
      assert.match(plot.caption, /^Robot \d thrust in its own frame, against its limits$/);
      assert.deepEqual(plot.labels.slice(1, 4), ['f_x', 'f_y', 'f_z']);
      const expected = [1, -1].flatMap((sign) => limit.map((value) => [sign * value, sign * value]));
      assert.equal(plot.lines.length, 6);
      plot.lines.forEach((line, j) => line.forEach((value) => assert.ok(Math.abs(value - expected[j][0]) < 1e-6, `limit line ${j}: ${value}`)));
    }

    // A frame where a robot's thrust was clipped: its arrow in the warning colour, and on screen.
    const clippedFrame = doc.frames.robot_clipped.findIndex((row) => row.includes(1));
    assert.ok(clippedFrame >= 0, 'the limits run never clipped');
    await showFrame(page, clippedFrame);
    const arrows = await page.evaluate(() => window.cotransportViewer.thrustArrows(0));
    assert.equal(arrows.length, 4);
    doc.frames.robot_clipped[clippedFrame].forEach((clipped, i) => {
      const force = Math.hypot(...doc.frames.robot_forces[clippedFrame][i]);
      // Float32 forces: the length is |f| × scale to ~1e-7 relative.
      assert.ok(Math.abs(arrows[i].length - force * LOOK.thrust.scale_m_per_N) < 1e-5, `arrow ${i} length ${arrows[i].length}`);
      assert.equal(arrows[i].clipped, clipped === 1, `arrow ${i} clipped`);
      assert.equal(arrows[i].color, clipped === 1 ? LOOK.thrust.clipped_color : LOOK.thrust.color, `arrow ${i} colour`);
    });
    const clippedShot = await sceneShot(page);
    assert.ok(await pixelsNear(page, clippedShot, rgb(LOOK.thrust.clipped_color)) > ARROW_PIXELS, 'no clipped arrow on screen');

    // The last frame is unclipped: arrows in the thrust colour, none in the warning colour.
    const last = doc.frames.count - 1;
    assert.ok(doc.frames.robot_clipped[last].every((v) => v === 0));
    await showFrame(page, last);
    assert.ok((await page.evaluate(() => window.cotransportViewer.thrustArrows(0))).every((a) => a.color === LOOK.thrust.color));
    const settledShot = await sceneShot(page);
    assert.ok(await pixelsNear(page, settledShot, rgb(LOOK.thrust.color)) > ARROW_PIXELS, 'no thrust arrow on screen');
    assert.equal(await pixelsNear(page, settledShot, rgb(LOOK.thrust.clipped_color)), 0, 'a clipped colour on an unclipped frame');

    // The scale and the effects in the facts.
    assert.match(await page.textContent('#effects-key'), /thrust, 1 m per N.*clipped by the limit/);
    const facts = await page.textContent('#facts');
    assert.match(facts, /Effects in force[^]*thrust_limit/);
    assert.ok(facts.includes(doc.summary.effects.prediction), 'the prediction text');
    assert.match(facts, /Robot 3 thrustpeak \|f\|: x [\d.]+ N of 0\.849, y [\d.]+ N of 0\.406, z [\d.]+ N of 0\.486clipped: [\d.]+ % of updatesimpulse/);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the fault run: the fault time is marked on the slider and the plots, the failed robot after it', async () => {
    const doc = trajectory(FAULT);
    const [fault] = doc.summary.effects.faults;
    const faultFrame = doc.frames.t.findIndex((t) => t >= fault.acted_at);
    const robot = fault.robot;
    assert.equal(doc.frames.robot_states[faultFrame - 1][robot], 0);
    assert.equal(doc.frames.robot_states[faultFrame][robot], 1);
    const page = await openRun(FAULT);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    // Only the fault changes a robot's colour, and no grip arrow crosses it.
    await page.setChecked('#load-colours', false);
    await page.setChecked('#grip-arrows', false);

    // On the slider, at the fault's frame.
    const marks = await page.locator('.fault-mark').evaluateAll((elements) => elements.map((e) => ({ time: Number(e.dataset.time), left: e.style.left })));
    assert.equal(marks.length, 1);
    assert.equal(marks[0].time, fault.acted_at);
    assert.ok(Math.abs(parseFloat(marks[0].left) - 100 * faultFrame / (doc.frames.count - 1)) < 0.1, `mark at ${marks[0].left}`);

    // On every plot, a dashed line at the fault's time in the off colour.
    // The line is dashed, 6 on and 4 off: in the clearest of the 3 columns it
    // covers, 60% of the plot's height in that colour (less where a series
    // passes under it and the line's antialiased edge blends with it: the
    // fault's drop does, in the failed robot's grip force plot).
    const lineShares = await page.evaluate(([time, colour]) => window.cotransportViewer.plots.charts.map(({ u }) => {
      const x = Math.round(u.valToPos(time, 'x', true));
      const counts = [-1, 0, 1].map((dx) => {
        const column = u.ctx.getImageData(x + dx, u.bbox.top, 1, u.bbox.height).data;
        let count = 0;
        for (let i = 0; i < column.length; i += 4) {
          if (Math.abs(column[i] - colour[0]) + Math.abs(column[i + 1] - colour[1]) + Math.abs(column[i + 2] - colour[2]) < 24) count++;
        }
        return count;
      });
      return Math.max(...counts) / u.bbox.height;
    }), [fault.acted_at, rgb(LOOK.failed.off_color)]);
    assert.equal(lineShares.length, 3 + 1 + 6 + 6);  // the paper's, internal force, grip and thrust per robot
    lineShares.forEach((share, i) => assert.ok(share > 0.5, `plot ${i}: ${share} of its height in the fault line's colour`));

    // The failed robot: off from the fault's frame, and drawn so. The camera
    // looks at it from outside the team, following it, and the arrows (drawn
    // over everything) are hidden, so that only the robot's colour can change
    // between frames.
    const lookAtRobot = () => page.evaluate((i) => new Promise((resolve) => {
      const { scene } = window.cotransportViewer;
      const view = scene.runViews[0];
      const robotAt = scene.root.localToWorld(view.robotPositions[i].clone());
      const outward = robotAt.clone().sub(scene.root.localToWorld(view.payload.position.clone())).normalize();
      scene.camera.position.copy(robotAt).addScaledVector(outward, 1.2);
      scene.controls.target.copy(robotAt);
      scene.controls.update();
      view.arrows.shafts.mesh.visible = view.arrows.heads.mesh.visible = false;  // the page is closed after the shots
      scene.dirty = true;
      scene.renderIfDirty();
      requestAnimationFrame(() => requestAnimationFrame(resolve));
    }), robot);
    const robotShot = async () => page.screenshot({ clip: { ...(await centreOf(page)), width: 40, height: 40 } });
    const shots = [];
    for (const k of [faultFrame - 2, faultFrame - 1, faultFrame]) {
      await showFrame(page, k);
      await lookAtRobot();
      const state = (await page.evaluate(() => window.cotransportViewer.thrustArrows(0)))[robot].state;
      assert.equal(state, k < faultFrame ? 'active' : 'off', `robot ${robot} at frame ${k}`);
      shots.push(await robotShot());
    }
    const patch = 40 * 40;
    assert.ok(await pixelsDiffering(page, shots[1], shots[0]) < 0.1 * patch, 'the active robot changed between frames');
    assert.ok(await pixelsDiffering(page, shots[2], shots[1]) > 0.6 * patch, 'the robot looks the same after its fault');
    assert.match(await page.textContent('#effects-key'), /robot off/);
    assert.match(await page.textContent('#facts'), new RegExp(`Faultsrobot ${robot} off at 60 s`));
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });
});

// The top left of a 40 × 40 patch at the centre of the scene, in page pixels.
function centreOf(page) {
  return page.evaluate(() => {
    const box = document.getElementById('scene').getBoundingClientRect();
    return { x: box.left + box.width / 2 - 20, y: box.top + box.height / 2 - 20 };
  });
}
