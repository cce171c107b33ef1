/**
 * What the glasses fit measures on a tracked face, and the size advice built on it. Pure: runs in Node on
 * recorded landmarks. Definitions and figures: docs/items/glasses.md, "Fit report".
 *
 * Face width is the face's bizygomatic breadth (across the cheekbones, zygion to zygion: the width the
 * temples of a frame pass over on their way to the ears), estimated from the face silhouette the camera
 * sees at that level, MediaPipe contour landmarks 234 (wearer's right) and 454 (left). The silhouette is
 * soft tissue in front of the ears and reads wider than the caliper measure: on MediaPipe's canonical
 * (average adult: its PD is 63.6 mm) face it is 153.2 mm, while the average adult bizygomatic breadth in
 * ANSUR II is 138.2 mm (men 142.6, women 133.8, the mean of the two). The silhouette is mapped to the
 * breadth by that ratio (0.902).
 */
import { FACE, applyMat3, backProject, canonicalFace, headYawDeg, transpose3, type FaceState, type FitVerdict, type FrameState, type Intrinsics, type Vec3 } from '../../plugin.js';
import type { GlassesSize } from './spec.js';

export type { FitVerdict } from '../../plugin.js';

/** ANSUR II (Gordon et al. 2014, NATICK/TR-15/007) bizygomatic breadth means, mm, as quoted in issue 9. */
export const ANSUR2_BIZYGOMATIC_MM = { male: 142.6, female: 133.8 } as const;
/** The adult average used for the mapping: the mean of the male and female means. */
export const ADULT_BIZYGOMATIC_MM = (ANSUR2_BIZYGOMATIC_MM.male + ANSUR2_BIZYGOMATIC_MM.female) / 2;

/** The canonical face's silhouette breadth at 234-454, mm (153.2). */
export function canonicalSilhouetteWidth(): number {
  const m = canonicalFace();
  return m[FACE.leftCheekContour]!.x - m[FACE.rightCheekContour]!.x;
}

/** Bizygomatic breadth per mm of silhouette breadth at 234-454 (0.902). */
export function bizygomaticPerSilhouette(): number {
  return ADULT_BIZYGOMATIC_MM / canonicalSilhouetteWidth();
}

/**
 * How a frame's total width may differ from the face width and still fit, mm: opticians size a frame to
 * be about as wide as the face at the temples, not narrower (the temples would press and bow out), a few
 * millimetres wider at most (wider and it slides and the eyes look close-set).
 */
export const FIT_TOLERANCE = { narrower: 1, wider: 5 } as const;
/** The frame-minus-face difference a recommendation aims for, mm (the middle of the tolerance). */
export const FIT_TARGET = (FIT_TOLERANCE.wider - FIT_TOLERANCE.narrower) / 2;
/** One-sigma landmark error of a contour point, pixels (MediaPipe on a still or a steady head). */
export const CONTOUR_LANDMARK_SD_PX = 1.5;
/**
 * One-sigma error of the prior's focal length, in natural log units: webcams and phones span about 50-80
 * degrees of horizontal FOV, uploaded portraits 25-60 degrees, the prior takes 62.
 */
export const PRIOR_FOCAL_SD = 0.3;

export interface FaceMeasures {
  /** Estimated bizygomatic breadth, mm (see the module comment). */
  faceWidth: number;
  /** One-sigma uncertainty of faceWidth, mm (scale source, intrinsics and landmark error). */
  faceWidthUncertainty: number;
  /** The silhouette breadth at 234-454 the estimate comes from, mm. */
  silhouetteWidth: number;
  /** Distance between the pupils, mm. */
  pupillaryDistance: number;
  /** Head yaw, degrees (positive: turned to the wearer's left). */
  yaw: number;
}

export interface GlassesFitReport {
  /** Estimated bizygomatic breadth (face width across the cheekbones), mm. */
  faceWidth: number;
  /** One-sigma uncertainty of faceWidth, mm. */
  faceWidthUncertainty: number;
  /** Distance between the pupils, mm. */
  pupillaryDistance: number;
  /** The selected size's total frame width, mm. */
  frameWidth: number;
  /** frameWidth - faceWidth, mm: negative means the frame is narrower than the face. */
  frameMinusFace: number;
  /** The selected size against the face, beyond the measurement's uncertainty. */
  fit: FitVerdict;
  /** A sentence for the shopper, for example "Fits: 2 mm wider than your face." */
  advice: string;
  /** The size id to suggest: the selected one unless it is surely too narrow or too wide. */
  recommendedSize: string;
  scaleSource: string;
}

/**
 * Face width and pupillary distance from the observed landmarks. The contour points are back-projected
 * at the model's depth for them (they lie about 6 cm behind the irises: perspective makes them look
 * narrower than they are, by an amount that depends on the distance, hence on the focal length) and
 * their distance is taken along the head's own left-right axis, so that a turned head is not shortened.
 */
export function measureFace(face: FaceState, k: Intrinsics, options: { scaleError?: number; priorIntrinsics?: boolean } = {}): FaceMeasures {
  const rt = transpose3(face.pose.rotation);
  const t = face.pose.translation;
  const headX = (id: number): { x: number; p: Vec3 } => {
    const p = backProject(k, face.landmarks[id]!, face.points[id]!.z);
    return { x: applyMat3(rt, { x: p.x - t.x, y: p.y - t.y, z: p.z - t.z }).x, p };
  };
  const right = headX(FACE.rightCheekContour);
  const left = headX(FACE.leftCheekContour);
  const yaw = headYawDeg(face.pose.rotation);
  const silhouetteWidth = left.x - right.x;
  const faceWidth = silhouetteWidth * bizygomaticPerSilhouette();
  const pd = Math.hypot(face.irisLeft.x - face.irisRight.x, face.irisLeft.y - face.irisRight.y, face.irisLeft.z - face.irisRight.z);
  // Uncertainty: the metric scale (relative), the focal length when it is a guess (d ln width / d ln fx is
  // about (contour depth - iris depth) / contour depth), and the two contour points' pixel error.
  const irisZ = (face.irisRight.z + face.irisLeft.z) / 2;
  const contourZ = (right.p.z + left.p.z) / 2;
  const focal = options.priorIntrinsics ? (PRIOR_FOCAL_SD * Math.max(0, contourZ - irisZ)) / contourZ : 0;
  const mmPerPx = contourZ / k.fx;
  const pixel = (Math.SQRT2 * CONTOUR_LANDMARK_SD_PX * mmPerPx * bizygomaticPerSilhouette()) / faceWidth;
  const rel = Math.hypot(options.scaleError ?? 0, focal, pixel);
  return { faceWidth, faceWidthUncertainty: rel * faceWidth, silhouetteWidth, pupillaryDistance: pd, yaw };
}

export interface FitAdvice {
  fit: FitVerdict;
  advice: string;
  recommendedSize: string;
}

/** Sizes sorted by frame width, narrow to wide. */
const byWidth = (sizes: readonly GlassesSize[]) => [...sizes].sort((a, b) => a.frameWidth - b.frameWidth);

/**
 * The verdict, the shopper's sentence and the size to recommend, for a face `faceWidth` +/- `uncertainty`
 * (one sigma, mm) and the selected `size` among `sizes`. A frame is 'narrow' only when it is narrower than
 * the tolerance by more than the uncertainty, 'wide' likewise: a difference the measurement cannot
 * resolve never changes the advice.
 */
export function fitAdvice(faceWidth: number, uncertainty: number, size: GlassesSize, sizes: readonly GlassesSize[]): FitAdvice {
  const d = size.frameWidth - faceWidth;
  const u = Math.max(0, uncertainty);
  const fit: FitVerdict = d < -FIT_TOLERANCE.narrower - u ? 'narrow' : d > FIT_TOLERANCE.wider + u ? 'wide' : 'good';
  const all = byWidth(sizes.some((s) => s.id === size.id) ? sizes : [...sizes, size]);
  let recommended = size;
  if (fit !== 'good') {
    for (const s of all) {
      if (Math.abs(s.frameWidth - faceWidth - FIT_TARGET) < Math.abs(recommended.frameWidth - faceWidth - FIT_TARGET)) recommended = s;
    }
  }
  const n = Math.round(Math.abs(d));
  const name = (s: GlassesSize) => `${s.label && s.label !== s.id ? `${s.label}, ` : ''}${s.frameWidth} mm`;
  let advice: string;
  if (fit === 'good') {
    const within = d >= -FIT_TOLERANCE.narrower && d <= FIT_TOLERANCE.wider;
    const diff = `${n} mm ${d > 0 ? 'wider' : 'narrower'} than your face`;
    if (n <= 1) advice = 'Fits: about as wide as your face.';
    else if (within) advice = `Fits: ${diff}.`;
    // Beyond the tolerance, but not by more than the measurement can tell.
    else advice = `Probably fits: ${diff}, within what the camera can measure (±${Math.max(1, Math.round(u))} mm).`;
  } else {
    const index = all.findIndex((s) => s.id === size.id);
    const next = all[index + (fit === 'narrow' ? 1 : -1)];
    const what = `About ${n} mm ${fit === 'narrow' ? 'narrower' : 'wider'} than your face`;
    if (recommended.id === size.id) advice = `${what}: ${fit === 'narrow' ? 'this frame may feel tight' : 'this frame may look large on you'}.`;
    else if (next && next.id === recommended.id) advice = `${what}: consider the next size ${fit === 'narrow' ? 'up' : 'down'} (${name(recommended)}).`;
    else advice = `${what}: consider size ${recommended.label ?? recommended.id} (${recommended.frameWidth} mm).`;
  }
  return { fit, advice, recommendedSize: recommended.id };
}

/** The fit report of one frame: the face measured, the selected size against it, the advice over `sizes`. */
export function glassesFitReport(frame: FrameState, size: GlassesSize, sizes: readonly GlassesSize[] = [size]): GlassesFitReport | null {
  if (!frame.face) return null;
  const m = measureFace(frame.face, frame.intrinsics, { scaleError: frame.scale.expectedError, priorIntrinsics: frame.intrinsicsSource === 'prior' });
  return reportFor(m.faceWidth, m.faceWidthUncertainty, m.pupillaryDistance, size, sizes, frame.scale.source);
}

function reportFor(faceWidth: number, uncertainty: number, pd: number, size: GlassesSize, sizes: readonly GlassesSize[], scaleSource: string): GlassesFitReport {
  return {
    faceWidth,
    faceWidthUncertainty: uncertainty,
    pupillaryDistance: pd,
    frameWidth: size.frameWidth,
    frameMinusFace: size.frameWidth - faceWidth,
    ...fitAdvice(faceWidth, uncertainty, size, sizes),
    scaleSource,
  };
}

const median = (values: readonly number[]) => {
  const s = [...values].sort((a, b) => a - b);
  const mid = s.length >> 1;
  return s.length % 2 ? s[mid]! : (s[mid - 1]! + s[mid]!) / 2;
};

/**
 * Per-track fit reports whose advice follows the median of the recent frames (the landmarks jitter by a
 * pixel or two). The median is taken over the measures per unit of face scale and multiplied by the
 * current face scale: the scale is already a running median of its own (and changes at once when a card
 * measurement replaces the iris), so frames measured under an earlier scale do not drag the advice. The
 * window restarts when the face is lost.
 */
export class GlassesFitAdvisor {
  private readonly widths: number[] = [];
  private readonly pds: number[] = [];
  constructor(private readonly window = 15) {}

  report(frame: FrameState, size: GlassesSize, sizes: readonly GlassesSize[]): GlassesFitReport | null {
    if (!frame.face) {
      this.reset();
      return null;
    }
    const m = measureFace(frame.face, frame.intrinsics, { scaleError: frame.scale.expectedError, priorIntrinsics: frame.intrinsicsSource === 'prior' });
    if (!Number.isFinite(m.faceWidth) || !Number.isFinite(m.pupillaryDistance)) return null;
    const s = frame.face.modelScale;
    this.widths.push(m.faceWidth / s);
    this.pds.push(m.pupillaryDistance / s);
    if (this.widths.length > this.window) { this.widths.shift(); this.pds.shift(); }
    return reportFor(median(this.widths) * s, m.faceWidthUncertainty, median(this.pds) * s, size, sizes, frame.scale.source);
  }

  reset(): void {
    this.widths.length = 0;
    this.pds.length = 0;
  }
}
