// How long a large run's view.html takes to open: a 60 s run of irk7 (3 methods, 1 ms steps) past a
// wall of 10 000 cloud points, written by `irk run`, then opened in headless Chromium from disk,
// timed from navigation to the page's ready flag (best and median of 5 loads). Prints the file's
// size and the times.
//   node viewer/bench/open_time.mjs [build/apps/irk] [/usr/bin/chromium]
import { execFileSync } from 'node:child_process';
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import puppeteer from 'puppeteer-core';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..');
const cli = process.argv[2] ?? path.join(root, 'build', 'apps', 'irk');
const chromium = process.argv[3] ?? '/usr/bin/chromium';
const work = fs.mkdtempSync(path.join(os.tmpdir(), 'irk-view-bench-'));

// A wall 1 m wide and 1 m high, 1 cm apart: 10 000 points, one voxel each at 1 cm.
const points = [];
for (let i = 0; i < 100; ++i) for (let j = 0; j < 100; ++j) points.push(`${(-0.5 + i * 0.01 + 0.005).toFixed(3)} 0 ${(j * 0.01 + 0.005).toFixed(3)}`);
fs.writeFileSync(path.join(work, 'wall.xyz'), points.join('\n') + '\n');
const scenario = path.join(work, 'wall.yaml');
fs.writeFileSync(scenario, `name: irk7_wall_60s
robot:
  urdf: ${root}/robots/irk7/irk7.urdf
  tip: irk7_tool0
  joint_limits: ${root}/robots/irk7/joint_limits.yaml
  initial_q: [0.3, -0.6, 0.2, 1.4, -0.3, 0.8, 0.1]
task:
  axes: [x, y, z, rx, ry, rz]
  position_gain: 10
  trajectory: {type: circle, center: [-0.7, -0.3, 0.57], radius: 0.1, period: 6, start_angle: 0}
obstacles:
  - name: wall
    shape: point_cloud
    file: wall.xyz
    resolution: 0.01
    pose: {position: [-0.7, -0.75, 0.0]}
controller: {dt: 0.001, duration: 60, settle_time: 1, safety_distance: 0.05, sigma1: 0.1, sigma2: 0.2, smoothing: velocity_damper}
methods: [irk, irk_plain, dls]
`);
const out = path.join(work, 'run');
const started = Date.now();
const printed = execFileSync(cli, ['run', scenario, '-o', out], { encoding: 'utf8' });
const runSeconds = (Date.now() - started) / 1000;
const line = printed.split('\n').find((l) => l.startsWith('view.html'));
const bytes = fs.statSync(path.join(out, 'view.html')).size;

const browser = await puppeteer.launch({ executablePath: chromium, headless: true,
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'] });
const times = [];
for (let k = 0; k < 5; ++k) {
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 760 });
  const t0 = Date.now();
  await page.goto(pathToFileURL(path.join(out, 'view.html')).href);
  await page.waitForFunction(() => window.irkView && window.irkView.ready, { timeout: 60000 });
  times.push((Date.now() - t0) / 1000);
  await page.close();
}
await browser.close();
times.sort((a, b) => a - b);
console.log(`run: ${runSeconds.toFixed(1)} s; ${line}`);
console.log(`view.html: ${(bytes / 1e6).toFixed(1)} MB; opens to ready in ${times[0].toFixed(2)} s (best), ${times[2].toFixed(2)} s (median of 5)`);
fs.rmSync(work, { recursive: true, force: true });
