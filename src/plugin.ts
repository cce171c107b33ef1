/**
 * `truesize-tryon/plugin`: everything an item plugin imports besides three. The built-in types (glasses and
 * the rest under src/items/) use nothing else, and neither should a third-party plugin (a test enforces it
 * for src/items/). No side effects: safe to import anywhere.
 */
// The contract and the data a plugin sees.
export type * from './items/contract.js';
export type * from './core/fit.js';
export type {
  BodyState, FaceState, FrameState, HandScaleInfo, HandScaleSource, HandState, IntrinsicsSource, ScaleInfo, ScaleSource,
  SegmentationMask, TrackerKind, TrackerNeeds,
} from './core/frame-state.js';
export type { GrayImage, Intrinsics, Pose, Vec2, Vec3 } from './math/types.js';
export type * from './physics/world.js';
export { TryOnError, isTryOnError } from './core/errors.js';
export type { TryOnErrorCode } from './core/errors.js';

// Pose and camera helpers: metric poses (OpenCV camera frame) to scene matrices, rotations, projection.
export { poseToMatrix, pointToScene } from './render/pose-matrix.js';
export { applyMat3, axisAngle, identity3, mat3FromQuaternion, mulMat3, quaternionFromMat3, rodrigues, rotationFromRows, transpose3 } from './math/rotation.js';
export type { Mat3 } from './math/rotation.js';
export { backProject, projectPoint } from './math/camera.js';
// The canonical face (MediaPipe's average face, mm) and its named landmarks, for face anchors.
export { canonicalFace, FACE } from './tracking/canonical-face.js';
// Head anchors (hat line, ear lobes, crown...) of the generic head model aligned to the canonical face:
// data only, no mesh download (docs/head-model.md).
export { HEAD_ANCHOR_NAMES, hatLine, hatLineLocal, headAnchor, headAnchorLocal, headPointToCamera, headSize } from './render/head-anchors.js';
export type { HatLine, HeadAnchorName, HeadPlacement } from './render/head-anchors.js';
// MediaPipe's hand landmark indices.
export { HAND } from './tracking/hand/landmarks.js';

// Spec validation with JSON paths and unknown-field warnings.
export * as specValidation from './items/spec-validation.js';
export type { SpecWarning } from './items/spec-validation.js';

// Occluders a plugin builds itself.
export { createOccluderMaterial } from './render/occluder-material.js';
