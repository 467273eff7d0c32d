// The viewer's 3-D scene (lwr-report --viewer; embedded in the page by viewer_bundle.py): the
// stage (lights, floor grid, axes; z up, the robot's base frame, metres) and one RunView per
// run shown, holding that run's capsules, obstacles, paths and force arrows at a time.
"use strict";
const ARROW_M_PER_N = 0.002;  // as in the animations (animation.py)
const Y_AXIS = new THREE.Vector3(0, 1, 0), Z_AXIS = new THREE.Vector3(0, 0, 1);

function makeStage() {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xffffff);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x888888, 0.8));
  const sun = new THREE.DirectionalLight(0xffffff, 0.6);
  sun.position.set(1, -1, 2);
  scene.add(sun);
  const grid = new THREE.GridHelper(2, 20, 0xbbbbbb, 0xdddddd);
  grid.rotation.x = Math.PI / 2;  // the XY plane
  scene.add(grid);
  scene.add(new THREE.AxesHelper(0.2));
  return scene;
}

// A ghost (another run overlaid on the selected one) is translucent and writes no depth.
function material(color, ghost, opacity) {
  const o = ghost ? 0.28 * opacity : opacity;
  return new THREE.MeshLambertMaterial({color: color, transparent: o < 1, opacity: o, depthWrite: o >= 1,
                                        side: THREE.DoubleSide});
}

// A capsule along the group's y axis from y = 0 to y = 1 (placeCapsule scales and turns it).
function makeCapsule(mat, radius) {
  const g = new THREE.Group();
  const body = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 24, 1, true), mat);
  const a = new THREE.Mesh(new THREE.SphereGeometry(radius, 24, 12), mat);
  const b = new THREE.Mesh(new THREE.SphereGeometry(radius, 24, 12), mat);
  g.add(body, a, b);
  return {group: g, body: body, a: a, b: b};
}
function placeCapsule(c, p0, p1) {
  const a = new THREE.Vector3(...p0), b = new THREE.Vector3(...p1);
  const d = new THREE.Vector3().subVectors(b, a);
  const len = d.length();
  c.a.position.copy(a);
  c.b.position.copy(b);
  c.body.position.addVectors(a, b).multiplyScalar(0.5);
  c.body.scale.set(1, Math.max(len, 1e-6), 1);
  if (len > 1e-9) c.body.quaternion.setFromUnitVectors(Y_AXIS, d.divideScalar(len));
}

// An obstacle (viewer.py obstacle_payload) in its shape, centred on the group's origin.
function makeObstacle(o, ghost) {
  const opacity = o.shape === "plane" ? 0.3 : o.shape === "box" ? 0.45 : 0.6;
  const mat = material(o.color, ghost, opacity);
  mat.transparent = true;
  mat.depthWrite = false;
  const g = new THREE.Group();
  if (o.shape === "sphere") {
    g.add(new THREE.Mesh(new THREE.SphereGeometry(o.radius, 32, 16), mat));
  } else if (o.shape === "capsule") {
    const c = makeCapsule(mat, o.radius);
    placeCapsule(c, [0, -o.length / 2, 0], [0, o.length / 2, 0]);
    c.group.quaternion.setFromUnitVectors(Y_AXIS, new THREE.Vector3(...o.axis));
    g.add(c.group);
  } else if (o.shape === "box") {
    const h = o.half_extents, R = o.rotation;
    const m = new THREE.Mesh(new THREE.BoxGeometry(2 * h[0], 2 * h[1], 2 * h[2]), mat);
    m.quaternion.setFromRotationMatrix(new THREE.Matrix4().set(R[0][0], R[0][1], R[0][2], 0, R[1][0], R[1][1],
      R[1][2], 0, R[2][0], R[2][1], R[2][2], 0, 0, 0, 0, 1));
    g.add(m);
  } else {  // a plane: a square of 1.2 m through its point, the solid half-space below it
    const m = new THREE.Mesh(new THREE.PlaneGeometry(1.2, 1.2), mat);
    m.quaternion.setFromUnitVectors(Z_AXIS, new THREE.Vector3(...o.normal));
    g.add(m);
  }
  return g;
}

// The force arrow: a shaft and a cone in the arrow's colour, unlit and drawn over everything
// (a force inside a translucent obstacle stays visible).
function makeArrow(color) {
  const mat = new THREE.MeshBasicMaterial({color: color, depthTest: false});
  const shaft = new THREE.Mesh(new THREE.CylinderGeometry(0.004, 0.004, 1, 12), mat);
  const head = new THREE.Mesh(new THREE.ConeGeometry(0.012, 1, 16), mat);
  const g = new THREE.Group();
  g.add(shaft, head);
  g.renderOrder = shaft.renderOrder = head.renderOrder = 10;
  return {group: g, shaft: shaft, head: head};
}
// c = [point, force] (world, m and N) of one obstacle's contact, or undefined: the arrow ends on the point.
function placeArrow(a, c) {
  a.group.visible = !!c;
  if (!c) return;
  const f = new THREE.Vector3(c[3], c[4], c[5]);
  const len = Math.max(f.length() * ARROW_M_PER_N, 0.005), headLen = Math.min(0.03, 0.4 * len);
  f.normalize();
  a.group.position.set(c[0] - f.x * len, c[1] - f.y * len, c[2] - f.z * len);
  a.group.quaternion.setFromUnitVectors(Y_AXIS, f);
  a.shaft.scale.set(1, len - headLen, 1);
  a.shaft.position.set(0, (len - headLen) / 2, 0);
  a.head.scale.set(1, headLen, 1);
  a.head.position.set(0, len - headLen / 2, 0);
}

function lineOf(points, mat) {
  const g = new THREE.BufferGeometry();
  g.setAttribute("position", new THREE.Float32BufferAttribute(points.flat(), 3));
  return new THREE.Line(g, mat);
}

// The tick of run r nearest to `time` (s): r.t is increasing.
function nearestTick(r, time) {
  let lo = 0, hi = r.t.length - 1;
  while (hi - lo > 1) {
    const mid = (lo + hi) >> 1;
    if (r.t[mid] <= time) lo = mid; else hi = mid;
  }
  return Math.abs(r.t[hi] - time) < Math.abs(r.t[lo] - time) ? hi : lo;
}

// One run in a scene; `ghost`: drawn translucent, without its paths, over another run.
class RunView {
  constructor(run, ghost, skipObstacles) {
    this.run = run;
    this.group = new THREE.Group();
    this.capsules = run.radii.map((rad, j) => makeCapsule(material(DATA.style.joint_colors[j], ghost, 1), rad));
    for (const c of this.capsules) this.group.add(c.group);
    this.obstacles = skipObstacles ? [] : run.obstacles.map((o) => [o, makeObstacle(o, ghost)]);
    for (const [, g] of this.obstacles) this.group.add(g);
    this.flangeLine = null;
    if (!ghost) {
      const desired = lineOf(run.desired, new THREE.LineDashedMaterial({color: 0x000000, dashSize: 0.02, gapSize: 0.015}));
      desired.computeLineDistances();
      this.group.add(desired);
      if (run.flange) this.group.add(this.flangeLine = lineOf(run.flange, new THREE.LineBasicMaterial({color: 0x4d4d4d})));
    }
    this.arrows = run.obstacles.map(() => makeArrow(DATA.style.force_color));
    if (!this.arrows.length) this.arrows.push(makeArrow(DATA.style.force_color));
    for (const a of this.arrows) this.group.add(a.group);
    this.tick = 0;
  }

  setTime(time) {
    const r = this.run, k = this.tick = nearestTick(r, time);
    this.capsules.forEach((c, j) => placeCapsule(c, r.capsules[k][j][0], r.capsules[k][j][1]));
    for (const [o, g] of this.obstacles) g.position.set(...(o.positions ? o.positions[k] : o.position));
    if (this.flangeLine) this.flangeLine.geometry.setDrawRange(0, k + 1);
    const contacts = r.contacts[k] || [];
    this.arrows.forEach((a, i) => placeArrow(a, contacts[i]));
  }
}

// A box (THREE.Box3) holding the runs' desired paths and their arms at t = 0.
function sceneBox(runs) {
  const box = new THREE.Box3();
  for (const r of runs) {
    for (const p of r.desired) box.expandByPoint(new THREE.Vector3(...p));
    for (const link of r.capsules[0]) for (const p of link) box.expandByPoint(new THREE.Vector3(...p));
  }
  return box;
}
