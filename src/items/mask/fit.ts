/**
 * Mask fit: the face breadth, the width of mask that fits it, the verdict and the size to recommend. Pure
 * functions of the frame state (tested in Node).
 *
 * faceWidth is the breadth between the face outline's points at the ears (landmarks 234 and 454), lifted
 * to 3D (pixel back-projected to the depth of the canonical point) and measured along the head's x axis:
 * 153.2 mm on the canonical (average adult) face. The fitting mask width is WIDTH_PER_FACE_BREADTH times it
 * (the M mask, 175 mm, fits the average face). A mask narrower than that by more than the tolerance is
 * `small` (its sides stop short on the cheeks and it gapes), wider is `large`.
 */
import { FACE, headYawDeg, type FaceState, type FitVerdict, type FrameState, type Intrinsics } from '../../plugin.js';
import { CANONICAL_FACE_BREADTH, WIDTH_PER_FACE_BREADTH, type MaskSize } from './spec.js';

/** Half the step between the standard sizes (15 mm), mm of mask width: within it a size fits. */
export const MASK_FIT_TOLERANCE = 7.5;
/** Beyond this head yaw (degrees) the far outline point is not the ear-level contour: no measurement. */
export const MAX_MEASURE_YAW_DEG = 25;

/**
 * One sigma of the focal length in log units when the intrinsics are the prior (as glasses' advice: webcams
 * and phones 50-80 degrees, portraits far narrower).
 */
export const PRIOR_FOCAL_LOG_SD = 0.3;

/** Head yaw from the pose, degrees (0 facing the camera). */
export function yawDeg(face: Readonly<FaceState>): number {
  return headYawDeg(face.pose.rotation);
}

/** The face breadth at the ears (234 to 454), mm, or null when the head is turned too far to measure it. */
export function measureFaceWidth(face: Readonly<FaceState>, k: Intrinsics): number | null {
  if (Math.abs(yawDeg(face)) > MAX_MEASURE_YAW_DEG) return null;
  const r = face.pose.rotation;
  const lift = (id: number) => {
    const p = face.landmarks[id]!, z = face.points[id]!.z;
    return { x: ((p.x - k.cx) / k.fx) * z, y: ((p.y - k.cy) / k.fy) * z, z };
  };
  const right = lift(FACE.rightCheekContour), left = lift(FACE.leftCheekContour);
  // Along the head's x axis (R's first column).
  return (left.x - right.x) * r[0]! + (left.y - right.y) * r[3]! + (left.z - right.z) * r[6]!;
}

/**
 * Relative one-sigma error of the face breadth: the scale source's, and with prior intrinsics the focal
 * length's, whose effect on a breadth measured at the outline's depth is about (outline depth - iris depth) /
 * outline depth.
 */
export function faceWidthRelativeError(frame: Pick<FrameState, 'scale' | 'intrinsicsSource'>, face: Readonly<FaceState>): number {
  const contour = (face.points[FACE.rightCheekContour]!.z + face.points[FACE.leftCheekContour]!.z) / 2;
  const iris = (face.irisRight.z + face.irisLeft.z) / 2;
  const focal = frame.intrinsicsSource === 'prior' ? (PRIOR_FOCAL_LOG_SD * Math.max(0, contour - iris)) / contour : 0;
  return Math.hypot(frame.scale.expectedError, focal);
}

/** The mask width that fits a face of breadth faceWidth, mm. */
export function fittingWidth(faceWidth: number): number {
  return faceWidth * WIDTH_PER_FACE_BREADTH;
}

/** The half arc (canonical mm) the sides of a mask of `width` reach on a face of `faceWidth`. */
export function coveredHalfArc(width: number, faceWidth: number): number {
  return (width / 2) * (CANONICAL_FACE_BREADTH / faceWidth);
}

export type MaskMeasure = 'faceWidth' | 'fittingWidth' | 'maskWidth' | 'maskMinusFitting';

export interface MaskFitAdvice {
  fit: FitVerdict;
  recommendedSize: string;
  advice: string;
  faceWidth: number;
  fittingWidth: number;
  /** One sigma of fittingWidth (the scale and, with prior intrinsics, the focal length), mm. */
  uncertainty: number;
}

/** The verdict for `size` on a face of `faceWidth` (relative one-sigma error `relativeError`), and the best of `sizes`. */
export function maskFitAdvice(faceWidth: number, relativeError: number, size: MaskSize, sizes: readonly MaskSize[]): MaskFitAdvice {
  const fitting = fittingWidth(faceWidth);
  const uncertainty = fitting * relativeError;
  const tolerance = MASK_FIT_TOLERANCE + uncertainty;
  const diff = size.width - fitting;
  const fit: FitVerdict = diff < -tolerance ? 'small' : diff > tolerance ? 'large' : 'good';
  let best = sizes[0]!;
  for (const s of sizes) if (Math.abs(s.width - fitting) < Math.abs(best.width - fitting)) best = s;
  const advice = fit === 'good'
    ? `${size.label} fits: your face takes a mask about ${Math.round(fitting)} mm wide.`
    : `${size.label} is ${fit === 'small' ? 'too small' : 'too large'} (${size.width} mm for a face that takes about ${Math.round(fitting)} mm)${best.id !== size.id ? `: try ${best.label}` : ''}.`;
  return { fit, recommendedSize: best.id, advice, faceWidth, fittingWidth: fitting, uncertainty };
}
