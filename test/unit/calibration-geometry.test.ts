import { describe, expect, it } from '@jest/globals';
import { fitPlane, openness, planarity } from '../../src/calibration/hand-geometry.js';
import { spdInverse, symmetricEigen } from '../../src/math/linalg.js';
import { kabsch, mulMat3, nearestRotation, rodriguesArray, rotationToRodrigues, transpose3 } from '../../src/math/rotation.js';
import { closedFormFocal, homography, poseFromHomography } from '../../src/calibration/planar.js';
import { syntheticCalibrationSet, syntheticHand } from '../synthetic/synthetic-hands.js';

describe('hand geometry', () => {
  it('planarity: flat hand ~0, curled open hand small but clearly non-zero', () => {
    const flat = syntheticHand(1, { flat: true });
    const open = syntheticHand(1);
    const fist = syntheticHand(1, { curl: 6 });
    expect(planarity(flat)).toBeLessThan(1e-9);
    expect(planarity(open)).toBeGreaterThan(0.03);
    expect(planarity(open)).toBeLessThan(0.15);
    expect(planarity(fist)).toBeGreaterThan(planarity(open));
  });

  it('openness: straight ~1, default curl open, strong curl closed', () => {
    expect(openness(syntheticHand(2, { flat: true }))).toBeGreaterThan(0.99);
    expect(openness(syntheticHand(2))).toBeGreaterThan(0.85);
    expect(openness(syntheticHand(2, { curl: 5 }))).toBeLessThan(0.7);
  });

  it('fitPlane finds the normal of a tilted plane', () => {
    const r = rodriguesArray([0.3, -0.2, 0.1]);
    const pts = syntheticHand(3, { flat: true }).map((p) => {
      const q = [r[0]! * p.x + r[1]! * p.y + r[2]! * p.z, r[3]! * p.x + r[4]! * p.y + r[5]! * p.z, r[6]! * p.x + r[7]! * p.y + r[8]! * p.z];
      return { x: q[0]!, y: q[1]!, z: q[2]! };
    });
    const pl = fitPlane(pts);
    expect(Math.abs(pl.normal[0] * r[2]! + pl.normal[1] * r[5]! + pl.normal[2] * r[8]!)).toBeCloseTo(1, 9);
    expect(pl.rms).toBeLessThan(1e-9);
  });

  it('synthetic sets are repeatable and inside the image', () => {
    const a = syntheticCalibrationSet({ seed: 9 });
    const b = syntheticCalibrationSet({ seed: 9 });
    expect(a.views[4]!.landmarks[8]).toEqual(b.views[4]!.landmarks[8]);
    expect(a.views).toHaveLength(30);
    for (const v of a.views) {
      expect(v.landmarks).toHaveLength(21);
      expect(v.worldLandmarks).toHaveLength(21);
      for (const p of v.landmarks) {
        expect(p.x).toBeGreaterThan(-10);
        expect(p.x).toBeLessThan(a.imageSize.width + 10);
      }
      // World landmarks are in metres.
      expect(Math.abs(v.worldLandmarks[12]!.y)).toBeLessThan(0.2);
    }
  });
});

describe('linalg', () => {
  it('symmetric eigen and SPD inverse', () => {
    const a = [4, 1, 0.5, 1, 3, 0.2, 0.5, 0.2, 2];
    const { values, vectors } = symmetricEigen(a, 3);
    for (let j = 0; j < 3; j++) {
      for (let i = 0; i < 3; i++) {
        let av = 0;
        for (let k = 0; k < 3; k++) av += a[i * 3 + k]! * vectors[k * 3 + j]!;
        expect(av).toBeCloseTo(values[j]! * vectors[i * 3 + j]!, 9);
      }
    }
    const inv = spdInverse(a, 3)!;
    let s = 0;
    for (let k = 0; k < 3; k++) s += a[k]! * inv[k * 3]!;
    expect(s).toBeCloseTo(1, 12);
  });

  it('Rodrigues round trip, nearest rotation and Kabsch', () => {
    const w = [0.4, -1.1, 0.7];
    const r = rodriguesArray(w);
    const back = rotationToRodrigues(r);
    back.forEach((x, i) => expect(x).toBeCloseTo(w[i]!, 9));
    const n = nearestRotation(r.map((x) => x * 2.5));
    n.forEach((x, i) => expect(x).toBeCloseTo(r[i]!, 9));
    const p = syntheticHand(4).flatMap((q) => [q.x, q.y, q.z]);
    const q: number[] = [];
    for (let i = 0; i < 21; i++) {
      const x = p[i * 3]!, y = p[i * 3 + 1]!, z = p[i * 3 + 2]!;
      q.push(r[0]! * x + r[1]! * y + r[2]! * z + 5, r[3]! * x + r[4]! * y + r[5]! * z - 2, r[6]! * x + r[7]! * y + r[8]! * z + 9);
    }
    const k = kabsch(p, q, 21);
    const d = rotationToRodrigues(mulMat3(transpose3(k.r), r));
    expect(Math.hypot(...d)).toBeLessThan(1e-8);
    expect(k.t[0]).toBeCloseTo(5, 6);
  });

  it('homography pose and the closed-form focal length on an exact planar target', () => {
    const f = 600, cx = 320, cy = 240;
    const xy = syntheticHand(5, { flat: true }).flatMap((p) => [p.x, p.y]);
    const hs: number[][] = [];
    for (const w of [[0.5, 0.1, 0.1], [-0.4, 0.3, 0], [0.1, -0.5, 0.3], [0.3, 0.4, -0.2]]) {
      const r = mulMat3(rodriguesArray(w), [1, 0, 0, 0, -1, 0, 0, 0, -1]);
      const t = [10, -20, 450];
      const img: number[] = [];
      for (let i = 0; i < 21; i++) {
        const X = r[0]! * xy[i * 2]! + r[1]! * xy[i * 2 + 1]! + t[0]!;
        const Y = r[3]! * xy[i * 2]! + r[4]! * xy[i * 2 + 1]! + t[1]!;
        const Z = r[6]! * xy[i * 2]! + r[7]! * xy[i * 2 + 1]! + t[2]!;
        img.push((f * X) / Z + cx, (f * Y) / Z + cy);
      }
      const h = homography(xy, img, 21)!;
      hs.push(h);
      const pose = poseFromHomography(h, f, f, cx, cy);
      expect(Math.hypot(...rotationToRodrigues(mulMat3(transpose3(pose.r), r)))).toBeLessThan(1e-6);
      expect(pose.t[2]).toBeCloseTo(450, 4);
    }
    expect(closedFormFocal(hs, cx, cy)).toBeCloseTo(f, 3);
  });
});
