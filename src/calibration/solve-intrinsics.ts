/**
 * Camera intrinsics from a waved open hand: `solveIntrinsics(views, imageSize, options)`.
 *
 * Two methods: 'bundle' (default; rigid-hand bundle adjustment with per-frame articulation, pure
 * TypeScript, no OpenCV) and 'planar' (the seed paper's method: each hand flattened onto its plane, Zhang's
 * calibration through opencv.js, loaded lazily). See docs/calibration-solver.md.
 */
import { TryOnError } from '../core/errors.js';
import { normalizeArray } from '../math/linalg.js';
import { applyMat3Array, kabsch, mulMat3, rotationToRodrigues, transpose3, type Mat3 } from '../math/rotation.js';
import type { CameraMatrix, V3, Vec2, Vec3 } from '../math/types.js';
import { articulationGroups } from './articulation.js';
import { refineLandmarks, type GrayImage } from './landmark-refine.js';
import { PALM_POINTS, withPalmPoints } from './palm-points.js';
import { bundleAdjust, estimateNoiseModel, meanRotationVariance, resolvePoseAmbiguities, type BundleData, type BundleOptions, type BundleState } from './bundle-adjust.js';
import {
  allFinite,
  DEFAULT_OPENNESS_THRESHOLD,
  DEFAULT_PLANARITY_THRESHOLD,
  fitPlane,
  HAND_LANDMARKS,
  openness,
  planarity,
} from './hand-geometry.js';
import { loadOpenCV as defaultLoadOpenCV } from './opencv.js';
import { calibratePlanarOpenCV, closedFormFocal, homography, planarTarget, poseFromHomography } from './planar.js';

export interface HandView {
  /** The 21 MediaPipe hand landmarks in pixels of the image. */
  landmarks: readonly Vec2[];
  /** The 21 MediaPipe world landmarks, in metres, hand-centred (as MediaPipe gives them). */
  worldLandmarks: readonly Vec3[];
  /**
   * Optional grey (luma) image of the frame, or a crop of it around the hand with its offset, in the same
   * pixels as `landmarks`: lets 'bundle' refine the landmarks on the image (`refineLandmarks`).
   */
  image?: GrayImage;
}

export interface ImageSize {
  width: number;
  height: number;
}

export type CalibrationMethod = 'bundle' | 'planar';

/** Stable reasons for a rejected view. */
export type ViewRejectionReason =
  /** Fewer than 21 image or world landmarks. */
  | 'missing-landmarks'
  /** A landmark coordinate is NaN or infinite. */
  | 'non-finite-landmarks'
  /** The hand is not flat enough (planarity above `planarityThreshold`). */
  | 'not-planar'
  /** The fingers are not extended (openness below `opennessThreshold`). */
  | 'not-open'
  /** 'bundle' only: the view's reprojection error is far above the others' (motion blur, mistracking). */
  | 'reprojection-outlier'
  /** 'bundle' with images only: too few of the refined landmarks could be matched in this view. */
  | 'not-matched';

export interface RejectedView {
  index: number;
  reason: ViewRejectionReason;
}

/** A solve's camera matrix (fx, fy, cx, cy in pixels, see `Intrinsics`) with its distortion and diagnostics. */
export interface IntrinsicsSolution extends CameraMatrix {
  /** OpenCV order [k1, k2, p1, p2, k3]; zeros for 'bundle' (a pinhole model). */
  distortion: number[];
  /** RMS reprojection error, px (for 'bundle': of the shared rigid shape, articulation included in the error). */
  rms: number;
  /**
   * Standard deviation of fx, px, at the solution: from the Jacobian, or from the spread of the views'
   * evidence (cluster-robust) when that is larger (a tracker's errors are correlated within a frame).
   */
  fxStd: number;
  /** Number of views used by the final solve. */
  usedViews: number;
  rejectedViews: RejectedView[];
  method: CalibrationMethod;
  /** Whether the principal point was estimated (true) or fixed (false). */
  principalPointEstimated: boolean;
  /**
   * 'bundle' with images: how many points (of 31: the 21 landmarks and 10 palm points) were followed on the
   * image and used by the kept solve; 0 = MediaPipe's points were used (nothing followed, or that solve was
   * the less certain one).
   */
  refinedLandmarks: number;
  /**
   * 'bundle': std (deg, per axis) of the prior tying each view's rotation to the tracker's that the final
   * solve used: estimated from the data by default, 0 when it was switched off (the tracker's orientations
   * disagreed with the images); 0 for 'planar'.
   */
  rotationPriorDeg: number;
  /** The data's own fx before the focal-length prior was fused in (equals fx with `focalPrior: false`). */
  fxData?: number;
  /** Std of `fxData`, px: the solve's own std with the shared landmark bias (`sharedBiasStd`) added in quadrature. */
  fxStdData?: number;
  /** Share of the prior in the fused result's information, 0..1 (0 = data only: always so inside the consumer prior's flat range). */
  priorShare?: number;
}

export interface SolveIntrinsicsOptions {
  /** 'bundle' (default) or 'planar'. */
  method?: CalibrationMethod;
  /** Loads opencv.js for 'planar'. Default: `loadOpenCV(openCVUrl)` from ./opencv.ts. Never called by 'bundle'. */
  loadOpenCV?: () => Promise<unknown>;
  /** Browser URL of an ES module exporting `loadOpenCV` (for the default loader). Default: none. */
  openCVUrl?: string;
  /**
   * Principal point: true = estimate it, false = fix it (at `principalPoint`), 'auto' (default) = estimate it
   * and keep the estimate only when its std is below `principalPointMaxStd` of the image size and it lies in
   * the central 20 % of the image; otherwise fix it. For 'planar', 'auto' means estimate (the paper).
   */
  estimatePrincipalPoint?: 'auto' | boolean;
  /** Principal point used when it is fixed. Default: the image centre. */
  principalPoint?: Vec2;
  /** Kept for compatibility; no longer used ('auto' now estimates the principal point with a prior, see `principalPointPriorStd`). */
  principalPointMaxStd?: number;
  /** 'bundle', `estimatePrincipalPoint: 'auto'`: std of the principal-point prior around `principalPoint`, as a fraction of the width (cx) and height (cy). Default 0.015. */
  principalPointPriorStd?: number;
  /**
   * 'bundle', `estimatePrincipalPoint: 'auto'`: an estimate further than this many prior stds from
   * `principalPoint` is replaced by it (the solve redone with it fixed, the change in f added to fxStd).
   * Default 4 (6 % of the size); Infinity keeps any estimate.
   */
  principalPointGuardSigma?: number;
  /** Fewest usable views. Default 6. */
  minViews?: number;
  /** Smallest RMS angle (deg) of the hand-plane normals about their mean. Default 8. */
  minTiltDeg?: number;
  /** Planarity rejection threshold (RMS distance to plane over palm length). Default 0.12. */
  planarityThreshold?: number;
  /** Openness rejection threshold (mean finger straightness, 1 = straight). Default 0.85. */
  opennessThreshold?: number;
  /** 'bundle': landmark noise, px. Default: estimated from the residuals (with a scale of the articulation profile), starting at 2. */
  pixelNoise?: number;
  /** 'bundle': std of the shape prior around the tracker's mean world landmarks, mm. Default 8. */
  shapePriorMm?: number;
  /**
   * 'bundle': how the fingers may flex from view to view. 'joints' (default): each finger's PIP, DIP and tip
   * move together by small rotations of its joints (a few degrees of flex and splay), plus a small
   * independent term per landmark; 'independent': every landmark moves on its own (`articulationMm`).
   */
  articulationModel?: 'joints' | 'independent';
  /** 'bundle': per-landmark independent articulation std (21 values), mm. Default: `DEFAULT_ARTICULATION_MM` ('joints') or `INDEPENDENT_ARTICULATION_MM`. */
  articulationMm?: readonly number[];
  /** 'bundle': horizontal field-of-view range of the coarse focal profile, degrees. Default [40, 110]. */
  fovRangeDeg?: [number, number];
  /** 'bundle': number of focal lengths in the coarse profile. Default 8 (plus the closed-form estimate). */
  profileSteps?: number;
  /** 'bundle': Huber threshold on the whitened residual (in stds). Default 2.5. */
  huber?: number;
  /** 'bundle': drop views whose reprojection RMS exceeds 3x the median and re-solve once. Default true. */
  rejectOutliers?: boolean;
  /**
   * 'bundle': std (deg) of a prior tying each view's hand rotation to the orientation of the tracker's world
   * landmarks (MediaPipe reports them rotated like the camera). 0 disables it. Default 5 (a tracker's per-frame
   * orientation error is several degrees).
   */
  rotationPriorDeg?: number;
  /**
   * 'bundle': when every view carries an `image`, follow the landmarks and palm points on the image (patch
   * matching against a reference view), solve on the matched points too, and keep whichever solve has the
   * smaller fxStd. Default true; views without images are never refined.
   */
  refineLandmarks?: boolean;
  /** 'bundle': fx and fy estimated separately. Default false (fx = fy). */
  separateFocal?: boolean;
  /**
   * Prior on the focal length (see `FOCAL_PRIOR`): 'consumer' (default) = consumer front cameras and webcams,
   * flat over `FOCAL_PRIOR.hfovRangeDeg` horizontal with soft shoulders; `{ fx, relStd }` = a given Gaussian
   * prior (px, relative std); false = none (no fusion, no plausibility check). The data's estimate is fused with it (in ln f), and
   * a solve the data cannot carry or that no plausible camera explains is rejected: `calibration-degenerate`,
   * "Not enough tilt".
   */
  focalPrior?: 'consumer' | { fx: number; relStd: number } | false;
  /**
   * Relative std of the error every view shares (the landmarker's bias), added in quadrature to fxStd.
   * Default `LANDMARK_SHARED_BIAS` (0.02); 0 for exact synthetic data.
   */
  sharedBiasStd?: number;
}

/**
 * The physically informed prior on the focal length. Consumer front cameras and webcams span roughly 50-90
 * degrees of horizontal field of view (makers' diagonal figures: Logitech C270 55 deg, C920 78 deg, Brio
 * 65-90 deg; phone front cameras 70-85 deg across the long side, so 50-65 deg horizontally when upright).
 * The prior is flat in ln f over that range (no camera in it is preferred, so a 75 deg camera is not pulled
 * towards 69 deg) with Gaussian shoulders beyond its ends (std `edgeRelStd`). See docs/calibration-solver.md.
 */
export const FOCAL_PRIOR = {
  /** Horizontal fields of view (across the image width) the prior holds equally likely, degrees. */
  hfovRangeDeg: [50, 90] as const,
  /** Std of ln f of the shoulders beyond the range's ends (10 % of f). */
  edgeRelStd: 0.1,
  /**
   * The prior's uncertainty as a relative std of f: the flat range's std in ln f, ln(f50 / f90) / sqrt(12)
   * = 0.22. What a calibration has to beat; the data must be at least twice as certain (`maxDataToPriorStd`).
   */
  relStd: Math.log(Math.tan((45 * Math.PI) / 180) / Math.tan((25 * Math.PI) / 180)) / Math.sqrt(12),
  /**
   * Horizontal fields of view a calibrated (fused) result may have, degrees: outside it the result is
   * rejected ("Not enough tilt") however small its stated error (no consumer front camera or webcam is that
   * wide or narrow; 103 deg was seen on an under-determined real clip).
   */
  plausibleHfovDeg: [40, 100] as const,
  /** A data estimate further than this many combined sigmas beyond the range is rejected: no plausible camera explains it. */
  maxConflictSigma: 3,
  /**
   * The data must be at least this much more certain than the prior (data std <= ratio x `relStd`, 11 %);
   * else the run is under-determined and rejected ("Not enough tilt").
   */
  maxDataToPriorStd: 0.5,
} as const;

/** A focal-length prior in ln f: flat over [lnLo, lnHi], Gaussian shoulders of std `edge` beyond. */
interface LogPrior { lnLo: number; lnHi: number; edge: number; relStd: number }

/**
 * The consumer-camera focal-length prior for an image: `fx` its centre (the geometric mean of the range's
 * ends), `fxMin`-`fxMax` the flat range (90 and 50 deg horizontal), `relStd` its uncertainty.
 */
export function focalPrior(imageSize: ImageSize): { fx: number; fxMin: number; fxMax: number; relStd: number; edgeRelStd: number } {
  const [lo, hi] = FOCAL_PRIOR.hfovRangeDeg;
  const fAt = (deg: number) => imageSize.width / 2 / Math.tan((deg * Math.PI) / 360);
  return { fx: Math.sqrt(fAt(lo) * fAt(hi)), fxMin: fAt(hi), fxMax: fAt(lo), relStd: FOCAL_PRIOR.relStd, edgeRelStd: FOCAL_PRIOR.edgeRelStd };
}

/**
 * Relative std of the focal-length error that every view of a capture shares, from MediaPipe's landmarks:
 * on renders through cameras that are not the project's own, right hands (and left hands on the mirrored
 * frame) came out -0.7 to +2.5 % off (RMS ~1.6 %) while the same solver on the true joints gave +0.2 %, and
 * resampling views cannot see that part. Added in quadrature to fxStd (docs/calibration-solver.md).
 */
export const LANDMARK_SHARED_BIAS = 0.02;

/** Horizontal field of view of fx over a width, degrees. */
const hfovDeg = (fx: number, width: number) => (2 * Math.atan(width / 2 / fx) * 180) / Math.PI;

function notEnoughTilt(why: string): TryOnError {
  return new TryOnError(
    'calibration-degenerate',
    `Not enough tilt: ${why}. Tilt your hand left, right, towards and away from the camera (20-40 degrees) while waving it slowly.`,
  );
}

/**
 * The data's solution, made honest and plausible: the shared landmark bias added to fxStd, the focal-length
 * prior fused in (ln f, Gaussian; fy follows fx's ratio), and runs the data cannot carry rejected.
 */
export function applyFocalPrior(sol: IntrinsicsSolution, imageSize: ImageSize, options: SolveIntrinsicsOptions = {}): IntrinsicsSolution {
  const shared = options.sharedBiasStd ?? LANDMARK_SHARED_BIAS;
  const dataRel = Math.hypot(sol.fxStd / sol.fx, shared);
  const out: IntrinsicsSolution = { ...sol, fxStd: dataRel * sol.fx, fxData: sol.fx, fxStdData: dataRel * sol.fx, priorShare: 0 };
  const spec = options.focalPrior ?? 'consumer';
  if (spec === false) return out;
  let prior: LogPrior;
  if (spec === 'consumer') {
    const c = focalPrior(imageSize);
    prior = { lnLo: Math.log(c.fxMin), lnHi: Math.log(c.fxMax), edge: c.edgeRelStd, relStd: c.relStd };
  } else {
    if (!(spec.fx > 0) || !(spec.relStd > 0)) throw new TryOnError('invalid-argument', 'focalPrior needs a positive fx and relStd.');
    prior = { lnLo: Math.log(spec.fx), lnHi: Math.log(spec.fx), edge: spec.relStd, relStd: spec.relStd };
  }
  const fov = hfovDeg(sol.fx, imageSize.width);
  if (!Number.isFinite(dataRel) || dataRel > FOCAL_PRIOR.maxDataToPriorStd * prior.relStd) {
    throw notEnoughTilt(`the views leave the focal length uncertain by ${Number.isFinite(dataRel) ? (dataRel * 100).toFixed(1) : 'infinite'} % (${fov.toFixed(0)} deg field of view), no better than a typical camera's`);
  }
  // Distance of the data's ln f beyond the flat range (0 inside), and the nearest end.
  const ln = Math.log(sol.fx);
  const end = ln < prior.lnLo ? prior.lnLo : ln > prior.lnHi ? prior.lnHi : ln;
  const z = (ln - end) / Math.hypot(dataRel, prior.edge);
  if (Math.abs(z) > FOCAL_PRIOR.maxConflictSigma) {
    throw notEnoughTilt(`the views point to a ${fov.toFixed(0)} deg field of view, which no front camera or webcam has (${Math.abs(z).toFixed(1)} sigma beyond the typical ones)`);
  }
  // Inside the range the prior is flat: the data's answer stands. Beyond it, the posterior's mode is the
  // Gaussian fusion with the nearest end's shoulder (it stays beyond that end).
  let fx = sol.fx, rel = dataRel, share = 0;
  if (end !== ln) {
    const wd = 1 / (dataRel * dataRel), wp = 1 / (prior.edge * prior.edge);
    fx = Math.exp((wd * ln + wp * end) / (wd + wp));
    rel = 1 / Math.sqrt(wd + wp);
    share = wp / (wd + wp);
  }
  const h = hfovDeg(fx, imageSize.width);
  if (h < FOCAL_PRIOR.plausibleHfovDeg[0] || h > FOCAL_PRIOR.plausibleHfovDeg[1]) {
    throw notEnoughTilt(`the views point to a ${h.toFixed(0)} deg field of view, outside what front cameras and webcams have`);
  }
  return { ...out, fx, fy: sol.fy * (fx / sol.fx), fxStd: rel * fx, priorShare: share };
}

/**
 * Default articulation std per landmark, mm, with the 'joints' model: what the finger-joint model
 * (./articulation.ts) leaves, small and growing towards the tips. Both are scaled by the noise estimate.
 */
export const DEFAULT_ARTICULATION_MM: readonly number[] = [
  0.3, // wrist
  0.5, 0.8, 1.2, 1.6, // thumb CMC, MCP, IP, tip
  0.3, 0.6, 1, 1.4, // index
  0.3, 0.6, 1, 1.4, // middle
  0.3, 0.6, 1, 1.4, // ring
  0.3, 0.6, 1, 1.4, // pinky
];

/** Articulation std per landmark, mm, with the 'independent' model: tight at the palm, looser towards the fingertips. */
export const INDEPENDENT_ARTICULATION_MM: readonly number[] = [
  1.5, // wrist
  2.5, 4, 6, 8, // thumb CMC, MCP, IP, tip
  1.5, 3, 5, 7, // index
  1.5, 3, 5, 7, // middle
  1.5, 3, 5, 7, // ring
  1.5, 3, 5, 7, // pinky
];

const DEG = Math.PI / 180;

interface Prepared {
  used: number[];
  rejected: RejectedView[];
  worldMm: Float64Array[];
}

function prepare(views: readonly HandView[], o: { planarity: number; openness: number }): Prepared {
  const used: number[] = [];
  const rejected: RejectedView[] = [];
  const worldMm: Float64Array[] = [];
  views.forEach((view, index) => {
    const lm = view?.landmarks;
    const wl = view?.worldLandmarks;
    if (!lm || !wl || lm.length < HAND_LANDMARKS || wl.length < HAND_LANDMARKS) {
      rejected.push({ index, reason: 'missing-landmarks' });
      return;
    }
    if (!allFinite(lm as { x: number; y: number }[]) || !allFinite(wl as Vec3[])) {
      rejected.push({ index, reason: 'non-finite-landmarks' });
      return;
    }
    const mm = wl.slice(0, HAND_LANDMARKS).map((p) => ({ x: p.x * 1000, y: p.y * 1000, z: p.z * 1000 }));
    if (!(planarity(mm) <= o.planarity)) {
      rejected.push({ index, reason: 'not-planar' });
      return;
    }
    if (!(openness(mm) >= o.openness)) {
      rejected.push({ index, reason: 'not-open' });
      return;
    }
    used.push(index);
    const a = new Float64Array(HAND_LANDMARKS * 3);
    mm.forEach((p, i) => a.set([p.x, p.y, p.z], i * 3));
    worldMm.push(a);
  });
  return { used, rejected, worldMm };
}

/** Procrustes mean of the views' world landmarks, in the canonical frame of its plane (z = normal). */
function meanShape(worldMm: readonly Float64Array[]): { shape: Float64Array; rotations: Mat3[] } {
  const n = HAND_LANDMARKS;
  let ref = Float64Array.from(worldMm[0]!);
  let rotations: Mat3[] = [];
  for (let iter = 0; iter < 3; iter++) {
    const acc = new Float64Array(n * 3);
    rotations = [];
    for (const w of worldMm) {
      const { r, t } = kabsch(w, ref, n); // world -> ref
      rotations.push(r);
      for (let i = 0; i < n; i++) {
        const p = applyMat3Array(r, w, i * 3);
        for (let k = 0; k < 3; k++) acc[i * 3 + k]! += (p[k]! + t[k]!) / worldMm.length;
      }
    }
    ref = acc;
  }
  // Canonical frame: centroid origin, plane axes (u, v, normal).
  const pl = fitPlane(ref);
  const shape = new Float64Array(n * 3);
  for (let i = 0; i < n; i++) {
    const d = [ref[i * 3]! - pl.centroid[0], ref[i * 3 + 1]! - pl.centroid[1], ref[i * 3 + 2]! - pl.centroid[2]];
    const axes = [pl.u, pl.v, pl.normal];
    for (let k = 0; k < 3; k++) shape[i * 3 + k] = d[0]! * axes[k]![0] + d[1]! * axes[k]![1] + d[2]! * axes[k]![2];
  }
  // Rotation canonical -> each view's world frame: world = R_v^T (ref) and ref = B^T canonical.
  const b: Mat3 = [pl.u[0], pl.v[0], pl.normal[0], pl.u[1], pl.v[1], pl.normal[1], pl.u[2], pl.v[2], pl.normal[2]];
  const out = rotations.map((r) => {
    // R_v maps world -> ref; inverse is R_v^T. canonical -> ref is b (columns u, v, n).
    const rt: Mat3 = [r[0]!, r[3]!, r[6]!, r[1]!, r[4]!, r[7]!, r[2]!, r[5]!, r[8]!];
    const m = new Array<number>(9).fill(0);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) for (let k = 0; k < 3; k++) m[i * 3 + j]! += rt[i * 3 + k]! * b[k * 3 + j]!;
    return m;
  });
  return { shape, rotations: out };
}

/**
 * The rotation prior is dropped when the tracker's rotations disagree with the free solve's by more than this
 * many times the prior's std (per-axis RMS). Synthetic sets (3-5 deg orientation error): 2.8-5.4 deg; real
 * MediaPipe on rendered hands: 15-22 deg, with a systematic component (too little tilt) that no variance
 * can absorb, so the prior is switched off rather than widened.
 */
const ROTATION_PRIOR_CHECK = 2;
/**
 * Narrowest width (deg per axis) the data may give the rotation prior: a floor against an estimate that comes
 * out near zero by chance (it is a difference of two variances).
 */
const ROTATION_PRIOR_MIN_DEG = 1.5;

/** Per-axis RMS angle (deg) between the solved view rotations and the tracker's (prior) rotations. */
export function rotationDisagreementDeg(state: BundleState, priors: readonly Mat3[]): number {
  let s = 0;
  state.poses.forEach((p, j) => {
    const d = rotationToRodrigues(mulMat3(transpose3(priors[j]!), p.r));
    s += d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
  });
  return Math.sqrt(s / (3 * Math.max(1, state.poses.length))) / DEG;
}

/** RMS angle (deg) of unit normals about their mean direction. */
export function tiltSpreadDeg(normals: readonly V3[]): number {
  const m = normalizeArray(normals.reduce<V3>((a, n) => [a[0] + n[0], a[1] + n[1], a[2] + n[2]], [0, 0, 0]));
  let s = 0;
  for (const n of normals) {
    const c = Math.max(-1, Math.min(1, n[0] * m[0] + n[1] * m[1] + n[2] * m[2]));
    s += Math.acos(c) ** 2;
  }
  return Math.sqrt(s / Math.max(1, normals.length)) / DEG;
}

/** Fewest refined landmarks worth solving on, and fewest matched landmarks for a view to stay in that solve. */
const MIN_REFINED_LANDMARKS = 8;
const MIN_MATCHED_PER_VIEW = 6;

/** Homography from the prior shape's plane to a view's observed points (NaN = not observed, skipped). */
function observedHomography(planeXY: Float64Array, im: Float64Array): number[] | null {
  const src: number[] = [];
  const dst: number[] = [];
  for (let i = 0; i < planeXY.length / 2; i++) {
    if (Number.isNaN(im[i * 2]!)) continue;
    src.push(planeXY[i * 2]!, planeXY[i * 2 + 1]!);
    dst.push(im[i * 2]!, im[i * 2 + 1]!);
  }
  return src.length >= 8 ? homography(src, dst, src.length / 2) : null;
}

/**
 * Iterations of the first full solve. Fewer (15-30) left the solver equally accurate on the synthetic sets
 * but stuck on the refined 75 deg photo plane of the e2e test (+11 % instead of -1 %).
 */
const FIRST_ITERATIONS = 40;

/**
 * 'auto' principal point: an estimate beyond this many prior stds (6 % of the size) from the centre is
 * replaced by the centre (see run()). Not 3: on MediaPipe's points the principal point absorbs part of the
 * landmarks' shared bias, and fixing it costs f (e2e skinned hand, 56 deg: the estimate 5.5 % off gave f
 * +0.9 %, fixed at the true centre +3.5 %); only a clearly implausible estimate is overruled.
 */
const PP_GUARD_SIGMA = 4;

/** Most views the coarse focal-length profile runs on. */
const PROFILE_VIEWS = 16;

/** `count` indices spread evenly over 0..n-1 (all of them when n <= count). */
function evenlySpaced(n: number, count: number): number[] {
  if (n <= count) return Array.from({ length: n }, (_, i) => i);
  return Array.from({ length: count }, (_, k) => Math.round((k * (n - 1)) / (count - 1)));
}

/** Views whose reprojection RMS is over twice the median: candidates for the other planar pose branch. */
function suspectViews(viewRms: readonly number[]): number[] {
  const sorted = viewRms.slice().sort((a, b) => a - b);
  const med = sorted[Math.floor(sorted.length / 2)] ?? 0;
  const out: number[] = [];
  viewRms.forEach((e, v) => { if (e > 2 * med) out.push(v); });
  return out;
}

function degenerateTooFew(usable: number, min: number, rejected: RejectedView[]): TryOnError {
  const why = rejected.length ? ` (${rejected.length} rejected: ${summarise(rejected)})` : '';
  return new TryOnError(
    'calibration-degenerate',
    `Calibration needs at least ${min} usable views of the open hand, got ${usable}${why}. Keep the hand open and flat and wave it slowly across the camera, tilting it left, right, up and down.`,
  );
}

function degenerateTilt(spread: number, min: number): TryOnError {
  return notEnoughTilt(`the hand stayed too square to the camera (tilt spread ${spread.toFixed(1)} deg, need ${min} deg), so the focal length cannot be measured`);
}

function summarise(rejected: readonly RejectedView[]): string {
  const counts = new Map<string, number>();
  for (const r of rejected) counts.set(r.reason, (counts.get(r.reason) ?? 0) + 1);
  return [...counts].map(([k, v]) => `${v} ${k}`).join(', ');
}

/** Solves the camera intrinsics from views of a waved open hand. Rejects with TryOnError('calibration-degenerate'). */
export async function solveIntrinsics(
  views: readonly HandView[],
  imageSize: ImageSize,
  options: SolveIntrinsicsOptions = {},
): Promise<IntrinsicsSolution> {
  if (!imageSize || !(imageSize.width > 0) || !(imageSize.height > 0)) {
    throw new TryOnError('invalid-argument', 'imageSize must have a positive width and height in pixels.');
  }
  if (!Array.isArray(views)) throw new TryOnError('invalid-argument', 'views must be an array of hand views.');
  const method = options.method ?? 'bundle';
  const minViews = options.minViews ?? 6;
  const minTilt = options.minTiltDeg ?? 8;
  const prep = prepare(views, {
    planarity: options.planarityThreshold ?? DEFAULT_PLANARITY_THRESHOLD,
    openness: options.opennessThreshold ?? DEFAULT_OPENNESS_THRESHOLD,
  });
  if (prep.used.length < minViews) throw degenerateTooFew(prep.used.length, minViews, prep.rejected);
  const { shape, rotations } = meanShape(prep.worldMm);
  const spread = tiltSpreadDeg(rotations.map((r) => [r[2]!, r[5]!, r[8]!] as V3));
  if (spread < minTilt) throw degenerateTilt(spread, minTilt);
  const images = prep.used.map((i) => views[i]!.landmarks.slice(0, HAND_LANDMARKS));
  if (method === 'planar') return applyFocalPrior(await solvePlanar(prep, images, imageSize, options), imageSize, options);
  if (method !== 'bundle') throw new TryOnError('invalid-argument', `Unknown calibration method '${String(method)}'.`);
  return applyFocalPrior(solveBundle(prep, shape, rotations, images, imageSize, options, minViews, minTilt, views), imageSize, options);
}

async function solvePlanar(
  prep: Prepared,
  images: (readonly Vec2[])[],
  imageSize: ImageSize,
  options: SolveIntrinsicsOptions,
): Promise<IntrinsicsSolution> {
  const load = options.loadOpenCV ?? (() => defaultLoadOpenCV(options.openCVUrl));
  const cv = await load();
  const targets = prep.worldMm.map((w) => {
    const pts: Vec3[] = [];
    for (let i = 0; i < HAND_LANDMARKS; i++) pts.push({ x: w[i * 3]!, y: w[i * 3 + 1]!, z: w[i * 3 + 2]! });
    return planarTarget(pts).xy;
  });
  const fix = options.estimatePrincipalPoint === false;
  let r;
  try {
    r = calibratePlanarOpenCV(cv, targets, images, imageSize, fix);
  } catch (err) {
    throw new TryOnError('calibration-degenerate', 'OpenCV could not calibrate from these views: wave the open hand with more tilt.', { cause: err });
  }
  if (!(r.fx > 0) || !Number.isFinite(r.fx)) {
    throw new TryOnError('calibration-degenerate', 'The planar calibration did not converge: wave the open hand with more tilt.');
  }
  return {
    fx: r.fx,
    fy: r.fy,
    cx: r.cx,
    cy: r.cy,
    distortion: r.distortion,
    rms: r.rms,
    fxStd: r.fxStd,
    usedViews: prep.used.length,
    rejectedViews: prep.rejected.slice().sort((a, b) => a.index - b.index),
    method: 'planar',
    principalPointEstimated: !fix,
    refinedLandmarks: 0,
    rotationPriorDeg: 0,
  };
}

/** One set of views for the solve: MediaPipe's points, or the points followed on the image. */
interface Candidate {
  idx: number[];
  imgs: Float64Array[];
  rots: Mat3[];
  prior: Float64Array;
  articulationMm: readonly number[];
  refinedCount: number;
  rejected: RejectedView[];
}

/**
 * Landmark refinement on the image (when every view carries a grey image): the surface point under each
 * landmark, and under each palm point (./palm-points.ts), of a reference view is followed into the other
 * views by patch matching, and the solve then uses those points only: MediaPipe's own points carry a
 * tilt-dependent bias that goes straight into f. The palm points join the hand shape, their prior from the
 * tracker's shape. Null when the images are missing or too few points match.
 */
function refinedCandidate(raw: Candidate, frames: readonly HandView[], minViews: number): Candidate | null {
  const grays = raw.idx.map((k) => frames[k]?.image);
  if (!grays.every((g): g is GrayImage => !!g && g.width > 0 && g.height > 0)) return null;
  const rf = refineLandmarks(raw.imgs.map((a) => withPalmPoints(a, 2)), grays);
  const use = rf.refined;
  const count = use.filter(Boolean).length;
  if (count < MIN_REFINED_LANDMARKS) return null;
  const refined = rf.image.map((a) => Float64Array.from(a, (x, k) => (use[k >> 1] ? x : NaN)));
  // A view needs enough matched points for its pose; the others leave the solve.
  const keep = refined.map((a) => {
    let n = 0;
    for (let k = 0; k < a.length; k += 2) if (!Number.isNaN(a[k]!)) n++;
    return n >= MIN_MATCHED_PER_VIEW;
  });
  if (keep.filter(Boolean).length < minViews) return null;
  const rejected = raw.rejected.slice();
  keep.forEach((k, j) => { if (!k) rejected.push({ index: raw.idx[j]!, reason: 'not-matched' }); });
  return {
    idx: raw.idx.filter((_, j) => keep[j]),
    imgs: refined.filter((_, j) => keep[j]),
    rots: raw.rots.filter((_, j) => keep[j]),
    prior: withPalmPoints(raw.prior, 3),
    // The palm points move with the palm: the articulation of the palm landmarks.
    articulationMm: [...raw.articulationMm.slice(0, HAND_LANDMARKS), ...PALM_POINTS.map(() => raw.articulationMm[0]!)],
    refinedCount: count,
    rejected,
  };
}

function solveBundle(
  prep: Prepared,
  shape: Float64Array,
  rotationsIn: Mat3[],
  images: (readonly Vec2[])[],
  imageSize: ImageSize,
  options: SolveIntrinsicsOptions,
  minViews: number,
  minTilt: number,
  frames: readonly HandView[],
): IntrinsicsSolution {
  const { width, height } = imageSize;
  const c0 = options.principalPoint ?? { x: (width - 1) / 2, y: (height - 1) / 2 };
  const ppMode = options.estimatePrincipalPoint ?? 'auto';
  const jointModel = (options.articulationModel ?? 'joints') === 'joints';
  const base0: BundleOptions = {
    pixelNoise: options.pixelNoise ?? 2,
    shapePriorMm: options.shapePriorMm ?? 8,
    articulationMm: options.articulationMm ?? (jointModel ? DEFAULT_ARTICULATION_MM : INDEPENDENT_ARTICULATION_MM),
    huber: options.huber ?? 2.5,
    estimateFocal: true,
    shareFocal: !options.separateFocal,
    estimatePrincipalPoint: false,
    estimateShape: true,
    maxIterations: 60,
    rotationPriorDeg: options.rotationPriorDeg ?? 5,
  };
  if (base0.articulationMm.length < HAND_LANDMARKS) throw new TryOnError('invalid-argument', 'articulationMm needs 21 values.');
  const raw: Candidate = {
    idx: prep.used.slice(),
    imgs: images.map((lm) => Float64Array.from(lm.flatMap((p) => [p.x, p.y]))),
    rots: rotationsIn.slice(),
    prior: shape,
    articulationMm: base0.articulationMm,
    refinedCount: 0,
    rejected: prep.rejected.slice(),
  };
  const refined = (options.refineLandmarks ?? true) ? refinedCandidate(raw, frames, minViews) : null;
  if (!refined) return run(raw);
  // Points followed on the image are only better when they say more about f: on a textured but lit and
  // articulated hand the matched points may be few, clustered on the palm and imprecise. Both solves are
  // made and the one whose (cluster-robust, so honest) fxStd is smaller is kept.
  const attempt = (c: Candidate): IntrinsicsSolution | TryOnError => {
    try {
      return run(c);
    } catch (e) {
      if (e instanceof TryOnError) return e;
      throw e;
    }
  };
  const fromImage = attempt(refined);
  const fromTracker = attempt(raw);
  if (fromImage instanceof TryOnError) {
    if (fromTracker instanceof TryOnError) throw fromTracker;
    return fromTracker;
  }
  if (fromTracker instanceof TryOnError) return fromImage;
  return fromImage.fxStd / fromImage.fx <= fromTracker.fxStd / fromTracker.fx ? fromImage : fromTracker;

  /** Everything after the refinement, on one set of views. */
  function run(c: Candidate): IntrinsicsSolution {
    const base: BundleOptions = { ...base0, articulationMm: c.articulationMm };
    let idx = c.idx.slice();
    let imgs = c.imgs;
    let rots = c.rots;
    const prior = c.prior;
    const refinedCount = c.refinedCount;
    const rejected = c.rejected.slice();
    const points = prior.length / 3;
    const planeXY = new Float64Array(points * 2);
    for (let i = 0; i < points; i++) {
      planeXY[i * 2] = prior[i * 3]!;
      planeXY[i * 2 + 1] = prior[i * 3 + 1]!;
    }
    const hs = imgs.map((im) => observedHomography(planeXY, im));
    if (hs.some((h) => !h)) throw new TryOnError('calibration-degenerate', 'A view has collinear landmarks: keep the hand open.');

    const initAt = (f: number, hsNow: number[][], viewIndex?: readonly number[]): BundleState => ({
      fx: f,
      fy: f,
      cx: c0.x,
      cy: c0.y,
      // Start flat (the homographies that give the poses assume a plane); the prior stays the tracker's shape.
      shape: Float64Array.from(prior, (v, k) => (k % 3 === 2 ? 0 : v)),
      poses: hsNow.map((h, j) => {
        const p = poseFromHomography(h, f, f, c0.x, c0.y);
        // Planar pose ambiguity: when the homography's rotation disagrees with the tracker's, take the tracker's.
        const d = rotationToRodrigues(mulMat3(transpose3(rots[viewIndex ? viewIndex[j]! : j]!), p.r));
        if (base.rotationPriorDeg && Math.hypot(d[0], d[1], d[2]) > 30 * DEG) p.r = rots[viewIndex ? viewIndex[j]! : j]!.slice();
        return p;
      }),
    });
    // Joint groups for the landmarks; any palm points stand alone, like the palm landmarks.
    const articulation = jointModel
      ? [...articulationGroups(shape), ...Array.from({ length: points - HAND_LANDMARKS }, (_, j) => ({ points: [HAND_LANDMARKS + j], basis: new Float64Array(0), m: 0 }))]
      : undefined;
    let data: BundleData = { image: imgs, shapePrior: prior, rotationPrior: rots, articulation };

    // The rotation prior ('auto'): the first solves go without it, and it is switched on afterwards only
    // if the data agree with it (below). A tracker's orientation can be off by tens of degrees, and a prior
    // active from the start pulls the solve into a basin where it then looks consistent.
    const priorLater = options.rotationPriorDeg === undefined && !!base.rotationPriorDeg;
    const rotationPriorDeg = base.rotationPriorDeg ?? 0;
    if (priorLater) base.rotationPriorDeg = 0;

    // Coarse profile over f (fixed f, free poses and shape), then refine the best.
    const [fovLo, fovHi] = options.fovRangeDeg ?? [40, 110];
    const fMax = width / 2 / Math.tan((fovLo * DEG) / 2);
    const fMin = width / 2 / Math.tan((fovHi * DEG) / 2);
    const steps = Math.max(2, options.profileSteps ?? 8);
    const candidates: number[] = [];
    for (let k = 0; k < steps; k++) candidates.push(fMin * Math.pow(fMax / fMin, k / (steps - 1)));
    const fClosed = closedFormFocal(hs as number[][], c0.x, c0.y);
    if (Number.isFinite(fClosed) && fClosed > fMin * 0.8 && fClosed < fMax * 1.25) candidates.push(fClosed);
    // The profile only picks the basin: it runs on at most PROFILE_VIEWS views spread over the set, and the
    // winning focal length then starts the full solve from the homography poses of every view.
    const pick = evenlySpaced(imgs.length, PROFILE_VIEWS);
    const profileData: BundleData = { ...data, image: pick.map((j) => imgs[j]!), rotationPrior: pick.map((j) => rots[j]!) };
    const profileHs = pick.map((j) => hs[j]!) as number[][];
    let bestF = NaN;
    let bestCost = Infinity;
    for (const f of candidates) {
      const r = bundleAdjust(initAt(f, profileHs, pick), profileData, { ...base, estimateFocal: false, estimateShape: false, maxIterations: 8 });
      if (Number.isFinite(r.cost) && r.cost < bestCost) {
        bestCost = r.cost;
        bestF = f;
      }
    }
    if (!Number.isFinite(bestF)) throw notEnoughTilt('no focal length fits these views (wave the open hand in good light)');
    const best = bundleAdjust(initAt(bestF, hs as number[][]), data, { ...base, estimateFocal: false, estimateShape: false, maxIterations: 8 });
    // Re-solves below start from a converged state: capped to keep the worst case fast.
    // Views in the wrong branch of the planar pose ambiguity show up as reprojection errors well above the
    // rest: try their twin pose (before and after the joint solve), and re-solve when one flips.
    resolvePoseAmbiguities(best.state, data, base, suspectViews(best.viewRms));
    let sol = bundleAdjust(best.state, data, { ...base, maxIterations: FIRST_ITERATIONS, covariance: false });
    const suspects = suspectViews(sol.viewRms);
    if (suspects.length) {
      const st = { ...sol.state, poses: sol.state.poses.slice() };
      if (resolvePoseAmbiguities(st, data, base, suspects)) sol = bundleAdjust(st, data, { ...base, maxIterations: 20, covariance: false });
    }

    // Landmark noise: unless given, estimate it from the residuals (articulation model held fixed), so the
    // data and the priors are weighted by the noise these views really have.
    if (options.pixelNoise === undefined) {
      const nm = estimateNoiseModel(sol.state, data, base, 1);
      base.pixelNoise = nm.pixelNoise;
      if (options.articulationMm === undefined) {
        base.articulationMm = base.articulationMm.map((a) => a * nm.articulationScale);
        base.jointScale = (base.jointScale ?? 1) * nm.articulationScale;
      }
    }

    // Data check of the rotation prior: the per-axis RMS angle between the prior-free solution's rotations and
    // the tracker's. A real tracker's orientation can be off by tens of degrees, and systematically
    // (MediaPipe reports too little tilt on strongly tilted or flat hands): a prior that tight then drags
    // the tilt, and with it f. Only when the disagreement is within the prior's reach is it switched on
    // (widening it does not remove a bias).
    if (priorLater) {
      const dis = rotationDisagreementDeg(sol.state, rots);
      if (dis <= rotationPriorDeg * ROTATION_PRIOR_CHECK) {
        // Its width, from the same disagreement: what the tracker's own orientation error must be, given
        // the solve's share of it (method of moments), between ROTATION_PRIOR_MIN_DEG and the default.
        const solveVar = meanRotationVariance(sol.state, data, base) / (DEG * DEG);
        const tracker = Math.sqrt(Math.max(0, dis * dis - (Number.isFinite(solveVar) ? solveVar : 0)));
        base.rotationPriorDeg = Math.min(rotationPriorDeg, Math.max(ROTATION_PRIOR_MIN_DEG, tracker));
      }
    }
    sol = bundleAdjust(sol.state, data, { ...base, maxIterations: 25, covariance: false });

    // Outlier views: reprojection RMS far above the median.
    if (options.rejectOutliers ?? true) {
      const sorted = sol.viewRms.slice().sort((a, b) => a - b);
      const med = sorted[Math.floor(sorted.length / 2)]!;
      const limit = Math.max(3 * med, 3 * base.pixelNoise);
      const keep = sol.viewRms.map((e) => e <= limit);
      if (keep.some((k) => !k)) {
        keep.forEach((k, j) => { if (!k) rejected.push({ index: idx[j]!, reason: 'reprojection-outlier' }); });
        idx = idx.filter((_, j) => keep[j]);
        if (idx.length < minViews) throw degenerateTooFew(idx.length, minViews, rejected);
        imgs = imgs.filter((_, j) => keep[j]);
        rots = rots.filter((_, j) => keep[j]);
        data = { image: imgs, shapePrior: prior, rotationPrior: rots, articulation };
        sol = { ...sol, state: { ...sol.state, shape: Float64Array.from(sol.state.shape), poses: sol.state.poses.filter((_, j) => keep[j]) } };
      }
    }

    // Final solve, with the principal point. 'auto': estimated with a Gaussian prior at `principalPoint` (real
    // cameras put it within a few % of the centre); the prior keeps it from wandering on weak data, and fxStd
    // then includes its uncertainty. Fixing it at the centre instead biases f by up to several % when it is
    // 2 % off.
    const sd = options.principalPointPriorStd ?? 0.015;
    const ppOptions: Partial<BundleOptions> =
      ppMode === 'auto'
        ? { estimatePrincipalPoint: true, principalPointPrior: { cx: c0.x, cy: c0.y, stdX: sd * width, stdY: sd * height } }
        : ppMode === true
          ? { estimatePrincipalPoint: true }
          : {};
    let ppEstimated = ppMode === 'auto' || ppMode === true;
    const beforePP = sol.state;
    sol = bundleAdjust(sol.state, data, { ...base, ...ppOptions, maxIterations: 25 });
    // 'auto': a principal point the data drag beyond PP_GUARD_SIGMA prior stds from the centre is not
    // believed (consumer cameras sit within a few % of it; MediaPipe's shared bias moved it 6.7 % of the
    // width on renders). The solve is redone with it fixed at `principalPoint`, and the change in f between
    // the two goes into fxStd (the principal point's share of the error is common to every view).
    let ppWiden = 0;
    const guard = options.principalPointGuardSigma ?? PP_GUARD_SIGMA;
    if (ppMode === 'auto' && (Math.abs(sol.state.cx - c0.x) > guard * sd * width || Math.abs(sol.state.cy - c0.y) > guard * sd * height)) {
      const fFree = sol.state.fx;
      const fixed = bundleAdjust({ ...beforePP, cx: c0.x, cy: c0.y }, data, { ...base, maxIterations: 25 });
      if (fixed.intrinsicsCov && Number.isFinite(fixed.state.fx) && fixed.state.fx > 0) {
        ppWiden = fixed.state.fx - fFree;
        sol = fixed;
        ppEstimated = false;
      }
    }

    // Tilt check on the solved poses (the tracker's 3D orientation can be unreliable).
    const spread = tiltSpreadDeg(sol.state.poses.map((p) => [p.r[2]!, p.r[5]!, p.r[8]!] as V3));
    if (spread < minTilt) throw degenerateTilt(spread, minTilt);
    if (!(sol.state.fx > 0) || !Number.isFinite(sol.state.fx)) {
      throw new TryOnError('calibration-degenerate', 'The focal length did not converge: wave the open hand with more tilt.');
    }
    const cov = sol.intrinsicsCov;
    const fxStd = cov ? Math.hypot(Math.sqrt(Math.max(0, cov[0]!)), ppWiden) : Infinity;
    return {
      fx: sol.state.fx,
      fy: sol.state.fy,
      cx: sol.state.cx,
      cy: sol.state.cy,
      distortion: [0, 0, 0, 0, 0],
      rms: sol.rms,
      fxStd,
      usedViews: idx.length,
      rejectedViews: rejected.sort((a, b) => a.index - b.index),
      method: 'bundle',
      principalPointEstimated: ppEstimated,
      refinedLandmarks: refinedCount,
      rotationPriorDeg: base.rotationPriorDeg ?? 0,
    };
  }
}
