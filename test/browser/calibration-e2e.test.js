// End-to-end acceptance test of the intrinsics calibration with real MediaPipe (part of `npm test`; alone:
// `npm run test:acceptance`, 2-3 minutes): three.js (SwiftShader) renders
// (a) the rigged WebXR generic hand (../shared/media/hand3d) with a forearm leaving the frame, posed by
// forward kinematics as an open hand with small random finger flex and spread, in a plain skin-coloured
// material, (b) the same rigged hand wearing the real palm photo as its skin (same poses and articulation,
// so only the surface differs), and (c) a real open-palm photo (../shared/media/hands) as a textured plane,
// each at 96 tilted poses (20-45 deg in directions sweeping the circle, plus roll; the capture flow keeps up
// to 120 views) at 25-50 cm in front of a blurred room backdrop, through a camera whose projection is a
// known K. The real HandLandmarker (tasks-vision 1.2.3, full model, CPU) runs on the rendered pixels; its
// image landmarks, world landmarks and a grey crop around the hand (as the tracking worker gives
// viewer.calibrate()) go to solveIntrinsics (method 'bundle', defaults), which follows the landmarks on the
// crops where it can match them.
// Asserted: |fx - fxTrue| / fxTrue < 3 % for each scenario, at two lenses (640x480 fx 600, ~56 deg HFOV;
// 1280x720 ~75 deg HFOV). A first test checks the camera: three's projection equals OpenCV's formula, in
// maths and in rendered pixels.
//
// Each scenario also logs controls (not asserted) from the same frames: the solve without the crops, on the
// true projections of the subject's joints with MediaPipe's world landmarks, and on the true projections
// with the true 3D points (perfect data). They separate what the solver does from what the tracker gives it.
// Status (2026-12-14): plain rigged hand -0.69 % / +2.50 %, skinned rigged hand +1.75 % / +1.18 % (only
// MediaPipe's points are usable on both; fxStd 2.9-3.6 %, so the bound is met within the landmarker's
// noise, see docs/calibration-solver.md), photo plane -1.29 % / +1.00 % (31 points followed on the image;
// without the crops +245 % / +212 %).
import * as THREE from 'three';
import { assert } from './helpers/assert.js';
import { loadImage, toImageData } from './helpers/images.js';
import { loadVision, MODELS } from './helpers/mediapipe.js';
import { mulberry32, openHandArticulation, projectK, tiltedPoses } from './helpers/hand-poses.js';
import {
  cameraFromK,
  createPhotoPlane,
  createRenderer,
  createRoomScene,
  loadRiggedHand,
  projectThree,
} from './helpers/hand-render.js';
import { solveIntrinsics } from '/src/calibration/solve-intrinsics.ts';
import { grayHandCrop } from '/src/tracking/hand-crop.ts';

// The WebXR joints in MediaPipe's landmark order (wrist, thumb CMC MCP IP tip, then MCP PIP DIP tip per finger).
const MP_JOINTS = [
  'wrist',
  'thumb-metacarpal',
  'thumb-phalanx-proximal',
  'thumb-phalanx-distal',
  'thumb-tip',
  ...['index', 'middle', 'ring', 'pinky'].flatMap((f) =>
    ['phalanx-proximal', 'phalanx-intermediate', 'phalanx-distal', 'tip'].map((j) => `${f}-finger-${j}`),
  ),
];
const PHOTO = '/assets/media/hands/hand_palm_open_wrist_videoframe.jpg';
const POSES = 96; // the capture flow keeps up to 120 views
const MAX_FX_ERROR = 0.03;
const HFOV = (K) => (2 * Math.atan(K.width / 2 / K.fx) * 180) / Math.PI;
const K_640 = { width: 640, height: 480, fx: 600, fy: 600, cx: 320, cy: 240 };
const FX_75 = 640 / Math.tan((37.5 * Math.PI) / 180); // 1280 px wide, 75 deg horizontal FOV: 834.0
const K_1280 = { width: 1280, height: 720, fx: FX_75, fy: FX_75, cx: 640, cy: 360 };

async function createHandLandmarker() {
  const { vision, fileset } = await loadVision();
  return vision.HandLandmarker.createFromOptions(fileset, {
    baseOptions: { modelAssetPath: MODELS.hand, delegate: 'CPU' },
    runningMode: 'IMAGE',
    numHands: 1,
  });
}

/**
 * The true 3D points of a control view as MediaPipe would report them if it were exact: metres, camera axes
 * as MediaPipe's (x right, y down, z away from the camera), centred on the points' mean.
 */
function trueWorldLandmarks(gt) {
  const c = gt.reduce((a, g) => a.add(g.cam), new THREE.Vector3()).multiplyScalar(1 / gt.length);
  return gt.map((g) => ({ x: g.cam.x - c.x, y: -(g.cam.y - c.y), z: -(g.cam.z - c.z) }));
}

/** HandLandmarker on one frame -> a solver view (pixels + world landmarks), or null when no hand. */
function detectView(landmarker, imageData) {
  const r = landmarker.detect(imageData);
  const lm = r.landmarks?.[0];
  const wl = r.worldLandmarks?.[0];
  if (!lm || !wl) return null;
  return {
    landmarks: lm.map((p) => ({ x: p.x * imageData.width, y: p.y * imageData.height })),
    worldLandmarks: wl.map((p) => ({ x: p.x, y: p.y, z: p.z })),
    handedness: r.handedness?.[0]?.[0]?.categoryName,
  };
}

/** A control point: its true pixel projection { x, y } and its camera-space position `cam`. */
const withCam = (K, p) => {
  const px = projectK(K, p);
  return { x: px.x, y: px.y, cam: p.clone() };
};

const fmt = (x, d = 2) => Number(x).toFixed(d);

/**
 * Renders `POSES` frames of `subject` (setPose / optional perPose) through K, runs the landmarker, solves and
 * asserts. Returns the figures.
 */
async function runScenario({ name, K, landmarker, subject, poses, perPose, truth }) {
  const camera = cameraFromK(K);
  const scene = createRoomScene(K, { seed: 7 });
  scene.add(subject.object);
  const r = createRenderer(K.width, K.height);
  const views = [];
  const truthViews = [];
  const perfectViews = [];
  const landmarkErr = new Array(21).fill(0);
  let renderMs = 0;
  let detectMs = 0;
  let misses = 0;
  try {
    poses.forEach((pose, i) => {
      perPose?.(i, pose);
      subject.setPose(pose);
      let t = performance.now();
      const img = r.renderToImageData(scene, camera);
      renderMs += performance.now() - t;
      t = performance.now();
      const view = detectView(landmarker, img);
      // The grey crop the tracking worker sends while calibrating (src/tracking/hand-crop.ts).
      if (view) view.image = grayHandCrop(img, view.landmarks.flatMap((p) => [p.x, p.y, 0]));
      detectMs += performance.now() - t;
      if (!view) {
        misses++;
        return;
      }
      views.push(view);
      // Control: the true projections of the subject's own 21 joints (same world landmarks), for diagnosis.
      const gt = truth?.();
      if (gt) {
        truthViews.push({ landmarks: gt.map(({ x, y }) => ({ x, y })), worldLandmarks: view.worldLandmarks });
        perfectViews.push({ landmarks: gt.map(({ x, y }) => ({ x, y })), worldLandmarks: trueWorldLandmarks(gt) });
        gt.forEach((g, k) => (landmarkErr[k] += Math.hypot(view.landmarks[k].x - g.x, view.landmarks[k].y - g.y)));
      }
    });
  } finally {
    scene.remove(subject.object);
    r.dispose();
  }
  const tilts = poses.map((p) => p.tiltDeg);
  const depths = poses.map((p) => p.depth);
  console.log(
    `[calib-e2e] ${name}: ${K.width}x${K.height}, fx true ${fmt(K.fx)} (HFOV ${fmt(HFOV(K), 1)} deg); ` +
      `detections ${views.length}/${poses.length}; tilt ${fmt(Math.min(...tilts), 0)}-${fmt(Math.max(...tilts), 0)} deg, ` +
      `depth ${fmt(Math.min(...depths) * 100, 0)}-${fmt(Math.max(...depths) * 100, 0)} cm; ` +
      `render ${fmt(renderMs / poses.length, 0)} ms/frame, detect ${fmt(detectMs / poses.length, 0)} ms/frame`,
  );
  assert(views.length >= 20, `${name}: the landmarker found a hand in only ${views.length} of ${poses.length} frames (${misses} missed)`);
  const t0 = performance.now();
  const sol = await solveIntrinsics(
    views.map(({ landmarks, worldLandmarks, image }) => ({ landmarks, worldLandmarks, image })),
    { width: K.width, height: K.height },
  );
  const solveMs = performance.now() - t0;
  // Control: the same views without their images (MediaPipe's landmarks as they are).
  const raw = await solveIntrinsics(
    views.map(({ landmarks, worldLandmarks }) => ({ landmarks, worldLandmarks })),
    { width: K.width, height: K.height },
  ).then((r) => `${fmt(((r.fx - K.fx) / K.fx) * 100)} % (fxStd ${fmt((r.fxStd / K.fx) * 100)} %)`, (e) => `threw ${e?.code}`);
  const err = (sol.fx - K.fx) / K.fx;
  const rejected = sol.rejectedViews.map((v) => `${v.index}:${v.reason}`).join(' ') || 'none';
  console.log(
    `[calib-e2e] ${name}: usedViews ${sol.usedViews}/${views.length} (rejected ${rejected}); ` +
      `fx ${fmt(sol.fx)} vs ${fmt(K.fx)} -> error ${fmt(err * 100)} %; fy ${fmt(sol.fy)}; ` +
      `fxStd ${fmt(sol.fxStd)} (${fmt((sol.fxStd / K.fx) * 100)} %); cx ${fmt(sol.cx, 1)} cy ${fmt(sol.cy, 1)} ` +
      `(estimated ${sol.principalPointEstimated}); rms ${fmt(sol.rms)} px; solve ${fmt(solveMs, 0)} ms; ` +
      `points followed on the image ${sol.refinedLandmarks}/31 (without images: ${raw}); ` +
      `handedness ${[...new Set(views.map((v) => v.handedness))].join('/')}`,
  );
  if (truthViews.length) {
    // Diagnostics (not asserted): how far MediaPipe's 2D points lie from the true joint projections, and what
    // the same solver recovers from the true projections with MediaPipe's world landmarks.
    const e = landmarkErr.map((x) => x / truthViews.length);
    const mean = (ids) => fmt(ids.reduce((a, k) => a + e[k], 0) / ids.length, 1);
    const controlSolve = async (v) => {
      try {
        const c = await solveIntrinsics(v, { width: K.width, height: K.height });
        return `fx ${fmt(c.fx)} (error ${fmt(((c.fx - K.fx) / K.fx) * 100)} %, fxStd ${fmt(c.fxStd)}, used ${c.usedViews}, rms ${fmt(c.rms)} px)`;
      } catch (ex) {
        return `threw ${ex?.code ?? ''} ${ex?.message}`;
      }
    };
    const control = await controlSolve(truthViews);
    const perfect = await controlSolve(perfectViews);
    console.log(
      `[calib-e2e] ${name}: control: MediaPipe 2D vs true joint projections, mean px: wrist ${mean([0])}, ` +
        `MCPs ${mean([5, 9, 13, 17])}, thumb ${mean([1, 2, 3, 4])}, PIP/DIP ${mean([6, 7, 10, 11, 14, 15, 18, 19])}, ` +
        `tips ${mean([8, 12, 16, 20])}; solve on the true projections + MediaPipe world landmarks: ${control}; ` +
        `on the true projections + true 3D points (perfect data): ${perfect}`,
    );
  }
  assert(
    Math.abs(err) < MAX_FX_ERROR,
    `${name}: recovered fx ${fmt(sol.fx)} is ${fmt(err * 100)} % off the true ${fmt(K.fx)} (bound ${MAX_FX_ERROR * 100} %)`,
  );
  return { sol, err, views: views.length };
}

describe('calibration end-to-end: rendered hands -> real HandLandmarker -> solveIntrinsics', function () {
  this.timeout(600_000);
  let landmarker;
  let hand;
  let skinnedHand;
  let photo;

  before(async function () {
    this.timeout(120_000);
    landmarker = await createHandLandmarker();
    hand = await loadRiggedHand();
    photo = await loadImage(PHOTO);
    // The same rigged hand dressed in the palm photo (UVs by a thin-plate spline from its joints onto the
    // photo's landmarks): skin texture on an articulated, non-planar hand.
    const found = detectView(landmarker, toImageData(photo));
    assert(found, 'no hand in the source photo');
    skinnedHand = await loadRiggedHand(undefined, { skin: { image: photo, landmarks: found.landmarks, joints: MP_JOINTS } });
  });

  after(() => landmarker?.close());

  it('the camera projects exactly as OpenCV K (maths, and a rendered marker in pixels)', async () => {
    for (const K of [K_640, { ...K_1280, cx: 651.5, cy: 352.25 }]) {
      const camera = cameraFromK(K);
      for (const p of [new THREE.Vector3(0.05, 0.03, -0.4), new THREE.Vector3(-0.12, -0.07, -0.3), new THREE.Vector3(0.2, -0.1, -0.9)]) {
        const a = projectThree(camera, K, p);
        const b = projectK(K, p);
        assert(Math.abs(a.x - b.x) < 1e-6 && Math.abs(a.y - b.y) < 1e-6, `three ${JSON.stringify(a)} vs OpenCV ${JSON.stringify(b)}`);
      }
      // A small unlit white square on black: the centroid of its pixels (+0.5: pixel centres) is the projection.
      const scene = new THREE.Scene();
      scene.background = new THREE.Color(0x000000);
      const dot = new THREE.Mesh(new THREE.PlaneGeometry(0.006, 0.006), new THREE.MeshBasicMaterial({ color: 0xffffff }));
      const P = new THREE.Vector3(0.07, -0.04, -0.5);
      dot.position.copy(P);
      scene.add(dot);
      const r = createRenderer(K.width, K.height);
      const img = r.renderToImageData(scene, camera);
      r.dispose();
      let sw = 0;
      let sx = 0;
      let sy = 0;
      for (let y = 0; y < img.height; y++) {
        for (let x = 0; x < img.width; x++) {
          const w = img.data[(y * img.width + x) * 4] / 255;
          sw += w;
          sx += w * (x + 0.5);
          sy += w * (y + 0.5);
        }
      }
      const want = projectK(K, P);
      const got = { x: sx / sw, y: sy / sw };
      console.log(`[calib-e2e] projection check ${K.width}x${K.height}: marker at (${fmt(got.x, 3)}, ${fmt(got.y, 3)}), OpenCV K gives (${fmt(want.x, 3)}, ${fmt(want.y, 3)})`);
      assert(sw > 4, 'marker not rendered');
      assert(Math.abs(got.x - want.x) < 0.25 && Math.abs(got.y - want.y) < 0.25, `rendered marker ${JSON.stringify(got)} vs K ${JSON.stringify(want)}`);
    }
  });

  // The skinned scenarios reuse the plain ones' seeds: the same poses and finger articulation, so the two
  // differ only in the hand's surface.
  for (const [label, K, seed, skinned] of [
    ['rigged 3D hand, 56 deg lens', K_640, 11, false],
    ['rigged 3D hand, 75 deg lens', K_1280, 12, false],
    ['rigged 3D hand in the palm photo\'s skin, 56 deg lens', K_640, 11, true],
    ['rigged 3D hand in the palm photo\'s skin, 75 deg lens', K_1280, 12, true],
  ]) {
    it(`${label}: fx within 3 %`, async () => {
      const rig = skinned ? skinnedHand : hand;
      const poses = tiltedPoses({ n: POSES, seed, K, extent: rig.canonicalExtent, depthRange: [0.25, 0.5], marginPx: 16 });
      const rand = mulberry32(seed * 977);
      await runScenario({
        name: label,
        K,
        landmarker,
        subject: rig,
        poses,
        perPose: () => rig.setArticulation(openHandArticulation(rand)),
        truth: () => {
          const joints = rig.jointsCanonical();
          return MP_JOINTS.map((n) => withCam(K, joints.get(n).applyMatrix4(rig.object.matrixWorld)));
        },
      });
    });
  }

  for (const [label, K, seed] of [
    ['open-palm photo plane, 56 deg lens', K_640, 21],
    ['open-palm photo plane, 75 deg lens', K_1280, 22],
  ]) {
    it(`${label}: fx within 3 %`, async () => {
      // Crop the photo around the hand the landmarker finds in it, and give the plane a real scale:
      // wrist to middle fingertip = 18 cm.
      const src = toImageData(photo);
      const found = detectView(landmarker, src);
      assert(found, 'no hand in the source photo');
      const xs = found.landmarks.map((p) => p.x);
      const ys = found.landmarks.map((p) => p.y);
      const cxp = (Math.min(...xs) + Math.max(...xs)) / 2;
      const cyp = (Math.min(...ys) + Math.max(...ys)) / 2;
      const side = 1.35 * Math.max(Math.max(...xs) - Math.min(...xs), Math.max(...ys) - Math.min(...ys));
      const x0 = Math.max(0, cxp - side / 2);
      const y0 = Math.max(0, cyp - side / 2);
      const crop = { x: x0, y: y0, w: Math.min(src.width, cxp + side / 2) - x0, h: Math.min(src.height, cyp + side / 2) - y0 };
      const lenPx = Math.hypot(found.landmarks[12].x - found.landmarks[0].x, found.landmarks[12].y - found.landmarks[0].y);
      const plane = createPhotoPlane(photo, crop, 0.18 / lenPx);
      const poses = tiltedPoses({ n: POSES, seed, K, extent: plane.canonicalExtent, depthRange: [0.25, 0.5], marginPx: 4 });
      // Control points: the photo's own landmarks, on the plane.
      const onPlane = found.landmarks.map(
        (p) => new THREE.Vector3((p.x - crop.x - crop.w / 2) * (0.18 / lenPx), -(p.y - crop.y - crop.h / 2) * (0.18 / lenPx), 0),
      );
      await runScenario({
        name: label,
        K,
        landmarker,
        subject: plane,
        poses,
        truth: () => onPlane.map((p) => withCam(K, p.clone().applyMatrix4(plane.object.matrixWorld))),
      });
    });
  }
});
