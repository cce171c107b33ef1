/**
 * Hat placement, the head-circumference estimate and the size advice. Ground truth: the head model's own
 * anchors (src/render/head-model-data.ts, made offline from the generic head: ear tops, forehead) for the
 * placement; the published ANSUR II figures quoted in issue 12 (574 +/- 16, 561 +/- 19 mm; frontal
 * prediction RMSE about 14 mm) for the estimate; hand-worked cases for the advice.
 */
import { readFileSync } from 'node:fs';
import type { FaceState } from '../../src/core/frame-state.js';
import { hatAdvice, fitProbability, normalCdf } from '../../src/items/hat/advice.js';
import { AVERAGE_MODEL_SCALE, estimateHeadCircumference, placeHat } from '../../src/items/hat/fit.js';
import { validateHat } from '../../src/items/hat/spec.js';
import { priorIntrinsics } from '../../src/math/camera.js';
import { applyMat3, mulMat3, rodrigues, transpose3 } from '../../src/math/rotation.js';
import type { Pose, Vec2, Vec3 } from '../../src/math/types.js';
import { hatLineLocal, headAnchorLocal } from '../../src/render/head-anchors.js';
import { FaceStateBuilder } from '../../src/tracking/face-state.js';

const product = validateHat({
  type: 'hat', id: 'f', sizeSystem: 'us',
  sizes: ['6 7/8', '7', '7 1/8', '7 1/4', '7 3/8', '7 1/2', '7 5/8'].map((size, i) => ({ id: `s${i}`, size })),
});
const bySize = (label: string) => product.sizes.find((s) => s.label === `US ${label}`)!;

/** A frontal head at 600 mm: canonical z (out of the face) towards the camera (OpenCV -z), y up (OpenCV -y). */
const FRONTAL: number[] = [1, 0, 0, 0, -1, 0, 0, 0, -1];
const faceAt = (rotation: number[], modelScale = 1): Pick<FaceState, 'pose' | 'modelScale'> => ({ pose: { rotation, translation: { x: 10, y: -40, z: 600 } }, modelScale });
const toHead = (face: Pick<FaceState, 'pose' | 'modelScale'>, p: Vec3): Vec3 => {
  // Camera point to the canonical head frame (mm, unscaled).
  const t = face.pose.translation;
  const q = applyMat3(transpose3(face.pose.rotation), { x: p.x - t.x, y: p.y - t.y, z: p.z - t.z });
  return q;
};
/** A point of the hat's local frame (mm) in the camera frame, from the placement's pose. */
const hatToCamera = (pose: Pose, p: Vec3): Vec3 => {
  const r = applyMat3(pose.rotation, p);
  return { x: r.x + pose.translation.x, y: r.y + pose.translation.y, z: r.z + pose.translation.z };
};
/** Height of a camera point above the hat's plane (along the hat's y axis), mm. */
const heightAbovePlane = (pose: Pose, p: Vec3) => applyMat3(transpose3(pose.rotation), { x: p.x - pose.translation.x, y: p.y - pose.translation.y, z: p.z - pose.translation.z }).y;
const anchorCamera = (face: Pick<FaceState, 'pose' | 'modelScale'>, name: 'earTopLeft' | 'earTopRight' | 'forehead'): Vec3 => {
  const a = headAnchorLocal(name);
  return hatToCamera(face.pose, { x: a.x * face.modelScale, y: a.y * face.modelScale, z: a.z * face.modelScale });
};

describe('placeHat', () => {
  const turns: [string, number[]][] = [
    ['frontal', FRONTAL],
    ['turned 45 degrees', mulMat3(FRONTAL, rodrigues({ x: 0, y: Math.PI / 4, z: 0 }))],
    ['turned -45 and tilted 20 degrees', mulMat3(FRONTAL, mulMat3(rodrigues({ x: 0, y: -Math.PI / 4, z: 0 }), rodrigues({ x: 0.35, y: 0, z: 0.15 })))],
  ];
  for (const [name, rotation] of turns) {
    for (const modelScale of [0.93, 1.05]) {
      it(`${name}, face scale ${modelScale}: the hat line passes 13 mm above both ear tops and through the forehead anchor`, () => {
        const face = faceAt(rotation, modelScale);
        const { pose, anchor } = placeHat(face, product.fit);
        // 13 mm above the ear tops measured along the head's up axis: along the hat's (tilted 6.9 deg) normal a little less.
        for (const side of ['earTopLeft', 'earTopRight'] as const) {
          const h = -heightAbovePlane(pose, anchorCamera(face, side));
          expect(h).toBeGreaterThan(12.5);
          expect(h).toBeLessThan(13.6);
        }
        // The forehead anchor of the scaled head lies on the plane, give or take the 13 (1 - s) mm by which
        // the scaled head's own hat line misses 13 real millimetres above its ears.
        const lift = 13 - 13 * modelScale;
        expect(heightAbovePlane(pose, anchorCamera(face, 'forehead'))).toBeCloseTo(-lift, 1);
        const f = anchorCamera(face, 'forehead');
        expect(Math.hypot(anchor.x - f.x, anchor.y - f.y, anchor.z - f.z)).toBeCloseTo(Math.abs(lift), 6);
        // The hat's front (+z) is the face's front, its up (+y) the head's up.
        const front = applyMat3(transpose3(face.pose.rotation), applyMat3(pose.rotation, { x: 0, y: 0, z: 1 }));
        const up = applyMat3(transpose3(face.pose.rotation), applyMat3(pose.rotation, { x: 0, y: 1, z: 0 }));
        expect(front.z).toBeGreaterThan(0.98);
        expect(up.y).toBeGreaterThan(0.98);
        // The centre lies between the ears, behind the forehead.
        const c = toHead(face, pose.translation);
        expect(Math.abs(c.x)).toBeLessThan(1);
        expect(c.z).toBeLessThan(headAnchorLocal('forehead').z * modelScale - 80);
      });
    }
  }

  it('fit.aboveEars raises the hat along its normal; fit.tilt raises the front', () => {
    const face = faceAt(FRONTAL);
    const base = placeHat(face, product.fit).pose;
    const higher = placeHat(face, { ...product.fit, aboveEars: 20 }).pose;
    expect(-heightAbovePlane(higher, anchorCamera(face, 'earTopLeft')) + heightAbovePlane(base, anchorCamera(face, 'earTopLeft'))).toBeCloseTo(7, 3);
    const tilted = placeHat(face, { ...product.fit, tilt: 10 }).pose;
    const frontUp = (pose: Pose) => toHead(face, hatToCamera(pose, { x: 0, y: 0, z: 100 })).y;
    // The head model's hat line is already tilted front-up by asin(axisZ.y); 10 degrees more about the hat's x axis.
    const t0 = Math.asin(hatLineLocal().axisZ.y);
    expect(frontUp(tilted) - frontUp(base)).toBeCloseTo(100 * (Math.sin(t0 + (10 * Math.PI) / 180) - Math.sin(t0)), 2);
  });
});

describe('head circumference estimate', () => {
  it('an average face gives the adult mean of ANSUR II, (574 + 561) / 2 mm', () => {
    const e = estimateHeadCircumference({ modelScale: AVERAGE_MODEL_SCALE }, 0);
    expect(e.circumference).toBeCloseTo((574 + 561) / 2, 6);
    expect(e.source).toBe('camera');
  });

  it('with a perfect ruler the spread is the published frontal-only RMSE (about 14 mm), with the iris ruler more', () => {
    expect(estimateHeadCircumference({ modelScale: 1 }, 0).sd).toBeCloseTo(14, 6);
    const iris = estimateHeadCircumference({ modelScale: 1 }, 0.5 / 11.7).sd;
    expect(iris).toBeGreaterThan(14.5);
    // ...but never more than the population's spread: the mix of men and women, sqrt((16^2 + 19^2) / 2 + 6.5^2).
    expect(iris).toBeLessThan(Math.sqrt((16 ** 2 + 19 ** 2) / 2 + 6.5 ** 2));
    // About one and a half fitted sizes (one eighth is pi / 8 in = 10 mm).
    expect(iris / ((Math.PI / 8) * 25.4)).toBeGreaterThan(1.4);
  });

  it('a larger face gives a larger head, shrunk towards the mean (heads do not grow exactly with faces)', () => {
    const big = estimateHeadCircumference({ modelScale: AVERAGE_MODEL_SCALE * 1.05 }, 0.02);
    const avg = estimateHeadCircumference({ modelScale: AVERAGE_MODEL_SCALE }, 0.02);
    expect(big.circumference).toBeGreaterThan(avg.circumference + 5);
    expect(big.circumference).toBeLessThan(avg.circumference * 1.05);
    // The scaled head model (face grown 5 %) would say the full 5 %.
    expect(big.scaledHead / avg.scaledHead).toBeCloseTo(1.05, 6);
  });

  it('a tape-measured circumference replaces the estimate, with 5 mm', () => {
    const e = estimateHeadCircumference({ modelScale: 0.9 }, 0.04, undefined, 583);
    expect(e).toMatchObject({ circumference: 583, sd: 5, source: 'tape' });
  });

  it('on recorded MediaPipe landmarks of real photos the estimates are adult heads (50-62 cm) with 14-19 mm', () => {
    interface PhotoFixture { file: string; width: number; height: number; landmarks: [number, number][] }
    const photos = JSON.parse(readFileSync(new URL('../fixtures/face-landmarks-photos.json', import.meta.url), 'utf8')) as PhotoFixture[];
    for (const p of photos) {
      const builder = new FaceStateBuilder();
      const lm: Vec2[] = p.landmarks.map(([x, y]) => ({ x, y }));
      let face!: FaceState;
      for (let i = 0; i < 5; i++) face = builder.build(lm, priorIntrinsics(p.width, p.height), i * 33, 11.7);
      const e = estimateHeadCircumference(face, 0.5 / 11.7);
      console.log(`${p.file}: modelScale ${face.modelScale.toFixed(3)}, head ${e.circumference.toFixed(1)} +/- ${e.sd.toFixed(1)} mm (scaled head model ${e.scaledHead.toFixed(1)} mm)`);
      expect(e.circumference).toBeGreaterThan(500);
      expect(e.circumference).toBeLessThan(620);
      expect(e.sd).toBeGreaterThan(14);
      expect(e.sd).toBeLessThan(19);
    }
  });
});

describe('hatAdvice', () => {
  const tape = (c: number) => ({ circumference: c, sd: 5, source: 'tape' as const, scaledHead: c });
  const camera = (c: number) => ({ circumference: c, sd: 16, source: 'camera' as const, scaledHead: c });

  it('normalCdf is the standard normal CDF', () => {
    expect(normalCdf(0)).toBeCloseTo(0.5, 7);
    expect(normalCdf(1)).toBeCloseTo(0.841345, 5);
    expect(normalCdf(-1.96)).toBeCloseTo(0.025, 3);
  });

  it('a taped 56.8 cm head in US 7 1/8 (56.9 cm) fits, about 1 mm loose, and is fairly sure', () => {
    const a = hatAdvice(tape(568), bySize('7 1/8'), product.sizes);
    expect(a.fit).toBe('good');
    expect(a.recommendedSize).toBe(bySize('7 1/8').id);
    expect(a.ease).toBeCloseTo(0.6, 0);
    // P(|N(0, 5)| within the size's +/- 5 mm, offset 0.6 mm) is about 68 %.
    expect(a.fitProbability).toBeCloseTo(normalCdf((573.6 - 568) / 5) - normalCdf((563.6 - 568) / 5), 2);
    expect(a.advice).toMatch(/about 1 mm loose/);
    expect(a.advice).toMatch(/tape measure/);
  });

  it('a taped 59 cm head in US 7 is too small: 31 mm tight, try 7 3/8', () => {
    const a = hatAdvice(tape(590), bySize('7'), product.sizes);
    expect(a.fit).toBe('small');
    expect(a.ease).toBeCloseTo(558.6 - 590, 0);
    expect(a.recommendedSize).toBe(bySize('7 3/8').id);
    expect(a.advice).toMatch(/31 mm tight/);
  });

  it('a taped 54 cm head in US 7 5/8 is too large', () => {
    expect(hatAdvice(tape(540), bySize('7 5/8'), product.sizes).fit).toBe('large');
  });

  it('from the camera (16 mm) one size off is no verdict: good, with the probability and the likeliest size', () => {
    const a = hatAdvice(camera(578), bySize('7 1/8'), product.sizes);
    expect(a.fit).toBe('good');
    expect(a.recommendedSize).toBe(bySize('7 1/8').id);
    expect(a.likeliestSize).toBe(bySize('7 1/4').id);
    expect(a.fitProbability).toBeLessThan(0.25);
    expect(a.advice).toMatch(/± 1\.6 cm from the camera/);
    expect(a.advice).toMatch(/Most likely your size: US 7 1\/4/);
    expect(a.advice).toMatch(/tape/);
  });

  it('from the camera, only a difference beyond one sigma gives a verdict', () => {
    // US 6 7/8 fits 543.6-553.6 mm: a 570 mm head is 16.4 mm beyond it (more than 16): small; 568 is not.
    expect(hatAdvice(camera(570), bySize('6 7/8'), product.sizes).fit).toBe('small');
    expect(hatAdvice(camera(568), bySize('6 7/8'), product.sizes).fit).toBe('good');
  });

  it('probabilities over all the sizes of a contiguous range add up to the mass inside it', () => {
    const total = product.sizes.reduce((s, size) => s + fitProbability(size, 575, 16), 0);
    const lo = product.sizes[0]!.fits.min, hi = product.sizes[product.sizes.length - 1]!.fits.max;
    expect(total).toBeCloseTo(normalCdf((hi - 575) / 16) - normalCdf((lo - 575) / 16), 4);
  });
});
