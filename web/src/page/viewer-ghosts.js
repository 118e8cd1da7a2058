// The viewer's ghost markers: where the other candidates of the gap under
// review put its marker at the frame shown (shared/alternatives.js), as
// faint hollow rings in each method's colour, each labelled with its method
// and expected error. Mixed into Viewer (viewer.js); the chosen fill is the
// marker itself and keeps its look.
//
// For tests, the canvas carries data-ghosts (how many ghost markers are
// drawn at the frame shown), data-ghost-methods (theirs, in order) and
// data-ghost-alternatives (how many the gap has, drawn or not).
import { BufferGeometry, CanvasTexture, Color, Points, PointsMaterial, Vector3 } from 'three';
import { ghostsAt } from '../shared/alternatives.js';
import { formatMm } from '../shared/gaps.js';
import { dynamicAttribute } from './viewer-scene.js';

// A hollow ring: a ghost is where a marker could be, not a marker.
function ghostTexture() {
  const size = 64;
  const canvas = document.createElement('canvas');
  canvas.width = canvas.height = size;
  const ctx = canvas.getContext('2d');
  ctx.lineWidth = 8;
  ctx.strokeStyle = '#fff';
  ctx.setLineDash([10, 6]);
  ctx.beginPath();
  ctx.arc(size / 2, size / 2, size / 2 - 6, 0, Math.PI * 2);
  ctx.stroke();
  return new CanvasTexture(canvas);
}

const MAX_GHOSTS = 16;

export const ghostMethods = {
  // The ghosts' Points (made once; its buffer holds MAX_GHOSTS) and the
  // element their labels go in (`labels`, over the canvas; optional).
  initGhosts(labels) {
    this.ghostLabels = labels;
    this.ghostGap = null; // {marker, start, end}
    this.ghostAlternatives = [];
    this.ghostsShown = [];
    const geometry = new BufferGeometry();
    geometry.setAttribute('position', dynamicAttribute(MAX_GHOSTS));
    geometry.setAttribute('color', dynamicAttribute(MAX_GHOSTS));
    geometry.setDrawRange(0, 0);
    this.ghosts = new Points(
      geometry,
      new PointsMaterial({
        size: 15,
        sizeAttenuation: false,
        vertexColors: true,
        map: ghostTexture(),
        transparent: true,
        opacity: 0.6,
        alphaTest: 0.1,
        depthWrite: false,
      }),
    );
    this.ghosts.renderOrder = 5;
    this.ghosts.frustumCulled = false;
    this.root.add(this.ghosts);
    this.showGhostCount();
  },

  // The gap under review ({marker, start, end}) and its alternatives
  // (alternativesOf); null or [] for none.
  setGhosts(gap, alternatives) {
    this.ghostGap = gap && alternatives && alternatives.length ? gap : null;
    this.ghostAlternatives = this.ghostGap ? alternatives.slice(0, MAX_GHOSTS) : [];
    this.writeGhosts();
    this.requestRender();
  },

  // The ghosts of the frame shown (writeFrame calls this).
  writeGhosts() {
    if (!this.ghosts) return;
    const gap = this.ghostGap;
    const shown = this.trial && gap ? ghostsAt(this.ghostAlternatives, gap, this.frame) : [];
    const pos = this.ghosts.geometry.attributes.position;
    const col = this.ghosts.geometry.attributes.color;
    const color = new Color();
    shown.forEach((g, i) => {
      pos.array.set(g.position, i * 3);
      color.set(g.color);
      col.array.set([color.r, color.g, color.b], i * 3);
    });
    this.ghosts.geometry.setDrawRange(0, shown.length);
    pos.needsUpdate = col.needsUpdate = true;
    this.ghostsShown = shown;
    this.renderGhostLabels();
    this.showGhostCount();
  },

  showGhostCount() {
    const d = this.canvas.dataset;
    d.ghosts = String(this.ghostsShown.length);
    d.ghostMethods = this.ghostsShown.map((g) => g.method).join(',');
    d.ghostAlternatives = String(this.ghostAlternatives.length);
  },

  // One label per ghost drawn: "pca 0.13 mm" in its colour.
  renderGhostLabels() {
    const box = this.ghostLabels;
    if (!box) return;
    box.replaceChildren(
      ...this.ghostsShown.map((g) => {
        const label = document.createElement('span');
        label.className = 'ghost-label';
        label.setAttribute('data-testid', 'ghost-label');
        label.dataset.method = g.method;
        if (g.expectedMeanMm != null) label.dataset.expectedMm = String(g.expectedMeanMm);
        label.style.color = g.color;
        label.textContent = `${g.method} ${formatMm(g.expectedMeanMm)}`;
        return label;
      }),
    );
  },

  // After each render: the labels next to their ghosts on the screen, the
  // later ones stepped down where they would overlap.
  placeGhostLabels() {
    const box = this.ghostLabels;
    if (!box || !this.ghostsShown.length) return;
    const w = this.width || 1;
    const h = this.height || 1;
    const v = new Vector3();
    const taken = [];
    this.ghostsShown.forEach((g, i) => {
      const label = box.children[i];
      if (!label) return;
      v.set(...g.position)
        .applyMatrix4(this.root.matrixWorld)
        .project(this.camera);
      const behind = v.z > 1;
      const x = Math.round(((v.x + 1) / 2) * w + 10);
      let y = Math.round(((1 - v.y) / 2) * h - 7);
      while (taken.some((t) => Math.abs(t.y - y) < 14 && Math.abs(t.x - x) < 90)) y += 14;
      taken.push({ x, y });
      label.style.transform = `translate(${x}px, ${y}px)`;
      label.hidden = behind;
    });
  },
};
