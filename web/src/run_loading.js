// Where the viewer's runs come from: URLs (`?run=`, streamed), files picked
// or dropped, or the run a standalone page inlines. Each loader resolves to
// `{ runs, videos }` once every run is complete; `videos` are the videos to
// try beside a single run, in order, each `{ url, schedule }`.
//
// A packed run served by URL arrives block by block: runsFromUrls calls
// `onFirstFrames(runs)` once every run has its first frames (run.loadedCount
// > 0), so that the page draws the first frame while the rest is on its way.
// The runs read on at once, but give the page a turn between pieces: the
// rest of a run, already downloaded, would otherwise be decoded in one go
// and hold the first frame's present back until the last block; waiting
// for the present instead leaves the page idle while the compositor draws.
// The other loaders have the whole run at once and do not call it.

import { runNameProblem } from './run_names.js';
import { PackedRunReader, RunFormatError, decodeBase64, isPackedHeader, parseJson, runFromDocument, runFromPacked } from './trajectory.js';

const VIDEO_EXTENSIONS = ['.mp4', '.webm'];
// A packed run's frames file, picked or dropped with its header.
const FRAMES_EXTENSION = '.bin';

export async function runsFromUrls(urls, onFirstFrames) {
  for (const url of urls) {
    const problem = runNameProblem(url);
    if (problem) throw new RunFormatError(`run=${JSON.stringify(url)}: ${problem}`);
  }
  const runs = new Array(urls.length);
  let started = 0;
  let shown;
  const allShown = new Promise((resolve) => { shown = resolve; });
  // Resolves once every run has its first frames and the page has them.
  const firstFramesOf = (i, run) => {
    runs[i] = run;
    if (++started === urls.length) {
      onFirstFrames([...runs]);
      shown();
    }
    return allShown;
  };
  await Promise.all(urls.map((url, i) => runFromUrl(url, (run) => firstFramesOf(i, run))));
  performance.mark('cotransport:frames-in');
  // A video is shown for a single run only: with several, which one would it be?
  let videos = [];
  if (runs.length === 1) {
    const runUrl = new URL(urls[0], location.href);
    videos = videosBeside(runs[0], runUrl, runStem(decodeURIComponent(runUrl.pathname.split('/').pop())));
  }
  return { runs, videos };
}

// A trajectory file, read whole, or a packed run's header and then its frames,
// read as they stream in; after the first block, once `onFirstFrames` has
// returned, a piece at a time with a turn for the page between them.
async function runFromUrl(url, onFirstFrames) {
  const doc = parseJson(await (await fetchOrFail(url, takeEarlyRequest(url))).text(), url);
  performance.mark('cotransport:header-fetched');
  if (!isPackedHeader(doc)) {
    const run = runFromDocument(doc, url);
    onFirstFrames(run);
    return run;
  }
  const reader = new PackedRunReader(doc, url);
  if (reader.file === null) throw new RunFormatError(`${url}: frames.file is missing (the name of the run's frames file)`);
  // Encoded whole: the frames file is always beside its header, whatever its name holds.
  const framesUrl = new URL(encodeURIComponent(reader.file), new URL(url, location.href)).href;
  let announced = false;
  const pieces = typeof Worker === 'function' ? downloadInWorker(framesUrl) : downloadOnPage(framesUrl);
  for await (const piece of pieces) {
    if (announced) await pageTurn();
    if (reader.push(piece) > 0 && !announced) {
      announced = true;
      performance.mark('cotransport:first-frames-in');
      await onFirstFrames(reader.run);
    }
  }
  return reader.finish();
}

// A worker that fetches the URL it is sent and posts back { ok, status,
// statusText }, then each piece of the body as it arrives ({ piece }), then
// { done }; or { error } where the fetch fails.
const DOWNLOADER = `onmessage = async ({ data: url }) => {
  try {
    const response = await fetch(url);
    postMessage({ ok: response.ok, status: response.status, statusText: response.statusText });
    if (response.ok && response.body) {
      const stream = response.body.getReader();
      for (let part = await stream.read(); !part.done; part = await stream.read()) postMessage({ piece: part.value }, [part.value.buffer]);
    }
    postMessage({ done: true });
  } catch (error) {
    postMessage({ error: error.message });
  }
};`;

// The body of `url` piece by piece, read by the page (where there are no workers).
async function* downloadOnPage(url) {
  const response = await fetchOrFail(url);
  if (!response.body) return;
  const stream = response.body.getReader();
  for (let part = await stream.read(); !part.done; part = await stream.read()) yield part.value;
}

// The body of `url` piece by piece, downloaded by a worker: a stream read
// by the page itself stops downloading once the browser's buffer for it is
// full, until the page reads again, and the page is busy building its scene
// just after the first piece; the worker keeps reading meanwhile.
async function* downloadInWorker(url) {
  const worker = new Worker(URL.createObjectURL(new Blob([DOWNLOADER], { type: 'text/javascript' })));
  const messages = [];
  let wake = null;
  worker.onmessage = ({ data }) => {
    messages.push(data);
    wake?.();
  };
  worker.onerror = (event) => {
    messages.push({ error: event.message });
    wake?.();
  };
  worker.postMessage(url);
  try {
    for (;;) {
      while (messages.length === 0) await new Promise((resolve) => { wake = resolve; });
      const message = messages.shift();
      if ('error' in message) throw new RunFormatError(`${url}: cannot be fetched (${message.error})`);
      if ('ok' in message && !message.ok) throw new RunFormatError(`${url}: HTTP ${message.status} ${message.statusText}`);
      if (message.done) return;
      if (message.piece) yield message.piece;
    }
  } finally {
    worker.terminate();
  }
}

// Lets the page render and handle input before the next piece of work:
// scheduler.yield() where the browser has it (it resumes ahead of other
// tasks), else a new task.
function pageTurn() {
  return globalThis.scheduler?.yield ? globalThis.scheduler.yield() : new Promise((resolve) => setTimeout(resolve, 0));
}

// The videos to try for a run whose files are in the folder of `folderUrl`:
// the one its schedule names; else the one its packed header names, which
// plays on its own, or none where the header says there is none (no request
// that can only fail); else, for a run that does not say (a trajectory file),
// `<stem>.mp4` or `<stem>.webm`.
function videosBeside(run, folderUrl, stem) {
  const beside = (name) => new URL(encodeURIComponent(name), folderUrl).href;
  const schedule = run.videoSchedule;
  if (schedule) return [{ url: beside(schedule.file), schedule }];
  if (run.videoFile === null) return [];
  if (run.videoFile !== undefined) return [{ url: beside(run.videoFile), schedule: null }];
  return VIDEO_EXTENSIONS.map((ext) => ({ url: beside(stem + ext), schedule: null }));
}

// The request for `url` that viewer.html started before this script ran, if
// any; each is taken once (a run opened again is fetched again).
function takeEarlyRequest(url) {
  const requests = window.cotransportRequests;
  const request = requests?.get(url);
  requests?.delete(url);
  return request;
}

// The response to `request` (by default a new fetch of `url`), or an error
// naming the URL.
async function fetchOrFail(url, request = undefined) {
  let response;
  try {
    response = await (request ?? fetch(url));
  } catch (error) {
    const hint = location.protocol === 'file:'
      ? '; a page opened from disk cannot fetch files: serve this folder (for example `python3 -m http.server`) or open the run\'s standalone .html file'
      : '';
    throw new RunFormatError(`${url}: cannot be fetched (${error.message})${hint}`);
  }
  if (!response.ok) throw new RunFormatError(`${url}: HTTP ${response.status} ${response.statusText}`);
  return response;
}

// `a.trajectory.json` (or `a.packed.json`) → `a`.
function runStem(fileName) {
  return fileName.replace(/(\.trajectory|\.packed)?\.json$/, '');
}

// Files picked or dropped: trajectory files, packed headers with their frames
// files, and videos.
export async function runsFromFiles(files) {
  const isVideo = (file) => VIDEO_EXTENSIONS.some((ext) => file.name.endsWith(ext));
  const isFrames = (file) => file.name.endsWith(FRAMES_EXTENSION);
  const documents = files.filter((file) => !isVideo(file) && !isFrames(file));
  if (documents.length === 0) throw new RunFormatError('No trajectory file among the files opened (expected a .json file)');
  const runs = await Promise.all(documents.map(async (file) => {
    const doc = parseJson(await file.text(), file.name);
    if (!isPackedHeader(doc)) return runFromDocument(doc, file.name);
    const framesName = doc.frames?.file;
    const frames = files.find((other) => other.name === framesName);
    if (!frames) {
      throw new RunFormatError(`${file.name}: a packed run's frames are in ${JSON.stringify(framesName)}: open that file with it, or the run's .trajectory.json`);
    }
    return runFromPacked(doc, new Uint8Array(await frames.arrayBuffer()), file.name);
  }));
  let videos = [];
  if (runs.length === 1) {
    // As on a site: the video the run's schedule names follows the clock;
    // without it, one of the run's name plays on its own.
    const schedule = runs[0].videoSchedule;
    const named = files.find((file) => file.name === schedule?.file);
    const stem = runStem(documents[0].name);
    videos = named
      ? [{ url: URL.createObjectURL(named), schedule }]
      : files.filter((file) => VIDEO_EXTENSIONS.some((ext) => file.name === stem + ext))
        .map((file) => ({ url: URL.createObjectURL(file), schedule: null }));
  }
  return { runs, videos };
}

// A standalone page: the packed run's header and its frames as base64, inlined.
export async function runsFromEmbedded(headerScript, framesScript) {
  const source = decodeURIComponent(location.pathname.split('/').pop() || 'this page');
  let header;
  try {
    header = JSON.parse(headerScript.textContent);
  } catch (error) {
    throw new RunFormatError(`${source}: the inlined run is not valid JSON (${error.message})`);
  }
  if (!framesScript) throw new RunFormatError(`${source}: the page has no inlined frames (script#cotransport-frames)`);
  const run = runFromPacked(header, decodeBase64(framesScript.textContent, source), source);
  return { runs: [run], videos: videosBeside(run, location.href, run.name) };
}
