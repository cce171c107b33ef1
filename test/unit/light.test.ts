import { describe, expect, it } from '@jest/globals';
import {
  LIGHT_DEFAULTS,
  applyGain,
  isDim,
  lightGain,
  meanLuma,
  normalizeLight,
  normalizedLightCopy,
  type ImageLike,
} from '../../src/tracking/light.js';

function solid(width: number, height: number, r: number, g: number, b: number, a = 255): ImageLike {
  const data = new Uint8ClampedArray(width * height * 4);
  for (let i = 0; i < data.length; i += 4) {
    data[i] = r;
    data[i + 1] = g;
    data[i + 2] = b;
    data[i + 3] = a;
  }
  return { data, width, height };
}

/** Deterministic pseudo-random image (LCG) with values in [lo, hi]. */
function noise(width: number, height: number, lo: number, hi: number, seed = 1): ImageLike {
  const data = new Uint8ClampedArray(width * height * 4);
  let s = seed >>> 0;
  for (let i = 0; i < data.length; i++) {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    data[i] = (i & 3) === 3 ? 255 : lo + (s % (hi - lo + 1));
  }
  return { data, width, height };
}

describe('meanLuma', () => {
  it('uses Rec. 601 weights', () => {
    expect(meanLuma(solid(4, 3, 255, 0, 0))).toBeCloseTo(0.299 * 255, 0);
    expect(meanLuma(solid(4, 3, 0, 255, 0))).toBeCloseTo(0.587 * 255, 0);
    expect(meanLuma(solid(4, 3, 0, 0, 255))).toBeCloseTo(0.114 * 255, 0);
    expect(meanLuma(solid(4, 3, 200, 200, 200))).toBeCloseTo(200, 6);
  });

  it('ignores alpha', () => {
    expect(meanLuma(solid(2, 2, 50, 50, 50, 0))).toBeCloseTo(50, 6);
  });

  it('matches a float reference on a random image, and subsampling stays close', () => {
    const img = noise(64, 48, 0, 255, 7);
    let ref = 0;
    for (let i = 0; i < img.data.length; i += 4) {
      ref += 0.299 * img.data[i]! + 0.587 * img.data[i + 1]! + 0.114 * img.data[i + 2]!;
    }
    ref /= 64 * 48;
    expect(Math.abs(meanLuma(img) - ref)).toBeLessThan(0.1);
    expect(Math.abs(meanLuma(img, 2) - ref)).toBeLessThan(3);
  });

  it('rejects non-images', () => {
    expect(() => meanLuma({ data: new Uint8ClampedArray(3), width: 1, height: 1 })).toThrow(TypeError);
  });
});

describe('isDim and lightGain', () => {
  it('compares with the documented threshold', () => {
    expect(isDim(solid(2, 2, 39, 39, 39))).toBe(true);
    expect(isDim(solid(2, 2, 41, 41, 41))).toBe(false);
    expect(isDim(solid(2, 2, 100, 100, 100), 120)).toBe(true);
    expect(LIGHT_DEFAULTS.dimThreshold).toBe(40);
  });

  it('gain = target / mean, capped', () => {
    expect(lightGain(64)).toBeCloseTo(2, 12);
    expect(lightGain(32, { target: 100 })).toBeCloseTo(3.125, 12);
    expect(lightGain(1)).toBe(LIGHT_DEFAULTS.maxGain);
    expect(lightGain(0)).toBe(LIGHT_DEFAULTS.maxGain);
  });
});

describe('normalizeLight', () => {
  it('brings a dim frame to the target mean, per channel, in place', () => {
    const img = solid(8, 8, 30, 25, 20);
    const m = meanLuma(img);
    const res = normalizeLight(img);
    expect(res.applied).toBe(true);
    expect(res.meanBefore).toBeCloseTo(m, 9);
    expect(res.gain).toBeCloseTo(128 / m, 9);
    expect(img.data[0]).toBe(Math.round(30 * res.gain));
    expect(img.data[1]).toBe(Math.round(25 * res.gain));
    expect(img.data[2]).toBe(Math.round(20 * res.gain));
    expect(img.data[3]).toBe(255);
    expect(Math.abs(meanLuma(img) - 128)).toBeLessThan(1);
  });

  it('leaves a bright frame bit-exact', () => {
    const img = noise(16, 16, 60, 200, 3);
    const before = img.data.slice();
    const res = normalizeLight(img);
    expect(res.applied).toBe(false);
    expect(res.gain).toBe(1);
    expect(Array.from(img.data)).toEqual(Array.from(before));
  });

  it('clamps at 255 and keeps alpha', () => {
    const img = noise(16, 16, 0, 60, 5);
    for (let i = 3; i < img.data.length; i += 4) img.data[i] = i % 251;
    const alpha = Array.from(img.data).filter((_, i) => i % 4 === 3);
    img.data[0] = 60; // brightest red
    const res = normalizeLight(img, { target: 250 });
    expect(res.applied).toBe(true);
    expect(res.gain).toBeGreaterThan(4.25);
    expect(img.data[0]).toBe(255);
    expect(Array.from(img.data).filter((_, i) => i % 4 === 3)).toEqual(alpha);
  });

  it('force normalises a bright frame (gain below 1)', () => {
    const img = solid(4, 4, 200, 200, 200);
    const res = normalizeLight(img, { force: true });
    expect(res.applied).toBe(true);
    expect(res.gain).toBeCloseTo(0.64, 9);
    expect(img.data[0]).toBe(128);
  });

  it('copying variant leaves the input untouched and gives the same pixels', () => {
    const img = noise(32, 24, 0, 50, 11);
    const before = img.data.slice();
    const copy = normalizedLightCopy(img);
    expect(Array.from(img.data)).toEqual(Array.from(before));
    const inPlace = normalizeLight(img);
    expect(copy.applied).toBe(inPlace.applied);
    expect(copy.gain).toBeCloseTo(inPlace.gain, 12);
    expect(Array.from(copy.image.data)).toEqual(Array.from(img.data));
  });

  it('applyGain checks sizes', () => {
    expect(() => applyGain(solid(2, 2, 1, 1, 1), 2, solid(3, 2, 0, 0, 0))).toThrow(RangeError);
    expect(() => applyGain(solid(2, 2, 1, 1, 1), Number.NaN)).toThrow(RangeError);
  });

  it('is fast: a 640x480 frame in a few ms', () => {
    const img = noise(640, 480, 0, 60, 13);
    normalizeLight(img.data ? { ...img, data: img.data.slice() } : img); // warm up the JIT
    const runs = 20;
    const t0 = performance.now();
    for (let k = 0; k < runs; k++) normalizeLight({ ...img, data: img.data.slice() }, { force: true });
    const ms = (performance.now() - t0) / runs;
    // Generous bound for a loaded CI machine; typical is 1-3 ms (the slice is included).
    expect(ms).toBeLessThan(25);
  });
});
