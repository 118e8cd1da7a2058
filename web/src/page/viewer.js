// The three.js stick-figure viewer. One Points object for the markers and
// one LineSegments object for the segments, each with a single dynamic
// position (and colour) buffer rewritten per frame: visible markers and
// segments are packed at the front and the draw range cut there, so missing
// markers are simply not drawn. The selected marker keeps its colour and is
// circled by a ring drawn over everything. Renders on demand, not in a loop.
//
// The camera (OrbitControls: drag to orbit, right- or Shift-drag to pan,
// wheel to zoom, double-click to reset) first frames the whole trial: the
// box of every measured sample, in the file's up axis. "Follow pelvis" keeps
// the pelvis (centroid of the ASIS/PSIS/sacrum markers, else of all
// markers) where it is on the screen as the body travels, for walking and
// running. The floor grid covers the floor the trial used.
//
// For tests, the canvas carries the view's state: data-camera-distance
// (metres from the orbit target), data-camera-target, data-camera-azimuth
// and -polar (degrees), data-view-changes (counts camera moves), data-follow,
// and the selection: data-selected-kind (measured, filled, missing, none),
// data-selected-color (the marker's own colour, #rrggbb) and data-ring.
//
// The camera's code is in viewer-camera.js, the scene's (markers, segments,
// ring, floor grid) in viewer-scene.js, the ghost markers of the gap under
// review (data-ghosts) in viewer-ghosts.js, and ViewSplit in viewer-split.js.
import {
  BufferGeometry,
  Group,
  LineBasicMaterial,
  LineSegments,
  PerspectiveCamera,
  Points,
  PointsMaterial,
  Scene,
  WebGLRenderer,
} from 'three';
import { OrbitControls } from 'three/examples/jsm/controls/OrbitControls.js';
import { mmPerUnit, robustBounds } from '../shared/geometry.js';
import { cameraMethods, FOV } from './viewer-camera.js';
import { COLORS, discTexture, dynamicAttribute, ringTexture, sceneMethods } from './viewer-scene.js';
import { ghostMethods } from './viewer-ghosts.js';

export { COLORS } from './viewer-scene.js';
export { ViewSplit } from './viewer-split.js';

export class Viewer {
  // canvas: the WebGL canvas. follow: the "Follow pelvis" checkbox,
  // resetView: a button that frames the figure again, ghostLabels: the
  // element over the canvas for the ghost markers' labels (all optional).
  constructor(canvas, { follow = null, resetView = null, ghostLabels = null } = {}) {
    this.canvas = canvas;
    this.renderer = new WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    this.renderer.setPixelRatio(Math.min(2, globalThis.devicePixelRatio || 1));
    this.renderer.setClearColor(COLORS.background);
    this.scene = new Scene();
    this.camera = new PerspectiveCamera(FOV, 1, 0.01, 200);
    this.camera.position.set(3, 2, 3);
    this.controls = new OrbitControls(this.camera, canvas);
    this.controls.enableDamping = false;
    this.controls.zoomToCursor = false;
    this.controls.addEventListener('start', () => (this.userMoved = true));
    this.controls.addEventListener('change', () => this.viewChanged());
    canvas.addEventListener('dblclick', () => this.resetView());
    this.root = new Group(); // data axes -> three's Y-up
    this.scene.add(this.root);
    this.initGhosts(ghostLabels);
    this.grid = null;
    this.texture = discTexture();
    this.ringTexture = ringTexture();
    this.trial = null;
    this.frame = 0;
    this.selected = -1;
    this.upAxis = 'y';
    this.follow = false;
    this.pelvis = null; // centroidTrack in file units, or null
    this.anchor = null; // the followed point last placed on screen (world)
    this.userMoved = false;
    this.viewChanges = 0;
    this.pending = false;
    this.renderCount = 0;
    this.followBox = follow;
    if (follow) follow.addEventListener('change', () => this.setFollow(follow.checked));
    if (resetView) resetView.addEventListener('click', () => this.resetView());
    const resize = () => this.resize();
    if (globalThis.ResizeObserver) new ResizeObserver(resize).observe(canvas.parentElement || canvas);
    resize();
  }

  // {markers, xyz, kinds (frames*markers: 0 missing, 1 measured, 2 filled),
  //  numFrames, edges, units, upAxis}
  setTrial(trial) {
    this.disposeObjects();
    this.trial = trial;
    const m = trial.markers.length;
    const e = trial.edges.length;
    this.scale = mmPerUnit(trial.units) / 1000; // file units -> metres

    const pointGeometry = new BufferGeometry();
    pointGeometry.setAttribute('position', dynamicAttribute(m));
    pointGeometry.setAttribute('color', dynamicAttribute(m));
    this.points = new Points(
      pointGeometry,
      new PointsMaterial({ size: 9, sizeAttenuation: false, vertexColors: true, map: this.texture, alphaTest: 0.5 }),
    );
    this.points.frustumCulled = false;

    const ringGeometry = new BufferGeometry();
    ringGeometry.setAttribute('position', dynamicAttribute(1));
    this.ring = new Points(
      ringGeometry,
      new PointsMaterial({
        size: 22,
        sizeAttenuation: false,
        color: COLORS.ring,
        map: this.ringTexture,
        transparent: true,
        alphaTest: 0.1,
        depthTest: false,
        depthWrite: false,
      }),
    );
    this.ring.renderOrder = 10;
    this.ring.frustumCulled = false;

    const lineGeometry = new BufferGeometry();
    lineGeometry.setAttribute('position', dynamicAttribute(Math.max(1, e) * 2));
    lineGeometry.setAttribute('color', dynamicAttribute(Math.max(1, e) * 2));
    this.lines = new LineSegments(lineGeometry, new LineBasicMaterial({ vertexColors: true }));
    this.lines.frustumCulled = false;

    this.root.add(this.lines, this.points, this.ring);
    this.bounds = robustBounds(trial.xyz); // the measured samples: the file as opened
    this.trackPelvis(trial.xyz);
    this.frame = Math.min(this.frame, trial.numFrames - 1);
    this.userMoved = false;
    this.setUpAxis(trial.upAxis || 'y', { frame: false });
    this.setFollow(this.travels(), { frame: false });
    this.frameCamera();
    this.setGhosts(null);
    this.setFrame(this.frame);
  }

  // Replace the positions (e.g. after a fill) without moving the camera.
  updateData(xyz, kinds) {
    if (!this.trial) return;
    this.trial.xyz = xyz;
    this.trial.kinds = kinds;
    this.trackPelvis(xyz);
    this.anchor = this.followPoint();
    this.writeFrame();
  }

  setUpAxis(axis, { frame = true } = {}) {
    this.upAxis = axis === 'z' ? 'z' : 'y';
    // Z-up data: rotate -90 degrees about X so data Z maps to three's Y.
    this.root.rotation.set(this.upAxis === 'z' ? -Math.PI / 2 : 0, 0, 0);
    this.root.scale.setScalar(this.scale || 1);
    this.root.updateMatrixWorld(true);
    if (frame) {
      this.userMoved = false;
      this.frameCamera();
    }
    this.requestRender();
  }

  // "Follow pelvis" on or off; the camera is framed again for it.
  setFollow(on, { frame = true } = {}) {
    this.follow = !!on && !!this.pelvis;
    if (this.followBox) this.followBox.checked = this.follow;
    this.canvas.dataset.follow = this.follow ? 'on' : 'off';
    if (frame) {
      this.userMoved = false;
      this.frameCamera();
    }
  }

  // Frames the figure again (the Reset view button, a double-click).
  resetView() {
    this.userMoved = false;
    this.frameCamera();
  }

  setFrame(frame) {
    if (!this.trial) return;
    this.frame = Math.max(0, Math.min(this.trial.numFrames - 1, frame | 0));
    this.followFrame();
    this.writeFrame();
  }

  setSelected(marker) {
    this.selected = marker;
    this.writeFrame();
  }

  requestRender() {
    if (this.pending) return;
    this.pending = true;
    requestAnimationFrame(() => {
      this.pending = false;
      this.renderNow();
    });
  }

  renderNow() {
    this.renderer.render(this.scene, this.camera);
    this.renderCount++;
    this.placeGhostLabels();
  }

  // The canvas follows its box (the split between the view and the charts,
  // the window). A view nobody has moved is framed again for the new shape.
  resize() {
    const parent = this.canvas.parentElement || this.canvas;
    const w = Math.max(1, parent.clientWidth);
    const h = Math.max(1, parent.clientHeight);
    if (w === this.width && h === this.height) return;
    this.width = w;
    this.height = h;
    this.renderer.setSize(w, h, false);
    this.camera.aspect = w / h;
    this.camera.updateProjectionMatrix();
    this.canvas.dataset.size = `${w}x${h}`;
    if (this.trial && !this.userMoved) this.frameCamera();
    this.requestRender();
  }
}

Object.assign(Viewer.prototype, cameraMethods, sceneMethods, ghostMethods);
