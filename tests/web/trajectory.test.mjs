// Unit tests of the viewer's pure modules (no browser): reading trajectory
// files and packed runs (whole, and streamed in pieces), time lookup, the play clock and the video that
// follows it; and the test server's range requests.
//
//   node --test tests/web/trajectory.test.mjs

import { test } from 'node:test';
import { spawnSync } from 'node:child_process';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseRunText, runFromDocument, runFromPacked, eulerFromQuaternion, PackedRunReader, PACKED_FORMAT } from '../../web/src/trajectory.js';
import { locateFrame, makeFrameCursor, frameIndexAt, PlayClock } from '../../web/src/playback.js';
import { playbackRateFor, videoFrameAt, videoTimeAt, videoTimeOfFrame, VideoFollower } from '../../web/src/video_sync.js';
import { makeTrajectory, FIXTURE_THRUST_LIMIT } from './fixture.mjs';
import { faultMarks, robotFrameThrust, thrustLimit } from '../../web/src/effects.js';
import { runsFromUrls } from '../../web/src/run_loading.js';
import { gripForceMagnitudes, gripNewtonsPerMetre, loadColour, peakGripForce } from '../../web/src/loads.js';
import LOOK from '../../web/look.json' with { type: 'json' };
import { parseRange, serveFolder } from './static_server.mjs';

// The packed form of a trajectory document, laid out as app/site/packed_trajectory.cpp
// writes it (blocks of `blockFrames` frames, each column whole in its block;
// with gripper loads, theirs after the robot positions, then with robot
// effects theirs): { header, bytes }.
function packedOf(doc, blockFrames = 4) {
  const { frames, ...facts } = doc;
  const robots = doc.geometry.robots.length;
  const effects = frames.robot_states !== undefined;
  const loads = frames.internal_force !== undefined;
  const reference = frames.reference_position !== undefined;
  const obstacles = frames.clearance !== undefined;
  const parts = [];
  for (let begin = 0; begin < frames.count; begin += blockFrames) {
    const end = Math.min(begin + blockFrames, frames.count);
    const rows = (column) => column.slice(begin, end).flat(2);
    parts.push(Buffer.from(Float64Array.from(frames.t.slice(begin, end)).buffer));
    for (const column of [frames.payload_position, frames.payload_orientation, frames.robot_positions]) {
      parts.push(Buffer.from(Float32Array.from(rows(column)).buffer));
    }
    if (loads) {
      parts.push(Buffer.from(Float32Array.from(rows(frames.grip_forces)).buffer));
      parts.push(Buffer.from(Float32Array.from(frames.internal_force.slice(begin, end)).buffer));
    }
    if (reference) parts.push(Buffer.from(Float32Array.from(rows(frames.reference_position)).buffer));
    if (obstacles) parts.push(Buffer.from(Float32Array.from(frames.clearance.slice(begin, end)).buffer));
    if (effects) {
      parts.push(Buffer.from(Float32Array.from(rows(frames.robot_forces)).buffer));
      for (const column of [frames.robot_states, frames.robot_clipped]) parts.push(Buffer.from(Uint8Array.from(rows(column))));
    }
  }
  const bytes = new Uint8Array(Buffer.concat(parts));
  // Contacts per frame as the packed header lists them, with their frame.
  const listed = (rows) => rows.flatMap((list, k) => list.map(({ obstacle, part, point }) => ({ frame: k, obstacle, part, point })));
  const xyz = (j) => frames.payload_position.map((p) => Math.fround(p[j]));
  const header = {
    format: PACKED_FORMAT,
    trajectory: facts,
    frames: {
      count: frames.count, block_frames: blockFrames, bytes: bytes.length, file: 'x.packed.bin',
      payload_position_range: { min: [0, 1, 2].map((j) => Math.min(...xyz(j))), max: [0, 1, 2].map((j) => Math.max(...xyz(j))) },
      ...(effects ? { robot_effects: true } : {}),
      ...(loads ? { loads: true } : {}),
      ...(reference ? { reference: true } : {}),
      ...(obstacles ? { contacts: listed(frames.contacts) } : {}),
      ...(obstacles && frames.contacts_between !== undefined ? { contacts_between: listed(frames.contacts_between) } : {}),
    },
    video_schedule: null,
  };
  assert.equal(bytes.length, frames.count * (8 + 4 * (3 + 4 + 3 * robots) + (loads ? 12 * robots + 4 : 0) + (reference ? 12 : 0) +
    (obstacles ? 4 : 0) + (effects ? 12 * robots + 2 * robots : 0)));
  return { header, bytes };
}

// A video made of 21 frames at 10 fps for simulated times 0 to 20 s: one simulated
// second per frame, 10 simulated seconds per second of video.
const SCHEDULE = { file: 'a.mp4', fps: 10, frames: 21, firstTime: 0, lastTime: 20 };
const SCHEDULE_JSON = { file: 'a.mp4', codec: 'h264', width: 160, height: 90, fps: 10, frames: 21, first_time: 0, last_time: 20 };

test('a trajectory becomes flat typed arrays, frame by frame as in the file', () => {
  const doc = makeTrajectory({ robots: 3, frames: 40 });
  const run = runFromDocument(doc, 'x.json');
  assert.equal(run.count, 40);
  assert.equal(run.robotCount, 3);
  assert.equal(run.t[39], doc.frames.t[39]);
  assert.deepEqual([...run.position.subarray(3 * 7, 3 * 8)], doc.frames.payload_position[7].map(Math.fround));
  assert.deepEqual([...run.robots.subarray((7 * 3 + 2) * 3, (7 * 3 + 2) * 3 + 3)],
    doc.frames.robot_positions[7][2].map(Math.fround));
  assert.ok(Math.abs(run.errorNorm[0] - Math.hypot(...doc.frames.payload_position[0])) < 1e-6);
});

test('the packed form reads back to the same run, whole or streamed in pieces of any size', () => {
  const doc = makeTrajectory({ robots: 2, frames: 25 });
  const full = runFromDocument(structuredClone(doc), 'x.json');
  const { header, bytes } = packedOf(doc);
  const whole = runFromPacked(header, bytes, 'x.packed.json');
  for (const column of ['t', 'position', 'orientation', 'robots', 'euler', 'errorNorm']) {
    assert.deepEqual([...whole[column]], [...full[column]], column);
  }
  assert.deepEqual(whole.positionRange, full.positionRange);
  assert.equal(whole.loadedCount, 25);

  // 7-byte pieces: a block is read as soon as its last byte is in, never before.
  const reader = new PackedRunReader(header, 'x.packed.json');
  const blockBytes = 4 * (8 + 4 * (3 + 4 + 3 * 2));
  assert.equal(reader.run.loadedCount, 0);
  for (let at = 0; at < bytes.length; at += 7) {
    const loaded = reader.push(bytes.subarray(at, at + 7));
    const received = Math.min(at + 7, bytes.length);
    assert.equal(loaded, received === bytes.length ? 25 : Math.floor(received / blockBytes) * 4);
    for (const column of ['t', 'position', 'euler']) {
      const width = column === 't' ? 1 : 3;
      assert.deepEqual([...reader.run[column].subarray(0, loaded * width)], [...full[column].subarray(0, loaded * width)], column);
    }
  }
  assert.equal(reader.finish(), reader.run);
});

// The page shows a streamed run's first frame before the rest is decoded:
// runsFromUrls calls onFirstFrames after the first block, and then gives the
// page a turn (a task it queued runs) before it decodes the rest, even when
// the rest has arrived (here: all of it at once). Node.js has no Worker: the
// page's own fetch reads the frames here.
test('a streamed run gives the page a turn after its first block, before the rest', async () => {
  const doc = makeTrajectory({ robots: 2, frames: 25 });
  const { header, bytes } = packedOf(doc);  // blocks of 4 frames
  const blockBytes = (bytes.length / 25) * 4;
  const saved = { fetch: globalThis.fetch, window: globalThis.window, location: globalThis.location };
  globalThis.window = {};
  globalThis.location = { href: 'http://site/', protocol: 'http:' };
  globalThis.fetch = async (url) => {
    if (String(url).endsWith('x.packed.json')) return new Response(JSON.stringify(header));
    return new Response(new ReadableStream({
      start(controller) {
        controller.enqueue(bytes.slice(0, blockBytes));
        controller.enqueue(bytes.slice(blockBytes));
        controller.close();
      },
    }));
  };
  try {
    let first = null;
    let loadedAtTurn = null;
    const { runs } = await runsFromUrls(['x.packed.json'], (runs) => {
      first = runs[0];
      setTimeout(() => { loadedAtTurn = first.loadedCount; }, 0);  // what the page would draw then
    });
    assert.equal(loadedAtTurn, 4, 'the reader decoded past the first block before the page had a turn');
    assert.equal(runs[0], first);
    assert.equal(runs[0].loadedCount, 25);
  } finally {
    Object.assign(globalThis, saved);
  }
});

test('a run with robot effects packs its forces, states and clipped flags, read back whole or streamed', () => {
  const doc = makeTrajectory({ robots: 3, frames: 30, effects: true });
  const full = runFromDocument(structuredClone(doc), 'x.json');
  assert.deepEqual([...full.effects.states.subarray(29 * 3, 30 * 3)], doc.frames.robot_states[29]);
  assert.deepEqual([...full.effects.forces.subarray((7 * 3 + 2) * 3, (7 * 3 + 2) * 3 + 3)], doc.frames.robot_forces[7][2].map(Math.fround));
  assert.ok(full.effects.clipped.some((v) => v === 1) && full.effects.clipped.some((v) => v === 0), 'the fixture clips some frames, not all');
  const { header, bytes } = packedOf(doc);
  const whole = runFromPacked(header, bytes, 'x.packed.json');
  for (const column of ['forces', 'states', 'clipped']) assert.deepEqual([...whole.effects[column]], [...full.effects[column]], column);

  // 7-byte pieces: the effect columns of a block are in as soon as its last byte is.
  const reader = new PackedRunReader(header, 'x.packed.json');
  const blockBytes = 4 * (8 + 4 * (3 + 4 + 3 * 3) + 12 * 3 + 2 * 3);
  for (let at = 0; at < bytes.length; at += 7) {
    const loaded = reader.push(bytes.subarray(at, at + 7));
    const received = Math.min(at + 7, bytes.length);
    assert.equal(loaded, received === bytes.length ? 30 : Math.floor(received / blockBytes) * 4);
    for (const [column, width] of [['forces', 9], ['states', 3], ['clipped', 3]]) {
      assert.deepEqual([...reader.run.effects[column].subarray(0, loaded * width)], [...full.effects[column].subarray(0, loaded * width)], column);
    }
  }
  reader.finish();

  // Without effects: no effect columns, and the frames keep the layout they had before effects.
  const plain = makeTrajectory({ robots: 3, frames: 30 });
  const packedPlain = packedOf(plain);
  assert.equal(packedPlain.header.frames.robot_effects, undefined);
  assert.equal(runFromPacked(packedPlain.header, packedPlain.bytes, 'y.packed.json').effects, null);
  assert.equal(runFromDocument(plain, 'y.json').effects, null);

  // A header that says effects but frames without them, and the other way round.
  const edited = (change, frames = bytes) => { const copy = structuredClone(header); change(copy); return () => runFromPacked(copy, frames, 'x.packed.json'); };
  assert.throws(edited((h) => { delete h.frames.robot_effects; }), /frames\.bytes is 3420, expected 2160 \(30 frames of 72 bytes\)/);
  assert.throws(edited((h) => { h.frames.robot_effects = 'yes'; }), /frames\.robot_effects is "yes", expected true or false/);
  assert.throws(edited((h) => { h.frames.block_frames = 6; }), /frames\.block_frames is 6, expected a multiple of 4/);
  assert.throws(edited((h) => { h.frames.bytes = 2160; }), /frames\.bytes is 2160, expected 3420 \(30 frames of 114 bytes\)/);
});

test('a run with gripper loads packs its grip forces and internal force, with effects too, read back whole or streamed', () => {
  // 3 robots and 30 frames in blocks of 4: the last block is short, and its one-byte columns come after every float.
  const doc = makeTrajectory({ robots: 3, frames: 30, effects: true, loads: true });
  const full = runFromDocument(structuredClone(doc), 'x.json');
  assert.deepEqual([...full.loads.forces.subarray((7 * 3 + 2) * 3, (7 * 3 + 2) * 3 + 3)], doc.frames.grip_forces[7][2].map(Math.fround));
  assert.deepEqual([...full.loads.internal], doc.frames.internal_force.map(Math.fround));
  assert.deepEqual(full.loads.summary, doc.summary.loads);
  const { header, bytes } = packedOf(doc);
  const whole = runFromPacked(header, bytes, 'x.packed.json');
  for (const column of ['forces', 'internal']) assert.deepEqual([...whole.loads[column]], [...full.loads[column]], column);
  for (const column of ['forces', 'states', 'clipped']) assert.deepEqual([...whole.effects[column]], [...full.effects[column]], column);
  assert.deepEqual([...whole.robots], [...full.robots]);
  const reader = new PackedRunReader(header, 'x.packed.json');
  for (let at = 0; at < bytes.length; at += 13) reader.push(bytes.subarray(at, at + 13));
  assert.deepEqual([...reader.finish().loads.internal], [...full.loads.internal]);

  // |F_i| per frame; the peak is the summary's.
  const magnitudes = gripForceMagnitudes(full, 1);
  doc.frames.grip_forces.forEach((row, k) => assert.ok(Math.abs(magnitudes[k] - Math.hypot(...row[1])) < 1e-6, `frame ${k}`));
  assert.equal(peakGripForce(full), Math.max(...doc.summary.loads.robots.map((r) => r.peak_grip_force)));

  // A file from before loads: no load columns, read as a run without loads; the header must agree with the frames.
  const old = makeTrajectory({ robots: 3, frames: 30 });
  assert.equal(runFromDocument(structuredClone(old), 'old.json').loads, null);
  const packedOld = packedOf(old);
  assert.equal(packedOld.header.frames.loads, undefined);
  assert.equal(runFromPacked(packedOld.header, packedOld.bytes, 'old.packed.json').loads, null);
  const edited = (change) => { const copy = structuredClone(header); change(copy); return () => runFromPacked(copy, bytes, 'x.packed.json'); };
  assert.throws(edited((h) => { delete h.frames.loads; }), /frames\.bytes is 4620, expected 3420 \(30 frames of 114 bytes\)/);
  assert.throws(edited((h) => { h.frames.loads = 1; }), /frames\.loads is 1, expected true or false/);
  assert.throws(edited((h) => { h.trajectory.summary.loads.grip_points.pop(); }), /trajectory\.summary\.loads\.grip_points is .*, expected a list of 3 \(one per robot\)/);
  const broken = structuredClone(doc);
  broken.frames.internal_force.pop();
  assert.throws(() => runFromDocument(broken, 'x.json'), /x\.json: frames\.internal_force has 29 entries, expected frames\.count = 30/);
});

test('a run with obstacles and a moving target: its clearance, contacts and r(t), packed or not; |e_o| to r(t)', () => {
  // 30 frames in blocks of 4, with loads and effects too: the new columns sit between the loads' and the one-byte ones.
  const doc = makeTrajectory({ robots: 3, frames: 30, effects: true, loads: true, obstacles: true, reference: true });
  const full = runFromDocument(structuredClone(doc), 'x.json');
  assert.deepEqual(full.target, doc.reference.waypoints.at(-1).position, 'the target is the last waypoint');
  assert.deepEqual([...full.obstacles.clearance], doc.frames.clearance.map(Math.fround));
  assert.equal(full.obstacles.safetyClearance, 0.25);
  // The contacts, frame by frame: frames 10 to 13 (fixture) hold one each.
  assert.deepEqual([...full.obstacles.contactStart.subarray(9, 16)], [0, 0, 1, 2, 3, 4, 4]);
  assert.deepEqual(full.obstacles.contacts[2], { frame: 12, obstacle: 0, part: 'payload', point: doc.frames.contacts[12][0].point });
  // |e_o| to r(t), not to the target.
  doc.frames.payload_position.forEach((p, k) => {
    const expected = Math.hypot(...p.map((v, j) => v - doc.frames.reference_position[k][j]));
    assert.ok(Math.abs(full.errorNorm[k] - expected) < 1e-6, `|e_o| at frame ${k}`);
  });
  const { header, bytes } = packedOf(doc);
  const reader = new PackedRunReader(header, 'x.packed.json');
  for (let at = 0; at < bytes.length; at += 13) reader.push(bytes.subarray(at, at + 13));
  const packed = reader.finish();
  for (const column of ['clearance', 'contactStart']) assert.deepEqual([...packed.obstacles[column]], [...full.obstacles[column]], column);
  assert.deepEqual(packed.obstacles.contacts, full.obstacles.contacts);
  assert.deepEqual([...packed.referencePosition], [...full.referencePosition]);
  assert.deepEqual([...packed.errorNorm], [...full.errorNorm]);
  assert.deepEqual([...packed.effects.clipped], [...full.effects.clipped]);

  // Bad input names the field.
  const broken = (change) => { const copy = structuredClone(doc); change(copy); return () => runFromDocument(copy, 'x.json'); };
  assert.throws(broken((d) => { d.frames.contacts[11][0].obstacle = 1; }), /x\.json: frames\.contacts\[11\]\[0\]\.obstacle is 1, expected an index into geometry\.obstacles \(0 to 0\)/);
  assert.throws(broken((d) => { d.frames.contacts[11][0].part = 3; }), /frames\.contacts\[11\]\[0\]\.part is 3, expected "payload" or a robot index \(0 to 2\)/);
  assert.throws(broken((d) => { d.frames.clearance.pop(); }), /frames\.clearance has 29 entries, expected frames\.count = 30/);
  assert.throws(broken((d) => { d.geometry.obstacles[0].type = 'cone'; }), /geometry\.obstacles\[0\]\.type is "cone", expected "box"/);
  assert.throws(broken((d) => { d.frames.reference_position[3] = [1, 2]; }), /frames\.reference_position\[3\] should be a list of 3 numbers/);
  const edited = (change) => { const copy = structuredClone(header); change(copy); return () => runFromPacked(copy, bytes, 'x.packed.json'); };
  assert.throws(edited((h) => { delete h.frames.reference; }), /frames\.reference is missing, expected true/);
  assert.throws(edited((h) => { h.frames.contacts[1].frame = 5; }), /frames\.contacts\[1\]\.frame is 5, expected a frame index, in order/);

  // The short impact between frames 27 and 28 (fixture): in frames.contacts_between, not in the contacts
  // (those of the loads); a frame shows its own contacts or, where none, those between.
  const impact = 27;
  assert.deepEqual(doc.frames.contacts[impact], []);
  for (const run of [full, packed]) {
    assert.deepEqual([...run.obstacles.between.contactStart.subarray(26, 30)], [0, 0, 1, 1]);
    assert.deepEqual(run.obstacles.between.contacts, [{ frame: impact, obstacle: 0, part: 'payload', point: doc.frames.contacts_between[impact][0].point }]);
    assert.equal(run.obstacles.contactStart[impact + 1] - run.obstacles.contactStart[impact], 0, 'no own contact at the impact');
    assert.deepEqual(run.obstacles.shown.contacts, [...run.obstacles.contacts, ...run.obstacles.between.contacts]);
    assert.deepEqual([...run.obstacles.shown.contactStart.subarray(9, 16)], [0, 0, 1, 2, 3, 4, 4]);
    assert.deepEqual([...run.obstacles.shown.contactStart.subarray(26, 30)], [4, 4, 5, 5]);
  }
  // A frame with contacts of its own shows only those.
  const both = structuredClone(doc);
  both.frames.contacts_between[11] = [{ ...doc.frames.contacts[11][0], point: [9, 9, 9] }];
  const shownAt11 = runFromDocument(both, 'x.json').obstacles.shown;
  assert.deepEqual(shownAt11.contacts.slice(shownAt11.contactStart[11], shownAt11.contactStart[12]).map((c) => c.point), [doc.frames.contacts[11][0].point]);
  // Files written before it, and packed before it: none between frames; the contacts shown are their own.
  const old = structuredClone(doc);
  delete old.frames.contacts_between;
  const packedOld = packedOf(old);
  assert.equal(packedOld.header.frames.contacts_between, undefined);
  for (const run of [runFromDocument(old, 'old.json'), runFromPacked(packedOld.header, packedOld.bytes, 'old.packed.json')]) {
    assert.deepEqual(run.obstacles.between.contacts, []);
    assert.equal(run.obstacles.between.contactStart.length, 31);
    assert.deepEqual(run.obstacles.shown.contacts, run.obstacles.contacts);
    assert.deepEqual([...run.obstacles.shown.contactStart], [...run.obstacles.contactStart]);
  }
  // Bad ones name their key.
  assert.throws(broken((d) => { d.frames.contacts_between[impact][0].part = 3; }), /x\.json: frames\.contacts_between\[27\]\[0\]\.part is 3, expected "payload" or a robot index \(0 to 2\)/);
  assert.throws(broken((d) => { d.frames.contacts_between.pop(); }), /frames\.contacts_between is .*, expected a list of frames\.count = 30 lists/);
  assert.throws(broken((d) => { d.frames.contacts_between[3] = 1; }), /frames\.contacts_between\[3\] is 1, expected a list/);
  assert.throws(edited((h) => { h.frames.contacts_between = {}; }), /frames\.contacts_between is .*, expected a list/);
  assert.throws(edited((h) => { h.frames.contacts_between[0].frame = 30; }), /frames\.contacts_between\[0\]\.frame is 30, expected a frame index, in order/);
  // Without them: no columns, nulls.
  const plain = runFromDocument(makeTrajectory({ robots: 3, frames: 30 }), 'plain.json');
  assert.equal(plain.obstacles, null);
  const plainPacked = packedOf(makeTrajectory({ robots: 3, frames: 30 }));
  plainPacked.header.frames.contacts_between = [];
  assert.throws(() => runFromPacked(plainPacked.header, plainPacked.bytes, 'plain.packed.json'), /frames\.contacts_between is .*, expected none \(the trajectory has no obstacles\)/);
  assert.equal(plain.reference, null);
  assert.equal(plain.referencePosition, null);
});

test('grip arrows: 1, 2 or 5 × 10^k newtons per metre, the peak drawn at most peak_length × the team radius; loads coloured along the scale', () => {
  const perMetre = (peak, radius) => gripNewtonsPerMetre(peak, radius);
  const longest = (peak, radius) => peak / perMetre(peak, radius) / (LOOK.grip.peak_length * radius);
  for (const [peak, radius] of [[1.7, 1.1], [0.03, 0.6], [250, 4], [1, 1 / LOOK.grip.peak_length]]) {
    const scale = perMetre(peak, radius);
    assert.match(scale.toExponential(), /^[125]e[-+]\d+$/, `${peak} N, ${radius} m: ${scale}`);
    assert.ok(longest(peak, radius) <= 1 + 1e-12 && longest(peak, radius) > 0.4, `${peak} N: longest ${longest(peak, radius)}`);
  }
  assert.equal(perMetre(1, 1 / LOOK.grip.peak_length), 1, 'a scale that fits exactly is kept');
  assert.equal(perMetre(0, 1), 1);
  const rgb = (hex) => [1, 3, 5].map((i) => parseInt(hex.slice(i, i + 2), 16) / 255);
  const stops = LOOK.grip.load_colors;
  assert.deepEqual(loadColour(0), rgb(stops[0]));
  assert.deepEqual(loadColour(1).map((v) => Math.round(v * 255)), rgb(stops[stops.length - 1]).map((v) => Math.round(v * 255)));
  assert.deepEqual(loadColour(-1), loadColour(0));
  const middle = loadColour(0.5 / (stops.length - 1));
  middle.forEach((v, c) => assert.ok(Math.abs(v - (rgb(stops[0])[c] + rgb(stops[1])[c]) / 2) < 1e-12));
});

test('a robot\'s thrust in its own frame stays within its limits; faults are marked where they acted', () => {
  const doc = makeTrajectory({ robots: 3, frames: 40, effects: true });
  const run = runFromDocument(doc, 'x.json');
  assert.deepEqual(thrustLimit(run), FIXTURE_THRUST_LIMIT);
  // The fixture clips f_B to the limit and writes f_W with 6 decimals; float32 adds ~1e-7.
  const tolerance = 1e-5;
  let reachedLimit = false;
  for (let i = 0; i < 3; i++) {
    const columns = robotFrameThrust(run, i);
    for (let k = 0; k < run.count; k++) {
      for (let j = 0; j < 3; j++) {
        const value = columns[j][k];
        assert.ok(Math.abs(value) <= FIXTURE_THRUST_LIMIT[j] + tolerance, `robot ${i} frame ${k} f_${'xyz'[j]} = ${value}`);
        if (run.effects.clipped[k * 3 + i] === 1 && Math.abs(Math.abs(value) - FIXTURE_THRUST_LIMIT[j]) < tolerance) reachedLimit = true;
      }
    }
  }
  assert.ok(reachedLimit, 'no clipped frame is at its limit');
  // Robot 1 is turned a quarter turn about z in the payload: its own x is the payload's y.
  const turned = { ...run, count: 1, orientation: Float32Array.of(0, 0, 0, 1),
    effects: { forces: Float32Array.of(0, 0, 0, 0.3, -0.2, 0.1, 0, 0, 0) } };
  const f = robotFrameThrust(turned, 1).map((column) => column[0]);
  assertClose(f, [-0.2, -0.3, 0.1], 1e-7, 'f_B of the turned robot');

  const middle = doc.frames.t[20];
  assert.deepEqual(faultMarks(run), [{ robot: 0, mode: 'off', time: middle }]);
  assert.deepEqual([...run.effects.states.subarray(19 * 3, 21 * 3)], [0, 0, 0, 1, 0, 0]);
  // A fault asked for after the run's end never acted: nothing to mark.
  run.summary.effects.faults.push({ robot: 2, mode: 'stuck', time: 99, acted_at: null });
  assert.equal(faultMarks(run).length, 1);
  assert.deepEqual(faultMarks(runFromDocument(makeTrajectory({ frames: 5 }), 'y.json')), []);
});

function assertClose(actual, expected, tolerance, what) {
  actual.forEach((value, i) => assert.ok(Math.abs(value - expected[i]) <= tolerance, `${what}[${i}]: ${value} vs ${expected[i]}`));
}

test('a packed run whose header and frames disagree is refused, naming the file and the field', () => {
  const doc = makeTrajectory({ robots: 2, frames: 25 });
  const { header, bytes } = packedOf(doc);
  assert.throws(() => runFromPacked(header, bytes.subarray(0, bytes.length - 4), 'x.packed.json'),
    /x\.packed\.json: the frames hold 1496 bytes, expected frames\.bytes = 1500/);
  assert.throws(() => runFromPacked(header, new Uint8Array(bytes.length + 1), 'x.packed.json'),
    /x\.packed\.json: the frames hold more than the 1500 bytes that frames\.bytes gives/);
  const edited = (change) => { const copy = structuredClone(header); change(copy); return () => runFromPacked(copy, bytes, 'x.packed.json'); };
  assert.throws(edited((h) => { h.frames.bytes = 1000; }), /frames\.bytes is 1000, expected 1500 \(25 frames of 60 bytes\)/);
  assert.throws(edited((h) => { h.frames.block_frames = 3; }), /frames\.block_frames is 3, expected an even number/);
  assert.throws(edited((h) => { delete h.frames.payload_position_range; }), /frames\.payload_position_range is missing/);
  assert.throws(edited((h) => { h.format = 'cotransport.packed-trajectory/1'; }), /expected "cotransport\.packed-trajectory\/2"/);
  assert.throws(edited((h) => { delete h.trajectory.summary; }), /x\.packed\.json: trajectory\.summary is missing/);
  // Time must increase across a block's boundary too (frame 4 starts the second block).
  const late = structuredClone(doc);
  late.frames.t[4] = late.frames.t[3];
  const packedLate = packedOf(late);
  assert.throws(() => runFromPacked(packedLate.header, packedLate.bytes, 'x.packed.json'), /frames\.t is not increasing at frame 4/);
  // A header alone, opened as if it were a trajectory file, says where its frames are.
  assert.throws(() => runFromDocument(header, 'x.packed.json'), /x\.packed\.json: is the header of a packed run, whose frames are in "x\.packed\.bin"/);
});

test('bad documents are refused with the file, the field and the value', () => {
  const cases = [
    ['{', /a\.json: not valid JSON/],
    ['[1, 2]', /a\.json: not a cotransport trajectory \(expected a JSON object/],
    [JSON.stringify({ format: 'cotransport.scenario/1' }), /"format" is "cotransport\.scenario\/1", expected "cotransport\.trajectory\/1"/],
    [JSON.stringify({ format: 'cotransport.trajectory/3' }), /format is "cotransport\.trajectory\/3"; this viewer reads "cotransport\.trajectory\/1" only/],
  ];
  for (const [text, expected] of cases) assert.throws(() => parseRunText(text, 'a.json'), expected);

  const edit = (change) => { const doc = makeTrajectory({ frames: 5 }); change(doc); return () => runFromDocument(doc, 'a.json'); };
  assert.throws(edit((d) => { d.frames.t[3] = d.frames.t[2]; }), /frames\.t is not increasing at frame 3/);
  assert.throws(edit((d) => { d.frames.robot_positions[2].pop(); }), /frames\.robot_positions\[2\] should be a list of 4 entries \(one per robot\)/);
  assert.throws(edit((d) => { d.frames.payload_orientation[1][3] = 'one'; }), /frames\.payload_orientation\[1\]\[3\] is "one", expected a number/);
  assert.throws(edit((d) => { d.geometry.payload_parts[0].type = 'cone'; }), /geometry\.payload_parts\[0\]\.type is "cone"/);
  assert.throws(edit((d) => { d.geometry.payload_parts[1].triangles[0] = [0, 1, 9]; }), /triangles\[0\] is \[0,1,9\]: indices must be integers in \[0, 5\)/);
  assert.throws(edit((d) => { delete d.summary; }), /a\.json: summary is missing, expected an object/);
});

test('a packed run carries its video\'s schedule; a bad one is refused naming the field', () => {
  const { header: packed, bytes } = packedOf(makeTrajectory({ frames: 5 }));
  const read = () => runFromPacked(packed, bytes, 'x.packed.json');
  delete packed.video_schedule;
  assert.equal(read().videoSchedule, null);
  packed.video_schedule = null;
  assert.equal(read().videoSchedule, null);
  packed.video_schedule = SCHEDULE_JSON;
  assert.deepEqual(read().videoSchedule, SCHEDULE);
  assert.equal(runFromDocument(makeTrajectory({ frames: 5 }), 'x.json').videoSchedule, null);

  const cases = [
    [{ fps: 0 }, /x\.packed\.json: video_schedule\.fps is 0, expected a whole number ≥ 1/],
    [{ frames: 2.5 }, /video_schedule\.frames is 2\.5, expected a whole number ≥ 1/],
    [{ file: 7 }, /video_schedule\.file is 7, expected a string/],
    [{ last_time: 0 }, /video_schedule\.last_time is 0, expected more than first_time = 0/],
  ];
  for (const [change, expected] of cases) {
    packed.video_schedule = { ...SCHEDULE_JSON, ...change };
    assert.throws(read, expected);
  }
});

test('Euler angles follow R = Rz(ψ)·Ry(θ)·Rx(φ), and roll and yaw are unwrapped across ±π', () => {
  const [roll, pitch, yaw] = [0.3, -0.2, 2.5];
  const half = (a) => [Math.cos(a / 2), Math.sin(a / 2)];
  const [cr, sr] = half(roll), [cp, sp] = half(pitch), [cy, sy] = half(yaw);
  const q = [sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy];
  const out = new Float64Array(3);
  eulerFromQuaternion(q, 0, out, 0);
  [roll, pitch, yaw].forEach((v, i) => assert.ok(Math.abs(out[i] - v) < 1e-12, `angle ${i}: ${out[i]}`));

  // Yaw turning steadily past π stays continuous.
  const doc = makeTrajectory({ frames: 3 });
  doc.frames.payload_orientation = [3.0, 3.1, 3.2].map((a) => [0, 0, Math.sin(a / 2), Math.cos(a / 2)]);
  const run = runFromDocument(doc, 'a.json');
  assert.ok(Math.abs(run.euler[8] - 3.2) < 1e-6, `yaw at frame 2: ${run.euler[8]}`);
});

test('time lookup: the frame at or before the time, and how far to the next', () => {
  const t = Float64Array.from([0, 0.5, 1.0, 1.25]);
  const cursor = makeFrameCursor();
  assert.deepEqual({ ...locateFrame(t, 0.75, cursor) }, { index: 1, next: 2, alpha: 0.5 });
  assert.deepEqual({ ...locateFrame(t, 1.0, cursor) }, { index: 2, next: 3, alpha: 0 });
  assert.deepEqual({ ...locateFrame(t, -1, cursor) }, { index: 0, next: 0, alpha: 0 });
  assert.deepEqual({ ...locateFrame(t, 9, cursor) }, { index: 3, next: 3, alpha: 0 });
  assert.equal(frameIndexAt(t, 1.2), 2);
});

test('the play clock advances by wall time × speed, loops or stops at the end', () => {
  const clock = new PlayClock(10);
  assert.equal(clock.advance(1), false);  // paused
  clock.toggle();
  clock.speed = 2;
  clock.advance(1.5);
  assert.equal(clock.time, 3);
  clock.advance(4);
  assert.equal(clock.time, 1);  // looped: 11 → 1
  clock.loop = false;
  clock.advance(10);
  assert.equal(clock.time, 10);
  assert.equal(clock.playing, false);
  clock.toggle();  // playing again from the end starts over
  assert.equal(clock.time, 0);
});

test('a video frame shows the nearest simulated time, from the middle of its time on screen', () => {
  assert.equal(videoFrameAt(SCHEDULE, 7), 7);
  assert.equal(videoFrameAt(SCHEDULE, 7.49), 7);
  assert.equal(videoFrameAt(SCHEDULE, 7.51), 8);
  assert.equal(videoFrameAt(SCHEDULE, -3), 0);
  assert.equal(videoFrameAt(SCHEDULE, 99), 20);
  assert.equal(videoTimeOfFrame(SCHEDULE, 7), 0.75);
  assert.equal(videoTimeAt(SCHEDULE, 7), 0.75);
  assert.ok(Math.abs(videoTimeAt(SCHEDULE, 7.25) - 0.775) < 1e-12);
  // 10 simulated seconds per video second: a clock at 1× needs 0.1×, at 30× 3×.
  assert.equal(playbackRateFor(SCHEDULE, 1), 0.1);
  assert.equal(playbackRateFor(SCHEDULE, 30), 3);
  assert.equal(videoFrameAt({ ...SCHEDULE, frames: 1, lastTime: 0 }, 5), 0);
});

// What VideoFollower uses of a <video> element.
function fakeVideo() {
  return {
    currentTime: 0, paused: true, playbackRate: 1, plays: 0,
    play() { this.paused = false; this.plays++; return Promise.resolve(); },
    pause() { this.paused = true; },
  };
}

test('the video follows the clock: paused on the frame, playing along, seeked back when it drifts', () => {
  const video = fakeVideo();
  const follower = new VideoFollower(video, SCHEDULE);
  follower.follow(7.2, false, 1);
  assert.equal(video.currentTime, 0.75);
  assert.equal(video.paused, true);

  follower.follow(7.2, true, 1);
  assert.equal(video.paused, false);
  assert.equal(video.playbackRate, 0.1);
  assert.equal(video.currentTime, 0.75, 'within two frames of 0.77: no seek');
  video.currentTime = 0.9;  // 0.9 frames ahead of 0.81: within the two allowed
  follower.follow(7.6, true, 1);
  assert.equal(video.currentTime, 0.9);
  video.currentTime = 1.2;  // 3.5 frames ahead of 0.85: seeked back onto the clock
  follower.follow(8, true, 1);
  assert.equal(video.currentTime, 0.85);
  follower.follow(8.1, true, 1);
  assert.equal(video.plays, 1, 'play() once, not every frame');

  follower.follow(8.3, false, 1);  // paused: on the middle of frame 8
  assert.equal(video.paused, true);
  assert.equal(video.currentTime, 0.85);

  // 0.25× needs 0.025×, slower than browsers play: the video steps frame by frame.
  follower.follow(12.4, true, 0.25);
  assert.equal(video.paused, true);
  assert.equal(video.currentTime, 1.25);
  // Past the last frame the clock runs on alone, the video on its last frame.
  follower.follow(20, true, 1);
  assert.equal(video.paused, true);
  assert.equal(video.currentTime, 2.05);
});

test('the test server answers range requests, as a <video> needs', async () => {
  assert.deepEqual(parseRange('bytes=0-', 100), [0, 99]);
  assert.deepEqual(parseRange('bytes=10-19', 100), [10, 19]);
  assert.deepEqual(parseRange('bytes=-5', 100), [95, 99]);
  assert.equal(parseRange('bytes=100-', 100), 'unsatisfiable');
  assert.equal(parseRange(undefined, 100), null);

  const folder = mkdtempSync(join(tmpdir(), 'cotransport-server-'));
  const server = await serveFolder(folder);
  try {
    writeFileSync(join(folder, 'a.bin'), Buffer.from('0123456789'));
    const part = await fetch(server.url + 'a.bin', { headers: { Range: 'bytes=2-4' } });
    assert.equal(part.status, 206);
    assert.equal(part.headers.get('content-range'), 'bytes 2-4/10');
    assert.equal(await part.text(), '234');
    const whole = await fetch(server.url + 'a.bin');
    assert.equal(whole.status, 200);
    assert.equal(whole.headers.get('accept-ranges'), 'bytes');
    assert.equal((await fetch(server.url + '..%2F..%2Fetc%2Fpasswd')).status, 404);
    assert.equal((await fetch(server.url + 'a.bin', { headers: { Range: 'bytes=20-' } })).status, 416);
  } finally {
    await server.close();
    rmSync(folder, { recursive: true, force: true });
  }
});

test('a browser test that cannot run skips (exit 77), but fails where COTRANSPORT_REQUIRE_ALL_TESTS is set', () => {
  const browserModule = new URL('./browser.mjs', import.meta.url).href;
  const skip = (required) => spawnSync(process.execPath,
    ['--input-type=module', '-e', `import { skipTest } from ${JSON.stringify(browserModule)}; skipTest('made up');`],
    { env: { ...process.env, COTRANSPORT_REQUIRE_ALL_TESTS: required }, encoding: 'utf8' });
  for (const required of ['', '0']) {
    const result = skip(required);
    assert.equal(result.status, 77, result.stderr);
    assert.match(result.stdout, /SKIP: made up/);
  }
  const result = skip('1');
  assert.equal(result.status, 1);
  assert.match(result.stderr, /FAIL: made up \(COTRANSPORT_REQUIRE_ALL_TESTS is set/);
});
