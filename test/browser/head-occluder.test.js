// The head occluder's generic head model on real photos (real MediaPipe, real WebGL, glasses mounted
// through <tryon-viewer>): on turned faces (23-34 deg yaw by MediaPipe's pose: two photos and two faces
// cropped from the group photo) the far temple is hidden and the near one drawn; on frontal
// faces both temples are drawn; the frame front is never cut over the face (renders with and without the
// head occluder compared over the front's pixels); the head model downloads once, when the glasses are
// mounted. Each case also renders with the head model swapped for the old ellipsoid and logs both.
// References that do not come from the occluder code: MediaPipe's landmarks (nose tip 1, ear-level
// contour 127/356, face oval) and the rendered pixels of the parts themselves.
// Screenshots to /tmp/shots/head-occluder-<case>.png (as the shopper sees it) and
// head-occluder-<case>-mesh.png (the head model drawn in wireframe over the photo, the face surface in
// blue, the head anchors and the hat line as dots: to check the alignment by eye).
import * as THREE from 'three';
import '/dist/define.js';
import { hatLine, headAnchor, HEAD_ANCHOR_NAMES } from '/dist/plugin.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { canvasOf, drawnOnlyIn, fitTo, insidePolygon, landmarkToCanvas, makeViewer, saveShot } from './helpers/viewer.js';

const FACES = '/assets/media/faces/';
const FRONTAL = [`${FACES}face_frontal_obama_pd.jpg`, `${FACES}face_frontal_biden_pd.jpg`];
const TURNED = [
  [`${FACES}face_threequarter_backlit_cc0.png`, 'threequarter'], // yaw about -32 deg (media MANIFEST)
  ['/assets/media/hands/hands_wristband_face_glasses_videoframe.jpg', 'wristband'], // about 35 deg
];
// Two faces of the group photo (40-50 deg by eye in the media MANIFEST; MediaPipe's pose says 23 deg, the
// photo looks down on them), each cropped out ([x, y, width, height] in the photo's pixels) so that the
// viewer tracks that face: larger faces, and an earring on the woman's near ear.
const GROUP = `${FACES}faces_group_threequarter_glasses_pexels.jpeg`;
const GROUP_CROPS = [[[860, 170, 400, 360], 'group-right-man'], [[20, 120, 380, 360], 'group-left-woman']];
const HEAD_MODEL_FILE = 'jeeliz_head_occluder.obj';
// MediaPipe's face oval (FACEMESH_FACE_OVAL), in order round the face.
const FACE_OVAL = [10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361, 288, 397, 365, 379, 378, 400, 377, 152, 148, 176, 149, 150, 136, 172, 58, 132, 93, 234, 127, 162, 21, 54, 103, 67, 109];

const glasses = {
  type: 'glasses', id: 'head-occluder-test', units: 'mm',
  frame: { shape: 'rectangle', color: '#d01010', lensColor: '#8090a0', lensOpacity: 0 },
  sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
  fit: { pantoscopicTilt: 8 },
};

function headModelRequests() {
  return performance.getEntriesByType('resource').filter((e) => e.name.endsWith(HEAD_MODEL_FILE)).length;
}

/** A crop of a photo as a blob URL (PNG). */
async function cropUrl(url, [x, y, w, h]) {
  const img = await loadImage(url);
  const canvas = new OffscreenCanvas(w, h);
  canvas.getContext('2d').drawImage(img, x, y, w, h, 0, 0, w, h);
  return URL.createObjectURL(await canvas.convertToBlob({ type: 'image/png' }));
}

/** The head's yaw in degrees: the angle of its forward axis (model +z) from the camera's -z, about y. */
function yawDeg(face) {
  const r = face.pose.rotation;
  return (Math.atan2(r[2], -r[8]) * 180) / Math.PI;
}

/**
 * One viewer for the file (one tracking worker, one model load), sized to each photo's aspect, 800 px tall
 * (the photo maps onto the canvas by one scale), the glasses mounted once. Each photo is tracked on all its
 * still frames (`tryon-photo-tracked`); the photo already shown is not tracked again.
 */
let shared = null;
async function tryOn(url) {
  const img = await loadImage(url);
  const first = !shared;
  shared ??= makeViewer(img);
  const viewer = shared;
  if (first || viewer.src !== url) {
    fitTo(viewer, img);
    const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
    viewer.src = url;
    if (first) await viewer.mount(glasses);
    assert((await tracked).detail.faceFound, `a face is found on ${url}`);
    // The layout follows the new size on the next animation frames.
    await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  }
  const t0 = performance.now();
  while (!viewer.stage.root.getObjectByName('tryon-head-model')) {
    if (performance.now() - t0 > 30000) throw new Error('the head model did not load within 30 s');
    await new Promise((r) => setTimeout(r, 100));
  }
  return { viewer, img, render: renders(viewer) };
}

const byName = (viewer, n) => viewer.stage.root.getObjectByName(n);

/**
 * Renders with some objects hidden and others shown (then restores them) and returns the RGBA pixels.
 * `head: 'model' | 'ellipsoid' | 'face' | 'none' | 'all'`: which head occluder parts are on beside the
 * tracked face surface ('face': the face surface alone; 'none': no head occluder at all; 'all' leaves it
 * as the session set it).
 */
function render(viewer, { hidden = [], head = 'all' } = {}) {
  const set = [];
  const vis = (name, v) => { const o = byName(viewer, name); if (o) { set.push([o, o.visible]); o.visible = v; } };
  for (const n of hidden) vis(n, false);
  if (head === 'ellipsoid') { vis('tryon-head-model', false); vis('tryon-head-ellipsoid', true); }
  if (head === 'model') { vis('tryon-head-model', true); vis('tryon-head-ellipsoid', false); }
  if (head === 'face') { vis('tryon-head-model', false); vis('tryon-head-ellipsoid', false); }
  if (head === 'none') vis('tryon-head-occluder', false);
  viewer.stage.root.updateMatrixWorld(true);
  viewer.stage.render();
  for (const [o, v] of set.reverse()) o.visible = v;
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

/**
 * The renders of one tracked photo, each made once: `render(options)` as above, and `part(name, head)`,
 * the pixels a part draws in a head configuration (drawn with it, not without it). The viewer must not
 * change between calls (made again for each photo by tryOn).
 */
function renders(viewer) {
  const frames = new Map(), parts = new Map();
  const once = (cache, key, make) => {
    if (!cache.has(key)) cache.set(key, make());
    return cache.get(key);
  };
  const r = (options = {}) => once(frames, JSON.stringify([options.hidden ?? [], options.head ?? 'all']), () => render(viewer, options));
  r.part = (part, head) => once(parts, `${part} ${head}`, () => drawnOnlyIn(r({ head }), r({ head, hidden: [part] })));
  return r;
}

/** A point in the OpenCV camera frame (mm) to canvas pixels, through the items' root (mirror and all). */
function cameraToCanvas(viewer, p) {
  const canvas = canvasOf(viewer);
  const v = new THREE.Vector3(p.x, -p.y, -p.z).applyMatrix4(viewer.stage.root.matrixWorld).project(viewer.stage.camera);
  return { x: ((v.x + 1) / 2) * canvas.width, y: ((1 - v.y) / 2) * canvas.height };
}

/** The photo with the canvas over it; with `mesh`, the occluders drawn visibly and the anchors as dots. */
async function screenshot(viewer, img, name, mesh = false) {
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  const swapped = [];
  if (mesh) {
    for (const [n, color] of [['tryon-head-model', 0x00ff66], ['tryon-face-occluder', 0x3080ff]]) {
      const o = byName(viewer, n);
      swapped.push([o, o.material]);
      o.material = new THREE.MeshBasicMaterial({ color, wireframe: true, transparent: true, opacity: 0.45, depthTest: false });
      o.renderOrder = 5;
    }
  }
  viewer.stage.render();
  ctx.drawImage(canvas, 0, 0);
  for (const [o, m] of swapped) { o.material.dispose(); o.material = m; o.renderOrder = -1; }
  viewer.stage.render();
  if (mesh) {
    const face = viewer.frameState.face;
    ctx.fillStyle = '#ffe000';
    for (const p of hatLine(face).loop) { const q = cameraToCanvas(viewer, p); ctx.fillRect(q.x - 2, q.y - 2, 4, 4); }
    ctx.fillStyle = '#ff2020';
    for (const n of HEAD_ANCHOR_NAMES) { const q = cameraToCanvas(viewer, headAnchor(face, n)); ctx.beginPath(); ctx.arc(q.x, q.y, 4, 0, 2 * Math.PI); ctx.fill(); }
  }
  await saveShot(ctx.canvas, `head-occluder-${name}${mesh ? '-mesh' : ''}.png`);
}

/**
 * Front pixels over the face (inside MediaPipe's face oval) that a head occluder configuration removes
 * compared with another: drawn with `base`, not drawn with `head`. A hole in the front over the cheek
 * shows here.
 */
function frontCut(viewer, img, r, head, base) {
  const oval = FACE_OVAL.map((id) => landmarkToCanvas(viewer, img, id));
  const free = r.part('front', base).filter((p) => insidePolygon(oval, { x: p.x + 0.5, y: p.y + 0.5 }));
  const withHead = new Set(r.part('front', head).map((p) => p.y * 100000 + p.x));
  return { over: free.length, cut: free.filter((p) => !withHead.has(p.y * 100000 + p.x)).length };
}

/** The front's cuts over the face: by the head model beside the face surface, and by each whole occluder. */
function frontHoles(viewer, img, r) {
  const byModel = frontCut(viewer, img, r, 'model', 'face');
  const total = frontCut(viewer, img, r, 'model', 'none');
  const totalEllipsoid = frontCut(viewer, img, r, 'ellipsoid', 'none');
  return { over: byModel.over, byModel: byModel.cut, total: total.cut, totalEllipsoid: totalEllipsoid.cut };
}

function assertNoHoles(h) {
  assert(h.over > 300, `the front covers the face (${h.over} px)`);
  assert(h.byModel <= 3, `the head model cuts ${h.byModel} px of the front over the face (beside what the face surface hides)`);
  assert(h.total <= h.totalEllipsoid + 3, `the occluder with the head model cuts ${h.total} px of the front over the face, the one with the ellipsoid ${h.totalEllipsoid}`);
}

const holesLog = (h) => `front over the face ${h.over} px: cut by the head model ${h.byModel} px beside the face surface; ` +
  `by the whole occluder ${h.total} px (with the ellipsoid instead: ${h.totalEllipsoid} px)`;

describe('the generic head occluder on real photos (real MediaPipe, real WebGL)', function () {
  this.timeout(300000);
  after(() => shared?.remove());

  it('downloads the head model only when a face item is mounted, once', async () => {
    assert(headModelRequests() === 0, `no head model request before any viewer mounts (got ${headModelRequests()})`);
    const { viewer } = await tryOn(FRONTAL[0]);
    const entry = performance.getEntriesByType('resource').find((e) => e.name.endsWith(HEAD_MODEL_FILE));
    console.log(`head model: ${entry.name}, ${entry.encodedBodySize || entry.transferSize} bytes over the wire, ${entry.decodedBodySize} decoded, ${entry.duration.toFixed(0)} ms`);
    assert(new URL(entry.name).pathname === `/assets/models/${HEAD_MODEL_FILE}`, `from the asset base (${entry.name})`);
    assert(headModelRequests() === 1, `one request (${headModelRequests()})`);
    assert(!byName(viewer, 'tryon-head-ellipsoid').visible, 'the ellipsoid is off once the head model is in');
  });

  for (const url of FRONTAL) {
    const name = url.split('/').pop().replace(/\..*$/, '');
    it(`${name}: frontal, both temples drawn, the front not cut over the face`, async () => {
      const { viewer, img, render: px } = await tryOn(url);
      await screenshot(viewer, img, name);
      await screenshot(viewer, img, name, true);
      const counts = {};
      for (const head of ['model', 'ellipsoid', 'face']) counts[head] = ['temple-left', 'temple-right'].map((t) => px.part(t, head).length);
      const holes = frontHoles(viewer, img, px);
      console.log(`${name}: temples left/right drawn ${counts.model.join('/')} px with the head model, ${counts.ellipsoid.join('/')} with the ellipsoid, ` +
        `${counts.face.join('/')} with the face surface alone; ${holesLog(holes)}`);
      for (const [i, side] of [[0, 'left'], [1, 'right']]) assert(counts.model[i] > 20, `the ${side} temple is drawn (${counts.model[i]} px)`);
      assertNoHoles(holes);
    });
  }

  const turned = [
    ...TURNED.map(([url, shot]) => [() => url, shot, 25]), // MediaPipe: -34 and 28 deg
    ...GROUP_CROPS.map(([box, shot]) => [() => cropUrl(GROUP, box), shot, 18]), // MediaPipe: -23 and 23 deg
  ];
  for (const [source, shot, minYaw] of turned) {
    it(`${shot} (yaw over ${minYaw} deg): far temple hidden, near temple drawn, the front not cut over the cheek`, async () => {
      const { viewer, img, render: px } = await tryOn(await source());
      await screenshot(viewer, img, shot);
      await screenshot(viewer, img, shot, true);
      const lm = (id) => landmarkToCanvas(viewer, img, id);
      const nose = lm(1);
      const rightNear = Math.abs(lm(127).x - nose.x) > Math.abs(lm(356).x - nose.x);
      const [near, far] = rightNear ? ['right', 'left'] : ['left', 'right'];
      const r = {};
      for (const head of ['model', 'ellipsoid', 'none']) r[head] = { near: px.part(`temple-${near}`, head).length, far: px.part(`temple-${far}`, head).length };
      const holes = frontHoles(viewer, img, px);
      const yaw = yawDeg(viewer.frameState.face);
      console.log(`${shot}: yaw ${yaw.toFixed(1)} deg; near ${near}; temple px near/far: head model ${r.model.near}/${r.model.far}, ellipsoid ${r.ellipsoid.near}/${r.ellipsoid.far}, ` +
        `no head occluder ${r.none.near}/${r.none.far}; ${holesLog(holes)}`);
      assert(Math.abs(yaw) > minYaw, `the head is turned ${yaw.toFixed(1)} deg (over ${minYaw} expected)`);
      assert(r.none.far > 20, `without a head occluder the far temple shows (${r.none.far} px): the case tests something`);
      assert(r.model.far < r.none.far * 0.15, `the head model hides the far temple (${r.model.far} of ${r.none.far} px left)`);
      assert(r.model.near > r.none.near * 0.6, `the head model leaves the near temple drawn (${r.model.near} of ${r.none.near} px)`);
      assert(r.model.near > 3 * r.model.far, `near ${r.model.near} px vs far ${r.model.far} px`);
      assertNoHoles(holes);
    });
  }
});
