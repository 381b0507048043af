// Where a run is at a given time: the frame at or before it and how far
// towards the next one, for time-based interpolation between frames.

// Reusable result object: playback asks 60 times a second per run, so it
// gets no new object each time.
export function makeFrameCursor() {
  return { index: 0, next: 0, alpha: 0 };
}

// Fills `cursor` for time `time` in `t` (increasing). Before the first frame
// it holds frame 0; after the last it holds the last frame.
export function locateFrame(t, time, cursor) {
  const last = t.length - 1;
  if (time <= t[0]) return setCursor(cursor, 0, 0, 0);
  if (time >= t[last]) return setCursor(cursor, last, last, 0);
  let low = 0, high = last;  // t[low] <= time < t[high]
  while (high - low > 1) {
    const middle = (low + high) >> 1;
    if (t[middle] <= time) low = middle; else high = middle;
  }
  return setCursor(cursor, low, high, (time - t[low]) / (t[high] - t[low]));
}

function setCursor(cursor, index, next, alpha) {
  cursor.index = index;
  cursor.next = next;
  cursor.alpha = alpha;
  return cursor;
}

// frameIndexAt's own cursor: it is asked on every frame drawn while playing.
const indexCursor = makeFrameCursor();

// The frame shown at `time`: the last frame whose time is ≤ `time`.
export function frameIndexAt(t, time) {
  return locateFrame(t, time, indexCursor).index;
}

// The play clock: simulated time advances by wall time × speed while playing.
export class PlayClock {
  constructor(duration) {
    this.duration = duration;
    this.time = 0;
    this.playing = false;
    this.speed = 1;
    this.loop = true;
  }

  // Advances by `wallSeconds`; returns true when the time changed.
  advance(wallSeconds) {
    if (!this.playing) return false;
    let time = this.time + wallSeconds * this.speed;
    if (time >= this.duration) {
      if (this.loop && this.duration > 0) {
        time %= this.duration;
      } else {
        time = this.duration;
        this.playing = false;
      }
    }
    this.time = time;
    return true;
  }

  seek(time) {
    this.time = Math.min(Math.max(time, 0), this.duration);
  }

  toggle() {
    // Play from the start again when stopped at the end of a run that does not loop.
    if (!this.playing && this.time >= this.duration) this.time = 0;
    this.playing = !this.playing;
  }
}
