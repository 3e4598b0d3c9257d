// The page's data: the JSON that irk embeds in <script id="irk-data">, with its typed arrays
// decoded from base64 (docs/viewer.md lists the fields).

export function decode(text, Type) {
  if (!text) return new Type(0);
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

// Decodes each named field of `o` as its typed array.
function decodeFields(o, types) {
  for (const [key, Type] of Object.entries(types)) o[key] = decode(o[key], Type);
}

export function readData() {
  const element = document.getElementById('irk-data');
  if (!element) throw new Error('irk viewer: the page holds no data (no #irk-data element)');
  const data = JSON.parse(element.textContent);
  if (data.format !== 'irk-view 1') throw new Error(`irk viewer: unknown data format '${data.format}'`);
  data.times = decode(data.times, Float64Array);
  data.links = data.robot_links.length;
  for (const m of data.methods) {
    decodeFields(m, {
      times: Float64Array, link_poses: Float32Array, desired: Float32Array, actual: Float32Array, series: Float32Array,
      rungs: Uint8Array, binding: Uint8Array, witnesses: Float32Array, witness_offsets: Uint32Array,
    });
    m.clouds = m.clouds ? decode(m.clouds, Int32Array) : null;
    m.frames = m.times.length;
    m.contacts = m.contacts ? decode(m.contacts, Uint8Array) : null;
    m.physics_clearance = m.physics_clearance ? decode(m.physics_clearance, Float32Array) : null;
    if (m.camera) {
      // Per frame its time, whether its map was used, the camera's pose, the counts (seen,
      // self-filtered, beyond the map) and its points (offsets; the first `kept` of a frame's are
      // those the controller kept, the rest those the self-filter removed).
      decodeFields(m.camera, {
        times: Float64Array, used: Uint8Array, poses: Float32Array, counts: Uint32Array, offsets: Uint32Array,
        kept: Uint32Array, points: Float32Array,
      });
      m.camera.frames = m.camera.times.length;
    }
  }
  for (const mesh of data.meshes) {
    mesh.positions = decode(mesh.positions, Float32Array);
    mesh.indices = decode(mesh.indices, Uint32Array);
  }
  for (const o of data.obstacles) {
    if (o.poses) o.poses = decode(o.poses, Float32Array);
    if (o.cloud) o.cloud.points = decode(o.cloud.points, Float32Array);
  }
  for (const c of data.replay_clouds) c.points = decode(c.points, Float32Array);
  return data;
}

// The camera frame in use at time t: the last one taken at or before t whose map the controller
// used (-1 before the first).
export function cameraFrameAt(camera, t) {
  let lo = 0, hi = camera.frames;  // the first frame after t
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (camera.times[mid] <= t + 1e-9) lo = mid + 1; else hi = mid;
  }
  let f = lo - 1;
  while (f >= 0 && !camera.used[f]) --f;
  return f;
}

// The spans [t0, t1) of a method's frames in which the physics had an arm–obstacle pair in
// contact (each frame stands for its step and those after it up to the next frame).
export function contactSpans(method, frameTime) {
  const spans = [];
  const c = method.contacts, times = method.times;
  if (!c) return spans;
  for (let f = 0; f < c.length; ++f) {
    if (!c[f]) continue;
    const end = f + 1 < times.length ? times[f + 1] : times[f] + frameTime;
    if (spans.length && spans[spans.length - 1][1] === times[f]) spans[spans.length - 1][1] = end;
    else spans.push([times[f], end]);
  }
  return spans;
}

// The frame of `times` nearest to t (times ascending).
export function nearestFrame(times, t) {
  const n = times.length;
  if (n === 0) return 0;
  let lo = 0, hi = n - 1;
  while (lo < hi) {
    const mid = (lo + hi) >> 1;
    if (times[mid] < t) lo = mid + 1; else hi = mid;
  }
  if (lo > 0 && Math.abs(times[lo - 1] - t) <= Math.abs(times[lo] - t)) return lo - 1;
  return lo;
}

// The view the URL hash asks for: #t=2.5&method=irk (unknown keys are reported, not ignored).
export function parseHash(hash) {
  const view = {}, unknown = [];
  const text = hash.startsWith('#') ? hash.slice(1) : hash;
  if (!text) return { view, unknown };
  for (const part of text.split('&')) {
    if (!part) continue;
    const eq = part.indexOf('=');
    const key = decodeURIComponent(eq < 0 ? part : part.slice(0, eq));
    const value = eq < 0 ? '' : decodeURIComponent(part.slice(eq + 1));
    if (key === 't') {
      const t = Number(value);
      if (value === '' || !Number.isFinite(t)) unknown.push(`t=${value} (not a number)`); else view.t = t;
    } else if (key === 'method') {
      view.method = value;
    } else if (key === 'speed') {
      const s = Number(value);
      if (!(s > 0) || !Number.isFinite(s)) unknown.push(`speed=${value} (not a number > 0)`); else view.speed = s;
    } else if (key === 'ghosts' || key === 'collision' || key === 'frames') {
      view[key] = value === '1' || value === 'true';
    } else {
      unknown.push(key);
    }
  }
  return { view, unknown };
}
