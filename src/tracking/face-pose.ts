/**
 * Metric head pose from 478 face landmarks: PnP of MediaPipe's canonical face model, then the iris as a
 * ruler. PnP with an average face cannot tell a large face far away from a small one near by; the iris
 * can, because its horizontal visible diameter (HVID, white to white) varies little between adults
 * (11.7 +/- 0.5 mm, docs/scale.md). Scaling the model and the translation by the same factor leaves the
 * projection unchanged, so the metric pose is the PnP pose with its translation and model scaled by
 * `irisDiameterMm / (canonical iris seen under that pose)`.
 *
 * The iris is measured horizontally in the face's own frame: along the image direction of the model's
 * horizontal (x) axis at each iris, under the fitted pose, and compared with the canonical iris's horizontal
 * diameter projected the same way, so roll does not shorten it and yaw foreshortens both alike. Only the
 * horizontal diameter counts: the eyelids cover the top and bottom of a real iris, so a vertical extent
 * reads small. The observed edges come from the image (`fitIrisEdges`, sub-pixel limbus edges) where that
 * fit is trusted, otherwise from MediaPipe's horizontal iris landmarks (469/471, 474/476).
 */
import { projectPoint } from '../math/camera.js';
import { solvePnp } from '../math/pnp.js';
import { applyMat3 } from '../math/rotation.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';
import { CANONICAL_IRIS_MM, FACE, POSE_LANDMARKS, POSE_WEIGHTS, canonicalFace } from './canonical-face.js';

/** Where an eye's horizontal iris diameter came from: the image edge fit or MediaPipe's landmarks. */
export type IrisSource = 'edges' | 'landmarks';

/** Observed horizontal iris edges of one eye (image pixels), for example from `fitIrisEdges` when `ok`. */
export interface IrisEdgePoints {
  a: Vec2;
  b: Vec2;
  /** Rows the edge fit kept and its RMS residual (px): which eye to believe when the two disagree. */
  rows?: number;
  residual?: number;
  /** Whether the fit is the grey-only fallback after its colour-checked fit failed (`IrisEdgeFit.greyFallback`): doubted first when the two eyes disagree. */
  greyFallback?: boolean;
  /** Whether a fallback's colour test ran on a dim frame, where it fails on noise (`IrisEdgeFit.colourNoiseBound`). */
  colourNoiseBound?: boolean;
}

/**
 * Two image-fitted eyes whose scales differ by more than this are not both believed. Real irises differ
 * little, but the pose's depth difference between the eyes carries the pose's error (a few degrees of yaw
 * change the two eyes' projected sizes in opposite directions, up to 10 % apart at 30 cm); averaging both
 * eyes cancels that, so only a gross disagreement (a fit on a lid) drops one eye.
 */
export const EYE_DISAGREEMENT = 0.15;

export interface EyeIrisMeasure {
  /** Observed horizontal diameter along the face's horizontal axis, px. */
  seenPx: number;
  /** The canonical iris's horizontal diameter under the same pose, measured the same way, px. */
  modelPx: number;
  /** seenPx / modelPx: this eye's face scale relative to the canonical model's iris (1 = canonical). */
  irisScale: number;
  source: IrisSource;
  /** True when this eye's image fit was set aside because the other eye's disagreed and was better supported (seenPx etc. stay the fit's). */
  rejected?: boolean;
}

export interface FacePoseEstimate {
  /** Pose of the canonical model (in canonical mm) that explains the landmarks: not yet metric. */
  canonicalPose: Pose;
  /** RMS reprojection error of the pose landmarks, pixels. */
  rms: number;
  /**
   * Iris scale of this frame relative to the canonical model (1 = canonical size): the mean of the eyes
   * measured from image edges when there are any, else of both eyes' landmarks.
   */
  irisScale: number;
  /** Mean observed horizontal iris diameter in pixels of the eyes that `irisScale` uses. */
  irisPixels: number;
  /** Per eye: subject's right, left. */
  eyes: [EyeIrisMeasure, EyeIrisMeasure];
  /** Which source `irisScale` uses. */
  irisSource: IrisSource;
}

/**
 * The canonical iris's horizontal diameter under `pose` seen through `k`: its two ends (centre +/- half the
 * canonical diameter along the model's x axis) projected, the image direction between them and its length.
 */
export function projectedIrisAxis(pose: Pose, k: Intrinsics, centreId: number): { axis: Vec2; modelPx: number; centre: Vec2 } {
  const m = canonicalFace()[centreId]!;
  const project = (x: number) => {
    const p = applyMat3(pose.rotation, { x, y: m.y, z: m.z });
    return projectPoint(k, { x: p.x + pose.translation.x, y: p.y + pose.translation.y, z: p.z + pose.translation.z });
  };
  const a = project(m.x - CANONICAL_IRIS_MM / 2);
  const b = project(m.x + CANONICAL_IRIS_MM / 2);
  const modelPx = Math.hypot(b.x - a.x, b.y - a.y);
  return { axis: { x: (b.x - a.x) / modelPx, y: (b.y - a.y) / modelPx }, modelPx, centre: project(m.x) };
}

/** Length of the segment a-b along a unit image direction. */
export function alongAxis(a: Vec2, b: Vec2, axis: Vec2): number {
  return Math.abs((b.x - a.x) * axis.x + (b.y - a.y) * axis.y);
}

/**
 * Fits the canonical model to the landmarks and measures the iris scale. `landmarks` are image pixels;
 * `edges` are the image-fitted horizontal limbus edges of the subject's right and left iris (null where the
 * fit was refused or not run).
 */
export function estimateFacePose(
  landmarks: readonly Vec2[],
  k: Intrinsics,
  previous?: Pose,
  edges?: { right?: IrisEdgePoints | null; left?: IrisEdgePoints | null },
): FacePoseEstimate {
  if (landmarks.length < 478) throw new Error('estimateFacePose needs 478 landmarks (refined iris)');
  const model = canonicalFace();
  const objectPoints = POSE_LANDMARKS.map((i) => model[i]!);
  const imagePoints = POSE_LANDMARKS.map((i) => landmarks[i]!);
  const opts = previous ? { weights: POSE_WEIGHTS, initial: previous } : { weights: POSE_WEIGHTS };
  let { pose, rms } = solvePnp(objectPoints, imagePoints, k, opts);
  if (previous) {
    // A stale starting pose can trap LM after a fast turn: retry from scratch when the fit is poor.
    const fresh = solvePnp(objectPoints, imagePoints, k, { weights: POSE_WEIGHTS });
    if (fresh.rms < rms * 0.8) ({ pose, rms } = fresh);
  }
  const project = (i: number) => {
    const p = applyMat3(pose.rotation, model[i]!);
    return projectPoint(k, { x: p.x + pose.translation.x, y: p.y + pose.translation.y, z: p.z + pose.translation.z });
  };
  // Each eye's measure from its image fit, or (null) from its landmarks: 0 the right eye, 1 the left.
  const eye = (i: 0 | 1, edge: IrisEdgePoints | null | undefined): EyeIrisMeasure => {
    const [centreId, pair] = i === 0 ? [FACE.rightIrisCentre, FACE.rightIris] : [FACE.leftIrisCentre, FACE.leftIris];
    const { axis, modelPx } = projectedIrisAxis(pose, k, centreId);
    if (edge) {
      // The limbus is a circle in the face's frontal plane: compare with the flat canonical diameter.
      const seenPx = alongAxis(edge.a, edge.b, axis);
      return { seenPx, modelPx, irisScale: seenPx / modelPx, source: 'edges' };
    }
    // Landmarks: compare with the canonical model's own horizontal iris points, projected and measured alike.
    const seenPx = alongAxis(landmarks[pair[0]!]!, landmarks[pair[1]!]!, axis);
    const landmarkModelPx = alongAxis(project(pair[0]!), project(pair[1]!), axis);
    return { seenPx, modelPx: landmarkModelPx, irisScale: seenPx / landmarkModelPx, source: 'landmarks' };
  };
  const eyes: [EyeIrisMeasure, EyeIrisMeasure] = [eye(0, edges?.right), eye(1, edges?.left)];
  let fromEdges = eyes.filter((e) => e.source === 'edges');
  // A fit on grey alone after its colour-checked fit failed (`greyFallback`) skipped the test that tells sclera
  // from a lid's skin: on a smile's narrow opening at 640x360 such fits read 10-42 % wide, frame after frame,
  // while the other eye's colour-checked fit read 2-6 % small, and a 4-5 px iris behind glasses read 24 % small
  // alone (docs/scale.md). Such a fit is believed only beside the other eye's fit agreeing with it, and two
  // fallbacks that agree only on a dim frame: in good light both can take lid skin (a smile narrows both eyes;
  // 17.1 and 15.8 px against 14.6 and 14.2 on the Obama portrait at 640x360), while in dim light the colour
  // test fails on noise and both fits are right (the dim clip face_thumbsup_dim).
  const fallback = [!!edges?.right?.greyFallback, !!edges?.left?.greyFallback];
  const noiseBound = [!!edges?.right?.colourNoiseBound, !!edges?.left?.colourNoiseBound];
  const reject = (i: 0 | 1) => {
    eyes[i] = { ...eye(i, null), rejected: true };
  };
  if (fromEdges.length === 2 && Math.abs(fromEdges[0]!.irisScale / fromEdges[1]!.irisScale - 1) > EYE_DISAGREEMENT) {
    // A real face's irises are within a few per cent of each other: one fit is wrong (a lid, a shadowed
    // sclera). A fallback is the suspect (both of them: neither is believed); otherwise keep the better
    // supported one: more rows, then the smaller residual relative to the size.
    if (fallback[0] || fallback[1]) {
      if (fallback[0]) reject(0);
      if (fallback[1]) reject(1);
    } else {
      const quality = (e: IrisEdgePoints) => (e.rows ?? 0) - Math.min(0.99, (e.residual ?? 0) / (0.03 * Math.hypot(e.b.x - e.a.x, e.b.y - e.a.y)));
      reject(quality(edges!.right!) >= quality(edges!.left!) ? 1 : 0);
    }
  } else if (fromEdges.length === 2 && fallback[0] && fallback[1] && !(noiseBound[0] && noiseBound[1])) {
    // Two fallbacks that agree in good light: nothing checked either.
    reject(0);
    reject(1);
  } else if (fromEdges.length === 1) {
    // One eye fitted alone: a fallback has nothing to agree with.
    const i = eyes[0].source === 'edges' ? 0 : 1;
    if (fallback[i]) reject(i);
  }
  fromEdges = eyes.filter((e) => e.source === 'edges');
  const used = fromEdges.length ? fromEdges : eyes;
  const irisScale = used.reduce((s, e) => s + e.irisScale, 0) / used.length;
  const irisPixels = used.reduce((s, e) => s + e.seenPx, 0) / used.length;
  return { canonicalPose: pose, rms, irisScale, irisPixels, eyes, irisSource: fromEdges.length ? 'edges' : 'landmarks' };
}

/**
 * The user's face scale relative to the canonical model, given their iris diameter in mm and the iris
 * scale PnP measured: a face whose iris looks larger than the canonical one (irisScale > 1) is smaller
 * than the canonical face.
 */
export function faceScaleFromIris(irisScale: number, irisDiameterMm: number): number {
  return irisDiameterMm / (CANONICAL_IRIS_MM * irisScale);
}

/** The metric pose: canonical pose with its translation scaled by the face scale. */
export function metricPose(canonicalPose: Pose, faceScale: number): Pose {
  const t = canonicalPose.translation;
  return { rotation: canonicalPose.rotation, translation: { x: t.x * faceScale, y: t.y * faceScale, z: t.z * faceScale } };
}

/** Camera-frame mm positions of all canonical vertices under a metric pose and face scale. */
export function facePoints(pose: Pose, faceScale: number): Vec3[] {
  return canonicalFace().map((m) => {
    const p = applyMat3(pose.rotation, m);
    return {
      x: p.x * faceScale + pose.translation.x,
      y: p.y * faceScale + pose.translation.y,
      z: p.z * faceScale + pose.translation.z,
    };
  });
}

/**
 * A robust running estimate of the face scale: the median of recent per-frame values. The face's real size
 * is constant, so averaging over frames removes the iris landmarks' per-frame noise (about 1 px).
 */
export class FaceScaleEstimator {
  private readonly values: number[] = [];
  constructor(private readonly window = 45) {}
  add(value: number): number {
    if (Number.isFinite(value) && value > 0.5 && value < 2) {
      this.values.push(value);
      if (this.values.length > this.window) this.values.shift();
    }
    return this.current();
  }
  current(): number {
    if (this.values.length === 0) return 1;
    const sorted = [...this.values].sort((a, b) => a - b);
    const mid = sorted.length >> 1;
    return sorted.length % 2 ? sorted[mid]! : (sorted[mid - 1]! + sorted[mid]!) / 2;
  }
  get count(): number {
    return this.values.length;
  }
  reset(): void {
    this.values.length = 0;
  }
}
