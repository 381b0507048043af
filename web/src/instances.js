// Many copies of one shape in the scene, drawn in one call each frame
// (THREE.InstancedMesh): a team's robots, arms, grippers and arrows. A
// thousand robots drawn one mesh each cost a software renderer thousands of
// draw calls a frame; instanced, a handful.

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
}

// One arrow per robot: a unit shaft and a head along Y, laid along a force
// each frame (lay). Unlit, so that its colour reads the same from any side,
// and drawn over the solids, so that no force is hidden. `arrows[i]` says how
// arrow i is drawn now: { visible, length (m), origin, direction (unit),
// color (THREE.Color) } in the parent's frame.
export class Arrows {
  constructor(root, count, robotSize) {
    this.shaftRadius = robotSize * 0.05;
    this.headRadius = robotSize * 0.13;
    this.headLength = robotSize * 0.35;
    const material = new THREE.MeshBasicMaterial({ color: 0xffffff, depthTest: false });
    const white = new THREE.Color(0xffffff);
    // Thin and unlit: a few sides and no caps (the head covers the top, the
    // robot or the payload the foot) look the same as many, at a thousand
    // arrows a fraction of the triangles.
    this.shafts = new Instances(new THREE.CylinderGeometry(1, 1, 1, 6, 1, true).translate(0, 0.5, 0), white, count, root, material);
    this.heads = new Instances(new THREE.ConeGeometry(1, 1, 10).translate(0, -0.5, 0), white, count, root, material);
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
