// What the viewer shows of a large team's per-robot series: beyond
// ENVELOPE_ABOVE robots, one plot of the spread across robots (the least,
// the median and the greatest value at each frame) and one robot chosen on
// the page, instead of one plot per robot: a thousand robots' plots make a
// page hundreds of thousands of pixels long that nobody can read, and that
// the browser cannot draw at a useful speed.

// Teams of up to this many robots get one plot per robot.
export const ENVELOPE_ABOVE = 12;

export function showsEnvelopes(robotCount) {
  return robotCount > ENVELOPE_ABOVE;
}

// The least, median and greatest of `robotCount` columns (robot i's
// `columnOf(i)`, `count` values each) at each frame: { min, median, max },
// Float32Arrays of `count`. The median of an even number of robots is the
// mean of the two middle values.
export function acrossRobots(robotCount, count, columnOf) {
  const byFrame = new Float32Array(count * robotCount);
  for (let i = 0; i < robotCount; i++) {
    const column = columnOf(i);
    for (let k = 0; k < count; k++) byFrame[k * robotCount + i] = column[k];
  }
  const min = new Float32Array(count), median = new Float32Array(count), max = new Float32Array(count);
  const sorted = new Float32Array(robotCount);
  const middle = robotCount >> 1;
  for (let k = 0; k < count; k++) {
    sorted.set(byFrame.subarray(k * robotCount, (k + 1) * robotCount));
    sorted.sort();
    min[k] = sorted[0];
    max[k] = sorted[robotCount - 1];
    median[k] = robotCount % 2 === 1 ? sorted[middle] : (sorted[middle - 1] + sorted[middle]) / 2;
  }
  return { min, median, max };
}
