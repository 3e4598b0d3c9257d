// The time series beside the scene (uPlot): tracking error, clearance, rung and σ_min of every
// method, with a cursor at the scene's time; a click on a chart moves the scene to that instant.
import uPlot from 'uplot';
import { METHOD_COLORS } from './scene.js';
import { contactSpans } from './data.js';

const hex = (c) => `#${c.toString(16).padStart(6, '0')}`;

// The values of series `k` of a method at its frames, scaled, with no value where it is not finite.
function column(method, k, scale) {
  const n = method.frames, out = new Array(n);
  for (let f = 0; f < n; ++f) {
    const v = method.series[f * 4 + k];
    out[f] = Number.isFinite(v) ? v * scale : null;
  }
  return out;
}

// Each method's values at the page's frame times (a method cut short has none at the end).
function aligned(data, values) {
  const n = data.times.length;
  return values.map((v) => (v.length === n ? v : v.concat(new Array(n - v.length).fill(null))));
}

export class Charts {
  constructor(container, data, onPick) {
    this.charts = [];
    this.time = 0;
    const x = Array.from(data.times);
    const methods = data.methods;
    const dS = data.safety_distance * 1000, reach = (data.safety_distance + data.sigma2) * 1000;
    const rungs = data.rungs;
    const specs = [
      { id: 'position_error', title: 'tracking error (mm)', values: methods.map((m) => column(m, 0, 1000)) },
      {
        id: 'clearance', title: 'clearance (mm)',
        values: methods.map((m) => column(m, 2, 1000)),
        extra: [
          { label: 'd_S', value: dS, stroke: '#d62728' },
          { label: 'd_S+σ2', value: reach, stroke: '#2ca02c' },
        ],
      },
      {
        id: 'rung', title: 'rung', values: methods.map((m) => Array.from(m.rungs)), stepped: true,
        axis: { values: (u, ticks) => ticks.map((t) => (rungs[t] ?? '').split('_').pop()), splits: () => [0, 1, 2, 3] },
        range: [-0.2, 3.2],
      },
      { id: 'sigma_min', title: 'σ_min', values: methods.map((m) => column(m, 3, 1)) },
    ];
    // With the MuJoCo plant: the clearance it measured, and under it a bar a method where the
    // physics had an arm–obstacle pair in contact.
    if (methods.some((m) => m.physics_clearance)) {
      const frameTime = data.dt * data.stride;
      this.spans = methods.map((m) => contactSpans(m, frameTime));
      specs.push({
        id: 'physics_clearance', title: 'MuJoCo clearance (mm); bars: in contact',
        values: methods.map((m) => (m.physics_clearance ? Array.from(m.physics_clearance, (v) => (Number.isFinite(v) ? v * 1000 : null)) : [])),
        extra: [{ label: 'd_S', value: dS, stroke: '#d62728' }],
        plugin: { hooks: { draw: [(u) => this.drawSpans(u)] } },
      });
    }
    const cursorPlugin = {
      hooks: {
        draw: [(u) => {
          const left = u.valToPos(this.time, 'x', true);
          const ctx = u.ctx;
          ctx.save();
          ctx.strokeStyle = '#222';
          ctx.lineWidth = 1.5 * devicePixelRatio;
          ctx.beginPath();
          ctx.moveTo(left, u.bbox.top);
          ctx.lineTo(left, u.bbox.top + u.bbox.height);
          ctx.stroke();
          ctx.restore();
        }],
      },
    };
    const width = Math.max(260, container.clientWidth - 8);
    for (const spec of specs) {
      const div = document.createElement('div');
      div.className = 'chart';
      div.dataset.chart = spec.id;
      container.appendChild(div);
      const series = [{ label: 't (s)', value: (u, v) => (v == null ? '--' : v.toFixed(3)) }];
      const columns = [x];
      methods.forEach((m, k) => {
        series.push({
          label: m.name, stroke: hex(METHOD_COLORS[k % METHOD_COLORS.length]), width: 1.5,
          paths: spec.stepped ? uPlot.paths.stepped({ align: 1 }) : undefined, spanGaps: false,
        });
      });
      columns.push(...aligned(data, spec.values));
      for (const e of spec.extra ?? []) {
        series.push({ label: e.label, stroke: e.stroke, dash: [5, 4], width: 1, points: { show: false } });
        columns.push(x.map(() => e.value));
      }
      const opts = {
        title: spec.title, width, height: 120,
        cursor: { sync: { key: 'irk' }, drag: { x: false, y: false } },
        legend: { show: spec.id === 'position_error' },
        scales: { x: { time: false, range: [x[0] ?? 0, Math.max(x[x.length - 1] ?? 0, (x[0] ?? 0) + data.dt)] },
          y: spec.range ? { range: spec.range } : {} },
        axes: [{}, { size: 70, ...(spec.axis ?? {}) }],
        series,
        plugins: spec.plugin ? [cursorPlugin, spec.plugin] : [cursorPlugin],
      };
      const u = new uPlot(opts, columns, div);
      u.over.addEventListener('click', (e) => {
        const t = u.posToVal(e.offsetX, 'x');
        if (Number.isFinite(t)) onPick(t);
      });
      this.charts.push(u);
    }
  }
  // A bar a method (in its colour, from the bottom up) over each span of contact.
  drawSpans(u) {
    const ctx = u.ctx, bar = 4 * devicePixelRatio;
    ctx.save();
    this.spans.forEach((spans, k) => {
      ctx.fillStyle = hex(METHOD_COLORS[k % METHOD_COLORS.length]);
      const y = u.bbox.top + u.bbox.height - (k + 1) * (bar + devicePixelRatio);
      for (const [t0, t1] of spans) {
        const x0 = u.valToPos(t0, 'x', true), x1 = u.valToPos(t1, 'x', true);
        ctx.fillRect(x0, y, Math.max(x1 - x0, devicePixelRatio), bar);
      }
    });
    ctx.restore();
  }
  setTime(t) {
    this.time = t;
    for (const u of this.charts) u.redraw(false, false);
  }
  resize(width) {
    for (const u of this.charts) u.setSize({ width: Math.max(260, width - 8), height: 120 });
  }
}
