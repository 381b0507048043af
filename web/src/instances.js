// Many copies of one shape in the scene, drawn in one call each frame
// (THREE.InstancedMesh): a team's robots, arms, grippers and arrows. A
// thousand robots drawn one mesh each cost a software renderer thousands of
// draw calls a frame; instanced, a handful. A team too large for that
// (more than ENVELOPE_ABOVE robots) is drawn as Dots and Lines instead: a
// software renderer's time goes with the triangles (72,000 for a thousand
// robots with their arms, grippers and grip arrows: 1.3 frames/s where the
// same team as points and lines drew at the page's own rate;
// docs/benchmarks.md, "Playback at team scale"), and a robot of a few
// pixels looks the same as a square as as a cube.

import * as THREE from 'three';

// Scratch for posing, shared: every call sets it whole.
const matrix = new THREE.Matrix4();
const NO_SCALE = new THREE.Vector3(1, 1, 1);
const HIDDEN = new THREE.Matrix4().makeScale(0, 0, 0);

// `count` copies of `geometry` in a lit material (Lambert), each posed by
// pose() (hidden until then) and in its own colour, `color` (a THREE.Color)
// until colour() changes it. Every Instances shares one shader program that
// way, which a software renderer compiles before the first frame.
export class Instances {
  constructor(geometry, color, count, root, material = new THREE.MeshLambertMaterial({ color: 0xffffff })) {
    this.mesh = new THREE.InstancedMesh(geometry, material, count);
    this.mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
    // The copies move every frame; bounds computed once would cull them wrongly.
    this.mesh.frustumCulled = false;
    for (let i = 0; i < count; i++) {
      this.mesh.setMatrixAt(i, HIDDEN);
      this.mesh.setColorAt(i, color);
    }
    root.add(this.mesh);
  }

  pose(i, position, quaternion, scale = NO_SCALE) {
    this.mesh.setMatrixAt(i, matrix.compose(position, quaternion, scale));
    this.mesh.instanceMatrix.needsUpdate = true;
  }

  hide(i) {
    this.mesh.setMatrixAt(i, HIDDEN);
    this.mesh.instanceMatrix.needsUpdate = true;
  }

  colour(i, color) {
    this.mesh.setColorAt(i, color);
    this.mesh.instanceColor.needsUpdate = true;
  }

  // Copy `i`'s position in the parent's frame (for tests).
  position(i) {
    this.mesh.getMatrixAt(i, matrix);
    return new THREE.Vector3().setFromMatrixPosition(matrix);
  }

  set renderOrder(order) {
    this.mesh.renderOrder = order;
  }

  get count() {
    return this.mesh.count;
  }
}

// Rods between two points each: a unit cylinder along Y, laid from `from` to
// `to` (lay), `radius` thick.
export class Rods {
  constructor(geometry, color, count, root, radius) {
    this.instances = new Instances(geometry, color, count, root);
    this.radius = radius;
    this.up = new THREE.Vector3(0, 1, 0);
    this.axis = new THREE.Vector3();
    this.middle = new THREE.Vector3();
    this.turn = new THREE.Quaternion();
    this.scale = new THREE.Vector3();
  }

  lay(i, from, to) {
    const axis = this.axis.subVectors(to, from);
    const length = axis.length();
    if (length > 0) this.turn.setFromUnitVectors(this.up, axis.divideScalar(length));
    this.instances.pose(i, this.middle.addVectors(from, to).multiplyScalar(0.5), this.turn,
      this.scale.set(this.radius, Math.max(length, 1e-9), this.radius));
  }

  get mesh() {
    return this.instances.mesh;
  }
}

// Marks of one or two vertices per copy (Dots, Lines), each copy in its own
// colour and hidden until placed: a `shown` attribute the material's shaders
// read (a point cannot be made smaller than a pixel, and a vertex put out
// of view is not defined to vanish).
class Marks {
  constructor(object, count, vertices, color, root) {
    this.vertices = vertices;
    const geometry = object.geometry;
    for (const [name, size] of [['position', 3], ['color', 3], ['shown', 1]]) {
      const attribute = new THREE.BufferAttribute(new Float32Array(count * vertices * size), size);
      attribute.setUsage(THREE.DynamicDrawUsage);
      geometry.setAttribute(name, attribute);
    }
    object.material.vertexColors = true;
    object.material.onBeforeCompile = (shader) => {
      shader.vertexShader = 'attribute float shown;\nvarying float vShown;\n' +
        shader.vertexShader.replace('void main() {', 'void main() {\n\tvShown = shown;');
      shader.fragmentShader = 'varying float vShown;\n' +
        shader.fragmentShader.replace('void main() {', 'void main() {\n\tif (vShown < 0.5) discard;');
    };
    object.frustumCulled = false;  // they move every frame
    this.mesh = object;
    this.count = count;
    for (let i = 0; i < count; i++) this.colour(i, color);
    root.add(object);
  }

  // Vertex `v` of copy `i` at `position`, shown.
  place(i, v, position) {
    const k = i * this.vertices + v;
    const { position: positions, shown } = this.mesh.geometry.attributes;
    position.toArray(positions.array, k * 3);
    shown.array[k] = 1;
    positions.needsUpdate = shown.needsUpdate = true;
  }

  hide(i) {
    const shown = this.mesh.geometry.attributes.shown;
    shown.array.fill(0, i * this.vertices, (i + 1) * this.vertices);
    shown.needsUpdate = true;
  }

  colour(i, color) {
    const colors = this.mesh.geometry.attributes.color;
    for (let v = 0; v < this.vertices; v++) color.toArray(colors.array, (i * this.vertices + v) * 3);
    colors.needsUpdate = true;
  }

  // Copy `i`'s (first) vertex in the parent's frame (for tests).
  position(i) {
    return new THREE.Vector3().fromArray(this.mesh.geometry.attributes.position.array, i * this.vertices * 3);
  }

  set renderOrder(order) {
    this.mesh.renderOrder = order;
  }
}

// One square of `size` metres per copy, facing the camera, unlit, posed by
// pose() as Instances are (the turn and scale have no say on a square).
// `pointScale` is 1 / tan(half the camera's vertical field of view): three.js
// sizes a point by the view's height without it.
export class Dots extends Marks {
  constructor(size, pointScale, color, count, root, material = {}) {
    super(new THREE.Points(new THREE.BufferGeometry(), new THREE.PointsMaterial({ color: 0xffffff, size: size * pointScale, ...material })),
      count, 1, color, root);
  }

  pose(i, position) {
    this.place(i, 0, position);
  }
}

// One line of a pixel per copy, laid from `from` to `to` (lay), unlit.
export class Lines extends Marks {
  constructor(color, count, root, material = {}) {
    super(new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: 0xffffff, ...material })),
      count, 2, color, root);
  }

  lay(i, from, to) {
    this.place(i, 0, from);
    this.place(i, 1, to);
  }
}

// One arrow per robot: a unit shaft and a head along Y, laid along a force
// each frame (lay). Unlit, so that its colour reads the same from any side,
// and drawn over the solids, so that no force is hidden. `arrows[i]` says how
// arrow i is drawn now: { visible, length (m), origin, direction (unit),
// color (THREE.Color) } in the parent's frame. With `pointScale` (Dots'),
// for a large team, an arrow is a line with a dot for its head.
export class Arrows {
  constructor(root, count, robotSize, pointScale = null) {
    this.shaftRadius = robotSize * 0.05;
    this.headRadius = robotSize * 0.13;
    this.headLength = robotSize * 0.35;
    const white = new THREE.Color(0xffffff);
    this.thin = pointScale !== null;
    if (this.thin) {
      this.shafts = new Lines(white, count, root, { depthTest: false });
      this.heads = new Dots(2 * this.headRadius, pointScale, white, count, root, { depthTest: false });
    } else {
      const material = new THREE.MeshBasicMaterial({ color: 0xffffff, depthTest: false });
      // Thin and unlit: a few sides and no caps (the head covers the top, the
      // robot or the payload the foot) look the same as many, at a thousand
      // arrows a fraction of the triangles.
      this.shafts = new Instances(new THREE.CylinderGeometry(1, 1, 1, 6, 1, true).translate(0, 0.5, 0), white, count, root, material);
      this.heads = new Instances(new THREE.ConeGeometry(1, 1, 10).translate(0, -0.5, 0), white, count, root, material);
    }
    // Over the solids: near equilibrium the robots push into the payload.
    this.shafts.renderOrder = this.heads.renderOrder = 1;
    this.arrows = Array.from({ length: count }, () => ({
      visible: false, length: 0, origin: new THREE.Vector3(), direction: new THREE.Vector3(0, 1, 0), color: new THREE.Color() }));
    this.up = new THREE.Vector3(0, 1, 0);
    this.turn = new THREE.Quaternion();
    this.headAt = new THREE.Vector3();
    this.scale = new THREE.Vector3();
  }

  // Lays arrow `i` from `origin` along `force` (a Vector3), `length` metres long, in `color` (a THREE.Color).
  lay(i, origin, force, length, color) {
    const arrow = this.arrows[i];
    arrow.length = length;
    arrow.color.copy(color);
    this.shafts.colour(i, arrow.color);
    this.heads.colour(i, arrow.color);
    arrow.visible = length > 1e-6;
    if (!arrow.visible) {
      this.shafts.hide(i);
      this.heads.hide(i);
      return;
    }
    arrow.origin.copy(origin);
    arrow.direction.copy(force).normalize();
    if (this.thin) {
      this.headAt.copy(arrow.direction).multiplyScalar(length).add(origin);
      this.shafts.lay(i, origin, this.headAt);
      this.heads.pose(i, this.headAt);
      return;
    }
    this.turn.setFromUnitVectors(this.up, arrow.direction);
    // A short arrow is all head, drawn to scale.
    const head = Math.min(this.headLength, length);
    this.shafts.pose(i, origin, this.turn, this.scale.set(this.shaftRadius, Math.max(length - head, 1e-9), this.shaftRadius));
    this.headAt.copy(arrow.direction).multiplyScalar(length).add(origin);
    this.heads.pose(i, this.headAt, this.turn, this.scale.set(this.headRadius, head, this.headRadius));
  }

  // Arrow `i`'s tip in the parent's frame.
  tip(i) {
    const arrow = this.arrows[i];
    return arrow.direction.clone().multiplyScalar(arrow.length).add(arrow.origin);
  }
}
