// A small static file server for the browser tests and the benchmark:
// 127.0.0.1 only, GET and HEAD, and HTTP range requests (a <video> seeks
// with `Range: bytes=a-b`, and some browsers refuse to play without them).
// A test can hold a file back after its first bytes (hold), to see what a
// page does with part of a file.

import { createServer } from 'node:http';
import { createReadStream, promises as fs } from 'node:fs';
import { basename, extname, join, normalize, sep } from 'node:path';

const TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json',
  '.mp4': 'video/mp4',
  '.webm': 'video/webm',
  '.png': 'image/png',
};

// Serves `root` on 127.0.0.1 at a free port; resolves to { url, hold(), close() }.
// hold(name, bytes) makes the next whole-file GET of the file `name` stop
// after its first `bytes` bytes until the returned release() is called.
export async function serveFolder(root) {
  const holds = new Map();
  const server = createServer((request, response) => {
    handle(root, request, response, holds).catch((error) => {
      if (!response.headersSent) response.writeHead(500, { 'Content-Type': 'text/plain' });
      response.end(String(error.message));
    });
  });
  await new Promise((resolve, reject) => {
    server.once('error', reject);
    server.listen(0, '127.0.0.1', resolve);
  });
  const { port } = server.address();
  return {
    url: `http://127.0.0.1:${port}/`,
    hold: (name, bytes) => {
      let release;
      const released = new Promise((resolve) => { release = resolve; });
      holds.set(name, { bytes, released });
      return release;
    },
    close: () => new Promise((resolve) => { server.closeAllConnections(); server.close(resolve); }),
  };
}

async function handle(root, request, response, holds) {
  if (request.method !== 'GET' && request.method !== 'HEAD') {
    response.writeHead(405, { Allow: 'GET, HEAD' });
    response.end();
    return;
  }
  const path = resolveInside(root, new URL(request.url, 'http://127.0.0.1').pathname);
  const stat = path && (await fs.stat(path).catch(() => null));
  if (!stat || !stat.isFile()) {
    response.writeHead(404, { 'Content-Type': 'text/plain' });
    response.end('not found');
    return;
  }
  const headers = {
    'Content-Type': TYPES[extname(path)] ?? 'application/octet-stream',
    'Accept-Ranges': 'bytes',
    'Cache-Control': 'no-store',
  };
  const range = parseRange(request.headers.range, stat.size);
  if (range === 'unsatisfiable') {
    response.writeHead(416, { ...headers, 'Content-Range': `bytes */${stat.size}` });
    response.end();
    return;
  }
  let [start, end] = range ?? [0, stat.size - 1];
  const status = range ? 206 : 200;
  if (range) headers['Content-Range'] = `bytes ${start}-${end}/${stat.size}`;
  headers['Content-Length'] = String(stat.size === 0 ? 0 : end - start + 1);
  response.writeHead(status, headers);
  if (request.method === 'HEAD' || stat.size === 0) {
    response.end();
    return;
  }
  const hold = range ? undefined : holds.get(basename(path));
  if (hold && hold.bytes <= end) {
    holds.delete(basename(path));
    await pipeBytes(path, start, hold.bytes - 1, response, { end: false });
    await hold.released;
    start = hold.bytes;
  }
  createReadStream(path, { start, end }).pipe(response);
}

function pipeBytes(path, start, end, response, options) {
  return new Promise((resolve, reject) => {
    const stream = createReadStream(path, { start, end });
    stream.once('end', resolve).once('error', reject);
    stream.pipe(response, options);
  });
}

// The file under `root` for a URL path, or null if the path would leave `root`.
function resolveInside(root, urlPath) {
  let decoded;
  try {
    decoded = decodeURIComponent(urlPath);
  } catch {
    return null;
  }
  const relative = normalize(decoded.endsWith('/') ? decoded + 'index.html' : decoded).replace(/^([/\\])+/, '');
  const full = join(root, relative);
  return full === root || full.startsWith(root.endsWith(sep) ? root : root + sep) ? full : null;
}

// One range of `Range: bytes=...` as [start, end] (inclusive), null when absent,
// 'unsatisfiable' when it lies outside the file. Multi-range requests get the whole file.
export function parseRange(header, size) {
  if (!header) return null;
  const match = /^bytes=(\d*)-(\d*)$/.exec(header.trim());
  if (!match || (match[1] === '' && match[2] === '')) return null;
  let start, end;
  if (match[1] === '') {
    start = Math.max(size - Number(match[2]), 0);  // suffix: the last N bytes
    end = size - 1;
  } else {
    start = Number(match[1]);
    end = match[2] === '' ? size - 1 : Math.min(Number(match[2]), size - 1);
  }
  if (start >= size || start > end) return 'unsatisfiable';
  return [start, end];
}
