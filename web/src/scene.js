// The 3D scene, drawn as in the paper's figures: payload light blue in its
// real shape, robots as gray cubes, black arms from each robot centre to its
// grip point, the payload centre of mass path as a red dashed line, and the
// target. Data stay Z-up; one rotation at the scene root turns them into
// three.js's Y-up world.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import { locateFrame, makeFrameCursor } from './playback.js';

const PAYLOAD_COLOR = 0x9ad0ec;
const ROBOT_COLOR = 0x8c8c8c;
const ARM_COLOR = 0x111111;
const BACKGROUND = 0xffffff;

export class Scene3D {
  // `runs` with one path colour each (CSS colour strings).
  constructor(canvas, runs, pathColors) {
    this.renderer = new THREE.WebGLRenderer({ canvas, antialias: true });
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(BACKGROUND);
    this.scene = new THREE.Scene();
    this.root = new THREE.Group();
    this.root.rotation.x = -Math.PI / 2;  // data Z-up → three.js Y-up, once
    this.scene.add(this.root);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 10, 6);
    this.scene.add(sun);

    // Compared runs often start in the same place: later payloads are see-through so the first stays visible.
    this.runViews = runs.map((run, i) => new RunView(run, pathColors[i], i === 0 ? 1 : 0.45, this.root));
    const bounds = new THREE.Box3();
    for (const view of this.runViews) bounds.union(view.bounds);
    this.addGridAndAxes(bounds);

    this.camera = new THREE.PerspectiveCamera(40, 1, 0.01, 1000);
    this.controls = new OrbitControls(this.camera, canvas);
    this.frameCamera(bounds);
    this.dirty = true;
    this.controls.addEventListener('change', () => { this.dirty = true; });
  }

  addGridAndAxes(bounds) {
    const size = bounds.getSize(new THREE.Vector3());
    const extent = Math.max(size.x, size.y, size.z, 1);
    const cell = niceStep(extent / 8);
    const divisions = Math.ceil((extent * 1.3) / cell / 2) * 2;
    const grid = new THREE.GridHelper(cell * divisions, divisions, 0xb0b0b0, 0xdedede);
    grid.rotation.x = Math.PI / 2;  // GridHelper lies in its own XZ plane; put it in the data's XY plane
    const center = bounds.getCenter(new THREE.Vector3());
    grid.position.set(snap(center.x, cell), snap(center.y, cell), 0);
    this.root.add(grid);
    const axes = new THREE.AxesHelper(cell * 2);  // x red, y green, z blue
    this.root.add(axes);
  }

  frameCamera(bounds) {
    const center = bounds.getCenter(new THREE.Vector3());
    const radius = Math.max(bounds.getSize(new THREE.Vector3()).length() / 2, 0.5);
    // The bounding sphere just fills the view's height; its corners are mostly empty, so come a bit closer.
    const distance = (radius / Math.sin(THREE.MathUtils.degToRad(this.camera.fov / 2))) * 0.8;
    // Looking from +x, −y, above, like the paper's snapshots; given in the data's Z-up frame.
    const direction = new THREE.Vector3(1.0, -1.4, 0.9).normalize();
    const eye = center.clone().addScaledVector(direction, distance);
    this.root.updateMatrixWorld();
    this.camera.position.copy(this.root.localToWorld(eye));
    this.controls.target.copy(this.root.localToWorld(center.clone()));
    this.camera.near = distance / 100;
    this.camera.far = distance * 20;
    this.camera.updateProjectionMatrix();
    this.controls.update();
  }

  resize(width, height) {
    this.renderer.setSize(width, height, false);
    this.camera.aspect = width / Math.max(height, 1);
    this.camera.updateProjectionMatrix();
    this.dirty = true;
  }

  // Draws each run's path through all of its frames loaded so far.
  updatePaths() {
    for (const view of this.runViews) view.updatePath();
    this.dirty = true;
  }

  // Poses every run at simulated time `time`.
  setTime(time) {
    for (const view of this.runViews) view.setTime(time);
    this.dirty = true;
  }

  // Draws if something changed since the last draw.
  renderIfDirty() {
    if (!this.dirty) return;
    this.renderer.render(this.scene, this.camera);
    this.dirty = false;
  }

  // Frees the GPU resources; the canvas is not drawn on again.
  dispose() {
    this.controls.dispose();
    this.scene.traverse((object) => {
      object.geometry?.dispose();
      object.material?.dispose();
    });
    this.renderer.dispose();
  }

  // The payload's world position of run `i` as drawn now (data frame), for tests.
  payloadPosition(i) {
    return this.runViews[i].payload.position.toArray();
  }
}

// One run's objects in the scene.
class RunView {
  constructor(run, pathColor, payloadOpacity, root) {
    this.run = run;
    this.cursor = makeFrameCursor();
    const { geometry } = run;
    this.com = new THREE.Vector3().fromArray(geometry.payload_com);

    this.payload = new THREE.Group();
    const payloadMaterial = new THREE.MeshLambertMaterial({
      color: PAYLOAD_COLOR, transparent: payloadOpacity < 1, opacity: payloadOpacity, depthWrite: payloadOpacity === 1 });
    for (const part of geometry.payload_parts) this.payload.add(makePartMesh(part, payloadMaterial));
    root.add(this.payload);

    // Identical robots share one geometry and one material.
    const robotGeometry = new THREE.BoxGeometry(geometry.robot_size, geometry.robot_size, geometry.robot_size);
    const robotMaterial = new THREE.MeshLambertMaterial({ color: ROBOT_COLOR });
    this.robots = geometry.robots.map(() => {
      const mesh = new THREE.Mesh(robotGeometry, robotMaterial);
      root.add(mesh);
      return mesh;
    });

    // Arms: a unit cylinder along Y, stretched between robot centre and grip each frame.
    const armGeometry = new THREE.CylinderGeometry(1, 1, 1, 8);
    const armMaterial = new THREE.MeshLambertMaterial({ color: ARM_COLOR });
    const armRadius = geometry.robot_size * 0.06;
    this.arms = [];
    geometry.robots.forEach((robot, i) => {
      if (robot.grip === null) return;
      const mesh = new THREE.Mesh(armGeometry, armMaterial);
      mesh.scale.set(armRadius, 1, armRadius);
      root.add(mesh);
      this.arms.push({ mesh, robotIndex: i, grip: new THREE.Vector3().fromArray(robot.grip).sub(this.com) });
    });

    // The path of O through the frames loaded so far (updatePath). The camera
    // is framed on the run's whole range of positions, known before its frames.
    const { min, max } = run.positionRange;
    this.bounds = new THREE.Box3(new THREE.Vector3().fromArray(min), new THREE.Vector3().fromArray(max));
    this.extent = Math.max(this.bounds.getSize(new THREE.Vector3()).length(), 0.5);
    const dash = this.extent / 120;
    this.path = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineDashedMaterial({ color: pathColor, dashSize: dash, gapSize: dash * 0.8 }));
    root.add(this.path);
    this.updatePath();

    const targetSize = geometry.robot_size * 0.6;
    const target = new THREE.Mesh(new THREE.OctahedronGeometry(targetSize / 2), new THREE.MeshBasicMaterial({ color: pathColor, wireframe: true }));
    target.position.fromArray(run.target);
    root.add(target);
    this.bounds.expandByPoint(target.position);
    // Room for the payload and robots around the path.
    this.bounds.expandByScalar(payloadRadius(geometry) + geometry.robot_size);

    // Scratch objects for setTime, allocated once.
    this.q0 = new THREE.Quaternion();
    this.q1 = new THREE.Quaternion();
    this.o0 = new THREE.Vector3();
    this.o1 = new THREE.Vector3();
    this.r1 = new THREE.Vector3();
    this.gripWorld = new THREE.Vector3();
    this.armAxis = new THREE.Vector3();
    this.up = new THREE.Vector3(0, 1, 0);
    this.setTime(0);
  }

  // Draws the path through the frames loaded so far, thinned to what shows:
  // a settling payload leaves thousands of points within a pixel of each
  // other, and every segment costs a software renderer time on every frame drawn.
  updatePath() {
    const { run } = this;
    const points = thinPath(run.position.subarray(0, run.loadedCount * 3), this.extent / 2000);
    this.path.geometry.dispose();
    this.path.geometry = new THREE.BufferGeometry();
    this.path.geometry.setAttribute('position', new THREE.BufferAttribute(points, 3));
    this.path.computeLineDistances();
  }

  setTime(time) {
    const { run } = this;
    const { index: a, next: b, alpha } = locateFrame(run.t, time, this.cursor);
    const q = this.payload.quaternion;
    // Consecutive quaternions share a hemisphere (trajectory format), so slerp directly.
    this.q0.fromArray(run.orientation, a * 4);
    this.q1.fromArray(run.orientation, b * 4);
    q.slerpQuaternions(this.q0, this.q1, alpha);
    const centre = this.o0.fromArray(run.position, a * 3).lerp(this.o1.fromArray(run.position, b * 3), alpha);
    // Payload frame origin = O − R·O_P.
    this.payload.position.copy(this.com).applyQuaternion(q).negate().add(centre);

    const n = run.robotCount;
    for (let i = 0; i < n; i++) {
      const robot = this.robots[i];
      robot.position.fromArray(run.robots, (a * n + i) * 3).lerp(this.r1.fromArray(run.robots, (b * n + i) * 3), alpha);
      robot.quaternion.copy(q);  // rigidly attached: turns with the payload
    }
    for (const arm of this.arms) {
      const start = this.robots[arm.robotIndex].position;
      const grip = this.gripWorld.copy(arm.grip).applyQuaternion(q).add(centre);
      const axis = this.armAxis.subVectors(grip, start);
      const length = axis.length();
      arm.mesh.position.addVectors(start, grip).multiplyScalar(0.5);
      arm.mesh.scale.y = Math.max(length, 1e-9);
      if (length > 0) arm.mesh.quaternion.setFromUnitVectors(this.up, axis.divideScalar(length));
    }
  }
}

function makePartMesh(part, material) {
  let geometry;
  switch (part.type) {
    case 'box':
      geometry = new THREE.BoxGeometry(part.size[0], part.size[1], part.size[2]);
      break;
    case 'sphere':
      geometry = new THREE.SphereGeometry(part.radius, 48, 24);
      break;
    case 'cylinder':
      geometry = new THREE.CylinderGeometry(part.radius, part.radius, part.length, 48);
      // three.js cylinders run along Y; turn to the part's axis.
      if (part.axis === 'x') geometry.rotateZ(-Math.PI / 2);
      if (part.axis === 'z') geometry.rotateX(Math.PI / 2);
      break;
    case 'mesh':
      geometry = new THREE.BufferGeometry();
      geometry.setAttribute('position', new THREE.Float32BufferAttribute(part.vertices.flat(), 3));
      geometry.setIndex(part.triangles.flat());
      geometry.computeVertexNormals();
      break;
  }
  const mesh = new THREE.Mesh(geometry, material);
  mesh.position.fromArray(part.position);
  mesh.quaternion.fromArray(part.orientation);
  return mesh;
}

// Distance from the payload frame origin that holds every part, for framing the camera.
function payloadRadius(geometry) {
  let radius = 0;
  const com = new THREE.Vector3().fromArray(geometry.payload_com);
  for (const robot of geometry.robots) radius = Math.max(radius, com.distanceTo(new THREE.Vector3().fromArray(robot.position)));
  for (const part of geometry.payload_parts) {
    const centre = com.distanceTo(new THREE.Vector3().fromArray(part.position));
    let reach = 0;
    if (part.type === 'box') reach = Math.hypot(...part.size) / 2;
    if (part.type === 'sphere') reach = part.radius;
    if (part.type === 'cylinder') reach = Math.hypot(part.radius, part.length / 2);
    if (part.type === 'mesh') for (const v of part.vertices) reach = Math.max(reach, Math.hypot(...v));
    radius = Math.max(radius, centre + reach);
  }
  return radius;
}

// The points (xyz, flat) with each one closer than `minStep` to the last kept
// one left out; the first and the last are always kept.
function thinPath(points, minStep) {
  const count = points.length / 3;
  const kept = new Float32Array(points.length);
  let n = 0;
  const keep = (k) => {
    kept.set(points.subarray(k * 3, k * 3 + 3), n * 3);
    n++;
  };
  keep(0);
  for (let k = 1; k < count - 1; k++) {
    const dx = points[k * 3] - kept[(n - 1) * 3];
    const dy = points[k * 3 + 1] - kept[(n - 1) * 3 + 1];
    const dz = points[k * 3 + 2] - kept[(n - 1) * 3 + 2];
    if (dx * dx + dy * dy + dz * dz >= minStep * minStep) keep(k);
  }
  if (count > 1) keep(count - 1);
  return kept.slice(0, n * 3);
}

// 1, 2 or 5 times a power of ten, at least `value`.
function niceStep(value) {
  const power = 10 ** Math.floor(Math.log10(value));
  for (const m of [1, 2, 5, 10]) if (m * power >= value) return m * power;
  return 10 * power;
}

function snap(value, step) {
  return Math.round(value / step) * step;
}
