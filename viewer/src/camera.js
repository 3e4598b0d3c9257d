// What the depth camera saw, beside the true scene: at the scene's time, the points of the camera
// frame then in use (those the controller kept in one colour, those the self-filter removed in
// another), and the camera's pose and frustum. The camera's frame has x along its view, y to the
// left of the image and z up in it (docs/viewer.md).
import * as THREE from 'three';
import { cameraFrameAt } from './data.js';

export const CAMERA_KEPT_COLOR = 0x00a3a3;      // teal: points the controller kept
export const CAMERA_FILTERED_COLOR = 0xe0119d;  // magenta: points the self-filter took as the arm's
const FRUSTUM_COLOR = 0x2b2f36;
const POINT_PIXELS = 3;

function pointsObject(capacity, color, name) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(Math.max(capacity, 1) * 3), 3));
  g.setDrawRange(0, 0);
  const p = new THREE.Points(g, new THREE.PointsMaterial({ color, size: POINT_PIXELS, sizeAttenuation: false }));
  p.frustumCulled = false;
  p.name = name;
  return p;
}

export class CameraView {
  constructor(data) {
    let most = 0;
    for (const m of data.methods) {
      const c = m.camera;
      if (!c) continue;
      for (let f = 0; f < c.frames; ++f) most = Math.max(most, c.offsets[f + 1] - c.offsets[f]);
    }
    this.kept = pointsObject(most, CAMERA_KEPT_COLOR, 'camera-kept');
    this.filtered = pointsObject(most, CAMERA_FILTERED_COLOR, 'camera-filtered');
    // The frustum in the camera's frame: four edges from its origin and the far rectangle.
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.BufferAttribute(new Float32Array(16 * 3), 3));
    this.frustum = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ color: FRUSTUM_COLOR }));
    this.frustum.frustumCulled = false;
    this.pose = new THREE.Group();
    this.pose.name = 'camera-pose';
    this.pose.add(this.frustum, new THREE.AxesHelper(0.1));
    this.root = new THREE.Group();
    this.root.name = 'camera';
    this.root.add(this.kept, this.filtered, this.pose);
    this.shown = { frame: -1, t: null, used: false, seen: 0, filtered: 0, beyond: 0 };
  }

  // Shows method `method`'s camera frame in use at time t (nothing when it has no camera or no
  // frame yet).
  setTime(method, t) {
    const c = method.camera;
    const f = c ? cameraFrameAt(c, t) : -1;
    this.root.visible = f >= 0;
    if (f < 0) {
      this.shown = { frame: -1, t: null, used: false, seen: 0, filtered: 0, beyond: 0 };
      return;
    }
    const begin = c.offsets[f], end = c.offsets[f + 1], kept = c.kept[f];
    this.fill(this.kept, c.points.subarray(begin * 3, (begin + kept) * 3));
    this.fill(this.filtered, c.points.subarray((begin + kept) * 3, end * 3));
    const p = c.poses.subarray(f * 7, f * 7 + 7);
    this.pose.position.set(p[0], p[1], p[2]);
    this.pose.quaternion.set(p[3], p[4], p[5], p[6]);
    this.setFrustum(c, c.points.subarray(begin * 3, end * 3), p);
    this.shown = { frame: f, t: c.times[f], used: !!c.used[f], seen: c.counts[f * 3], filtered: c.counts[f * 3 + 1], beyond: c.counts[f * 3 + 2] };
  }

  fill(object, points) {
    const attribute = object.geometry.attributes.position;
    attribute.array.set(points);
    attribute.needsUpdate = true;
    object.geometry.setDrawRange(0, points.length / 3);
  }

  // Out to the farthest point of the frame along the view (the far range when it has none, at
  // most 2 m: the frustum is a guide, not the range).
  setFrustum(c, points, pose) {
    const origin = new THREE.Vector3(pose[0], pose[1], pose[2]);
    const axis = new THREE.Vector3(1, 0, 0).applyQuaternion(new THREE.Quaternion(pose[3], pose[4], pose[5], pose[6]));
    let depth = 0;
    const v = new THREE.Vector3();
    for (let i = 0; i < points.length; i += 3) depth = Math.max(depth, v.set(points[i], points[i + 1], points[i + 2]).sub(origin).dot(axis));
    if (!(depth > 0)) depth = Math.min(c.max_range, 2);
    const y = depth * Math.tan(c.horizontal_fov / 2), z = y * (c.height / c.width);
    const corners = [[depth, y, z], [depth, -y, z], [depth, -y, -z], [depth, y, -z]];
    const a = this.frustum.geometry.attributes.position.array;
    corners.forEach((corner, k) => {
      a.set([0, 0, 0, ...corner], k * 6);
      a.set([...corner, ...corners[(k + 1) % 4]], 24 + k * 6);
    });
    this.frustum.geometry.attributes.position.needsUpdate = true;
  }

  setLook({ camera, points, filtered }) {
    this.pose.visible = camera;
    this.kept.visible = points;
    this.filtered.visible = filtered;
  }

  // What is drawn now, for tests and scripts.
  drawn() {
    const read = (o) => Array.from(o.geometry.attributes.position.array.subarray(0, o.geometry.drawRange.count * 3));
    return {
      ...this.shown,
      kept: read(this.kept),
      removed: read(this.filtered),
      pose: [...this.pose.position.toArray(), ...this.pose.quaternion.toArray()],
      visible: { camera: this.root.visible && this.pose.visible, points: this.root.visible && this.kept.visible, filtered: this.root.visible && this.filtered.visible },
    };
  }
}
