/**
 * truesize-tryon: virtual try-on at true physical size. This entry has no side effects (safe to import
 * during server-side rendering); `import 'truesize-tryon/define'` registers the elements.
 */
export { TryOnError, isTryOnError } from './core/errors.js';
export type { TryOnErrorCode, TryOnErrorOptions } from './core/errors.js';
export type * from './core/events.js';
export type * from './core/frame-state.js';
export { OFFICIAL_MODEL_URLS, OFFICIAL_OPENCV_URL, OFFICIAL_WASM_BASE, assetUrls } from './core/assets.js';
export type { GrayImage, Intrinsics, Pose, Vec2, Vec3 } from './math/types.js';
export { priorIntrinsics, rescaleIntrinsics, horizontalFovDeg, projectPoint, landmarkToPixel, PRIOR_HORIZONTAL_FOV_DEG } from './math/camera.js';
export { projectionFromIntrinsics, viewIntrinsics, imageToView, imagePointToView, viewPointToImage } from './math/projection.js';
export type { ObjectFit, ViewLayout } from './math/projection.js';
export { OneEuroFilter } from './math/one-euro.js';
export type { OneEuroOptions } from './math/one-euro.js';
export type * from './items/contract.js';
export { registerItemType, registeredItemTypes, loadItemPlugin } from './items/registry.js';
export { poseToMatrix } from './render/pose-matrix.js';
export * as specValidation from './items/spec-validation.js';
export { canonicalFace, FACE, DEFAULT_IRIS_DIAMETER_MM } from './tracking/canonical-face.js';
export { createProfileStore, cameraKey, toIntrinsics } from './storage/index.js';
export type * from './storage/index.js';
export { TryOnViewer } from './elements/viewer.js';
export type { ViewerStatus } from './elements/viewer.js';
export type { CalibrateOptions, CalibrationProgress, CalibrationResult } from './elements/calibration-flow.js';
export type { CardScaleOptions, CardScaleResult, HandScaleResult } from './elements/card-flow.js';
export { TryOnSizePicker } from './elements/size-picker.js';
export { TryOnMeasurement } from './elements/measurement-input.js';
export { TryOnCompare } from './elements/compare-view.js';
export { registerMessages, loadMessages, registeredLanguages, messagesOf, MESSAGE_KEYS } from './elements/messages.js';
export type { MessageKey, Messages } from './elements/messages.js';
export type { MeasurementsChange, SnapshotOptions } from './elements/viewer.js';
export type { Stage } from './render/stage.js';

import type { TryOnViewer } from './elements/viewer.js';
import type { TryOnSizePicker } from './elements/size-picker.js';
import type { TryOnMeasurement } from './elements/measurement-input.js';
import type { TryOnCompare } from './elements/compare-view.js';
import type { TryOnEventMap } from './core/events.js';
declare global {
  interface HTMLElementTagNameMap {
    'tryon-viewer': TryOnViewer;
    'tryon-size-picker': TryOnSizePicker;
    'tryon-measurement': TryOnMeasurement;
    'tryon-compare': TryOnCompare;
  }
  // The viewer's events bubble and are composed: listeners on document or a parent are typed too.
  interface GlobalEventHandlersEventMap extends TryOnEventMap {}
}
