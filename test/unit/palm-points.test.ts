import { describe, expect, it } from '@jest/globals';
import { PALM_POINTS, withPalmPoints } from '../../src/calibration/palm-points.js';

describe('withPalmPoints', () => {
  const pts = Float64Array.from({ length: 42 }, (_, k) => (k % 2 ? 10 * (k >> 1) : (k >> 1) ** 2));

  it('appends one weighted mean of palm landmarks per palm point, after the 21 landmarks', () => {
    const out = withPalmPoints(pts, 2);
    expect(out.length).toBe((21 + PALM_POINTS.length) * 2);
    expect(Array.from(out.slice(0, 42))).toEqual(Array.from(pts));
    // The first palm point is the centre of the wrist and the four MCPs.
    const ids = [0, 5, 9, 13, 17];
    expect(out[42]).toBeCloseTo(ids.reduce((a, i) => a + pts[i * 2]!, 0) / 5, 12);
    expect(out[43]).toBeCloseTo(ids.reduce((a, i) => a + pts[i * 2 + 1]!, 0) / 5, 12);
    // Every palm point lies inside the box of the palm landmarks it is made of.
    PALM_POINTS.forEach(({ ids: use }, j) => {
      const xs = use.map((i) => pts[i * 2]!);
      expect(out[(21 + j) * 2]).toBeGreaterThanOrEqual(Math.min(...xs) - 1e-9);
      expect(out[(21 + j) * 2]).toBeLessThanOrEqual(Math.max(...xs) + 1e-9);
    });
  });

  it('works on 3D shapes and turns a palm point NaN when one of its landmarks is', () => {
    const shape = Float64Array.from({ length: 63 }, (_, k) => k);
    shape[5 * 3] = NaN;
    const out = withPalmPoints(shape, 3);
    expect(out.length).toBe((21 + PALM_POINTS.length) * 3);
    expect(Number.isNaN(out[21 * 3]!)).toBe(true); // the centre uses landmark 5
    const thumbSide = PALM_POINTS.findIndex((p) => !p.ids.includes(5));
    expect(Number.isFinite(out[(21 + thumbSide) * 3]!)).toBe(true);
  });
});
