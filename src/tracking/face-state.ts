/**
 * Turns raw face landmarks into the metric, smoothed FaceState that item plugins receive: PnP with the
 * canonical model, the user's face scale from the iris (a running median over frames, or the stored
 * profile's measurement), and a One Euro filter on the pose.
 */
import type { FaceState } from '../core/frame-state.js';
import { backProject } from '../math/camera.js';
import { OneEuroFilter, type OneEuroOptions } from '../math/one-euro.js';
import { applyMat3, mat3FromQuaternion, quaternionFromMat3 } from '../math/rotation.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';
import { FACE, canonicalFace } from './canonical-face.js';
import { FaceScaleEstimator, estimateFacePose, faceScaleFromIris, facePoints } from './face-pose.js';

export interface FaceStateOptions {
  smoothing?: OneEuroOptions;
}

export class FaceStateBuilder {
  private readonly filter: OneEuroFilter;
  private readonly scale = new FaceScaleEstimator();
  private previous: Pose | null = null;
  private lastQuaternion: [number, number, number, number] | null = null;

  constructor(options: FaceStateOptions = {}) {
    this.filter = new OneEuroFilter({ minCutoff: 1.5, beta: 0.03, ...options.smoothing });
  }

  /** Forget the track (the face left the view): the next face starts fresh. */
  lost(): void {
    this.previous = null;
    this.lastQuaternion = null;
    this.filter.reset();
  }

  /** Forget the measured face scale too (the shopper or the scale reference changed). */
  reset(): void {
    this.lost();
    this.scale.reset();
  }

  /**
   * @param landmarks 478 image points in source pixels
   * @param irisDiameterMm the shopper's iris diameter (11.7 mm unless measured)
   */
  build(landmarks: readonly Vec2[], k: Intrinsics, timeMs: number, irisDiameterMm: number): FaceState {
    const estimate = estimateFacePose(landmarks, k, this.previous ?? undefined);
    this.previous = estimate.canonicalPose;
    const faceScale = this.scale.add(faceScaleFromIris(estimate.irisScale, irisDiameterMm));
    const t = estimate.canonicalPose.translation;
    let q = quaternionFromMat3(estimate.canonicalPose.rotation);
    // q and -q are the same rotation: keep the sign continuous so the filter does not swing through 180 degrees.
    const lq = this.lastQuaternion;
    if (lq && lq[0] * q[0] + lq[1] * q[1] + lq[2] * q[2] + lq[3] * q[3] < 0) q = [-q[0], -q[1], -q[2], -q[3]];
    this.lastQuaternion = q;
    const f = this.filter.filter([t.x * faceScale, t.y * faceScale, t.z * faceScale, ...q], timeMs);
    const norm = Math.hypot(f[3]!, f[4]!, f[5]!, f[6]!) || 1;
    const pose: Pose = {
      rotation: mat3FromQuaternion([f[3]! / norm, f[4]! / norm, f[5]! / norm, f[6]! / norm]),
      translation: { x: f[0]!, y: f[1]!, z: f[2]! },
    };
    const points = facePoints(pose, faceScale);
    const model = canonicalFace();
    const irisAt = (id: number): Vec3 => {
      const m = applyMat3(pose.rotation, model[id]!);
      return backProject(k, landmarks[id]!, m.z * faceScale + pose.translation.z);
    };
    return {
      landmarks,
      pose,
      modelScale: faceScale,
      points,
      irisRight: irisAt(FACE.rightIrisCentre),
      irisLeft: irisAt(FACE.leftIrisCentre),
      score: Math.max(0, Math.min(1, 1 - estimate.rms / 20)),
    };
  }

  /** How many frames the face scale median is built on. */
  get scaleSamples(): number {
    return this.scale.count;
  }
}
