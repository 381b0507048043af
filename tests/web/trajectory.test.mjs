// Unit tests of the viewer's pure modules (no browser): reading trajectory
// and packed documents, time lookup and the play clock; and the test
// server's range requests.
//
//   node --test tests/web/trajectory.test.mjs

import { test } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { parseRunText, runFromDocument, eulerFromQuaternion, PACKED_FORMAT } from '../../web/src/trajectory.js';
import { locateFrame, makeFrameCursor, frameIndexAt, PlayClock } from '../../web/src/playback.js';
import { makeTrajectory } from './fixture.mjs';
import { parseRange, serveFolder } from './static_server.mjs';

const base64Of = (typed) => Buffer.from(typed.buffer, typed.byteOffset, typed.byteLength).toString('base64');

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

test('the packed form reads back to the same run', () => {
  const doc = makeTrajectory({ robots: 2, frames: 25 });
  const full = runFromDocument(structuredClone(doc), 'x.json');
  const { frames, ...facts } = doc;
  const packed = {
    format: PACKED_FORMAT,
    trajectory: facts,
    frames: {
      count: frames.count,
      t: base64Of(Float64Array.from(frames.t)),
      payload_position: base64Of(Float32Array.from(frames.payload_position.flat())),
      payload_orientation: base64Of(Float32Array.from(frames.payload_orientation.flat())),
      robot_positions: base64Of(Float32Array.from(frames.robot_positions.flat(2))),
    },
  };
  const run = runFromDocument(packed, 'x.packed.json');
  for (const column of ['t', 'position', 'orientation', 'robots', 'euler', 'errorNorm']) {
    assert.deepEqual([...run[column]], [...full[column]], column);
  }
  packed.frames.robot_positions = base64Of(new Float32Array(3));
  assert.throws(() => runFromDocument(packed, 'x.packed.json'),
    /x\.packed\.json: frames\.robot_positions holds 12 bytes, expected 600/);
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
