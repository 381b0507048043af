// A large team's envelope across robots (web/src/robot_envelope.js), in
// Node.js: the threshold on both sides (12 robots one plot each, 13 an
// envelope), and the least, median and greatest at each frame against a plain
// sort, for an odd and an even number of robots.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { ENVELOPE_ABOVE, acrossRobots, showsEnvelopes } from '../../web/src/robot_envelope.js';

test('envelopes beyond 12 robots, one plot per robot up to 12', () => {
  assert.equal(ENVELOPE_ABOVE, 12);
  assert.equal(showsEnvelopes(12), false);
  assert.equal(showsEnvelopes(13), true);
  assert.equal(showsEnvelopes(1000), true);
});

for (const robots of [13, 14]) {
  test(`least, median and greatest of ${robots} robots at each frame`, () => {
    const frames = 50;
    // Made up, with ties and negative values; float32-exact (multiples of 1/8), so equality is exact.
    const value = (i, k) => Math.round(8 * 3 * Math.sin(1.7 * i + 0.3 * k)) / 8;
    const columns = Array.from({ length: robots }, (_, i) => Float32Array.from({ length: frames }, (_, k) => value(i, k)));
    const { min, median, max } = acrossRobots(robots, frames, (i) => columns[i]);
    for (let k = 0; k < frames; k++) {
      const sorted = columns.map((column) => column[k]).sort((a, b) => a - b);
      const middle = robots % 2 === 1 ? sorted[(robots - 1) / 2] : (sorted[robots / 2 - 1] + sorted[robots / 2]) / 2;
      assert.equal(min[k], sorted[0], `frame ${k}`);
      assert.equal(max[k], sorted[robots - 1], `frame ${k}`);
      assert.equal(median[k], middle, `frame ${k}`);
    }
  });
}
