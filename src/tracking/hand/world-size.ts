/**
 * MediaPipe's world hand brought to one size, so that the hand's scale factor is a property of the hand and
 * not of the view.
 *
 * MediaPipe's world landmarks are meant to be an average adult hand: their size carries no information
 * about the shopper's hand (the hand's scale factor, `HandScaleInfo.factor`, does). But the network's
 * world hand changes size with the view. The palm's seven edges (wrist to each MCP, MCP to MCP) sum to:
 * - on the sample photos (assets/media/hands, HandLandmarker full, IMAGE mode): 397-463 mm on twelve palms
 *   and raised hands (mirrored or not), and 241-324 mm on the backs of the two hands of
 *   hands_dorsal_spread.jpg (which it also reads as edge-on);
 * - on the rigged hand rendered at nine known poses (test/browser/ring-rendered.test.js and
 *   watch-rendered.test.js), whose own palm is 418.5 mm: 419-475 mm on palm and side views, 316-364 mm
 *   on back views.
 * A palm does not shrink by a quarter when it turns over, and PnP puts a hand model that small a quarter
 * too near, so every length on it reads a quarter short (the dorsal photo's ring fingers read 11.4 mm
 * across under the prior) and a card's factor measured on the palm is a quarter off on the back.
 *
 * So the world landmarks are rescaled to a palm of `WORLD_PALM_MM` before the hand's factor applies (the
 * tracker takes the median of a track's recent frames). On the renders, the factor a card gives then lies
 * within 0.888-1.003 over the nine poses (standard deviation 3.8 %; before: 0.82-1.37, 16 %), and the
 * prior's depth is 0.3-12.6 % off (before: up to 27 %). What remains is the shape MediaPipe gives each view
 * (`WORLD_VIEW_ERROR`).
 */
import type { Vec3 } from '../../math/types.js';
import { HAND } from './landmarks.js';

/** The palm's edges whose lengths sum to the world hand's size: wrist to the four MCPs, and MCP to MCP. */
const PALM_EDGES: readonly (readonly [number, number])[] = [
  [HAND.wrist, HAND.indexMcp], [HAND.wrist, HAND.middleMcp], [HAND.wrist, HAND.ringMcp], [HAND.wrist, HAND.pinkyMcp],
  [HAND.indexMcp, HAND.middleMcp], [HAND.middleMcp, HAND.ringMcp], [HAND.ringMcp, HAND.pinkyMcp],
];

/**
 * The average hand's palm (the seven edges' sum), mm: the middle of the 397-463 mm that MediaPipe gives
 * palms on the sample photos, the views it reads best, so that factor 1 stays what it was there.
 */
export const WORLD_PALM_MM = 430;

/**
 * Relative error (one sigma) of a hand's lengths from the shape MediaPipe gives each view, even at one
 * size: the spread of the card's factor over the nine rendered poses (3.8 %), rounded up. Added in
 * quadrature to the hand scale's own error (a card measured in one pose is used in others).
 */
export const WORLD_VIEW_ERROR = 0.04;

/** The sum of the world palm's seven edges, mm (NaN without 21 points). */
export function worldPalmMm(world: readonly Vec3[]): number {
  if (world.length < 21) return NaN;
  let s = 0;
  for (const [a, b] of PALM_EDGES) s += Math.hypot(world[a]!.x - world[b]!.x, world[a]!.y - world[b]!.y, world[a]!.z - world[b]!.z);
  return s;
}

/**
 * The factor the world landmarks take before the hand's scale factor: `WORLD_PALM_MM` over `palmMm` (the
 * world palm, for example a track's median of recent frames); 1 for a palm that is not a positive number.
 */
export function worldSizeCorrection(palmMm: number): number {
  return palmMm > 0 && Number.isFinite(palmMm) ? WORLD_PALM_MM / palmMm : 1;
}
