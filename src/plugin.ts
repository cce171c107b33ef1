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
  SegmentationMask, ShopperMeasurements, TrackerKind, TrackerNeeds,
} from './core/frame-state.js';
export type { GrayImage, Intrinsics, Pose, Vec2, Vec3 } from './math/types.js';
export type * from './physics/world.js';
export { TryOnError, isTryOnError } from './core/errors.js';
export type { TryOnErrorCode } from './core/errors.js';

// Pose and camera helpers: metric poses (OpenCV camera frame) to scene matrices, rotations, projection.
export { poseToMatrix, pointToScene } from './render/pose-matrix.js';
// Frees an object's meshes (geometries and materials): what an item's dispose() does with its own.
export { disposeTree } from './render/dispose-tree.js';
export { holdModel } from './render/hold-model.js';
export { applyMat3, axisAngle, identity3, mat3FromQuaternion, mulMat3, quaternionFromMat3, rodrigues, rotationFromRows, transpose3 } from './math/rotation.js';
export type { Mat3 } from './math/rotation.js';
export { backProject, projectPoint } from './math/camera.js';
// The canonical face (MediaPipe's average face, mm), its named landmarks for face anchors, and the head's yaw.
export { canonicalFace, FACE, headYawDeg } from './tracking/canonical-face.js';

/**
 * The canonical face mesh's 898 triangles, 3 indices each into the 468 canonical vertices (counter-clockwise
 * seen from the front, +z), loaded lazily: the chunk the head occluder also loads (render/face-mesh-data.ts).
 */
export async function faceTriangles(): Promise<Uint16Array> {
  const { FACE_TRIANGLES_B64, FACE_TRIANGLE_COUNT } = await import('./render/face-mesh-data.js');
  const bin = atob(FACE_TRIANGLES_B64);
  const index = new Uint16Array(FACE_TRIANGLE_COUNT * 3);
  let acc = 0, bits = 0, o = 0;
  for (let i = 0; i < bin.length && o < index.length; i++) {
    acc |= bin.charCodeAt(i) << bits;
    bits += 8;
    while (bits >= 9 && o < index.length) {
      index[o++] = acc & 0x1ff;
      acc >>>= 9;
      bits -= 9;
    }
  }
  return index;
}
// Head anchors (hat line, ear lobes, crown...) of the generic head model aligned to the canonical face:
// data only, no mesh download (docs/head-model.md).
export { HEAD_ANCHOR_NAMES, hatLine, hatLineLocal, headAnchor, headAnchorLocal, headPointToCamera, headSize } from './render/head-anchors.js';
export type { HatLine, HeadAnchorName, HeadPlacement } from './render/head-anchors.js';
// MediaPipe's hand landmark indices.
export { HAND } from './tracking/hand/landmarks.js';
// The back-of-hand normal and the hand an item is worn on (rings, watches).
export { dorsalNormal, pickHand } from './tracking/hand/hand-side.js';

// Spec validation with JSON paths and unknown-field warnings.
export * as specValidation from './items/spec-validation.js';
export type { SpecWarning } from './items/spec-validation.js';

// Occluders a plugin builds itself.
export { createOccluderMaterial } from './render/occluder-material.js';
