/**
 * `truesize-tryon/calibration`: camera intrinsics from a waving hand, metric scale from an ID-1 card, and
 * light normalisation. Pure TypeScript that runs in Node and browsers; opencv.js loads lazily and only for
 * the planar baseline and card detection.
 */
export * from './solve-intrinsics.js';
export { refineLandmarks } from './landmark-refine.js';
export type { GrayImage, RefineOptions, RefineResult } from './landmark-refine.js';
export { PALM_POINTS, withPalmPoints } from './palm-points.js';
export { loadOpenCV } from './opencv.js';
export { normalizeLight, normalizedLightCopy, meanLuma, isDim, lightGain, LIGHT_DEFAULTS } from '../tracking/light.js';
export type { ImageLike, LightOptions, LightResult } from '../tracking/light.js';
export { cardPriorFromFace, detectCard, foreheadRegion, orderCorners, priorOutline } from './card-detect.js';
export type { CardDetectOptions, CardDetectResult, CardDetection, CardMiss, CardPrior, CardQuad, Rect } from './card-detect.js';
export { ID1_CARD_MM, IRIS_CENTRE_SIGMA_REL, cardPoseFromCorners, faceScaleFromCard, irisFromFaceLandmarks } from './card-scale.js';
export { calibrateFromCardViews, cardTilt, cardTiltDeg } from './card-calibration.js';
export type { CardCalibrationOptions, CardCalibrationResult, CardCalibrationView, CardViewSolution } from './card-calibration.js';
export type { CardCorners, CardPose, CardPoseOptions, FaceScale, FaceScaleOptions } from './card-scale.js';
export { CalibrationCapture, TILT_DIRECTIONS } from './capture.js';
export type { CaptureOptions, FrameVerdict, FrameVerdictReason, HandObservation, TiltDirection } from './capture.js';
