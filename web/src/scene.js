// The 3D scene, drawn as the video draws it (one look for both: web/look.json,
// see docs/rendering.md#one-look): payload light blue in its real shape,
// robots as gray cubes, black arms from each robot centre to its grip point
// with a gripper block there, the payload centre of mass path as a dashed
// line, a grid on a floor under the run, an x/y/z triad and a dashed drop
// line at the foot of the target, and the target as a ring and cross drawn
// over everything. Data stay Z-up; one rotation at the scene root turns them
// into three.js's Y-up world. A run with robot effects also gets a thrust
// arrow on every robot (the applied force from its centre, look.thrust's
// scale, drawn over the solids; clipped ones in the warning colour), and failed robots take the
// colour of their state (look.failed) from the frame their fault acted. A run
// with gripper loads gets a grip-force arrow at every grip point (F_i from
// g_i, at the scale loads.js works out, as the video's) and its active robots
// coloured by their load |F_i| against the run's peak (look.grip.load_colors);
// setLoadDisplay() turns either off. A run with obstacles gets them drawn
// see-through (look.obstacle) and its contacts flashed where and when they
// happen (look.contact: a disc while in force, then a ring that widens and
// fades over look.contact.flash seconds of playback); a run with a moving target gets its
// reference path whole (look.reference_path) and a ring at r(t) now.

import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';
import look from '../look.json' with { type: 'json' };
import { locateFrame, makeFrameCursor } from './playback.js';
import { ROBOT_STATES } from './effects.js';
import { gripNewtonsPerMetre, loadColour, peakGripForce } from './loads.js';
import { Arrows, Dots, Instances, Lines, Rods } from './instances.js';
import { ENVELOPE_ABOVE } from './robot_envelope.js';
import { createRenderer } from './renderer.js';

// The target marker's size as the video draws it: ring radius 9 pixels at 720 rows, arms 1.7 radii.
const TARGET_RING_FRACTION = 9 / 720;
// The camera's vertical field of view (degrees).
const CAMERA_FOV = 40;

export class Scene3D {
  // `runs` with one path colour each (CSS colour strings), drawn on `canvas`
  // or on the fresh canvas put in its place (renderer.domElement).
  constructor(canvas, runs, pathColors) {
    // Multisampled only on a GPU; its canvas may be a fresh one (renderer.js).
    this.renderer = createRenderer(canvas);
    this.renderer.setPixelRatio(window.devicePixelRatio);
    this.renderer.setClearColor(look.background);
    this.scene = new THREE.Scene();
    this.root = new THREE.Group();
    this.root.rotation.x = -Math.PI / 2;  // data Z-up → three.js Y-up, once
    this.scene.add(this.root);
    this.scene.add(new THREE.HemisphereLight(0xffffff, 0x667788, 2.2));
    const sun = new THREE.DirectionalLight(0xffffff, 1.6);
    sun.position.set(3, 10, 6);
    this.scene.add(sun);

    // One grip-arrow scale for every run shown, so that compared arrows compare
    // (for one run, the video's): from the largest peak and team.
    const withLoads = runs.filter((run) => run.loads);
    this.gripNewtonsPerMetre = withLoads.length === 0 ? null : gripNewtonsPerMetre(
      Math.max(...withLoads.map(peakGripForce)), Math.max(...withLoads.map((run) => teamRadius(run.geometry))));
    // Compared runs often start in the same place: later payloads are see-through so the first stays visible.
    this.runViews = runs.map((run, i) => new RunView(run, pathColors[i], i === 0 ? 1 : 0.45, this.root, this.gripNewtonsPerMetre));
    const bounds = new THREE.Box3();
    for (const view of this.runViews) bounds.union(view.bounds);
    this.camera = new THREE.PerspectiveCamera(CAMERA_FOV, 1, 0.01, 1000);
    this.addFloorAndTargets(runs);

    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.frameCamera(bounds);
    this.dirty = true;
    this.controls.addEventListener('change', () => { this.dirty = true; });
  }

  // As the video's scene_layout(): the floor at the lowest point the team
  // reaches, a grid of a round step over the run's extent, the triad and the
  // drop line at the foot of the (first) target.
  addFloorAndTargets(runs) {
    const bounds = new THREE.Box3();
    for (const run of runs) bounds.union(sceneBounds(run));
    const size = bounds.getSize(new THREE.Vector3());
    const step = niceStepAtMost(Math.max(size.x, size.y, 1e-3) / look.floor.cells);
    const floor = bounds.min.z;
    const low = [Math.floor(bounds.min.x / step) * step, Math.floor(bounds.min.y / step) * step];
    const high = [Math.ceil(bounds.max.x / step) * step, Math.ceil(bounds.max.y / step) * step];
    const points = [];
    for (let i = 0; i <= Math.round((high[0] - low[0]) / step); i++) {
      const x = low[0] + i * step;
      points.push(x, low[1], floor, x, high[1], floor);
    }
    for (let j = 0; j <= Math.round((high[1] - low[1]) / step); j++) {
      const y = low[1] + j * step;
      points.push(low[0], y, floor, high[0], y, floor);
    }
    this.root.add(lineSegments(points, new THREE.LineBasicMaterial({ color: look.floor.grid_color })));

    const target = runs[0].target;
    for (let axis = 0; axis < 3; axis++) {
      const tip = [target[0], target[1], floor];
      tip[axis] += step;
      this.root.add(lineSegments([target[0], target[1], floor, ...tip], new THREE.LineBasicMaterial({ color: look.axes.colors[axis] })));
    }
    const dash = look.path.dash * Math.max(size.length(), 1e-3) * 0.6;
    for (const run of runs) {
      const [x, y, z] = run.target;
      const drop = lineSegments([x, y, floor, x, y, z], new THREE.LineDashedMaterial({ color: look.target.color, dashSize: dash * 0.55, gapSize: dash * 0.45 }));
      drop.computeLineDistances();
      this.root.add(drop);
      this.root.add(targetMarker(run.target, this.camera.fov));
    }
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

  // Poses every run at simulated time `time`, played at `speed` simulated
  // seconds per second: a contact's ring lasts look.contact.flash seconds
  // of playback, so look.contact.flash × speed simulated seconds.
  setTime(time, speed = this.speed ?? 1) {
    this.time = time;
    this.speed = speed;
    for (const view of this.runViews) view.setTime(time, look.contact.flash * speed);
    this.dirty = true;
  }

  // Shows or hides the grip-force arrows and the robots' load colours.
  setLoadDisplay({ arrows, colours }) {
    for (const view of this.runViews) Object.assign(view.loadDisplay, { arrows, colours });
    this.setTime(this.time ?? 0);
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

  // Run `i`'s thrust arrows and robot states as drawn now, for tests: per
  // robot { state, length (m), clipped, color, tip } with `tip`, the arrow's
  // end, in canvas pixels from the top left; [] for a run without effects.
  thrustArrows(i) {
    const view = this.runViews[i];
    if (!view.arrows) return [];
    this.root.updateMatrixWorld();
    return view.arrows.arrows.map((arrow, r) => ({
      state: ROBOT_STATES[view.states[r]] ?? 'active',
      length: arrow.length,
      visible: arrow.visible,
      clipped: view.clipped[r] === 1,
      color: '#' + arrow.color.getHexString(),
      tip: this.canvasPixel(this.root.localToWorld(view.arrows.tip(r))),
    }));
  }

  // Run `i`'s obstacles, reference and contacts as drawn now, for tests:
  // { obstacles (how many meshes), reference (r(t)'s mark in canvas pixels,
  // or null), contacts: [{ inForce, age, at (canvas pixels) }] }.
  obstacleMarks(i) {
    const view = this.runViews[i];
    this.root.updateMatrixWorld();
    const pixel = (object) => this.canvasPixel(object.getWorldPosition(new THREE.Vector3()));
    return {
      obstacles: view.obstacleMeshes?.length ?? 0,
      reference: view.referenceMark ? pixel(view.referenceMark) : null,
      contacts: (view.contactsNow ?? []).map((mark) => ({
        inForce: mark.inForce, age: mark.age,
        at: this.canvasPixel(this.root.localToWorld(new THREE.Vector3().fromArray(mark.point))) })),
    };
  }

  // Run `i`'s grip arrows and robot colours as drawn now, for tests: per
  // robot { visible, length (m), color, from, tip, robotColor } with `from`
  // (the grip point) and `tip` in canvas pixels from the top left; [] for a
  // run without loads.
  gripArrows(i) {
    const view = this.runViews[i];
    if (!view.gripArrows) return [];
    this.root.updateMatrixWorld();
    return view.gripArrows.arrows.map((arrow, r) => ({
      visible: arrow.visible,
      length: arrow.length,
      color: '#' + arrow.color.getHexString(),
      from: this.canvasPixel(this.root.localToWorld(arrow.origin.clone())),
      tip: this.canvasPixel(this.root.localToWorld(view.gripArrows.tip(r))),
      robotColor: '#' + view.robotColours[r].getHexString(),
    }));
  }

  // Run `i`'s robots as drawn now, for tests: per robot { position (data
  // frame, from the instance drawn), at (canvas pixels), color }, and
  // `count`, the copies of the one object that draws them.
  robotMarks(i) {
    const view = this.runViews[i];
    this.root.updateMatrixWorld();
    const robots = view.robotColours.map((color, r) => {
      const position = view.robots.position(r);
      return { position: position.toArray(), at: this.canvasPixel(this.root.localToWorld(position)), color: '#' + color.getHexString() };
    });
    return { robots, count: view.robots.count };
  }

  // A world point in canvas pixels from the top left.
  canvasPixel(world) {
    const canvas = this.renderer.domElement;
    const p = world.project(this.camera);
    return [(p.x + 1) / 2 * canvas.clientWidth, (1 - p.y) / 2 * canvas.clientHeight];
  }
}

// One run's objects in the scene.
class RunView {
  constructor(run, pathColor, payloadOpacity, root, gripNewtonsPerMetre) {
    this.run = run;
    this.cursor = makeFrameCursor();
    const { geometry } = run;
    this.com = new THREE.Vector3().fromArray(geometry.payload_com);

    this.payload = new THREE.Group();
    const payloadMaterial = new THREE.MeshLambertMaterial({
      color: look.payload.color, transparent: payloadOpacity < 1, opacity: payloadOpacity, depthWrite: payloadOpacity === 1 });
    // Each part one copy of an instanced mesh: then it is drawn by the
    // robots' shader program, one fewer for a software renderer to compile
    // before the first frame.
    for (const part of geometry.payload_parts) this.payload.add(makePartMesh(part, payloadMaterial, true));
    root.add(this.payload);

    // The robots: one instanced cube, each copy in its own colour (its
    // state's, or its load's); robotPositions and robotColours hold what is drawn.
    const robotCount = geometry.robots.length;
    // A large team's robots, arms, grippers and arrows are dots and lines (instances.js).
    const pointScale = robotCount > ENVELOPE_ABOVE ? 1 / Math.tan(THREE.MathUtils.degToRad(CAMERA_FOV / 2)) : null;
    this.robots = pointScale === null
      ? new Instances(new THREE.BoxGeometry(geometry.robot_size, geometry.robot_size, geometry.robot_size), new THREE.Color(look.robot.color), robotCount, root)
      : new Dots(geometry.robot_size, pointScale, new THREE.Color(look.robot.color), robotCount, root);
    this.robotPositions = Array.from({ length: robotCount }, () => new THREE.Vector3());
    this.robotColours = Array.from({ length: robotCount }, () => new THREE.Color(look.robot.color));
    // Colours made once: parsing a colour's text a thousand times a frame costs more than the drawing.
    this.stateColours = [look.robot.color, look.failed.off_color, look.failed.stuck_color].map((hex) => new THREE.Color(hex));
    this.arrowColours = [look.thrust.color, look.thrust.clipped_color, look.grip.color].map((hex) => new THREE.Color(hex));

    // Arms: a unit cylinder along Y, stretched between robot centre and grip
    // each frame; no caps, its ends are inside the robot and the gripper.
    const armGeometry = new THREE.CylinderGeometry(1, 1, 1, 8, 1, true);
    const armRadius = geometry.robot_size * look.arm.radius;
    // The gripper: a small block at the grip point, turning with the payload.
    const gripperEdge = geometry.robot_size * look.gripper.edge;
    const gripperGeometry = new THREE.BoxGeometry(gripperEdge, gripperEdge, gripperEdge);
    this.arms = geometry.robots.flatMap((robot, i) => (robot.grip === null ? []
      : [{ robotIndex: i, grip: new THREE.Vector3().fromArray(robot.grip).sub(this.com) }]));
    this.armMeshes = pointScale === null
      ? new Rods(armGeometry, new THREE.Color(look.arm.color), this.arms.length, root, armRadius)
      : new Lines(new THREE.Color(look.arm.color), this.arms.length, root);
    this.grippers = pointScale === null
      ? new Instances(gripperGeometry, new THREE.Color(look.gripper.color), this.arms.length, root)
      : new Dots(gripperEdge, pointScale, new THREE.Color(look.gripper.color), this.arms.length, root);

    // The path of O through the frames loaded so far (updatePath). The camera
    // is framed on the run's whole range of positions, known before its frames.
    const { min, max } = run.positionRange;
    this.bounds = new THREE.Box3(new THREE.Vector3().fromArray(min), new THREE.Vector3().fromArray(max));
    this.extent = Math.max(this.bounds.getSize(new THREE.Vector3()).length(), 0.5);
    // Dashes as the video's: a length of look.path.dash × the diagonal of the run's bounds, 55 % drawn.
    const dash = look.path.dash * sceneBounds(run).getSize(new THREE.Vector3()).length();
    this.path = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineDashedMaterial({ color: pathColor, dashSize: dash * 0.55, gapSize: dash * 0.45 }));
    root.add(this.path);
    this.updatePath();

    this.bounds.expandByPoint(new THREE.Vector3().fromArray(run.target));
    if (run.referencePosition) {
      // The waypoints bound the path before its frames arrive.
      for (const waypoint of run.reference.waypoints) this.bounds.expandByPoint(new THREE.Vector3().fromArray(waypoint.position));
      this.referencePath = new THREE.Line(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: look.reference_path.color }));
      root.add(this.referencePath);
      this.updateReferencePath();
      this.referenceMark = ringMarker(look.reference_path.color, look.reference_path.width, 6, false);
      root.add(this.referenceMark);
      this.referenceNow = new THREE.Vector3();
    }
    if (run.obstacles) {
      const material = new THREE.MeshLambertMaterial({
        color: look.obstacle.color, transparent: true, opacity: look.obstacle.opacity, depthWrite: false });
      this.obstacleMeshes = (run.geometry.obstacles ?? []).map((obstacle) => makePartMesh(obstacle, material));
      for (const mesh of this.obstacleMeshes) root.add(mesh);
      // Sprites for the contacts, made as needed and reused frame to frame.
      this.contactMarks = [];
      this.contactRoot = root;
    }
    // Room for the payload and robots around the path.
    this.bounds.expandByScalar(teamRadius(geometry));

    // Scratch objects for setTime, allocated once.
    this.q0 = new THREE.Quaternion();
    this.q1 = new THREE.Quaternion();
    this.o0 = new THREE.Vector3();
    this.o1 = new THREE.Vector3();
    this.r1 = new THREE.Vector3();
    this.gripWorld = new THREE.Vector3();
    this.force = new THREE.Vector3();
    this.arrows = run.effects ? new Arrows(root, robotCount, geometry.robot_size, pointScale) : null;
    // Whether the limit clipped each robot's thrust at the frame shown.
    this.clipped = new Uint8Array(robotCount);
    this.loadDisplay = { arrows: true, colours: true };
    if (run.loads) {
      this.gripArrows = new Arrows(root, robotCount, geometry.robot_size, pointScale);
      // g_i from O, in P: posed with the payload each frame.
      this.gripPoints = run.loads.summary.grip_points.map((point) => new THREE.Vector3().fromArray(point).sub(this.com));
      this.gripNewtonsPerMetre = gripNewtonsPerMetre;
      this.peakGripForce = peakGripForce(run);
    } else {
      this.gripArrows = null;
    }
    this.states = new Uint8Array(run.robotCount);
    this.setTime(0, look.contact.flash);
  }

  // The arrows and robot colours of frame `k`: thrust is held between frames
  // (zero-order hold), so the frame at or before the time, never a blend.
  setEffects(k) {
    const { run } = this;
    const n = run.robotCount;
    const { forces, states, clipped } = run.effects;
    for (let i = 0; i < n; i++) {
      const state = states[k * n + i];
      this.states[i] = state;
      this.robotColours[i].copy(this.stateColours[state] ?? this.stateColours[0]);
      this.clipped[i] = clipped[k * n + i];
      const force = this.force.fromArray(forces, (k * n + i) * 3);
      this.arrows.lay(i, this.robotPositions[i], force, force.length() * look.thrust.scale_m_per_N,
        this.arrowColours[this.clipped[i] === 1 ? 1 : 0]);
    }
  }

  // The grip arrows and load colours of frame `k` (held, as the thrust),
  // with the payload at orientation `q` and its centre of mass at `centre`.
  // A failed robot keeps its state's colour.
  setLoads(k, q, centre) {
    const { run, loadDisplay } = this;
    const n = run.robotCount;
    const forces = run.loads.forces;
    for (let i = 0; i < n; i++) {
      const force = this.force.fromArray(forces, (k * n + i) * 3);
      const magnitude = force.length();
      if (this.states[i] === 0) {
        if (loadDisplay.colours) {
          const [r, g, b] = loadColour(this.peakGripForce > 0 ? magnitude / this.peakGripForce : 0);
          this.robotColours[i].setRGB(r, g, b, THREE.SRGBColorSpace);
        } else {
          this.robotColours[i].copy(this.stateColours[0]);
        }
      }
      const grip = this.gripWorld.copy(this.gripPoints[i]).applyQuaternion(q).add(centre);
      this.gripArrows.lay(i, grip, force, loadDisplay.arrows ? magnitude / this.gripNewtonsPerMetre : 0, this.arrowColours[2]);
    }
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
    if (this.referencePath) this.updateReferencePath();
  }

  // The reference path through the frames loaded so far.
  updateReferencePath() {
    const { run } = this;
    const points = run.referencePosition.slice(0, run.loadedCount * 3);
    this.referencePath.geometry.dispose();
    this.referencePath.geometry = new THREE.BufferGeometry();
    this.referencePath.geometry.setAttribute('position', new THREE.BufferAttribute(points, 3));
  }

  // The contacts to flash at `time`, held at frame `k`: those it shows
  // (run.obstacles.shown: its own or, where none, those before the next
  // frame), and those that began less than `flash` simulated seconds before.
  setContacts(k, time, flash) {
    const { run } = this;
    const { contacts, contactStart } = run.obstacles.shown;
    const marks = [];
    for (let c = contactStart[k]; c < contactStart[k + 1]; c++) marks.push({ point: contacts[c].point, age: 0, fade: 0, inForce: true });
    for (let j = k; j >= 0 && time - run.t[j] < flash; j--) {
      for (let c = contactStart[j]; c < contactStart[j + 1]; c++) {
        const contact = contacts[c];
        if (j > 0 && touching(contacts, contactStart[j - 1], contactStart[j], contact)) continue;
        marks.push({ point: contact.point, age: time - run.t[j], fade: (time - run.t[j]) / flash, inForce: false });
      }
    }
    this.contactsNow = marks;
    while (this.contactMarks.length < marks.length) {
      const pool = this.contactMarks.length;
      const sprite = ringMarker(look.contact.color, 2.5, look.contact.radius, false);
      sprite.userData.disc = ringMarker(look.contact.color, 0, look.contact.radius * 0.6, true);
      this.contactRoot.add(sprite, sprite.userData.disc);
      this.contactMarks[pool] = sprite;
    }
    this.contactMarks.forEach((sprite, i) => {
      const mark = marks[i];
      const disc = sprite.userData.disc;
      sprite.visible = disc.visible = false;
      if (!mark) return;
      const shown = mark.inForce ? disc : sprite;
      shown.visible = true;
      shown.position.fromArray(mark.point);
      if (!mark.inForce) {
        const share = Math.min(mark.fade, 1);
        sprite.scale.copy(sprite.userData.unitScale).multiplyScalar(1 + 2 * share);
        sprite.material.opacity = 1 - share;
      }
    });
  }

  // `flash`: how long a contact's ring lasts, in simulated seconds.
  setTime(time, flash) {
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
      const position = this.robotPositions[i];
      position.fromArray(run.robots, (a * n + i) * 3).lerp(this.r1.fromArray(run.robots, (b * n + i) * 3), alpha);
      this.robots.pose(i, position, q);  // rigidly attached: turns with the payload
    }
    this.arms.forEach((arm, j) => {
      const start = this.robotPositions[arm.robotIndex];
      const grip = this.gripWorld.copy(arm.grip).applyQuaternion(q).add(centre);
      this.armMeshes.lay(j, start, grip);
      this.grippers.pose(j, grip, q);
    });
    if (this.arrows) this.setEffects(a);
    if (this.gripArrows) this.setLoads(a, q, centre);
    for (let i = 0; i < n; i++) this.robots.colour(i, this.robotColours[i]);
    if (this.referenceMark) {
      const r = run.referencePosition;
      this.referenceMark.position.fromArray(r, a * 3).lerp(this.referenceNow.fromArray(r, b * 3), alpha);
    }
    if (this.contactMarks) this.setContacts(a, time, flash);
  }
}

// Whether the same obstacle and part touch among contacts[begin, end): a
// contact in force the frame before has not just begun.
function touching(contacts, begin, end, contact) {
  for (let c = begin; c < end; c++) {
    if (contacts[c].obstacle === contact.obstacle && contacts[c].part === contact.part) return true;
  }
  return false;
}

// A ring (or a disc, `filled`) of `radius` pixels at 720 rows and `width`
// pixels of line, of a fixed size on screen and drawn over everything, as
// the video draws its marks on the image.
function ringMarker(color, width, radius, filled) {
  const pixels = 64;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = pixels;
  const context = canvas.getContext('2d');
  const centre = pixels / 2;
  // The ring's outer edge at the canvas's edge: line widths in the canvas's pixels.
  const lineWidth = filled ? 0 : Math.max(1, (width / radius) * centre);
  context.beginPath();
  context.arc(centre, centre, centre - lineWidth / 2 - 0.5, 0, 2 * Math.PI);
  if (filled) {
    context.fillStyle = color;
    context.fill();
  } else {
    context.strokeStyle = color;
    context.lineWidth = lineWidth;
    context.stroke();
  }
  const texture = new THREE.CanvasTexture(canvas);
  texture.colorSpace = THREE.SRGBColorSpace;  // the canvas holds sRGB colours, as look.json gives them
  const material = new THREE.SpriteMaterial({ map: texture, depthTest: false, sizeAttenuation: false, transparent: true });
  const sprite = new THREE.Sprite(material);
  sprite.renderOrder = 2;
  // Without size attenuation a sprite's scale is in view units at distance 1:
  // the view's height there is 2·tan(fov/2), for the scene's 40° camera.
  const size = 2 * (radius / 720) * 2 * Math.tan(THREE.MathUtils.degToRad(40 / 2));
  sprite.scale.set(size, size, 1);
  sprite.userData.unitScale = sprite.scale.clone();
  return sprite;
}

// A payload part, or an obstacle (posed in the world); `instanced`: as the
// one copy of an instanced mesh.
function makePartMesh(part, material, instanced = false) {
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
  const mesh = instanced ? new THREE.InstancedMesh(geometry, material, 1) : new THREE.Mesh(geometry, material);
  if (instanced) {
    mesh.setMatrixAt(0, new THREE.Matrix4());
    mesh.setColorAt(0, new THREE.Color(0xffffff));  // the material's colour, as the robots' white copies
  }
  mesh.position.fromArray(part.position);
  mesh.quaternion.fromArray(part.orientation);
  return mesh;
}

// As the video's team_radius(): a sphere about O that holds the payload and
// the robots in any orientation.
function teamRadius(geometry) {
  const com = new THREE.Vector3().fromArray(geometry.payload_com);
  let radius = 0;
  for (const part of geometry.payload_parts) {
    let reach = 0;
    if (part.type === 'box') reach = Math.hypot(...part.size) / 2;
    if (part.type === 'sphere') reach = part.radius;
    if (part.type === 'cylinder') reach = Math.hypot(part.radius, part.length / 2);
    if (part.type === 'mesh') for (const v of part.vertices) reach = Math.max(reach, Math.hypot(...v));
    radius = Math.max(radius, com.distanceTo(new THREE.Vector3().fromArray(part.position)) + reach);
  }
  const halfDiagonal = (Math.sqrt(3) / 2) * geometry.robot_size;
  for (const robot of geometry.robots) radius = Math.max(radius, com.distanceTo(new THREE.Vector3().fromArray(robot.position)) + halfDiagonal);
  return radius;
}

// As the video's scene_bounds(): the target and the team's sphere at every
// frame, from the run's range of positions (known before its frames arrive).
function sceneBounds(run) {
  const bounds = new THREE.Box3(new THREE.Vector3().fromArray(run.target), new THREE.Vector3().fromArray(run.target));
  const radius = teamRadius(run.geometry);
  const { min, max } = run.positionRange;
  bounds.expandByPoint(new THREE.Vector3().fromArray(min).subScalar(radius));
  bounds.expandByPoint(new THREE.Vector3().fromArray(max).addScalar(radius));
  return bounds;
}

function lineSegments(points, material) {
  const geometry = new THREE.BufferGeometry();
  geometry.setAttribute('position', new THREE.Float32BufferAttribute(points, 3));
  return new THREE.LineSegments(geometry, material);
}

// The target as the video marks it: a ring and a cross of a fixed size on
// screen, drawn over everything (at steady state the payload covers it).
function targetMarker(position, fov) {
  const pixels = 128;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = pixels;
  const context = canvas.getContext('2d');
  const centre = pixels / 2, ring = pixels / 2 / 1.7;
  context.strokeStyle = look.target.color;
  context.lineWidth = (look.target.width / (2 * 1.7 * 9)) * pixels;
  context.beginPath();
  context.arc(centre, centre, ring - context.lineWidth / 2, 0, 2 * Math.PI);
  context.moveTo(0, centre);
  context.lineTo(pixels, centre);
  context.moveTo(centre, 0);
  context.lineTo(centre, pixels);
  context.stroke();
  const material = new THREE.SpriteMaterial({ map: new THREE.CanvasTexture(canvas), depthTest: false, sizeAttenuation: false });
  const sprite = new THREE.Sprite(material);
  sprite.renderOrder = 1;
  // Without size attenuation a sprite's scale is in view units at distance 1:
  // the view's height there is 2·tan(fov/2).
  const size = 2 * 1.7 * TARGET_RING_FRACTION * 2 * Math.tan(THREE.MathUtils.degToRad(fov / 2));
  sprite.scale.set(size, size, 1);
  sprite.position.fromArray(position);
  return sprite;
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

// As the video's nice_step(): the largest 1, 2 or 5 times a power of ten that is at most `value`.
function niceStepAtMost(value) {
  const power = 10 ** Math.floor(Math.log10(value));
  for (const m of [5, 2, 1]) if (m * power <= value) return m * power;
  return power;
}
