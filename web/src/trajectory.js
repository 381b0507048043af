// Turns a trajectory document into a Run: the fixed facts as given, and the
// samples the viewer draws as flat typed arrays (no per-frame objects, so a
// 36,000-frame run stays cheap to hold and to play).
//
// Two inputs give the same Run:
// - `cotransport.trajectory/1` (docs/trajectory-format.md), frames as nested arrays;
// - `cotransport.packed-trajectory/1` (docs/web-viewer.md): the same facts with
//   only the drawn columns, packed as base64 little-endian floats. The site
//   serves it beside each trajectory and a standalone page inlines it; it is
//   several times smaller and quicker to read than the nested arrays. It may
//   carry `video_schedule`, the schedule of the run's rendered video, which
//   becomes `run.videoSchedule` (null when there is none, and for a
//   trajectory file).

export const TRAJECTORY_FORMAT = 'cotransport.trajectory/1';
export const PACKED_FORMAT = 'cotransport.packed-trajectory/1';

// A file the viewer cannot show; the message names the file and the field.
export class RunFormatError extends Error {
  name = 'RunFormatError';
}

// Parses `text` (the contents of `source`, a file name or URL) into a Run.
export function parseRunText(text, source) {
  let doc;
  try {
    doc = JSON.parse(text);
  } catch (error) {
    throw new RunFormatError(`${source}: not valid JSON (${error.message})`);
  }
  return runFromDocument(doc, source);
}

export function runFromDocument(doc, source) {
  const fail = (message) => { throw new RunFormatError(`${source}: ${message}`); };
  if (doc === null || typeof doc !== 'object' || Array.isArray(doc)) {
    fail('not a cotransport trajectory (expected a JSON object with "format": "' + TRAJECTORY_FORMAT + '")');
  }
  const format = doc.format;
  if (format === PACKED_FORMAT) return runFromPacked(doc, fail);
  if (format === TRAJECTORY_FORMAT) return runFromTrajectory(doc, fail);
  if (typeof format === 'string' && format.startsWith('cotransport.trajectory/')) {
    fail(`format is "${format}"; this viewer reads "${TRAJECTORY_FORMAT}" only`);
  }
  fail(`not a cotransport trajectory: "format" is ${JSON.stringify(format) ?? 'missing'}, expected "${TRAJECTORY_FORMAT}"`);
}

function runFromTrajectory(doc, fail) {
  const facts = readFacts(doc, fail);
  const frames = requireObject(doc.frames, 'frames', fail);
  const count = requireCount(frames.count, 'frames.count', fail);
  const robotCount = facts.geometry.robots.length;
  return finishRun({ ...facts, videoSchedule: null }, {
    count,
    t: flattenColumn(frames.t, 'frames.t', count, [], Float64Array, fail),
    position: flattenColumn(frames.payload_position, 'frames.payload_position', count, [3], Float32Array, fail),
    orientation: flattenColumn(frames.payload_orientation, 'frames.payload_orientation', count, [4], Float32Array, fail),
    robots: flattenColumn(frames.robot_positions, 'frames.robot_positions', count, [robotCount, 3], Float32Array, fail),
  }, fail);
}

function runFromPacked(doc, fail) {
  const trajectory = requireObject(doc.trajectory, 'trajectory', fail);
  const facts = readFacts(trajectory, (message) => fail('trajectory.' + message));
  const videoSchedule = readVideoSchedule(doc.video_schedule, fail);
  const frames = requireObject(doc.frames, 'frames', fail);
  const count = requireCount(frames.count, 'frames.count', fail);
  const robotCount = facts.geometry.robots.length;
  return finishRun({ ...facts, videoSchedule }, {
    count,
    t: decodeColumn(frames.t, 'frames.t', count, Float64Array, fail),
    position: decodeColumn(frames.payload_position, 'frames.payload_position', count * 3, Float32Array, fail),
    orientation: decodeColumn(frames.payload_orientation, 'frames.payload_orientation', count * 4, Float32Array, fail),
    robots: decodeColumn(frames.robot_positions, 'frames.robot_positions', count * robotCount * 3, Float32Array, fail),
  }, fail);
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
  requireVector(scenario.target, 'scenario.target', 3, fail);
  requireNumber(summary.predicted_error_norm, 'summary.predicted_error_norm', fail);
  requireNumber(summary.final_error_norm, 'summary.final_error_norm', fail);
  return {
    name: requireString(doc.name, 'name', fail),
    title: requireString(doc.title, 'title', fail),
    summary,
    scenario,
    massProperties: doc.mass_properties ?? null,
    geometry,
    target: scenario.target,
  };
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

function checkPart(part, path, fail) {
  requireObject(part, path, fail);
  requireVector(part.position, path + '.position', 3, fail);
  requireVector(part.orientation, path + '.orientation', 4, fail);
  switch (part.type) {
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
    default: fail(`${path}.type is ${JSON.stringify(part.type)}, expected "box", "sphere", "cylinder" or "mesh"`);
  }
}

// Adds what the plots show and the viewer needs to look up time quickly.
function finishRun(facts, samples, fail) {
  const { count, t } = samples;
  for (let k = 1; k < count; k++) {
    if (!(t[k] > t[k - 1])) fail(`frames.t is not increasing at frame ${k} (${t[k - 1]} then ${t[k]})`);
  }
  const euler = new Float32Array(count * 3);
  const errorNorm = new Float32Array(count);
  const [tx, ty, tz] = facts.target;
  const { position, orientation } = samples;
  for (let k = 0; k < count; k++) {
    eulerFromQuaternion(orientation, k * 4, euler, k * 3);
    const dx = position[k * 3] - tx, dy = position[k * 3 + 1] - ty, dz = position[k * 3 + 2] - tz;
    errorNorm[k] = Math.sqrt(dx * dx + dy * dy + dz * dz);
  }
  unwrapAngles(euler, count);
  return { ...facts, ...samples, robotCount: facts.geometry.robots.length, euler, errorNorm };
}

// [roll φ, pitch θ, yaw ψ] of R = Rz(ψ)·Ry(θ)·Rx(φ) from the quaternion [x, y, z, w].
export function eulerFromQuaternion(q, offset, out, outOffset) {
  const x = q[offset], y = q[offset + 1], z = q[offset + 2], w = q[offset + 3];
  out[outOffset] = Math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  out[outOffset + 1] = Math.asin(Math.max(-1, Math.min(1, 2 * (w * y - z * x))));
  out[outOffset + 2] = Math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
}

// Removes the 2π jumps of roll and yaw between consecutive frames, so that a
// payload turning past ±π draws a continuous curve, as in the paper's figures.
function unwrapAngles(euler, count) {
  for (const axis of [0, 2]) {
    let offset = 0;
    for (let k = 1; k < count; k++) {
      const raw = euler[k * 3 + axis] + offset;
      const step = raw - euler[(k - 1) * 3 + axis];
      if (step > Math.PI) offset -= 2 * Math.PI;
      else if (step < -Math.PI) offset += 2 * Math.PI;
      euler[k * 3 + axis] += offset;
    }
  }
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

function decodeColumn(text, path, length, ArrayType, fail) {
  if (typeof text !== 'string') fail(`${path} is not a base64 string`);
  let bytes;
  try {
    bytes = decodeBase64(text);
  } catch (error) {
    fail(`${path} is not valid base64 (${error.message})`);
  }
  const expected = length * ArrayType.BYTES_PER_ELEMENT;
  if (bytes.length !== expected) fail(`${path} holds ${bytes.length} bytes, expected ${expected}`);
  return new ArrayType(bytes.buffer, bytes.byteOffset, length);
}

function decodeBase64(text) {
  if (typeof Uint8Array.fromBase64 === 'function') return Uint8Array.fromBase64(text);
  const binary = atob(text);
  const bytes = new Uint8Array(binary.length);
  for (let i = 0; i < binary.length; i++) bytes[i] = binary.charCodeAt(i);
  return bytes;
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
