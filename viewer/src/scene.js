// The 3-D scene: the robot of each method (visual shapes, the controller's collision shapes, link
// frames), the obstacles and clouds, the tip paths and the witness segments. z is up, as in URDF.
import * as THREE from 'three';

export const METHOD_COLORS = [0x1f77b4, 0x2ca02c, 0x9467bd, 0x8c564b, 0xe377c2, 0x17becf, 0xbcbd22, 0x7f7f7f];
const MOVING_OBSTACLE_COLOR = 0xd62728;  // red: an obstacle with a motion
const STILL_OBSTACLE_COLOR = 0x8d99ae;   // slate: one that stands still
const COLLISION_COLOR = 0xff9f1c;
const BINDING_EMISSIVE = new THREE.Color(0xff2020);
const NO_EMISSIVE = new THREE.Color(0x000000);

function setPose(object, pose, offset = 0) {
  object.position.set(pose[offset], pose[offset + 1], pose[offset + 2]);
  object.quaternion.set(pose[offset + 3], pose[offset + 4], pose[offset + 5], pose[offset + 6]);
}

// Geometries are shared by every method's robot (one per element or mesh).
export class GeometryCache {
  constructor(meshes) {
    this.meshes = meshes;
    this.byMesh = new Map();
  }
  mesh(index) {
    if (!this.byMesh.has(index)) {
      const m = this.meshes[index];
      const g = new THREE.BufferGeometry();
      g.setAttribute('position', new THREE.BufferAttribute(m.positions, 3));
      g.setIndex(new THREE.BufferAttribute(m.indices, 1));
      g.computeVertexNormals();
      g.computeBoundingSphere();
      this.byMesh.set(index, g);
    }
    return this.byMesh.get(index);
  }
}

// One shape (URDF element, capsule or obstacle) as a mesh of `material`, in its parent's frame.
function shapeObject(shape, material, cache) {
  let geometry;
  const holder = new THREE.Group();
  switch (shape.type ?? shape.shape) {
    case 'sphere':
      geometry = new THREE.SphereGeometry(shape.size[0], 32, 16);
      break;
    case 'box':
      geometry = new THREE.BoxGeometry(shape.size[0], shape.size[1], shape.size[2]);
      break;
    case 'cylinder':
      geometry = new THREE.CylinderGeometry(shape.size[0], shape.size[0], shape.size[1], 32).rotateX(Math.PI / 2);
      break;
    case 'capsule': {
      if (shape.a) {  // a link capsule: the segment [a, b] and a radius
        const a = new THREE.Vector3(...shape.a), b = new THREE.Vector3(...shape.b);
        const axis = b.clone().sub(a);
        const length = axis.length();
        geometry = new THREE.CapsuleGeometry(shape.radius, length, 8, 24);
        holder.position.copy(a.clone().add(b).multiplyScalar(0.5));
        if (length > 0) holder.quaternion.setFromUnitVectors(new THREE.Vector3(0, 1, 0), axis.normalize());
      } else {  // an obstacle capsule: radius and length along z
        geometry = new THREE.CapsuleGeometry(shape.size[0], shape.size[1], 8, 24).rotateX(Math.PI / 2);
      }
      break;
    }
    case 'mesh':
      geometry = cache.mesh(shape.mesh);
      break;
    default:
      return null;
  }
  const mesh = new THREE.Mesh(geometry, material);
  holder.add(mesh);
  if (shape.pose) setPose(holder, shape.pose);
  return holder;
}

function material(color, opacity) {
  const m = new THREE.MeshStandardMaterial({ color, roughness: 0.6, metalness: 0.1 });
  if (opacity < 1) {
    m.transparent = true;
    m.opacity = opacity;
    m.depthWrite = false;
  }
  return m;
}

// One method's robot: a group per link, holding its visual shapes, its collision shapes and a frame.
export class Robot {
  constructor(data, method, index, cache) {
    this.method = method;
    this.root = new THREE.Group();
    this.root.name = `robot:${method.name}`;
    this.links = [];
    this.color = METHOD_COLORS[index % METHOD_COLORS.length];
    for (const link of data.robot_links) {
      const group = new THREE.Group();
      group.name = link.name;
      const visual = new THREE.Group(), collision = new THREE.Group();
      const materials = [];
      for (const e of link.visual) {
        const c = e.color ? new THREE.Color(e.color[0], e.color[1], e.color[2]) : new THREE.Color(0xb8bcc4);
        const m = material(c, 1);
        materials.push(m);
        const o = shapeObject(e, m, cache);
        if (o) visual.add(o);
      }
      const cm = material(COLLISION_COLOR, 0.45);
      materials.push(cm);
      for (const s of link.collision) {
        const o = shapeObject(s, cm, cache);
        if (o) collision.add(o);
      }
      const axes = new THREE.AxesHelper(0.08);
      group.add(visual, collision, axes);
      this.root.add(group);
      this.links.push({ group, visual, collision, axes, materials, opacity: materials.map((m) => m.opacity) });
    }
  }
  setFrame(frame, tint = true) {
    const m = this.method, n = this.links.length;
    const f = Math.min(frame, m.frames - 1);
    if (f < 0) return;
    for (let l = 0; l < n; ++l) {
      setPose(this.links[l].group, m.link_poses, (f * n + l) * 7);
      const binds = tint && m.binding.length > 0 && m.binding[f * n + l] !== 0;
      for (const mat of this.links[l].materials) mat.emissive.copy(binds ? BINDING_EMISSIVE : NO_EMISSIVE);
    }
  }
  // Solid, or a ghost of the selected method.
  setLook({ visible, ghost, showVisual, showCollision, showFrames }) {
    this.root.visible = visible;
    for (const link of this.links) {
      link.visual.visible = showVisual;
      link.collision.visible = showCollision;
      link.axes.visible = showFrames && !ghost;
      link.materials.forEach((m, k) => {
        const base = link.opacity[k];
        const opacity = ghost ? Math.min(base, 0.22) : base;
        m.opacity = opacity;
        m.transparent = opacity < 1;
        m.depthWrite = opacity >= 1;
      });
    }
  }
}

export class Obstacles {
  constructor(data, cache) {
    this.root = new THREE.Group();
    this.root.name = 'obstacles';
    this.items = [];
    const moving = material(MOVING_OBSTACLE_COLOR, 1), still = material(STILL_OBSTACLE_COLOR, 1);
    for (const o of data.obstacles) {
      const mat = o.poses ? moving : still;
      let object;
      if (o.cloud) {
        object = cloudPoints(o.cloud);
        if (o.pose) setPose(object, o.pose);
      } else {
        object = shapeObject(o, mat, cache);
      }
      if (!object) continue;
      object.name = `obstacle:${o.name}`;
      this.root.add(object);
      this.items.push({ data: o, object });
    }
    this.replay = data.replay_clouds.map((c) => {
      const p = cloudPoints(c);
      p.visible = false;
      p.name = 'replay-cloud';
      this.root.add(p);
      return p;
    });
  }
  setFrame(frame, cloudIndex) {
    for (const { data, object } of this.items) {
      if (data.poses) setPose(object, data.poses, Math.min(frame, data.poses.length / 7 - 1) * 7);
    }
    this.replay.forEach((p, k) => { p.visible = k === cloudIndex; });
  }
}

function cloudPoints(cloud) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(cloud.points, 3));
  g.computeBoundingSphere();
  const m = new THREE.PointsMaterial({ color: 0x6b4f2a, size: Math.max(cloud.resolution, 0.004), sizeAttenuation: true });
  return new THREE.Points(g, m);
}

export function pathLine(points, color, dashed) {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(points, 3));
  const m = dashed ? new THREE.LineDashedMaterial({ color, dashSize: 0.01, gapSize: 0.008 })
    : new THREE.LineBasicMaterial({ color });
  const line = new THREE.Line(g, m);
  if (dashed) line.computeLineDistances();
  return line;
}

// The colour of a witness pair at distance d: red at or inside d_S, green at d_S + σ2 and beyond.
export function witnessColor(d, dS, sigma2, out = new THREE.Color()) {
  const s = Math.min(Math.max((d - dS) / sigma2, 0), 1);
  return d <= dS ? out.setRGB(1, 0, 0) : out.setRGB(Math.min(1, 2 - 2 * s), Math.min(1, 2 * s), 0);
}

export class Witnesses {
  constructor(maxPairs, dS, sigma2) {
    this.dS = dS;
    this.sigma2 = sigma2;
    const g = new THREE.BufferGeometry();
    this.positions = new Float32Array(maxPairs * 6);
    this.colors = new Float32Array(maxPairs * 6);
    g.setAttribute('position', new THREE.BufferAttribute(this.positions, 3));
    g.setAttribute('color', new THREE.BufferAttribute(this.colors, 3));
    g.setDrawRange(0, 0);
    this.geometry = g;
    this.maxPairs = maxPairs;
    const lines = new THREE.LineSegments(g, new THREE.LineBasicMaterial({ vertexColors: true, depthTest: false }));
    const ends = new THREE.Points(g, new THREE.PointsMaterial({ vertexColors: true, size: 6, sizeAttenuation: false, depthTest: false }));
    this.object = new THREE.Group();
    for (const o of [lines, ends]) {
      o.renderOrder = 10;
      o.frustumCulled = false;
      this.object.add(o);
    }
    this.object.name = 'witnesses';
    this.pairs = [];
  }
  setFrame(method, frame) {
    const g = this.geometry;
    this.pairs = [];
    if (!method.witness_offsets.length || frame >= method.frames) {
      g.setDrawRange(0, 0);
      return;
    }
    const begin = method.witness_offsets[frame], end = Math.min(method.witness_offsets[frame + 1], begin + this.maxPairs);
    const c = new THREE.Color();
    for (let k = begin; k < end; ++k) {
      const w = method.witnesses.subarray(k * 8, k * 8 + 8);
      const i = (k - begin) * 6;
      this.positions.set(w.subarray(0, 6), i);
      witnessColor(w[6], this.dS, this.sigma2, c);
      for (let v = 0; v < 2; ++v) this.colors.set([c.r, c.g, c.b], i + v * 3);
      this.pairs.push({ link: w.subarray(0, 3), obstacle: w.subarray(3, 6), distance: w[6], linkIndex: w[7] });
    }
    g.attributes.position.needsUpdate = true;
    g.attributes.color.needsUpdate = true;
    g.setDrawRange(0, (end - begin) * 2);
  }
}
