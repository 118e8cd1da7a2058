// X, Y and Z of the selected marker over time: three stacked uPlot charts
// with a shared cursor, measured samples solid, filled samples dashed in the
// fill colour, gaps shaded, suspect frames shaded in another tint, the other
// candidates' fills of the gap under review thin, faint and finely dashed
// under the fill, and the viewer's current frame as a line. The container
// says how many alternatives are drawn (data-alternatives, and their
// data-alternative-methods) and which frames are shown (data-window:
// "first-last", 0-based, when not the whole trial). A click or drag on a
// chart moves the viewer to that frame. The frame line is an
// element over the plot, moved by a transform: playing or scrubbing never
// redraws the charts' canvases (a long trial's dense lines are slow to
// rasterise without a GPU).
import uPlot from 'uplot';
import 'uplot/dist/uPlot.min.css';
import { decimateColumns, frameAtTime } from '../shared/chart-data.js';
import { alternativesRange } from '../shared/alternatives.js';

const AXES = ['X', 'Y', 'Z'];
const MEASURED = '#6cc4ff';
const FILLED = '#ffa229';
const GAP = 'rgba(255, 96, 96, 0.14)';
const SUSPECT = 'rgba(242, 227, 107, 0.16)';
const ALTERNATIVE = { width: 1.25, dash: [2, 4], alpha: 0.7 };

export class MarkerCharts {
  constructor(container, { onFrame } = {}) {
    this.container = container;
    this.onFrame = onFrame || (() => {});
    this.plots = [];
    this.frame = 0;
    this.t = [];
    this.intervals = [];
    this.suspects = [];
    this.alternatives = []; // [{method, color, paths: [x, y, z] of {t, v}}]
    this.sync = uPlot.sync('gapless-marker');
    // The charts follow their box (the split above them, the window).
    this.size = null;
    if (globalThis.ResizeObserver) {
      new ResizeObserver(() => {
        if (this.resizePending) return;
        this.resizePending = requestAnimationFrame(() => {
          this.resizePending = 0;
          this.resize();
        });
      }).observe(container);
    }
  }

  // Each chart's size from the box: three rows sharing its height.
  chartSize() {
    const width = Math.max(200, this.container.clientWidth || 600);
    const height = Math.max(50, Math.floor(((this.container.clientHeight || 270) - 6) / 3));
    return { width, height };
  }

  clear() {
    for (const p of this.plots) p.destroy();
    this.plots = [];
    this.container.replaceChildren();
    this.showCount();
  }

  showCount() {
    const d = this.container.dataset;
    const on = this.plots.length > 0;
    d.alternatives = String(on ? this.alternatives.length : 0);
    d.alternativeMethods = on ? this.alternatives.map((a) => a.method).join(',') : '';
    if (on && this.window) d.window = this.window.join('-');
    else delete d.window;
  }

  // data: markerSeries().data, of the frames `window` ([first, last]; null:
  // every frame); times: the whole trial's time axis (frames are picked on
  // it; data[0] when left out); intervals: gapIntervals(); suspects: the
  // suspect frames' intervals (the same form); alternatives: the other
  // candidates' lines (shared/alternatives.js alternativePaths), drawn
  // under the fill; label: marker name.
  // A long trial is drawn from about one min/max pair per pixel column
  // (decimateColumns); the full time axis stays for picking frames.
  setData({ data, times = data[0], window = null, intervals, suspects = [], alternatives = [], label, units }) {
    this.clear();
    this.t = times;
    this.window = window;
    this.intervals = intervals;
    this.suspects = suspects;
    this.alternatives = alternatives;
    const { width, height } = this.chartSize();
    this.size = `${width}x${height}`;
    const pixels = Math.ceil(width * Math.min(2, globalThis.devicePixelRatio || 1));
    const shown = decimateColumns(data, Math.max(512, pixels)).data;
    this.shownPoints = shown[0].length;
    AXES.forEach((axis, a) => {
      const opts = {
        width,
        height,
        legend: { show: false },
        cursor: { sync: { key: this.sync.key }, drag: { x: false, y: false }, points: { show: false } },
        scales: { x: { time: false }, y: { range: (u, lo, hi) => this.range(a, lo, hi) } },
        axes: [
          {
            stroke: '#9aa4b1',
            grid: { stroke: '#2a3039' },
            ticks: { stroke: '#2a3039' },
            size: a === 2 ? 30 : 18,
            values: a === 2 ? undefined : () => [],
          },
          {
            stroke: '#9aa4b1',
            grid: { stroke: '#2a3039' },
            ticks: { stroke: '#2a3039' },
            space: 18,
            size: 56,
            label: `${axis} (${units})`,
            labelSize: 14,
            labelFont: '11px system-ui, sans-serif',
            font: '10px system-ui, sans-serif',
          },
        ],
        series: [
          {},
          { label: `${axis} measured`, stroke: MEASURED, width: 1.25, points: { show: false } },
          { label: `${axis} filled`, stroke: FILLED, width: 2, dash: [6, 3], points: { show: false } },
        ],
        hooks: {
          drawClear: [(u) => this.shadeGaps(u), (u) => this.drawAlternatives(u, a)],
          setSize: [(u) => this.placeNow(u)],
        },
      };
      const el = document.createElement('div');
      el.className = 'chart-row';
      this.container.appendChild(el);
      const plot = new uPlot(opts, [shown[0], shown[1 + 2 * a], shown[2 + 2 * a]], el);
      plot.nowLine = document.createElement('div');
      plot.nowLine.className = 'chart-now';
      plot.over.appendChild(plot.nowLine);
      this.placeNow(plot);
      this.sync.sub(plot);
      this.attachScrub(plot);
      this.plots.push(plot);
    });
    this.showCount();
  }

  // uPlot's own range, widened to hold the alternatives of chart `axis`.
  range(axis, lo, hi) {
    const alt = alternativesRange(this.alternatives, axis);
    if (lo == null && !alt) return [null, null];
    const min = lo == null ? alt[0] : alt ? Math.min(lo, alt[0]) : lo;
    const max = hi == null ? alt[1] : alt ? Math.max(hi, alt[1]) : hi;
    return uPlot.rangeNum(min, max, 0.1, true);
  }

  // Drawn before the series, so the chosen fill's line lies over them.
  drawAlternatives(u, axis) {
    if (!this.alternatives.length) return;
    const { ctx, bbox } = u;
    ctx.save();
    ctx.beginPath();
    ctx.rect(bbox.left, bbox.top, bbox.width, bbox.height);
    ctx.clip();
    const ratio = globalThis.devicePixelRatio || 1;
    ctx.lineWidth = ALTERNATIVE.width * ratio;
    ctx.setLineDash(ALTERNATIVE.dash.map((d) => d * ratio));
    ctx.globalAlpha = ALTERNATIVE.alpha;
    for (const line of this.alternatives) {
      const { t, v } = line.paths[axis];
      const last = t.length - 1;
      if (last < 0) continue;
      // about one point per pixel column is all a line can show (the
      // first and the last are always drawn)
      const step = Math.max(1, Math.floor(t.length / Math.max(1, bbox.width)));
      ctx.strokeStyle = line.color;
      ctx.beginPath();
      let open = false;
      for (let i = 0; ; i = Math.min(last, i + step)) {
        if (Number.isFinite(v[i])) {
          const x = u.valToPos(t[i], 'x', true);
          const y = u.valToPos(v[i], 'y', true);
          if (open) ctx.lineTo(x, y);
          else ctx.moveTo(x, y);
          open = true;
        } else open = false;
        if (i === last) break;
      }
      ctx.stroke();
    }
    ctx.restore();
  }

  shadeGaps(u) {
    const { ctx, bbox } = u;
    ctx.save();
    for (const [intervals, color] of [
      [this.intervals, GAP],
      [this.suspects, SUSPECT],
    ]) {
      ctx.fillStyle = color;
      for (const [t0, t1] of intervals) {
        const x0 = u.valToPos(t0, 'x', true);
        const x1 = u.valToPos(t1, 'x', true);
        const left = Math.max(bbox.left, Math.min(x0, x1));
        const right = Math.min(bbox.left + bbox.width, Math.max(x0, x1));
        if (right > left) ctx.fillRect(left, bbox.top, Math.max(1, right - left), bbox.height);
      }
    }
    ctx.restore();
  }

  // (off the plot when the frame is outside the frames shown)
  placeNow(u) {
    if (!u.nowLine || !this.t.length) return;
    const time = this.t[this.frame] ?? 0;
    const { min, max } = u.scales.x;
    const x = Math.round(u.valToPos(time, 'x'));
    const inside = Number.isFinite(x) && !(time < min) && !(time > max);
    u.nowLine.style.transform = `translateX(${inside ? x : -10}px)`;
  }

  // Pointer down/drag on the plot area picks the frame under the pointer.
  attachScrub(plot) {
    const over = plot.over;
    const pick = (e) => {
      const rect = over.getBoundingClientRect();
      const time = plot.posToVal(e.clientX - rect.left, 'x');
      this.onFrame(frameAtTime(this.t, time));
    };
    over.addEventListener('pointerdown', (e) => {
      over.setPointerCapture?.(e.pointerId);
      pick(e);
    });
    over.addEventListener('pointermove', (e) => {
      if (e.buttons & 1) pick(e);
    });
  }

  // From the viewer: move the "now" line (no redraw).
  setFrame(frame) {
    this.frame = frame;
    for (const p of this.plots) this.placeNow(p);
  }

  resize() {
    const { width, height } = this.chartSize();
    if (`${width}x${height}` === this.size) return;
    this.size = `${width}x${height}`;
    for (const p of this.plots) p.setSize({ width, height });
  }
}
