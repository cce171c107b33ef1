// Earrings on real photos through the viewer (dist/define.js, `npx rollup -c`): real MediaPipe, real WebGL,
// the host's head occluder. Ground truth: the hand-labelled lobe points of test/fixtures/earlobe-labels.json
// (how they were labelled is written there; Biden's were labelled before the image lobe search existed),
// not the plugin's anchors. The anchor (the piercing, from the lobe the tracker found on the image) is
// projected with the frame's intrinsics and compared with the labelled piercing; the drawn stud (its pixels'
// centroid) is compared too. On the three-quarter frame (yaw about 35 degrees: the most turned photo whose
// lobes can be seen; none has 45) the far earring is hidden by the head occluder, and drawn without it (the
// control). On a photo whose ears are under the hair no lobe is found and the head model's stands in.
// Screenshots (canvas over the photo) go to /tmp/shots/earrings-<case>.png.
import { writeFile } from '@web/test-runner-commands';
import '/dist/define.js';
import { lobeLocal, piercingCamera } from '/src/items/earrings/anchor.ts';
import { headAnchorLocal } from '/src/render/head-anchors.ts';
import { assert } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import { loadImage } from './helpers/images.js';
import { settle } from './helpers/viewer.js';

const LABELS = await (await fetch('/test/fixtures/earlobe-labels.json')).json();
/**
 * Anchor tolerance, mm at the lobe's depth, for a lobe found on the image. Measured 0.7-5.8 mm on the seven
 * labelled lobes (see the log); the labels' own precision is about 2 px, 1-2 mm on these frontal photos and
 * 4 mm on the 640x480 video frame. The head model's lobe alone was 7-18 mm off.
 */
const TOLERANCE_MM = 8;
const PIERCING = { x: 0, y: 0, z: 0 }; // the spec default (fit.piercing)

const STUD = (id) => ({
  type: 'earrings', id, units: 'mm', sizes: [{ id: 'small', dropLength: 5, width: 5 }],
  earring: { style: 'stud', color: '#ff00ff', gemColor: '#ff00ff' },
});
const DROP = {
  type: 'earrings', id: 'drop', units: 'mm', sizes: [{ id: 'm', dropLength: 38, width: 12 }],
  earring: { style: 'drop', color: '#d4af37', gemColor: '#ff5a1f' },
};

let viewer;
let img;

async function show(url, spec) {
  img = await loadImage(url);
  if (!viewer) {
    viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.setAttribute('mirror', 'false');
    // Hand occlusion has its own test (hand-occlusion.test.js); off here, where the hand landmarker would
    // only add its time to every tracked frame.
    viewer.setAttribute('hand-occlusion', 'off');
    viewer.style.display = 'block';
    document.body.append(viewer);
  }
  const h = 800;
  viewer.style.width = `${Math.round((h * img.naturalWidth) / img.naturalHeight)}px`;
  viewer.style.height = `${h}px`;
  const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
  viewer.src = url;
  await viewer.mount(spec);
  const detail = (await tracked).detail;
  assert(detail.faceFound, `a face is found on ${url}`);
  await settle(viewer);
}

const canvasOf = () => viewer.shadowRoot.querySelector('canvas');

function render({ occluders = true } = {}) {
  const stage = viewer.stage;
  const was = stage.occluders.visible;
  if (!occluders) stage.occluders.visible = false;
  stage.root.updateMatrixWorld(true);
  stage.render();
  stage.occluders.visible = was;
  const canvas = canvasOf();
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

/** Drawn pixels (alpha > 64) of each earring (the other hidden while it renders), source-image px: count, centroid. */
function blobs(options) {
  const out = {};
  for (const side of ['left', 'right']) {
    const other = viewer.stage.root.getObjectByName(`earring-${side === 'left' ? 'right' : 'left'}`);
    const was = other?.visible;
    if (other) other.visible = false;
    const pixels = render(options);
    if (other) other.visible = was;
    const sx = img.naturalWidth / pixels.width, sy = img.naturalHeight / pixels.height;
    let n = 0, x = 0, y = 0;
    for (let i = 3; i < pixels.data.length; i += 4) {
      if (pixels.data[i] <= 64) continue;
      n++;
      x += (((i - 3) / 4) % pixels.width + 0.5) * sx;
      y += (Math.floor((i - 3) / 4 / pixels.width) + 0.5) * sy;
    }
    out[side] = { count: n, centroid: n ? [x / n, y / n] : null };
  }
  return out;
}

/** The plugin's anchor (piercing, subject's side) projected with the frame's intrinsics: source px and depth. */
function anchorPx(side) {
  const f = viewer.frameState;
  const K = f.intrinsics;
  const p = piercingCamera(f.face, side, PIERCING);
  return { x: (K.fx * p.x) / p.z + K.cx, y: (K.fy * p.y) / p.z + K.cy, z: p.z, mmPerPx: p.z / K.fx };
}

async function screenshot(name, options) {
  const canvas = canvasOf();
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  render(options);
  ctx.drawImage(canvas, 0, 0);
  const blob = await ctx.canvas.convertToBlob({ type: 'image/png' });
  const bytes = new Uint8Array(await blob.arrayBuffer());
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  await writeFile({ path: `../../../../tmp/shots/earrings-${name}.png`, content: btoa(bin), encoding: 'base64' });
}

/** Failed checks, asserted at the end of each test (after the screenshots and the log). */
let failures = [];
const dist = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1]);

/** Checks both (or the visible) lobes of a labelled photo; returns the errors for the log. */
function checkLobes(name, labels, drawn) {
  const out = [];
  for (const side of ['left', 'right']) {
    const label = labels[side];
    if (!label) continue;
    const a = anchorPx(side);
    const measured = lobeLocal(viewer.frameState.face, side).measured;
    if (!measured) failures.push(`${name} ${side}: the lobe was found on the image (face.earLobes ${JSON.stringify(viewer.frameState.face.earLobes)})`);
    const errPx = dist([a.x, a.y], label.piercing);
    const errMm = errPx * a.mmPerPx;
    const blob = drawn[side];
    const blobErrMm = blob.centroid ? dist(blob.centroid, label.piercing) * a.mmPerPx : Infinity;
    out.push(`${name} ${side}${measured ? '' : ' (head model, NOT measured)'}: anchor (${a.x.toFixed(1)}, ${a.y.toFixed(1)}) vs label (${label.piercing}) ${errPx.toFixed(1)} px = ${errMm.toFixed(1)} mm from the labelled piercing (to the lobe bottom ${(dist([a.x, a.y], label.bottom) * a.mmPerPx).toFixed(1)} mm); drawn stud ${blob.count} px, centroid ${blobErrMm.toFixed(1)} mm off`);
    if (!(errMm <= TOLERANCE_MM)) failures.push(`${name} ${side} anchor within ${TOLERANCE_MM} mm of the label (${errMm.toFixed(1)} mm)`);
    if (!(blob.count > 0 && blobErrMm <= TOLERANCE_MM + 3)) failures.push(`${name} ${side} stud drawn at the lobe (${blobErrMm.toFixed(1)} mm)`);
  }
  return out;
}

describe('earrings on photos', function () {
  this.timeout(300_000);

  beforeEach(() => (failures = []));

  it('anchors both lobes on frontal faces within the tolerance of the hand labels', async () => {
    const log = [];
    for (const file of ['face_frontal_earrings_facepaint_cc0.png', 'face_frontal_obama_pd.jpg', 'face_frontal_biden_pd.jpg']) {
      const labels = LABELS.images[file];
      await show(labels.path, STUD(`stud-${file}`));
      log.push(...checkLobes(file, labels, blobs()));
      await screenshot(`${file.split('.')[0]}-studs`);
      await viewer.mount(DROP);
      await settle(viewer);
      await screenshot(`${file.split('.')[0]}-drops`);
    }
    console.log(log.join('\n'));
    assert(failures.length === 0, failures.join('; '));
  });

  it('on a three-quarter face anchors the near lobe and the head hides the far earring', async () => {
    const file = 'hands_wristband_face_glasses_videoframe.jpg';
    const labels = LABELS.images[file];
    await show(labels.path, STUD('stud-turned'));
    const log = checkLobes(file, labels, blobs());
    await screenshot('turned-studs');
    // The far (left) ear with a drop, big enough to count: hidden by the head, drawn without the occluders.
    await viewer.mount(DROP);
    await settle(viewer);
    const withOccluder = blobs();
    const bare = blobs({ occluders: false });
    log.push(`${file} far (left) drop: ${withOccluder.left.count} px drawn with the head occluder, ${bare.left.count} px without; near (right) drop ${withOccluder.right.count} px with, ${bare.right.count} px without`);
    console.log(log.join('\n'));
    if (!(bare.left.count > 20)) failures.push(`the control: without the occluder the far drop is drawn (${bare.left.count} px)`);
    // At most 12 % of it shows: the tip of the drop, below the jaw where the generic head's neck is slimmer
    // than hers. Before fallback iris fits had to agree with the other eye (stop 20, docs/scale.md) this face
    // was scaled from one eye's grey-only 3.9 px fit against its 5.1 px landmarks (through a glasses viewer: PD
    // 78.2 mm, face width 163 mm): the drop was drawn a quarter smaller and hid entirely (0 of 80 px). With the
    // landmarks' scale (PD 59.9 mm, face width 127 mm) its tip shows: 13 of 130 px.
    if (!(withOccluder.left.count <= 0.12 * bare.left.count)) failures.push(`the head hides the far earring (${withOccluder.left.count} of ${bare.left.count} px)`);
    if (!(withOccluder.right.count > 0.5 * bare.right.count)) failures.push('the near drop stays visible');
    await screenshot('turned-drops');
    await screenshot('turned-drops-no-occluder', { occluders: false });
    assert(failures.length === 0, failures.join('; '));
  });

  it("where the ears are under the hair no lobe is found and the head model's lobe stands in", async () => {
    const file = 'face_threequarter_backlit_cc0.png';
    await show(LABELS.images[file].path, STUD('stud-hair'));
    const face = viewer.frameState.face;
    const log = [`${file}: face.earLobes ${JSON.stringify(face.earLobes)}`];
    for (const side of ['left', 'right']) {
      const { point, measured } = lobeLocal(face, side);
      const model = headAnchorLocal(side === 'left' ? 'earLobeLeft' : 'earLobeRight');
      if (measured) failures.push(`${file} ${side}: no lobe is found under the hair (found ${JSON.stringify(point)})`);
      if (point.x !== model.x || point.y !== model.y || point.z !== model.z) failures.push(`${file} ${side}: the head model's lobe is used`);
    }
    const drawn = blobs();
    log.push(`${file}: studs drawn ${drawn.left.count} and ${drawn.right.count} px (left, right)`);
    console.log(log.join('\n'));
    if (!(drawn.left.count + drawn.right.count > 0)) failures.push('the studs are still drawn, from the head model');
    await screenshot('hair-studs');
    assert(failures.length === 0, failures.join('; '));
  });
});
