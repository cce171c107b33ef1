/**
 * The watch's wrist model and fit advice: the ellipse's perimeter against a numerical integral, the breadth
 * recovered from silhouettes drawn at known rolls, the uncertainty against a Monte Carlo run, the prior's
 * published figures, and the strap verdicts on wrists straddling the ranges' ends.
 */
import {
  BREADTH_PER_CIRCUMFERENCE, LUG_TO_LUG_PER_DIAMETER, WRIST_POPULATION, WRIST_RATIO_SIGMA, WRIST_TAPE_SD_MM, WRIST_THICKNESS_PER_BREADTH,
  ellipsePerimeter, rollCosine, watchAdvice, wristCircumference, wristFromTape, wristFromWidth, wristPrior,
} from '../../src/items/watch/fit.js';
import type { WatchSize } from '../../src/items/watch/spec.js';

/** Perimeter of the ellipse (a, b) by the trapezoidal rule on the arc length (spectrally accurate for a periodic integrand). */
function perimeterByIntegral(a: number, b: number, n = 4096): number {
  let s = 0;
  for (let i = 0; i < n; i++) {
    const t = (2 * Math.PI * i) / n;
    s += Math.hypot(a * Math.sin(t), b * Math.cos(t));
  }
  return (s * 2 * Math.PI) / n;
}

/** Silhouette width of the ellipse (a along x, b along z) seen along the direction at angle t from +z, by sampling its outline. */
function silhouetteWidth(a: number, b: number, t: number): number {
  // The direction across the line of sight, in the section's plane.
  const ux = Math.cos(t), uz = -Math.sin(t);
  let lo = Infinity, hi = -Infinity;
  for (let i = 0; i < 20000; i++) {
    const p = (2 * Math.PI * i) / 20000;
    const d = a * Math.cos(p) * ux + b * Math.sin(p) * uz;
    lo = Math.min(lo, d);
    hi = Math.max(hi, d);
  }
  return hi - lo;
}

/** A seeded normal sampler (mulberry32 + Box-Muller). */
function normal(seed: number): () => number {
  let s = seed >>> 0;
  const u = () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
  return () => Math.sqrt(-2 * Math.log(1 - u())) * Math.cos(2 * Math.PI * u());
}

describe('ellipsePerimeter (Ramanujan II)', () => {
  it('is 2 pi r for a circle and matches the arc-length integral for wrist-like and flat ellipses', () => {
    expect(ellipsePerimeter(25, 25)).toBeCloseTo(2 * Math.PI * 25, 10);
    // Breadth 56, thickness 40: 151.845 mm.
    expect(ellipsePerimeter(28, 20)).toBeCloseTo(perimeterByIntegral(28, 20), 6);
    expect(ellipsePerimeter(28, 20)).toBeCloseTo(151.8455, 3);
    expect(Math.abs(ellipsePerimeter(30, 10) / perimeterByIntegral(30, 10) - 1)).toBeLessThan(1e-6);
    expect(ellipsePerimeter(0, 0)).toBe(0);
  });
});

describe('wristFromWidth', () => {
  it('back to the camera: the width is the breadth; thickness = ratio x breadth; circumference = the ellipse\'s perimeter', () => {
    const w = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1, ratio: 40 / 56 });
    expect(w.breadth).toBeCloseTo(56, 9);
    expect(w.thickness).toBeCloseTo(40, 9);
    expect(w.circumference).toBeCloseTo(perimeterByIntegral(28, 20), 5);
    expect(w.source).toBe('measured');
    const d = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1 });
    expect(d.thickness).toBeCloseTo(56 * WRIST_THICKNESS_PER_BREADTH, 9);
    expect(d.circumference).toBeCloseTo(ellipsePerimeter(28, 28 * 0.7), 9);
    expect(wristCircumference(56, 2).circumference).toBeCloseTo(d.circumference, 9);
    expect(wristCircumference(56, 2).uncertainty).toBeCloseTo(d.uncertainty, 9);
  });

  it('side on: the width is the thickness, so the breadth is width / ratio', () => {
    const w = wristFromWidth({ apparentWidth: 39.2, sigma: 2, rollCos: 0 });
    expect(w.breadth).toBeCloseTo(56, 9);
    expect(w.thickness).toBeCloseTo(39.2, 9);
  });

  it('at any roll, the silhouette of a known ellipse gives back its breadth and circumference', () => {
    const B = 58, k = 0.68, T = k * B;
    for (const deg of [0, 15, 30, 45, 60, 75, 90, 120, 160]) {
      const t = (deg * Math.PI) / 180;
      const width = silhouetteWidth(B / 2, T / 2, t);
      const w = wristFromWidth({ apparentWidth: width, sigma: 1, rollCos: Math.cos(t), ratio: k });
      expect(Math.abs(w.breadth - B)).toBeLessThan(1e-3);
      expect(Math.abs(w.circumference - perimeterByIntegral(B / 2, T / 2))).toBeLessThan(1e-2);
    }
  });

  it('rollCos is read as |cos| and clamped to 1', () => {
    const a = wristFromWidth({ apparentWidth: 50, sigma: 2, rollCos: 0.6 });
    expect(wristFromWidth({ apparentWidth: 50, sigma: 2, rollCos: -0.6 })).toEqual(a);
    expect(wristFromWidth({ apparentWidth: 50, sigma: 2, rollCos: 1.0000001 })).toEqual(wristFromWidth({ apparentWidth: 50, sigma: 2, rollCos: 1 }));
  });

  it('is monotonic: a wider silhouette is a larger wrist, and at a given width a more side-on view is a larger wrist', () => {
    for (const c of [1, 0.8, 0.5, 0.2, 0]) {
      let last = -Infinity;
      for (let width = 30; width <= 90; width += 0.5) {
        const w = wristFromWidth({ apparentWidth: width, sigma: 2, rollCos: c });
        expect(w.circumference).toBeGreaterThan(last);
        last = w.circumference;
      }
    }
    let last = -Infinity;
    for (let c = 1; c >= 0; c -= 0.05) {
      const w = wristFromWidth({ apparentWidth: 50, sigma: 2, rollCos: c });
      expect(w.circumference).toBeGreaterThan(last);
      last = w.circumference;
    }
  });

  it('one sigma: about 6-10 mm for a +/-2 mm width, only the ratio\'s with an exact width, none with neither', () => {
    const back = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1 });
    expect(back.uncertainty).toBeGreaterThan(6);
    expect(back.uncertainty).toBeLessThan(10);
    // Back to the camera the breadth is the width: the ratio does not enter the breadth.
    expect(back.breadthUncertainty).toBeCloseTo(2, 9);
    const side = wristFromWidth({ apparentWidth: 39.2, sigma: 2, rollCos: 0 });
    expect(side.uncertainty).toBeGreaterThan(back.uncertainty);
    expect(side.uncertainty).toBeLessThan(14);
    expect(side.breadthUncertainty).toBeGreaterThan(3);
    const exactWidth = wristFromWidth({ apparentWidth: 56, sigma: 0, rollCos: 1 });
    expect(exactWidth.uncertainty).toBeGreaterThan(3);
    expect(exactWidth.uncertainty).toBeLessThan(back.uncertainty);
    expect(wristFromWidth({ apparentWidth: 56, sigma: 0, rollCos: 0.5, ratioSigma: 0 }).uncertainty).toBe(0);
    // Width alone: C is proportional to the width.
    const widthOnly = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1, ratioSigma: 0 });
    expect(widthOnly.uncertainty).toBeCloseTo((widthOnly.circumference * 2) / 56, 9);
  });

  it('the propagated sigma matches a Monte Carlo run of the width\'s and the ratio\'s errors within 5 %', () => {
    const rand = normal(15);
    for (const rollCos of [1, 0.5, 0]) {
      const est = wristFromWidth({ apparentWidth: 52, sigma: 2, rollCos });
      const n = 20000;
      let s = 0, s2 = 0;
      for (let i = 0; i < n; i++) {
        const w = wristFromWidth({ apparentWidth: 52 + 2 * rand(), sigma: 0, rollCos, ratio: WRIST_THICKNESS_PER_BREADTH + WRIST_RATIO_SIGMA * rand(), ratioSigma: 0 });
        s += w.circumference;
        s2 += w.circumference ** 2;
      }
      const sd = Math.sqrt(s2 / n - (s / n) ** 2);
      expect(Math.abs(sd / est.uncertainty - 1)).toBeLessThan(0.05);
    }
  });

  it('perimeterScale multiplies the circumference and its sigma', () => {
    const a = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1 });
    const b = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1, perimeterScale: 1.1 });
    expect(b.circumference / a.circumference).toBeCloseTo(1.1, 9);
    expect(b.uncertainty / a.uncertainty).toBeCloseTo(1.1, 9);
    expect(b.breadth).toBe(a.breadth);
  });

  it('rejects input that is no measurement', () => {
    expect(() => wristFromWidth({ apparentWidth: 0, sigma: 2, rollCos: 1 })).toThrow(RangeError);
    expect(() => wristFromWidth({ apparentWidth: Number.NaN, sigma: 2, rollCos: 1 })).toThrow(RangeError);
    expect(() => wristFromWidth({ apparentWidth: 50, sigma: -1, rollCos: 1 })).toThrow(RangeError);
    expect(() => wristFromWidth({ apparentWidth: 50, sigma: 2, rollCos: Number.NaN })).toThrow(RangeError);
  });
});

describe('rollCosine', () => {
  const arm = { x: 0, y: 1, z: 0 };
  it('is 1 with the back (or the palm) to the camera, 0 side on, cos t between', () => {
    expect(rollCosine({ x: 0, y: 0, z: 1 }, arm, { x: 0, y: 0, z: -1 })).toBeCloseTo(1, 12);
    expect(rollCosine({ x: 0, y: 0, z: 1 }, arm, { x: 0, y: 0, z: 1 })).toBeCloseTo(1, 12);
    expect(rollCosine({ x: 0, y: 0, z: 1 }, arm, { x: 1, y: 0, z: 0 })).toBeCloseTo(0, 12);
    const t = 0.7;
    expect(rollCosine({ x: 0, y: 0, z: 1 }, arm, { x: Math.sin(t), y: 0, z: Math.cos(t) })).toBeCloseTo(Math.cos(t), 12);
  });
  it('ignores the components along the arm (a forearm tilted towards the camera, a hand bent back)', () => {
    expect(rollCosine({ x: 0, y: 0.8, z: 0.6 }, arm, { x: 0, y: -0.5, z: 0.3 })).toBeCloseTo(1, 12);
    expect(rollCosine({ x: 0, y: 5, z: 5 }, { x: 0, y: 2, z: 0 }, { x: 3, y: 1, z: 0 })).toBeCloseTo(0, 12);
  });
  it('is NaN when the line of sight or the normal runs along the arm', () => {
    expect(rollCosine({ x: 0, y: 1, z: 0 }, arm, { x: 0, y: 0, z: 1 })).toBeNaN();
    expect(rollCosine({ x: 0, y: 0, z: 1 }, arm, { x: 0, y: 2, z: 0 })).toBeNaN();
    expect(rollCosine({ x: 0, y: 0, z: 1 }, { x: 0, y: 0, z: 0 }, { x: 0, y: 0, z: 1 })).toBeNaN();
  });
});

describe('wristPrior', () => {
  it('ANSUR II\'s wrist circumferences (men 175.9 +/- 9.0, women 154.8 +/- 7.8 mm) and the breadths used', () => {
    expect(wristPrior('male')).toMatchObject({ circumference: 175.9, uncertainty: 9.0, breadth: 57, source: 'prior' });
    expect(wristPrior('female')).toMatchObject({ circumference: 154.8, uncertainty: 7.8, breadth: 50, source: 'prior' });
    expect(wristPrior('male').thickness).toBeCloseTo(57 * WRIST_THICKNESS_PER_BREADTH, 9);
  });
  it('sex unknown: an equal mixture (165.4 +/- 13.5 mm round), wider than either', () => {
    const p = wristPrior();
    expect(p.circumference).toBeCloseTo(165.35, 9);
    expect(p.uncertainty).toBeCloseTo(13.5, 1);
    expect(p.breadth).toBeCloseTo(53.5, 9);
    expect(p.breadthUncertainty).toBeCloseTo(4.4, 1);
  });
  it('the elliptical model is 13 % short of the survey\'s circumference at the survey\'s breadth (docs/items/watch.md, "Limits")', () => {
    for (const sex of ['male', 'female'] as const) {
      const pop = WRIST_POPULATION[sex];
      const ellipse = wristFromWidth({ apparentWidth: pop.breadth, sigma: 0, rollCos: 1 }).circumference;
      expect(ellipse / pop.circumference).toBeGreaterThan(0.865);
      expect(ellipse / pop.circumference).toBeLessThan(0.875);
    }
  });
});

describe('watchAdvice', () => {
  const size = (id: string, min: number, max: number, caseDiameter = 40): WatchSize => ({ id, label: id.toUpperCase(), strap: { min, max }, caseDiameter });
  const sizes = [size('s', 130, 160), size('m', 150, 190), size('l', 180, 220)];
  const wrist = (circumference: number, uncertainty: number, breadth = 55) => ({ circumference, uncertainty, breadth, source: 'measured' as const, scaleSource: 'card' as const });

  it('a wrist in the middle of the range: good, with the room at each end', () => {
    const a = watchAdvice(wrist(170, 7), sizes[1]!, sizes);
    expect(a).toMatchObject({ fit: 'good', fits: true, recommendedSize: 'm', toTightest: 20, toLoosest: 20 });
    expect(a.advice).toContain('about 170 ± 7 mm round (measured with the card)');
    expect(a.advice).toContain('The M strap (150-190 mm wrists) should fit, 20 mm above its tightest setting and 20 mm below its loosest');
  });

  it('straddling the loose end: small only beyond one sigma plus the slack, with the next size up', () => {
    // 195 mm on a strap to 190: 5 mm over, more than 3 + 1: too short.
    expect(watchAdvice(wrist(195, 3), sizes[1]!, sizes)).toMatchObject({ fit: 'small', fits: false, recommendedSize: 'l', toLoosest: -5 });
    expect(watchAdvice(wrist(195, 3), sizes[1]!, sizes).advice).toContain('looks too short for your wrist; try L');
    // 193 mm: 3 mm over, within 3 + 1: good, though the point estimate is out of range.
    const near = watchAdvice(wrist(193, 3), sizes[1]!, sizes);
    expect(near).toMatchObject({ fit: 'good', fits: false, recommendedSize: 'l' });
    expect(near.advice).toContain('at its loosest setting, about 3 mm tighter than the wrist (within the measurement\'s ± 3 mm); L fits with more room');
    // A sigma that covers it: good.
    expect(watchAdvice(wrist(195, 6), sizes[1]!, sizes).fit).toBe('good');
  });

  it('straddling the tight end: large only beyond one sigma plus the slack', () => {
    expect(watchAdvice(wrist(144, 2), sizes[2]!, sizes)).toMatchObject({ fit: 'large', recommendedSize: 's', toTightest: -36 });
    expect(watchAdvice(wrist(144, 2), sizes[2]!, sizes).advice).toContain('looks too long: loose even at its tightest; try S');
    expect(watchAdvice(wrist(177, 2), sizes[2]!, sizes).fit).toBe('good');
    expect(watchAdvice(wrist(176, 2), sizes[2]!, sizes).fit).toBe('large');
    expect(watchAdvice(wrist(151, 5), sizes[1]!, sizes).advice).toContain('near its tightest setting');
    // 1 mm under the strap's tightest: within the tolerance, but past the end, and said so (not "near").
    const under = watchAdvice(wrist(149, 3), sizes[1]!, sizes);
    expect(under.fit).toBe('good');
    expect(under.advice).toContain('should fit, at its tightest setting, about 1 mm looser than the wrist (within the measurement\'s ± 3 mm)');
    expect(under.advice).not.toContain('near its tightest');
  });

  it('recommends, among the ranges that hold the wrist, the one whose centre is nearest (ties: the larger)', () => {
    expect(watchAdvice(wrist(155, 5), sizes[1]!, sizes).recommendedSize).toBe('s'); // S centre 145 (10 off), M 170 (15)
    expect(watchAdvice(wrist(157.5, 5), sizes[0]!, sizes).recommendedSize).toBe('m'); // 12.5 from both
    expect(watchAdvice(wrist(185, 5), sizes[0]!, sizes).recommendedSize).toBe('l'); // L 200 (15), M 170 (15): the larger
    expect(watchAdvice(wrist(184, 5), sizes[0]!, sizes).recommendedSize).toBe('m');
  });

  it('outside every range: the nearest, and says when the selected one is already the last', () => {
    const big = watchAdvice(wrist(240, 5), sizes[2]!, sizes);
    expect(big).toMatchObject({ fit: 'small', recommendedSize: 'l' });
    expect(big.advice).toContain('it is the longest offered');
    const small = watchAdvice(wrist(110, 5), sizes[0]!, sizes);
    expect(small).toMatchObject({ fit: 'large', recommendedSize: 's' });
    expect(small.advice).toContain('it is the shortest offered');
    expect(watchAdvice(wrist(110, 5), sizes[2]!, sizes).recommendedSize).toBe('s');
  });

  it('the case against the wrist: diameter over breadth, lug to lug at 1.2 x the diameter, overhang', () => {
    const fits = watchAdvice(wrist(170, 7, 55), size('m', 150, 190, 44), sizes);
    expect(fits.caseToBreadth).toBeCloseTo(0.8, 9);
    expect(fits.lugToLug).toBeCloseTo(44 * LUG_TO_LUG_PER_DIAMETER, 9);
    expect(fits.lugOverhang).toBeCloseTo(52.8 - 55, 9);
    expect(fits.advice).toContain("The 44 mm case is 0.80 × your wrist's 55 mm breadth; its lugs (about 53 mm tip to tip) sit within the wrist's width.");
    const over = watchAdvice(wrist(150, 7, 48), size('m', 150, 190, 44), sizes);
    expect(over.lugOverhang).toBeCloseTo(4.8, 9);
    expect(over.advice).toContain('overhang the wrist by about 2 mm each side');
  });

  it('the scale source and the prior are named', () => {
    expect(watchAdvice({ ...wrist(170, 7), scaleSource: 'prior' }, sizes[1]!, sizes).advice).toContain('estimated from an average hand size; hold a card');
    expect(watchAdvice({ ...wrist(170, 7), scaleSource: 'profile' }, sizes[1]!, sizes).advice).toContain('from your saved hand size');
    const prior = watchAdvice(wristPrior(), sizes[1]!, sizes);
    expect(prior.fit).toBe('good');
    expect(prior.advice).toMatch(/^No wrist measurement yet: an average adult wrist is about 165 ± 13 mm round\./);
    expect(prior.advice).toContain("an average wrist's 54 mm breadth");
  });
});

describe('wristFromTape', () => {
  it('the shopper\'s tape circumference wins, with the camera\'s shape when there is one', () => {
    const camera = wristFromWidth({ apparentWidth: 56, sigma: 2, rollCos: 1 });
    const t = wristFromTape(172, camera);
    expect(t).toMatchObject({ circumference: 172, uncertainty: WRIST_TAPE_SD_MM, breadth: 56, thickness: camera.thickness, source: 'tape' });
    const alone = wristFromTape(175.9);
    expect(alone.breadth).toBeCloseTo(57, 0);
    expect(BREADTH_PER_CIRCUMFERENCE).toBeCloseTo((57 / 175.9 + 50 / 154.8) / 2, 12);
    expect(alone.thickness).toBeCloseTo(alone.breadth * WRIST_THICKNESS_PER_BREADTH, 9);
    expect(() => wristFromTape(0)).toThrow(RangeError);
  });
  it('the advice names it', () => {
    const s: WatchSize = { id: 'm', label: 'M', strap: { min: 150, max: 190 }, caseDiameter: 40 };
    expect(watchAdvice(wristFromTape(172), s, [s]).advice).toMatch(/^Your wrist is about 172 ± 3 mm round \(your tape measurement\)\./);
  });
});
