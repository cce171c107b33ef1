/** The viewer's events: CustomEvents that bubble and are composed, named `tryon-*`. */
import type { TryOnErrorCode } from './errors.js';
import type { IntrinsicsSource, ScaleSource } from './frame-state.js';
import type { FitReport } from '../items/contract.js';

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

export interface TryOnFitDetail extends FitReport {
  productId: string;
  sizeId: string;
  scaleSource: ScaleSource;
}

export interface TryOnCalibrationChangeDetail {
  /** Where the intrinsics in force come from now. */
  intrinsicsSource: IntrinsicsSource;
  fx: number;
  fy: number;
  cx: number;
  cy: number;
  width: number;
  height: number;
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
  'tryon-fit': CustomEvent<TryOnFitDetail>;
  'tryon-calibration-change': CustomEvent<TryOnCalibrationChangeDetail>;
}

export type TryOnEventName = keyof TryOnEventMap;
export type TryOnEventDetail<K extends TryOnEventName> = TryOnEventMap[K] extends CustomEvent<infer D> ? D : never;
