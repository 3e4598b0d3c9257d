// The irk viewer: glue between the run's data, three.js (the scene, OrbitControls) and uPlot
// (the charts). window.irkView is its interface for tests and scripts (docs/viewer.md).
import * as THREE from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import 'uplot/dist/uPlot.min.css';
import './style.css';
import { readData, nearestFrame, parseHash, contactSpans } from './data.js';
import { Robot, Obstacles, Witnesses, GeometryCache, pathLine, METHOD_COLORS } from './scene.js';
import { Charts } from './charts.js';
import { CameraView } from './camera.js';
import { physicsTable, physicsNow } from './physics.js';

THREE.Object3D.DEFAULT_UP.set(0, 0, 1);

function element(tag, attributes = {}, children = []) {
  const e = document.createElement(tag);
  for (const [k, v] of Object.entries(attributes)) {
    if (k === 'text') e.textContent = v; else e.setAttribute(k, v);
  }
  for (const c of children) e.appendChild(c);
  return e;
}

function checkbox(id, label, checked) {
  const input = element('input', { type: 'checkbox', id });
  input.checked = checked;
  return { input, node: element('label', { for: id }, [input, document.createTextNode(` ${label}`)]) };
}

function start() {
  const data = readData();
  const inspect = data.kind === 'inspect';
  const times = data.times;
  const duration = times.length ? times[times.length - 1] : 0;

  // ---- layout ----
  const view = element('div', { id: 'view' });
  const side = element('div', { id: 'side' });
  const bar = element('div', { id: 'bar' });
  document.body.appendChild(element('div', { id: 'app' }, [element('div', { id: 'main' }, [view, side]), bar]));
  side.appendChild(element('h1', { text: data.title || data.robot }));
  const info = element('div', { id: 'info' });
  side.appendChild(info);
  const physics = physicsTable(data, document);
  if (physics) side.appendChild(physics);
  const physicsLine = element('div', { id: 'physics-now' });
  const cameraLine = element('div', { id: 'camera-now' });
  side.append(physicsLine, cameraLine);
  const chartBox = element('div', { id: 'charts' });
  side.appendChild(chartBox);

  const play = element('button', { id: 'play', type: 'button', text: '▶' });
  const slider = element('input', { id: 'time', type: 'range', min: '0', max: String(Math.max(times.length - 1, 0)), step: '1', value: '0' });
  const clock = element('span', { id: 'clock' });
  const speed = element('select', { id: 'speed' });
  for (const s of [0.1, 0.25, 0.5, 1, 2, 4]) speed.appendChild(element('option', { value: String(s), text: `${s}×` }));
  speed.value = '1';
  const methodSelect = element('select', { id: 'method' });
  data.methods.forEach((m) => methodSelect.appendChild(element('option', { value: m.name, text: m.name })));
  const ghosts = checkbox('ghosts', 'others as ghosts', !inspect && data.methods.length > 1);
  const visual = checkbox('visual', 'visual', true);
  const collision = checkbox('collision', 'collision shapes', inspect);
  const frames = checkbox('frames', 'link frames', inspect);
  const witnessBox = checkbox('witnesses', 'witnesses', true);
  const paths = checkbox('paths', 'tip paths', true);
  const cloudBox = checkbox('clouds', 'clouds', true);
  const hasCamera = data.methods.some((m) => m.camera);
  const cameraBox = checkbox('camera', 'camera', true);
  const keptBox = checkbox('camera_points', 'camera points', true);
  const filteredBox = checkbox('self_filtered', 'self-filtered', true);
  // Every toggle by the name the hash and setLook use.
  const toggles = { ghosts, visual, collision, frames, witnesses: witnessBox, paths, clouds: cloudBox };
  if (hasCamera) Object.assign(toggles, { camera: cameraBox, camera_points: keptBox, self_filtered: filteredBox });
  if (!inspect) bar.append(play, slider, clock, speed, methodSelect, ghosts.node);
  bar.append(visual.node, collision.node, frames.node);
  if (!inspect) bar.append(witnessBox.node, paths.node, cloudBox.node);
  if (hasCamera) bar.append(cameraBox.node, keptBox.node, filteredBox.node);

  const lines = [];
  if (inspect) {
    lines.push(`${data.robot}: ${data.links} links, collision shapes: ${data.link_geometry}`);
    lines.push(`q = [${data.q.map((v) => v.toFixed(4)).join(', ')}]`);
  } else {
    lines.push(`${data.methods.length} method(s), ${times.length} frame${times.length === 1 ? '' : 's'} of ${duration.toFixed(3)} s ` +
      `(every ${data.stride} control steps of ${data.dt} s)`);
    lines.push(`d_S = ${(data.safety_distance * 1000).toFixed(0)} mm, σ2 = ${(data.sigma2 * 1000).toFixed(0)} mm; ` +
      'witness segments red at d_S, green at d_S+σ2; a link glows red while a row of its binds');
  }
  for (const n of data.notes) lines.push(`note: ${n}`);
  const hashNote = element('div', { class: 'note' });
  info.append(...lines.map((t) => element('div', { text: t })), hashNote);

  // ---- scene ----
  const renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(window.devicePixelRatio);
  view.appendChild(renderer.domElement);
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0xf4f5f7);
  scene.add(new THREE.HemisphereLight(0xffffff, 0x8a8f99, 2.2));
  const sun = new THREE.DirectionalLight(0xffffff, 1.6);
  sun.position.set(2, -3, 4);
  scene.add(sun);

  const camera = new THREE.PerspectiveCamera(45, 1, 0.01, 100);
  const controls = new OrbitControls(camera, renderer.domElement);

  const cache = new GeometryCache(data.meshes);  // one GPU buffer per mesh, shared by every robot
  const robots = data.methods.map((m, k) => new Robot(data, m, k, cache));
  robots.forEach((r) => scene.add(r.root));
  const obstacles = new Obstacles(data, cache);
  scene.add(obstacles.root);
  const witnesses = new Witnesses(32, data.safety_distance ?? 0, data.sigma2 ?? 1);
  scene.add(witnesses.object);
  const pathGroup = new THREE.Group();
  if (!inspect && data.methods.length) {
    pathGroup.add(pathLine(data.methods[0].desired, 0x444444, true));
    data.methods.forEach((m, k) => pathGroup.add(pathLine(m.actual, METHOD_COLORS[k % METHOD_COLORS.length], false)));
  }
  scene.add(pathGroup);
  const cameraView = new CameraView(data);
  if (hasCamera) scene.add(cameraView.root);

  // The camera looks from the front right, above, at the space the arm sweeps (every method, a
  // few instants) and the obstacles that move.
  const box = new THREE.Box3();
  for (const f of [0, 0.25, 0.5, 0.75, 1].map((s) => Math.round(s * Math.max(times.length - 1, 0)))) {
    robots.forEach((r) => r.setFrame(f, false));
    obstacles.setFrame(f, -1);
    scene.updateMatrixWorld(true);
    for (const r of robots) box.expandByObject(r.root);
    for (const o of obstacles.items) if (o.data.poses) box.expandByObject(o.object);
  }
  if (box.isEmpty()) box.set(new THREE.Vector3(-0.5, -0.5, 0), new THREE.Vector3(0.5, 0.5, 1));
  const centre = box.getCenter(new THREE.Vector3());
  const size = Math.max(box.getSize(new THREE.Vector3()).length(), 0.2);
  controls.target.copy(centre);
  // A flat scene (a planar arm) is seen from above, tilted a little; any other from the front
  // right, above.
  const extent = box.getSize(new THREE.Vector3());
  const flat = extent.z < 0.05 * Math.max(extent.x, extent.y);
  const direction = flat ? new THREE.Vector3(0, -0.35, 1.2) : new THREE.Vector3(0.9, -1.2, 0.6);
  camera.position.copy(centre).add(direction.multiplyScalar(size * 0.85));
  // The floor grid: 10 cm squares under a robot of a metre or so, wider ones under a larger scene.
  const cell = Math.pow(10, Math.floor(Math.log10(size / 2)));
  const cells = 2 * Math.ceil(size / cell);
  const grid = new THREE.GridHelper(cells * cell, cells, 0x9aa0a8, 0xd0d4da);
  grid.rotateX(Math.PI / 2);
  grid.position.set(Math.round(centre.x / cell) * cell, Math.round(centre.y / cell) * cell, 0);
  scene.add(grid);
  camera.near = size / 200;
  camera.far = size * 50;
  controls.update();

  // ---- state ----
  const state = { frame: 0, playing: false, speed: 1, method: 0 };
  const method = () => data.methods[state.method];

  function resize() {
    const w = view.clientWidth, h = view.clientHeight;
    renderer.setSize(w, h, false);
    camera.aspect = w / Math.max(h, 1);
    camera.updateProjectionMatrix();
    if (charts) charts.resize(side.clientWidth);
  }

  function applyLook() {
    robots.forEach((r, k) => r.setLook({
      visible: k === state.method || ghosts.input.checked,
      ghost: k !== state.method,
      showVisual: visual.input.checked,
      showCollision: collision.input.checked,
      showFrames: frames.input.checked,
    }));
    witnesses.object.visible = witnessBox.input.checked;
    pathGroup.visible = paths.input.checked;
    obstacles.root.children.forEach((c) => {
      if (c.isPoints) c.material.visible = cloudBox.input.checked;
    });
    cameraView.setLook({ camera: cameraBox.input.checked, points: keptBox.input.checked, filtered: filteredBox.input.checked });
  }

  function showFrame(frame) {
    state.frame = Math.max(0, Math.min(frame, Math.max(times.length - 1, 0)));
    robots.forEach((r, k) => r.setFrame(state.frame, k === state.method));
    const m = method();
    const cloud = m.clouds && state.frame < m.clouds.length ? m.clouds[state.frame] : -1;
    obstacles.setFrame(state.frame, cloud);
    witnesses.setFrame(m, state.frame);
    slider.value = String(state.frame);
    const t = times[state.frame] ?? 0;
    physicsLine.textContent = physicsNow(m, state.frame);
    if (hasCamera) {
      cameraView.setTime(m, t);
      const c = cameraView.shown;
      cameraLine.textContent = !m.camera ? `${m.name} has no camera`
        : c.frame < 0 ? 'camera: no frame yet'
          : `camera frame of t = ${c.t.toFixed(3)} s: ${c.seen} points, ${c.filtered} self-filtered, ${c.beyond} beyond the map ` +
            `(drawn: ${cameraView.kept.geometry.drawRange.count} kept, ${cameraView.filtered.geometry.drawRange.count} self-filtered)`;
    }
    clock.textContent = `t = ${t.toFixed(3)} s / ${duration.toFixed(3)} s`;
    if (charts) charts.setTime(t);
    scene.updateMatrixWorld(true);
  }

  function writeHash() {
    const t = times[state.frame] ?? 0;
    const hash = `#t=${+t.toFixed(6)}&method=${encodeURIComponent(method().name)}`;
    if (location.hash !== hash) history.replaceState(null, '', hash);
  }

  function readHash() {
    const { view: v, unknown } = parseHash(location.hash);
    const problems = unknown.map((u) => `unknown or bad view key in the URL: ${u}`);
    if (v.method !== undefined) {
      const k = data.methods.findIndex((m) => m.name === v.method);
      if (k < 0) problems.push(`no method '${v.method}' (the page has ${data.methods.map((m) => m.name).join(', ')})`);
      else state.method = k;
      methodSelect.value = method().name;
    }
    if (v.speed !== undefined) { state.speed = v.speed; speed.value = String(v.speed); }
    for (const key of ['ghosts', 'collision', 'frames']) {
      if (v[key] !== undefined) toggles[key].input.checked = v[key];
    }
    hashNote.textContent = problems.join('; ');
    applyLook();
    if (v.t !== undefined) pause();
    showFrame(v.t !== undefined ? nearestFrame(times, v.t) : state.frame);
  }

  const charts = inspect || !times.length ? null : new Charts(chartBox, data, (t) => {
    pause();
    showFrame(nearestFrame(times, t));
    writeHash();
  });

  function pause() {
    state.playing = false;
    play.textContent = '▶';
  }

  play.addEventListener('click', () => {
    state.playing = !state.playing;
    if (state.playing && state.frame >= times.length - 1) showFrame(0);
    play.textContent = state.playing ? '❚❚' : '▶';
    if (!state.playing) writeHash();
  });
  slider.addEventListener('input', () => { pause(); showFrame(Number(slider.value)); writeHash(); });
  speed.addEventListener('change', () => { state.speed = Number(speed.value); });
  methodSelect.addEventListener('change', () => {
    state.method = data.methods.findIndex((m) => m.name === methodSelect.value);
    applyLook();
    showFrame(state.frame);
    writeHash();
  });
  for (const c of Object.values(toggles)) c.input.addEventListener('change', applyLook);
  window.addEventListener('hashchange', readHash);
  window.addEventListener('resize', resize);

  let last = null, simTime = 0;
  function loop(now) {
    if (state.playing && times.length > 1) {
      if (last !== null) {
        simTime = Math.min((times[state.frame] ?? 0) + ((now - last) / 1000) * state.speed, duration);
        const next = nearestFrame(times, simTime);
        if (next !== state.frame) showFrame(next);
        if (simTime >= duration) { state.playing = false; play.textContent = '▶'; writeHash(); }
      }
    }
    last = now;
    controls.update();
    renderer.render(scene, camera);
    requestAnimationFrame(loop);
  }

  resize();
  // Opened plainly, the run plays once from the start; a hash names an instant to look at.
  const autoplay = !inspect && times.length > 1 && !location.hash;
  readHash();
  if (autoplay) {
    state.playing = true;
    play.textContent = '❚❚';
  }
  renderer.render(scene, camera);

  const world = (o) => o.getWorldPosition(new THREE.Vector3()).toArray();
  window.irkView = {
    ready: true,
    data,
    times: () => Array.from(times),
    methods: () => data.methods.map((m) => m.name),
    time: () => times[state.frame] ?? 0,
    frame: () => state.frame,
    method: () => method().name,
    setTime: (t) => {
      pause();
      showFrame(nearestFrame(times, t));
      writeHash();
      renderer.render(scene, camera);
      return times[state.frame];
    },
    playing: () => state.playing,
    setMethod: (name) => { methodSelect.value = name; methodSelect.dispatchEvent(new Event('change')); },
    // World positions of every link frame of a method's robot (the selected one by default), as drawn.
    linkPositions: (name) => {
      const k = name === undefined ? state.method : data.methods.findIndex((m) => m.name === name);
      scene.updateMatrixWorld(true);
      return robots[k].links.map((l) => world(l.group));
    },
    obstaclePositions: () => { scene.updateMatrixWorld(true); return obstacles.items.map((o) => world(o.object)); },
    // The camera frame drawn now: its time, counts, points (kept, removed; flat x, y, z), pose, visibility.
    cameraPoints: () => cameraView.drawn(),
    // Each method's physics totals (summary.json's), and the spans [t0, t1) its frames mark in contact.
    physics: () => Object.fromEntries(data.methods.map((m) => [m.name, m.physics ?? null])),
    contactSpans: (name) => {
      const m = data.methods.find((x) => x.name === name);
      if (!m) throw new Error(`contactSpans: no method '${name}'`);
      return contactSpans(m, data.dt * data.stride);
    },
    witnessPairs: () => witnesses.pairs.map((p) => ({ link: Array.from(p.link), obstacle: Array.from(p.obstacle), distance: p.distance })),
    setLook: (look) => {
      for (const [k, v] of Object.entries(look)) {
        const box = toggles[k];
        if (!box) throw new Error(`setLook: no toggle '${k}'`);
        box.input.checked = !!v;
      }
      applyLook();
      renderer.render(scene, camera);
    },
    setCamera: ({ position, target, fov }) => {
      if (fov) camera.fov = fov;
      camera.position.set(...position);
      controls.target.set(...target);
      controls.update();
      camera.updateProjectionMatrix();
      renderer.render(scene, camera);
    },
    camera: () => ({
      position: camera.position.toArray(), target: controls.target.toArray(), up: camera.up.toArray(),
      fov: camera.fov, aspect: camera.aspect, near: camera.near, far: camera.far,
      canvas: renderer.domElement.getBoundingClientRect().toJSON(),
    }),
    render: () => renderer.render(scene, camera),
  };
  document.body.dataset.ready = '1';
  requestAnimationFrame(loop);
}

try {
  start();
} catch (e) {
  document.body.dataset.error = String(e && e.message ? e.message : e);
  document.body.appendChild(element('pre', { id: 'error', text: `irk viewer: ${document.body.dataset.error}` }));
  throw e;
}
