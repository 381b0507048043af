// Browser tests of what the viewer shows of obstacles and moving targets, on
// the site of fixture runs (fixture.mjs) packed by the binary: the obstacle
// drawn, the contact flashed at its point while in force and for a moment
// after, the clearance plot with the safety clearance, the reference path and
// r(t) now, |e_o| to r(t), and the outcome in the facts. In Debian's headless
// Chromium, as viewer.test.mjs.
//
//   COTRANSPORT_BINARY=build/cotransport node tests/web/viewer_obstacles.test.mjs
//
// Exits 77 (CTest's "skipped") when no Chromium is installed, and only then.

import { describe, test } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { readFileSync, writeFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { findChromiumOrSkip, openPage, pixelsDiffering, pixelsNear, siteInChromium } from './browser.mjs';
import { FIXTURE_SAFETY_CLEARANCE, fixtureContactFrames, fixtureImpactFrame, makeTrajectory } from './fixture.mjs';

const HERE = dirname(fileURLToPath(import.meta.url));
const SOURCE = resolve(HERE, '..', '..');
const BINARY = process.env.COTRANSPORT_BINARY ?? join(SOURCE, 'build', 'cotransport');
const RUN = 'obstacle-fixture';
const PLAIN = 'plain-fixture';
const LOOK = JSON.parse(readFileSync(join(SOURCE, 'web', 'look.json'), 'utf8'));
const FRAMES = 301, RATE = 30;  // frames 1/30 s apart: the flash lasts several of them

const served = siteInChromium(findChromiumOrSkip(), (site) => {
  const write = (doc) => writeFileSync(join(site, `${doc.name}.trajectory.json`), JSON.stringify(doc));
  write(makeTrajectory({ name: RUN, title: 'A sphere in the way, a moving target', frames: FRAMES, rate: RATE, obstacles: true, reference: true }));
  write(makeTrajectory({ name: PLAIN, title: 'Neither', frames: FRAMES, rate: RATE }));
  // Packed by the binary, through the one reader: the viewer reads what the site serves.
  execFileSync(BINARY, ['site', site], { stdio: 'pipe' });
});

const trajectory = (name) => JSON.parse(readFileSync(join(served.site, `${name}.trajectory.json`), 'utf8'));
const openRun = (name) => openPage(served.chromium.context, `${served.server.url}viewer.html?run=${encodeURIComponent(`${name}.packed.json`)}`);
const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16));

// Seeks to time `t` and resolves once the scene has drawn it.
async function showTime(page, t) {
  await page.evaluate((time) => new Promise((resolve) => {
    window.cotransportViewer.seek(time);
    requestAnimationFrame(() => requestAnimationFrame(resolve));
  }), t);
}

const sceneShot = (page) => page.locator('#scene').screenshot();

describe('obstacles and moving targets in the viewer', () => {
  test('the contact is a disc while in force, then a ring for the flash time, then gone', async () => {
    const doc = trajectory(RUN);
    const [from, to] = fixtureContactFrames(doc.frames.count);
    const page = await openRun(RUN);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    const marks = () => page.evaluate(() => window.cotransportViewer.obstacleMarks(0));
    assert.equal((await marks()).obstacles, 1);

    await showTime(page, doc.frames.t[from - 1]);
    assert.deepEqual((await marks()).contacts, [], 'no contact before it happens');
    const before = await sceneShot(page);

    await showTime(page, doc.frames.t[from]);
    const during = await marks();
    // In force: its disc, and the ring of its start.
    assert.deepEqual(during.contacts.map((m) => m.inForce), [true, false]);
    const shot = await sceneShot(page);
    assert.ok(await pixelsNear(page, shot, rgb(LOOK.contact.color)) > 20, 'no contact mark on screen');
    assert.equal(await pixelsNear(page, before, rgb(LOOK.contact.color)), 0, 'the contact colour before the contact');

    // It lasts from..to: still one disc in force, and its ring only while it is young.
    await showTime(page, doc.frames.t[to - 1]);
    const lasting = (await marks()).contacts;
    assert.equal(lasting.filter((m) => m.inForce).length, 1);
    for (const mark of lasting.filter((m) => !m.inForce)) assert.ok(mark.age < LOOK.contact.flash, `a ring aged ${mark.age} s`);

    // After it: a ring aged since the contact began, until the flash is over.
    const end = doc.frames.t[to - 1];
    const flashEnd = doc.frames.t[from] + LOOK.contact.flash;
    // Half a frame past frame `to` (the first without it), clear of rounding at the frame's own time.
    if (end + 1.5 / RATE < flashEnd) {
      await showTime(page, end + 1.5 / RATE);
      const after = (await marks()).contacts;
      assert.deepEqual(after.map((m) => m.inForce), [false]);
    }
    await showTime(page, flashEnd + 2 / RATE);
    assert.deepEqual((await marks()).contacts, []);
    assert.equal(await pixelsNear(page, await sceneShot(page), rgb(LOOK.contact.color)), 0, 'a contact mark left on screen');

    // Played at 10×, the ring lasts look.contact.flash seconds of playback: ten times as long in simulated time.
    await page.selectOption('#speed', '10');
    await showTime(page, flashEnd + 2 / RATE);
    const fast = (await marks()).contacts;
    assert.deepEqual(fast.map((m) => m.inForce), [false], 'no ring at 10× after the 1× flash');
    assert.ok(Math.abs(fast[0].age - (flashEnd + 2 / RATE - doc.frames.t[from])) < 1e-6, `the ring aged ${fast[0].age} s`);
    await showTime(page, doc.frames.t[from] + 10 * LOOK.contact.flash + 2 / RATE);
    assert.deepEqual((await marks()).contacts, [], 'the ring outlasts its flash at 10×');
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a short impact between frames (frames.contacts_between only) is flashed at its frame', async () => {
    const doc = trajectory(RUN);
    const impact = fixtureImpactFrame(doc.frames.count);
    assert.deepEqual(doc.frames.contacts[impact], [], 'the fixture\'s impact is between frames only');
    assert.equal(doc.frames.contacts_between[impact].length, 1);
    const page = await openRun(RUN);
    const marks = () => page.evaluate(() => window.cotransportViewer.obstacleMarks(0));
    await showTime(page, doc.frames.t[impact - 1]);
    assert.deepEqual((await marks()).contacts, [], 'no contact before the impact');
    // At its frame: a disc as if in force, and the ring of its start.
    await showTime(page, doc.frames.t[impact]);
    assert.deepEqual((await marks()).contacts.map((m) => m.inForce), [true, false]);
    assert.ok(await pixelsNear(page, await sceneShot(page), rgb(LOOK.contact.color)) > 20, 'no mark of the impact on screen');
    // Half a frame past the next frame: the ring only (the flash lasts several frames), aged since the impact's frame.
    const later = doc.frames.t[impact + 1] + 0.5 / RATE;
    assert.ok(later - doc.frames.t[impact] < LOOK.contact.flash);
    await showTime(page, later);
    const after = (await marks()).contacts;
    assert.deepEqual(after.map((m) => m.inForce), [false]);
    // Times to 1e-6 s: float64 frame times, the seek's own time.
    assert.ok(Math.abs(after[0].age - (later - doc.frames.t[impact])) < 1e-6, `the ring aged ${after[0].age} s`);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('the clearance plot with the safety line; |e_o| to r(t); the reference path and r(t) now; the facts', async () => {
    const doc = trajectory(RUN);
    const page = await openRun(RUN);
    const charts = await page.evaluate(() => window.cotransportViewer.plots.charts.map((c) => ({
      kind: c.kind ?? null, caption: c.u.root.parentElement.querySelector('figcaption').textContent,
      labels: c.u.series.slice(1).map((s) => s.label), values: c.data.slice(1).map((column) => Array.from(column)) })));
    const clearance = charts.find((c) => c.kind === 'clearance');
    assert.ok(clearance, `no clearance plot among ${charts.map((c) => c.caption)}`);
    // Float32: the clearance to 1e-6 m of values below 10 m.
    clearance.values[0].forEach((v, k) => assert.ok(Math.abs(v - doc.frames.clearance[k]) < 1e-6, `clearance at frame ${k}`));
    assert.ok(clearance.values[1].every((v) => Math.abs(v - FIXTURE_SAFETY_CLEARANCE) < 1e-7), 'the safety line');
    assert.match(clearance.labels[1], /^safety clearance 0\.25 m \(robot centres\)$/);

    // |e_o| is to r(t), which the error plot says: recomputed from the file's columns.
    const error = charts.find((c) => /^Position error/.test(c.caption));
    assert.match(error.caption, /to the reference r\(t\)/);
    error.values[0].forEach((v, k) => {
      const expected = Math.hypot(...doc.frames.payload_position[k].map((p, j) => p - doc.frames.reference_position[k][j]));
      assert.ok(Math.abs(v - expected) < 1e-5, `|e_o| at frame ${k}: ${v}, to r(t) ${expected}`);
    });

    // r(t)'s mark follows it: at two times, where the reference path's point projects.
    for (const k of [30, 200]) {
      await showTime(page, doc.frames.t[k]);
      const [mark, expected] = await page.evaluate((point) => {
        const { scene } = window.cotransportViewer;
        scene.root.updateMatrixWorld();
        return [window.cotransportViewer.obstacleMarks(0).reference,
          scene.canvasPixel(scene.root.localToWorld(scene.root.position.clone().set(...point)))];
      }, doc.frames.reference_position[k]);
      assert.ok(Math.hypot(mark[0] - expected[0], mark[1] - expected[1]) < 1, `r(t) marked at ${mark}, lies at ${expected}`);
    }
    // The reference path and the mark in their colour.
    assert.ok(await pixelsNear(page, await sceneShot(page), rgb(LOOK.reference_path.color)) > 50, 'no reference path on screen');

    const facts = await page.textContent('#facts');
    for (const fact of ['Outcomeblocked', `Safety clearance${FIXTURE_SAFETY_CLEARANCE} m`, 'Moving target3 waypoints, linear', '2 contact events'])
      assert.ok(facts.includes(fact), `${fact} in ${facts}`);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });

  test('a run without them shows none of them: no obstacle, mark, clearance plot or facts', async () => {
    const page = await openRun(PLAIN);
    assert.equal(await page.getAttribute('body', 'data-error'), null);
    assert.deepEqual(await page.evaluate(() => window.cotransportViewer.obstacleMarks(0)), { obstacles: 0, reference: null, contacts: [] });
    const kinds = await page.evaluate(() => window.cotransportViewer.plots.charts.map((c) => c.kind ?? null));
    assert.ok(!kinds.includes('clearance'));
    const facts = await page.textContent('#facts');
    assert.ok(!facts.includes('Outcome') && !facts.includes('Moving target'), facts);
    const shot = await sceneShot(page);
    for (const colour of [LOOK.contact.color, LOOK.reference_path.color]) assert.equal(await pixelsNear(page, shot, rgb(colour)), 0, colour);
    assert.deepEqual(page.scriptErrors, []);
    await page.close();
  });
});
