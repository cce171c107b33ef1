import { readFileSync } from 'node:fs';
import { describe, expect, it } from '@jest/globals';
import { TryOnError } from '../../src/core/errors.js';
import { applyFocalPrior, FOCAL_PRIOR, focalPrior, LANDMARK_SHARED_BIAS, solveIntrinsics, type HandView, type IntrinsicsSolution } from '../../src/calibration/solve-intrinsics.js';
import { syntheticCalibrationSet } from '../synthetic/synthetic-hands.js';

async function rejection(p: Promise<unknown>): Promise<TryOnError> {
  try {
    await p;
  } catch (e) {
    return e as TryOnError;
  }
  throw new Error('expected a rejection');
}

describe('solveIntrinsics (bundle)', () => {
  it.each([3, 10, 12, 21])('recovers fx within a few %% on synthetic set %i', async (seed) => {
    const set = syntheticCalibrationSet({ seed });
    const r = await solveIntrinsics(set.views, set.imageSize);
    expect(r.method).toBe('bundle');
    expect(Math.abs(r.fx / set.truth.fx - 1)).toBeLessThan(0.05);
    expect(r.fy).toBeCloseTo(r.fx, 6);
    expect(r.usedViews).toBeGreaterThanOrEqual(25);
    expect(r.distortion).toEqual([0, 0, 0, 0, 0]);
    expect(Number.isFinite(r.rms)).toBe(true);
    expect(r.fxStd).toBeGreaterThan(0);
    expect(r.fxStd / r.fx).toBeLessThan(0.1);
  });

  it('fxStd decreases with more views', async () => {
    const set = syntheticCalibrationSet({ seed: 5, views: 40 });
    const few = await solveIntrinsics(set.views.slice(0, 10), set.imageSize, { estimatePrincipalPoint: false });
    const many = await solveIntrinsics(set.views, set.imageSize, { estimatePrincipalPoint: false });
    expect(many.fxStd).toBeLessThan(few.fxStd);
  });

  it('is exact on noise-free rigid data', async () => {
    const set = syntheticCalibrationSet({ seed: 2, pixelNoise: 0, worldNoiseMm: 0, articulation: 0, principalOffset: [0, 0] });
    const r = await solveIntrinsics(set.views, set.imageSize, { estimatePrincipalPoint: false });
    expect(Math.abs(r.fx / set.truth.fx - 1)).toBeLessThan(0.01);
  });

  it('rejects NaN and short views with reasons and keeps the rest', async () => {
    const set = syntheticCalibrationSet({ seed: 4 });
    const views: HandView[] = set.views.slice();
    views[2] = { ...views[2]!, landmarks: views[2]!.landmarks.slice(0, 15) };
    views[5] = { ...views[5]!, landmarks: views[5]!.landmarks.map((p, i) => (i === 8 ? { x: NaN, y: p.y } : p)) };
    views[7] = { ...views[7]!, worldLandmarks: views[7]!.worldLandmarks.slice(0, 20) };
    const r = await solveIntrinsics(views, set.imageSize);
    const byIndex = new Map(r.rejectedViews.map((v) => [v.index, v.reason]));
    expect(byIndex.get(2)).toBe('missing-landmarks');
    expect(byIndex.get(5)).toBe('non-finite-landmarks');
    expect(byIndex.get(7)).toBe('missing-landmarks');
    expect(r.usedViews).toBeLessThanOrEqual(27);
    expect(Math.abs(r.fx / set.truth.fx - 1)).toBeLessThan(0.06);
  });

  it('rejects a curled hand as not-open', async () => {
    const set = syntheticCalibrationSet({ seed: 6 });
    const views = set.views.slice();
    // Fold the fingers of view 0: tips and DIPs pulled back to their MCPs.
    const w = views[0]!.worldLandmarks.map((p) => ({ ...p }));
    for (const [mcp, pip, dip, tip] of [[5, 6, 7, 8], [9, 10, 11, 12], [13, 14, 15, 16], [17, 18, 19, 20]] as const) {
      w[dip] = { x: (w[mcp]!.x + w[pip]!.x) / 2, y: (w[mcp]!.y + w[pip]!.y) / 2, z: (w[mcp]!.z + w[pip]!.z) / 2 };
      w[tip] = { ...w[mcp]! };
    }
    views[0] = { ...views[0]!, worldLandmarks: w };
    const r = await solveIntrinsics(views, set.imageSize, { planarityThreshold: 1 });
    expect(r.rejectedViews).toContainEqual({ index: 0, reason: 'not-open' });
  });

  it('rejects 3 views as calibration-degenerate', async () => {
    const set = syntheticCalibrationSet({ seed: 7, views: 3 });
    const e = await rejection(solveIntrinsics(set.views, set.imageSize));
    expect(e).toBeInstanceOf(TryOnError);
    expect(e.code).toBe('calibration-degenerate');
    expect(e.message).toMatch(/at least 6/);
  });

  it('rejects a fronto-parallel set as calibration-degenerate', async () => {
    const set = syntheticCalibrationSet({ seed: 8, tiltDeg: 0 });
    const e = await rejection(solveIntrinsics(set.views, set.imageSize));
    expect(e.code).toBe('calibration-degenerate');
    expect(e.message).toMatch(/[Tt]ilt/);
  });

  it('sizes the rotation prior from the data: narrow for a good tracker, off for a wrong one', async () => {
    // worldRotationNoiseDeg: each frame's tracker orientation off by that angle about a random axis.
    const width = async (seed: number, rot: number, options = {}) => {
      const set = syntheticCalibrationSet({ seed, worldRotationNoiseDeg: rot });
      return (await solveIntrinsics(set.views, set.imageSize, options)).rotationPriorDeg;
    };
    for (const seed of [3, 12]) {
      const good = await width(seed, 1);
      const fair = await width(seed, 7);
      expect(good).toBeLessThan(3);
      expect(good).toBeGreaterThanOrEqual(1.5);
      expect(fair).toBeGreaterThan(good + 1);
      expect(fair).toBeLessThanOrEqual(5);
      expect(await width(seed, 25)).toBe(0); // 14 deg per axis: the prior is switched off
    }
    expect(await width(3, 1, { rotationPriorDeg: 4 })).toBe(4); // given explicitly: used as is
  });

  /**
   * RMS of (fx error) / fxStd over synthetic sets 1-14 whose landmarks `perturb` changes (given the set and
   * a seeded uniform generator): about 1 when fxStd is honest about that kind of error.
   */
  async function rmsZ(perturb: (set: ReturnType<typeof syntheticCalibrationSet>, rand: () => number) => HandView[]): Promise<number> {
    const z: number[] = [];
    for (let seed = 1; seed <= 14; seed++) {
      const set = syntheticCalibrationSet({ seed, pixelNoise: 1 });
      let state = seed * 7 + 1;
      const rand = () => ((state = (state * 16807) % 2147483647) / 2147483647);
      // The solve's own covariance, without the shared-bias floor and the focal-length prior (tested below).
      const r = await solveIntrinsics(perturb(set, rand), set.imageSize, { sharedBiasStd: 0, focalPrior: false });
      z.push((r.fx - set.truth.fx) / r.fxStd);
    }
    return Math.sqrt(z.reduce((a, b) => a + b * b, 0) / z.length);
  }

  it('fxStd holds when the tracker errs coherently within a frame (cluster-robust covariance)', async () => {
    // Each frame's landmarks get a random keystone (a projective stretch about their centroid, as a tracker
    // that misjudges the whole hand's foreshortening at once): errors correlated within the frame, and
    // along what f explains. Counting every landmark as independent evidence, the model-based fxStd is
    // then about half what it should be.
    const z = await rmsZ((set, rand) =>
      set.views.map((v) => {
        const cx = v.landmarks.reduce((a, p) => a + p.x, 0) / v.landmarks.length;
        const cy = v.landmarks.reduce((a, p) => a + p.y, 0) / v.landmarks.length;
        const size = Math.max(...v.landmarks.map((p) => Math.hypot(p.x - cx, p.y - cy)));
        const th = rand() * 2 * Math.PI;
        const k = 0.2 * (rand() - 0.5); // up to +/- 10 % at the hand's edge
        const ux = Math.cos(th), uy = Math.sin(th);
        return {
          ...v,
          landmarks: v.landmarks.map((p) => {
            const d = ((p.x - cx) * ux + (p.y - cy) * uy) / size; // -1..1 along the axis
            const w = 1 + k * d;
            return { x: cx + (p.x - cx) * w, y: cy + (p.y - cy) * w };
          }),
        };
      }),
    );
    // Measured: 0.96 (the model-based covariance alone: 2.10).
    expect(z).toBeLessThan(1.4);
  });

  it('fxStd holds when a point errs the same way across views (two-way cluster-robust covariance)', async () => {
    // Each landmark gets its own fixed error map: it shifts by up to 7.5 px with where the hand is in the
    // frame, the same way in every view (as a followed patch that drifts with the view, or a tracker's
    // per-landmark bias that follows the pose). Clustering by views alone counts the views as independent
    // evidence about that shift; clustering by views and articulation groups does not.
    const z = await rmsZ((set, rand) => {
      const { width, height } = set.imageSize;
      const maps = Array.from({ length: 21 }, () => [rand() - 0.5, rand() - 0.5, rand() - 0.5, rand() - 0.5]);
      return set.views.map((v) => {
        const u = (v.landmarks.reduce((a, p) => a + p.x, 0) / 21 - width / 2) / width;
        const w = (v.landmarks.reduce((a, p) => a + p.y, 0) / 21 - height / 2) / height;
        return { ...v, landmarks: v.landmarks.map((p, k) => ({ x: p.x + 15 * (maps[k]![0]! * u + maps[k]![1]! * w), y: p.y + 15 * (maps[k]![2]! * u + maps[k]![3]! * w) })) };
      });
    });
    // Measured: 1.28 (clustered by views only: 1.55).
    expect(z).toBeLessThan(1.4);
  });

  it('rejects a bad image size as invalid-argument', async () => {
    const e = await rejection(solveIntrinsics([], { width: 0, height: 480 }));
    expect(e.code).toBe('invalid-argument');
  });
});

describe('solveIntrinsics (planar, opencv.js in Node)', () => {
  it('runs and returns a finite result', async () => {
    const set = syntheticCalibrationSet({ seed: 3 });
    const r = await solveIntrinsics(set.views, set.imageSize, { method: 'planar' });
    expect(r.method).toBe('planar');
    for (const k of ['fx', 'fy', 'cx', 'cy', 'rms', 'fxStd'] as const) expect(Number.isFinite(r[k])).toBe(true);
    expect(r.fx).toBeGreaterThan(0);
    expect(r.distortion).toHaveLength(5);
  });

  it('uses an injected loader', async () => {
    const set = syntheticCalibrationSet({ seed: 3 });
    let called = 0;
    const { loadOpenCV } = await import('../../src/calibration/opencv.js');
    const r = await solveIntrinsics(set.views, set.imageSize, {
      method: 'planar',
      estimatePrincipalPoint: false,
      loadOpenCV: () => {
        called++;
        return loadOpenCV();
      },
    });
    expect(called).toBe(1);
    expect(r.principalPointEstimated).toBe(false);
    expect(r.cx).toBeCloseTo(set.imageSize.width / 2 - 0.5, 0);
  });
});

describe('syntheticCalibrationSet (world landmarks)', () => {
  it('gives each frame a 3-5 degree orientation error and leaves the other draws unchanged', async () => {
    const { kabsch, rotationToRodrigues } = await import('../../src/math/rotation.js');
    const a = syntheticCalibrationSet({ seed: 9 });
    const b = syntheticCalibrationSet({ seed: 9, worldRotationNoiseDeg: 0 });
    expect(a.views[3]!.landmarks).toEqual(b.views[3]!.landmarks);
    const flat = (w: readonly { x: number; y: number; z: number }[]) => Float64Array.from(w.flatMap((p) => [p.x, p.y, p.z]));
    for (let v = 0; v < a.views.length; v++) {
      const { r } = kabsch(flat(b.views[v]!.worldLandmarks), flat(a.views[v]!.worldLandmarks), 21);
      const deg = (Math.hypot(...rotationToRodrigues(r)) * 180) / Math.PI;
      expect(deg).toBeGreaterThan(2);
      expect(deg).toBeLessThan(6);
    }
  });

  it("'auto' estimates the principal point (with a prior) near the truth", async () => {
    const set = syntheticCalibrationSet({ seed: 10 });
    const r = await solveIntrinsics(set.views, set.imageSize);
    expect(r.principalPointEstimated).toBe(true);
    expect(Math.abs(r.cx - set.truth.cx)).toBeLessThan(0.04 * set.imageSize.width);
    expect(Math.abs(r.cy - set.truth.cy)).toBeLessThan(0.04 * set.imageSize.height);
  });
});

describe('solveIntrinsics on real MediaPipe output (test/fixtures/calibration-mediapipe-views.json)', () => {
  // HandLandmarker (tasks-vision 1.2.3, full model) on 24 rendered views of the rigged hand, dumped from an
  // earlier test/browser/calibration-e2e.test.js (before the hand had a forearm). Its world landmarks'
  // orientation is off by 15-22 deg per axis (systematically too little tilt): the 5 deg rotation prior must
  // be detected as wrong and dropped.
  const fixture = JSON.parse(readFileSync(new URL('../fixtures/calibration-mediapipe-views.json', import.meta.url), 'utf8')) as {
    name: string;
    K: { width: number; height: number; fx: number };
    views: { landmarks: [number, number][]; worldLandmarks: [number, number, number][] }[];
  }[];
  const toViews = (s: (typeof fixture)[number]): HandView[] =>
    s.views.map((v) => ({ landmarks: v.landmarks.map(([x, y]) => ({ x, y })), worldLandmarks: v.worldLandmarks.map(([x, y, z]) => ({ x, y, z })) }));
  it.each(fixture.filter((s) => s.name.startsWith('rigged')).map((s) => [s.name, s] as const))('%s: the rotation prior is checked against the data', async (_name, s) => {
    const size = { width: s.K.width, height: s.K.height };
    // The focal-length prior is off here: this checks the rotation prior alone (with it, the forced solve on
    // the 75 deg lens, 27 % off, is rejected as under-determined).
    const auto = await solveIntrinsics(toViews(s), size, { focalPrior: false });
    const forced = await solveIntrinsics(toViews(s), size, { rotationPriorDeg: 5, focalPrior: false });
    const errAuto = Math.abs(auto.fx / s.K.fx - 1);
    const errForced = Math.abs(forced.fx / s.K.fx - 1);
    // Measured (joint articulation model): 5.4 % +/- 3.4 % and 10.4 % +/- 4.0 %; forced prior 8.4 % and 27 %.
    // 24 views of MediaPipe's landmarks leave a 3-4 % uncertainty: the error must lie within what the
    // solver reports, and checking the prior must never make it worse. 24 views are too few for the e2e
    // bound (3 %); the e2e test uses 96.
    expect(errAuto).toBeLessThan((3 * auto.fxStd) / s.K.fx);
    expect(errAuto).toBeLessThan(errForced);
  });
});

describe('focal-length prior and honesty (FOCAL_PRIOR, LANDMARK_SHARED_BIAS)', () => {
  const size = { width: 640, height: 480 };
  const fxAt = (deg: number) => 320 / Math.tan((deg * Math.PI) / 360);
  const solution = (fx: number, rel: number): IntrinsicsSolution => ({
    fx, fy: fx, cx: 319.5, cy: 239.5, distortion: [0, 0, 0, 0, 0], rms: 1, fxStd: rel * fx, usedViews: 30, rejectedViews: [],
    method: 'bundle', principalPointEstimated: true, refinedLandmarks: 0, rotationPriorDeg: 0,
  });

  it('is flat over 50-90 deg horizontal; its uncertainty is the flat range std in ln f', () => {
    const p = focalPrior(size);
    expect(p.fxMax).toBeCloseTo(fxAt(50), 9);
    expect(p.fxMin).toBeCloseTo(fxAt(90), 9);
    expect(p.fx).toBeCloseTo(Math.sqrt(fxAt(50) * fxAt(90)), 9);
    expect(FOCAL_PRIOR.relStd).toBeCloseTo(Math.log(fxAt(50) / fxAt(90)) / Math.sqrt(12), 9);
    expect(FOCAL_PRIOR.relStd).toBeCloseTo(0.2202, 3);
  });

  it("rejects the real clip's under-determined 252 px +/- 13.8 % (103 deg) with 'Not enough tilt'", () => {
    let e: unknown = null;
    try { applyFocalPrior(solution(252, 0.138), size); } catch (err) { e = err; }
    expect(e).toBeInstanceOf(TryOnError);
    expect((e as TryOnError).code).toBe('calibration-degenerate');
    expect((e as TryOnError).message).toMatch(/^Not enough tilt.*left, right, towards and away/);
  });

  it('rejects a confident estimate no consumer camera has (110 deg at 1 %)', () => {
    expect(() => applyFocalPrior(solution(fxAt(110), 0.01), size)).toThrow(/Not enough tilt/);
  });

  it('leaves an estimate inside the range alone; fxStd includes the shared bias', () => {
    for (const deg of [52, 66, 75, 88]) {
      const r = applyFocalPrior(solution(fxAt(deg), 0.01), size);
      const dataRel = Math.hypot(0.01, LANDMARK_SHARED_BIAS);
      expect(r.fx).toBe(fxAt(deg));
      expect(r.fxData).toBe(fxAt(deg));
      expect(r.fxStd / r.fx).toBeCloseTo(dataRel, 9);
      expect(r.fxStdData! / r.fxData!).toBeCloseTo(dataRel, 9);
      expect(r.priorShare).toBe(0);
    }
    // Off: the data's solution with the floor only, also outside the range.
    const off = applyFocalPrior(solution(fxAt(110), 0.01), size, { focalPrior: false });
    expect(off.fx).toBe(fxAt(110));
    expect(off.fxStd / off.fx).toBeCloseTo(Math.hypot(0.01, LANDMARK_SHARED_BIAS), 9);
  });

  it('pulls an estimate beyond the range towards its end, not past it, with a smaller std', () => {
    const r = applyFocalPrior(solution(fxAt(95), 0.02), size);
    expect(r.fx).toBeGreaterThan(fxAt(95));
    expect(r.fx).toBeLessThan(fxAt(90));
    expect(r.fxStd / r.fx).toBeLessThan(r.fxStdData! / r.fxData!);
    expect(r.priorShare).toBeGreaterThan(0);
    expect(r.priorShare).toBeLessThan(0.2);
    // A given Gaussian prior { fx, relStd }.
    const g = applyFocalPrior(solution(500, 0.04), size, { focalPrior: { fx: 533, relStd: 0.15 } });
    expect(g.fx).toBeGreaterThan(500);
    expect(g.fx).toBeLessThan(533);
  });

  it('over synthetic runs (defaults) the truth lies within 2 sigma in >= 90 % and never outside 3 sigma', async () => {
    let inside = 0, runs = 0, worst = 0;
    for (let seed = 31; seed <= 50; seed++) {
      const set = syntheticCalibrationSet({ seed });
      try {
        const r = await solveIntrinsics(set.views, set.imageSize);
        const z = Math.abs(r.fx - set.truth.fx) / r.fxStd;
        worst = Math.max(worst, z);
        if (z <= 2) inside++;
        runs++;
      } catch (e) {
        // A rejection is honest too, but only as 'Not enough tilt' (counted as a run outside).
        expect((e as TryOnError).message).toMatch(/Not enough tilt/);
        runs++;
      }
    }
    expect(inside / runs).toBeGreaterThanOrEqual(0.9);
    expect(worst).toBeLessThan(3);
  });

  it('an under-determined synthetic run (8 views, little tilt, 3 px) is rejected or covers the truth', async () => {
    for (const seed of [2, 5, 9]) {
      const set = syntheticCalibrationSet({ seed, views: 8, pixelNoise: 3 });
      const views = set.views;
      try {
        const r = await solveIntrinsics(views, set.imageSize);
        const fov = (2 * Math.atan(set.imageSize.width / 2 / r.fx) * 180) / Math.PI;
        expect(fov).toBeGreaterThanOrEqual(FOCAL_PRIOR.plausibleHfovDeg[0]);
        expect(fov).toBeLessThanOrEqual(FOCAL_PRIOR.plausibleHfovDeg[1]);
        expect(Math.abs(r.fx - set.truth.fx) / r.fxStd).toBeLessThan(3);
      } catch (e) {
        expect((e as TryOnError).code).toBe('calibration-degenerate');
      }
    }
  });

  it("'auto' principal point dragged far off centre is replaced by the centre, and fxStd covers the change", async () => {
    // A bias common to all views that the principal point absorbs: every landmark shifted right by 12 % of
    // the width (true principal point at the centre).
    const set = syntheticCalibrationSet({ seed: 7, pixelNoise: 1, principalOffset: [0, 0] });
    const { width } = set.imageSize;
    const views = set.views.map((v) => ({ ...v, landmarks: v.landmarks.map((p) => ({ x: p.x + 0.12 * width, y: p.y })) }));
    const free = await solveIntrinsics(views, set.imageSize, { principalPointGuardSigma: Infinity, focalPrior: false, sharedBiasStd: 0 });
    expect(Math.abs(free.cx - set.truth.cx) / width).toBeGreaterThan(0.06); // the data drag it past the guard (4 x 1.5 %)
    expect(free.principalPointEstimated).toBe(true);
    const r = await solveIntrinsics(views, set.imageSize);
    expect(r.principalPointEstimated).toBe(false);
    expect(Math.abs(r.cx - (width - 1) / 2)).toBeLessThan(1e-6);
    expect(Math.abs(r.fx - set.truth.fx) / r.fxStd).toBeLessThan(3);
  });
});
