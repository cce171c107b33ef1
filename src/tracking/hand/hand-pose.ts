/**
 * Metric pose of one hand from MediaPipe's 21 image landmarks and its 21 world landmarks.
 *
 * MediaPipe's world landmarks are a 3D hand in its own hand-centred frame (origin near the hand's middle,
 * axes roughly along the camera's, y down), in metres and normalised to an average hand: they carry the
 * hand's shape and orientation, not its size in this image. PnP of that shape (in mm, times the hand's
 * scale factor) against the image landmarks gives the rotation and the translation; the depth comes from
 * the scale: a hand `factor` times the average size is `factor` times as far for the same image, so the
 * depth carries the scale's relative error (about 7 % for the prior, see `HAND_SCALE_PRIOR`).
 *
 * Robust: the world landmarks and the image landmarks come from one network but do not agree exactly
 * (fingertips and the curled fingers' depth least), so the palm points (wrist, thumb CMC, the four MCPs)
 * weigh most and an iteratively reweighted PnP (Huber) sets aside the points that disagree. A solution
 * behind or at the camera, or one whose reprojection error is large for the hand's image size, is refused.
 */
import { backProject } from '../../math/camera.js';
import { solvePnp } from '../../math/pnp.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../../math/types.js';
import { HAND, HAND_PALM } from './landmarks.js';
import { median } from '../../math/median.js';

/**
 * PnP weight per landmark. The palm points (0, 1, 5, 9, 13, 17) are the rigid part of the hand and the
 * most reliable landmarks; finger joints less so and the tips least (they flex, and the network's depth of
 * a curled finger disagrees most with its image position).
 */
export const HAND_POSE_WEIGHTS: readonly number[] = (() => {
  const w = new Array<number>(21).fill(0.5);
  for (const i of HAND_PALM) w[i] = 1;
  for (const i of [HAND.thumbMcp, HAND.indexPip, HAND.middlePip, HAND.ringPip, HAND.pinkyPip]) w[i] = 0.6;
  for (const i of [HAND.thumbIp, HAND.indexDip, HAND.middleDip, HAND.ringDip, HAND.pinkyDip]) w[i] = 0.4;
  for (const i of [HAND.thumbTip, HAND.indexTip, HAND.middleTip, HAND.ringTip, HAND.pinkyTip]) w[i] = 0.25;
  return w;
})();

export interface HandPoseOptions {
  /** Starting pose (the previous frame's unsmoothed solution, in the same scale), tried beside fresh starts. */
  previous?: Pose | null;
  /** Per-landmark weights (default `HAND_POSE_WEIGHTS`). */
  weights?: readonly number[];
  /**
   * Largest accepted weighted RMS reprojection error, as a fraction of the hand's image size (the RMS
   * distance of the palm points from their centre, px). Default 0.5. MediaPipe's world landmarks do not
   * match its own image landmarks exactly: on the 96 recorded views of test/fixtures/calibration-mediapipe-
   * views.json they reproject at 0.09-0.33 of the palm size (median 0.13; 5-26 px); landmarks matched to
   * the wrong points (shuffled) at 0.86 and more. A mirrored hand or another pose's shape is not caught
   * (0.11-0.3): an open hand is nearly flat.
   */
  maxRelativeRms?: number;
  /** Every joint must lie at least this far in front of the camera, mm (default 50). */
  minDepthMm?: number;
  /** The hand's centre must lie nearer than this, mm (default 5000). */
  maxDepthMm?: number;
}

export interface HandPoseResult {
  /** Pose of the scaled world landmarks (hand model, mm) in the OpenCV camera frame. */
  pose: Pose;
  /**
   * The 21 joints in the camera frame, mm, on the image landmarks' rays: each joint is its landmark
   * back-projected to the depth its model point has under `pose`, so the joints project exactly onto the
   * landmarks (items and occluders sit on the hand seen in the image) while their depths follow the hand
   * model. The rigid model under `pose` is `modelJoints`.
   */
  joints: Vec3[];
  /** The scaled world landmarks under `pose` (camera frame, mm): the rigid hand model's joints. */
  modelJoints: Vec3[];
  /** Weighted RMS reprojection error of all 21 landmarks (weights `HAND_POSE_WEIGHTS`), px. */
  rms: number;
  /** RMS reprojection error of the six palm points, px. */
  palmRms: number;
  /** The hand's image size the RMS is judged against (RMS distance of the palm points from their centre), px. */
  sizePx: number;
}

/** The world landmarks (mm) times the scale factor under a pose: camera-frame joints, mm. */
export function handJoints(pose: Pose, worldLandmarksMm: readonly Vec3[], factor = 1): Vec3[] {
  const R = pose.rotation;
  const t = pose.translation;
  return worldLandmarksMm.map((m) => {
    const x = m.x * factor, y = m.y * factor, z = m.z * factor;
    return {
      x: R[0]! * x + R[1]! * y + R[2]! * z + t.x,
      y: R[3]! * x + R[4]! * y + R[5]! * z + t.y,
      z: R[6]! * x + R[7]! * y + R[8]! * z + t.z,
    };
  });
}

/**
 * Joints on the landmarks' rays at the depths of the model joints: landmark i back-projected to
 * `modelJoints[i].z` (camera frame, mm).
 */
export function jointsOnRays(landmarks: readonly Vec2[], modelJoints: readonly Vec3[], k: Intrinsics): Vec3[] {
  return modelJoints.map((m, i) => backProject(k, landmarks[i]!, m.z));
}

/** The RMS distance of the palm points from their centre, px: the hand's size in the image. */
export function palmSizePx(landmarks: readonly Vec2[]): number {
  let cx = 0, cy = 0;
  for (const i of HAND_PALM) { cx += landmarks[i]!.x; cy += landmarks[i]!.y; }
  cx /= HAND_PALM.length; cy /= HAND_PALM.length;
  let s = 0;
  for (const i of HAND_PALM) s += (landmarks[i]!.x - cx) ** 2 + (landmarks[i]!.y - cy) ** 2;
  return Math.sqrt(s / HAND_PALM.length);
}

/** Per-landmark reprojection errors (px) of a pose; Infinity for a point at or behind the camera. */
function residuals(model: readonly Vec3[], image: readonly Vec2[], k: Intrinsics, pose: Pose): number[] {
  const R = pose.rotation, t = pose.translation;
  return model.map((m, i) => {
    const X = R[0]! * m.x + R[1]! * m.y + R[2]! * m.z + t.x;
    const Y = R[3]! * m.x + R[4]! * m.y + R[5]! * m.z + t.y;
    const Z = R[6]! * m.x + R[7]! * m.y + R[8]! * m.z + t.z;
    if (!(Z > 1e-6)) return Infinity;
    return Math.hypot((k.fx * X) / Z + k.cx - image[i]!.x, (k.fy * Y) / Z + k.cy - image[i]!.y);
  });
}

function weightedRms(r: readonly number[], w: readonly number[]): number {
  let s = 0, ws = 0;
  for (let i = 0; i < r.length; i++) { s += w[i]! * r[i]! * r[i]!; ws += w[i]!; }
  return Math.sqrt(s / ws);
}

/**
 * Relative RMS (of the palm size) above which more starting poses are tried: above what most real hands
 * reach (median 0.13, test/unit/hand-pose.test.ts), far below a wrong basin (1 and more).
 */
const RETRY_RELATIVE_RMS = 0.25;
const ROLL_90 = [0, -1, 0, 1, 0, 0, 0, 0, 1];
const ROLL_180 = [-1, 0, 0, 0, -1, 0, 0, 0, 1];
const ROLL_270 = [0, 1, 0, -1, 0, 0, 0, 0, 1];
/** Half a turn about the image's vertical axis: the back of the hand for the palm. */
const TURN_OVER = [-1, 0, 0, 0, 1, 0, 0, 0, -1];

/**
 * A start for the hand's pose: MediaPipe's world frame is roughly aligned with the camera's (x right, y
 * down), so the identity rotation, and the depth at which the model's palm spans the image's palm.
 */
function alignedStart(model: readonly Vec3[], image: readonly Vec2[], k: Intrinsics): Pose {
  let mx = 0, my = 0, mz = 0, ux = 0, uy = 0;
  for (const i of HAND_PALM) {
    mx += model[i]!.x; my += model[i]!.y; mz += model[i]!.z;
    ux += image[i]!.x; uy += image[i]!.y;
  }
  const n = HAND_PALM.length;
  mx /= n; my /= n; mz /= n; ux /= n; uy /= n;
  let modelSize = 0;
  for (const i of HAND_PALM) modelSize += (model[i]!.x - mx) ** 2 + (model[i]!.y - my) ** 2;
  modelSize = Math.sqrt(modelSize / n);
  const f = (k.fx + k.fy) / 2;
  const z = (f * modelSize) / Math.max(palmSizePx(image), 1e-6);
  return {
    rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1],
    translation: { x: ((ux - k.cx) / k.fx) * z - mx, y: ((uy - k.cy) / k.fy) * z - my, z: z - mz },
  };
}

/**
 * Solves the metric pose of a hand.
 *
 * @param landmarks the 21 image landmarks, source pixels (OpenCV convention, pixel centres at integers)
 * @param worldLandmarksMm the 21 world landmarks in millimetres (MediaPipe's metres times 1000)
 * @param k the intrinsics in force (distortion is not modelled, as in the face's PnP)
 * @param factor the hand's scale over MediaPipe's average hand (1 for the prior)
 * @returns the pose of the scaled world landmarks and the joints, or null when no plausible pose explains
 *   the landmarks (behind the camera, too far, or too large a reprojection error)
 */
export function solveHandPose(
  landmarks: readonly Vec2[],
  worldLandmarksMm: readonly Vec3[],
  k: Intrinsics,
  factor = 1,
  options: HandPoseOptions = {},
): HandPoseResult | null {
  if (landmarks.length < 21 || worldLandmarksMm.length < 21) return null;
  if (!(factor > 0) || !Number.isFinite(factor)) return null;
  const image = landmarks.slice(0, 21);
  const model = worldLandmarksMm.slice(0, 21).map((p) => ({ x: p.x * factor, y: p.y * factor, z: p.z * factor }));
  for (let i = 0; i < 21; i++) {
    if (![image[i]!.x, image[i]!.y, model[i]!.x, model[i]!.y, model[i]!.z].every(Number.isFinite)) return null;
  }
  const base = options.weights ?? HAND_POSE_WEIGHTS;
  const sizePx = palmSizePx(image);
  if (!(sizePx > 1)) return null;

  // Starts: the previous pose, else (or when it fits poorly) the camera-aligned one; when neither explains
  // the landmarks well, the weak-perspective start and the aligned one rolled about the viewing axis and
  // turned over (LM from a far start stops in a wrong basin: a hand pointing down from the aligned start
  // reprojects at 1.4 palm sizes).
  const attempt = (initial: Pose | undefined): { pose: Pose; rms: number } | null => {
    try {
      const fit = solvePnp(model, image, k, initial ? { weights: base, initial, iterations: 20 } : { weights: base, iterations: 20 });
      return Number.isFinite(fit.rms) ? fit : null;
    } catch {
      return null;
    }
  };
  const found: { best: { pose: Pose; rms: number } | null } = { best: null };
  const consider = (fit: { pose: Pose; rms: number } | null) => {
    if (fit && (!found.best || fit.rms < found.best.rms)) found.best = fit;
  };
  const poor = () => !found.best || found.best.rms > RETRY_RELATIVE_RMS * sizePx;
  const aligned = alignedStart(model, image, k);
  if (options.previous) consider(attempt(options.previous));
  if (poor()) consider(attempt(aligned));
  if (poor()) {
    consider(attempt(undefined));
    for (const R of [ROLL_90, ROLL_180, ROLL_270, TURN_OVER]) {
      consider(attempt({ rotation: R, translation: aligned.translation }));
    }
  }
  const best = found.best;
  if (!best) return null;

  // Iteratively reweighted refinement (Huber): points far beyond the typical residual count less.
  let pose = best.pose;
  for (let round = 0; round < 3; round++) {
    const r = residuals(model, image, k, pose);
    if (!r.every(Number.isFinite)) break;
    const c = Math.max(1, 1.4826 * median(r)) * 2;
    // No point beyond the threshold: the weights are the base ones, the pose is already their solution.
    if (round === 0 && r.every((ri) => ri <= c)) break;
    const w = r.map((ri, i) => base[i]! * (ri <= c ? 1 : c / ri));
    try {
      pose = solvePnp(model, image, k, { weights: w, initial: pose, iterations: 10 }).pose;
    } catch {
      break;
    }
  }
  const r = residuals(model, image, k, pose);
  const rms = weightedRms(r, base);
  const palmRms = Math.sqrt(HAND_PALM.reduce((s, i) => s + r[i]! * r[i]!, 0) / HAND_PALM.length);
  const modelJoints = handJoints(pose, model);
  const minDepth = options.minDepthMm ?? 50;
  const maxDepth = options.maxDepthMm ?? 5000;
  if (!Number.isFinite(rms) || rms > (options.maxRelativeRms ?? 0.5) * sizePx) return null;
  if (modelJoints.some((j) => !(j.z >= minDepth))) return null;
  if (!(pose.translation.z <= maxDepth)) return null;
  return { pose, joints: jointsOnRays(image, modelJoints, k), modelJoints, rms, palmRms, sizePx };
}
