// The time series beside the scene (uPlot): tracking error, clearance, rung and σ_min of every
// method, with a cursor at the scene's time; a click on a chart moves the scene to that instant.
import uPlot from 'uplot';
import { METHOD_COLORS } from './scene.js';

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
        plugins: [cursorPlugin],
      };
      const u = new uPlot(opts, columns, div);
      u.over.addEventListener('click', (e) => {
        const t = u.posToVal(e.offsetX, 'x');
        if (Number.isFinite(t)) onPick(t);
      });
      this.charts.push(u);
    }
  }
  setTime(t) {
    this.time = t;
    for (const u of this.charts) u.redraw(false, false);
  }
  resize(width) {
    for (const u of this.charts) u.setSize({ width: Math.max(260, width - 8), height: 120 });
  }
}
