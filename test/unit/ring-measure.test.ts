/**
 * Finger breadth from images drawn here with known geometry: fingers as bands of known breadth in px (an
 * erf edge of known blur, Gaussian noise, neighbouring fingers a few px away), on a grey crop and on a
 * coarse person mask; then the whole chain on a synthetic hand 40 cm from a known K with a card-measured
 * scale: breadth in mm and the recommended US size.
 */
import { measureBreadth, pxToMm } from '../../src/items/ring/measure.js';
import { measureFinger, ringAdvice } from '../../src/items/ring/fit.js';
import { placeRing } from '../../src/items/ring/placement.js';
import { validateRing } from '../../src/items/ring/spec.js';
import type { HandState } from '../../src/core/frame-state.js';
import type { GrayImage, Vec2, Vec3 } from '../../src/math/types.js';
import { K_720, imageOf, rng } from '../synthetic/hand-synthetic.js';
import { WRITTEN_HAND_MM } from '../synthetic/written-hand.js';

function erf(x: number): number {
  // Abramowitz-Stegun 7.1.26 (|error| < 1.5e-7).
  const s = Math.sign(x), a = Math.abs(x), t = 1 / (1 + 0.3275911 * a);
  const y = 1 - ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t * Math.exp(-a * a);
  return s * y;
}

interface Finger { a: Vec2; b: Vec2; breadth: number }

/** Distance from p to segment ab (px). */
function segDist(p: Vec2, a: Vec2, b: Vec2): number {
  const ab = { x: b.x - a.x, y: b.y - a.y };
  const t = Math.max(-0.3, Math.min(1.3, ((p.x - a.x) * ab.x + (p.y - a.y) * ab.y) / (ab.x ** 2 + ab.y ** 2)));
  return Math.hypot(p.x - a.x - t * ab.x, p.y - a.y - t * ab.y);
}

/**
 * A grey image of `width` x `height` frame px, downsampled `scale` times (pixel centres as GrayImage):
 * skin `fg`, background `bg`, each finger's edge an erf of `blur` frame px; noise sigma `noise` grey levels.
 */
function drawFingers(fingers: Finger[], o: { width: number; height: number; scale?: number; x0?: number; y0?: number; fg: number; bg: number; blur: number; noise: number; seed: number }): GrayImage {
  const s = o.scale ?? 1;
  const x0 = o.x0 ?? 0, y0 = o.y0 ?? 0;
  const w = Math.floor(o.width / s), h = Math.floor(o.height / s);
  const data = new Uint8Array(w * h);
  const { gauss } = rng(o.seed);
  for (let j = 0; j < h; j++) for (let i = 0; i < w; i++) {
    // The pixel's area in frame px, sampled on a 2 x 2 grid.
    let acc = 0;
    for (let sy = 0; sy < 2; sy++) for (let sx = 0; sx < 2; sx++) {
      const p = { x: (x0 + i + (sx + 0.5) / 2) * s - 0.5, y: (y0 + j + (sy + 0.5) / 2) * s - 0.5 };
      let inside = 0;
      for (const f of fingers) inside = Math.max(inside, 0.5 * (1 + erf((f.breadth / 2 - segDist(p, f.a, f.b)) / (o.blur * Math.SQRT2))));
      acc += o.bg + (o.fg - o.bg) * inside;
    }
    data[j * w + i] = Math.max(0, Math.min(255, Math.round(acc / 4 + o.noise * gauss())));
  }
  return { width: w, height: h, data, scale: s, x0, y0 };
}

describe('measureBreadth', () => {
  const ring: Finger = { a: { x: 200, y: 220 }, b: { x: 230, y: 120 }, breadth: 31.4 };
  const dir = { x: 30 / Math.hypot(30, 100), y: -100 / Math.hypot(30, 100) };
  const off = (f: Finger, d: number): Finger => ({ a: { x: f.a.x - dir.y * d, y: f.a.y + dir.x * d }, b: { x: f.b.x - dir.y * d, y: f.b.y + dir.x * d }, breadth: f.breadth * 1.05 });
  // Neighbours `gap` px from the ring finger's edges on both sides (their own breadth 5 % more).
  const near = (gap: number) => [ring, off(ring, ring.breadth * 1.025 + gap), off(ring, -(ring.breadth * 1.025 + gap))];
  // Their centre lines, as the SDK passes the neighbouring fingers' MCP and PIP landmarks.
  const lines = (gap: number) => near(gap).slice(1).map((f) => [f.a, f.b] as const);

  it('a grey finger, alone or with neighbours 8 px away: within 0.05 px of the drawn breadth (sub-pixel edges)', () => {
    for (const [fg, bg, seed, scene] of [[170, 60, 1, [ring]], [90, 200, 2, [ring]], [170, 60, 3, near(8)], [90, 200, 4, near(8)]] as const) {
      const img = drawFingers([...scene], { width: 160, height: 120, x0: 130, y0: 140, fg, bg, blur: 1.2, noise: 3, seed });
      const m = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17, neighbours: scene.length > 1 ? lines(8) : [] })!;
      expect(m).not.toBeNull();
      expect(Math.abs(m.breadthPx - ring.breadth)).toBeLessThan(0.05);
      expect(m.sections).toBeGreaterThanOrEqual(15);
      expect(m.spreadPx).toBeLessThan(0.2);
    }
  });
  it('neighbours 4 px away (blur 1.2 px) pull both edges in: 0.3 px narrow (1 %), still the finger and not the neighbours', () => {
    const img = drawFingers(near(4), { width: 160, height: 120, x0: 130, y0: 140, fg: 170, bg: 60, blur: 1.2, noise: 3, seed: 5 });
    const m = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17, neighbours: lines(4) })!;
    expect(m.breadthPx - ring.breadth).toBeLessThan(0);
    expect(m.breadthPx - ring.breadth).toBeGreaterThan(-0.4);
  });
  it('a soft-edged finger beside sharp-edged neighbours 4 px away: its own edges, not the far side of the gaps', () => {
    // The shaded side of a finger (blur 3 px) is a weaker edge than where a lit neighbour begins across the
    // dark gap (blur 0.6 px); that edge lies beyond halfway to the neighbour's centre line and is not taken.
    const opts = { width: 160, height: 120, x0: 130, y0: 140, fg: 170, bg: 60, noise: 2 };
    const soft = drawFingers([ring], { ...opts, blur: 3, seed: 6 });
    const sharp = drawFingers(near(4).slice(1), { ...opts, blur: 0.6, seed: 7 });
    const img = { ...soft, data: soft.data.map((v, i) => Math.max(v, sharp.data[i]!)) };
    const m = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17, neighbours: lines(4) })!;
    expect(m).not.toBeNull();
    expect(Math.abs(m.breadthPx - ring.breadth)).toBeLessThan(1.5);
    // Without the neighbours' lines the search reaches 1.7 expected half-breadths and takes the sharper
    // neighbour's edge: the lines are what keeps it on the finger.
    const blind = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17 })!;
    expect(blind.breadthPx - ring.breadth).toBeGreaterThan(3);
  });
  it('touching fingers (no gap, a dark crease where they meet): each edge at the crease, within 1 px', () => {
    // Drawn as the rendered hand shows them: the neighbours 0 px away, and a crease 2 px wide, 40 grey levels
    // darker, along each contact line.
    const img = drawFingers(near(0), { width: 160, height: 120, x0: 130, y0: 140, fg: 170, bg: 60, blur: 1.2, noise: 2, seed: 8 });
    const crease = (p: Vec2) => Math.min(...near(0).slice(1).map((f) => Math.abs(segDist(p, f.a, f.b) - f.breadth / 2)));
    for (let j = 0; j < img.height; j++) for (let i = 0; i < img.width; i++) {
      const d = crease({ x: img.x0! + i, y: img.y0! + j });
      img.data[j * img.width + i] = Math.max(0, img.data[j * img.width + i]! - Math.round(40 * Math.exp(-(d * d) / 2)));
    }
    const m = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17, neighbours: lines(0) })!;
    expect(m).not.toBeNull();
    expect(Math.abs(m.breadthPx - ring.breadth)).toBeLessThan(1);
  });
  it('a lit, rounded finger on a background as bright as its middle: the silhouette, not the shading', () => {
    // The rendered hand's case: the finger darkens by 35 grey levels towards its sides (its shading, over
    // its outer third), and the background beside it is the finger's middle grey. A rule on grey levels alone
    // (an edge must lead away from the finger's grey) took the shading: 25 % narrow.
    const img = drawFingers([ring], { width: 160, height: 120, x0: 130, y0: 140, fg: 150, bg: 150, blur: 1, noise: 1, seed: 9 });
    for (let j = 0; j < img.height; j++) for (let i = 0; i < img.width; i++) {
      const d = segDist({ x: img.x0! + i, y: img.y0! + j }, ring.a, ring.b) / (ring.breadth / 2);
      if (d < 1) img.data[j * img.width + i] = Math.round(150 - 35 * Math.max(0, (d - 0.33) / 0.67) ** 1.5);
    }
    const m = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17 })!;
    expect(m).not.toBeNull();
    expect(Math.abs(m.breadthPx - ring.breadth)).toBeLessThan(1);
  });
  it('a coarse mask (4 frame px per cell, 0-255 confidence): within a third of a cell', () => {
    const img = drawFingers([ring], { width: 420, height: 320, scale: 4, fg: 255, bg: 0, blur: 2, noise: 0, seed: 3 });
    const m = measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17, minGradient: 12 })!;
    expect(m.pixelPitch).toBe(4);
    expect(Math.abs(m.breadthPx - ring.breadth)).toBeLessThan(1.3);
  });
  it('no edges (a flat image) gives null, not a number', () => {
    const img = drawFingers([], { width: 160, height: 120, x0: 130, y0: 140, fg: 170, bg: 60, blur: 1, noise: 2, seed: 4 });
    expect(measureBreadth(img, ring.a, ring.b, { expectedHalfPx: 17 })).toBeNull();
  });
  it('px to mm through the depth, per image axis', () => {
    expect(pxToMm(90, { x: 1, y: 0 }, 400, K_720)).toBeCloseTo(40, 9);
    expect(pxToMm(90, { x: 0, y: 1 }, 400, { ...K_720, fy: 450 })).toBeCloseTo(80, 9);
  });
});

describe('measureFinger on a synthetic hand with a known finger (card scale)', () => {
  // Right hand, palm to the camera (its own frame, mm), placed 400 mm away below.
  const base = WRITTEN_HAND_MM;
  // Spread sideways (x 1.25) so that neighbouring fingers leave a gap at the ring finger's base, as a spread hand does.
  const joints: Vec3[] = base.map(([x, y, z]) => ({ x: x * 1.25 - 10, y: y * 0.9, z: z + 400 }));
  const landmarks = imageOf(K_720, joints);
  const fingerBones: [number, number, number][] = [[5, 8, 18.5], [9, 12, 18.8], [13, 16, 0], [17, 20, 15.2]];

  it.each([[15.8], [17.3], [19.4]])('ring finger %p mm across: within 0.5 mm, the US size within one', (breadthMm) => {
    const pxPerMm = K_720.fx / 400;
    const fingers: Finger[] = fingerBones.map(([a, b, w]) => ({ a: landmarks[a]!, b: landmarks[b]!, breadth: (w || breadthMm) * pxPerMm }));
    // A crop around the ring finger's base only (frame px 520-660 x 220-320), as a hand crop has an origin.
    const image = drawFingers(fingers, { width: 140, height: 100, x0: 520, y0: 220, fg: 180, bg: 70, blur: 1.5, noise: 4, seed: Math.round(breadthMm * 10) });
    const hand: HandState = {
      id: 1, handedness: 'Right', score: 0.95, landmarks, worldLandmarks: joints, pose: { rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: { x: 0, y: 0, z: 400 } },
      joints, scale: { source: 'card', factor: 1, expectedError: 0.015 }, image,
    };
    const placement = placeRing(joints, 'Right', 'ring', 0.5);
    const m = measureFinger({ intrinsics: K_720, segmentation: null, imageSize: { width: 1280, height: 720 } }, hand, placement, 'ring', 13, 14, 0.5)!;
    expect(m).not.toBeNull();
    expect(m.image).toBe('hand-image');
    expect(Math.abs(m.breadth - breadthMm)).toBeLessThan(0.5);
    // One sigma: the card's 1.5 % and the edges: about 0.3 mm.
    expect(m.uncertainty).toBeGreaterThan(0.2);
    expect(m.uncertainty).toBeLessThan(0.5);
    const product = validateRing({ type: 'ring', id: 'r', sizes: [4, 5, 6, 7, 8, 9, 10, 11].map((s) => ({ id: `us-${s}`, size: s })) });
    const advice = ringAdvice(m, product.sizes[0]!, product.sizes, 'us', 1, 'ring finger');
    const trueUs = (breadthMm - 11.63) / 0.8128;
    expect(Math.abs(Number(advice.recommendedSize.slice(3)) - trueUs)).toBeLessThanOrEqual(1);
    expect(advice.advice).toMatch(/measured with the card/);
  });

  it('an edge-on hand is not measured', () => {
    const turned = joints.map((p) => ({ x: 0.2 * (p.x + 10), y: p.y, z: 400 + 0.98 * (p.x + 10) }));
    const placement = placeRing(turned, 'Right', 'ring', 0.3);
    expect(placement.faceOn).toBeLessThan(0.5);
    const image = drawFingers([], { width: 64, height: 64, fg: 1, bg: 0, blur: 1, noise: 0, seed: 1 });
    const hand = { id: 1, handedness: 'Right', score: 1, landmarks, worldLandmarks: turned, pose: null, joints: turned, scale: { source: 'prior', factor: 1, expectedError: 0.07 }, image } as HandState;
    expect(measureFinger({ intrinsics: K_720, segmentation: null, imageSize: { width: 1280, height: 720 } }, hand, placement, 'ring', 13, 14)).toBeNull();
  });
});

describe('ringAdvice', () => {
  const product = validateRing({ type: 'ring', id: 'r', sizes: [5, 6, 7, 8].map((s) => ({ id: `us-${s}`, size: s })) });
  const [s5, s6, s7, s8] = product.sizes as [typeof product.sizes[0], typeof product.sizes[0], typeof product.sizes[0], typeof product.sizes[0]];
  it('recommends the nearest size and says small / large only beyond the uncertainty', () => {
    const card = { breadth: 16.51, uncertainty: 0.25, scaleSource: 'card' as const };
    expect(ringAdvice(card, s6, product.sizes, 'us', 1).recommendedSize).toBe('us-6');
    expect(ringAdvice(card, s6, product.sizes, 'us', 1).fit).toBe('good');
    expect(ringAdvice(card, s5, product.sizes, 'us', 1).fit).toBe('small');
    expect(ringAdvice(card, s8, product.sizes, 'us', 1).fit).toBe('large');
    // The prior's 7 % (1.2 mm, 1.4 US sizes): a size off by one is not called wrong.
    const prior = { breadth: 16.51, uncertainty: 1.16, scaleSource: 'prior' as const };
    expect(ringAdvice(prior, s7, product.sizes, 'us', 1).fit).toBe('good');
    expect(ringAdvice(prior, s7, product.sizes, 'us', 1).advice).toMatch(/average hand size/);
    expect(ringAdvice(card, s6, product.sizes, 'us', 1).systemSize).toBe('6');
    expect(ringAdvice(card, s6, product.sizes, 'eu', 1).systemSize).toBe('52');
  });
  it('does not suggest the selected size again when nothing stocked is nearer', () => {
    const tiny = { breadth: 13, uncertainty: 0.2, scaleSource: 'card' as const };
    const a = ringAdvice(tiny, s5, product.sizes, 'us', 1);
    expect(a.fit).toBe('large');
    expect(a.advice).toContain('US 5 looks too large, and it is this ring\'s smallest size');
    expect(a.advice).not.toContain('try US 5');
    expect(ringAdvice({ ...tiny, breadth: 20 }, s8, product.sizes, 'us', 1).advice).toContain('looks too small, and it is this ring\'s largest size');
    expect(ringAdvice(tiny, s7, product.sizes, 'us', 1).advice).toContain('US 7 looks too large; try US 5');
  });
});
