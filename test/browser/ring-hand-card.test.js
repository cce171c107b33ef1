// The hand's size measured with an ID-1 card beside the fingers (`viewer.measureHandScale()`), on renders of
// the rigged WebXR right hand (helpers/hand-render.js) with a textured card (helpers/card-scene.js) lying in
// the plane of the rig's knuckle joints, beside the little finger, through a known K: real HandLandmarker,
// real opencv.js card detection, the whole viewer flow in photo mode (the corner editor skipped by
// autoConfirm), storage and the ring's advice. Renders to /tmp/shots/ring-hand-card-<seed>.png. Truth from the renderer: the factor that puts the tracked
// knuckles (placed under the average-hand prior) at the rig's knuckle depths, and the finger's breadth from
// the skinned mesh at the true band position (fingerBreadthAt). Nothing here comes from the code under test.
import * as THREE from 'three';
import { writeFile } from '@web/test-runner-commands';
import '/dist/define.js';
import { assert } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import { cameraFromK, createRenderer, createRoomScene, fingerBreadthAt, loadRiggedHand, toCv } from './helpers/hand-render.js';
import { cardMesh } from './helpers/card-scene.js';
import { placeRing } from '/src/items/ring/placement.ts';

const K = { width: 1280, height: 720, fx: 1000, fy: 1000, cx: 639.5, cy: 359.5 };
const KNUCKLES = ['index-finger-phalanx-proximal', 'middle-finger-phalanx-proximal', 'ring-finger-phalanx-proximal', 'pinky-finger-phalanx-proximal'];
const RING = {
  type: 'ring', id: 'card-ring', sizeSystem: 'us', defaultSize: '8',
  sizes: [5, 6, 7, 8, 9, 10, 11].map((n) => ({ id: String(n), size: n })),
};
const sub = (a, b) => ({ x: a.x - b.x, y: a.y - b.y, z: a.z - b.z });
const unit = (a) => { const l = Math.hypot(a.x, a.y, a.z); return { x: a.x / l, y: a.y / l, z: a.z / l }; };
const lerp = (a, b, t) => ({ x: a.x + (b.x - a.x) * t, y: a.y + (b.y - a.y) * t, z: a.z + (b.z - a.z) * t });

/** Renders the hand at `pose` with the card in its knuckles' plane beside the little finger; returns the image URL and the truth. */
async function renderWithCard(hand, pose, seed) {
  const scene = createRoomScene(K, { seed });
  scene.add(hand.object);
  hand.setPose(pose);
  scene.updateMatrixWorld(true);
  const joints = hand.jointsCanonical();
  const world = (name) => joints.get(name).clone().applyMatrix4(hand.object.matrixWorld); // scene metres
  const [index, , , little] = KNUCKLES.map(world);
  const wrist = world('wrist');
  // The card in the plane of the knuckles (its normal the palm's), its long side along the fingers, 12 mm
  // clear of the little finger's side.
  const normal = new THREE.Vector3(0, 0, 1).transformDirection(hand.object.matrixWorld);
  const acrossOut = little.clone().sub(index).normalize(); // from the index towards the little finger
  const along = little.clone().add(index).multiplyScalar(0.5).sub(wrist).normalize();
  const inPlane = (v) => v.clone().sub(normal.clone().multiplyScalar(v.dot(normal))).normalize();
  const a = inPlane(along), x = inPlane(acrossOut);
  const card = cardMesh('bank');
  card.scale.setScalar(0.001);
  const centre = little.clone().add(x.clone().multiplyScalar(0.009 + 0.027 + 0.012)).add(a.clone().multiplyScalar(0.02));
  // Card frame: its x (long side) along the fingers, its y across, its z the palm's normal.
  const basis = new THREE.Matrix4().makeBasis(a, new THREE.Vector3().crossVectors(normal, a).normalize(), normal);
  card.quaternion.setFromRotationMatrix(basis);
  card.position.copy(centre);
  scene.add(card);
  scene.updateMatrixWorld(true);
  const r = createRenderer(K.width, K.height);
  const img = r.renderToImageData(scene, cameraFromK(K));
  r.dispose();
  scene.remove(hand.object);
  const canvas = new OffscreenCanvas(K.width, K.height);
  canvas.getContext('2d').putImageData(img, 0, 0);
  const blob = await canvas.convertToBlob({ type: 'image/png' });
  const url = URL.createObjectURL(blob);
  // The render, to look at: /tmp/shots/ring-hand-card-<seed>.png.
  const bytes = new Uint8Array(await blob.arrayBuffer());
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  await writeFile({ path: `../../../../tmp/shots/ring-hand-card-${seed}.png`, content: btoa(bin), encoding: 'base64' });
  const knuckleDepths = KNUCKLES.map((n) => toCv(world(n)).z);
  const mcp = toCv(world('ring-finger-phalanx-proximal')), pip = toCv(world('ring-finger-phalanx-intermediate'));
  const band = lerp(mcp, pip, 0.5);
  return { url, knuckleDepths, band, mcp, axis: unit(sub(pip, mcp)), breadth: fingerBreadthAt(hand, 'ring-finger-phalanx-proximal', band, unit(sub(pip, mcp))).breadth };
}

async function photoViewer(storage = 'localstorage') {
  const viewer = document.createElement('tryon-viewer');
  viewer.setAttribute('asset-base', '/assets/');
  viewer.setAttribute('mirror', 'false');
  viewer.setAttribute('storage', storage);
  viewer.style.cssText = 'display:block;width:640px;height:360px';
  document.body.append(viewer);
  viewer.intrinsics = K;
  return viewer;
}

describe('the hand measured with a card beside the fingers (rendered hand, real MediaPipe and opencv.js)', function () {
  this.timeout(600000);

  it('measureHandScale(): the factor within its error of the truth, stored for the shopper, used by the ring', async () => {
    const hand = await loadRiggedHand();
    const poses = [
      { name: 'palm', position: new THREE.Vector3(-0.03, 0.01, -0.42), quaternion: new THREE.Quaternion() },
      { name: 'palm tilted', position: new THREE.Vector3(-0.03, 0.0, -0.45), quaternion: new THREE.Quaternion().setFromEuler(new THREE.Euler(0.35, 0.25, 0.1)) },
    ];
    const rows = [];
    const viewer = await photoViewer();
    try {
      for (const [k, pose] of poses.entries()) {
        // Each pose starts from the prior: the truth is defined against the hand as the prior places it.
        await viewer.clearHandScale();
        const truth = await renderWithCard(hand, pose, 3 + k);
        const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
        viewer.src = truth.url;
        if (k === 0) await viewer.mount(RING);
        await tracked;
        const before = viewer.frameState.hands[0];
        assert(before?.joints, `${pose.name}: the hand is tracked`);
        assert(before.scale.source === 'prior', `${pose.name}: the prior before the card (${before.scale.source})`);
        // The truth: the factor that puts the tracked knuckles at the rig's knuckle depths.
        const ratios = [5, 9, 13, 17].map((j, i) => truth.knuckleDepths[i] / before.joints[j].z).sort((a, b) => a - b);
        const trueFactor = before.scale.factor * (ratios[1] + ratios[2]) / 2;
        const changed = waitForEvent(viewer, 'tryon-measurements-change', (e) => !!e.detail.handScale, 20000);
        const result = await viewer.measureHandScale({ autoConfirm: true });
        const event = (await changed).detail;
        const err = result.factor / trueFactor - 1;
        // The ring on the same photo, re-tracked under the card's scale.
        const retracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
        await retracked;
        const after = viewer.frameState.hands[0];
        const fit = viewer.fitReportOf('card-ring');
        // The band's placement under the card's scale against the rig's (0.5 between its ring MCP and PIP).
        const placed = placeRing(after.joints, after.handedness, 'ring', 0.5);
        const d = sub(placed.centre, truth.band);
        const bandAxis = { x: placed.pose.rotation[1], y: placed.pose.rotation[4], z: placed.pose.rotation[7] };
        const axisDeg = (Math.acos(Math.min(1, bandAxis.x * truth.axis.x + bandAxis.y * truth.axis.y + bandAxis.z * truth.axis.z)) * 180) / Math.PI;
        // The mesh's breadth where the SDK reads it (the middle of its sections, 0.575 of its MCP-PIP, taken
        // onto the rig's phalanx): the measurement's own error, apart from where the band was placed.
        const [jm, jp] = [after.joints[13], after.joints[14]];
        const read = lerp(jm, jp, 0.575);
        const along = (read.x - truth.mcp.x) * truth.axis.x + (read.y - truth.mcp.y) * truth.axis.y + (read.z - truth.mcp.z) * truth.axis.z;
        const atRead = fingerBreadthAt(hand, 'ring-finger-phalanx-proximal', { x: truth.mcp.x + truth.axis.x * along, y: truth.mcp.y + truth.axis.y * along, z: truth.mcp.z + truth.axis.z * along }, truth.axis).breadth;
        rows.push({
          pose: pose.name, trueFactor: +trueFactor.toFixed(4), measured: +result.factor.toFixed(4), errPct: +(100 * err).toFixed(2), sigmaPct: +(100 * result.expectedError).toFixed(2),
          cardPalmDeg: +result.cardPalmAngleDeg.toFixed(1), confidence: +result.detectionConfidence.toFixed(2), adjusted: result.adjusted,
          handScaleInFrame: `${after.scale.source} ${after.scale.factor.toFixed(4)}`,
          bandErrMm: +Math.hypot(d.x, d.y, d.z).toFixed(1), bandDepthErrMm: +d.z.toFixed(1), axisDeg: +axisDeg.toFixed(1),
          breadthMm: fit?.measures?.fingerBreadth !== undefined ? +fit.measures.fingerBreadth.toFixed(2) : null, trueBreadthMm: +truth.breadth.toFixed(2),
          breadthErrMm: fit?.measures?.fingerBreadth !== undefined ? +(fit.measures.fingerBreadth - truth.breadth).toFixed(2) : null,
          trueBreadthWhereReadMm: +atRead.toFixed(2), breadthErrWhereReadMm: fit?.measures?.fingerBreadth !== undefined ? +(fit.measures.fingerBreadth - atRead).toFixed(2) : null,
          recommended: fit?.recommendedSize ?? null, trueUs: +((truth.breadth - 11.63) / 0.8128).toFixed(2), advice: fit?.advice ?? null,
        });
        assert(result.adjusted === false && result.detectionConfidence >= 0.8, `${pose.name}: the card is detected without the editor (${result.detectionConfidence})`);
        assert(Math.abs(err) <= Math.max(0.03, 2 * result.expectedError), `${pose.name}: factor ${result.factor.toFixed(4)} against the truth ${trueFactor.toFixed(4)} (${(100 * err).toFixed(2)} %, sigma ${(100 * result.expectedError).toFixed(2)} %)`);
        assert(event.handScale.source === 'card' && Math.abs(event.handScale.factor - result.factor) < 1e-9 && event.stored === true, 'tryon-measurements-change carries the stored hand scale');
        assert(viewer.handScale?.source === 'card', 'viewer.handScale');
        assert(after.scale.source === 'card' && Math.abs(after.scale.factor - result.factor) < 1e-9, `the tracked hand uses the card's scale (${after.scale.source})`);
        assert(fit && /measured with the card/.test(fit.advice), `the ring's advice says the card measured it: ${fit?.advice}`);
      }
      // Without autoConfirm the corner editor opens on the frozen frame: confirming its corners gives the same
      // factor; cancelling rejects with aborted and keeps the measured scale.
      const editorOpen = async () => {
        for (let t = 0; t < 200; t++) {
          const e = viewer.shadowRoot.querySelector('[part="card-editor"]');
          if (e) return e;
          await new Promise((r) => setTimeout(r, 50));
        }
        return null;
      };
      const manual = viewer.measureHandScale();
      assert(await editorOpen(), 'the corner editor opens without autoConfirm');
      const prompt = viewer.shadowRoot.querySelector('[part="card-prompt"]').textContent;
      viewer.shadowRoot.querySelector('[part="card-confirm"]').click();
      const confirmed = await manual;
      // The same card corners; the knuckles are tracked again on the still from the tracker's state after the
      // first measurement, so their landmarks, and the factor, may differ by a few tenths of a per cent (0.23 %
      // seen once in a full suite run; the factor's own sigma is about 2 %).
      assert(confirmed.adjusted === false && Math.abs(confirmed.factor / rows.at(-1).measured - 1) < 0.005, `confirmed corners give the detected factor (${confirmed.factor} against ${rows.at(-1).measured})`);
      assert(/Card found/.test(prompt), `the editor says the card was found: ${prompt}`);
      const cancelled = viewer.measureHandScale();
      assert(await editorOpen(), 'the editor opens again');
      viewer.shadowRoot.querySelector('[part="card-cancel"]').click();
      const error = await cancelled.catch((e) => e);
      assert(error?.code === 'aborted', `cancel rejects with aborted (${error?.code})`);
      assert(Math.abs(viewer.handScale.factor - confirmed.factor) < 1e-12, 'a cancelled measurement keeps the scale');
      console.log(JSON.stringify(rows, null, 1));
      for (const r of rows) {
        const met = Math.abs(r.breadthErrMm) <= 0.5;
        console.log(`${r.pose}: finger breadth with the card ${r.breadthMm} mm against ${r.trueBreadthMm} mm (${r.breadthErrMm} mm; the issue's 0.5 mm ${met ? 'met' : 'NOT MET'}), US ${r.recommended} against ${r.trueUs}; where the SDK reads it the mesh is ${r.trueBreadthWhereReadMm} mm (${r.breadthErrWhereReadMm} mm); band ${r.bandErrMm} mm from the rig's (depth ${r.bandDepthErrMm} mm; the issue's 3 mm ${r.bandErrMm <= 3 ? 'met' : 'NOT MET'}), axis ${r.axisDeg} deg (10 deg ${r.axisDeg <= 10 ? 'met' : 'NOT MET'})`);
      }
      // The next visit: a new viewer reads the hand scale back from this device.
      const next = await photoViewer();
      const read = waitForEvent(next, 'tryon-measurements-change', (e) => !!e.detail.handScale, 20000);
      next.src = poses.length ? (await renderWithCard(hand, poses[0], 3)).url : '';
      assert(Math.abs((await read).detail.handScale.factor - viewer.handScale.factor) < 1e-12, 'a new viewer reads the stored hand scale');
      assert(next.handScale?.source === 'card', 'next.handScale');
      await next.clearHandScale();
      assert(next.handScale === null, 'cleared');
      next.remove();
    } finally {
      await viewer.clearHandScale().catch(() => {});
      viewer.remove();
    }
  });

  it('no hand in view: measureHandScale() rejects with scale-failed and says why', async () => {
    const viewer = await photoViewer('memory');
    try {
      // Nothing is mounted: the measurement tracks hands itself, finds none and says so after 10 s.
      viewer.src = '/assets/media/faces/face_frontal_obama_pd.jpg';
      const error = await viewer.measureHandScale({ autoConfirm: true }).catch((e) => e);
      assert(error?.code === 'scale-failed' && /No hand is tracked/.test(error.message), `scale-failed: ${error?.code} ${error?.message}`);
      assert(viewer.handScale === null, 'nothing measured');
    } finally {
      viewer.remove();
    }
  });
});
