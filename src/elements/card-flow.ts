/**
 * Measuring the shopper's face scale with an ID-1 card (85.60 x 53.98 mm) held flat against the forehead.
 * The viewer freezes a frame, finds the card's quadrilateral above the eyes (opencv.js, loaded only
 * here), shows it with four draggable corner handles so the shopper can fix an unsure detection, and turns
 * the confirmed corners into the iris diameter and pupillary distance in millimetres.
 *
 * This module holds the types and the entry points; the measurement and the corner editor
 * (card-measure.ts) load on the first `measureCardScale()`, with the detector, so they stay out of the
 * first load.
 */
import type { FaceState, FrameState } from '../core/frame-state.js';
import type { ViewLayout } from '../math/projection.js';
import type { Intrinsics, Vec2 } from '../math/types.js';
import type { FaceScale } from '../calibration/card-scale.js';
import type { CardDetectResult, Rect } from '../calibration/card-detect.js';

export interface CardScaleOptions {
  /**
   * Skip the corner editor when the measurement is beyond doubt: detection confidence >= `autoConfirmConfidence`,
   * the card consistent with the tracked face (distance and orientation) and a plausible iris. In doubt the
   * editor opens anyway. Default false.
   */
  autoConfirm?: boolean;
  /** Default 0.8. */
  autoConfirmConfidence?: number;
  /** Cancels (rejects with `aborted`). */
  signal?: AbortSignal;
  /** Store the measured scale for this camera (default true). */
  store?: boolean;
}

export interface CardScaleResult extends FaceScale {
  /** The corners used (TL, TR, BR, BL), image pixels. */
  corners: [Vec2, Vec2, Vec2, Vec2];
  /** Detection confidence 0..1 (0 when the shopper placed the corners by hand). */
  detectionConfidence: number;
  /** Whether the shopper moved a corner. */
  adjusted: boolean;
  measuredAt: string;
}

export interface CardFlowHost {
  container: HTMLElement;
  /** The current frame's pixels, its face landmarks (pixels) and intrinsics. */
  snapshot(): { image: ImageData; frame: FrameState } | null;
  layout(): ViewLayout;
  openCVUrl: string;
}

/** What `measureCardOnFrame` concluded about one frozen frame. */
export interface CardFrameMeasurement {
  /**
   * 'measured': a confident card, consistent with the tracked face, giving a plausible iris;
   * 'doubtful': a card was found but something disagrees (low confidence, inconsistent with the face,
   * implausible iris): the shopper should check the corners; 'not-found': no card.
   */
  status: 'measured' | 'doubtful' | 'not-found';
  /** Why the measurement is doubtful or missing, in the shopper's terms. */
  reason?: string;
  detection: CardDetectResult;
  /** The detected corners, or a card-sized box on the forehead to start the editor from. */
  corners: [Vec2, Vec2, Vec2, Vec2];
  /** The forehead search region used (pixels). */
  region: Rect;
  /** The face scale from the detected corners (null when no card was found or the pose failed). */
  scale: FaceScale | null;
}

/**
 * Detects the card on one frozen frame and measures the face scale from it: what `measureCardScale()` does
 * before (or instead of) the corner editor. `face` is the tracked face (its landmarks, pose and iris
 * centres give the search region and the expected card distance and orientation).
 */
export async function measureCardOnFrame(
  image: ImageData,
  face: Pick<FaceState, 'landmarks' | 'pose' | 'irisRight' | 'irisLeft'>,
  K: Intrinsics,
  options: { openCVUrl: string; minConfidence?: number; debug?: (message: string) => void },
): Promise<CardFrameMeasurement> {
  return (await import('./card-measure.js')).measureCardOnFrame(image, face, K, options);
}

/** `measureHandScale()`'s result: the hand's size from a card held flat beside the fingers. */
export interface HandScaleResult {
  /** The hand's size over MediaPipe's average adult hand (`HandScaleInfo.factor`). */
  factor: number;
  /** Relative error of the factor, one sigma (the card's plane against the knuckles', the card's pose). */
  expectedError: number;
  /** Angle between the card's plane and the palm's, degrees. */
  cardPalmAngleDeg: number;
  /** The corners used (TL, TR, BR, BL), image pixels. */
  corners: [Vec2, Vec2, Vec2, Vec2];
  /** Detection confidence 0..1 (0 when the shopper placed the corners by hand). */
  detectionConfidence: number;
  /** Whether the shopper moved a corner. */
  adjusted: boolean;
  measuredAt: string;
}

/**
 * Measures the hand's scale on the current frame (taken now, before the measurement's code loads): the
 * card beside the fingers of the tracked hand, the corner editor unless `autoConfirm` and beyond doubt.
 */
export async function runHandCardFlow(host: CardFlowHost, options: CardScaleOptions = {}): Promise<HandScaleResult> {
  const shot = host.snapshot();
  return (await import('./card-measure.js')).runHandCardFlow(host, shot, options);
}

/**
 * Measures the face scale on the current frame (taken now, before the measurement's code loads),
 * opening the corner editor unless `autoConfirm` and the measurement is beyond doubt.
 */
export async function runCardFlow(host: CardFlowHost, options: CardScaleOptions = {}): Promise<CardScaleResult> {
  const shot = host.snapshot();
  return (await import('./card-measure.js')).runCardFlow(host, shot, options);
}
