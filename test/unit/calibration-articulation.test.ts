import { describe, expect, it } from '@jest/globals';
import { articulationGroups } from '../../src/calibration/articulation.js';
import { bundleAdjust, resolvePoseAmbiguities, twinPose, type BundleOptions, type BundleState } from '../../src/calibration/bundle-adjust.js';
import { applyMat3Array, rodriguesArray } from '../../src/math/rotation.js';
import { mulberry32 } from '../synthetic/random.js';
import { DEFAULT_ARTICULATION_MM, solveIntrinsics } from '../../src/calibration/solve-intrinsics.js';
import { handPoints, randomHandModel, syntheticCalibrationSet } from '../synthetic/synthetic-hands.js';

const DEG = Math.PI / 180;

describe('articulationGroups (finger-joint model)', () => {
  const shape = Float64Array.from(handPoints(randomHandModel(mulberry32(4))));
  const groups = articulationGroups(shape);

  it('covers every landmark once: palm points alone, each finger and the thumb as a chain of three', () => {
    const all = groups.flatMap((g) => g.points).sort((a, b) => a - b);
    expect(all).toEqual(Array.from({ length: 21 }, (_, i) => i));
    for (const g of groups) {
      if (g.points.length === 1) expect(g.m).toBe(0);
      else expect([g.points.length, g.m]).toEqual([3, 4]);
    }
  });

  it('spans a real finger bend: a 3 degree PIP flex of the synthetic hand is (nearly) in the basis', () => {
    const model = randomHandModel(mulberry32(4));
    // Index PIP flex: joint id 1 in handPoints' jitter numbering (10 * finger + joint).
    const bent = handPoints(model, (j) => (j === 1 ? 3 * DEG : 0));
    const g = groups.find((x) => x.points[0] === 6)!;
    const d = g.points.flatMap((p) => [0, 1, 2].map((k) => bent[p * 3 + k]! - shape[p * 3 + k]!));
    // Least squares fit of d by the basis columns.
    const m = g.m;
    const ata = new Float64Array(m * m);
    const atb = new Float64Array(m);
    for (let r = 0; r < 9; r++)
      for (let a = 0; a < m; a++) {
        atb[a]! += g.basis[r * m + a]! * d[r]!;
        for (let b = 0; b < m; b++) ata[a * m + b]! += g.basis[r * m + a]! * g.basis[r * m + b]!;
      }
    // Solve by Gauss-Jordan (4 x 4).
    const A = Array.from({ length: m }, (_, a) => [...Array.from({ length: m }, (_, b) => ata[a * m + b]!), atb[a]!]);
    for (let c = 0; c < m; c++) {
      const piv = A[c]![c]!;
      for (let k = c; k <= m; k++) A[c]![k]! /= piv;
      for (let r = 0; r < m; r++) if (r !== c) { const f = A[r]![c]!; for (let k = c; k <= m; k++) A[r]![k]! -= f * A[c]![k]!; }
    }
    const coef = A.map((row) => row[m]!);
    let res = 0;
    let norm = 0;
    for (let r = 0; r < 9; r++) {
      let fit = 0;
      for (let a = 0; a < m; a++) fit += g.basis[r * m + a]! * coef[a]!;
      res += (fit - d[r]!) ** 2;
      norm += d[r]! ** 2;
    }
    expect(Math.sqrt(norm)).toBeGreaterThan(1); // the bend moves the tip by millimetres
    expect(Math.sqrt(res / norm)).toBeLessThan(0.05);
  });

  it('moves only points distal to a joint (the PIP column leaves the PIP itself still)', () => {
    const g = groups.find((x) => x.points[0] === 10)!; // middle finger PIP, DIP, TIP
    // Column 2 = PIP flex: rows 0-2 (the PIP) are zero.
    for (let k = 0; k < 3; k++) expect(g.basis[k * g.m + 2]).toBe(0);
    expect(Math.hypot(g.basis[3 * g.m + 2]!, g.basis[4 * g.m + 2]!, g.basis[5 * g.m + 2]!)).toBeGreaterThan(0);
  });
});

describe('joint articulation model vs independent landmarks', () => {
  // Seeds 29 and 24 were the benchmark's worst sets with independent articulation (7.7 % and 6.4 %).
  it.each([29, 24])('set %i: the joint model is within 4.5 %% and beats the independent one', async (seed) => {
    const set = syntheticCalibrationSet({ seed });
    const joints = await solveIntrinsics(set.views, set.imageSize);
    const independent = await solveIntrinsics(set.views, set.imageSize, { articulationModel: 'independent' });
    const ej = Math.abs(joints.fx / set.truth.fx - 1);
    const ei = Math.abs(independent.fx / set.truth.fx - 1);
    expect(ej).toBeLessThan(0.045);
    expect(ej).toBeLessThan(ei);
  });
});

describe('planar pose ambiguity', () => {
  // A flat hand (z = 0) at 35 deg of tilt and 60 cm: both branches explain the image almost equally well
  // (weak perspective), and a view started in the wrong one stays there under LM.
  const shape = Float64Array.from(handPoints(randomHandModel(mulberry32(9), { flat: true })));
  const f = 700;
  const truePose = { r: rodriguesArray([35 * DEG, 10 * DEG, 0]).map((x, i) => x * [1, 1, 1, -1, -1, -1, -1, -1, -1][i]!), t: [20, -10, 600] as [number, number, number] };
  const state = (pose: { r: number[]; t: [number, number, number] }): BundleState => ({ fx: f, fy: f, cx: 320, cy: 240, shape: Float64Array.from(shape), poses: [pose] });
  const image = new Float64Array(42);
  for (let i = 0; i < 21; i++) {
    const p = applyMat3Array(truePose.r, shape, i * 3);
    const X = p[0] + truePose.t[0], Y = p[1] + truePose.t[1], Z = p[2] + truePose.t[2];
    image[i * 2] = (f * X) / Z + 320;
    image[i * 2 + 1] = (f * Y) / Z + 240;
  }
  const data = { image: [image], shapePrior: shape, articulation: articulationGroups(shape) };
  const o: BundleOptions = {
    pixelNoise: 0.5, shapePriorMm: 8, articulationMm: DEFAULT_ARTICULATION_MM, huber: 2.5, estimateFocal: false, shareFocal: true,
    estimatePrincipalPoint: false, estimateShape: false, maxIterations: 20,
  };

  it('twinPose reflects the hand normal about the line of sight and keeps the hand centre', () => {
    const tw = twinPose(state(truePose), truePose);
    const n = [truePose.r[2]!, truePose.r[5]!, truePose.r[8]!];
    const n2 = [tw.r[2]!, tw.r[5]!, tw.r[8]!];
    const angle = Math.acos(n[0]! * n2[0]! + n[1]! * n2[1]! + n[2]! * n2[2]!) / DEG;
    expect(angle).toBeGreaterThan(40); // about twice the tilt from the line of sight
    const c = (pose: typeof truePose) => {
      const m = [0, 0, 0];
      for (let i = 0; i < 21; i++) { const p = applyMat3Array(pose.r, shape, i * 3); for (let k = 0; k < 3; k++) m[k]! += (p[k]! + pose.t[k]!) / 21; }
      return m;
    };
    const a = c(truePose), b = c(tw);
    for (let k = 0; k < 3; k++) expect(b[k]).toBeCloseTo(a[k]!, 6);
  });

  it('resolvePoseAmbiguities brings a view started in the wrong branch back to the true pose', () => {
    const wrong = bundleAdjust(state(twinPose(state(truePose), truePose)), data, o).state;
    const before = wrong.poses[0]!;
    expect(Math.hypot(before.r[2]! - truePose.r[2]!, before.r[5]! - truePose.r[5]!, before.r[8]! - truePose.r[8]!)).toBeGreaterThan(0.3);
    const flipped = resolvePoseAmbiguities(wrong, data, o, [0]);
    expect(flipped).toBe(1);
    const after = wrong.poses[0]!;
    expect(Math.hypot(after.r[2]! - truePose.r[2]!, after.r[5]! - truePose.r[5]!, after.r[8]! - truePose.r[8]!)).toBeLessThan(0.01);
    expect(Math.hypot(after.t[0] - truePose.t[0], after.t[1] - truePose.t[1], after.t[2] - truePose.t[2])).toBeLessThan(1);
  });
});
