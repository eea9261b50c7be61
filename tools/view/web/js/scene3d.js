// The 3D view (three.js, vendored from npm and served by isc-view). Every position comes
// from the server (/api/pose: the real Viper model's link frames); this file only draws:
// both arms, the collision shapes, the object and the pre-grasp pose, the planned
// trajectory with its control points and the travelled part, the camera frustum and the
// cue at the gripper. Z up, metres, the gripper arm's base frame.
import * as THREE from 'three';
import { OrbitControls } from 'three/addons/controls/OrbitControls.js';

const UP = new THREE.Vector3(0, 1, 0);

function vec(p) { return new THREE.Vector3(p[0], p[1], p[2]); }
function quat(q) { return new THREE.Quaternion(q[1], q[2], q[3], q[0]); }  // ours are [w, x, y, z]
function setPose(object, pose) {
  object.position.copy(vec(pose.position));
  object.quaternion.copy(quat(pose.quaternion));
}

/** A unit cylinder stretched between two points each frame. */
function placeBetween(mesh, a, b) {
  const d = new THREE.Vector3().subVectors(b, a);
  const length = d.length();
  mesh.visible = length > 1e-6;
  if (!mesh.visible) return;
  mesh.position.copy(a).addScaledVector(d, 0.5);
  mesh.quaternion.setFromUnitVectors(UP, d.clone().normalize());
  mesh.scale.set(1, length, 1);
}

function lineOf(points, material) {
  const geometry = new THREE.BufferGeometry().setFromPoints(points.map(vec));
  return new THREE.Line(geometry, material);
}

/** A tube along the points (WebGL draws lines one pixel wide, too thin for a path). */
function setTube(mesh, points, radius) {
  mesh.geometry.dispose();
  const usable = points.length >= 2;
  mesh.visible = usable;
  if (!usable) return;
  const curve = new THREE.CatmullRomCurve3(points.map(vec), false, 'centripetal');
  mesh.geometry = new THREE.TubeGeometry(curve, Math.max(8, 3 * points.length), radius, 6, false);
}

function setLine(line, points) {
  line.geometry.dispose();
  line.geometry = new THREE.BufferGeometry().setFromPoints(points.map(vec));
  if (line.material.isLineDashedMaterial) line.computeLineDistances();
}

export const LEGEND = [
  ['#2f6fdf', 'gripper arm'], ['#777777', 'camera arm'], ['#f2c14e', 'collision shapes (world)'],
  ['#7fb7e6', 'collision shapes (arms)'], ['#d62728', 'object'], ['#00b3b3', 'planned trajectory'],
  ['#ff7f0e', 'travelled part'], ['#9467bd', 'control points'], ['#2ca02c', 'pre-grasp pose'],
  ['#444444', 'camera frustum'], ['#e0218a', 'cue f at the gripper'],
];

export class CellView {
  constructor(container, scene) {
    this.container = container;
    this.renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(window.devicePixelRatio || 1);
    container.append(this.renderer.domElement);
    this.scene = new THREE.Scene();
    this.scene.background = new THREE.Color('#f4f6f8');
    this.camera = new THREE.PerspectiveCamera(45, 1, 0.01, 20);
    this.camera.up.set(0, 0, 1);
    // Looking at the work area (object, path, gripper) from the front right, both arms in view.
    const o = scene.object_pose?.position ?? [0.6, 0.05, 0.1];
    this.camera.position.set(o[0] + 1.0, o[1] - 1.05, o[2] + 0.85);
    this.controls = new OrbitControls(this.camera, this.renderer.domElement);
    this.controls.target.set(o[0] - 0.15, o[1] + 0.25, o[2] + 0.25);
    this.controls.update();
    this.controls.addEventListener('change', () => this.render());
    this.scene.add(new THREE.AmbientLight(0xffffff, 0.6));
    const sun = new THREE.DirectionalLight(0xffffff, 0.9);
    sun.position.set(1, -1, 2);
    this.scene.add(sun);
    const grid = new THREE.GridHelper(2, 20, 0xbbbbbb, 0xdddddd);
    grid.rotation.x = Math.PI / 2;  // the floor is z = const
    grid.position.z = -0.08;
    this.scene.add(grid);
    this.scene.add(new THREE.AxesHelper(0.2));
    this.build(scene);
    new ResizeObserver(() => this.resize()).observe(container);
    this.resize();
  }

  build(scene) {
    const mat = (color, opacity = 1) => new THREE.MeshStandardMaterial({ color, transparent: opacity < 1, opacity, roughness: 0.7 });
    this.arms = {};
    for (const [name, color, radius] of [['gripper_arm', '#2f6fdf', 0.022], ['camera_arm', '#777777', 0.02]]) {
      const links = [];
      const joints = [];
      for (let i = 0; i < 8; i++) {
        const link = new THREE.Mesh(new THREE.CylinderGeometry(radius, radius, 1, 12), mat(color));
        links.push(link);
        this.scene.add(link);
      }
      for (let i = 0; i < 9; i++) {
        const joint = new THREE.Mesh(new THREE.SphereGeometry(radius * 1.25, 12, 8), mat(i === 7 ? '#111111' : color));
        joints.push(joint);
        this.scene.add(joint);
      }
      this.arms[name] = { links, joints };
    }
    // Collision shapes in their own frames; each frame is placed from the pose.
    this.shapes = (scene.shapes ?? []).map((s) => {
      const group = new THREE.Group();
      const world = s.owner === 'world';
      const material = mat(world ? '#f2c14e' : '#7fb7e6', world ? 0.45 : 0.3);
      // The pose the server sends is the shape's own frame (link · placement), where its
      // geometry is given: nothing more to place here but a capsule's axis.
      const inner = new THREE.Group();
      if (s.kind === 'box') {
        const h = s.half_extents.map((v) => 2 * (v + s.radius));
        inner.add(new THREE.Mesh(new THREE.BoxGeometry(h[0], h[1], h[2]), material));
      } else if (s.kind === 'sphere') {
        inner.add(new THREE.Mesh(new THREE.SphereGeometry(s.radius, 16, 12), material));
      } else if (s.kind === 'capsule') {
        const a = vec(s.a);
        const b = vec(s.b);
        const capsule = new THREE.Mesh(new THREE.CapsuleGeometry(s.radius, a.distanceTo(b), 4, 12), material);
        placeBetween(capsule, a, b);
        capsule.scale.set(1, 1, 1);  // the geometry has the length already
        inner.add(capsule);
      } else if (s.kind === 'hull') {
        for (const v of s.vertices ?? []) {
          const dot = new THREE.Mesh(new THREE.SphereGeometry(Math.max(0.005, s.radius), 8, 6), material);
          dot.position.copy(vec(v));
          inner.add(dot);
        }
      }
      group.add(inner);
      this.scene.add(group);
      return group;
    });
    this.object = new THREE.Group();
    this.object.add(new THREE.Mesh(new THREE.SphereGeometry(0.025, 16, 12), mat('#d62728')));
    this.object.add(new THREE.AxesHelper(0.1));
    this.scene.add(this.object);
    this.goal = new THREE.AxesHelper(0.06);
    this.goalMarker = new THREE.Mesh(new THREE.SphereGeometry(0.012, 12, 8), mat('#2ca02c'));
    this.scene.add(this.goal, this.goalMarker);
    this.gripperAxes = new THREE.AxesHelper(0.07);
    this.scene.add(this.gripperAxes);
    this.path = new THREE.Mesh(new THREE.BufferGeometry(), mat('#00b3b3'));
    this.travelled = new THREE.Mesh(new THREE.BufferGeometry(), mat('#ff7f0e'));
    this.polygon = lineOf([[0, 0, 0], [0, 0, 0]], new THREE.LineDashedMaterial({ color: '#9467bd', dashSize: 0.01, gapSize: 0.008 }));
    this.controlPoints = [];
    for (let i = 0; i < (scene.control_points ?? 0); i++) {
      const cp = new THREE.Mesh(new THREE.SphereGeometry(0.009, 10, 8), mat('#9467bd'));
      this.controlPoints.push(cp);
      this.scene.add(cp);
    }
    this.scene.add(this.path, this.travelled, this.polygon);
    this.frustum = new THREE.LineSegments(new THREE.BufferGeometry(), new THREE.LineBasicMaterial({ color: '#444444' }));
    this.halfFov = scene.camera_half_fov ?? 0.6;
    this.scene.add(this.frustum);
    this.cuePush = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0xe0218a, 0.02, 0.012);
    this.cueRoll = new THREE.ArrowHelper(new THREE.Vector3(1, 0, 0), new THREE.Vector3(), 0.1, 0xa05fd0, 0.02, 0.012);
    this.scene.add(this.cuePush, this.cueRoll);
  }

  /** Draws one /api/pose answer. */
  update(pose) {
    for (const name of ['gripper_arm', 'camera_arm']) {
      const points = pose[name].map(vec);
      const arm = this.arms[name];
      points.forEach((p, i) => arm.joints[i].position.copy(p));
      for (let i = 0; i < 8; i++) placeBetween(arm.links[i], points[i], points[i + 1]);
    }
    (pose.shapes ?? []).forEach((p, i) => { if (this.shapes[i]) setPose(this.shapes[i], p); });
    this.object.visible = !!pose.object;
    if (pose.object) setPose(this.object, pose.object);
    setPose(this.gripperAxes, pose.gripper);
    const plan = pose.trajectory;
    for (const o of [this.path, this.travelled, this.polygon, this.goal, this.goalMarker]) o.visible = !!plan;
    this.controlPoints.forEach((cp) => { cp.visible = !!plan; });
    if (plan) {
      setTube(this.path, plan.path, 0.003);
      // The travelled part: the path's samples up to the current u, then the current point.
      const k = Math.floor(pose.u * (plan.path.length - 1));
      const done = plan.path.slice(0, k + 1);
      done.push(pose.gripper.position);
      setTube(this.travelled, done, 0.0055);
      setLine(this.polygon, plan.control_points);
      plan.control_points.forEach((p, i) => { if (this.controlPoints[i]) this.controlPoints[i].position.copy(vec(p)); });
      if (plan.goal) {
        setPose(this.goal, plan.goal);
        this.goalMarker.position.copy(vec(plan.goal.position));
      }
    }
    // The camera frustum: the field of view's corners at 0.35 m in the camera frame (z ahead).
    const depth = 0.35;
    const c = vec(pose.camera.position);
    const q = quat(pose.camera.quaternion);
    const corners = [[1, 1], [-1, 1], [-1, -1], [1, -1]].map(([sx, sy]) =>
      new THREE.Vector3(sx * this.halfFov * depth, sy * this.halfFov * depth, depth).applyQuaternion(q).add(c));
    const segments = [];
    for (let i = 0; i < 4; i++) segments.push(c, corners[i], corners[i], corners[(i + 1) % 4]);
    this.frustum.geometry.dispose();
    this.frustum.geometry = new THREE.BufferGeometry().setFromPoints(segments);
    for (const [arrow, v] of [[this.cuePush, pose.cue.push], [this.cueRoll, pose.cue.roll]]) {
      const d = v ? vec(v) : null;
      arrow.visible = !!d && d.length() > 1e-4;
      if (arrow.visible) {
        arrow.position.copy(vec(pose.cue.origin));
        arrow.setDirection(d.clone().normalize());
        arrow.setLength(d.length(), Math.min(0.02, 0.4 * d.length()), Math.min(0.012, 0.25 * d.length()));
      }
    }
    this.render();
  }

  /** Where the drawn gripper arm's points are (world frame): what the browser test reads back. */
  drawnPoints(name) {
    return this.arms[name].joints.map((j) => { j.updateMatrixWorld(); return j.getWorldPosition(new THREE.Vector3()).toArray(); });
  }

  resize() {
    const w = this.container.clientWidth;
    const h = this.container.clientHeight;
    if (w === 0 || h === 0) return;
    this.renderer.setSize(w, h);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.render();
  }

  render() { this.renderer.render(this.scene, this.camera); }
}
