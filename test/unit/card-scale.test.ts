import { describe, expect, it } from '@jest/globals';
import {
  ID1_CARD_MM,
  IRIS_CENTRE_SIGMA_REL,
  IRIS_OFFSET_MM,
  cardPoseFromCorners,
  faceScaleFromCard,
  irisFromFaceLandmarks,
} from '../../src/calibration/card-scale.js';
import { TryOnError } from '../../src/core/errors.js';
import { projectPoint } from '../../src/math/camera.js';
import { mulMat3 } from '../../src/math/rotation.js';
import type { Intrinsics, Vec2, Vec3 } from '../../src/math/types.js';

const K: Intrinsics = { fx: 600, fy: 600, cx: 320, cy: 240, width: 640, height: 480 };

type M3 = number[];
function rotXYZ(ax: number, ay: number, az: number): M3 {
  const [a, b, c] = [ax, ay, az].map((d) => (d * Math.PI) / 180) as [number, number, number];
  const Rx = [1, 0, 0, 0, Math.cos(a), -Math.sin(a), 0, Math.sin(a), Math.cos(a)];
  const Ry = [Math.cos(b), 0, Math.sin(b), 0, 1, 0, -Math.sin(b), 0, Math.cos(b)];
  const Rz = [Math.cos(c), -Math.sin(c), 0, Math.sin(c), Math.cos(c), 0, 0, 0, 1];
  return mulMat3(Rz, mulMat3(Ry, Rx));
}
const apply = (R: M3, t: Vec3, X: number, Y: number, Z = 0): Vec3 => ({
  x: R[0]! * X + R[1]! * Y + R[2]! * Z + t.x,
  y: R[3]! * X + R[4]! * Y + R[5]! * Z + t.y,
  z: R[6]! * X + R[7]! * Y + R[8]! * Z + t.z,
});

function cardCorners(R: M3, t: Vec3, k: Intrinsics = K): Vec2[] {
  const w = ID1_CARD_MM.width / 2;
  const h = ID1_CARD_MM.height / 2;
  return [
    [-w, -h],
    [w, -h],
    [w, h],
    [-w, h],
  ].map(([X, Y]) => projectPoint(k, apply(R, t, X!, Y!)));
}

/** Seeded Gaussian noise. */
function gauss(seed: number): () => number {
  let s = seed >>> 0;
  const u = (): number => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return (s + 0.5) / 4294967296;
  };
  return () => Math.sqrt(-2 * Math.log(u())) * Math.cos(2 * Math.PI * u());
}

const poses: { R: M3; t: Vec3 }[] = [
  { R: rotXYZ(0, 0, 0), t: { x: 0, y: -60, z: 450 } },
  { R: rotXYZ(20, 0, 0), t: { x: 10, y: -40, z: 350 } },
  { R: rotXYZ(-15, 25, 5), t: { x: -30, y: -80, z: 600 } },
  { R: rotXYZ(10, -30, -8), t: { x: 40, y: 0, z: 500 } },
];

describe('cardPoseFromCorners', () => {
  it('recovers the exact pose from exact corners', () => {
    for (const { R, t } of poses) {
      const pose = cardPoseFromCorners(cardCorners(R, t), K);
      expect(pose.reprojectionErrorPx).toBeLessThan(1e-6);
      expect(pose.translation.x).toBeCloseTo(t.x, 5);
      expect(pose.translation.y).toBeCloseTo(t.y, 5);
      expect(pose.translation.z).toBeCloseTo(t.z, 5);
      for (let i = 0; i < 9; i++) expect(pose.rotation[i]).toBeCloseTo(R[i]!, 7);
      expect(pose.depthMm).toBeCloseTo(t.z, 5);
      expect(pose.mmPerPixel).toBeCloseTo(t.z / 600, 8);
      expect(pose.landscape).toBe(true);
      expect(pose.normal.z).toBeGreaterThan(0);
    }
  });

  it('handles lens distortion', () => {
    const Kd: Intrinsics = { ...K, k1: -0.12, k2: 0.05 };
    const { R, t } = poses[2]!;
    const pose = cardPoseFromCorners(cardCorners(R, t, Kd), Kd);
    expect(pose.translation.z).toBeCloseTo(t.z, 4);
    const ignored = cardPoseFromCorners(cardCorners(R, t, Kd), K);
    expect(Math.abs(ignored.translation.z - t.z)).toBeGreaterThan(0.5);
  });

  it('finds a card held in portrait (image side 0-1 is the short side)', () => {
    const R = rotXYZ(10, 10, 90);
    const t = { x: 0, y: 0, z: 400 };
    const c = cardCorners(R, t);
    // Reorder so that corner 0 is the image top-left-most one of the rotated card.
    const pose = cardPoseFromCorners([c[3]!, c[0]!, c[1]!, c[2]!], K);
    expect(pose.landscape).toBe(false);
    expect(pose.depthMm).toBeCloseTo(400, 4);
  });

  it('noisy corners: errors stay within bounds and match the predicted sigma', () => {
    const sigma = 0.5;
    const rnd = gauss(42);
    for (const { R, t } of poses) {
      const errs: number[] = [];
      let predicted = 0;
      for (let k = 0; k < 120; k++) {
        const c = cardCorners(R, t).map((p) => ({ x: p.x + sigma * rnd(), y: p.y + sigma * rnd() }));
        const pose = cardPoseFromCorners(c, K, { cornerSigmaPx: sigma });
        errs.push(pose.depthMm - t.z);
        predicted = pose.sigma.depthMm;
      }
      const rms = Math.sqrt(errs.reduce((a, e) => a + e * e, 0) / errs.length);
      // 0.5 px on an 85 px wide card at 60 cm is ~0.5 % of depth; bound at 1 % rms, 3 % worst case.
      expect(rms / t.z).toBeLessThan(0.01);
      expect(Math.max(...errs.map(Math.abs)) / t.z).toBeLessThan(0.03);
      // First-order prediction within a factor 1.5 of the Monte-Carlo rms.
      expect(predicted / rms).toBeGreaterThan(1 / 1.5);
      expect(predicted / rms).toBeLessThan(1.5);
    }
  });

  it('rejects bad input', () => {
    expect(() => cardPoseFromCorners([{ x: 0, y: 0 }], K)).toThrow(TryOnError);
    const bowtie = [
      { x: 100, y: 100 },
      { x: 200, y: 200 },
      { x: 200, y: 100 },
      { x: 100, y: 200 },
    ];
    try {
      cardPoseFromCorners(bowtie, K);
      throw new Error('no throw');
    } catch (e) {
      expect((e as TryOnError).code).toBe('scale-failed');
    }
    expect(() => cardPoseFromCorners(cardCorners(poses[0]!.R, poses[0]!.t), { ...K, fx: 0 })).toThrow(TryOnError);
  });
});

describe('faceScaleFromCard', () => {
  /** Eyes of a head that carries the card: iris centres IRIS_OFFSET_MM behind the card, 44 mm below its centre. */
  function scene(R: M3, t: Vec3, pd: number, irisMm: number, eyeOffsetMm = IRIS_OFFSET_MM) {
    const eye = (sx: number): Vec2[] => {
      const c = [sx * (pd / 2), 44];
      return [
        [0, 0],
        [irisMm / 2, 0],
        [0, -irisMm / 2],
        [-irisMm / 2, 0],
        [0, irisMm / 2],
      ].map(([dx, dy]) => projectPoint(K, apply(R, t, c[0]! + dx!, c[1]! + dy!, eyeOffsetMm)));
    };
    return { corners: cardCorners(R, t), iris: [eye(-1), eye(1)] as [Vec2[], Vec2[]] };
  }

  it('measures iris diameter and PD exactly on an exact scene', () => {
    for (const { R, t } of poses) {
      const s = scene(R, t, 62, 11.7);
      const pose = cardPoseFromCorners(s.corners, K);
      const f = faceScaleFromCard(pose, K, s.iris, { convergenceCorrection: false });
      expect(f.irisDiameterMm).toBeCloseTo(11.7, 6);
      expect(f.nearPupillaryDistanceMm).toBeCloseTo(62, 6);
      expect(f.pupillaryDistanceMm).toBeCloseTo(62, 6);
      expect(f.plausible).toBe(true);
      expect(f.cardDistanceMm).toBeCloseTo(Math.hypot(t.x, t.y, t.z), 4);
    }
  });

  it('corrects PD for convergence on the camera', () => {
    const { R, t } = poses[0]!;
    const s = scene(R, t, 62, 11.7);
    const f = faceScaleFromCard(cardPoseFromCorners(s.corners, K), K, { right: s.iris[0], left: s.iris[1] });
    expect(f.nearPupillaryDistanceMm).toBeCloseTo(62, 6);
    // About 2 % wider at ~47 cm.
    expect(f.pupillaryDistanceMm / 62 - 1).toBeGreaterThan(0.015);
    expect(f.pupillaryDistanceMm / 62 - 1).toBeLessThan(0.03);
  });

  it('an offset error of 5 mm costs about 1 % at 50 cm, and the estimate says so', () => {
    const { R, t } = poses[3]!;
    const s = scene(R, t, 62, 11.7, IRIS_OFFSET_MM + 5);
    const f = faceScaleFromCard(cardPoseFromCorners(s.corners, K), K, s.iris, { convergenceCorrection: false });
    const rel = f.irisDiameterMm / 11.7 - 1;
    expect(Math.abs(rel)).toBeGreaterThan(0.005);
    expect(Math.abs(rel)).toBeLessThan(0.015);
    expect(f.expectedError.scaleRel).toBeGreaterThan(0.008);
    expect(f.expectedError.irisDiameterMm).toBeGreaterThan(Math.abs(f.irisDiameterMm - 11.7) * 0.5);
  });

  it('noisy corners and landmarks stay within the expected error', () => {
    const rnd = gauss(7);
    const { R, t } = poses[1]!;
    const errs: number[] = [];
    let expected = 0;
    for (let k = 0; k < 200; k++) {
      const s = scene(R, t, 62, 11.7);
      const jitter = (p: Vec2): Vec2 => ({ x: p.x + 0.5 * rnd(), y: p.y + 0.5 * rnd() });
      const pose = cardPoseFromCorners(s.corners.map(jitter), K);
      const f = faceScaleFromCard(pose, K, [s.iris[0].map(jitter), s.iris[1].map(jitter)], {
        irisOffsetSigmaMm: 0,
        convergenceCorrection: false,
      });
      errs.push(f.irisDiameterMm - 11.7);
      expected = f.expectedError.irisDiameterMm;
    }
    const rms = Math.sqrt(errs.reduce((a, e) => a + e * e, 0) / errs.length);
    expect(rms).toBeLessThan(expected * 1.5);
    expect(rms).toBeGreaterThan(expected / 1.5);
  });

  it("the PD's expected error includes the tracker's iris-centre error, which grows with the iris in pixels", () => {
    const { R, t } = poses[1]!;
    const s = scene(R, t, 62, 11.7);
    const pose = cardPoseFromCorners(s.corners, K);
    const opts = { irisOffsetSigmaMm: 0, convergenceCorrection: false } as const;
    const without = faceScaleFromCard(pose, K, s.iris, { ...opts, irisCentreSigmaRel: 0 });
    const withDefault = faceScaleFromCard(pose, K, s.iris, opts);
    expect(IRIS_CENTRE_SIGMA_REL).toBeGreaterThan(0);
    // Expected: sqrt 2 * hypot(0.5 px, 0.06 * iris px) / PD px, with the card's depth error in quadrature.
    const irisPx = withDefault.irisDiameterMm / withDefault.mmPerPixelAtIris;
    const pdPx = withDefault.nearPupillaryDistanceMm / withDefault.mmPerPixelAtIris;
    const centreRel = (Math.SQRT2 * Math.hypot(0.5, IRIS_CENTRE_SIGMA_REL * irisPx)) / pdPx;
    const rel = withDefault.expectedError.nearPupillaryDistanceMm / withDefault.nearPupillaryDistanceMm;
    expect(rel).toBeCloseTo(Math.hypot(withDefault.expectedError.scaleRel, centreRel), 6);
    expect(withDefault.expectedError.pupillaryDistanceMm).toBeGreaterThan(without.expectedError.pupillaryDistanceMm * 1.2);
    // Iris centres displaced by 1.5 sigma of that error (both eyes, opposite ways): the stated error covers it.
    const shift = 1.5 * IRIS_CENTRE_SIGMA_REL * irisPx;
    const moved = [s.iris[0].map((p, i) => (i === 0 ? { x: p.x - shift, y: p.y } : p)), s.iris[1].map((p, i) => (i === 0 ? { x: p.x + shift, y: p.y } : p))] as [Vec2[], Vec2[]];
    const off = faceScaleFromCard(pose, K, moved, opts);
    const err = Math.abs(off.nearPupillaryDistanceMm - 62);
    expect(err).toBeGreaterThan(without.expectedError.nearPupillaryDistanceMm * 2);
    expect(err).toBeLessThan(2.5 * off.expectedError.nearPupillaryDistanceMm);
  });

  it('reads iris points from FaceLandmarker output', () => {
    const lms = Array.from({ length: 478 }, (_, i) => ({ x: i / 1000, y: 0.5 }));
    const [r, l] = irisFromFaceLandmarks(lms, 1000, 100);
    // MediaPipe measures from the image's edge: x * width = u + 0.5 (pixel centres at integers)
    expect(r[0]!.x).toBeCloseTo(467.5, 9);
    expect(r[0]!.y).toBeCloseTo(49.5, 9);
    expect(l[4]!.x).toBeCloseTo(476.5, 9);
    expect(() => irisFromFaceLandmarks(lms.slice(0, 468), 1, 1)).toThrow(TryOnError);
  });
});
