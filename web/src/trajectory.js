// Turns a trajectory document into a Run: the fixed facts as given, and the
// samples the viewer draws as flat typed arrays (no per-frame objects, so a
// 36,000-frame run stays cheap to hold and to play).
//
// Two inputs give the same Run:
// - `cotransport.trajectory/1` (docs/trajectory-format.md), frames as nested
//   arrays, read whole (runFromDocument);
// - `cotransport.packed-trajectory/2` (docs/web-viewer.md): a small JSON
//   header with the facts, and the drawn columns as binary floats in blocks
//   of frames, read as the bytes arrive (PackedRunReader), so that the first
//   frame can be drawn before the rest of the run is in. The site serves it
//   beside each trajectory and a standalone page inlines it. Its header may
//   carry `video_schedule`, the schedule of the run's rendered video, which
//   becomes `run.videoSchedule` (null when there is none, and for a
//   trajectory file), and `video`, the run's video file as the site found it
//   (null: none), which becomes `run.videoFile` (undefined where the header
//   has no such key: a trajectory file, a header written before it existed).
//
// A Run's arrays have room for every frame from the start; `run.loadedCount`
// frames of them are filled (all, once the run is complete).
//
// A run with robot effects (docs/scenario-format.md, "Robot effects") also
// has `run.effects` = { forces (N × 3 per frame, applied, world, N), states
// (N per frame: 0 active, 1 off, 2 stuck), clipped (N per frame, 0 or 1) };
// without effects it is null.
//
// A run with gripper loads (`summary.loads`, docs/trajectory-format.md) also
// has `run.loads` = { forces (N × 3 per frame: F_i, world, N), internal (one
// per frame: ‖F_int‖, N), summary (summary.loads as written) }; a run
// written before loads existed has null.
//
// A run with a moving target has `run.reference` (the top-level `reference`
// as written: its waypoints) and `run.referencePosition` = r(t) (3 per frame,
// world, m), and its |e_o| is to r(t); else both are null.
// A run with obstacles (`summary.obstacles`) has `run.obstacles` = {
// clearance (one per frame, m), contacts (every contact in force during a
// frame's own step, those its loads include, frame by frame: {frame,
// obstacle, part ('payload' or a robot index), point}), contactStart (frame
// k's contacts are contacts[contactStart[k] .. contactStart[k + 1])),
// between ({contacts, contactStart} alike: frames.contacts_between, the
// contacts of the first later step before the next frame that had any,
// where the frame's own step had none; none in files written before it),
// shown ({contacts, contactStart} alike: what a frame shows, its own
// contacts or, where none, those between; see shownContacts), summary
// (summary.obstacles as written), safetyClearance (the scenario's
// safety.clearance, or null) }; else null.

export const TRAJECTORY_FORMAT = 'cotransport.trajectory/1';
export const PACKED_FORMAT = 'cotransport.packed-trajectory/2';

// A file the viewer cannot show; the message names the file and the field.
export class RunFormatError extends Error {
  name = 'RunFormatError';
}

// Parses `text` (the contents of `source`, a file name or URL) as JSON.
export function parseJson(text, source) {
  try {
    return JSON.parse(text);
  } catch (error) {
    throw new RunFormatError(`${source}: not valid JSON (${error.message})`);
  }
}

// Parses `text` (a trajectory file's contents) into a Run.
export function parseRunText(text, source) {
  return runFromDocument(parseJson(text, source), source);
}

// A cotransport.trajectory/1 document as a complete Run.
export function runFromDocument(doc, source) {
  const fail = failIn(source);
  if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) {
    fail('not a cotransport trajectory (expected a JSON object with "format": "' + TRAJECTORY_FORMAT + '")');
  }
  const format = doc.format;
  if (format === TRAJECTORY_FORMAT) return runFromTrajectory(doc, fail);
  if (format === PACKED_FORMAT) {
    fail(`is the header of a packed run, whose frames are in ${JSON.stringify(doc.frames?.file ?? 'another file')}: open the two together, or the run's .trajectory.json`);
  }
  if (typeof format === 'string' && format.startsWith('cotransport.trajectory/')) {
    fail(`format is "${format}"; this viewer reads "${TRAJECTORY_FORMAT}" only`);
  }
  fail(`not a cotransport trajectory: "format" is ${JSON.stringify(format) ?? 'missing'}, expected "${TRAJECTORY_FORMAT}"`);
}

// True when `doc` is a packed run's header (read it with PackedRunReader).
export function isPackedHeader(doc) {
  return doc?.format === PACKED_FORMAT;
}

const failIn = (source) => (message) => { throw new RunFormatError(`${source}: ${message}`); };

function runFromTrajectory(doc, fail) {
  const facts = readFacts(doc, fail);
  const frames = requireObject(doc.frames, 'frames', fail);
  const count = requireCount(frames.count, 'frames.count', fail);
  const robotCount = facts.geometry.robots.length;
  const position = flattenColumn(frames.payload_position, 'frames.payload_position', count, [3], Float32Array, fail);
  // The effect columns come together (docs/trajectory-format.md): robot_states says whether there are any.
  const effects = frames.robot_states === undefined ? null : {
    forces: flattenColumn(frames.robot_forces, 'frames.robot_forces', count, [robotCount, 3], Float32Array, fail),
    states: flattenColumn(frames.robot_states, 'frames.robot_states', count, [robotCount], Uint8Array, fail),
    clipped: flattenColumn(frames.robot_clipped, 'frames.robot_clipped', count, [robotCount], Uint8Array, fail),
  };
  // The load columns come with summary.loads.
  const loads = facts.summary.loads === undefined ? null : {
    forces: flattenColumn(frames.grip_forces, 'frames.grip_forces', count, [robotCount, 3], Float32Array, fail),
    internal: flattenColumn(frames.internal_force, 'frames.internal_force', count, [], Float32Array, fail),
    summary: facts.summary.loads,
  };
  const referencePosition = facts.reference === null ? null
    : flattenColumn(frames.reference_position, 'frames.reference_position', count, [3], Float32Array, fail);
  // frames.contacts_between: absent in files written before it (none between frames).
  const obstacles = facts.summary.obstacles === undefined ? null : obstaclesOf(facts,
    flattenColumn(frames.clearance, 'frames.clearance', count, [], Float32Array, fail),
    contactsFromFrames(frames.contacts, 'frames.contacts', count, facts, fail),
    frames.contacts_between === undefined ? noContacts(count)
      : contactsFromFrames(frames.contacts_between, 'frames.contacts_between', count, facts, fail));
  const run = makeRun({ ...facts, videoSchedule: null }, count, robotCount, rangeOf(position), {
    t: flattenColumn(frames.t, 'frames.t', count, [], Float64Array, fail),
    position,
    orientation: flattenColumn(frames.payload_orientation, 'frames.payload_orientation', count, [4], Float32Array, fail),
    robots: flattenColumn(frames.robot_positions, 'frames.robot_positions', count, [robotCount, 3], Float32Array, fail),
    effects,
    loads,
    referencePosition,
    obstacles,
  });
  deriveFrames(run, 0, count, fail);
  run.loadedCount = count;
  return run;
}

// Reads a packed run: the header at once, the frames block by block as their
// bytes arrive (push), so that a viewer can draw the first frames of `run`
// while the rest is on its way.
export class PackedRunReader {
  constructor(header, source) {
    const fail = failIn(source);
    this.fail = fail;
    if (!isPackedHeader(header)) fail(`not a packed run: "format" is ${JSON.stringify(header?.format) ?? 'missing'}, expected "${PACKED_FORMAT}"`);
    const trajectory = requireObject(header.trajectory, 'trajectory', fail);
    const facts = readFacts(trajectory, (message) => fail('trajectory.' + message));
    const videoSchedule = readVideoSchedule(header.video_schedule, fail);
    const videoFile = header.video === undefined || header.video === null ? header.video : requireString(header.video, 'video', fail);
    const frames = requireObject(header.frames, 'frames', fail);
    const count = requireCount(frames.count, 'frames.count', fail);
    const blockFrames = requireCount(frames.block_frames, 'frames.block_frames', fail);
    if (blockFrames % 2 !== 0) fail(`frames.block_frames is ${blockFrames}, expected an even number (blocks start on 8-byte boundaries)`);
    const range = requireObject(frames.payload_position_range, 'frames.payload_position_range', fail);
    const robotCount = facts.geometry.robots.length;
    // Absent in runs without robot effects (and in files written before effects existed).
    const robotEffects = frames.robot_effects ?? false;
    if (typeof robotEffects !== 'boolean') fail(`frames.robot_effects is ${describe(robotEffects)}, expected true or false`);
    // One-byte columns: a block must still end on an 8-byte boundary.
    if (robotEffects && blockFrames % 4 !== 0) fail(`frames.block_frames is ${blockFrames}, expected a multiple of 4 (a run with robot effects has one-byte columns)`);
    // Absent in files written before gripper loads existed.
    const loads = frames.loads ?? false;
    if (typeof loads !== 'boolean') fail(`frames.loads is ${describe(loads)}, expected true or false`);
    if (loads) requireObject(facts.summary.loads, 'trajectory.summary.loads', fail);
    // Only with a moving target (obstacles): r(t) (the clearance) as a column, the contacts in the header.
    const reference = frames.reference ?? false;
    if (reference !== (facts.reference !== null)) fail(`frames.reference is ${describe(frames.reference)}, expected ${facts.reference !== null} (the trajectory ${facts.reference !== null ? 'has' : 'has no'} reference)`);
    const withObstacles = facts.summary.obstacles !== undefined;
    if ((frames.contacts !== undefined) !== withObstacles) fail(`frames.contacts is ${describe(frames.contacts)}, expected ${withObstacles ? 'a list (the trajectory has obstacles)' : 'none'}`);
    // Absent in files packed before it (none between frames).
    if (frames.contacts_between !== undefined && !withObstacles) fail(`frames.contacts_between is ${describe(frames.contacts_between)}, expected none (the trajectory has no obstacles)`);
    // t as float64, then position (3), orientation (4) and robots (N × 3) as
    // float32; with loads, grip forces (N × 3) and the internal force (1) as
    // float32; with effects, forces (N × 3) as float32, states (N) and clipped (N) as uint8.
    // Then with a reference r(t) (3) and with obstacles the clearance (1), float32.
    this.frameBytes = 8 + 4 * (3 + 4 + 3 * robotCount) + (loads ? 4 * (3 * robotCount + 1) : 0) +
      (reference ? 12 : 0) + (withObstacles ? 4 : 0) + (robotEffects ? 4 * 3 * robotCount + 2 * robotCount : 0);
    const bytes = frames.bytes;
    if (bytes !== count * this.frameBytes) {
      fail(`frames.bytes is ${describe(bytes)}, expected ${count * this.frameBytes} (${count} frames of ${this.frameBytes} bytes)`);
    }
    // The frames file's name, for a served run; a standalone page has its frames inline.
    this.file = frames.file === undefined ? null : requireString(frames.file, 'frames.file', fail);
    this.blockFrames = blockFrames;
    this.bytes = new Uint8Array(bytes);
    this.received = 0;
    this.run = makeRun({ ...facts, videoSchedule, videoFile }, count, robotCount, {
      min: requireVector(range.min, 'frames.payload_position_range.min', 3, fail),
      max: requireVector(range.max, 'frames.payload_position_range.max', 3, fail),
    }, {
      t: new Float64Array(count),
      position: new Float32Array(count * 3),
      orientation: new Float32Array(count * 4),
      robots: new Float32Array(count * robotCount * 3),
      effects: robotEffects ? {
        forces: new Float32Array(count * robotCount * 3),
        states: new Uint8Array(count * robotCount),
        clipped: new Uint8Array(count * robotCount),
      } : null,
      loads: loads ? {
        forces: new Float32Array(count * robotCount * 3),
        internal: new Float32Array(count),
        summary: facts.summary.loads,
      } : null,
      referencePosition: reference ? new Float32Array(count * 3) : null,
      obstacles: withObstacles ? obstaclesOf(facts, new Float32Array(count),
        contactsFromPacked(frames.contacts, 'frames.contacts', count, facts, fail),
        frames.contacts_between === undefined ? noContacts(count)
          : contactsFromPacked(frames.contacts_between, 'frames.contacts_between', count, facts, fail)) : null,
    });
  }

  // Takes the next bytes of the frames (a Uint8Array) and fills every block
  // that is now whole; returns run.loadedCount.
  push(chunk) {
    if (this.received + chunk.length > this.bytes.length) {
      this.fail(`the frames hold more than the ${this.bytes.length} bytes that frames.bytes gives`);
    }
    this.bytes.set(chunk, this.received);
    this.received += chunk.length;
    const { run, blockFrames, frameBytes } = this;
    for (;;) {
      const begin = run.loadedCount;
      const n = Math.min(blockFrames, run.count - begin);
      // Every block before this one holds blockFrames frames.
      const start = begin * frameBytes;
      if (n === 0 || this.received < start + n * frameBytes) break;
      this.readBlock(begin, n, start);
    }
    return run.loadedCount;
  }

  // Fails unless every frame has arrived; returns the complete run.
  finish() {
    if (this.received !== this.bytes.length) {
      this.fail(`the frames hold ${this.received} bytes, expected frames.bytes = ${this.bytes.length}`);
    }
    return this.run;
  }

  readBlock(begin, n, start) {
    const { run } = this;
    const buffer = this.bytes.buffer;
    let at = start;
    const take = (ArrayType, column, width) => {
      column.set(new ArrayType(buffer, at, n * width), begin * width);
      at += n * width * ArrayType.BYTES_PER_ELEMENT;
    };
    take(Float64Array, run.t, 1);
    take(Float32Array, run.position, 3);
    take(Float32Array, run.orientation, 4);
    take(Float32Array, run.robots, run.robotCount * 3);
    if (run.loads) {
      take(Float32Array, run.loads.forces, run.robotCount * 3);
      take(Float32Array, run.loads.internal, 1);
    }
    if (run.referencePosition) take(Float32Array, run.referencePosition, 3);
    if (run.obstacles) take(Float32Array, run.obstacles.clearance, 1);
    if (run.effects) {
      take(Float32Array, run.effects.forces, run.robotCount * 3);
      take(Uint8Array, run.effects.states, run.robotCount);
      take(Uint8Array, run.effects.clipped, run.robotCount);
    }
    deriveFrames(run, begin, begin + n, this.fail);
    run.loadedCount = begin + n;
  }
}

// A packed run whose frames are all in `bytes` (a Uint8Array), as a complete Run.
export function runFromPacked(header, bytes, source) {
  const reader = new PackedRunReader(header, source);
  reader.push(bytes);
  return reader.finish();
}

// The fixed part of a run: what the facts panel shows and the scene is built from.
function readFacts(doc, fail) {
  const summary = requireObject(doc.summary, 'summary', fail);
  const scenario = requireObject(doc.scenario, 'scenario', fail);
  const geometry = requireObject(doc.geometry, 'geometry', fail);
  requireVector(geometry.payload_com, 'geometry.payload_com', 3, fail);
  requireNumber(geometry.robot_size, 'geometry.robot_size', fail);
  if (!Array.isArray(geometry.robots)) fail('geometry.robots is not a list');
  geometry.robots.forEach((robot, i) => {
    const path = `geometry.robots[${i}]`;
    requireObject(robot, path, fail);
    requireVector(robot.position, path + '.position', 3, fail);
    if (robot.grip !== null) requireVector(robot.grip, path + '.grip', 3, fail);
  });
  if (!Array.isArray(geometry.payload_parts) || geometry.payload_parts.length === 0) {
    fail('geometry.payload_parts is not a non-empty list');
  }
  geometry.payload_parts.forEach((part, i) => checkPart(part, `geometry.payload_parts[${i}]`, fail));
  // A moving target's reference: its target is the last waypoint (the scenario's target is then the waypoints).
  const reference = doc.reference === undefined ? null : checkReference(doc.reference, fail);
  const target = reference === null ? requireVector(scenario.target, 'scenario.target', 3, fail) : reference.waypoints.at(-1).position;
  if (geometry.obstacles !== undefined) {
    if (!Array.isArray(geometry.obstacles)) fail('geometry.obstacles is not a list');
    geometry.obstacles.forEach((obstacle, i) => {
      checkPart(obstacle, `geometry.obstacles[${i}]`, fail);
      requireString(obstacle.name, `geometry.obstacles[${i}].name`, fail);
    });
  }
  if (summary.obstacles !== undefined) checkObstacles(summary.obstacles, fail);
  // null where the theory predicts nothing (robot effects: a stuck robot, or none active).
  if (summary.predicted_error_norm !== null) requireNumber(summary.predicted_error_norm, 'summary.predicted_error_norm', fail);
  requireNumber(summary.final_error_norm, 'summary.final_error_norm', fail);
  if (summary.loads !== undefined) checkLoads(summary.loads, geometry.robots.length, fail);
  return {
    name: requireString(doc.name, 'name', fail),
    title: requireString(doc.title, 'title', fail),
    summary,
    scenario,
    massProperties: doc.mass_properties ?? null,
    geometry,
    target,
    reference,
  };
}

// The top-level `reference`: its waypoints, each with a time and a position.
function checkReference(reference, fail) {
  requireObject(reference, 'reference', fail);
  if (!Array.isArray(reference.waypoints) || reference.waypoints.length === 0) fail(`reference.waypoints is ${describe(reference.waypoints)}, expected a non-empty list`);
  reference.waypoints.forEach((waypoint, i) => {
    requireObject(waypoint, `reference.waypoints[${i}]`, fail);
    requireNumber(waypoint.time, `reference.waypoints[${i}].time`, fail);
    requireVector(waypoint.position, `reference.waypoints[${i}].position`, 3, fail);
  });
  requireString(reference.interpolation, 'reference.interpolation', fail);
  return reference;
}

// What the viewer reads of summary.obstacles: the least clearance and when, the outcome.
function checkObstacles(obstacles, fail) {
  requireObject(obstacles, 'summary.obstacles', fail);
  for (const key of ['min_clearance', 'min_clearance_time', 'contact_events', 'peak_normal_force']) requireNumber(obstacles[key], `summary.obstacles.${key}`, fail);
  if (obstacles.first_contact_time !== null) requireNumber(obstacles.first_contact_time, 'summary.obstacles.first_contact_time', fail);
  requireString(obstacles.outcome, 'summary.obstacles.outcome', fail);
}

function obstaclesOf(facts, clearance, own, between) {
  const safety = facts.scenario.safety?.clearance;
  return {
    clearance, contacts: own.contacts, contactStart: own.contactStart, between, shown: shownContacts(own, between),
    summary: facts.summary.obstacles, safetyClearance: typeof safety === 'number' ? safety : null,
  };
}

// The contacts each frame shows (the video draws the same): its own or,
// where it has none, those between it and the next frame, so that an impact
// shorter than the frames' spacing still shows.
export function shownContacts(own, between) {
  const count = own.contactStart.length - 1;
  const contacts = [];
  const contactStart = new Uint32Array(count + 1);
  for (let k = 0; k < count; k++) {
    const from = own.contactStart[k] < own.contactStart[k + 1] ? own : between;
    for (let c = from.contactStart[k]; c < from.contactStart[k + 1]; c++) contacts.push(from.contacts[c]);
    contactStart[k + 1] = contacts.length;
  }
  return { contacts, contactStart };
}

// No contacts in any of `count` frames.
function noContacts(count) {
  return { contacts: [], contactStart: new Uint32Array(count + 1) };
}

// One contact, checked: {obstacle, part, point} (the viewer draws where it is).
function readContact(entry, frame, path, facts, fail) {
  requireObject(entry, path, fail);
  const obstacleCount = facts.geometry.obstacles?.length ?? 0;
  if (!Number.isInteger(entry.obstacle) || entry.obstacle < 0 || entry.obstacle >= obstacleCount) fail(`${path}.obstacle is ${describe(entry.obstacle)}, expected an index into geometry.obstacles (0 to ${obstacleCount - 1})`);
  const robots = facts.geometry.robots.length;
  if (entry.part !== 'payload' && !(Number.isInteger(entry.part) && entry.part >= 0 && entry.part < robots)) fail(`${path}.part is ${describe(entry.part)}, expected "payload" or a robot index (0 to ${robots - 1})`);
  return { frame, obstacle: entry.obstacle, part: entry.part, point: requireVector(entry.point, path + '.point', 3, fail) };
}

// frames.contacts (or frames.contacts_between, `key`) of a trajectory file: per frame a list of contacts.
function contactsFromFrames(rows, key, count, facts, fail) {
  if (!Array.isArray(rows) || rows.length !== count) fail(`${key} is ${describe(rows)}, expected a list of frames.count = ${count} lists`);
  const contacts = [];
  const contactStart = new Uint32Array(count + 1);
  rows.forEach((row, k) => {
    if (!Array.isArray(row)) fail(`${key}[${k}] is ${describe(row)}, expected a list`);
    row.forEach((entry, j) => contacts.push(readContact(entry, k, `${key}[${k}][${j}]`, facts, fail)));
    contactStart[k + 1] = contacts.length;
  });
  return { contacts, contactStart };
}

// frames.contacts (or frames.contacts_between, `key`) of a packed header:
// every contact as {frame, obstacle, part, point}, in frame order.
function contactsFromPacked(list, key, count, facts, fail) {
  if (!Array.isArray(list)) fail(`${key} is ${describe(list)}, expected a list`);
  const contactStart = new Uint32Array(count + 1);
  const contacts = list.map((entry, j) => {
    const path = `${key}[${j}]`;
    const frame = entry?.frame;
    if (!Number.isInteger(frame) || frame < 0 || frame >= count || (j > 0 && frame < list[j - 1].frame)) fail(`${path}.frame is ${describe(frame)}, expected a frame index, in order`);
    contactStart[frame + 1] = j + 1;
    return readContact(entry, frame, path, facts, fail);
  });
  for (let k = 1; k <= count; k++) contactStart[k] = Math.max(contactStart[k], contactStart[k - 1]);
  return { contacts, contactStart };
}

// What the viewer needs of `video_schedule` to follow the video, or null
// when the run has none (packed files written before it existed have no key).
function readVideoSchedule(schedule, fail) {
  if (schedule === undefined || schedule === null) return null;
  requireObject(schedule, 'video_schedule', fail);
  const file = requireString(schedule.file, 'video_schedule.file', fail);
  for (const key of ['fps', 'frames']) requireCount(schedule[key], `video_schedule.${key}`, fail);
  const firstTime = requireNumber(schedule.first_time, 'video_schedule.first_time', fail);
  const lastTime = requireNumber(schedule.last_time, 'video_schedule.last_time', fail);
  // Frames between equal times would all show one moment: no clock could follow them.
  if (schedule.frames > 1 ? !(lastTime > firstTime) : lastTime < firstTime) {
    fail(`video_schedule.last_time is ${lastTime}, expected ${schedule.frames > 1 ? 'more than' : 'at least'} first_time = ${firstTime}`);
  }
  return { file, fps: schedule.fps, frames: schedule.frames, firstTime, lastTime };
}

// What the viewer reads of summary.loads: a grip point per robot, and per
// robot its peak |F_i| and when; the peak ‖F_int‖ and when.
function checkLoads(loads, robotCount, fail) {
  requireObject(loads, 'summary.loads', fail);
  for (const [key, length] of [['grip_points', robotCount], ['robots', robotCount]]) {
    if (!Array.isArray(loads[key]) || loads[key].length !== length) {
      fail(`summary.loads.${key} is ${describe(loads[key])}, expected a list of ${length} (one per robot)`);
    }
  }
  loads.grip_points.forEach((point, i) => requireVector(point, `summary.loads.grip_points[${i}]`, 3, fail));
  loads.robots.forEach((robot, i) => {
    requireObject(robot, `summary.loads.robots[${i}]`, fail);
    for (const key of ['peak_grip_force', 'peak_grip_force_time']) requireNumber(robot[key], `summary.loads.robots[${i}].${key}`, fail);
  });
  for (const key of ['peak_internal_force', 'peak_internal_force_time']) requireNumber(loads[key], `summary.loads.${key}`, fail);
}

// A payload part, or an obstacle (the same keys, posed in the world).
function checkPart(part, path, fail) {
  requireObject(part, path, fail);
  const kind = part.type;
  requireVector(part.position, path + '.position', 3, fail);
  requireVector(part.orientation, path + '.orientation', 4, fail);
  switch (kind) {
    case 'box': requireVector(part.size, path + '.size', 3, fail); break;
    case 'sphere': requireNumber(part.radius, path + '.radius', fail); break;
    case 'cylinder':
      requireNumber(part.radius, path + '.radius', fail);
      requireNumber(part.length, path + '.length', fail);
      if (!['x', 'y', 'z'].includes(part.axis)) fail(`${path}.axis is ${JSON.stringify(part.axis)}, expected "x", "y" or "z"`);
      break;
    case 'mesh': {
      if (!Array.isArray(part.vertices)) fail(path + '.vertices is not a list');
      if (!Array.isArray(part.triangles)) fail(path + '.triangles is not a list');
      part.vertices.forEach((v, i) => requireVector(v, `${path}.vertices[${i}]`, 3, fail));
      const vertexCount = part.vertices.length;
      part.triangles.forEach((triangle, i) => {
        requireVector(triangle, `${path}.triangles[${i}]`, 3, fail);
        if (!triangle.every((index) => Number.isInteger(index) && index >= 0 && index < vertexCount)) {
          fail(`${path}.triangles[${i}] is ${JSON.stringify(triangle)}: indices must be integers in [0, ${vertexCount})`);
        }
      });
      break;
    }
    default: fail(`${path}.type is ${JSON.stringify(kind)}, expected "box", "sphere", "cylinder" or "mesh"`);
  }
}

// A Run with room for `count` frames, none of them filled yet.
function makeRun(facts, count, robotCount, positionRange, samples) {
  return { ...facts, count, robotCount, positionRange, ...samples,
    euler: new Float32Array(count * 3), errorNorm: new Float32Array(count), loadedCount: 0 };
}

// Checks the times of frames [begin, end) and adds what the plots show:
// Euler angles (roll and yaw unwrapped from the frame before) and |e_o|, to
// the target or a moving target's r(t).
function deriveFrames(run, begin, end, fail) {
  const { t, position, orientation, euler, errorNorm, referencePosition } = run;
  let [tx, ty, tz] = run.target;
  for (let k = begin; k < end; k++) {
    if (referencePosition) [tx, ty, tz] = referencePosition.subarray(k * 3, k * 3 + 3);
    if (k > 0 && !(t[k] > t[k - 1])) fail(`frames.t is not increasing at frame ${k} (${t[k - 1]} then ${t[k]})`);
    eulerFromQuaternion(orientation, k * 4, euler, k * 3);
    if (k > 0) {
      for (const axis of [0, 2]) euler[k * 3 + axis] = unwrapped(euler[k * 3 + axis], euler[(k - 1) * 3 + axis]);
    }
    const dx = position[k * 3] - tx, dy = position[k * 3 + 1] - ty, dz = position[k * 3 + 2] - tz;
    errorNorm[k] = Math.sqrt(dx * dx + dy * dy + dz * dz);
  }
}

// [roll φ, pitch θ, yaw ψ] of R = Rz(ψ)·Ry(θ)·Rx(φ) from the quaternion [x, y, z, w].
export function eulerFromQuaternion(q, offset, out, outOffset) {
  const x = q[offset], y = q[offset + 1], z = q[offset + 2], w = q[offset + 3];
  out[outOffset] = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  out[outOffset + 1] = Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x))));
  out[outOffset + 2] = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

// The angle `angle` moved by whole turns to be nearest `previous`: removes
// the 2π jumps of roll and yaw between consecutive frames, so that a payload
// turning past ±π draws a continuous curve, as in the paper's figures.
function unwrapped(angle, previous) {
  return angle + 2 * Math.PI * Math.round((previous - angle) / (2 * Math.PI));
}

// The box around the points (xyz, flat): { min: [x, y, z], max: [x, y, z] }.
function rangeOf(points) {
  const min = [Infinity, Infinity, Infinity], max = [-Infinity, -Infinity, -Infinity];
  for (let i = 0; i < points.length; i += 3) {
    for (let j = 0; j < 3; j++) {
      min[j] = Math.min(min[j], points[i + j]);
      max[j] = Math.max(max[j], points[i + j]);
    }
  }
  return { min, max };
}

// Copies nested arrays of `count` rows, each of shape `inner`, into one typed array.
function flattenColumn(rows, path, count, inner, ArrayType, fail) {
  if (!Array.isArray(rows)) fail(`${path} is not a list`);
  if (rows.length !== count) fail(`${path} has ${rows.length} entries, expected frames.count = ${count}`);
  const rowSize = inner.reduce((a, b) => a * b, 1);
  const out = new ArrayType(count * rowSize);
  if (inner.length === 0) {
    for (let k = 0; k < count; k++) out[k] = checkedNumber(rows[k], `${path}[${k}]`, fail);
  } else if (inner.length === 1) {
    const width = inner[0];
    for (let k = 0; k < count; k++) copyRow(rows[k], width, out, k * width, `${path}[${k}]`, fail);
  } else {
    const [outer, width] = inner;
    for (let k = 0; k < count; k++) {
      const row = rows[k];
      if (!Array.isArray(row) || row.length !== outer) {
        fail(`${path}[${k}] should be a list of ${outer} entries (one per robot), got ${describe(row)}`);
      }
      for (let i = 0; i < outer; i++) copyRow(row[i], width, out, (k * outer + i) * width, `${path}[${k}][${i}]`, fail);
    }
  }
  return out;
}

function copyRow(row, width, out, offset, path, fail) {
  if (!Array.isArray(row) || row.length !== width) fail(`${path} should be a list of ${width} numbers, got ${describe(row)}`);
  for (let j = 0; j < width; j++) out[offset + j] = checkedNumber(row[j], `${path}[${j}]`, fail);
}

function checkedNumber(value, path, fail) {
  if (typeof value !== 'number') fail(`${path} is ${describe(value)}, expected a number`);
  return value;
}

// Standard base64 (a standalone page's inlined frames) as bytes.
export function decodeBase64(text, source) {
  try {
    if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(text);
    const binary = atob(text);
    const bytes = new Uint8Array(binary.length);
    for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
    return bytes;
  } catch (error) {
    throw new RunFormatError(`${source}: the inlined frames are not valid base64 (${error.message})`);
  }
}

function requireObject(value, path, fail) {
  if (value === null || typeof value !== 'object' || Array.isArray(value)) fail(`${path} is ${describe(value)}, expected an object`);
  return value;
}

function requireString(value, path, fail) {
  if (typeof value !== 'string') fail(`${path} is ${describe(value)}, expected a string`);
  return value;
}

function requireNumber(value, path, fail) {
  if (typeof value !== 'number') fail(`${path} is ${describe(value)}, expected a number`);
  return value;
}

function requireCount(value, path, fail) {
  if (!Number.isInteger(value) || value < 1) fail(`${path} is ${describe(value)}, expected a whole number ≥ 1`);
  return value;
}

function requireVector(value, path, length, fail) {
  if (!Array.isArray(value) || value.length !== length || !value.every((v) => typeof v === 'number')) {
    fail(`${path} is ${describe(value)}, expected a list of ${length} numbers`);
  }
  return value;
}

// A short description of a wrong value for an error message.
function describe(value) {
  if (value === undefined) return 'missing';
  const text = JSON.stringify(value);
  return text.length > 60 ? text.slice(0, 57) + '...' : text;
}
