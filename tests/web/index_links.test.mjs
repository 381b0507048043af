// The index page's file links stay inside the site's folder, whatever the
// names in the run list (the reliability probe's `javascript:` link).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { fileHref } from '../../web/src/index_page.js';

test('file links are relative, percent-encoded paths inside the folder', () => {
  const base = 'http://localhost:8000/out/index.html';
  for (const name of [
    "javascript:document.body.setAttribute('data-pwned','9').trajectory.json",
    '//evil.example/x.mp4',
    '../../etc/passwd',
    '/etc/passwd',
    'a b#c?.mp4',
    'paper-2.trajectory.json',
  ]) {
    const href = fileHref(name);
    const url = new URL(href, base);
    assert.equal(url.origin, 'http://localhost:8000', href);
    assert.equal(url.protocol, 'http:', href);
    assert.ok(url.pathname.startsWith('/out/'), href);
    assert.equal(url.pathname.slice('/out/'.length).includes('/'), false, href);
    assert.equal(decodeURIComponent(url.pathname.slice('/out/'.length)), name);
    assert.equal(url.search + url.hash, '', href);
  }
});
