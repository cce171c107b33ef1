// The ring on real photos (assets/media/hands), real MediaPipe and WebGL, one viewer for the whole file.
// References that do not come from the ring's code: hand labels (test/fixtures/ring-labels.json, read off
// zoomed crops by eye; how is written there), the spec's sizes turned into millimetres here with the US
// formula, and the drawn pixels. Screenshots (canvas over the photo) go to /tmp/shots/ring-<case>.png.
import { writeFile } from '@web/test-runner-commands';
import * as THREE from 'three';
import { GLTFExporter } from 'three/examples/jsm/exporters/GLTFExporter.js';
import '/dist/define.js';
import { hiddenByCurl, measureBreadth, measureFinger, placeRing, webPosition } from '/dist/ring.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { settle } from './helpers/viewer.js';

const HANDS = '/assets/media/hands/';
const LABELS = (await (await fetch('/test/fixtures/ring-labels.json')).json()).labels;
// US inner diameters written out here (11.63 + 0.8128 x size mm), not the SDK's table.
const US = (n) => 11.63 + 0.8128 * n;
const SPEC = {
  type: 'ring', id: 'ring-test', sizeSystem: 'us',
  sizes: [{ id: 'us-6', size: 6 }, { id: 'us-9', size: 9 }],
  band: { width: 3, thickness: 1.6, profile: 'comfort', color: '#e8b923' },
  stone: { diameter: 4, color: '#ffffff', setting: 'prongs' },
};

let viewer;
const canvasOf = () => viewer.shadowRoot.querySelector('canvas');

async function show(url, spec = SPEC) {
  const img = await loadImage(url);
  if (!viewer) {
    viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.setAttribute('mirror', 'false');
    viewer.style.display = 'block';
    document.body.append(viewer);
  }
  const h = 600;
  viewer.style.width = `${Math.round((h * img.naturalWidth) / img.naturalHeight)}px`;
  viewer.style.height = `${h}px`;
  const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 180000);
  viewer.src = url;
  if (!viewer.product || viewer.product.id !== spec.id) await viewer.mount(spec);
  const detail = (await tracked).detail;
  return { img, detail };
}

function render({ occluders = true } = {}) {
  const stage = viewer.stage;
  const hidden = occluders ? [] : [stage.occluders, stage.root.getObjectByName('ring-finger-occluder')].filter(Boolean);
  const was = hidden.map((o) => o.visible);
  hidden.forEach((o) => (o.visible = false));
  stage.root.updateMatrixWorld(true);
  stage.render();
  hidden.forEach((o, i) => (o.visible = was[i]));
  const canvas = canvasOf();
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

function drawn(pixels) {
  let n = 0, sx = 0, sy = 0;
  const pts = [];
  for (let i = 3; i < pixels.data.length; i += 4) {
    if (pixels.data[i] <= 64) continue;
    const x = ((i - 3) / 4) % pixels.width, y = Math.floor((i - 3) / 4 / pixels.width);
    n++; sx += x; sy += y; pts.push({ x, y });
  }
  return { count: n, centroid: { x: sx / n, y: sy / n }, pts };
}

async function screenshot(img, name) {
  const canvas = canvasOf();
  const out = new OffscreenCanvas(canvas.width, canvas.height);
  const g = out.getContext('2d');
  g.drawImage(img, 0, 0, canvas.width, canvas.height);
  render();
  g.drawImage(canvas, 0, 0);
  const bytes = new Uint8Array(await (await out.convertToBlob({ type: 'image/png' })).arrayBuffer());
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  await writeFile({ path: `../../../../tmp/shots/ring-${name}.png`, content: btoa(bin), encoding: 'base64' });
}

/** The photo as a GrayImage (luma 0-255), source pixels. */
function greyOf(img) {
  const w = img.naturalWidth, h = img.naturalHeight;
  const ctx = new OffscreenCanvas(w, h).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(img, 0, 0);
  const d = ctx.getImageData(0, 0, w, h).data;
  const data = new Uint8Array(w * h);
  for (let i = 0; i < w * h; i++) data[i] = Math.round(0.299 * d[i * 4] + 0.587 * d[i * 4 + 1] + 0.114 * d[i * 4 + 2]);
  return { width: w, height: h, data };
}

const project = (K, p) => ({ x: (K.fx * p.x) / p.z + K.cx, y: (K.fy * p.y) / p.z + K.cy });
const handReady = (s) => s.hands.length > 0 && s.hands.every((h) => h.joints);

/** The tracked hand whose ring-finger base (landmarks 13-14) is nearest the label. */
function handFor(state, label) {
  let best = null, bestD = Infinity;
  for (const h of state.hands) {
    if (!h.joints) continue;
    const a = h.landmarks[13], b = h.landmarks[14];
    const d = Math.hypot((a.x + b.x) / 2 - label.centre[0], (a.y + b.y) / 2 - label.centre[1]);
    if (d < bestD) { bestD = d; best = h; }
  }
  return best;
}

describe('ring on real photos', function () {
  this.timeout(600000);
  const results = [];

  for (const photo of [...new Set(LABELS.map((l) => l.photo))]) {
    it(`${photo}: the band sits where the label says, axis along the finger, top on the back of the finger`, async () => {
      // Two left hands on the dorsal photo: a ring for the left hand makes the viewer track both.
      const both = LABELS.filter((l) => l.photo === photo).length > 1;
      const { img } = await show(HANDS + photo, both ? { ...SPEC, id: 'ring-test-left', hand: 'left' } : SPEC);
      const state = await settle(viewer, { ready: (s) => handReady(s) && s.hands.length >= (both ? 2 : 1), timeoutMs: 120000 });
      const K = state.intrinsics;
      await screenshot(img, photo.replace(/\.\w+$/, ''));
      const grey = greyOf(img);
      const checks = [];
      for (const label of LABELS.filter((l) => l.photo === photo)) {
        const hand = handFor(state, label);
        assert(hand, `a hand near the label on ${photo}`);
        // Placed as the item places it (anchor 'webs', the default): against the webs found on the frame's
        // hand image, the spec's position where none is found; the landmarks' 0.5 beside it for comparison.
        const atLandmarks = placeRing(hand.joints, hand.handedness, 'ring', 0.5);
        const webs = webPosition(state, hand, atLandmarks, 'ring', SPEC.band.width);
        const p = webs ? placeRing(hand.joints, hand.handedness, 'ring', webs.position) : atLandmarks;
        const c = project(K, p.centre);
        const cl = project(K, atLandmarks.centre);
        const tip = project(K, { x: p.centre.x + p.pose.rotation[1] * 10, y: p.centre.y + p.pose.rotation[4] * 10, z: p.centre.z + p.pose.rotation[7] * 10 });
        const err = Math.hypot(c.x - label.centre[0], c.y - label.centre[1]);
        const axis = { x: tip.x - c.x, y: tip.y - c.y };
        const axisErr = (Math.acos((axis.x * label.towardsTip[0] + axis.y * label.towardsTip[1]) / Math.hypot(axis.x, axis.y) / Math.hypot(...label.towardsTip)) * 180) / Math.PI;
        // The breadth: from the hand image the viewer's frame carries (the ring asks for \`handImages\`: the
        // worker's grey crop, up to 640 px) and, for comparison, from the photo's own full grey image,
        // against the label.
        assert(hand.image && hand.image.width > 0, `${photo}: the frame carries the hand's image`);
        // The breadth is read where the item reads it: at the spec's position of MCP-PIP (0.5), not at the webs.
        const fromViewer = measureFinger(state, hand, p, 'ring', 13, 14, 0.5);
        const fromPhoto = measureFinger({ ...state, segmentation: null }, { ...hand, image: grey }, p, 'ring', 13, 14, 0.5);
        const rawPhoto = measureBreadth(grey, hand.landmarks[13], hand.landmarks[14], { expectedHalfPx: label.breadthPx / 2, from: 0.45, to: 0.7 });
        results.push({
          photo, which: label.which ?? '', hand: hand.handedness, facing: p.facing, faceOn: +p.faceOn.toFixed(2), errPx: +err.toFixed(1), errBreadths: +(err / label.breadthPx).toFixed(2), axisDeg: +axisErr.toFixed(1),
          anchor: webs ? 'webs' : 'landmarks', position: +(webs?.position ?? 0.5).toFixed(3), webs: webs ? [webs.webs.left, webs.webs.right].map((t) => (t === null ? null : +t.toFixed(3))) : null,
          landmarksErrPx: +Math.hypot(cl.x - label.centre[0], cl.y - label.centre[1]).toFixed(1),
          handImage: `${hand.image.width}x${hand.image.height} at 1/${hand.image.scale}`, source: fromViewer?.image ?? null,
          viewerBreadthPx: fromViewer ? +fromViewer.px.breadthPx.toFixed(1) : null, viewerBreadthMm: fromViewer ? +fromViewer.breadth.toFixed(2) : null,
          photoBreadthPx: fromPhoto ? +fromPhoto.px.breadthPx.toFixed(1) : rawPhoto ? +rawPhoto.breadthPx.toFixed(1) : null, photoBreadthMm: fromPhoto ? +fromPhoto.breadth.toFixed(2) : null,
          photoSections: fromPhoto?.px.sections ?? rawPhoto?.sections ?? 0, labelBreadthPx: label.breadthPx, depthMm: +p.centre.z.toFixed(0),
        });
        const t = Math.hypot(...label.towardsTip);
        const along = ((c.x - label.centre[0]) * label.towardsTip[0] + (c.y - label.centre[1]) * label.towardsTip[1]) / t;
        results.push({ photo, which: label.which ?? '', alongFingerPx: +along.toFixed(1), acrossPx: +Math.sqrt(Math.max(0, err * err - along * along)).toFixed(1) });
        checks.push([err <= label.tolerancePx, `${photo} ${label.which ?? ''}: ring ${err.toFixed(1)} px from the label (tolerance ${label.tolerancePx})`]);
        // The breadth the viewer's item reads (its hand image) against the labelled breadth, and the photo's
        // own full-resolution grey edges beside it.
        const vb = fromViewer?.px.breadthPx;
        checks.push([fromViewer?.image === 'hand-image' && Math.abs(vb / label.breadthPx - 1) <= 0.2, `${photo} ${label.which ?? ''}: breadth from the frame's hand image ${vb?.toFixed(1)} px (${fromViewer?.image}), label ${label.breadthPx} px`]);
        const pb = fromPhoto?.px.breadthPx ?? rawPhoto?.breadthPx;
        checks.push([Number.isFinite(pb) && Math.abs(pb / label.breadthPx - 1) <= 0.2, `${photo} ${label.which ?? ''}: breadth from the photo ${pb?.toFixed(1)} px, label ${label.breadthPx} px`]);
        checks.push([axisErr <= 20, `${photo}: ring axis ${axisErr.toFixed(1)} deg from the finger`]);
        if (label.side === 'palm' || label.side === 'back') assert(p.facing === label.side, `${photo}: ${label.side} faces the camera, placement says ${p.facing}`);
        // The top (stone) is on the back of the finger: away from the camera when the palm faces it.
        const top = { x: p.pose.rotation[2], y: p.pose.rotation[5], z: p.pose.rotation[8] };
        const towardsCamera = -(top.x * p.centre.x + top.y * p.centre.y + top.z * p.centre.z) / Math.hypot(p.centre.x, p.centre.y, p.centre.z);
        if (label.side === 'palm') assert(towardsCamera < 0, `${photo}: the stone faces away with the palm to the camera (${towardsCamera.toFixed(2)})`);
        if (label.side === 'back') assert(towardsCamera > 0, `${photo}: the stone faces the camera with the back of the hand to it (${towardsCamera.toFixed(2)})`);
      }
      for (const [ok, why] of checks) assert(ok, why);
      // The drawn band (the item on the first matching hand): its pixels centre near that hand's label.
      const s = canvasOf().width / img.naturalWidth;
      const pix = drawn(render());
      assert(pix.count > 20, `${photo}: the ring is drawn (${pix.count} px)`);
      const labelled = LABELS.filter((l) => l.photo === photo).map((l) => ({ l, d: Math.hypot(pix.centroid.x / s - l.centre[0], pix.centroid.y / s - l.centre[1]) })).sort((a, b) => a.d - b.d)[0];
      results.push({ photo, drawnCentroidErrPx: +labelled.d.toFixed(1) });
      assert(labelled.d <= labelled.l.tolerancePx * 1.5, `${photo}: the drawn ring's centre is ${labelled.d.toFixed(1)} px from the label`);
    });
  }

  for (const fist of ['hand_thumb_up.jpg', 'hand_test_image.jpg']) it(`${fist} (fists; not labelled, the phalanx is hidden): the curled finger hides the ring`, async () => {
    const { img } = await show(HANDS + fist);
    const state = await settle(viewer, { ready: handReady, timeoutMs: 120000 });
    const hand = state.hands[0];
    const p = placeRing(hand.joints, hand.handedness, 'ring', (viewer.product?.fit?.position ?? 0.5));
    const c = project(state.intrinsics, p.centre);
    const xs = hand.landmarks.map((q) => q.x), ys = hand.landmarks.map((q) => q.y);
    assert(c.x >= Math.min(...xs) && c.x <= Math.max(...xs) && c.y >= Math.min(...ys) && c.y <= Math.max(...ys), 'inside the hand landmarks box');
    const pix = drawn(render());
    results.push({ photo: fist, centre: [+c.x.toFixed(1), +c.y.toFixed(1)], facing: p.facing, faceOn: +p.faceOn.toFixed(2), curlDeg: +p.curlDeg.toFixed(0), drawnPx: pix.count, hands: state.hands.length });
    await screenshot(img, fist.replace(/\.\w+$/, ''));
    // The ring finger is curled into the palm (the viewer's joints: 97 and 86 degrees at the PIP) and the palm
    // faces the camera: its middle and end cover its base, and the ring is not drawn (on hand_test_image it
    // was drawn at the front of the fist, where MediaPipe puts the hidden knuckle).
    assert(hiddenByCurl(p), `${fist}: curled ${p.curlDeg.toFixed(0)} deg at the PIP, ${p.facing} to the camera`);
    assert(pix.count === 0, `${fist}: ${pix.count} ring px drawn`);
  });

  it('a US 6 and a US 9 ring on the same frame: inner diameters in pixels in the ratio of the sizes, within 2 %', async () => {
    const { img } = await show(`${HANDS}hands_dorsal_spread.jpg`);
    await settle(viewer, { ready: handReady, timeoutMs: 120000 });
    const widths = {};
    for (const id of ['us-6', 'us-9']) {
      await viewer.setSize(id, 'ring-test');
      const group = viewer.stage.root.getObjectByName('tryon-ring-ring-test');
      // The band alone (no stone, no occluders): its silhouette across the finger, through the band's centre,
      // perpendicular to its projected axis, is the outer diameter; the inner one is that less two
      // thicknesses at the band's scale (px per mm at its depth, from the drawn matrix).
      const stone = group.getObjectByName('stone-setting');
      if (stone) stone.visible = false;
      const pix = render({ occluders: false });
      if (stone) stone.visible = true;
      const cam = viewer.stage.camera;
      const W = pix.width, H = pix.height;
      const toPx = (v) => { const q = v.clone().project(cam); return { x: ((q.x + 1) / 2) * W, y: ((1 - q.y) / 2) * H }; };
      group.updateMatrixWorld(true);
      const c = toPx(new THREE.Vector3(0, 0, 0).applyMatrix4(group.matrixWorld));
      const ax = toPx(new THREE.Vector3(0, 5, 0).applyMatrix4(group.matrixWorld));
      // px per mm at the band's depth: 5 mm along the camera's x axis there.
      const centre = new THREE.Vector3(0, 0, 0).applyMatrix4(group.matrixWorld);
      const side = toPx(centre.clone().add(new THREE.Vector3(5, 0, 0)));
      const pxPerMm = Math.hypot(side.x - c.x, side.y - c.y) / 5;
      const a = { x: ax.x - c.x, y: ax.y - c.y };
      const al = Math.hypot(a.x, a.y);
      const n = { x: -a.y / al, y: a.x / al };
      let lo = 0, hi = 0;
      for (let t = -200; t <= 200; t += 0.25) {
        const x = Math.round(c.x + n.x * t), y = Math.round(c.y + n.y * t);
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        if (pix.data[(y * W + x) * 4 + 3] > 127) { lo = Math.min(lo, t); hi = Math.max(hi, t); }
      }
      const outerPx = hi - lo;
      widths[id] = { outerPx, innerPx: outerPx - 2 * SPEC.band.thickness * pxPerMm, pxPerMm };
    }
    const ratio = widths['us-9'].innerPx / widths['us-6'].innerPx;
    const want = US(9) / US(6);
    results.push({ sizes: widths, innerRatio: +ratio.toFixed(4), want: +want.toFixed(4), outerRatio: +(widths['us-9'].outerPx / widths['us-6'].outerPx).toFixed(4), outerWant: +((US(9) + 3.2) / (US(6) + 3.2)).toFixed(4) });
    assert(Math.abs(ratio / want - 1) < 0.02, `inner ratio ${ratio.toFixed(4)} vs ${want.toFixed(4)}`);
    assert(Math.abs(widths['us-9'].outerPx / widths['us-6'].outerPx / ((US(9) + 3.2) / (US(6) + 3.2)) - 1) < 0.02, 'outer ratio');
    await screenshot(img, 'dorsal-us9');
    await viewer.setSize('us-6', 'ring-test');
  });

  it('the fit report gives the finger breadth, its source and error, and a recommended US size', async () => {
    await show(`${HANDS}hand_palm_open_wrist_videoframe.jpg`);
    await settle(viewer, { ready: handReady, timeoutMs: 120000 });
    const fit = viewer.fitReport;
    const state = viewer.frameState;
    results.push({ fit });
    // Read from the hand's own image: the ring no longer asks for the person mask.
    assert(state.hands.length > 0 && state.hands[0].image, 'the hand and its image are in the frame');
    assert(!state.segmentation, 'no person mask is computed for the ring');
    assert(fit, 'a fit report from the hand image');
    const f = fit.measures ? fit : fit['ring-test'] ?? Object.values(fit)[0];
    assert(f.measures.fingerBreadth > 12 && f.measures.fingerBreadth < 26, `finger breadth ${f.measures.fingerBreadth}`);
    assert(/average hand size/.test(f.advice), `the advice names the prior: ${f.advice}`);
    assert(['us-6', 'us-9'].includes(f.recommendedSize), 'a size of the product');
  });

  it('a glTF ring (made here with GLTFExporter, metres) renders at the size of the parametric one', async () => {
    // A flat band of inner diameter 16.51 mm, 1.6 mm thick, 3 mm wide, as a lathe in metres, axis +y.
    const ri = US(6) / 2000, t = 0.0016, w = 0.003;
    const geom = new THREE.LatheGeometry([new THREE.Vector2(ri, -w / 2), new THREE.Vector2(ri + t, -w / 2), new THREE.Vector2(ri + t, w / 2), new THREE.Vector2(ri, w / 2), new THREE.Vector2(ri, -w / 2)], 64);
    const scene = new THREE.Scene();
    scene.add(new THREE.Mesh(geom, new THREE.MeshStandardMaterial({ color: 0xc0c0c0, metalness: 1, roughness: 0.3 })));
    const glb = await new GLTFExporter().parseAsync(scene, { binary: true });
    const url = URL.createObjectURL(new Blob([glb], { type: 'model/gltf-binary' }));
    const outer = {};
    for (const [key, spec] of [
      ['parametric', { ...SPEC, id: 'ring-param', stone: undefined, band: { ...SPEC.band, profile: 'flat' } }],
      ['gltf', { ...SPEC, id: 'ring-gltf', stone: undefined, model: { url, units: 'm', innerDiameter: US(6) / 1000 } }],
    ]) {
      if (!spec.stone) delete spec.stone;
      await viewer.mount(spec);
      await settle(viewer, { ready: handReady, timeoutMs: 120000 });
      outer[key] = drawn(render({ occluders: false })).count;
    }
    results.push({ gltfVsParametricPixels: outer });
    assert(outer.gltf > 20, 'the glTF ring is drawn');
    assert(Math.abs(outer.gltf / outer.parametric - 1) < 0.05, `drawn areas ${outer.gltf} vs ${outer.parametric}`);
    await screenshot(await loadImage(`${HANDS}hands_dorsal_spread.jpg`), 'gltf');
    URL.revokeObjectURL(url);
  });

  it('no hand: the ring is hidden and tracking says searching', async () => {
    await viewer.mount(SPEC);
    const { detail } = await show('/assets/media/faces/face_frontal_obama_pd.jpg');
    assert(detail.tracking === 'searching' || detail.tracking === 'lost', `tracking ${detail.tracking}`);
    assert(drawn(render()).count === 0, 'nothing drawn');
    console.log(JSON.stringify(results, null, 1));
  });
});
