/**
 * The ring's fit: the finger's breadth at the ring position in mm, its source and expected error, and the
 * recommended size in the product's size system. Pure (Node-tested).
 */
import { projectPoint, type FitVerdict, type FrameState, type GrayImage, type HandState, type Intrinsics, type Vec2 } from '../../plugin.js';
import { measureBreadth, pxToMm, type BreadthMeasure } from './measure.js';
import { PROXIMAL_PHALANX, type RingPlacement } from './placement.js';
import { SYSTEM_INFO, nearestSizeLabel, type RingSizeSystem } from './sizes.js';
import type { RingFinger, RingSize } from './spec.js';

/**
 * Average adult finger breadths at the ring position (base of the proximal phalanx), mm: the expected
 * breadth that sizes the search window (not a measurement). Roughly the proximal-phalanx breadths of
 * Greiner 1991 (NATICK/TR-92/011) as quoted in docs/hands.md, a little under the PIP breadths.
 */
export const AVERAGE_FINGER_BREADTH_MM: Readonly<Record<RingFinger, number>> = { thumb: 21, index: 18, middle: 18, ring: 17, little: 15 };

/** The palm (or back) must face the camera within this |cos| for a breadth to be read (about 55 degrees). */
export const MIN_FACE_ON = 0.57;

export type RingMeasureSource = 'hand-image' | 'mask';

export interface FingerMeasure {
  /** The finger's breadth at the ring position, mm. */
  breadth: number;
  /** One sigma, mm: the hand scale's error and the edges' scatter and resolution. */
  uncertainty: number;
  /** Which image was read. */
  image: RingMeasureSource;
  /** Where the scale comes from (the hand's `scale.source`). */
  scaleSource: HandState['scale']['source'];
  px: BreadthMeasure;
  depth: number;
}

/** The fingers in order across the hand. */
const FINGER_ROW: readonly RingFinger[] = ['thumb', 'index', 'middle', 'ring', 'little'];

/** The proximal phalanges (MCP, PIP landmarks) of the fingers beside `finger` (the breadth search stops between them). */
export function neighbourFingers(finger: RingFinger): (readonly [number, number])[] {
  const i = FINGER_ROW.indexOf(finger);
  return [FINGER_ROW[i - 1], FINGER_ROW[i + 1]].filter((f): f is RingFinger => !!f).map((f) => PROXIMAL_PHALANX[f]);
}

/** The image to read a finger from: the hand's own grey crop when the host supplies one, else the person mask. */
export function measureImage(frame: FrameState, hand: HandState): { image: GrayImage; source: RingMeasureSource } | null {
  if (hand.image) return { image: hand.image, source: 'hand-image' };
  const m = frame.segmentation;
  if (!m) return null;
  return { image: { width: m.width, height: m.height, data: m.data, scale: frame.imageSize.width / m.width }, source: 'mask' };
}

/**
 * How the finger's sections search, at the ring's depth: the px per mm there, the expected half-breadth (an
 * average finger of that kind times the hand's scale) and the neighbouring fingers' centre lines, where each
 * side's search ends. Shared by the breadth and the webs.
 */
export function fingerSearch(K: Intrinsics, hand: HandState, placement: RingPlacement, finger: RingFinger): { pxPerMm: number; expectedHalfPx: number; neighbours: (readonly [Vec2, Vec2])[] } {
  const c = projectPoint(K, placement.centre);
  const c2 = projectPoint(K, { x: placement.centre.x + 1, y: placement.centre.y, z: placement.centre.z });
  const pxPerMm = Math.hypot(c2.x - c.x, c2.y - c.y);
  const lm = hand.landmarks;
  return {
    pxPerMm,
    expectedHalfPx: (AVERAGE_FINGER_BREADTH_MM[finger] * hand.scale.factor * pxPerMm) / 2,
    neighbours: neighbourFingers(finger).map(([a, b]) => [lm[a]!, lm[b]!] as const),
  };
}

/**
 * Measures the finger the ring is on, on sections from `position` - 0.05 to + 0.2 of the phalanx. Null when the hand is edge-on, no image is available or the edges are unclear. */
export function measureFinger(
  frame: { intrinsics: Intrinsics; segmentation: FrameState['segmentation']; imageSize: FrameState['imageSize'] },
  hand: HandState,
  placement: RingPlacement,
  finger: RingFinger,
  iMcp: number,
  iPip: number,
  position = 0.5,
): FingerMeasure | null {
  if (placement.faceOn < MIN_FACE_ON) return null;
  const src = measureImage(frame as FrameState, hand);
  if (!src) return null;
  const K = frame.intrinsics;
  const depth = placement.centre.z;
  const lm = hand.landmarks;
  const { expectedHalfPx, neighbours } = fingerSearch(K, hand, placement, finger);
  const px = measureBreadth(src.image, lm[iMcp]!, lm[iPip]!, {
    expectedHalfPx,
    neighbours,
    // From just before the band to a little past it: where the ring sits, clear of the webs and knuckle.
    from: Math.max(0.05, position - 0.05),
    to: Math.min(0.9, position + 0.2),
    minGradient: src.source === 'mask' ? 12 : 2,
  });
  if (!px) return null;
  const breadth = pxToMm(px.breadthPx, px.across, depth, K);
  const edgePx = Math.hypot(px.spreadPx / Math.sqrt(px.sections), 0.3 * px.pixelPitch);
  const rel = Math.hypot(hand.scale.expectedError, edgePx / px.breadthPx);
  return { breadth, uncertainty: breadth * rel, image: src.source, scaleSource: hand.scale.source, px, depth };
}

export interface RingFitAdvice {
  fit: FitVerdict;
  /** The product size nearest the fitting diameter. */
  recommendedSize: string;
  /** The fitting inner diameter, mm, and its one sigma. */
  fittingDiameter: number;
  fittingUncertainty: number;
  /** The nearest size on the system's scale (`6.75`, `M½`), which the product may not stock. */
  systemSize: string;
  advice: string;
}

/**
 * The size verdict: the fitting inner diameter is the breadth x `diameterPerBreadth`; the recommended size
 * is the product's size nearest to it (a tie goes to the larger); the selected size is `small` or `large`
 * only when it is off by more than the measurement's one sigma and half a size step.
 */
export function ringAdvice(m: Pick<FingerMeasure, 'breadth' | 'uncertainty' | 'scaleSource'>, selected: RingSize, sizes: readonly RingSize[], system: RingSizeSystem, diameterPerBreadth: number, fingerName = 'finger'): RingFitAdvice {
  const d = m.breadth * diameterPerBreadth;
  const sigma = m.uncertainty * diameterPerBreadth;
  let best = sizes[0]!;
  for (const s of sizes) {
    const e = Math.abs(s.innerDiameter - d), eb = Math.abs(best.innerDiameter - d);
    if (e < eb - 1e-9 || (Math.abs(e - eb) <= 1e-9 && s.innerDiameter > best.innerDiameter)) best = s;
  }
  const diff = selected.innerDiameter - d;
  const tolerance = sigma + 0.2;
  const fit: FitVerdict = diff < -tolerance ? 'small' : diff > tolerance ? 'large' : 'good';
  const label = SYSTEM_INFO[system].label;
  const systemSize = nearestSizeLabel(system, d);
  const how = m.scaleSource === 'card' ? 'measured with the card' : m.scaleSource === 'profile' ? 'from your saved hand size' : 'estimated from an average hand size; hold a card by your fingers to measure it';
  // A selected size already the nearest stocked one, yet off: the product has nothing closer to offer.
  const edge = best.id === selected.id ? (fit === 'small' ? 'largest' : 'smallest') : null;
  const verdict = fit === 'good' ? `${selected.label} should fit`
    : edge ? `${selected.label} looks too ${fit}, and it is this ring's ${edge} size`
    : `${selected.label} looks too ${fit}; try ${best.label}`;
  const advice = `Your ${fingerName} is about ${m.breadth.toFixed(1)} ± ${m.uncertainty.toFixed(1)} mm across (${how}): ${label} ${systemSize}. ${verdict}.`;
  return { fit, recommendedSize: best.id, fittingDiameter: d, fittingUncertainty: sigma, systemSize, advice };
}
