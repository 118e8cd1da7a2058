// The viewer's scene: the marker and segment buffers rewritten per frame,
// the selection ring, and the floor grid. Mixed into Viewer (viewer.js).
import { BufferAttribute, BufferGeometry, CanvasTexture, Color, LineBasicMaterial, LineSegments } from 'three';
import { gridStep } from '../shared/geometry.js';

export const COLORS = {
  background: 0x15181d,
  measured: new Color(0x6cc4ff),
  filled: new Color(0xffa229),
  ring: new Color(0xffffff),
  segment: new Color(0x8b96a5),
  segmentFilled: new Color(0xc98a3a),
  grid: new Color(0x262c35),
  gridMajor: new Color(0x3a4250),
};

function spriteTexture(draw) {
  const size = 64;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const ctx = canvas.getContext('2d');
  draw(ctx, size);
  return new CanvasTexture(canvas);
}

export const discTexture = () =>
  spriteTexture((ctx, size) => {
    ctx.fillStyle = '#fff';
    ctx.beginPath();
    ctx.arc(size / 2, size / 2, size / 2 - 2, 0, Math.PI * 2);
    ctx.fill();
  });

// A ring with a dark outline, so it reads on the dark floor and over a
// bright marker alike; transparent inside, where the marker shows.
export const ringTexture = () =>
  spriteTexture((ctx, size) => {
    const r = size / 2;
    ctx.lineWidth = 9;
    ctx.strokeStyle = 'rgba(0, 0, 0, 0.9)';
    ctx.beginPath();
    ctx.arc(r, r, r - 6, 0, Math.PI * 2);
    ctx.stroke();
    ctx.lineWidth = 5;
    ctx.strokeStyle = '#fff';
    ctx.beginPath();
    ctx.arc(r, r, r - 6, 0, Math.PI * 2);
    ctx.stroke();
  });

export const hex = (c) => `#${c.getHexString()}`;
export const round = (v, digits = 3) => Number(v.toFixed(digits));

export function dynamicAttribute(count) {
  return new BufferAttribute(new Float32Array(count * 3), 3).setUsage(35048); // DynamicDrawUsage
}

export const sceneMethods = {
  disposeObjects() {
    for (const obj of [this.points, this.lines, this.ring]) {
      if (!obj) continue;
      this.root.remove(obj);
      obj.geometry.dispose();
      obj.material.dispose();
    }
    this.points = this.lines = this.ring = null;
  },

  // The floor grid: lines on round metres (gridStep, for `viewSpan` metres
  // in view) over the trial's horizontal extent and a margin, at the height
  // of its lowest samples (or at 0 when those are just above it: the lab's
  // floor).
  placeGrid({ min, max }, viewSpan) {
    if (this.grid) {
      this.scene.remove(this.grid);
      this.grid.geometry.dispose();
      this.grid.material.dispose();
    }
    const span = Math.max(max[0] - min[0], max[2] - min[2], 0.2);
    const margin = Math.max(0.25, 0.15 * span);
    let step = gridStep(Math.min(span + 2 * margin, Math.max(0.2, 1.5 * viewSpan)));
    while ((span + 2 * margin) / step > 120) step *= 2;
    const x0 = Math.floor((min[0] - margin) / step);
    const x1 = Math.ceil((max[0] + margin) / step);
    const z0 = Math.floor((min[2] - margin) / step);
    const z1 = Math.ceil((max[2] + margin) / step);
    const y = min[1] >= 0 && min[1] < 0.1 ? 0 : min[1];
    const major = step < 1 ? Math.round(1 / step) : 5;
    const pos = [];
    const col = [];
    const line = (a, b, k) => {
      pos.push(...a, ...b);
      const c = k % major === 0 ? COLORS.gridMajor : COLORS.grid;
      col.push(c.r, c.g, c.b, c.r, c.g, c.b);
    };
    // One segment per cell: a long line that passes behind a camera close
    // to the floor is clipped badly by some software renderers.
    for (let i = x0; i <= x1; i++)
      for (let k = z0; k < z1; k++) line([i * step, y, k * step], [i * step, y, (k + 1) * step], i);
    for (let k = z0; k <= z1; k++)
      for (let i = x0; i < x1; i++) line([i * step, y, k * step], [(i + 1) * step, y, k * step], k);
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', new BufferAttribute(new Float32Array(pos), 3));
    geometry.setAttribute('color', new BufferAttribute(new Float32Array(col), 3));
    this.grid = new LineSegments(geometry, new LineBasicMaterial({ vertexColors: true }));
    this.grid.renderOrder = -1;
    this.scene.add(this.grid);
    this.gridInfo = { step, width: (x1 - x0) * step, depth: (z1 - z0) * step, y };
    this.canvas.dataset.grid = `${round(this.gridInfo.width, 2)}x${round(this.gridInfo.depth, 2)}@${step}`;
  },

  writeFrame() {
    const t = this.trial;
    if (!t || !this.points) return;
    const m = t.markers.length;
    const base = this.frame * m;
    const pos = this.points.geometry.attributes.position;
    const col = this.points.geometry.attributes.color;
    const visible = new Int8Array(m);
    let n = 0;
    for (let i = 0; i < m; i++) {
      const kind = t.kinds[base + i];
      if (!kind) continue;
      const p = (base + i) * 3;
      visible[i] = kind;
      pos.array[n * 3] = t.xyz[p];
      pos.array[n * 3 + 1] = t.xyz[p + 1];
      pos.array[n * 3 + 2] = t.xyz[p + 2];
      const c = kind === 2 ? COLORS.filled : COLORS.measured;
      col.array[n * 3] = c.r;
      col.array[n * 3 + 1] = c.g;
      col.array[n * 3 + 2] = c.b;
      n++;
    }
    this.visibleMarkers = n;
    this.points.geometry.setDrawRange(0, n);
    pos.needsUpdate = col.needsUpdate = true;

    const lpos = this.lines.geometry.attributes.position;
    const lcol = this.lines.geometry.attributes.color;
    let s = 0;
    for (const [i, j] of t.edges) {
      if (!visible[i] || !visible[j]) continue;
      const c = visible[i] === 2 || visible[j] === 2 ? COLORS.segmentFilled : COLORS.segment;
      for (const [k, idx] of [
        [0, i],
        [1, j],
      ]) {
        const p = (base + idx) * 3;
        const o = (s * 2 + k) * 3;
        lpos.array[o] = t.xyz[p];
        lpos.array[o + 1] = t.xyz[p + 1];
        lpos.array[o + 2] = t.xyz[p + 2];
        lcol.array[o] = c.r;
        lcol.array[o + 1] = c.g;
        lcol.array[o + 2] = c.b;
      }
      s++;
    }
    this.visibleSegments = s;
    this.lines.geometry.setDrawRange(0, s * 2);
    lpos.needsUpdate = lcol.needsUpdate = true;

    const ring = this.ring.geometry.attributes.position;
    const si = this.selected;
    const shown = si >= 0 && si < m && visible[si] > 0;
    if (shown) {
      const p = (base + si) * 3;
      ring.array[0] = t.xyz[p];
      ring.array[1] = t.xyz[p + 1];
      ring.array[2] = t.xyz[p + 2];
    }
    this.ring.geometry.setDrawRange(0, shown ? 1 : 0);
    ring.needsUpdate = true;
    this.showSelection(si < 0 || si >= m ? null : visible[si]);
    this.writeGhosts();
    this.requestRender();
  },

  // The selected marker's kind and the colour it is drawn in (its own: the
  // ring around it is the selection), on the canvas for tests.
  showSelection(kind) {
    const d = this.canvas.dataset;
    const name = kind == null ? 'none' : ['missing', 'measured', 'filled'][kind];
    if (d.selectedKind !== name) d.selectedKind = name;
    const color = kind === 2 ? hex(COLORS.filled) : kind === 1 ? hex(COLORS.measured) : '';
    if (d.selectedColor !== color) d.selectedColor = color;
    const ring = kind ? hex(COLORS.ring) : 'hidden';
    if (d.ring !== ring) d.ring = ring;
  },
};
