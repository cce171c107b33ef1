/**
 * Where a pair of glasses sits on a tracked face, and what the fit measures. Pure: runs in Node on recorded
 * landmarks. Convention (documented in docs/items/glasses.md): the frame's lens plane lies `vertexDistance`
 * (12 mm) in front of the iris plane, lens centres level with the pupils, the front tilted by the
 * pantoscopic angle (the front only); the temples run from the hinges to the ear-top points of the head.
 */
import { FACE, applyMat3, canonicalFace, mulMat3, rodrigues, transpose3, type FaceState, type Pose, type Vec3 } from '../../plugin.js';
import type { GlassesFit, GlassesSize } from './spec.js';

export interface GlassesPlacement {
  /**
   * Pose of the frame front's local origin (bridge centre, lens plane, lens centres at y = 0) in the OpenCV
   * camera frame, mm, tilted by the pantoscopic angle.
   */
  pose: Pose;
  /**
   * Outward yaw a straight temple of length `templeStraight` needs from a hinge at x = +/- frameWidth / 2
   * to end 2 mm outside the head's side at the contour 234/454 (positive opens the temples), clamped to
   * +/- 15 degrees. An estimate for scripts (is the frame narrower than the head?); the drawn temples are
   * aimed at `ears` instead.
   */
  templeSplay: number;
  /**
   * The ear-top points, where the temples rest (wearer's right, left), in the front's own frame (the frame
   * of `pose`, mm): each temple is aimed from its hinge at these, so the pantoscopic tilt does not tilt them.
   */
  ears: { right: Vec3; left: Vec3 };
}

// What the fit measures and the size advice live in advice.ts (re-exported here for existing imports).
export { glassesFitReport, measureFace, type GlassesFitReport } from './advice.js';

/**
 * The ear-top point in canonical-face millimetres (x to the subject's left, y up, z out of the face): where
 * a temple rests on the head, at the upper attachment of the ear. The canonical mesh stops in front of the
 * ear, so the point is derived from the contour landmark at the upper ear level (127 right, 356 left): 2 mm
 * outside it (the temple's clearance), at its height, and EAR_BEHIND_CONTOUR mm behind it. On the average
 * (canonical) head this puts the ear 97 mm behind the hinge of a 140 mm front, within adults' temple
 * length-to-bend range (about 95-105 mm).
 */
export const EAR_BEHIND_CONTOUR = 30;
/** Half the head's breadth in canonical millimetres (at the contour points 234 and 454). */
const CANONICAL_HEAD_HALF_WIDTH = 76.6;
export const TEMPLE_CLEARANCE = 2;

export function earTopCanonical(side: 'right' | 'left'): Vec3 {
  const c = canonicalFace()[side === 'right' ? FACE.rightTemple : FACE.leftTemple]!;
  const out = side === 'right' ? -TEMPLE_CLEARANCE : TEMPLE_CLEARANCE;
  return { x: c.x + out, y: c.y, z: c.z - EAR_BEHIND_CONTOUR };
}

/**
 * Where the frame sits. The front's origin is the midpoint of the two pupils as back-projected from their
 * image landmarks (FaceState.irisRight/irisLeft), moved `vertexDistance` along the head's forward axis and
 * `verticalOffset` along its up axis. Anchoring on the back-projected pupils (not on the canonical iris
 * position carried through the head pose) keeps a few degrees of misread head pitch, common on flat
 * photos, out of the lens height: only the 12 mm vertex lever arm feels it (0.6 mm for 3 degrees).
 */
export function placeGlasses(face: FaceState, size: GlassesSize, fit: GlassesFit, templeStraight: number): GlassesPlacement {
  const s = face.modelScale;
  const r = face.pose.rotation;
  const offset = applyMat3(r, { x: 0, y: fit.verticalOffset, z: fit.vertexDistance });
  const origin = {
    x: (face.irisRight.x + face.irisLeft.x) / 2 + offset.x,
    y: (face.irisRight.y + face.irisLeft.y) / 2 + offset.y,
    z: (face.irisRight.z + face.irisLeft.z) / 2 + offset.z,
  };
  const tilt = rodrigues({ x: (fit.pantoscopicTilt * Math.PI) / 180, y: 0, z: 0 });
  const rotation = mulMat3(r, tilt);
  const pose: Pose = { rotation, translation: origin };
  // Ear points: canonical (scaled) -> camera through the head pose -> the front's frame.
  const toFront = (p: Vec3): Vec3 => {
    const cam = applyMat3(r, { x: p.x * s, y: p.y * s, z: p.z * s });
    const d = { x: cam.x + face.pose.translation.x - origin.x, y: cam.y + face.pose.translation.y - origin.y, z: cam.z + face.pose.translation.z - origin.z };
    return applyMat3(transpose3(rotation), d);
  };
  const ears = { right: toFront(earTopCanonical('right')), left: toFront(earTopCanonical('left')) };
  const splay = Math.atan2(CANONICAL_HEAD_HALF_WIDTH * s + 2 - size.frameWidth / 2, templeStraight);
  const limit = (15 * Math.PI) / 180;
  return { pose, templeSplay: Math.max(-limit, Math.min(limit, splay)), ears };
}
