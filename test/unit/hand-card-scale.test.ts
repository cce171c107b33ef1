/**
 * The hand's scale factor from a card beside the fingers, on written-out hands and cards with known
 * geometry: the card's corners are projected through K and solved back with `cardPoseFromCorners`; the
 * tracked hand is the true hand seen at the wrong scale (its joints scaled about the camera centre, so they
 * project onto the same pixels, as a PnP with the wrong factor would place them).
 */
import { describe, expect, it } from '@jest/globals';
import { cardPoseFromCorners, ID1_CARD_MM } from '../../src/calibration/card-scale.js';
import { handScaleFromCard, HAND_FACTOR_RANGE } from '../../src/calibration/hand-card-scale.js';
import type { Vec3 } from '../../src/math/types.js';
import { K_720, axisAngleMatrix, imageOf, rng } from '../synthetic/hand-synthetic.js';
import { WRITTEN_HAND_MM } from '../synthetic/written-hand.js';

const mul = (R: number[], p: Vec3): Vec3 => ({ x: R[0]! * p.x + R[1]! * p.y + R[2]! * p.z, y: R[3]! * p.x + R[4]! * p.y + R[5]! * p.z, z: R[6]! * p.x + R[7]! * p.y + R[8]! * p.z });
const add = (a: Vec3, b: Vec3): Vec3 => ({ x: a.x + b.x, y: a.y + b.y, z: a.z + b.z });

/** The hand and a card beside its index finger (in the palm's plane, offset `offsetMm` along the palm normal), posed by R and t. */
function scene(R: number[], t: Vec3, sizeFactor: number, offsetMm = 0) {
  const joints = WRITTEN_HAND_MM.map(([x, y, z]) => add(mul(R, { x: x * sizeFactor, y: y * sizeFactor, z: z * sizeFactor }), t));
  // The card's centre 40 mm beyond the index finger's side, level with the knuckles, long side along the fingers.
  const c = { x: (27 + 20) * sizeFactor + 45, y: -55 * sizeFactor, z: offsetMm };
  const hw = ID1_CARD_MM.height / 2, hl = ID1_CARD_MM.width / 2;
  const cornersLocal = [{ x: c.x - hw, y: c.y - hl, z: c.z }, { x: c.x + hw, y: c.y - hl, z: c.z }, { x: c.x + hw, y: c.y + hl, z: c.z }, { x: c.x - hw, y: c.y + hl, z: c.z }];
  const corners = imageOf(K_720, cornersLocal.map((p) => add(mul(R, p), t)));
  const palmNormal = mul(R, { x: 0, y: 0, z: 1 });
  return { joints, corners, palmNormal };
}

describe('handScaleFromCard', () => {
  const poses: [string, number[], Vec3][] = [
    ['palm to the camera', axisAngleMatrix(0, 0, 0), { x: -20, y: 10, z: 420 }],
    ['tilted 25 degrees', axisAngleMatrix(0.3, 0.3, 0.1), { x: 0, y: 0, z: 450 }],
    ['at arm\'s length, turned', axisAngleMatrix(-0.2, 0.45, -0.3), { x: 40, y: -30, z: 600 }],
  ];
  it.each(poses)('%s: the factor of a 1.08 hand, tracked at the prior (1), within 0.3 %', (_name, R, t) => {
    const truth = 1.08;
    const s = scene(R, t, truth);
    const landmarks = imageOf(K_720, s.joints);
    // The tracker placed the average hand (factor 1): 1 / 1.08 as far, on the same rays.
    const tracked = s.joints.map((p) => ({ x: p.x / truth, y: p.y / truth, z: p.z / truth }));
    const card = cardPoseFromCorners(s.corners, K_720);
    const m = handScaleFromCard(card, { joints: tracked, landmarks, factorInForce: 1, palmNormal: s.palmNormal }, K_720);
    expect(Math.abs(m.factor / truth - 1)).toBeLessThan(0.003);
    expect(m.plausible).toBe(true);
    expect(m.cardPalmAngleDeg).toBeLessThan(0.5);
    // The plane's offset (8 mm at 420-600 mm) dominates: about 1.3-1.9 %.
    expect(m.expectedError).toBeGreaterThan(0.012);
    expect(m.expectedError).toBeLessThan(0.025);
  });
  it('does not depend on the factor in force: a hand tracked at 0.9 reads the same', () => {
    const [, R, t] = poses[1]!;
    const s = scene(R, t, 0.95);
    const landmarks = imageOf(K_720, s.joints);
    const at = (f: number) => handScaleFromCard(cardPoseFromCorners(s.corners, K_720), { joints: s.joints.map((p) => ({ x: (p.x * f) / 0.95, y: (p.y * f) / 0.95, z: (p.z * f) / 0.95 })), landmarks, factorInForce: f }, K_720).factor;
    expect(at(0.9)).toBeCloseTo(0.95, 3);
    expect(at(1.2)).toBeCloseTo(0.95, 3);
  });
  it('a card 8 mm off the knuckles\' plane (under the fingers) moves the factor by about its expected error', () => {
    const [, R, t] = poses[0]!;
    const s = scene(R, t, 1, 8);
    const m = handScaleFromCard(cardPoseFromCorners(s.corners, K_720), { joints: s.joints, landmarks: imageOf(K_720, s.joints), factorInForce: 1 }, K_720);
    expect(Math.abs(m.factor - 1)).toBeLessThan(1.5 * m.expectedError);
    expect(Math.abs(m.factor - 1)).toBeGreaterThan(0.005);
  });
  it('noisy corners (0.5 px) and landmarks (1 px): 1 % RMS, 2.5 % at worst over 40 draws, within the expected error', () => {
    const { gauss } = rng(11);
    const [, R, t] = poses[1]!;
    const s = scene(R, t, 1.1);
    const errors: number[] = [];
    let expected = 0;
    for (let k = 0; k < 40; k++) {
      const corners = s.corners.map((p) => ({ x: p.x + 0.5 * gauss(), y: p.y + 0.5 * gauss() }));
      const landmarks = imageOf(K_720, s.joints, 1, gauss);
      const tracked = s.joints.map((p) => ({ x: p.x / 1.1, y: p.y / 1.1, z: p.z / 1.1 }));
      const m = handScaleFromCard(cardPoseFromCorners(corners, K_720), { joints: tracked, landmarks, factorInForce: 1 }, K_720);
      errors.push(m.factor / 1.1 - 1);
      expected = m.expectedError;
    }
    const rms = Math.sqrt(errors.reduce((a, e) => a + e * e, 0) / errors.length);
    expect(rms).toBeLessThan(0.01);
    expect(Math.max(...errors.map(Math.abs))).toBeLessThan(0.025);
    expect(rms).toBeLessThan(expected);
  });
  it('flags a card tilted against the palm, and a factor no hand has', () => {
    const [, R, t] = poses[0]!;
    const s = scene(R, t, 1);
    const landmarks = imageOf(K_720, s.joints);
    const tilted = handScaleFromCard(cardPoseFromCorners(s.corners, K_720), { joints: s.joints, landmarks, factorInForce: 1, palmNormal: mul(axisAngleMatrix(0.8, 0, 0), s.palmNormal) }, K_720);
    expect(tilted.plausible).toBe(false);
    expect(tilted.doubt).toMatch(/tilted/);
    // A printed box a third of the card's size: the card seems three times as far, so does the hand.
    const far = handScaleFromCard({ ...cardPoseFromCorners(s.corners, K_720), center: { x: 0, y: 0, z: 1500 } }, { joints: s.joints, landmarks, factorInForce: 1 }, K_720);
    expect(far.factor).toBeGreaterThan(HAND_FACTOR_RANGE[1]);
    expect(far.plausible).toBe(false);
    expect(far.doubt).toMatch(/average adult hand/);
  });
  it('rejects a hand without joints with invalid-argument', () => {
    const card = cardPoseFromCorners(scene(axisAngleMatrix(0, 0, 0), { x: 0, y: 0, z: 400 }, 1).corners, K_720);
    expect(() => handScaleFromCard(card, { joints: [], landmarks: [], factorInForce: 1 }, K_720)).toThrow(/21 joints/);
  });
});
