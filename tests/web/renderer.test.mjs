// Which renderers the viewer takes for software (web/src/renderer.js), in
// Node.js: those draw without multisampling. The names are what Chromium,
// Firefox (Mesa) and Windows report.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { isSoftwareRenderer } from '../../web/src/renderer.js';

test('software renderers by name', () => {
  for (const name of ['ANGLE (Google, Vulkan 1.3.0 (SwiftShader Device (Subzero) (0x0000C0DE)), SwiftShader driver)',
    'Google SwiftShader', 'llvmpipe (LLVM 15.0.6, 256 bits)', 'softpipe', 'ANGLE (Microsoft, Microsoft Basic Render Driver Direct3D11 vs_5_0 ps_5_0)']) {
    assert.equal(isSoftwareRenderer(name), true, name);
  }
});

test('GPUs by name', () => {
  for (const name of ['ANGLE (NVIDIA, NVIDIA GeForce RTX 3060 (0x00002503) Direct3D11 vs_5_0 ps_5_0, D3D11)',
    'Mesa Intel(R) UHD Graphics 620 (KBL GT2)', 'Apple M1', 'AMD Radeon Pro 5500M OpenGL Engine', 'WebKit WebGL']) {
    assert.equal(isSoftwareRenderer(name), false, name);
  }
});
