#!/usr/bin/env node
// What calibration buys, measured (`node scripts/bench-value.mjs`, also run by `npm run bench`).
//
// For each true camera (horizontal FOV 50-90 degrees, 1280x720) and face distance, the canonical face
// (src/tracking/canonical-face.ts, scaled so its iris is 11.7 mm: iris scale makes the model metric) is
// projected through the TRUE K at a known head pose; the SDK's pose step (solvePnp on the pose landmarks,
// src/math/pnp.ts) then recovers the head pose from those pixels with
//   - the prior K (src/math/camera.ts priorIntrinsics: 62 degrees), and
//   - a card-calibrated K: calibrateFromCardViews (src/calibration/card-calibration.ts) on 10 synthetic card
//     views of that true camera (0.3 px corner noise, tilts 20-40 degrees, 20-35 cm; seeded),
// and each item point is drawn with that pose and K and compared with its true projection.
// Items:
//   - frame width (glasses): the frame front, 140 mm wide at the nose-bridge (lens) plane: drawn width error, %.
//   - temple tips: the temple ends 15 mm behind the face contour at ear level (landmarks 234 / 454):
//     drawn position error, mm at the ear (pixels times the true mm per pixel there), worse side.
//   - PD (distance PD from the near PD by the convergence correction, card-scale.ts: far = near (D + r) / D,
//     r = 10.5 mm; the near PD from iris scale does not depend on K): error of the far PD, %.
//   - face distance: error of the metric depth of the iris midpoint, %.
//   - hat brim (hats): the hat line (src/render/head-anchors.ts, the head model's 24-point loop about 13 mm
//     above the ears, 80-100 mm behind the iris plane): drawn width error, %; a brim is sized on it.
//   - ear lobes (earrings): the head model's lobe anchors: drawn position error, mm at the lobe, worse side.
//   - ring breadth / wrist width (rings, watches): a length read across the hand in pixels is turned into mm
//     through the hand's depth, which the SDK's hand pose (solveHandPose, src/tracking/hand/hand-pose.ts, on
//     MediaPipe world landmarks of a real open hand, test/fixtures/calibration-mediapipe-views.json, at their
//     true scale as a card gives it) recovers with the K in use: error of that depth over fx, %.
// Env: VALUE_SEED (default 1).
import { build } from 'esbuild';
import { mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const outDir = join(root, 'node_modules', '.cache', 'bench-value');
mkdirSync(outDir, { recursive: true });
const SEED = Number(process.env.VALUE_SEED ?? 1);
const esmFile = join(outDir, 'value.mjs');
await build({
  stdin: {
    contents: [
      "export { canonicalFace, POSE_LANDMARKS, POSE_WEIGHTS, FACE } from './src/tracking/canonical-face.ts';",
      "export { solvePnp } from './src/math/pnp.ts';",
      "export { priorIntrinsics } from './src/math/camera.ts';",
      "export { mulMat3, rodriguesXYZ } from './src/math/rotation.ts';",
      "export { calibrateFromCardViews } from './src/calibration/card-calibration.ts';",
      "export { EYE_ROTATION_RADIUS_MM, ID1_CARD_MM } from './src/calibration/card-scale.ts';",
      "export { mulberry32, gaussian } from './test/synthetic/random.ts';",
      "export { HAT_LINE, HEAD_ANCHORS } from './src/render/head-model-data.ts';",
      "export { solveHandPose } from './src/tracking/hand/hand-pose.ts';",
    ].join('\n'),
    resolveDir: root,
    loader: 'ts',
    sourcefile: 'bench-value-entry.ts',
  },
  bundle: true, format: 'esm', platform: 'neutral', target: 'es2022', outfile: esmFile, logLevel: 'error',
});
const m = await import(pathToFileURL(esmFile).href);
const { canonicalFace, POSE_LANDMARKS, POSE_WEIGHTS, FACE, solvePnp, priorIntrinsics, mulMat3, rodriguesXYZ, calibrateFromCardViews, EYE_ROTATION_RADIUS_MM, ID1_CARD_MM, mulberry32, gaussian, HAT_LINE, HEAD_ANCHORS, solveHandPose } = m;
// A real open hand's MediaPipe world landmarks (mm), the hand items' model.
const views = JSON.parse(readFileSync(join(root, 'test/fixtures/calibration-mediapipe-views.json'), 'utf8'));
const HAND_MM = views[0].views[0].worldLandmarks.map(([x, y, z]) => ({ x: x * 1000, y: y * 1000, z: z * 1000 }));

const W = 1280, H = 720;
const FOVS = [50, 60, 70, 80, 90];
const DISTANCES = [300, 450, 600];

function rng(seed) {
  const u = mulberry32(seed);
  return { u, g: () => gaussian(u) };
}
const apply = (R, t, p) => ({ x: R[0] * p.x + R[1] * p.y + R[2] * p.z + t.x, y: R[3] * p.x + R[4] * p.y + R[5] * p.z + t.y, z: R[6] * p.x + R[7] * p.y + R[8] * p.z + t.z });
const project = (K, P) => ({ x: (K.fx * P.x) / P.z + K.cx, y: (K.fy * P.y) / P.z + K.cy });
function axisAngle(x, y, z, a) {
  const c = Math.cos(a), s = Math.sin(a), C = 1 - c;
  return [c + x * x * C, x * y * C - z * s, x * z * C + y * s, y * x * C + z * s, c + y * y * C, y * z * C - x * s, z * x * C - y * s, z * y * C + x * s, c + z * z * C];
}

/** A card calibration of the true camera K from 10 synthetic views (0.3 px noise). */
function cardCalibrated(K, seed) {
  const { u, g } = rng(seed);
  const views = [];
  for (let i = 0; i < 10; i++) {
    const phi = (2 * Math.PI * i) / 10 + (u() - 0.5) * 0.6;
    const R = mulMat3(axisAngle(-Math.sin(phi), Math.cos(phi), 0, ((20 + 20 * u()) * Math.PI) / 180), axisAngle(0, 0, 1, (u() - 0.5) * 0.4));
    const z = 200 + 150 * u();
    const t = { x: (u() - 0.5) * 0.3 * z, y: (u() - 0.5) * 0.2 * z, z };
    const w = ID1_CARD_MM.width / 2, h = ID1_CARD_MM.height / 2;
    const corners = [[-w, -h], [w, -h], [w, h], [-w, h]].map(([X, Y]) => {
      const p = project(K, apply(R, t, { x: X, y: Y, z: 0 }));
      return { x: p.x + 0.3 * g(), y: p.y + 0.3 * g() };
    });
    const byY = [...corners].sort((a, b) => a.y - b.y);
    const top = byY.slice(0, 2).sort((a, b) => a.x - b.x), bottom = byY.slice(2).sort((a, b) => a.x - b.x);
    views.push({ corners: [top[0], top[1], bottom[1], bottom[0]] });
  }
  const r = calibrateFromCardViews(views, { width: W, height: H });
  return { K: { fx: r.fx, fy: r.fy, cx: r.cx, cy: r.cy, width: W, height: H }, relativeStd: r.relativeStd };
}

// The face model in camera-like axes (x right, y down, z away from the camera), mm, iris 11.7 mm.
const scale = 11.7 / 12;
const raw = canonicalFace();
const face = raw.map((p) => ({ x: p.x * scale, y: -p.y * scale, z: -p.z * scale }));
const iR = face[FACE.rightIrisCentre], iL = face[FACE.leftIrisCentre];
const eyeMid = { x: (iR.x + iL.x) / 2, y: (iR.y + iL.y) / 2, z: (iR.z + iL.z) / 2 };
const bridge = face[FACE.noseBridge];
const frameL = { x: bridge.x - 70, y: eyeMid.y, z: bridge.z };
const frameR = { x: bridge.x + 70, y: eyeMid.y, z: bridge.z };
const earR = face[FACE.rightCheekContour], earL = face[FACE.leftCheekContour];
const tipR = { ...earR, z: earR.z + 15 }, tipL = { ...earL, z: earL.z + 15 };
const modelPts = POSE_LANDMARKS.map((i) => face[i]);
// Head anchors in the same axes (canonical mm times the face's scale; y and z flipped as the face).
const head = (p) => ({ x: p.x * scale, y: -p.y * scale, z: -p.z * scale });
const hatLoop = HAT_LINE.loop.map(head);
const lobes = [HEAD_ANCHORS.earLobeRight, HEAD_ANCHORS.earLobeLeft].map(head);
const nearPd = Math.hypot(iR.x - iL.x, iR.y - iL.y, iR.z - iL.z);

function measure(Ktrue, Kused, dist, yawDeg, pitchDeg) {
  const R = rodriguesXYZ(((pitchDeg * Math.PI) / 180), ((yawDeg * Math.PI) / 180), 0);
  const c = apply(R, { x: 0, y: 0, z: 0 }, eyeMid);
  const t = { x: -c.x + 15, y: -c.y + 10, z: dist - c.z };
  const image = modelPts.map((p) => project(Ktrue, apply(R, t, p)));
  const { pose } = solvePnp(modelPts, image, Kused, { weights: POSE_WEIGHTS, iterations: 40 });
  const Re = pose.rotation, te = pose.translation;
  const drawn = (p) => project(Kused, apply(Re, te, p));
  const truth = (p) => project(Ktrue, apply(R, t, p));
  const width = (f) => Math.hypot(f(frameL).x - f(frameR).x, f(frameL).y - f(frameR).y);
  const frameErr = width(drawn) / width(truth) - 1;
  const tipErrMm = Math.max(
    ...[tipR, tipL].map((p) => {
      const a = drawn(p), b = truth(p);
      return (Math.hypot(a.x - b.x, a.y - b.y) * apply(R, t, p).z) / Ktrue.fx;
    }),
  );
  const spread = (f) => { const xs = hatLoop.map((p) => f(p).x); return Math.max(...xs) - Math.min(...xs); };
  const hatErr = spread(drawn) / spread(truth) - 1;
  const lobeErrMm = Math.max(...lobes.map((p) => {
    const a = drawn(p), b = truth(p);
    return (Math.hypot(a.x - b.x, a.y - b.y) * apply(R, t, p).z) / Ktrue.fx;
  }));
  const D = Math.hypot(...Object.values(apply(R, t, eyeMid)));
  const De = Math.hypot(...Object.values(apply(Re, te, eyeMid)));
  const r = EYE_ROTATION_RADIUS_MM;
  const pdErr = (nearPd * (De + r)) / De / ((nearPd * (D + r)) / D) - 1;
  return { frameErr, tipErrMm, pdErr, depthErr: De / D - 1, hatErr, lobeErrMm };
}

/**
 * A hand item's length across the hand in mm (px x depth / fx) with the K in use: the open hand at `dist`,
 * palm to the camera, turned by `yawDeg`, projected through the true K; its pose solved with the used K.
 * Returns the relative error of depth / fx at the ring finger's base (landmark 13).
 */
function handLength(Ktrue, Kused, dist, yawDeg) {
  const R = rodriguesXYZ(0.2, (yawDeg * Math.PI) / 180, 0.1);
  const t = { x: 40, y: 20, z: dist };
  const joints = HAND_MM.map((p) => apply(R, t, p));
  const image = joints.map((p) => project(Ktrue, p));
  const solved = solveHandPose(image, HAND_MM, Kused, 1);
  if (!solved) return NaN;
  const z = apply(solved.pose.rotation, solved.pose.translation, HAND_MM[13]).z;
  return (z / Kused.fx) / (joints[13].z / Ktrue.fx) - 1;
}

const prior = priorIntrinsics(W, H);
const pct = (x) => `${x >= 0 ? '+' : ''}${(x * 100).toFixed(2)} %`;
const rows = [];
const summary = { prior: { frame: [], tip: [], pd: [], depth: [], hat: [], lobe: [], hand: [] }, card: { frame: [], tip: [], pd: [], depth: [], hat: [], lobe: [], hand: [] } };
const itemRows = [];
let k = 0;
for (const fov of FOVS) {
  const f = W / 2 / Math.tan((fov * Math.PI) / 360);
  const Ktrue = { fx: f, fy: f, cx: (W - 1) / 2, cy: (H - 1) / 2, width: W, height: H };
  const cal = cardCalibrated(Ktrue, SEED * 1000 + fov);
  for (const dist of DISTANCES) {
    const yaw = [-15, 0, 15][k % 3], pitch = [5, -5, 0][k % 3];
    k++;
    const a = measure(Ktrue, prior, dist, yaw, pitch);
    const b = measure(Ktrue, cal.K, dist, yaw, pitch);
    const ha = handLength(Ktrue, prior, dist + 50, yaw), hb = handLength(Ktrue, cal.K, dist + 50, yaw);
    for (const [s, v, h] of [[summary.prior, a, ha], [summary.card, b, hb]]) {
      s.frame.push(Math.abs(v.frameErr)); s.tip.push(v.tipErrMm); s.pd.push(Math.abs(v.pdErr)); s.depth.push(Math.abs(v.depthErr));
      s.hat.push(Math.abs(v.hatErr)); s.lobe.push(v.lobeErrMm); s.hand.push(Math.abs(h));
    }
    itemRows.push(`| ${fov} | ${dist / 10} | ${pct(a.hatErr)} / ${pct(b.hatErr)} | ${a.lobeErrMm.toFixed(1)} / ${b.lobeErrMm.toFixed(1)} | ${pct(ha)} / ${pct(hb)} |`);
    rows.push(`| ${fov} | ${(cal.K.fx / f - 1 >= 0 ? '+' : '') + ((cal.K.fx / f - 1) * 100).toFixed(2)} % (±${(cal.relativeStd * 100).toFixed(2)} %) | ${dist / 10} | ${pct(a.depthErr)} / ${pct(b.depthErr)} | ${pct(a.frameErr)} / ${pct(b.frameErr)} | ${a.tipErrMm.toFixed(1)} / ${b.tipErrMm.toFixed(1)} | ${pct(a.pdErr)} / ${pct(b.pdErr)} |`);
  }
}
const med = (x) => { const s = [...x].sort((p, q) => p - q); return s[Math.floor(s.length / 2)]; };
const worst = (x) => Math.max(...x);
console.log(`\nWhat calibration buys (glasses; 1280x720; prior = ${62} deg; "card" = K from 10 synthetic card views at 0.3 px; seed ${SEED})`);
console.log('Each cell: with the prior K / with the card-calibrated K.\n');
console.log('| true FOV (deg) | card fx error (fxStd) | distance (cm) | face distance | frame width at the lens plane | temple tips at the ears (mm) | distance PD |');
console.log('|---|---|---|---|---|---|---|');
for (const r of rows) console.log(r);
const line = (name, key, fmt) => `| ${name} | ${fmt(med(summary.prior[key]))} / ${fmt(worst(summary.prior[key]))} | ${fmt(med(summary.card[key]))} / ${fmt(worst(summary.card[key]))} |`;
const p2 = (x) => `${(x * 100).toFixed(2)} %`;
console.log('\n| item measure | prior: median / worst | card-calibrated: median / worst |');
console.log('|---|---|---|');
console.log(line('face distance', 'depth', p2));
console.log(line('frame width at the lens plane', 'frame', p2));
console.log(line('temple tips at the ears (mm)', 'tip', (x) => x.toFixed(1)));
console.log(line('distance PD (convergence-corrected)', 'pd', p2));
console.log(line('hat brim width (at the hat line)', 'hat', p2));
console.log(line('earring lobe anchors (mm)', 'lobe', (x) => x.toFixed(1)));
console.log(line('ring breadth / wrist width in mm (hand depth over fx)', 'hand', p2));
console.log('\nThe other item types, per camera (prior / card-calibrated; the hand 5 cm further than the face):\n');
console.log('| true FOV (deg) | distance (cm) | hat brim width | ear lobe anchors (mm) | ring breadth, wrist width |');
console.log('|---|---|---|---|---|');
for (const r of itemRows) console.log(r);
