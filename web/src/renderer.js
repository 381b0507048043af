// The scene's WebGL renderer, multisampled (antialias) only where a GPU
// draws. A software renderer (SwiftShader, which headless Chromium and
// browsers without a usable GPU fall back to) pays for the 4× multisampled
// buffer at every frame and every resize: its allocation was 87 ms of a
// 226 ms first frame of a bare three.js page here, and the 4-robot paper-2
// run plays 15-35 % faster without it (docs/benchmarks.md, "Playback at
// team scale").

import * as THREE from 'three';

// What the renderer's name says about it: true for the software renderers
// browsers fall back to.
export function isSoftwareRenderer(name) {
  return /swiftshader|llvmpipe|softpipe|software|basic render driver/i.test(name);
}

// The name the driver gives its renderer (the unmasked one where the browser tells it).
function rendererName(gl) {
  const info = gl.getExtension('WEBGL_debug_renderer_info');
  return String(gl.getParameter(info ? info.UNMASKED_RENDERER_WEBGL : gl.RENDERER));
}

const ATTRIBUTES = { alpha: false, depth: true, stencil: false, premultipliedAlpha: true, preserveDrawingBuffer: false };

// A renderer on `canvas`, or, where a GPU draws and a multisampled context
// is wanted, on a fresh copy of it put in its place (a canvas keeps the
// first context made on it): the renderer's domElement is the canvas in the
// page. Throws, as three.js does, when there is no WebGL 2.
export function createRenderer(canvas) {
  const plain = canvas.getContext('webgl2', { ...ATTRIBUTES, antialias: false });
  if (!plain) throw new Error('Error creating WebGL context.');  // three.js's words where it makes the context
  if (isSoftwareRenderer(rendererName(plain))) return new THREE.WebGLRenderer({ canvas, context: plain });
  plain.getExtension('WEBGL_lose_context')?.loseContext();
  const fresh = canvas.cloneNode(false);
  canvas.replaceWith(fresh);
  return new THREE.WebGLRenderer({ canvas: fresh, antialias: true });
}
