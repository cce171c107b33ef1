/**
 * Where a pair of glasses sits on a tracked face, and what the fit measures. Pure: runs in Node on recorded
 * landmarks. Convention (documented in docs/items/glasses.md): the frame's lens plane lies `vertexDistance`
 * (12 mm) in front of the iris plane, lens centres level with the pupils, the front tilted by the
 * pantoscopic angle; the temples splay from the hinges to rest just outside the head at ear level.
 */
import type { FaceState, FrameState } from '../../core/frame-state.js';
import { backProject } from '../../math/camera.js';
import { applyMat3, mulMat3, rodrigues } from '../../math/rotation.js';
import type { Intrinsics, Pose } from '../../math/types.js';
import { FACE, canonicalFace } from '../../tracking/canonical-face.js';
import type { GlassesFit, GlassesSize } from './spec.js';

export interface GlassesPlacement {
  /** Pose of the frame's local origin (bridge centre, lens plane) in the OpenCV camera frame, mm. */
  pose: Pose;
  /** Outward yaw of each temple about its hinge, radians (positive opens the temples). */
  templeSplay: number;
}

export interface GlassesFitReport {
  /** Face width at the ears' level (cheek contour 234-454), mm. */
  faceWidth: number;
  /** Distance between the pupils, mm. */
  pupillaryDistance: number;
  /** The selected size's total frame width, mm. */
  frameWidth: number;
  /** frameWidth - faceWidth, mm: negative means the frame is narrower than the face. */
  frameMinusFace: number;
  scaleSource: string;
}

/** Half the head's breadth in canonical millimetres (at the contour points 234 and 454). */
const CANONICAL_HEAD_HALF_WIDTH = 76.6;

export function placeGlasses(face: FaceState, size: GlassesSize, fit: GlassesFit, templeStraight: number): GlassesPlacement {
  const model = canonicalFace();
  const s = face.modelScale;
  const right = model[FACE.rightIrisCentre]!;
  const left = model[FACE.leftIrisCentre]!;
  // Frame origin in the head frame (metric mm): between the pupils, in front of them by the vertex distance.
  const local = {
    x: 0,
    y: (s * (right.y + left.y)) / 2 + fit.verticalOffset,
    z: (s * (right.z + left.z)) / 2 + fit.vertexDistance,
  };
  const r = face.pose.rotation;
  const offset = applyMat3(r, local);
  const tilt = rodrigues({ x: (fit.pantoscopicTilt * Math.PI) / 180, y: 0, z: 0 });
  const pose: Pose = {
    rotation: mulMat3(r, tilt),
    translation: { x: face.pose.translation.x + offset.x, y: face.pose.translation.y + offset.y, z: face.pose.translation.z + offset.z },
  };
  const headHalf = CANONICAL_HEAD_HALF_WIDTH * s;
  const splay = Math.atan2(headHalf + 2 - size.frameWidth / 2, templeStraight);
  const limit = (15 * Math.PI) / 180;
  return { pose, templeSplay: Math.max(-limit, Math.min(limit, splay)) };
}

/** Face width and pupillary distance from the observed landmarks, back-projected at the model's depth. */
export function measureFace(face: FaceState, k: Intrinsics): { faceWidth: number; pupillaryDistance: number } {
  const at = (id: number) => backProject(k, face.landmarks[id]!, face.points[id]!.z);
  const a = at(FACE.rightCheekContour);
  const b = at(FACE.leftCheekContour);
  const pd = Math.hypot(face.irisLeft.x - face.irisRight.x, face.irisLeft.y - face.irisRight.y, face.irisLeft.z - face.irisRight.z);
  return { faceWidth: Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z), pupillaryDistance: pd };
}

export function glassesFitReport(frame: FrameState, size: GlassesSize): GlassesFitReport | null {
  if (!frame.face) return null;
  const { faceWidth, pupillaryDistance } = measureFace(frame.face, frame.intrinsics);
  return {
    faceWidth,
    pupillaryDistance,
    frameWidth: size.frameWidth,
    frameMinusFace: size.frameWidth - faceWidth,
    scaleSource: frame.scale.source,
  };
}
