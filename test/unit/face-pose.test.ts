import { projectPoint } from '../../src/math/camera.js';
import { OneEuroFilter } from '../../src/math/one-euro.js';
import { solvePnp } from '../../src/math/pnp.js';
import { applyMat3, mulMat3, rodrigues } from '../../src/math/rotation.js';
import type { Intrinsics, Pose, Vec2 } from '../../src/math/types.js';
import { canonicalFace, FACE } from '../../src/tracking/canonical-face.js';
import { estimateFacePose, faceScaleFromIris, FaceScaleEstimator, metricPose } from '../../src/tracking/face-pose.js';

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
