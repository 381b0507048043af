// The viewer page: loads one or more runs (inlined in a standalone page,
// `?run=<url>` once or more, a picked file, or dropped files), then shows them
// in one 3D scene with playback controls, plots and the facts table.
//
// For tests and benchmarks, <body> gets `data-first-frame` once the scene's
// first frame is drawn (a streamed run: before the rest has arrived),
// `data-ready` once every frame is in and the page is whole (plots, controls),
// and `data-error="..."` when loading failed.

import { RunFormatError } from './trajectory.js';
import { runsFromEmbedded, runsFromFiles, runsFromUrls } from './run_loading.js';
import { PlayClock, frameIndexAt } from './playback.js';
import { Scene3D } from './scene.js';
import { Plots, RUN_COLORS, formatNumber, shortNames } from './plots.js';
import { fillFacts } from './facts.js';
import { VideoFollower } from './video_sync.js';
import { faultColour, faultMarks, thrustLimit } from './effects.js';
import { loadGradientCss, peakGripForce } from './loads.js';
import look from '../look.json' with { type: 'json' };

const SPEEDS = [0.25, 0.5, 1, 2, 5, 10, 30, 60];

export function startViewer() {
  const page = findElements();
  let shown = null;  // the Display now on the page
  let loads = 0;  // loads started; only the latest may change the page

  const show = (runs) => {
    shown?.dispose();
    shown = null;  // stays null if the new one cannot start (no WebGL)
    clearMessage(page);
    shown = new Display(page, runs);
    return shown;
  };
  const fail = (error) => {
    shown?.dispose();
    shown = null;
    const explained = error instanceof RunFormatError || error instanceof WebGLUnavailableError;
    showMessage(page, explained ? error.message : `Unexpected error: ${error.message}`);
    document.body.dataset.error = page.message.textContent;
  };
  // `loader(onFirstFrames)` resolves to { runs, videos }; it may call
  // onFirstFrames(runs) earlier, with runs whose first frames are in, which
  // draws them.
  const load = async (loader) => {
    const id = ++loads;
    const latest = () => id === loads;
    try {
      let display = null;
      const { runs, videos } = await loader((runs) => {
        if (latest()) display = show(runs);
      });
      if (!latest()) return;
      display ??= show(runs);
      // The first frame goes on screen before the work that needs every frame.
      await display.firstFramePresented;
      if (latest()) display.complete(videos);
    } catch (error) {
      if (latest()) fail(error);
    }
  };

  page.fileInput.addEventListener('change', () => {
    const files = [...page.fileInput.files];
    if (files.length > 0) load(() => runsFromFiles(files));
    page.fileInput.value = '';
  });
  listenForDrops(page, (files) => load(() => runsFromFiles(files)));

  const embedded = document.getElementById('cotransport-run');
  if (embedded) {
    page.indexLink.hidden = true;  // a standalone file has no site around it
    load(() => runsFromEmbedded(embedded, document.getElementById('cotransport-frames')));
    return;
  }
  const urls = new URLSearchParams(location.search).getAll('run');
  if (urls.length > 0) {
    load((onFirstFrames) => runsFromUrls(urls, onFirstFrames));
  } else {
    showMessage(page, 'No run chosen: open a trajectory file (button above, or drop it on the page), or pick runs on the index page.', 'info');
  }
}

function findElements() {
  const byId = (id) => document.getElementById(id);
  return {
    indexLink: byId('index-link'),
    title: byId('run-title'),
    fileInput: byId('file-input'),
    message: byId('message'),
    main: byId('viewer'),
    canvas: byId('scene'),
    sceneBox: byId('scene-box'),
    legend: byId('legend'),
    effectsKey: byId('effects-key'),
    faultMarks: byId('fault-marks'),
    play: byId('play'),
    scrubber: byId('scrubber'),
    readout: byId('time-readout'),
    speed: byId('speed'),
    loop: byId('loop'),
    gripArrowsControl: byId('grip-arrows-control'),
    gripArrows: byId('grip-arrows'),
    loadColoursControl: byId('load-colours-control'),
    loadColours: byId('load-colours'),
    video: byId('video'),
    facts: byId('facts'),
    plots: byId('plots'),
    dropHint: byId('drop-hint'),
  };
}

// One set of runs on the page, with its scene, plots and listeners; dispose()
// takes it all down so that another file can be opened. It is built as soon
// as the runs' first frames are in, and draws the first frame; complete()
// adds what needs every frame (the path, the facts, the plots, the controls,
// the video).
class Display {
  constructor(page, runs) {
    this.page = page;
    this.runs = runs;
    this.primary = runs[0];
    this.listeners = [];
    this.colors = runs.map((_, i) => RUN_COLORS[i % RUN_COLORS.length]);
    this.clock = null;  // set by complete()
    this.plots = null;  // set by complete()
    this.lastWallTime = null;
    this.frameScheduled = false;
    this.videoFollower = null;  // set once a video with a schedule has loaded
    this.onFrame = (now) => this.frame(now);
    this.scene = startScene(page.canvas, runs, this.colors);
    page.canvas = this.scene.renderer.domElement;
    performance.mark('cotransport:scene-built');

    document.title = runs.map((run) => run.title).join(' vs ') + ' · cotransport';
    page.title.textContent = runs.map((run) => run.title).join('  vs  ');
    page.main.hidden = false;
    page.main.classList.toggle('compare', runs.length > 1);
    fillLegend(page.legend, runs, this.colors, shortNames(runs));
    fillSceneKey(page.effectsKey, runs, this.scene.gripNewtonsPerMetre);
    this.setUpLoadControls();
    this.enableControls(false);
    page.readout.textContent = `loading ${this.primary.count} frames…`;

    this.resizeObserver = new ResizeObserver(() => this.resize());
    this.resizeObserver.observe(page.sceneBox);
    this.resize();
    this.listen(this.scene.controls, 'change', () => this.requestDraw());
    this.scene.renderIfDirty();
    performance.mark('cotransport:first-frame-drawn');
    // Settles when the first frame is on screen, or when the display is
    // disposed before (the page waits for it to build the rest).
    this.firstFramePresented = new Promise((resolve) => {
      this.settleFirstFrame = resolve;
      this.afterNextPaint(() => {
        document.body.dataset.firstFrame = '';
        performance.mark('cotransport:first-frame');
        resolve();
      });
    });
    window.cotransportViewer = this;  // for tests and the browser console
  }

  // Every frame of every run is in: draw the whole path, the plots, and start
  // the controls and the video.
  complete(videos) {
    const { page, runs, primary } = this;
    this.scene.updatePaths();
    fillFacts(page.facts, runs, this.colors);  // it gives the last frame's time
    const duration = Math.max(...runs.map((run) => run.t[run.count - 1]));
    this.clock = new PlayClock(duration);
    this.showVideo(videos);
    this.plots = new Plots(page.plots, runs, this.colors, (time) => this.seek(time));
    performance.mark('cotransport:plots-built');
    this.setUpControls();
    markFaults(page.faultMarks, runs, (time) => frameIndexAt(primary.t, time) / Math.max(primary.count - 1, 1));
    this.enableControls(true);
    this.applyTime();
    this.scene.renderIfDirty();
    this.afterNextPaint(() => {
      document.body.dataset.ready = '';
      performance.mark('cotransport:ready');
    });
  }

  // Calls `then` once the browser has presented what was drawn: at the start
  // of the frame after the one that showed it (a first requestAnimationFrame
  // runs before that frame's paint, which for a software renderer is when
  // most of the drawing happens).
  afterNextPaint(then) {
    requestAnimationFrame(() => requestAnimationFrame(() => {
      if (!this.disposed) then();
    }));
  }

  // The grip-force and load-colour toggles, for runs with gripper loads;
  // they work while the frames are still arriving.
  setUpLoadControls() {
    const { page, runs } = this;
    const withLoads = runs.some((run) => run.loads);
    page.gripArrowsControl.hidden = page.loadColoursControl.hidden = !withLoads;
    if (!withLoads) return;
    const apply = () => {
      this.scene.setLoadDisplay({ arrows: page.gripArrows.checked, colours: page.loadColours.checked });
      this.requestDraw();
    };
    this.listen(page.gripArrows, 'change', apply);
    this.listen(page.loadColours, 'change', apply);
    apply();
  }

  enableControls(enabled) {
    for (const control of [this.page.play, this.page.scrubber, this.page.speed, this.page.loop]) control.disabled = !enabled;
  }

  setUpControls() {
    const { page, primary } = this;
    page.scrubber.min = '0';
    page.scrubber.max = String(primary.count - 1);
    page.scrubber.step = '1';
    page.speed.replaceChildren(...SPEEDS.map((speed) => new Option(`${speed}×`, String(speed), speed === 1, speed === 1)));
    page.loop.checked = this.clock.loop;
    this.listen(page.play, 'click', () => this.togglePlay());
    this.listen(page.scrubber, 'input', () => this.seekFrame(Number(page.scrubber.value)));
    this.listen(page.speed, 'change', () => { this.clock.speed = Number(page.speed.value); });
    this.listen(page.loop, 'change', () => { this.clock.loop = page.loop.checked; });
    this.listen(document, 'keydown', (event) => this.onKey(event));
  }

  listen(target, type, handler) {
    target.addEventListener(type, handler);
    this.listeners.push(() => target.removeEventListener(type, handler));
  }

  onKey(event) {
    const target = event.target;
    if (target instanceof HTMLSelectElement || (target instanceof HTMLInputElement && target.type !== 'range' && target.type !== 'checkbox')) return;
    if (event.ctrlKey || event.metaKey || event.altKey) return;
    const t = this.primary.t;
    const frame = frameIndexAt(t, this.clock.time);
    const onFrame = t[frame] === this.clock.time;
    switch (event.key) {
      case ' ':
        if (target instanceof HTMLButtonElement) return;  // the button's own activation handles it
        this.togglePlay();
        break;
      case 'ArrowRight':
        if (event.shiftKey) this.seekPaused(this.clock.time + 1);
        else this.seekFramePaused(frame + 1);
        break;
      case 'ArrowLeft':
        if (event.shiftKey) this.seekPaused(this.clock.time - 1);
        else this.seekFramePaused(onFrame ? frame - 1 : frame);
        break;
      case 'Home': this.seekFramePaused(0); break;
      case 'End': this.seekFramePaused(this.primary.count - 1); break;
      default: return;
    }
    event.preventDefault();
  }

  togglePlay() {
    this.clock.toggle();
    this.page.play.textContent = this.clock.playing ? 'Pause' : 'Play';
    this.applyTime();
    this.requestDraw();
  }

  // Seeks to frame `k` of the first run exactly (frame-accurate: no interpolation left).
  seekFrame(k) {
    const frame = Math.min(Math.max(k, 0), this.primary.count - 1);
    this.seek(this.primary.t[frame]);
  }

  seekFramePaused(k) {
    this.pause();
    this.seekFrame(k);
  }

  seekPaused(time) {
    this.pause();
    this.seek(time);
  }

  pause() {
    if (this.clock.playing) this.togglePlay();
  }

  seek(time) {
    this.clock.seek(time);
    this.applyTime();
    this.requestDraw();
  }

  // Brings the scene, the plots' cursors, the video and the controls to the clock's time.
  applyTime() {
    const { page, primary, clock } = this;
    this.scene.setTime(clock.time, clock.speed);
    this.plots.setTime(clock.time);
    this.videoFollower?.follow(clock.time, clock.playing, clock.speed);
    const frame = frameIndexAt(primary.t, clock.time);
    page.scrubber.value = String(frame);
    page.readout.textContent =
      `t = ${clock.time.toFixed(3)} s / ${formatNumber(clock.duration)} s · frame ${frame} of ${primary.count - 1}`;
  }

  requestDraw() {
    if (this.frameScheduled || this.disposed) return;
    this.frameScheduled = true;
    requestAnimationFrame(this.onFrame);
  }

  // One display frame: advance the clock by the wall time since the last one
  // (capped, so a hidden tab does not jump), draw if anything changed.
  frame(now) {
    this.frameScheduled = false;
    if (this.disposed) return;
    if (!this.clock) {  // still loading: only the camera can move
      this.scene.renderIfDirty();
      return;
    }
    const wallSeconds = this.lastWallTime === null ? 0 : Math.min((now - this.lastWallTime) / 1000, 0.1);
    if (this.clock.advance(wallSeconds)) {
      this.applyTime();
      if (!this.clock.playing) this.page.play.textContent = 'Play';
    }
    this.scene.renderIfDirty();
    if (this.clock.playing) {
      this.lastWallTime = now;
      this.requestDraw();
    } else {
      this.lastWallTime = null;
    }
  }

  // Fits the scene and the plots to the page. Only on a change of size:
  // resizing the canvas clears it, and a software renderer takes long to draw
  // it again (the observer's first call comes after the first frame is drawn).
  resize() {
    const { clientWidth, clientHeight } = this.page.sceneBox;
    if (this.size?.width === clientWidth && this.size?.height === clientHeight) return;
    this.size = { width: clientWidth, height: clientHeight };
    this.scene.resize(clientWidth, clientHeight);
    this.plots?.resize();
    this.requestDraw();
  }

  // Shows the first of `videos` that loads. One with a schedule follows the
  // clock and has no controls of its own: the viewer's controls drive both.
  showVideo(videos) {
    const video = this.page.video;
    video.hidden = true;
    let next = 0;
    let current = null;
    const tryNext = () => {
      if (next >= videos.length) {
        video.removeAttribute('src');
        return;
      }
      current = videos[next++];
      video.controls = current.schedule === null;
      video.src = current.url;
    };
    video.onerror = tryNext;
    video.onloadedmetadata = () => {
      video.hidden = false;
      if (current.schedule === null) return;
      this.videoFollower = new VideoFollower(video, current.schedule);
      this.applyTime();
    };
    tryNext();
  }

  // The payload's drawn position of run `i` in the data's Z-up world frame (for tests).
  payloadPosition(i = 0) {
    return this.scene.payloadPosition(i);
  }

  // Run `i`'s thrust arrows and robot states as drawn now (for tests; see Scene3D.thrustArrows).
  thrustArrows(i = 0) {
    return this.scene.thrustArrows(i);
  }

  // Run `i`'s obstacles, r(t) mark and contact marks as drawn now (for tests; see Scene3D.obstacleMarks).
  obstacleMarks(i = 0) {
    return this.scene.obstacleMarks(i);
  }

  // Run `i`'s grip arrows and robot colours as drawn now (for tests; see Scene3D.gripArrows).
  gripArrows(i = 0) {
    return this.scene.gripArrows(i);
  }

  // Run `i`'s robots as drawn now (for tests; see Scene3D.robotMarks).
  robotMarks(i = 0) {
    return this.scene.robotMarks(i);
  }

  dispose() {
    this.disposed = true;
    this.settleFirstFrame();
    for (const remove of this.listeners) remove();
    this.resizeObserver.disconnect();
    this.scene.dispose();
    // A fresh canvas for the next scene: a WebGL context stays bound to its canvas.
    const canvas = this.page.canvas.cloneNode(false);
    this.page.canvas.replaceWith(canvas);
    this.page.canvas = canvas;
    this.plots?.destroy();
    this.page.faultMarks.replaceChildren();
    const video = this.page.video;
    video.onerror = null;
    video.onloadedmetadata = null;
    video.pause();
    video.removeAttribute('src');
    video.load();
    video.hidden = true;
    this.page.main.hidden = true;
    delete document.body.dataset.ready;
    delete document.body.dataset.firstFrame;
    if (window.cotransportViewer === this) delete window.cotransportViewer;
  }
}

// The 3D scene, or an error that says why there can be none.
function startScene(canvas, runs, colors) {
  try {
    return new Scene3D(canvas, runs, colors);
  } catch (error) {
    throw new WebGLUnavailableError(`WebGL cannot start in this browser, and the 3D scene needs it (${error.message}). ` +
      'Enable hardware acceleration or WebGL in the browser\'s settings; headless Chromium needs --use-angle=swiftshader --enable-unsafe-swiftshader.');
  }
}

class WebGLUnavailableError extends Error {
  name = 'WebGLUnavailableError';
}

// The scene's key to compared runs: each run's colour, its short name (what
// the plots and the facts call it) and its title, once.
function fillLegend(legend, runs, colors, names) {
  legend.replaceChildren();
  legend.hidden = runs.length < 2;
  runs.forEach((run, i) => {
    const item = document.createElement('div');
    const swatch = document.createElement('span');
    swatch.className = 'swatch';
    swatch.style.background = colors[i];
    const name = document.createElement('b');
    name.textContent = names.get(run);
    item.append(swatch, name, document.createTextNode(`: ${run.title}`));
    legend.append(item);
  });
}

// What the colours of runs with robot effects or gripper loads mean, and the
// arrows' scales.
function fillSceneKey(key, runs, gripNewtonsPerMetre) {
  key.replaceChildren();
  const withEffects = runs.filter((run) => run.effects);
  const withLoads = runs.filter((run) => run.loads);
  key.hidden = withEffects.length === 0 && withLoads.length === 0;
  const entries = [];
  if (withLoads.length > 0) {
    entries.push([look.grip.color, `grip force, 1 m = ${formatNumber(gripNewtonsPerMetre)} N`]);
    const peaks = withLoads.map((run) => formatNumber(peakGripForce(run))).join(', ');
    entries.push([loadGradientCss(), `robot load |F_i|, 0 to the run's peak (${peaks} N)`]);
  }
  if (withEffects.length > 0) {
    const modes = new Set(withEffects.flatMap(faultMarks).map((fault) => fault.mode));
    entries.push([look.thrust.color, `thrust, ${formatNumber(look.thrust.scale_m_per_N)} m per N`]);
    if (withEffects.some(thrustLimit)) entries.push([look.thrust.clipped_color, 'thrust clipped by the limit']);
    if (modes.has('off')) entries.push([look.failed.off_color, 'robot off']);
    if (modes.has('stuck')) entries.push([look.failed.stuck_color, 'robot stuck']);
  }
  for (const [background, text] of entries) {
    const item = document.createElement('div');
    const swatch = document.createElement('span');
    swatch.className = background.startsWith('#') ? 'swatch' : 'swatch scale';
    swatch.style.background = background;
    item.append(swatch, document.createTextNode(text));
    key.append(item);
  }
}

// Each fault's time on the slider, at `fraction(time)` of its length.
function markFaults(container, runs, fraction) {
  container.replaceChildren();
  const names = shortNames(runs);
  for (const run of runs) {
    for (const fault of faultMarks(run)) {
      const mark = document.createElement('div');
      mark.className = 'fault-mark';
      mark.dataset.time = String(fault.time);
      mark.title = `${runs.length > 1 ? names.get(run) + ': ' : ''}robot ${fault.robot} ${fault.mode} at ${formatNumber(fault.time)} s`;
      mark.style.left = `${100 * fraction(fault.time)}%`;
      mark.style.background = faultColour(fault.mode);
      container.append(mark);
    }
  }
}

function listenForDrops(page, onFiles) {
  let depth = 0;  // dragenter/dragleave fire for every child element crossed
  window.addEventListener('dragenter', (event) => {
    event.preventDefault();
    depth++;
    page.dropHint.hidden = false;
  });
  window.addEventListener('dragleave', () => {
    depth = Math.max(depth - 1, 0);
    if (depth === 0) page.dropHint.hidden = true;
  });
  window.addEventListener('dragover', (event) => event.preventDefault());
  window.addEventListener('drop', (event) => {
    event.preventDefault();
    depth = 0;
    page.dropHint.hidden = true;
    const files = [...(event.dataTransfer?.files ?? [])];
    if (files.length > 0) onFiles(files);
  });
}

function showMessage(page, text, kind = 'error') {
  page.message.textContent = text;
  page.message.className = kind;
  page.message.hidden = false;
}

function clearMessage(page) {
  page.message.hidden = true;
  page.message.textContent = '';
  delete document.body.dataset.error;
}
