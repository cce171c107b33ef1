// The watch on real photos (assets/media/hands) through the viewer: real MediaPipe (hands and the selfie
// segmentation), real WebGL, one viewer for the file. References that do not come from the watch's code:
// hand labels (test/fixtures/watch-labels.json: where a watch belongs, read off zoomed crops by eye, how
// is written there) and the drawn pixels. Screenshots (canvas over the photo, the person mask tinted) go
// to /tmp/shots/watch-<case>.png. The rendered hand with a known forearm: watch-rendered.test.js.
import '/dist/define.js';
import { readSkeleton } from '/dist/watch.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { renderPixels, saveShot, settle } from './helpers/viewer.js';

const HANDS = '/assets/media/hands/';
const { labels: LABELS, how: HOW } = await (await fetch('/test/fixtures/watch-labels.json')).json();
const SPEC = {
  type: 'watch', id: 'watch-test', hand: 'any',
  sizes: [{ id: 's', label: 'S', strap: { min: 135, max: 165 } }, { id: 'l', label: 'L', strap: { min: 165, max: 200 } }],
  case: { diameter: 40, lugWidth: 20, color: '#c9c9c9', dialColor: '#1b2a4a' },
  strap: { material: 'leather' },
};

let viewer;
const canvasOf = () => viewer.shadowRoot.querySelector('canvas');

function makeViewer(assetBase = '/assets/') {
  const v = document.createElement('tryon-viewer');
  v.setAttribute('asset-base', assetBase);
  v.setAttribute('mirror', 'false');
  v.style.display = 'block';
  document.body.append(v);
  return v;
}

async function show(url, spec = SPEC, target = (viewer ??= makeViewer())) {
  const img = await loadImage(url);
  const h = 600;
  target.style.width = `${Math.round((h * img.naturalWidth) / img.naturalHeight)}px`;
  target.style.height = `${h}px`;
  if (target.src === url && target.product?.id === spec.id) return img; // tracked already
  const tracked = waitForEvent(target, 'tryon-photo-tracked', () => true, 180000);
  target.src = url;
  if (!target.product || target.product.id !== spec.id || target.product.hand !== (spec.hand ?? 'left')) await target.mount(spec);
  await tracked;
  return img;
}

/** The canvas's pixels (the item alone, over transparency). */
const render = (v = viewer) => renderPixels(v);

async function screenshot(img, name, state, v = viewer) {
  const canvas = v.shadowRoot.querySelector('canvas');
  const out = new OffscreenCanvas(canvas.width, canvas.height);
  const g = out.getContext('2d');
  g.drawImage(img, 0, 0, canvas.width, canvas.height);
  const m = state?.segmentation;
  if (m) {
    const c = new OffscreenCanvas(m.width, m.height);
    const cg = c.getContext('2d');
    const id = cg.createImageData(m.width, m.height);
    for (let i = 0; i < m.data.length; i++) {
      id.data[i * 4 + 1] = 255;
      id.data[i * 4 + 3] = m.data[i] >= 128 ? 40 : 0;
    }
    cg.putImageData(id, 0, 0);
    g.drawImage(c, 0, 0, canvas.width, canvas.height);
  }
  render(v);
  g.drawImage(canvas, 0, 0);
  await saveShot(out, `watch-${name}.png`);
}

const project = (K, p) => ({ x: (K.fx * p.x) / p.z + K.cx, y: (K.fy * p.y) / p.z + K.cy });
const handReady = (s) => s.hands.length > 0 && s.hands.every((h) => h.joints) && !!s.segmentation;

/**
 * The frame state of the still `show` waited for (every still frame tracked: nothing changes after it),
 * with the hands' joints and the person mask in it.
 */
function trackedState(v = viewer) {
  const s = v.frameState;
  assert(s && handReady(s), `the still's tracked state has hands with joints and the mask (hands ${s?.hands.length ?? 0}, mask ${!!s?.segmentation})`);
  return s;
}

/** The watch group's origin (the case's centre on the arm's axis) in the photo's pixels. */
function watchCentrePx(v, K) {
  const g = v.stage.root.getObjectByName(`tryon-watch-${v.product.id}`);
  g.updateMatrixWorld(true);
  if (!g.visible) return null;
  const e = g.matrixWorld.elements;
  // Scene (OpenGL, y up, -z forward) to OpenCV camera mm.
  return project(K, { x: e[12], y: -e[13], z: -e[14] });
}

/** Pixels drawn within `r` image px of `p` (canvas px = image px x scale). */
function drawnNear(pixels, p, r, scale) {
  let n = 0;
  const cx = p.x * scale, cy = p.y * scale, rr = r * scale;
  for (let y = Math.max(0, Math.floor(cy - rr)); y < Math.min(pixels.height, cy + rr); y++) {
    for (let x = Math.max(0, Math.floor(cx - rr)); x < Math.min(pixels.width, cx + rr); x++) {
      if ((x - cx) ** 2 + (y - cy) ** 2 <= rr * rr && pixels.data[(y * pixels.width + x) * 4 + 3] > 64) n++;
    }
  }
  return n;
}

describe('watch on real photos', function () {
  this.timeout(600000);
  const rows = [];
  after(() => {
    console.log(`watch placement against the hand labels (${HOW.slice(0, 80)}...):\n${rows.map((r) => `  ${r}`).join('\n')}`);
  });

  for (const label of LABELS) {
    it(`${label.photo}: the watch sits where the label says, across the arm, the strap drawn there`, async () => {
      const img = await show(HANDS + label.photo);
      const state = trackedState();
      const K = state.intrinsics;
      await screenshot(img, label.photo.replace(/\.\w+$/, ''), state);
      const hand = state.hands.find((h) => h.handedness === label.hand) ?? state.hands[0];
      const reading = readSkeleton(state.segmentation, hand, state, viewer.product.fit.offset);
      assert(reading, `the skeleton gives a try-on point on ${label.photo}`);
      const c = watchCentrePx(viewer, K);
      assert(c, 'the watch is shown');
      const err = Math.hypot(c.x - label.centre[0], c.y - label.centre[1]);
      const widthErr = reading.widthPx / label.widthPx - 1;
      const fit = viewer.fitReport;
      const scale = canvasOf().width / img.naturalWidth;
      const at = { x: label.centre[0], y: label.centre[1] };
      const near = drawnNear(render(), at, label.widthPx * 0.5, scale);
      rows.push(`${label.photo}: centre (${c.x.toFixed(1)}, ${c.y.toFixed(1)}) vs label (${label.centre}) ${err.toFixed(1)} px = ${(err / label.widthPx).toFixed(2)} x the wrist's width; mask width ${reading.widthPx.toFixed(1)} px vs ${label.widthPx} labelled (${(widthErr * 100).toFixed(1)} %); ${reading.placement.facing} (roll cos ${reading.placement.rollCos.toFixed(2)}), ${reading.placement.distance.toFixed(1)} mm up the arm; wrist ${fit.measures.wristCircumference.toFixed(0)} +/- ${fit.uncertainty.wristCircumference.toFixed(0)} mm round (${hand.scale.source} hand scale), recommends ${fit.recommendedSize}; ${near} px drawn within half a wrist of the label`);
      assert(err <= 0.35 * label.widthPx, `centre ${err.toFixed(1)} px from the label (tolerance ${(0.35 * label.widthPx).toFixed(1)} px)`);
      // The width where the arm is wide enough in the image for a mask's edges (a pixel or two each) to
      // matter little; the far wristband arm (30 px) is logged only.
      if (label.widthPx >= 60) assert(Math.abs(widthErr) <= 0.2, `the mask's width ${reading.widthPx.toFixed(1)} px vs the labelled ${label.widthPx} px`);
      assert(near > 0.05 * Math.PI * (label.widthPx * 0.5 * scale) ** 2, `the strap is drawn at the label (${near} px)`);
      // Across the arm: the skeleton's tangent runs along the arm, the strap's plane across it.
      // The far wristband arm reads 110 mm wide through the prior hand scale's depth: not a wrist, not used.
      assert(fit.measures.tapeMeasured === 0 && (Number.isFinite(fit.measures.wristWidth) || label.widthPx < 60), 'the wrist is measured from the mask');
      assert(['s', 'l'].includes(fit.recommendedSize), `a size is recommended: ${fit.recommendedSize}`);
    });
  }

  it('the face goes to the back of the wrist: hidden with the palm to the camera, drawn with the back', async () => {
    // The raised hand shows its inner wrist: the case, on the back of the wrist, is behind the arm.
    const img = await show(`${HANDS}hand_raised_inner_wrist_videoframe.jpg`);
    const state = trackedState();
    const K = state.intrinsics;
    const group = viewer.stage.root.getObjectByName('tryon-watch-watch-test');
    const caseMesh = group.getObjectByName('case');
    const strap = group.getObjectByName('strap');
    strap.visible = false;
    const caseOnly = render();
    strap.visible = true;
    const c = watchCentrePx(viewer, K);
    const scale = canvasOf().width / img.naturalWidth;
    const caseDrawn = drawnNear(caseOnly, c, 60, scale);
    // The case alone, without the wrist in front of it: what the occluder hides.
    const occluders = viewer.stage.occluders;
    const wristOccluder = viewer.stage.root.getObjectByName('watch-wrist-occluder') ?? occluders.getObjectByName('watch-wrist-occluder');
    occluders.visible = false;
    strap.visible = false;
    const unhidden = drawnNear(render(), c, 60, scale);
    occluders.visible = true;
    strap.visible = true;
    console.log(`inner wrist: ${caseDrawn} px of the case (dial, lugs, crown) drawn of ${unhidden} without the occluders (wrist occluder ${wristOccluder ? 'found' : 'missing'}); case visible ${caseMesh.visible}`);
    assert(unhidden > 500, `the case is there to hide (${unhidden} px without occluders)`);
    assert(caseDrawn <= 0.05 * unhidden, `the case is hidden behind the wrist (${caseDrawn} of ${unhidden} px drawn)`);
  });

  it('a typed wrist circumference replaces the camera\'s, and the advice follows it', async () => {
    await show(`${HANDS}hand_raised_inner_wrist_videoframe.jpg`);
    const retracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
    await viewer.setMeasurements({ wristCircumference: 195 });
    await retracked;
    const fit = viewer.fitReport;
    assert(fit.measures.tapeMeasured === 1 && fit.measures.wristCircumference === 195, `tape: ${JSON.stringify(fit.measures)}`);
    assert(fit.recommendedSize === 'l', `195 mm recommends L (165-200): ${fit.recommendedSize}`);
    await viewer.setMeasurements({ wristCircumference: null });
  });

  it('no hand in view hides the watch', async () => {
    await show('/assets/media/faces/face_frontal_obama_pd.jpg');
    const state = viewer.frameState;
    const group = viewer.stage.root.getObjectByName('tryon-watch-watch-test');
    group.updateMatrixWorld(true);
    assert(state.hands.length === 0, 'no hand on the portrait');
    assert(!group.visible, 'the watch is hidden');
    const px = render();
    let drawn = 0;
    for (let i = 3; i < px.data.length; i += 4) if (px.data[i] > 64) drawn++;
    assert(drawn === 0, `nothing drawn (${drawn} px)`);
  });

  it('rejects bad specs with the JSON path: a strap range upside down, a case over 60 mm', async () => {
    const bad = [
      [{ ...SPEC, id: 'bad-1', sizes: [{ id: 'm', strap: { min: 190, max: 150 } }] }, 'sizes[0].strap.min'],
      [{ ...SPEC, id: 'bad-2', case: { diameter: 61 } }, 'case.diameter'],
    ];
    for (const [spec, path] of bad) {
      const error = await viewer.mount(spec).then(() => null, (e) => e);
      assert(error?.code === 'invalid-spec' && error.path === path, `${path}: ${error?.code} ${error?.path} ${error?.message}`);
    }
    assert(viewer.product.id === 'watch-test', 'the mounted watch stays');
  });

  it('without the segmentation model the watch is placed from the landmarks alone, with a warning', async () => {
    // /assets-no-segmentation/ is /assets/ without models/selfie_segmentation.tflite (web-test-runner.config.mjs).
    // The last case: the file's viewer goes first (a live viewer renders on every display frame).
    viewer?.remove();
    viewer = null;
    const v = makeViewer('/assets-no-segmentation/');
    const warned = waitForEvent(v, 'tryon-warning', (e) => e.detail.code === 'tracker-unavailable', 180000);
    try {
      const label = LABELS.find((l) => l.photo.startsWith('hand_raised'));
      const img = await show(HANDS + label.photo, SPEC, v);
      const warning = (await warned).detail;
      assert(/selfie_segmentation\.tflite$/.test(warning.url ?? ''), `the warning names the model: ${warning.url}`);
      const state = await settle(v, { ready: (s) => s.hands.length > 0 && s.hands.every((h) => h.joints), timeoutMs: 120000 });
      assert(state.segmentation === null, 'no mask');
      await screenshot(img, 'no-segmentation', state, v);
      const c = watchCentrePx(v, state.intrinsics);
      assert(c, 'the watch is shown');
      const err = Math.hypot(c.x - label.centre[0], c.y - label.centre[1]);
      console.log(`landmarks only (no mask): centre (${c.x.toFixed(1)}, ${c.y.toFixed(1)}) vs label (${label.centre}) ${err.toFixed(1)} px = ${(err / label.widthPx).toFixed(2)} x the wrist's width; wrist ${v.fitReport.measures.wristCircumference.toFixed(0)} mm (prior)`);
      assert(err <= 0.6 * label.widthPx, `centre ${err.toFixed(1)} px from the label`);
      assert(!Number.isFinite(v.fitReport.measures.wristWidth), 'no width without a mask');
    } finally {
      v.remove();
    }
  });
});
