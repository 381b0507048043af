// web/src/cpu_canvas.js in Node.js, on a stand-in for the browser's canvas:
// while make() runs, 2D contexts are asked for CPU-backed and others as
// asked; afterwards, and after make() throws, getContext is the browser's own.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { withCpuCanvases } from '../../web/src/cpu_canvas.js';

class FakeCanvas {
  getContext(type, options) {
    return { type, options };
  }
}
globalThis.HTMLCanvasElement = FakeCanvas;
const native = FakeCanvas.prototype.getContext;

test('2D contexts made inside are CPU-backed, keeping the options asked for; WebGL ones are left alone', () => {
  const made = withCpuCanvases(() => [new FakeCanvas().getContext('2d'), new FakeCanvas().getContext('2d', { alpha: false }),
    new FakeCanvas().getContext('webgl2', { antialias: true })]);
  assert.deepEqual(made, [{ type: '2d', options: { willReadFrequently: true } },
    { type: '2d', options: { alpha: false, willReadFrequently: true } }, { type: 'webgl2', options: { antialias: true } }]);
  assert.equal(FakeCanvas.prototype.getContext, native);
  assert.deepEqual(new FakeCanvas().getContext('2d'), { type: '2d', options: undefined });
});

test('the browser\'s getContext is back after make() throws', () => {
  assert.throws(() => withCpuCanvases(() => {
    throw new Error('no chart');
  }), /no chart/);
  assert.equal(FakeCanvas.prototype.getContext, native);
});
