// Browser tests of large teams in the viewer, on the site of fixture runs
// (fixture.mjs) packed by the binary: with more than 12 robots the per-robot
// series (grip force, thrust) are one envelope plot across the robots (least,
// median, greatest, and one robot picked on the page) instead of one plot per
// robot, on both sides of the threshold (12 and 13 robots); up to 12 robots
// are instanced cubes, rods and cones, beyond 12 dots and lines; a thousand
// robots on the payload's surface are drawn each where its frame puts it, on
// a page of a readable length, their grip arrows gone from the picture when
// turned off; the payload shares the robots' shader program; the software
// renderer draws without multisampling; and runs
// compared are labelled by their short names. In Debian's headless
// Chromium, as viewer.test.mjs.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/viewer_teams.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { findChromiumOrSkip, openPage, siteInChromium } from './browser.mjs';
import { makeTrajectory } from './fixture.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const TWELVE = 'team-of-12', THIRTEEN = 'team-of-13', THOUSAND = 'team-of-1000';
const TITLES = {
  [TWELVE]: 'Box payload, twelve robots around its sides, with thrust limits and gripper loads',
  [THIRTEEN]: 'Box payload, thirteen robots around its sides, with thrust limits and gripper loads',
  [THOUSAND]: 'Box payload, a thousand robots on its surface, with gripper loads',
};
// Every frame's plots: position, orientation, |e_o| and the internal force.
const RUN_PLOTS = 4;
// The envelopes are computed in float32 from float32 columns; the values
// here are up to ~10 N, so 1e-5 relative is a few float32 roundings.
const RELATIVE = 1e-5;

const served = siteInChromium(findChromiumOrSkip(), (site) => {
  const write = (doc) => writeFileSync(join(site, `${doc.name}.trajectory.json`), JSON.stringify(doc));
  write(makeTrajectory({ name: TWELVE, title: TITLES[TWELVE], robots: 12, frames: 121, effects: true, loads: true }));
  write(makeTrajectory({ name: THIRTEEN, title: TITLES[THIRTEEN], robots: 13, frames: 121, effects: true, loads: true }));
  write(makeTrajectory({ name: THOUSAND, title: TITLES[THOUSAND], robots: 1000, frames: 31, loads: true, surface: true,
    robotSize: 0.05, meshPart: false }));
  execFileSync(BINARY, ['site', site], { stdio: 'pipe' });
});

const trajectory = (name) => JSON.parse(readFileSync(join(served.site, `${name}.trajectory.json`), 'utf8'));
const openRuns = (...names) => openPage(served.chromium.context,
  `${served.server.url}viewer.html?${names.map((name) => `run=${encodeURIComponent(`${name}.packed.json`)}`).join('&')}`);
const nextFrame = (page) => page.evaluate(() => new Promise((resolve) => requestAnimationFrame(() => requestAnimationFrame(resolve))));

// The plots on the page by kind, and how many <figure class="plot"> there are.
async function plotKinds(page) {
  const kinds = await page.evaluate(() => window.cotransportViewer.plots.charts.map((chart) => chart.kind ?? 'run'));
  const count = (kind) => kinds.filter((k) => k === kind).length;
  return { figures: await page.locator('#plots figure.plot').count(), count };
}

// What draws each part of run 0's team: the three.js type of the object
// of its robots, arms, grippers, and grip and thrust arrows' shafts and
// heads (an InstancedMesh's type is Mesh's).
const teamObjects = (page) => page.evaluate(() => {
  const view = window.cotransportViewer.scene.runViews[0];
  const type = (part) => (part ? (part.mesh.isInstancedMesh ? 'InstancedMesh' : part.mesh.type) : null);
  return {
    robots: type(view.robots), arms: type(view.armMeshes), grippers: type(view.grippers),
    gripShafts: type(view.gripArrows?.shafts), gripHeads: type(view.gripArrows?.heads),
    thrustShafts: type(view.arrows?.shafts), thrustHeads: type(view.arrows?.heads),
  };
});

// The facts' rows of one robot each ("Robot 3 thrust").
const robotFacts = (page) => page.evaluate(() => [...document.querySelectorAll('#facts tr[data-fact]')]
  .map((row) => row.dataset.fact).filter((fact) => /^Robot \d+ /.test(fact)));

// A chart's columns (after the time) and labels, by kind (and axis).
function chartData(page, kind, axis = undefined) {
  return page.evaluate(([kind, axis]) => {
    const chart = window.cotransportViewer.plots.charts.find((c) => c.kind === kind && (axis === null || c.axis === axis));
    return { robot: chart.robot, columns: chart.data.slice(1).map((column) => Array.from(column)), labels: chart.series.map((s) => s.label) };
  }, [kind, axis ?? null]);
}

// Least, median (mean of the middle two for an even count) and greatest of `values`, by a plain sort.
function stats(values) {
  const sorted = [...values].sort((a, b) => a - b);
  const n = sorted.length;
  const median = n % 2 === 1 ? sorted[(n - 1) / 2] : (sorted[n / 2 - 1] + sorted[n / 2]) / 2;
  return { min: sorted[0], median, max: sorted[n - 1] };
}

function assertClose(actual, expected, what) {
  assert.ok(Math.abs(actual - expected) <= RELATIVE * Math.max(Math.abs(expected), 1e-3), `${what}: ${actual} against ${expected}`);
}

// f_B = R_PBᵀ·R_WPᵀ·f_W, written out as the rotation matrices, not as the viewer's quaternion code.
function robotFrame(q, turn, f) {
  const matrixOf = ([x, y, z, w]) => [
    [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
    [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
    [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]];
  const transposeTimes = (m, v) => [0, 1, 2].map((j) => m[0][j] * v[0] + m[1][j] * v[1] + m[2][j] * v[2]);
  return transposeTimes(matrixOf(turn), transposeTimes(matrixOf(q), f));
}

describe('large teams in the viewer', () => {
  test('12 robots: one grip-force plot and one thrust plot per robot, no envelopes', async () => {
    const page = await openRuns(TWELVE);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const { figures, count } = await plotKinds(page);
    assert.equal(count('grip-force'), 12);
    assert.equal(count('thrust'), 12);
    assert.equal(count('grip-force-envelope') + count('thrust-envelope'), 0);
    assert.equal(figures, RUN_PLOTS + 24);
    // Per robot in the facts too.
    assert.equal((await robotFacts(page)).length, 24);
    // Solid shapes, instanced.
    assert.deepEqual(await teamObjects(page), { robots: 'InstancedMesh', arms: 'InstancedMesh', grippers: 'InstancedMesh',
      gripShafts: 'InstancedMesh', gripHeads: 'InstancedMesh', thrustShafts: 'InstancedMesh', thrustHeads: 'InstancedMesh' });
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('13 robots: one grip-force envelope and one thrust envelope per axis, their values the robots\' least, median and greatest', async () => {
    const doc = trajectory(THIRTEEN);
    const page = await openRuns(THIRTEEN);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const { figures, count } = await plotKinds(page);
    assert.equal(count('grip-force'), 0);
    assert.equal(count('thrust'), 0);
    assert.equal(count('grip-force-envelope'), 1);
    assert.equal(count('thrust-envelope'), 3);
    assert.equal(figures, RUN_PLOTS + 4);
    assert.deepEqual(await robotFacts(page), []);
    assert.equal(await page.locator('#facts tr[data-fact^="Robots\' "]').count(), 2);
    // Dots and lines, a few triangles each for a software renderer.
    assert.deepEqual(await teamObjects(page), { robots: 'Points', arms: 'LineSegments', grippers: 'Points',
      gripShafts: 'LineSegments', gripHeads: 'Points', thrustShafts: 'LineSegments', thrustHeads: 'Points' });

    // |F_i| from the trajectory's grip forces.
    const grip = await chartData(page, 'grip-force-envelope');
    assert.equal(grip.robot, 0);
    assert.match(grip.labels[0], /^max /);
    assert.match(grip.labels[1], /^median /);
    assert.match(grip.labels[2], /^min /);
    assert.match(grip.labels[3], /^robot 0 /);
    doc.frames.grip_forces.forEach((row, k) => {
      const magnitudes = row.map((f) => Math.hypot(...f));
      const { min, median, max } = stats(magnitudes);
      assertClose(grip.columns[0][k], max, `max |F_i| at frame ${k}`);
      assertClose(grip.columns[1][k], median, `median |F_i| at frame ${k}`);
      assertClose(grip.columns[2][k], min, `min |F_i| at frame ${k}`);
      assertClose(grip.columns[3][k], magnitudes[0], `robot 0's |F_i| at frame ${k}`);
    });

    // f_B per axis from the applied forces, the payload's orientation and each robot's turn.
    const turns = doc.geometry.robots.map((robot) => robot.orientation ?? [0, 0, 0, 1]);
    for (const axis of [0, 1, 2]) {
      const thrust = await chartData(page, 'thrust-envelope', axis);
      doc.frames.robot_forces.forEach((row, k) => {
        const values = row.map((f, i) => robotFrame(doc.frames.payload_orientation[k], turns[i], f)[axis]);
        const { min, median, max } = stats(values);
        assertClose(thrust.columns[0][k], max, `max f_${'xyz'[axis]} at frame ${k}`);
        assertClose(thrust.columns[1][k], median, `median f_${'xyz'[axis]} at frame ${k}`);
        assertClose(thrust.columns[2][k], min, `min f_${'xyz'[axis]} at frame ${k}`);
      });
    }

    // Another robot picked: its series replaces robot 0's.
    const picker = page.locator('figure.plot', { hasText: 'Grip force |F_i| across the 13 robots' }).locator('.robot-choice input');
    await picker.fill('7');
    await picker.dispatchEvent('change');
    const picked = await chartData(page, 'grip-force-envelope');
    assert.equal(picked.robot, 7);
    assert.match(picked.labels[3], /^robot 7 /);
    doc.frames.grip_forces.forEach((row, k) => assertClose(picked.columns[3][k], Math.hypot(...row[7]), `robot 7's |F_i| at frame ${k}`));
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('1000 robots on the surface: drawn at their frame\'s positions, envelopes on a page of readable length', async () => {
    const doc = trajectory(THOUSAND);
    const page = await openRuns(THOUSAND);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const { figures, count } = await plotKinds(page);
    assert.equal(count('grip-force-envelope'), 1);
    assert.equal(figures, RUN_PLOTS + 1);
    // Today's 1000 plots made a page of 362,098 px; the scene, the facts and five plots fit in a few screens.
    const height = await page.evaluate(() => document.documentElement.scrollHeight);
    assert.ok(height < 4000, `page ${height} px tall`);

    const k = 20;
    await page.evaluate((frame) => window.cotransportViewer.seekFrame(frame), k);
    await nextFrame(page);
    const marks = await page.evaluate(() => window.cotransportViewer.robotMarks(0));
    assert.equal(marks.count, 1000);
    // Positions are float32 in the packed run: 1e-5 m is a few roundings at these metres.
    marks.robots.forEach((robot, i) => robot.position.forEach((v, j) =>
      assert.ok(Math.abs(v - doc.frames.robot_positions[k][i][j]) <= 1e-5, `robot ${i} axis ${j}: ${v} against ${doc.frames.robot_positions[k][i][j]}`)));

    // And they are on screen there: at most robots' centres the picture changes when the robots are hidden.
    // Drawn and read in one task: the drawing buffer is cleared once it is presented.
    await page.evaluate(() => {
      // The scene drawn now, as a 2D context to read.
      window.drawSceneNow = () => {
        const scene = window.cotransportViewer.scene;
        scene.dirty = true;
        scene.renderIfDirty();
        const canvas = document.getElementById('scene');
        const context = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
        context.drawImage(canvas, 0, 0);
        return context;
      };
    });
    const pixelsAt = (visible) => page.evaluate(([points, shown]) => {
      window.cotransportViewer.scene.runViews[0].robots.mesh.visible = shown;
      const context = window.drawSceneNow();
      const canvas = document.getElementById('scene');
      const scale = canvas.width / canvas.clientWidth;
      return points.map(([x, y]) => Array.from(context.getImageData(Math.round(x * scale), Math.round(y * scale), 1, 1).data.slice(0, 3)));
    }, [marks.robots.map((robot) => robot.at), visible]);
    const shown = await pixelsAt(true);
    const hidden = await pixelsAt(false);
    await pixelsAt(true);
    const changed = shown.filter((p, i) => p.reduce((sum, v, c) => sum + Math.abs(v - hidden[i][c]), 0) > 24).length;
    // About half the robots face away behind the payload; the centres of those in front all change.
    assert.ok(changed >= 300, `${changed} of 1000 robot centres change when the robots are hidden`);
    const calls = await page.evaluate(() => window.cotransportViewer.scene.renderer.info.render.calls);
    assert.ok(calls < 40, `${calls} draw calls`);

    // The grip arrows, lines with a dot for a head, are in the picture, and
    // none is once turned off (a hidden dot or line is not drawn at all).
    // Within 3 of look.grip.color per channel: no multisampling blends its
    // edges, and no other colour of the scene is near it.
    const gripPixels = () => page.evaluate(() => {
      const context = window.drawSceneNow();
      const data = context.getImageData(0, 0, context.canvas.width, context.canvas.height).data;
      let n = 0;
      for (let p = 0; p < data.length; p += 4) {
        if (Math.abs(data[p] - 0x1d) <= 3 && Math.abs(data[p + 1] - 0x3f) <= 3 && Math.abs(data[p + 2] - 0x8f) <= 3) n++;
      }
      return n;
    });
    assert.ok(await gripPixels() > 500, 'no grip arrows on screen');
    await page.locator('#grip-arrows').uncheck();
    assert.equal(await gripPixels(), 0, 'grip arrows drawn while turned off');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the payload and the robots are drawn by one lit shader program', async () => {
    const page = await openRuns(TWELVE);
    // The first frame's programs, each compiled before it by a software renderer.
    const programs = await page.evaluate(() => window.cotransportViewer.scene.renderer.info.programs.map((program) => program.type));
    assert.equal(programs.filter((type) => type === 'MeshLambertMaterial').length, 1, programs.join(', '));
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a software renderer draws without multisampling', async () => {
    const page = await openRuns(TWELVE);
    const { renderer, antialias } = await page.evaluate(() => {
      const gl = window.cotransportViewer.scene.renderer.getContext();
      const info = gl.getExtension('WEBGL_debug_renderer_info');
      return { renderer: gl.getParameter(info.UNMASKED_RENDERER_WEBGL), antialias: gl.getContextAttributes().antialias };
    });
    assert.match(renderer, /SwiftShader/, 'these tests run on SwiftShader (browser.mjs)');
    assert.equal(antialias, false);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('runs compared are labelled by their short names, not their titles', async () => {
    const page = await openRuns(TWELVE, THIRTEEN);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const labels = await page.evaluate(() => window.cotransportViewer.plots.charts.flatMap((chart) => chart.series.map((s) => s.label)));
    assert.ok(labels.length > 0);
    for (const label of labels) {
      assert.ok(label.endsWith(` · ${TWELVE}`) || label.endsWith(` · ${THIRTEEN}`), `label ${JSON.stringify(label)}`);
      for (const title of Object.values(TITLES)) assert.ok(!label.includes(title), `label ${JSON.stringify(label)} holds a title`);
    }
    // The legends under the plots say the same.
    const legends = await page.locator('#plots .u-legend').allInnerTexts();
    for (const text of legends) for (const title of Object.values(TITLES)) assert.ok(!text.includes(title));
    // The facts' columns by name; the scene's key gives each name its title, once.
    assert.deepEqual(await page.locator('#facts thead th').allInnerTexts(), ['', TWELVE, THIRTEEN]);
    const key = await page.locator('#legend').innerText();
    assert.ok(key.includes(`${TWELVE}: ${TITLES[TWELVE]}`), key);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });
});
