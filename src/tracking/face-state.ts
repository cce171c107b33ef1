/**
 * Turns raw face landmarks into the metric, smoothed FaceState that item plugins receive: PnP with the
 * canonical model, the user's face scale from the iris (a running median over frames and both eyes, or the
 * stored profile's measurement), and a One Euro filter on the pose.
 *
 * The iris ruler is the horizontal visible iris diameter, from the image edge fit the tracking worker runs
 * (`fitIrisEdges`) where it is trusted, otherwise from the horizontal iris landmarks. The two are kept in
 * separate medians: once a few eyes have been measured on the image, the landmark values no longer count
 * (MediaPipe's horizontal iris reads several per cent wide on some faces, docs/scale.md).
 *
 * Both eyes of one frame are one measure. Their mean is what counts, not each eye: the pose's error (a yaw a
 * few degrees off, or a flat photo read as barely turned) puts one eye nearer than the model and the other
 * farther, so the two eyes' scales err in opposite directions (5 % each on a photo turned 20 degrees) and
 * only their mean cancels it. A median over single eyes of such frames lands on whichever eye has the more
 * samples. Once a few frames have both eyes measured on the image, frames with one eye no longer count.
 *
 * Frontal frames are the better ruler: a shopper who turns the head to see the side of a frame keeps
 * looking at the screen, so the eyes turn back towards the camera and the iris is not foreshortened by
 * the head's yaw as the model assumes (1 / cos(yaw) - 1: 3.5 % large at 15 degrees, 41 % at 45). Once
 * enough frontal eyes are measured, turned frames no longer move the scale; without them (a still of a
 * turned head) every frame counts, up to `IRIS_RULER_MAX_YAW_DEG`.
 *
 * Beyond 35 degrees of yaw the iris is no ruler: it reads 22 % large or more when the eyes look at the camera,
 * its horizontal extent is foreshortened to under 12 px at a webcam's resolution, and the nose hides part of
 * the far eye (a head render turned 45 degrees read its face 12 % large from one side and 8 % small from the
 * other). Such frames never count. Until a frame within the limit has been measured (a still of a head turned
 * further), the face scale is an average adult's (`PRIOR_FACE_SCALE`), and `scaleFromPrior` says so.
 */
import type { FaceState } from '../core/frame-state.js';
import { backProject } from '../math/camera.js';
import { OneEuroFilter, type OneEuroOptions } from '../math/one-euro.js';
import { applyMat3, mat3FromQuaternion, quaternionFromMat3 } from '../math/rotation.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';
import { CANONICAL_IRIS_MM, DEFAULT_IRIS_DIAMETER_MM, FACE, canonicalFace, headYawDeg } from './canonical-face.js';
import { FaceScaleEstimator, estimateFacePose, faceScaleFromIris, facePoints, type IrisEdgePoints, type IrisSource } from './face-pose.js';
import type { FaceEarLobes } from './ear-lobes.js';
import type { EarLobeTrack } from './ear-lobe-track.js';
import type { IrisEdgeFit } from './iris-edges.js';

/** Image-fitted eyes needed before the edge median replaces the landmark median. */
const MIN_EDGE_SAMPLES = 3;

/** Heads turned by at most this yaw (degrees) measure the iris frontally (gaze bias at most 3.5 %, above). */
export const FRONTAL_YAW_DEG = 15;
/**
 * Heads turned further than this (degrees) do not measure the iris at all (see above). Between the evidence
 * here: a real photo read as turned 32 degrees measures a usable face scale (its headband and beanie sit on
 * the head), the head renders read as turned 41-42 degrees do not (12 % large, 8 % small).
 */
export const IRIS_RULER_MAX_YAW_DEG = 35;
/** An average adult's face scale: the canonical face, whose iris is 12 mm, with the average 11.7 mm iris. */
export const PRIOR_FACE_SCALE = DEFAULT_IRIS_DIAMETER_MM / CANONICAL_IRIS_MM;
/** Relative spread of adult face sizes about `PRIOR_FACE_SCALE` (docs/scale.md, the face prior). */
export const PRIOR_FACE_SCALE_ERROR = 0.055;
/** Frontal eye measurements (two a frame) needed before turned frames stop counting. */
const MIN_FRONTAL_SAMPLES = 6;

/** Frames with both eyes measured from one source before their medians replace the single-eye median. */
const MIN_PAIR_FRAMES = 3;

/** A median of face scales over every frame's measures and over the frontal frames' alone. */
class FrontalMedian {
  readonly all: FaceScaleEstimator;
  readonly frontal: FaceScaleEstimator;
  constructor(window: number, private readonly minFrontal: number) {
    this.all = new FaceScaleEstimator(window);
    this.frontal = new FaceScaleEstimator(window);
  }
  add(value: number, frontal: boolean): void {
    this.all.add(value);
    if (frontal) this.frontal.add(value);
  }
  /** The frontal median once it has enough measures, else every frame's. */
  get inForce(): FaceScaleEstimator {
    return this.frontal.count >= this.minFrontal ? this.frontal : this.all;
  }
  reset(): void {
    this.all.reset();
    this.frontal.reset();
  }
}

/** Face scales of one iris source: per eye, and per frame whose two eyes both came from this source. */
class ScaleMedians {
  /** Every eye on its own (two a frame at most). */
  readonly eyes = new FrontalMedian(90, MIN_FRONTAL_SAMPLES);
  /** The mean of both eyes, one a frame: the pose's depth error between the eyes cancels in it. */
  readonly pairs = new FrontalMedian(45, MIN_FRONTAL_SAMPLES / 2);
  add(eyes: readonly number[], frontal: boolean): void {
    for (const value of eyes) this.eyes.add(value, frontal);
    if (eyes.length === 2) this.pairs.add((eyes[0]! + eyes[1]!) / 2, frontal);
  }
  /** The pairs' median once enough frames had both eyes, else the single eyes'. */
  get inForce(): FrontalMedian {
    return this.pairs.all.count >= MIN_PAIR_FRAMES ? this.pairs : this.eyes;
  }
  /** Eye measurements behind the median in force (a pair counts two). */
  get samples(): number {
    const m = this.inForce;
    return m.inForce.count * (m === this.pairs ? 2 : 1);
  }
  get count(): number {
    return this.eyes.all.count;
  }
  reset(): void {
    this.eyes.reset();
    this.pairs.reset();
  }
}

export interface FaceStateOptions {
  smoothing?: OneEuroOptions;
}

export class FaceStateBuilder {
  private readonly filter: OneEuroFilter;
  /** Face scales from image edges, and from landmarks. */
  private readonly edgeScale = new ScaleMedians();
  private readonly landmarkScale = new ScaleMedians();
  private source: IrisSource = 'landmarks';
  private previous: Pose | null = null;
  private lastQuaternion: [number, number, number, number] | null = null;
  private earLobes: EarLobeTrack | null = null;

  constructor(options: FaceStateOptions = {}) {
    this.filter = new OneEuroFilter({ minCutoff: 1.5, beta: 0.03, ...options.smoothing });
  }

  /**
   * Keep this shopper's ear lobes (`FaceState.earLobes`) with `track`, from the lobes the worker finds. Given
   * once an item asks for them (the session loads the track and the head model's lobes lazily: only earrings
   * need them); until then found lobes are not kept.
   */
  useEarLobes(track: EarLobeTrack | null): void {
    this.earLobes = track;
  }

  /** Whether to search the frame numbered `frameNumber` for ear lobes (`EarLobeTrack.wants`; every frame until a track is given). */
  wantsEarLobes(frameNumber: number): boolean {
    return this.earLobes?.wants(frameNumber) ?? true;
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
    this.edgeScale.reset();
    this.landmarkScale.reset();
    this.source = 'landmarks';
    this.earLobes?.reset();
  }

  /**
   * @param landmarks 478 image points in source pixels
   * @param irisDiameterMm the shopper's horizontal visible iris diameter (11.7 mm unless measured)
   * @param iris the worker's image fit of both irises' horizontal limbus edges, when it ran
   * @param earLobes the ear lobes the worker found on the frame, when an item asked for them
   */
  build(landmarks: readonly Vec2[], k: Intrinsics, timeMs: number, irisDiameterMm: number, iris?: { right: IrisEdgeFit; left: IrisEdgeFit } | null, earLobes?: FaceEarLobes): FaceState {
    const trusted = (fit: IrisEdgeFit | undefined): IrisEdgePoints | null => (fit && fit.ok ? { a: fit.a, b: fit.b, rows: fit.rowsUsed, residual: fit.residual, greyFallback: fit.greyFallback, colourNoiseBound: fit.colourNoiseBound } : null);
    const edges = { right: trusted(iris?.right), left: trusted(iris?.left) };
    const estimate = estimateFacePose(landmarks, k, this.previous ?? undefined, edges);
    this.previous = estimate.canonicalPose;
    const yaw = Math.abs(headYawDeg(estimate.canonicalPose.rotation));
    const frontal = yaw <= FRONTAL_YAW_DEG;
    if (yaw <= IRIS_RULER_MAX_YAW_DEG) {
      const measured = (source: IrisSource) =>
        estimate.eyes.filter((eye) => !eye.rejected && eye.source === source).map((eye) => faceScaleFromIris(eye.irisScale, irisDiameterMm));
      this.edgeScale.add(measured('edges'), frontal);
      this.landmarkScale.add(measured('landmarks'), frontal);
    }
    // The landmarks stand in until a few eyes are fitted on the image, unless there are no landmark eyes at all.
    this.source = this.edgeScale.count >= MIN_EDGE_SAMPLES || (this.edgeScale.count > 0 && this.landmarkScale.count === 0) ? 'edges' : 'landmarks';
    const faceScale = this.scaleFromPrior ? PRIOR_FACE_SCALE : this.scaleMedian.current();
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
    // Iris centres: the middle of the image-fitted horizontal diameter where there is one (closer to the
    // limbus centre than MediaPipe's centre landmark), else the landmark.
    const irisAt = (id: number, edge: IrisEdgePoints | null): Vec3 => {
      const m = applyMat3(pose.rotation, model[id]!);
      const seen = edge ? { x: (edge.a.x + edge.b.x) / 2, y: (edge.a.y + edge.b.y) / 2 } : landmarks[id]!;
      return backProject(k, seen, m.z * faceScale + pose.translation.z);
    };
    if (earLobes) this.earLobes?.add(earLobes, pose, faceScale, k);
    return {
      landmarks,
      pose,
      modelScale: faceScale,
      points,
      irisRight: irisAt(FACE.rightIrisCentre, estimate.eyes[0].rejected ? null : edges.right),
      irisLeft: irisAt(FACE.leftIrisCentre, estimate.eyes[1].rejected ? null : edges.left),
      score: Math.max(0, Math.min(1, 1 - estimate.rms / 20)),
      ...(this.earLobes && (earLobes || !this.earLobes.empty) ? { earLobes: this.earLobes.current() } : {}),
    };
  }

  private get scaleMedians(): ScaleMedians {
    return this.source === 'edges' ? this.edgeScale : this.landmarkScale;
  }

  private get scaleMedian(): FaceScaleEstimator {
    return this.scaleMedians.inForce.inForce;
  }

  /** How many eye measurements the face scale median in force is built on (a frame with both eyes counts two). */
  get scaleSamples(): number {
    return this.scaleMedians.samples;
  }

  /** Whether the face scale in force comes from frontal frames only (turned frames no longer count). */
  get scaleFromFrontal(): boolean {
    const m = this.scaleMedians.inForce;
    return m.inForce === m.frontal;
  }

  /** Whether no frame has measured the iris yet (every frame turned past `IRIS_RULER_MAX_YAW_DEG`): the face scale is `PRIOR_FACE_SCALE`. */
  get scaleFromPrior(): boolean {
    return this.scaleMedian.count === 0;
  }

  /** Whether the face scale in force comes from both eyes of each frame (not single eyes). */
  get scaleFromPairs(): boolean {
    return this.scaleMedians.inForce === this.scaleMedians.pairs;
  }

  /** Whether the face scale in force comes from image-fitted iris edges or from the iris landmarks. */
  get irisSource(): IrisSource {
    return this.source;
  }
}
