// The page's data: the JSON that irk embeds in <script id="irk-data">, with its typed arrays
// decoded from base64 (docs/viewer.md lists the fields).

export function decode(text, Type) {
  if (!text) return new Type(0);
  const bin = atob(text);
  const bytes = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) bytes[i] = bin.charCodeAt(i);
  return new Type(bytes.buffer);
}

export function readData() {
  const element = document.getElementById('irk-data');
  if (!element) throw new Error('irk viewer: the page holds no data (no #irk-data element)');
  const data = JSON.parse(element.textContent);
  if (data.format !== 'irk-view 1') throw new Error(`irk viewer: unknown data format '${data.format}'`);
  data.times = decode(data.times, Float64Array);
  data.links = data.robot_links.length;
  for (const m of data.methods) {
    m.times = decode(m.times, Float64Array);
    m.link_poses = decode(m.link_poses, Float32Array);
    m.desired = decode(m.desired, Float32Array);
    m.actual = decode(m.actual, Float32Array);
    m.series = decode(m.series, Float32Array);
    m.rungs = decode(m.rungs, Uint8Array);
    m.binding = decode(m.binding, Uint8Array);
    m.witnesses = decode(m.witnesses, Float32Array);
    m.witness_offsets = decode(m.witness_offsets, Uint32Array);
    m.clouds = m.clouds ? decode(m.clouds, Int32Array) : null;
    m.frames = m.times.length;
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
