// Keeps a rendered video on the viewer's clock. The renderer writes the
// schedule each video was made with (`<name>.video.json`, docs/rendering.md)
// and the site passes it on as the run's `video_schedule`: frame j shows
// simulated time firstTime + j·(lastTime − firstTime)/(frames − 1) and is
// on screen from video time j/fps to (j + 1)/fps.

// Chromium refuses playback rates outside [1/16, 16]; beyond them the video
// steps frame by frame with the clock instead of playing.
export const MIN_PLAYBACK_RATE = 1 / 16;
export const MAX_PLAYBACK_RATE = 16;
// A playing video further than this from the clock is seeked back onto it:
// two video frames, or what it plays in two display frames (1/30 s) when that
// is more, since the page compares the two only once per display frame.
const DRIFT_FRAMES = 2;
const DRIFT_WALL_SECONDS = 1 / 30;
// A paused video off the middle of its frame by more than this is seeked to
// the middle; browsers round the position they report (Chromium to 1 µs).
const PAUSED_SLACK_FRAMES = 0.25;

// Simulated seconds from one video frame to the next (0 for a one-frame video).
export function simulatedSecondsPerFrame(schedule) {
  return schedule.frames > 1 ? (schedule.lastTime - schedule.firstTime) / (schedule.frames - 1) : 0;
}

// The video frame that shows simulated time `time`: the nearest one, within the video.
export function videoFrameAt(schedule, time) {
  const step = simulatedSecondsPerFrame(schedule);
  if (step === 0) return 0;
  const frame = Math.round((time - schedule.firstTime) / step);
  return Math.min(Math.max(frame, 0), schedule.frames - 1);
}

// The video time that shows frame `frame`: the middle of its time on screen,
// so that no rounding of the position shows its neighbour.
export function videoTimeOfFrame(schedule, frame) {
  return (frame + 0.5) / schedule.fps;
}

// Where a playing video should be at simulated time `time`: the continuous
// form of videoTimeOfFrame(videoFrameAt(time)).
export function videoTimeAt(schedule, time) {
  const step = simulatedSecondsPerFrame(schedule);
  const frames = step === 0 ? 0 : (time - schedule.firstTime) / step;
  return (frames + 0.5) / schedule.fps;
}

// The playbackRate at which the video keeps up with a clock that runs
// `speed` simulated seconds per second.
export function playbackRateFor(schedule, speed) {
  return speed / (simulatedSecondsPerFrame(schedule) * schedule.fps);
}

// Drives one <video> element from the viewer's clock; follow() allocates
// nothing unless the video has to start playing.
export class VideoFollower {
  constructor(video, schedule) {
    this.video = video;
    this.schedule = schedule;
    // A refused play() (the browser's autoplay rules) leaves the video paused
    // on its frame; the next follow() while playing asks again.
    this.ignoreRefusal = () => {};
  }

  // Brings the video to simulated time `time`: playing along at `speed`
  // while `playing`, else paused on the frame that shows `time`.
  follow(time, playing, speed) {
    const rate = playbackRateFor(this.schedule, speed);
    // Played past its last frame the video would end before the clock does.
    const inVideo = time >= this.schedule.firstTime && time < this.schedule.lastTime;
    if (playing && inVideo && rate >= MIN_PLAYBACK_RATE && rate <= MAX_PLAYBACK_RATE) {
      this.playAlong(time, rate);
    } else {
      this.showFrame(videoFrameAt(this.schedule, time));
    }
  }

  playAlong(time, rate) {
    const { video, schedule } = this;
    if (video.playbackRate !== rate) video.playbackRate = rate;
    const target = videoTimeAt(schedule, time);
    const allowed = Math.max(DRIFT_FRAMES / schedule.fps, rate * DRIFT_WALL_SECONDS);
    if (Math.abs(video.currentTime - target) > allowed) video.currentTime = target;
    if (video.paused) video.play().catch(this.ignoreRefusal);
  }

  showFrame(frame) {
    const { video, schedule } = this;
    if (!video.paused) video.pause();
    const target = videoTimeOfFrame(schedule, frame);
    if (Math.abs(video.currentTime - target) > PAUSED_SLACK_FRAMES / schedule.fps) video.currentTime = target;
  }
}
