/**
 * Metric head pose from 478 face landmarks: PnP of MediaPipe's canonical face model, then the iris as a
 * ruler. PnP with an average face cannot tell a large face far away from a small one near by; the iris
 * can, because its diameter varies little between adults (11.7 +/- 0.5 mm). Scaling the model and the
 * translation by the same factor leaves the projection unchanged, so the metric pose is the PnP pose with
 * its translation and model scaled by `irisDiameterMm / (canonical iris seen under that pose)`.
 */
import { projectPoint } from '../math/camera.js';
import { solvePnp } from '../math/pnp.js';
import { applyMat3 } from '../math/rotation.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';
import { CANONICAL_IRIS_MM, FACE, POSE_LANDMARKS, POSE_WEIGHTS, canonicalFace } from './canonical-face.js';

export interface FacePoseEstimate {
  /** Pose of the canonical model (in canonical mm) that explains the landmarks: not yet metric. */
  canonicalPose: Pose;
  /** RMS reprojection error of the pose landmarks, pixels. */
  rms: number;
  /** Scale of this frame's face relative to the canonical model implied by the iris (1 = canonical size). */
  irisScale: number;
  /** Mean observed iris diameter in pixels (both eyes, both axes). */
  irisPixels: number;
}

const dist = (a: Vec2, b: Vec2) => Math.hypot(a.x - b.x, a.y - b.y);

function irisExtent(points: readonly Vec2[], ids: readonly number[]): number {
  return dist(points[ids[0]!]!, points[ids[1]!]!) + dist(points[ids[2]!]!, points[ids[3]!]!);
}

/** Fits the canonical model to the landmarks and measures the iris scale. `landmarks` are image pixels. */
export function estimateFacePose(landmarks: readonly Vec2[], k: Intrinsics, previous?: Pose): FacePoseEstimate {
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
  // The canonical iris projected under this pose, measured the way the observed one is.
  const project = (i: number) => {
    const p = applyMat3(pose.rotation, model[i]!);
    return projectPoint(k, { x: p.x + pose.translation.x, y: p.y + pose.translation.y, z: p.z + pose.translation.z });
  };
  const projected: Vec2[] = [];
  for (const id of [...FACE.rightIris, ...FACE.leftIris]) projected[id] = project(id);
  const modelPx = irisExtent(projected, FACE.rightIris) + irisExtent(projected, FACE.leftIris);
  const seenPx = irisExtent(landmarks, FACE.rightIris) + irisExtent(landmarks, FACE.leftIris);
  return { canonicalPose: pose, rms, irisScale: seenPx / modelPx, irisPixels: seenPx / 4 };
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
