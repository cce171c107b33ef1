/**
 * The hand's metric scale from an ID-1 card held flat beside the fingers: the card's pose (its corners and
 * the intrinsics) gives the plane the hand lies in; the tracked hand's knuckles, placed by its PnP with the
 * scale factor in force, lie at some depth along their rays; the factor that puts them on the card's plane
 * is the hand's size over MediaPipe's average hand (`HandScaleInfo.factor`). Pure: tested in Node.
 *
 * Why depths and not lengths: a hand model scaled by s and solved by PnP against the same image lands
 * s times as far (pinhole), so the depth ratio is the scale ratio, whatever the focal length (both the
 * card's depth and the hand's scale with fx: an error in K cancels to first order).
 */
import { TryOnError } from '../core/errors.js';
import type { Intrinsics, Vec2, Vec3 } from '../math/types.js';
import type { CardPose } from './card-scale.js';

/** The knuckles (index, middle, ring and little MCP joints): the part of the hand a card beside the fingers is level with. */
export const HAND_CARD_KNUCKLES: readonly number[] = [5, 9, 13, 17];

/**
 * How far the card's plane may lie from the knuckles' (the card against the side of the index finger, or
 * under the fingers, is off the joints' plane by about half a finger's thickness), mm, one sigma.
 */
export const CARD_PLANE_OFFSET_SIGMA_MM = 8;

/** The factors a real hand can have: MediaPipe's average hand is an adult's; a child's hand is about 0.6 of it. */
export const HAND_FACTOR_RANGE: readonly [number, number] = [0.6, 1.45];

/** Largest angle between the card's plane and the palm's that counts as "flat beside the fingers", degrees. */
export const MAX_CARD_PALM_ANGLE_DEG = 35;

export interface HandCardScale {
  /** The hand's size over MediaPipe's average hand. */
  factor: number;
  /** Relative error of the factor, one sigma: the card's plane against the knuckles', and the card's pose. */
  expectedError: number;
  /** Depth of the card's plane at the knuckles over the knuckles' depth under the factor in force, per knuckle. */
  ratios: number[];
  /** Angle between the card's normal and the palm's, degrees (NaN without a palm normal). */
  cardPalmAngleDeg: number;
  /** Whether the factor lies in `HAND_FACTOR_RANGE` and the card lies flat with the palm. */
  plausible: boolean;
  /** Why not, in the shopper's terms (English; the viewer shows its own messages). */
  doubt?: string;
}

const dot = (a: Vec3, b: Vec3): number => a.x * b.x + a.y * b.y + a.z * b.z;

/**
 * The hand's scale factor from the card's pose. `joints`: the tracked hand's 21 camera-frame joints (mm)
 * under `factorInForce`; `landmarks`: its 21 image landmarks (px, the rays the joints lie on); `palmNormal`:
 * a unit normal of the palm (either side), for the flatness check.
 */
export function handScaleFromCard(
  card: Pick<CardPose, 'center' | 'normal' | 'sigma'>,
  hand: { joints: readonly Vec3[]; landmarks: readonly Vec2[]; factorInForce: number; palmNormal?: Vec3 },
  K: Intrinsics,
): HandCardScale {
  if (!(hand.factorInForce > 0) || hand.joints.length < 21 || hand.landmarks.length < 21) {
    throw new TryOnError('invalid-argument', 'handScaleFromCard: a tracked hand (21 joints and landmarks) and its factor in force are needed.');
  }
  const n = card.normal;
  const nc = dot(n, card.center);
  const ratios: number[] = [];
  for (const i of HAND_CARD_KNUCKLES) {
    const p = hand.landmarks[i]!;
    // The ray through the knuckle's pixel (z = 1) meets the card's plane at depth t.
    const ray = { x: (p.x - K.cx) / K.fx, y: (p.y - K.cy) / K.fy, z: 1 };
    const t = nc / dot(n, ray);
    const z = hand.joints[i]!.z;
    if (Number.isFinite(t) && t > 0 && z > 0) ratios.push(t / z);
  }
  if (ratios.length < 3) {
    throw new TryOnError('scale-failed', 'The card\'s plane does not cross the hand\'s knuckles: hold the card flat, in the plane of your hand, beside your fingers.');
  }
  const sorted = [...ratios].sort((a, b) => a - b);
  const ratio = sorted.length % 2 ? sorted[sorted.length >> 1]! : (sorted[sorted.length / 2 - 1]! + sorted[sorted.length / 2]!) / 2;
  const factor = hand.factorInForce * ratio;
  const depth = card.center.z;
  // The card's plane against the knuckles' (a few mm either way) and the pose's own depth error.
  const poseRel = Number.isFinite(card.sigma?.mmPerPixelRel) ? card.sigma.mmPerPixelRel : 0.005;
  const expectedError = Math.hypot(CARD_PLANE_OFFSET_SIGMA_MM / depth, poseRel);
  let cardPalmAngleDeg = NaN;
  if (hand.palmNormal) {
    const c = Math.abs(dot(n, hand.palmNormal)) / (Math.hypot(n.x, n.y, n.z) * Math.hypot(hand.palmNormal.x, hand.palmNormal.y, hand.palmNormal.z));
    cardPalmAngleDeg = (Math.acos(Math.min(1, c)) * 180) / Math.PI;
  }
  let doubt: string | undefined;
  if (cardPalmAngleDeg > MAX_CARD_PALM_ANGLE_DEG) doubt = `the card is tilted ${Math.round(cardPalmAngleDeg)} degrees against your hand: hold it flat, in the plane of your palm`;
  else if (!(factor >= HAND_FACTOR_RANGE[0] && factor <= HAND_FACTOR_RANGE[1])) {
    doubt = `the card puts your hand at ${factor.toFixed(2)} times an average adult hand, which no hand is: the outline found is probably not the card's outer edge`;
  }
  return { factor, expectedError, ratios, cardPalmAngleDeg, plausible: !doubt, ...(doubt ? { doubt } : {}) };
}
