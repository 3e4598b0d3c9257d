// The viewer in a real browser: Debian's Chromium, headless, driven through the DevTools protocol
// (puppeteer-core). The pages are made by the irk command under test (IRK_CLI) from the project's
// default scenario and robot; the reference kinematics come from the irk Python module
// (fk_reference.py) applied to the run's CSV files.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';
import { PNG } from 'pngjs';

const here = path.dirname(fileURLToPath(import.meta.url));
const projectDir = process.env.IRK_PROJECT_DIR ?? path.resolve(here, '..', '..');
const cli = process.env.IRK_CLI ?? path.join(projectDir, 'build', 'apps', 'irk');
const cameraPageWriter = process.env.IRK_CAMERA_PAGE ?? path.join(projectDir, 'build', 'tests', 'camera_view_page');
const python = process.env.IRK_PYTHON ?? '/usr/bin/python3';
const chromium = process.env.IRK_CHROMIUM ?? '/usr/bin/chromium';
const work = fs.mkdtempSync(path.join(process.env.IRK_TEST_TMP ?? os.tmpdir(), 'irk-viewer-'));
const scenario = path.join(projectDir, 'data', 'scenarios', 'irk7_moving_sphere.yaml');
const urdf = path.join(projectDir, 'robots', 'irk7', 'irk7.urdf');
const inspectQ = '0.3,-0.6,0.2,1.4,-0.3,0.8,0.1';
const WIDTH = 1280, HEIGHT = 760;
const BACKGROUND = [0xf4, 0xf5, 0xf7];

let browser;
const run = path.join(work, 'run');
const inspectPage = path.join(work, 'inspect.html');
const boxes = path.join(projectDir, 'data', 'scenarios', 'irk7_boxes.yaml');
const mujocoRun = path.join(work, 'mujoco');
const cameraPage = path.join(work, 'camera.html');

function fkReference(args) {
  return JSON.parse(execFileSync(python, [path.join(here, 'fk_reference.py'), ...args], { encoding: 'utf8' }));
}

// A page of the viewer, with every console error, page error and failed load collected.
async function open(file, hash = '') {
  const page = await browser.newPage();
  await page.setViewport({ width: WIDTH, height: HEIGHT, deviceScaleFactor: 1 });
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`failed load: ${r.url()} ${r.failure()?.errorText}`));
  await page.goto(pathToFileURL(file).href + hash, { waitUntil: 'load' });
  await page.waitForFunction(() => (window.irkView && window.irkView.ready) || document.body.dataset.error, { timeout: 30000 });
  const error = await page.evaluate(() => document.body.dataset.error ?? null);
  assert.equal(error, null, `the page reported: ${error}`);
  return { page, problems };
}

// The pixel (x right, y down, in CSS pixels of the page) where a world point appears, by the
// pinhole camera the page reports (position, target, up, vertical field of view), computed here.
function project([px, py, pz], cam) {
  const sub = (a, b) => a.map((v, i) => v - b[i]);
  const dot = (a, b) => a.reduce((s, v, i) => s + v * b[i], 0);
  const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
  const unit = (a) => { const n = Math.hypot(...a); return a.map((v) => v / n); };
  const forward = unit(sub(cam.target, cam.position));
  const right = unit(cross(forward, cam.up));
  const up = cross(right, forward);
  const d = sub([px, py, pz], cam.position);
  const z = dot(d, forward);
  const f = 1 / Math.tan((cam.fov * Math.PI) / 360);
  const ndcX = (f / cam.aspect) * dot(d, right) / z, ndcY = f * dot(d, up) / z;
  return [cam.canvas.x + (ndcX + 1) / 2 * cam.canvas.width, cam.canvas.y + (1 - ndcY) / 2 * cam.canvas.height];
}

async function screenshot(page) {
  return PNG.sync.read(Buffer.from(await page.screenshot({ type: 'png' })));
}

function pixel(png, [x, y]) {
  const i = (Math.round(y) * png.width + Math.round(x)) * 4;
  return [png.data[i], png.data[i + 1], png.data[i + 2]];
}

// The README's witness colour (three.js's linear RGB, shown in sRGB, 8 bits a channel): red at or
// inside d_S, to yellow halfway through sigma2, to green at d_S + sigma2 and beyond.
function witnessRgb(d, dS, sigma2) {
  const s = Math.min(Math.max((d - dS) / sigma2, 0), 1);
  const linear = d <= dS ? [1, 0, 0] : [Math.min(1, 2 - 2 * s), Math.min(1, 2 * s), 0];
  const srgb = (c) => (c <= 0.0031308 ? 12.92 * c : 1.055 * c ** (1 / 2.4) - 0.055);
  return linear.map((c) => Math.round(255 * srgb(c)));
}

// Distance in pixels from a point to the segment between two pixel positions.
function segmentPixels(p, [a, b]) {
  const ab = [b[0] - a[0], b[1] - a[1]];
  const len2 = ab[0] ** 2 + ab[1] ** 2;
  const u = len2 > 0 ? Math.min(Math.max(((p[0] - a[0]) * ab[0] + (p[1] - a[1]) * ab[1]) / len2, 0), 1) : 0;
  return Math.hypot(a[0] + u * ab[0] - p[0], a[1] + u * ab[1] - p[1]);
}

const isBackground = (c) => c.every((v, i) => Math.abs(v - BACKGROUND[i]) <= 3);
const near = (a, b, tol) => a.every((v, i) => Math.abs(v - b[i]) <= tol);

before(async () => {
  assert.ok(fs.existsSync(cli), `the irk command is not at ${cli} (IRK_CLI)`);
  execFileSync(cli, ['run', scenario, '-o', run, '--force'], { stdio: 'pipe' });
  execFileSync(cli, ['inspect', urdf, '--tip', 'irk7_tool0', '--q', inspectQ, '--link-geometry', 'capsules',
    '--html', inspectPage], { stdio: 'pipe' });
  execFileSync(cli, ['run', boxes, '-o', mujocoRun, '--plant', 'mujoco', '--force'], { stdio: 'pipe' });
  assert.ok(fs.existsSync(cameraPageWriter), `the camera page writer is not at ${cameraPageWriter} (IRK_CAMERA_PAGE)`);
  execFileSync(cameraPageWriter, [scenario, cameraPage], { stdio: 'pipe' });
  try {
    browser = await puppeteer.launch({
      executablePath: chromium,
      headless: true,
      args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-gpu-sandbox',
        '--allow-file-access-from-files'],
    });
  } catch (e) {
    throw new Error(`cannot start Chromium at ${chromium} (IRK_CHROMIUM): ${e.message}`);
  }
});

after(async () => {
  if (browser) await browser.close();
  fs.rmSync(work, { recursive: true, force: true });
});

test('the run page opens from disk with no error and reports ready', async () => {
  const { page, problems } = await open(path.join(run, 'view.html'));
  const methods = await page.evaluate(() => window.irkView.methods());
  assert.deepEqual(methods, ['irk', 'irk_plain', 'dls']);
  const times = await page.evaluate(() => window.irkView.times());
  assert.ok(times.length > 100, `only ${times.length} frames`);
  // Opened without a hash, the run plays: the arm moves past the sphere by itself.
  assert.equal(await page.evaluate(() => window.irkView.playing()), true);
  await page.waitForFunction(() => window.irkView.time() > 0.3, { timeout: 20000 });
  assert.deepEqual(problems, []);
  await page.close();
});

test('at given instants the links are where the CSV forward kinematics puts them (1e-6 m)', async () => {
  const { page, problems } = await open(path.join(run, 'view.html'));
  const times = await page.evaluate(() => window.irkView.times());
  const picks = [0, Math.floor(times.length / 3), Math.floor((2 * times.length) / 3), times.length - 1].map((k) => times[k]);
  const methods = ['irk', 'irk_plain', 'dls'];
  const reference = fkReference([scenario, run, ...methods.map((m) => `${m}:${picks.join(',')}`)]);
  let checked = 0;
  for (const method of methods) {
    await page.evaluate((m) => window.irkView.setMethod(m), method);
    for (const t of picks) {
      const shown = await page.evaluate((tt) => window.irkView.setTime(tt), t);
      assert.equal(shown, t);
      const positions = await page.evaluate((m) => window.irkView.linkPositions(m), method);
      const poses = Object.entries(reference[method]).find(([k]) => Number(k) === t)[1];
      assert.equal(positions.length, poses.length);
      positions.forEach((p, l) => {
        const expected = [poses[l][0][3], poses[l][1][3], poses[l][2][3]];
        for (let i = 0; i < 3; ++i) {
          assert.ok(Math.abs(p[i] - expected[i]) <= 1e-6,
            `${method} t=${t} link ${l} axis ${i}: page ${p[i]}, CSV kinematics ${expected[i]}`);
        }
        ++checked;
      });
    }
  }
  assert.ok(checked >= 3 * 4 * 8);
  assert.deepEqual(problems, []);
  await page.close();
});

test('the screenshot shows the arm and the obstacle where the camera projection says', async () => {
  const { page, problems } = await open(path.join(run, 'view.html'), '#t=0&method=irk');
  await page.evaluate(() => window.irkView.setLook({ ghosts: false, witnesses: false, paths: false }));
  // From +x, in front of the ball (at t = 0 it is the nearest thing to this camera).
  await page.evaluate(() => window.irkView.setCamera({ position: [1.6, -0.25, 1.0], target: [-0.3, -0.25, 0.45], fov: 45 }));
  const cam = await page.evaluate(() => window.irkView.camera());
  const png = await screenshot(page);
  const ball = await page.evaluate(() => window.irkView.obstaclePositions()[0]);
  assert.ok(near(ball, [0.2, -0.22, 0.7], 1e-6), `ball at ${ball}`);
  const c = pixel(png, project(ball, cam));
  assert.ok(c[0] > 120 && c[1] < 90 && c[2] < 90, `the ball's centre pixel is ${c}, not red`);
  // Each link's joint sphere (a visual element at its frame's origin) covers its projected origin.
  const data = await page.evaluate(() => window.irkView.data.robot_links.map((l) => l.visual.map((v) => [v.type, v.pose.slice(0, 3)])));
  const origins = await page.evaluate(() => window.irkView.linkPositions('irk'));
  let covered = 0;
  data.forEach((visual, l) => {
    if (!visual.some(([type, p]) => type === 'sphere' && Math.hypot(...p) < 1e-9)) return;
    const at = project(origins[l], cam);
    const colour = pixel(png, at);
    assert.ok(!isBackground(colour), `link ${l}'s origin at pixel ${at.map(Math.round)} shows the background`);
    ++covered;
  });
  assert.ok(covered >= 5, `only ${covered} links checked`);
  // The corner above everything is background.
  assert.ok(isBackground(pixel(png, [cam.canvas.x + 3, cam.canvas.y + 3])), 'the top-left corner is not background');
  // Looking away from the robot, the same pixels are background: the check sees the scene, not the page.
  await page.evaluate(() => window.irkView.setCamera({ position: [1.6, -0.25, 3.0], target: [3.0, -0.25, 3.0], fov: 45 }));
  const away = await screenshot(page);
  assert.ok(isBackground(pixel(away, project(ball, cam))), 'looking away, the ball is still drawn');
  assert.deepEqual(problems, []);
  await page.close();
});

test('the URL hash and the slider move the scene', async () => {
  const { page, problems } = await open(path.join(run, 'view.html'), '#t=2.5&method=dls');
  assert.equal(await page.evaluate(() => window.irkView.method()), 'dls');
  assert.ok(Math.abs((await page.evaluate(() => window.irkView.time())) - 2.5) < 1e-9);
  const at25 = await page.evaluate(() => window.irkView.linkPositions());
  const ref25 = fkReference([scenario, run, 'dls:2.5']).dls;
  const poses25 = Object.values(ref25)[0];
  at25.forEach((p, l) => assert.ok(Math.abs(p[0] - poses25[l][0][3]) < 1e-6 && Math.abs(p[2] - poses25[l][2][3]) < 1e-6));
  // A new hash moves it.
  await page.evaluate(() => { location.hash = '#t=4&method=irk'; });
  await page.waitForFunction(() => window.irkView.method() === 'irk' && Math.abs(window.irkView.time() - 4) < 1e-9);
  const at4 = await page.evaluate(() => window.irkView.linkPositions());
  assert.ok(Math.abs(at4[7][0] - at25[7][0]) > 1e-3 || Math.abs(at4[7][1] - at25[7][1]) > 1e-3, 'the arm did not move');
  // The mouse on the slider: a click at 3/4 of its width lands near 3/4 of the run.
  const box = await (await page.$('#time')).boundingBox();
  await page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2);
  const times = await page.evaluate(() => window.irkView.times());
  const t = await page.evaluate(() => window.irkView.time());
  const end = times[times.length - 1];
  assert.ok(Math.abs(t - 0.75 * end) < 0.05 * end, `the slider went to ${t} s`);
  const hash = await page.evaluate(() => location.hash);
  const written = /^#t=([0-9.e+-]+)&method=irk$/.exec(hash);
  assert.ok(written && Math.abs(Number(written[1]) - t) < 1e-6, `the hash says ${hash} at t = ${t}`);
  // A click on the clearance chart jumps there.
  const over = await (await page.$('[data-chart="clearance"] .u-over')).boundingBox();
  await page.mouse.click(over.x + over.width * 0.25, over.y + over.height / 2);
  const jumped = await page.evaluate(() => window.irkView.time());
  assert.ok(Math.abs(jumped - 0.25 * end) < 0.05 * end, `the chart click went to ${jumped} s`);
  // Play moves time forward.
  await page.click('#play');
  await page.waitForFunction((t0) => window.irkView.time() > t0 + 0.1, { timeout: 10000 }, jumped);
  await page.click('#play');
  // A bad hash is reported on the page, not ignored.
  await page.evaluate(() => { location.hash = '#t=1&method=nope&zoom=2'; });
  await page.waitForFunction(() => document.querySelector('#info .note').textContent.includes('nope'));
  const note = await page.evaluate(() => document.querySelector('#info .note').textContent);
  assert.match(note, /zoom/);
  assert.deepEqual(problems, []);
  await page.close();
});

test('witness segments are drawn near the ball, coloured against d_S and sigma2', async () => {
  const { page, problems } = await open(path.join(run, 'view.html'), '#t=3.5&method=irk');
  const pairs = await page.evaluate(() => window.irkView.witnessPairs());
  assert.ok(pairs.length > 0, 'no witness pair at t = 3.5');
  for (const p of pairs) {
    const length = Math.hypot(...p.link.map((v, i) => v - p.obstacle[i]));
    assert.ok(Math.abs(length - Math.abs(p.distance)) < 1e-5, `segment ${length} m for distance ${p.distance}`);
  }
  // The colours drawn: each pair's end points (6 px squares drawn over everything) in the colour
  // the README gives for its distance, red at d_S to green at d_S + sigma2 through yellow.
  const { dS, sigma2 } = await page.evaluate(() => ({ dS: window.irkView.data.safety_distance, sigma2: window.irkView.data.sigma2 }));
  assert.ok(dS > 0 && sigma2 > 0, `d_S ${dS}, sigma2 ${sigma2}`);
  // Without the see-through shapes (ghosts, collision shapes), which are drawn after and over them.
  await page.evaluate(() => window.irkView.setLook({ ghosts: false, collision: false, witnesses: true }));
  const cam = await page.evaluate(() => window.irkView.camera());
  const png = await screenshot(page);
  const expected = pairs.map((p) => witnessRgb(p.distance, dS, sigma2));
  const ends = pairs.map((p) => [project(p.link, cam), project(p.obstacle, cam)]);
  let checked = 0;
  const seen = new Set();
  pairs.forEach((p, k) => {
    for (const at of ends[k]) {
      // Only where no pair of another colour is drawn within 6 px (the one drawn last would show).
      const crowded = ends.some((other, j) => j !== k && !near(expected[j], expected[k], 6) && segmentPixels(at, other) < 6);
      if (crowded || at[0] < 3 || at[1] < 3 || at[0] > WIDTH - 3 || at[1] > HEIGHT - 3) continue;
      const c = pixel(png, at);
      assert.ok(near(c, expected[k], 6), `pair at ${p.distance.toFixed(4)} m (d_S ${dS}, sigma2 ${sigma2}): ` +
        `pixel ${at.map(Math.round)} is ${c}, expected ${expected[k]}`);
      seen.add(expected[k].join(','));
      ++checked;
    }
  });
  assert.ok(checked >= 4, `only ${checked} witness end points checked`);
  assert.ok(seen.size >= 2, `the pairs checked were all one colour (${[...seen]}): the colour rule is not exercised`);
  // The README's picture: the default camera at this instant.
  if (process.env.IRK_SCREENSHOT_OUT) {
    await page.setViewport({ width: 1100, height: 620, deviceScaleFactor: 1 });
    await page.evaluate(() => window.irkView.render());
    await new Promise((r) => setTimeout(r, 300));
    await page.screenshot({ path: process.env.IRK_SCREENSHOT_OUT, type: 'png' });
  }
  assert.deepEqual(problems, []);
  await page.close();
});

test('irk inspect --html shows the robot at q with its collision shapes and link frames', async () => {
  const { page, problems } = await open(inspectPage);
  const positions = await page.evaluate(() => window.irkView.linkPositions());
  const poses = fkReference(['--urdf', urdf, '--tip', 'irk7_tool0', '--q', inspectQ]).q['0'];
  positions.forEach((p, l) => {
    for (let i = 0; i < 3; ++i) assert.ok(Math.abs(p[i] - poses[l][i][3]) <= 1e-6, `link ${l}: ${p} vs reference`);
  });
  const look = await page.evaluate(() => ({
    collision: document.getElementById('collision').checked,
    frames: document.getElementById('frames').checked,
    capsules: window.irkView.data.robot_links.reduce((n, l) => n + l.collision.filter((c) => c.type === 'capsule').length, 0),
  }));
  assert.deepEqual([look.collision, look.frames], [true, true]);
  assert.ok(look.capsules >= 8, `${look.capsules} capsules`);
  assert.deepEqual(problems, []);
  await page.close();
});

const hexRgb = (c) => [(c >> 16) & 255, (c >> 8) & 255, c & 255];

test('a MuJoCo run shows the physics of each method and marks in time the frames in contact', async () => {
  const { page, problems } = await open(path.join(mujocoRun, 'view.html'), '#t=0&method=irk_plain');
  const summary = JSON.parse(fs.readFileSync(path.join(mujocoRun, 'summary.json'), 'utf8'));
  const methods = await page.evaluate(() => window.irkView.methods());  // the scenario's order
  assert.deepEqual([...methods].sort(), Object.keys(summary.methods).sort());
  assert.deepEqual(await page.evaluate(() => window.irkView.physics()),
    Object.fromEntries(methods.map((m) => [m, summary.methods[m].physics])));
  // The table: a column a method, its cells summary.json's numbers.
  const table = await page.evaluate(() => Array.from(document.querySelectorAll('#physics tr'), (r) => Array.from(r.cells, (c) => c.textContent)));
  assert.deepEqual(table[0], ['', ...methods]);
  const row = (label) => table.find((r) => r[0].startsWith(label)).slice(1);
  assert.deepEqual(row('arm–obstacle contacts'), methods.map((m) => String(summary.methods[m].physics.contacts)));
  assert.deepEqual(row('steps in contact'), methods.map((m) => `${summary.methods[m].physics.contact_steps} of ${summary.methods[m].physics.steps}`));
  assert.deepEqual(row('deepest penetration'), methods.map((m) => `${(summary.methods[m].physics.max_penetration * 1000).toFixed(1)} mm`));
  assert.deepEqual(row('torque saturation'), methods.map((m) => String(summary.methods[m].physics.torque_saturation_steps)));
  // The plain QP touches a box; irk does not. Each span of contact starts at a frame the page
  // says is in contact, and the frame before it is not.
  assert.ok(summary.methods.irk_plain.physics.contact_steps > 0);
  assert.deepEqual(await page.evaluate(() => window.irkView.contactSpans('irk')), []);
  const spans = await page.evaluate(() => window.irkView.contactSpans('irk_plain'));
  assert.ok(spans.length > 0, 'no span of contact for irk_plain');
  const data = await page.evaluate(() => ({ dt: window.irkView.data.dt, stride: window.irkView.data.stride }));
  const inContact = summary.methods.irk_plain.physics.contact_steps * data.dt;
  const marked = spans.reduce((s, [a, b]) => s + b - a, 0);
  assert.ok(marked >= inContact - data.dt * 1.5 && marked <= inContact * data.stride + data.dt * 1.5,
    `spans of ${marked} s for ${inContact} s in contact`);
  for (const [t0] of spans) {
    await page.evaluate((t) => window.irkView.setTime(t), t0);
    assert.match(await page.evaluate(() => document.getElementById('physics-now').textContent), /in contact/);
  }
  await page.evaluate((t) => window.irkView.setTime(t), Math.max(0, spans[0][0] - data.dt * data.stride));
  assert.match(await page.evaluate(() => document.getElementById('physics-now').textContent), /no contact/);
  // The bar of the longest span is drawn under the MuJoCo clearance chart, in irk_plain's colour.
  await page.evaluate(() => document.querySelector('[data-chart="physics_clearance"]').scrollIntoView());
  const over = await (await page.$('[data-chart="physics_clearance"] .u-over')).boundingBox();
  const [a, b] = spans.reduce((best, s) => (s[1] - s[0] > best[1] - best[0] ? s : best));
  const times = await page.evaluate(() => window.irkView.times());
  const end = Math.max(times[times.length - 1], times[0] + data.dt);
  const k = methods.indexOf('irk_plain');
  const at = [over.x + ((a + b) / 2 - times[0]) / (end - times[0]) * over.width, over.y + over.height - (k + 1) * 5 + 2];
  const png = await screenshot(page);
  assert.ok(near(pixel(png, at), hexRgb(0x2ca02c), 40), `the contact bar's pixel ${at.map(Math.round)} is ${pixel(png, at)}`);
  const clear = [at[0], at[1] - 5 * (k + 1)];  // above every bar: no bar is drawn there
  assert.ok(!near(pixel(png, clear), hexRgb(0x2ca02c), 40), `pixel ${clear.map(Math.round)} above the bars is a bar's colour`);
  assert.deepEqual(problems, []);
  await page.close();
});

// The camera frame in use at time t: the last one at or before t whose map was used.
function frameInUse(camera, t) {
  let f = -1;
  for (let k = 0; k < camera.times.length; ++k) if (camera.times[k] <= t + 1e-9 && camera.used[k]) f = k;
  return f;
}

test('the camera points of the frame in use are drawn beside the true scene and follow the time slider', async () => {
  const { page, problems } = await open(cameraPage, '#t=0.25&method=irk');
  const camera = await page.evaluate(() => {
    const c = window.irkView.data.methods[0].camera;
    return { times: Array.from(c.times), used: Array.from(c.used), offsets: Array.from(c.offsets), kept: Array.from(c.kept), points: Array.from(c.points) };
  });
  const expectDrawn = async (t) => {
    const f = frameInUse(camera, t);
    const drawn = await page.evaluate(() => window.irkView.cameraPoints());
    assert.equal(drawn.frame, f, `at t = ${t}`);
    assert.equal(drawn.t, camera.times[f]);
    const begin = camera.offsets[f], kept = camera.kept[f], end = camera.offsets[f + 1];
    assert.deepEqual(drawn.kept, camera.points.slice(begin * 3, (begin + kept) * 3));
    assert.deepEqual(drawn.removed, camera.points.slice((begin + kept) * 3, end * 3));
    assert.ok(drawn.kept.length > 0 && drawn.removed.length > 0);
    return drawn;
  };
  const at025 = await expectDrawn(0.25);
  assert.ok(Math.abs(at025.t - 0.2) < 1e-9, `the frame in use at 0.25 s was taken at ${at025.t}`);
  // Frame 5 gave no map: at 0.55 s the one of 0.4 s is still in use; at 0.65 s the one of 0.6 s.
  assert.equal(camera.used[5], 0);
  await page.evaluate(() => window.irkView.setTime(0.55));
  assert.ok(Math.abs((await expectDrawn(0.55)).t - 0.4) < 1e-9);
  await page.evaluate(() => window.irkView.setTime(0.65));
  assert.ok(Math.abs((await expectDrawn(0.65)).t - 0.6) < 1e-9);
  // The mouse on the slider moves the points with the scene.
  const box = await (await page.$('#time')).boundingBox();
  await page.mouse.click(box.x + box.width * 0.75, box.y + box.height / 2);
  const t = await page.evaluate(() => window.irkView.time());
  assert.ok(t > 1, `the slider went to ${t} s`);
  const later = await expectDrawn(t);
  assert.notDeepEqual(later.kept.slice(0, 3), at025.kept.slice(0, 3), 'the ball moved: its points did not');
  assert.match(await page.evaluate(() => document.getElementById('camera-now').textContent), /self-filtered/);

  // In a screenshot from in front of the ball, its front points are teal; with the links hidden, the
  // points the self-filter took are magenta; a toggle hides each.
  await page.evaluate(() => window.irkView.setTime(0.25));
  await page.evaluate(() => window.irkView.setLook({ ghosts: false, witnesses: false, paths: false, visual: false, collision: false, camera: false }));
  const ball = (await page.evaluate(() => window.irkView.obstaclePositions()))[0];
  const eye = [ball[0] + 1.2, ball[1] - 0.6, ball[2] + 0.4];
  await page.evaluate((position, target) => window.irkView.setCamera({ position, target, fov: 45 }), eye, ball);
  const cam = await page.evaluate(() => window.irkView.camera());
  const check = async (points, colour, facing) => {
    const png = await screenshot(page);
    let hits = 0, tried = 0;
    for (let i = 0; i < points.length; i += 3) {
      const p = points.slice(i, i + 3);
      if (facing && facing(p) <= 0.3) continue;
      const px = project(p, cam);
      if (px[0] < 3 || px[1] < 3 || px[0] > cam.canvas.width - 3 || px[1] > cam.canvas.height - 3) continue;
      ++tried;
      if (near(pixel(png, px), colour, 30)) ++hits;
    }
    return { hits, tried };
  };
  const toEye = (p) => {
    const n = p.map((v, i) => v - ball[i]), e = eye.map((v, i) => v - p[i]);
    return n.reduce((s, v, i) => s + v * e[i], 0) / (Math.hypot(...n) * Math.hypot(...e));
  };
  let shown = await check(at025.kept, hexRgb(0x00a3a3), toEye);
  assert.ok(shown.tried >= 20 && shown.hits >= 0.8 * shown.tried, `kept points: ${shown.hits} of ${shown.tried} teal`);
  shown = await check(at025.removed, hexRgb(0xe0119d));
  assert.ok(shown.tried >= 20 && shown.hits >= 0.6 * shown.tried, `self-filtered points: ${shown.hits} of ${shown.tried} magenta`);
  await page.evaluate(() => window.irkView.setLook({ camera_points: false, self_filtered: false }));
  const visible = (await page.evaluate(() => window.irkView.cameraPoints())).visible;
  assert.deepEqual(visible, { camera: false, points: false, filtered: false });
  shown = await check(at025.kept, hexRgb(0x00a3a3), toEye);
  assert.equal(shown.hits, 0, 'hidden, the kept points are still drawn');
  shown = await check(at025.removed, hexRgb(0xe0119d));
  assert.equal(shown.hits, 0, 'hidden, the self-filtered points are still drawn');
  // The pose: the camera's frame as logged.
  await page.evaluate(() => window.irkView.setLook({ camera: true }));
  const drawn = await page.evaluate(() => window.irkView.cameraPoints());
  assert.equal(drawn.visible.camera, true);
  const pose = await page.evaluate(() => Array.from(window.irkView.data.methods[0].camera.poses.slice(14, 21)));
  drawn.pose.forEach((v, i) => assert.ok(Math.abs(v - pose[i]) < 1e-6, `pose ${drawn.pose} vs ${pose}`));
  // The method without a camera shows none.
  await page.evaluate(() => window.irkView.setMethod('dls'));
  assert.equal((await page.evaluate(() => window.irkView.cameraPoints())).frame, -1);
  assert.match(await page.evaluate(() => document.getElementById('camera-now').textContent), /no camera/);
  assert.deepEqual(problems, []);
  await page.close();
});
