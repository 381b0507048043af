// Charts on CPU-backed canvases. uPlot asks its canvas for a plain 2D
// context, which Chromium backs with the GPU; where the GPU is a software
// one (SwiftShader or llvmpipe: headless servers, CI, machines without a
// GPU) each chart's lines then cost the GPU process tens of milliseconds to
// draw, and a page of 14 charts waits most of a second on it. A 2D context
// asked for with `willReadFrequently` is drawn by the CPU instead, which
// draws a line chart's few thousand segments in a millisecond or two and
// costs a GPU nothing but one upload. (Measured in docs/benchmarks.md.)

// Calls make() with every 2D context created meanwhile CPU-backed; returns what it returns.
export function withCpuCanvases(make) {
  const prototype = HTMLCanvasElement.prototype;
  const native = prototype.getContext;
  prototype.getContext = function getContext(type, options) {
    return native.call(this, type, type === '2d' ? { ...options, willReadFrequently: true } : options);
  };
  try {
    return make();
  } finally {
    prototype.getContext = native;
  }
}
