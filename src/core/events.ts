/** The viewer's events: CustomEvents that bubble and are composed, named `tryon-*`. */
import type { TryOnErrorCode } from './errors.js';
import type { IntrinsicsSource, ScaleSource } from './frame-state.js';
import type { FitReport } from './fit.js';
import type { Intrinsics } from '../math/types.js';

export type TrackingState = 'idle' | 'searching' | 'tracking' | 'lost';

export interface TryOnReadyDetail {
  /** The source image size in pixels. */
  width: number;
  height: number;
  source: 'camera' | 'image' | 'video';
  intrinsicsSource: IntrinsicsSource;
}

export interface TryOnSizeChangeDetail {
  productId: string;
  /** The previous size id (null on the first mount). */
  from: string | null;
  to: string;
}

export interface TryOnTrackingChangeDetail {
  state: TrackingState;
  /**
   * Why a detection was not used, when it was not: `too-small`, `hand-overlap`, `implausible-shape`, or
   * `unconfirmed` (a new face is shown once it persists for three consecutive frames).
   */
  reason?: string;
}

export interface TryOnErrorDetail {
  code: TryOnErrorCode;
  message: string;
  path?: string;
  url?: string;
}

/** Codes of non-fatal warnings (`tryon-warning`). Stable, like error codes: pages may branch on them. */
export type TryOnWarningCode =
  /** The mounted spec has a field no validator reads (often a misspelling); it was ignored. */
  | 'unknown-spec-field'
  /**
   * A tracker an item can do without (the segmentation or pose model) failed to load (`url`); the item
   * goes on without it (a watch is placed from the hand landmarks alone).
   */
  | 'tracker-unavailable';

/** Something the page should fix that did not stop the try-on. */
export interface TryOnWarningDetail {
  code: TryOnWarningCode;
  message: string;
  /** The product the warning is about. */
  productId?: string;
  /** JSON path of the ignored field, for `unknown-spec-field` (for example `sizes[0].templeLenght`). */
  path?: string;
  /** The nearest known field name at that place, when one is close (edit distance). */
  suggestion?: string;
  /** For `tracker-unavailable`: the model that failed to load. */
  url?: string;
}

/**
 * A still photo (`src` an image) has been tracked on all its frames: the face filters and the scale median
 * have settled, so `frameState` and `fitReport` hold what the photo gives. Fires again after the photo is
 * tracked anew (another `src`, `setSize()`, a new calibration or scale).
 */
export interface TryOnPhotoTrackedDetail {
  /** The photo's URL (the `src` attribute; a blob: URL for a photo picked from a file). */
  src: string;
  /** The photo's size in pixels. */
  width: number;
  height: number;
  /** How many times the still was tracked. */
  frames: number;
  /** Whether a face was tracked on the last frame (the tracking state is then `tracking`). */
  faceFound: boolean;
  tracking: TrackingState;
  intrinsicsSource: IntrinsicsSource;
}

export interface TryOnFitDetail extends FitReport {
  productId: string;
  sizeId: string;
  scaleSource: ScaleSource;
}

/** The intrinsics in force (fx, fy, cx, cy in pixels of a width x height image) and their sources. */
export interface TryOnCalibrationChangeDetail extends Omit<Intrinsics, 'k1' | 'k2'> {
  /** Where the intrinsics in force come from now. */
  intrinsicsSource: IntrinsicsSource;
  /** One-sigma uncertainty of fx in pixels, when calibrated. */
  fxStd?: number;
  /** fxStd / fx, when calibrated. */
  relativeStd?: number;
  scaleSource: ScaleSource;
  /** Expected relative error of metric lengths from the scale source (one sigma). */
  scaleExpectedError: number;
}

export interface TryOnEventMap {
  'tryon-ready': CustomEvent<TryOnReadyDetail>;
  'tryon-size-change': CustomEvent<TryOnSizeChangeDetail>;
  'tryon-tracking-change': CustomEvent<TryOnTrackingChangeDetail>;
  'tryon-error': CustomEvent<TryOnErrorDetail>;
  'tryon-warning': CustomEvent<TryOnWarningDetail>;
  'tryon-photo-tracked': CustomEvent<TryOnPhotoTrackedDetail>;
  'tryon-fit': CustomEvent<TryOnFitDetail>;
  'tryon-calibration-change': CustomEvent<TryOnCalibrationChangeDetail>;
  'tryon-measurements-change': CustomEvent<TryOnMeasurementsChangeDetail>;
}

/**
 * `tryon-measurements-change`: the shopper's measurements in force changed (tape measurements set or
 * cleared, the hand's size measured with a card or cleared, or read back from the device's storage when the
 * viewer connected). mm; a measure not given is absent.
 */
export interface TryOnMeasurementsChangeDetail {
  headCircumference?: number;
  wristCircumference?: number;
  /** The shopper's hand size over an average adult hand, measured with a card (`measureHandScale()`), when there is one. */
  handScale?: { factor: number; expectedError: number; source: 'card' };
  /** Whether they are kept on this device: false when storage failed (then they last for this page only). */
  stored: boolean;
}

export type TryOnEventName = keyof TryOnEventMap;
export type TryOnEventDetail<K extends TryOnEventName> = TryOnEventMap[K] extends CustomEvent<infer D> ? D : never;
