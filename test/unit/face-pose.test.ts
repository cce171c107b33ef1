import { projectPoint } from '../../src/math/camera.js';
import { OneEuroFilter } from '../../src/math/one-euro.js';
import { solvePnp } from '../../src/math/pnp.js';
import { applyMat3, mulMat3, rodrigues } from '../../src/math/rotation.js';
import type { Intrinsics, Pose, Vec2 } from '../../src/math/types.js';
import { canonicalFace, FACE } from '../../src/tracking/canonical-face.js';
import { estimateFacePose, faceScaleFromIris, FaceScaleEstimator, metricPose, type IrisEdgePoints } from '../../src/tracking/face-pose.js';
import { FaceStateBuilder, FRONTAL_YAW_DEG, IRIS_RULER_MAX_YAW_DEG, PRIOR_FACE_SCALE } from '../../src/tracking/face-state.js';
import { headYawDeg } from '../../src/tracking/canonical-face.js';
import type { IrisEdgeFit } from '../../src/tracking/iris-edges.js';

const K: Intrinsics = { fx: 1000, fy: 1000, cx: 650, cy: 355, width: 1280, height: 720 };
// Frontal face: model x (subject's left) -> camera x, model y up -> camera y down, z out of face -> towards camera.
const FRONTAL = [1, 0, 0, 0, -1, 0, 0, 0, -1];

/** Landmarks of a face `scale` times the canonical size at pose (rotation, translation in mm). */
function render(rotation: number[], t: { x: number; y: number; z: number }, scale: number, noise = 0, seed = 1): Vec2[] {
  let s = seed;
  const rand = () => ((s = (s * 16807) % 2147483647) / 2147483647 - 0.5) * 2;
  return canonicalFace().map((m) => {
    const p = applyMat3(rotation, { x: m.x * scale, y: m.y * scale, z: m.z * scale });
    const px = projectPoint(K, { x: p.x + t.x, y: p.y + t.y, z: p.z + t.z });
    return { x: px.x + noise * rand(), y: px.y + noise * rand() };
  });
}

describe('solvePnp', () => {
  it('recovers a known pose exactly from clean points', () => {
    const model = canonicalFace().slice(0, 60);
    const R = mulMat3(rodrigues({ x: 0.2, y: -0.4, z: 0.1 }), FRONTAL);
    const truth: Pose = { rotation: R, translation: { x: 30, y: -20, z: 520 } };
    const image = model.map((m) => {
      const p = applyMat3(R, m);
      return projectPoint(K, { x: p.x + 30, y: p.y - 20, z: p.z + 520 });
    });
    const { pose, rms } = solvePnp(model, image, K);
    expect(rms).toBeLessThan(1e-6);
    expect(pose.translation.z).toBeCloseTo(truth.translation.z, 4);
    pose.rotation.forEach((v, i) => expect(v).toBeCloseTo(R[i]!, 6));
  });
});

describe('iris-scaled metric face pose', () => {
  for (const [name, scale, z, yaw] of [
    ['average face at 35 cm', 1, 350, 0],
    ['small face at 70 cm, turned', 0.92, 700, 0.35],
    ['large face at 50 cm', 1.08, 500, -0.2],
  ] as const) {
    it(name, () => {
      const R = mulMat3(rodrigues({ x: 0.05, y: yaw, z: 0 }), FRONTAL);
      const landmarks = render(R, { x: 20, y: 10, z }, scale);
      const est = estimateFacePose(landmarks, K);
      // The iris of a face `scale` times canonical is 12*scale mm; tell the solver the true diameter.
      const faceScale = faceScaleFromIris(est.irisScale, 12 * scale);
      expect(faceScale).toBeCloseTo(scale, 3);
      const pose = metricPose(est.canonicalPose, faceScale);
      expect(pose.translation.z / z).toBeCloseTo(1, 3);
      // Iris centre depth in mm.
      const iris = applyMat3(pose.rotation, canonicalFace()[FACE.rightIrisCentre]!);
      expect(iris.z * faceScale + pose.translation.z).toBeGreaterThan(0);
    });
  }

  it('with 0.7 px landmark noise the single-frame depth stays within 5 %, the running median within 2 %', () => {
    const R = mulMat3(rodrigues({ x: 0, y: 0.1, z: 0 }), FRONTAL);
    const estimator = new FaceScaleEstimator();
    let worst = 0;
    for (let seed = 1; seed <= 30; seed++) {
      const est = estimateFacePose(render(R, { x: 0, y: 0, z: 450 }, 1, 0.7, seed), K);
      const s = faceScaleFromIris(est.irisScale, 12);
      worst = Math.max(worst, Math.abs(s - 1));
      estimator.add(s);
    }
    expect(worst).toBeLessThan(0.05);
    expect(Math.abs(estimator.current() - 1)).toBeLessThan(0.02);
  });
});

/**
 * The true horizontal limbus edges of a face `scale` times canonical at a pose: each iris centre +/- half
 * of `hvidMm` along the model's x axis (the iris is a circle in the face's frontal plane), projected.
 */
function trueEdges(rotation: number[], t: { x: number; y: number; z: number }, scale: number, hvidMm: number): { right: IrisEdgePoints; left: IrisEdgePoints } {
  const m = canonicalFace();
  const at = (id: number, dx: number) => {
    const c = m[id]!;
    const p = applyMat3(rotation, { x: c.x * scale + dx, y: c.y * scale, z: c.z * scale });
    return projectPoint(K, { x: p.x + t.x, y: p.y + t.y, z: p.z + t.z });
  };
  const eye = (id: number) => ({ a: at(id, -hvidMm / 2), b: at(id, hvidMm / 2), rows: 7, residual: 0.05 });
  return { right: eye(FACE.rightIrisCentre), left: eye(FACE.leftIrisCentre) };
}

/** Edges `k` times as wide about their middle (along x): an eye read that much large or small. */
function widened(e: IrisEdgePoints, k: number): IrisEdgePoints {
  const cx = (e.a.x + e.b.x) / 2;
  return { ...e, a: { x: cx + (e.a.x - cx) * k, y: e.a.y }, b: { x: cx + (e.b.x - cx) * k, y: e.b.y } };
}

/** A trusted image fit with these edges, as the worker reports one. */
function edgeFit(p: IrisEdgePoints): IrisEdgeFit {
  return { ok: true, diameter: 1, landmarkDiameter: 1, a: p.a, b: p.b, rowsFound: 7, rowsUsed: 7, residual: 0.05, contrast: 100, blur: 0.5, greyFallback: p.greyFallback ?? false, colourNoiseBound: p.colourNoiseBound ?? false };
}

describe('the iris scale is the horizontal diameter in the face frame', () => {
  for (const [name, yaw, roll, pitch] of [
    ['frontal', 0, 0, 0],
    ['yaw 25 degrees', 25, 0, 0],
    ['roll 20 degrees', 0, 20, 0],
    ['yaw -20, roll 12, pitch 10 degrees', -20, 12, 10],
  ] as const) {
    it(`recovers the face scale from image edges: ${name}`, () => {
      const d = Math.PI / 180;
      const R = mulMat3(mulMat3(rodrigues({ x: 0, y: 0, z: roll * d }), rodrigues({ x: pitch * d, y: yaw * d, z: 0 })), FRONTAL);
      const t = { x: 15, y: -10, z: 480 };
      const scale = 0.95;
      const landmarks = render(R, t, scale);
      // A face 0.95 times canonical with an 11.7 mm HVID: PnP alone cannot see the 0.95; each eye's
      // horizontal iris must read 11.7 / (12 * 0.95) of the canonical iris under the fitted pose.
      const est = estimateFacePose(landmarks, K, undefined, trueEdges(R, t, scale, 11.7));
      expect(est.irisSource).toBe('edges');
      for (const eye of est.eyes) {
        expect(eye.source).toBe('edges');
        expect(eye.irisScale).toBeCloseTo(11.7 / (12 * scale), 4);
      }
      expect(faceScaleFromIris(est.irisScale, 11.7)).toBeCloseTo(scale, 4);
      // Roll shortens the iris's extent along the image x axis; the face-frame measure is not fooled.
      if (roll !== 0) {
        const e = trueEdges(R, t, scale, 11.7).right;
        expect(Math.abs(e.b.x - e.a.x) / est.eyes[0].seenPx).toBeLessThan(0.99);
      }
    });
  }

  it('ignores the vertical iris landmarks (eyelids pull them in)', () => {
    const R = mulMat3(rodrigues({ x: 0, y: 0.2, z: 0.1 }), FRONTAL);
    const landmarks = render(R, { x: 0, y: 0, z: 500 }, 1);
    const before = estimateFacePose(landmarks, K).irisScale;
    // Lids covering the top and bottom: the vertical pair 470/472 and 475/477 drawn 20 % towards the centre.
    const squint = landmarks.map((p) => ({ ...p }));
    for (const [c, ids] of [[FACE.rightIrisCentre, [470, 472]], [FACE.leftIrisCentre, [475, 477]]] as const) {
      for (const id of ids) {
        squint[id] = { x: landmarks[c]!.x + 0.8 * (landmarks[id]!.x - landmarks[c]!.x), y: landmarks[c]!.y + 0.8 * (landmarks[id]!.y - landmarks[c]!.y) };
      }
    }
    const after = estimateFacePose(squint, K);
    expect(after.irisSource).toBe('landmarks');
    expect(after.irisScale).toBeCloseTo(before, 6);
    expect(before).toBeCloseTo(1, 3);
  });

  it('when the two eyes disagree by more than 15 %, keeps the better supported eye', () => {
    const R = mulMat3(rodrigues({ x: 0, y: -0.15, z: 0 }), FRONTAL);
    const t = { x: 0, y: 0, z: 450 };
    const landmarks = render(R, t, 1);
    const edges = trueEdges(R, t, 1, 12);
    // The left fit caught a lid: 25 % wide, on fewer rows.
    const cx = (edges.left.a.x + edges.left.b.x) / 2;
    edges.left = { a: { x: cx + (edges.left.a.x - cx) * 1.25, y: edges.left.a.y }, b: { x: cx + (edges.left.b.x - cx) * 1.25, y: edges.left.b.y }, rows: 3, residual: 0.4 };
    const est = estimateFacePose(landmarks, K, undefined, edges);
    expect(est.eyes[1].rejected).toBe(true);
    expect(est.eyes[0].rejected).toBeUndefined();
    expect(est.irisScale).toBeCloseTo(1, 3);
  });

  it('when the two eyes disagree, believes a grey-only fallback fit only beside an agreeing other eye, whatever its rows', () => {
    const R = mulMat3(rodrigues({ x: 0, y: -0.15, z: 0 }), FRONTAL);
    const t = { x: 0, y: 0, z: 450 };
    const landmarks = render(R, t, 1);
    const edges = trueEdges(R, t, 1, 12);
    // The right eye's colour-checked fit failed and its fit on grey alone caught the lid's skin beside the
    // iris: 20 % wide, on more rows than the left eye's colour-checked fit.
    const wide = { ...widened(edges.right, 1.2), rows: 4, residual: 0.2, greyFallback: true };
    const est = estimateFacePose(landmarks, K, undefined, { right: wide, left: { ...edges.left, rows: 3, residual: 0.26 } });
    expect(est.eyes[0].rejected).toBe(true);
    expect(est.eyes[1].rejected).toBeUndefined();
    expect(est.irisScale).toBeCloseTo(1, 3);
    // Neither a fallback: the rows decide, as before.
    const rows = estimateFacePose(landmarks, K, undefined, { right: { ...wide, greyFallback: false }, left: { ...edges.left, rows: 3, residual: 0.26 } });
    expect(rows.eyes[1].rejected).toBe(true);
    // Both fallbacks: neither is believed (the frame reads the landmarks; FaceStateBuilder adds no sample).
    const both = estimateFacePose(landmarks, K, undefined, { right: wide, left: { ...edges.left, rows: 3, residual: 0.26, greyFallback: true } });
    expect(both.eyes.every((e) => e.rejected && e.source === 'landmarks')).toBe(true);
    expect(both.irisSource).toBe('landmarks');
    expect(both.irisScale).toBeCloseTo(estimateFacePose(landmarks, K).irisScale, 6);
    // Two fallbacks that agree in good light: both may have taken lid skin (a smile narrows both eyes), so
    // neither is believed.
    const agree = estimateFacePose(landmarks, K, undefined, { right: { ...edges.right, greyFallback: true }, left: { ...edges.left, greyFallback: true } });
    expect(agree.eyes.every((e) => e.rejected && e.source === 'landmarks')).toBe(true);
    // On a dim frame the colour test fails on noise: two agreeing fallbacks are believed there, not one beside
    // a good-light fallback.
    const dim = { greyFallback: true, colourNoiseBound: true };
    const agreeDim = estimateFacePose(landmarks, K, undefined, { right: { ...edges.right, ...dim }, left: { ...edges.left, ...dim } });
    expect(agreeDim.eyes.every((e) => e.source === 'edges' && !e.rejected)).toBe(true);
    expect(agreeDim.irisScale).toBeCloseTo(1, 3);
    const mixed = estimateFacePose(landmarks, K, undefined, { right: { ...edges.right, ...dim }, left: { ...edges.left, greyFallback: true } });
    expect(mixed.irisSource).toBe('landmarks');
    // Disagreeing dim fallbacks are dropped all the same.
    const wideDim = estimateFacePose(landmarks, K, undefined, { right: { ...wide, ...dim }, left: { ...edges.left, ...dim } });
    expect(wideDim.irisSource).toBe('landmarks');
    // A fallback alone (the other eye not fitted) has nothing to agree with: not believed.
    const alone = estimateFacePose(landmarks, K, undefined, { right: wide, left: null });
    expect(alone.eyes[0].rejected).toBe(true);
    expect(alone.irisSource).toBe('landmarks');
    // A colour-checked fit alone is, as before.
    const checkedAlone = estimateFacePose(landmarks, K, undefined, { right: edges.right, left: null });
    expect(checkedAlone.irisSource).toBe('edges');
    expect(checkedAlone.irisScale).toBeCloseTo(1, 3);
  });

  it('keeps and averages both eyes when they differ by less than 15 % (pose error on a turned face)', () => {
    const R = mulMat3(rodrigues({ x: 0, y: -0.15, z: 0 }), FRONTAL);
    const t = { x: 0, y: 0, z: 450 };
    const edges = trueEdges(R, t, 1, 12);
    const est = estimateFacePose(render(R, t, 1), K, undefined, { right: widened(edges.right, 0.95), left: widened(edges.left, 1.05) });
    expect(est.eyes.every((e) => e.source === 'edges' && !e.rejected)).toBe(true);
    expect(est.irisScale).toBeCloseTo(1, 2);
  });

  it('FaceStateBuilder: the image-edge median replaces the landmark median and the scale follows it', () => {
    const R = mulMat3(rodrigues({ x: 0.05, y: 0.2, z: 0 }), FRONTAL);
    const t = { x: 10, y: 5, z: 500 };
    const scale = 1.04;
    // Landmarks whose horizontal iris pair reads 8 % wide (as MediaPipe's does on some faces).
    const landmarks = render(R, t, scale).map((p) => ({ ...p }));
    for (const [c, ids] of [[FACE.rightIrisCentre, [469, 471]], [FACE.leftIrisCentre, [474, 476]]] as const) {
      for (const id of ids) landmarks[id] = { x: landmarks[c]!.x + 1.08 * (landmarks[id]!.x - landmarks[c]!.x), y: landmarks[c]!.y + 1.08 * (landmarks[id]!.y - landmarks[c]!.y) };
    }
    const e = trueEdges(R, t, scale, 11.7);
    const fit = edgeFit;
    const builder = new FaceStateBuilder();
    builder.build(landmarks, K, 0, 11.7);
    expect(builder.irisSource).toBe('landmarks');
    let state = builder.build(landmarks, K, 33, 11.7, { right: fit(e.right), left: fit(e.left) });
    // Two image-fitted eyes are not yet enough (MIN_EDGE_SAMPLES = 3): the landmark median still rules, 8 % off.
    expect(builder.irisSource).toBe('landmarks');
    expect(Math.abs(state.modelScale / scale - 1)).toBeGreaterThan(0.05);
    for (let i = 2; i < 8; i++) state = builder.build(landmarks, K, i * 33, 11.7, { right: fit(e.right), left: { ...fit(e.left), ok: false } });
    expect(builder.irisSource).toBe('edges');
    // The edges (11.7 mm on a face 1.04 times canonical) win over the 8 %-wide landmarks: the face scale is 1.04.
    expect(state.modelScale).toBeCloseTo(scale, 3);
    // The PD between the edge-fitted iris centres: the canonical 63.6 mm times the face scale.
    const pd = Math.hypot(state.irisLeft.x - state.irisRight.x, state.irisLeft.y - state.irisRight.y, state.irisLeft.z - state.irisRight.z);
    const m = canonicalFace();
    const canonicalPd = Math.hypot(m[FACE.leftIrisCentre]!.x - m[FACE.rightIrisCentre]!.x, m[FACE.leftIrisCentre]!.y - m[FACE.rightIrisCentre]!.y, m[FACE.leftIrisCentre]!.z - m[FACE.rightIrisCentre]!.z);
    expect(pd).toBeCloseTo(canonicalPd * scale, 0);
    expect(builder.scaleSamples).toBe(2 + 6);
  });
});

describe('both eyes of a frame are one measure', () => {
  // A pose whose depth is wrong between the eyes (a flat photo read as barely turned) makes one iris read
  // 5 % large and the other 5 % small; frames where the large one is refused must not tip the median.
  const R = mulMat3(rodrigues({ x: 0, y: 0.1, z: 0 }), FRONTAL);
  const t = { x: 0, y: 0, z: 450 };
  const scale = 1.02;
  const e = trueEdges(R, t, scale, 11.7);
  const widen = (p: IrisEdgePoints, k: number): IrisEdgeFit => edgeFit(widened(p, k));
  const both = { right: widen(e.right, 1.05), left: widen(e.left, 0.95) };
  const leftOnly = { right: { ...widen(e.right, 1.05), ok: false }, left: widen(e.left, 0.95) };
  const landmarks = render(R, t, scale);

  it('the mean of both eyes rules once 3 frames had both: single-eye frames no longer count', () => {
    const builder = new FaceStateBuilder();
    let state = builder.build(landmarks, K, 0, 11.7, both);
    for (let i = 1; i < 8; i++) state = builder.build(landmarks, K, i * 33, 11.7, i < 3 ? both : leftOnly);
    expect(builder.scaleFromPairs).toBe(true);
    expect(builder.scaleSamples).toBe(6);
    // 1 / mean(1.05, 0.95) in scale terms: the two eyes' errors cancel to within 0.3 %.
    expect(Math.abs(state.modelScale / scale - 1)).toBeLessThan(0.003);
  });

  it('with fewer than 3 such frames the single eyes\' median stands in (and carries that eye\'s error)', () => {
    const builder = new FaceStateBuilder();
    let state = builder.build(landmarks, K, 0, 11.7, both);
    for (let i = 1; i < 8; i++) state = builder.build(landmarks, K, i * 33, 11.7, leftOnly);
    expect(builder.scaleFromPairs).toBe(false);
    expect(builder.irisSource).toBe('edges');
    // Seven small left irises against one large right one: the median sits on the left eye, 5 % large.
    expect(state.modelScale / scale).toBeGreaterThan(1.04);
  });
});

describe('a turned head does not move the face scale measured frontally', () => {
  const t = { x: 10, y: 5, z: 500 };
  const scale = 1.03;
  const fit = edgeFit;
  const poseAt = (yawDeg: number) => mulMat3(rodrigues({ x: 0, y: (yawDeg * Math.PI) / 180, z: 0 }), FRONTAL);
  /** Edges of irises that look at the camera (the shopper watches the screen): each limbus faces the camera, not the face's front. */
  const gazeEdges = (rotation: number[]): { right: IrisEdgeFit; left: IrisEdgeFit } => {
    const m = canonicalFace();
    const eye = (id: number): IrisEdgeFit => {
      const c0 = applyMat3(rotation, { x: m[id]!.x * scale, y: m[id]!.y * scale, z: m[id]!.z * scale });
      const c = { x: c0.x + t.x, y: c0.y + t.y, z: c0.z + t.z };
      // Across the line of sight, in the horizontal plane: (0, 1, 0) x c, normalised.
      const n = Math.hypot(c.z, c.x);
      const h = { x: c.z / n, y: 0, z: -c.x / n };
      const end = (s: number) => projectPoint(K, { x: c.x + s * h.x, y: c.y, z: c.z + s * h.z });
      return fit({ a: end(-11.7 / 2), b: end(11.7 / 2) });
    };
    return { right: eye(FACE.rightIrisCentre), left: eye(FACE.leftIrisCentre) };
  };
  const frame = (builder: FaceStateBuilder, yawDeg: number, i: number) => {
    const R = poseAt(yawDeg);
    return builder.build(render(R, t, scale), K, i * 33, 11.7, gazeEdges(R));
  };

  it('headYawDeg reads the yaw of a camera-frame face rotation', () => {
    expect(headYawDeg(FRONTAL)).toBeCloseTo(0, 9);
    expect(Math.abs(headYawDeg(poseAt(30)))).toBeCloseTo(30, 6);
    expect(headYawDeg(poseAt(30))).toBeCloseTo(-headYawDeg(poseAt(-30)), 6);
  });

  it('frontal frames first: turning to 35 degrees while looking at the screen keeps the scale', () => {
    const builder = new FaceStateBuilder();
    let state = frame(builder, 0, 0);
    for (let i = 1; i < 5; i++) state = frame(builder, i % 2 ? 4 : -4, i);
    const frontal = state.modelScale;
    expect(frontal).toBeCloseTo(scale, 2);
    // 90 turned frames, more than the median's window: the irises read 1 / cos(35 deg) large against the model.
    for (let i = 5; i < 95; i++) state = frame(builder, 35, i);
    expect(builder.scaleFromFrontal).toBe(true);
    expect(state.modelScale).toBeCloseTo(frontal, 6);
    // The metric pose follows: the depth stays that of a 1.03 face at 50 cm (the turned head's centre moved).
    expect(Math.abs(state.irisRight.z - t.z) / t.z).toBeLessThan(0.06);
  });

  it('a still of a head turned 25 degrees has no frontal frame: its own frames give the scale, with the gaze bias', () => {
    const builder = new FaceStateBuilder();
    let state = frame(builder, 25, 0);
    for (let i = 1; i < 15; i++) state = frame(builder, 25, i);
    expect(builder.scaleFromFrontal).toBe(false);
    expect(builder.scaleFromPrior).toBe(false);
    // 1 / cos(25 deg) = 1.10: the face reads about 0.91 times its size (what the gate keeps out of a live session).
    expect(state.modelScale / scale).toBeGreaterThan(0.88);
    expect(state.modelScale / scale).toBeLessThan(0.94);
  });

  it(`past ${IRIS_RULER_MAX_YAW_DEG} degrees the iris is no ruler: a still turned 40 degrees has an average adult's face scale`, () => {
    const builder = new FaceStateBuilder();
    let state = frame(builder, 40, 0);
    for (let i = 1; i < 15; i++) state = frame(builder, 40, i);
    // Measured, it would read 1 / cos(40 deg) = 1.31 large (0.77 of its size); the prior is 11.7 / 12.
    expect(builder.scaleFromPrior).toBe(true);
    expect(state.modelScale).toBeCloseTo(PRIOR_FACE_SCALE, 9);
    // The first frame within the limit measures it.
    state = frame(builder, 10, 15);
    expect(builder.scaleFromPrior).toBe(false);
    expect(Math.abs(state.modelScale / scale - 1)).toBeLessThan(0.03);
  });

  it(`frames within ${FRONTAL_YAW_DEG} degrees count as frontal; the turned frames count until 3 frontal ones are in`, () => {
    const builder = new FaceStateBuilder();
    for (let i = 0; i < 10; i++) frame(builder, 25, i);
    const turned = builder.build(render(poseAt(25), t, scale), K, 330, 11.7, gazeEdges(poseAt(25))).modelScale;
    frame(builder, 12, 11);
    frame(builder, -12, 12);
    expect(builder.scaleFromFrontal).toBe(false);
    const state = frame(builder, 10, 13);
    expect(builder.scaleFromFrontal).toBe(true);
    expect(builder.scaleSamples).toBe(6);
    // Looking at the camera from 10-12 degrees reads the iris 1.5-2.2 % large: the scale is within 3 % of the truth, the turned one was 9 % off.
    expect(Math.abs(state.modelScale / scale - 1)).toBeLessThan(0.03);
    expect(Math.abs(turned / scale - 1)).toBeGreaterThan(0.07);
  });
});

describe('OneEuroFilter', () => {
  it('removes jitter at rest and follows a step', () => {
    const f = new OneEuroFilter({ minCutoff: 1, beta: 0.05 });
    let out = 0;
    for (let i = 0; i < 60; i++) out = f.filter([100 + (i % 2 ? 1 : -1)], i * 33)[0]!;
    expect(Math.abs(out - 100)).toBeLessThan(0.5);
    for (let i = 60; i < 120; i++) out = f.filter([200], i * 33)[0]!;
    expect(Math.abs(out - 200)).toBeLessThan(1);
  });
});
