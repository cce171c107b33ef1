// Card-tilt calibration (Zhang's method on the four corners of an ID-1 card) on synthetic views. Ground
// truth: the K, poses and card geometry the test itself projects through (its own pinhole and rotation code
// below, not the solver's), with seeded Gaussian corner noise.
import { describe, expect, it } from '@jest/globals';
import { calibrateFromCardViews, cardTilt, type CardCalibrationView } from '../../src/calibration/card-calibration.js';
import { TryOnError } from '../../src/core/errors.js';
import { mulMat3 } from '../../src/math/rotation.js';
import type { CameraMatrix } from '../../src/math/types.js';
import { gaussian, mulberry32 } from '../synthetic/random.js';

const CARD_W = 85.6;
const CARD_H = 53.98;

/** The project's seeded generator (mulberry32) and a Gaussian drawn from it. */
function rng(seed: number) {
  const u = mulberry32(seed);
  return { u, g: () => gaussian(u) };
}

/** Rotation by `angle` (rad) about the unit axis (x, y, z), row-major. */
function axisAngle(x: number, y: number, z: number, angle: number): number[] {
  const c = Math.cos(angle), s = Math.sin(angle), C = 1 - c;
  return [
    c + x * x * C, x * y * C - z * s, x * z * C + y * s,
    y * x * C + z * s, c + y * y * C, y * z * C - x * s,
    z * x * C - y * s, z * y * C + x * s, c + z * z * C,
  ];
}

interface Scene {
  K: CameraMatrix;
  W: number;
  H: number;
  views: CardCalibrationView[];
  depths: number[];
}

/**
 * `count` views of the card at 200-350 mm, tilted `tiltMin`-`tiltMax` degrees in directions spread around
 * the circle, with up to +/- 12 degrees of roll and the principal point up to 1 % of the width off centre.
 */
function scene(seed: number, fovDeg: number, count: number, noisePx: number, o: { W?: number; H?: number; tiltMin?: number; tiltMax?: number; roll?: number; k1?: number; spread?: number } = {}): Scene {
  const W = o.W ?? 1280, H = o.H ?? 720;
  const { u, g } = rng(seed);
  const f = W / 2 / Math.tan((fovDeg * Math.PI) / 360);
  const K = { fx: f, fy: f, cx: (W - 1) / 2 + (u() - 0.5) * 0.02 * W, cy: (H - 1) / 2 + (u() - 0.5) * 0.02 * W };
  const views: CardCalibrationView[] = [];
  const depths: number[] = [];
  const tMin = o.tiltMin ?? 15, tMax = o.tiltMax ?? 40;
  for (let i = 0; i < count; i++) {
    const phi = (2 * Math.PI * i) / count + (u() - 0.5) * 0.6;
    const tilt = ((tMin + (tMax - tMin) * u()) * Math.PI) / 180;
    const roll = o.roll ?? ((u() - 0.5) * 24 * Math.PI) / 180;
    const R = mulMat3(axisAngle(-Math.sin(phi), Math.cos(phi), 0, tilt), axisAngle(0, 0, 1, roll));
    const z = 200 + 150 * u();
    const sp = o.spread ?? 1;
    const t = [(u() - 0.5) * 0.3 * sp * z, (u() - 0.5) * 0.2 * sp * z, z];
    const model = [[-CARD_W / 2, -CARD_H / 2], [CARD_W / 2, -CARD_H / 2], [CARD_W / 2, CARD_H / 2], [-CARD_W / 2, CARD_H / 2]];
    const img = model.map(([X, Y]) => {
      const P = [0, 1, 2].map((r) => R[r * 3]! * X! + R[r * 3 + 1]! * Y! + t[r]!);
      const x = P[0]! / P[2]!, y = P[1]! / P[2]!;
      const d = 1 + (o.k1 ?? 0) * (x * x + y * y);
      return { x: K.fx * x * d + K.cx + noisePx * g(), y: K.fy * y * d + K.cy + noisePx * g() };
    });
    // The detector reports corners by their place in the image: TL, TR, BR, BL.
    const byY = [...img].sort((a, b) => a.y - b.y);
    const top = byY.slice(0, 2).sort((a, b) => a.x - b.x);
    const bottom = byY.slice(2).sort((a, b) => a.x - b.x);
    views.push({ corners: [top[0]!, top[1]!, bottom[1]!, bottom[0]!] });
    depths.push(z);
  }
  return { K, W, H, views, depths };
}

const median = (a: number[]) => { const s = [...a].sort((x, y) => x - y); return s[Math.floor(s.length / 2)]!; };

describe('calibrateFromCardViews', () => {
  it('recovers K, every pose and the card depths exactly from noise-free corners', () => {
    const s = scene(11, 65, 8, 0);
    const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H, principalPointSigma: Infinity });
    expect(Math.abs(r.fx - s.K.fx) / s.K.fx).toBeLessThan(1e-6);
    expect(Math.abs(r.cx - s.K.cx)).toBeLessThan(1e-3);
    expect(Math.abs(r.cy - s.K.cy)).toBeLessThan(1e-3);
    expect(r.rms).toBeLessThan(1e-6);
    r.views.forEach((v, i) => expect(Math.abs(v.depthMm - s.depths[i]!) / s.depths[i]!).toBeLessThan(1e-6));
    expect(r.method).toBe('card');
  });

  it('handles a card held upright (long side vertical)', () => {
    const s = scene(12, 60, 8, 0, { roll: Math.PI / 2 + 0.1 });
    const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H, principalPointSigma: Infinity });
    expect(Math.abs(r.fx - s.K.fx) / s.K.fx).toBeLessThan(1e-6);
  });

  it('fx within 1 % median at 55, 65 and 75 degrees (12 views, 0.3 px corner noise, 1280x720)', () => {
    const lines: string[] = [];
    const all: number[] = [];
    for (const fov of [55, 65, 75]) {
      const errs: number[] = [];
      for (let seed = 1; seed <= 20; seed++) {
        const s = scene(seed * 101 + fov, fov, 12, 0.3, { tiltMin: 20 });
        const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H });
        errs.push(Math.abs(r.fx - s.K.fx) / s.K.fx);
      }
      all.push(...errs);
      lines.push(`${fov} deg: median |fx error| ${(median(errs) * 100).toFixed(2)} %, worst ${(Math.max(...errs) * 100).toFixed(2)} %`);
      expect(median(errs)).toBeLessThan(0.01);
    }
    console.log(lines.join('\n'));
    expect(median(all)).toBeLessThan(0.008);
  });

  it('fxStd is honest: the truth within 2 sigma in at least 90 % of 120 seeded runs (0.3-0.5 px, 6-12 views, 640x480 and 1280x720)', () => {
    let inside = 0;
    const N = 120;
    const z: number[] = [];
    for (let seed = 1; seed <= N; seed++) {
      const small = seed % 2 === 0;
      const s = scene(seed * 7919, 50 + (seed % 5) * 8, 6 + (seed % 7), 0.3 + 0.2 * ((seed % 3) / 2), small ? { W: 640, H: 480 } : {});
      const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H });
      const k = Math.abs(r.fx - s.K.fx) / r.fxStd;
      z.push(k);
      if (k <= 2) inside++;
    }
    console.log(`truth within 2 sigma in ${inside} / ${N}; median |error| / sigma ${median(z).toFixed(2)}`);
    expect(inside / N).toBeGreaterThanOrEqual(0.9);
    // Not wildly pessimistic either: a Gaussian has a median |z| of 0.67.
    expect(median(z)).toBeGreaterThan(0.35);
  });

  it('gives each view its card depth within 1.5 % under 0.4 px noise', () => {
    const s = scene(5, 65, 10, 0.4);
    const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H });
    const errs = r.views.map((v, i) => Math.abs(v.depthMm - s.depths[i]!) / s.depths[i]!);
    expect(Math.max(...errs)).toBeLessThan(0.015);
  });

  it('estimates fx and fy separately and k1 when asked', () => {
    const s = scene(21, 70, 12, 0);
    const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H, estimateAspect: true, estimateDistortion: true, principalPointSigma: Infinity });
    expect(Math.abs(r.fx - s.K.fx) / s.K.fx).toBeLessThan(1e-5);
    expect(Math.abs(r.fy - s.K.fy) / s.K.fy).toBeLessThan(1e-5);
    expect(Math.abs(r.k1)).toBeLessThan(1e-5);
  });

  it('with radial distortion (k1 = -0.08): ignoring it biases fx; estimating it recovers fx within 1 % and k1, with an honest fxStd', () => {
    const ignored: number[] = [];
    const estimated: number[] = [];
    const k1s: number[] = [];
    for (let seed = 1; seed <= 20; seed++) {
      const s = scene(seed * 31, 70, 12, 0.3, { k1: -0.08, spread: 1.6, tiltMin: 20 });
      ignored.push((calibrateFromCardViews(s.views, { width: s.W, height: s.H }).fx - s.K.fx) / s.K.fx);
      const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H, estimateDistortion: true });
      estimated.push(Math.abs(r.fx - s.K.fx) / s.K.fx);
      k1s.push(r.k1);
    }
    // Honesty with k1 free: 6-12 views, 0.3-0.5 px, 56-77 degrees.
    let inside = 0;
    const N = 60;
    for (let seed = 1; seed <= N; seed++) {
      const s = scene(seed * 577, 56 + (seed % 4) * 7, 6 + (seed % 7), 0.3 + 0.1 * (seed % 3), { k1: -0.08, spread: 1.6, tiltMin: 20 });
      const r = calibrateFromCardViews(s.views, { width: s.W, height: s.H, estimateDistortion: true });
      if (Math.abs(r.fx - s.K.fx) <= 2 * r.fxStd) inside++;
    }
    console.log(`k1 -0.08: fx error ignoring k1 median ${(median(ignored) * 100).toFixed(2)} %; estimating it median |error| ${(median(estimated) * 100).toFixed(2)} %, k1 median ${median(k1s).toFixed(3)}, truth within 2 sigma ${inside} / ${N}`);
    expect(median(ignored)).toBeGreaterThan(0.01);
    expect(median(estimated)).toBeLessThan(0.01);
    expect(Math.abs(median(k1s) + 0.08)).toBeLessThan(0.02);
    expect(inside / N).toBeGreaterThanOrEqual(0.9);
  });

  it('reports the tilt of a view and its direction', () => {
    const s = scene(3, 65, 4, 0, { tiltMin: 30, tiltMax: 30, roll: 0 });
    const K = { ...s.K, width: s.W, height: s.H };
    for (const v of s.views) {
      const t = cardTilt(v.corners, K)!;
      // Tilt is measured against the line of sight, which differs from the optical axis by up to ~10 degrees here.
      expect(t.tiltDeg).toBeGreaterThan(18);
      expect(t.tiltDeg).toBeLessThan(42);
      expect(Math.hypot(t.dirX, t.dirY)).toBeCloseTo(1, 6);
    }
  });

  it('rejects views that face the camera (no tilt) as degenerate, and malformed input', () => {
    const s = scene(4, 65, 6, 0.3, { tiltMin: 0, tiltMax: 0.5 });
    expect(() => calibrateFromCardViews(s.views, { width: s.W, height: s.H })).toThrow(TryOnError);
    try {
      calibrateFromCardViews(s.views, { width: s.W, height: s.H });
    } catch (e) {
      expect((e as TryOnError).code).toBe('calibration-degenerate');
    }
    expect(() => calibrateFromCardViews(s.views.slice(0, 2), { width: s.W, height: s.H })).toThrow(/at least 3/);
    expect(() => calibrateFromCardViews([{ corners: [{ x: 1, y: 1 }] }, ...s.views], { width: s.W, height: s.H })).toThrow(/4 finite corners/);
  });
});
