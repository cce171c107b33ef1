/**
 * Camera calibration from views of an ID-1 card (85.60 x 53.98 mm, its virtual sharp corners) tilted in a
 * few directions: Zhang's method on a four-point planar target, in pure TypeScript.
 *
 * 1. Each view's four corners give an exact homography from the card plane (mm) to the image.
 * 2. Zhang's closed form with the principal point at the image centre and square pixels gives f
 *    (`closedFormFocal`); each view's pose follows from its homography.
 * 3. Levenberg-Marquardt refines one focal length (or fx and fy), the principal point (under a Gaussian prior
 *    around the image centre: four corners a view constrain it weakly, consumer cameras keep it within a
 *    few percent of the centre), optionally radial k1 (under a Gaussian prior around 0), and every view's
 *    pose, on the corners' reprojection error.
 * 4. The uncertainty is the Gauss-Newton covariance at the optimum scaled by the corner noise estimated
 *    from the residuals (never below `minCornerSigmaPx`), widened by the Student t factor of the residual
 *    degrees of freedom (a handful of views leaves few).
 *
 * The same views give the metric scale: each view's card pose, so its depth in millimetres.
 */
import { TryOnError } from '../core/errors.js';
import { choleskyInPlace, choleskySolveInPlace, spdInverse } from '../math/linalg.js';
import { applyMat3Array, rodriguesArray, rotationToRodrigues, type Mat3 } from '../math/rotation.js';
import type { Intrinsics, Vec2 } from '../math/types.js';
import { ID1_CARD_MM } from './card-scale.js';
import { closedFormFocal, homography, poseFromHomography } from './planar.js';

export interface CardCalibrationOptions {
  /** Image size in pixels (the principal point prior sits at its centre, ((w - 1) / 2, (h - 1) / 2)). */
  width: number;
  height: number;
  /** Estimate fx and fy separately (default false: square pixels, one focal length). */
  estimateAspect?: boolean;
  /** Estimate radial k1 (default false: four corners a view barely constrain it). */
  estimateDistortion?: boolean;
  /**
   * One standard deviation of k1's Gaussian prior around 0 when it is estimated (default 0.1: consumer
   * webcams and phone front cameras mostly within +/-0.2); keeps k1 from trading against f when the card
   * stays near the centre, where k1 hardly shows. Infinity: no prior.
   */
  distortionSigma?: number;
  /**
   * One standard deviation of the principal point's prior around the image centre, as a fraction of the
   * image's long side (default 0.03). 0 fixes it at the centre; Infinity leaves it free.
   */
  principalPointSigma?: number;
  /** Floor of the corner noise used for the uncertainty, pixels (default 0.15). */
  minCornerSigmaPx?: number;
}

export interface CardCalibrationView {
  /** The card's corners TL, TR, BR, BL as they appear (pixels, OpenCV convention); the long side may be either pair. */
  corners: readonly Vec2[];
}

export interface CardViewSolution {
  /** Rotation card -> camera (row-major 3x3) and translation of the card centre (mm, camera frame). */
  rotation: number[];
  translation: { x: number; y: number; z: number };
  /** Card centre depth (mm): the metric scale this view gives. */
  depthMm: number;
  /** Angle between the card's normal and the line of sight to its centre, degrees. */
  tiltDeg: number;
  /** RMS reprojection error of the four corners, pixels. */
  rmsPx: number;
}

/** The card-calibrated camera: `Intrinsics` with k1 always given (0 unless estimated; no k2), plus the solve's diagnostics. */
export interface CardCalibrationResult extends Omit<Intrinsics, 'k2'> {
  k1: number;
  /** One standard deviation of fx, pixels. */
  fxStd: number;
  fyStd: number;
  cxStd: number;
  cyStd: number;
  /** fxStd / fx. */
  relativeStd: number;
  /** RMS corner reprojection error, pixels. */
  rms: number;
  /** Corner noise used for the uncertainty (estimated from the residuals, floored), pixels. */
  cornerSigmaPx: number;
  /** Zhang's closed-form focal length before refinement (principal point at the centre). */
  closedFormF: number;
  views: CardViewSolution[];
  method: 'card';
}

/** Card corner model (mm, card frame: x right, y down, centre at the origin), TL, TR, BR, BL. */
function cardModel(longHorizontal: boolean): [number, number][] {
  const w = (longHorizontal ? ID1_CARD_MM.width : ID1_CARD_MM.height) / 2;
  const h = (longHorizontal ? ID1_CARD_MM.height : ID1_CARD_MM.width) / 2;
  return [[-w, -h], [w, -h], [w, h], [-w, h]];
}

/** Which corner pair is the long side, judged from the homography with an approximate K. */
function longSideHorizontal(corners: readonly Vec2[], f: number, cx: number, cy: number): boolean {
  const unit = [0, 0, 1, 0, 1, 1, 0, 1];
  const img = corners.flatMap((p) => [(p.x - cx) / f, (p.y - cy) / f]);
  const H = homography(unit, img, 4);
  if (!H) return Math.hypot(corners[1]!.x - corners[0]!.x, corners[1]!.y - corners[0]!.y) >= Math.hypot(corners[3]!.x - corners[0]!.x, corners[3]!.y - corners[0]!.y);
  return Math.hypot(H[0]!, H[3]!, H[6]!) >= Math.hypot(H[1]!, H[4]!, H[7]!);
}

/** Card tilt (degrees between its normal and the line of sight) from its corners and intrinsics. */
export function cardTiltDeg(corners: readonly Vec2[], K: Intrinsics): number {
  const pose = viewPose(corners, K.fx, K.fy, K.cx, K.cy);
  return pose ? pose.tiltDeg : NaN;
}

/**
 * The card's tilt axis in the image: the unit vector (x, y) along which the card's normal leans away from the
 * line of sight (so views tilted left/right/up/down differ), and the tilt angle. Null when degenerate.
 */
export function cardTilt(corners: readonly Vec2[], K: Intrinsics): { tiltDeg: number; dirX: number; dirY: number } | null {
  const pose = viewPose(corners, K.fx, K.fy, K.cx, K.cy);
  if (!pose) return null;
  const n = [pose.r[2]!, pose.r[5]!, pose.r[8]!];
  const t = pose.t;
  const tn = Math.hypot(t[0], t[1], t[2]);
  const los = [t[0] / tn, t[1] / tn, t[2] / tn];
  // Normal component orthogonal to the line of sight, in camera x, y (sign: normal pointing away from the camera).
  const s = n[0]! * los[0]! + n[1]! * los[1]! + n[2]! * los[2]! >= 0 ? 1 : -1;
  const dx = s * n[0]! - los[0]! * Math.abs(n[0]! * los[0]! + n[1]! * los[1]! + n[2]! * los[2]!);
  const dy = s * n[1]! - los[1]! * Math.abs(n[0]! * los[0]! + n[1]! * los[1]! + n[2]! * los[2]!);
  const d = Math.hypot(dx, dy) || 1;
  return { tiltDeg: pose.tiltDeg, dirX: dx / d, dirY: dy / d };
}

function viewPose(corners: readonly Vec2[], fx: number, fy: number, cx: number, cy: number) {
  const long = longSideHorizontal(corners, (fx + fy) / 2, cx, cy);
  const model = cardModel(long);
  const H = homography(model.flat(), corners.flatMap((p) => [p.x, p.y]), 4);
  if (!H) return null;
  const { r, t } = poseFromHomography(H, fx, fy, cx, cy);
  const n = [r[2]!, r[5]!, r[8]!];
  const tn = Math.hypot(t[0], t[1], t[2]);
  const c = Math.abs(n[0]! * t[0] + n[1]! * t[1] + n[2]! * t[2]) / tn;
  return { r, t, model, H, tiltDeg: (Math.acos(Math.min(1, c)) * 180) / Math.PI };
}

/** Two-sided 95 % Student t quantile over 1.96, for the residual degrees of freedom. */
function studentWidening(dof: number): number {
  if (dof <= 0) return 3;
  const t975 = [12.71, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228, 2.201, 2.179, 2.16, 2.145, 2.131, 2.12, 2.11, 2.101, 2.093, 2.086];
  const q = dof <= 20 ? t975[Math.ceil(dof) - 1]! : 1.96 + 2.4 / dof;
  return q / 1.96;
}

/**
 * Calibrates the camera from card views (at least 3, each tilted; 6-12 in the flow). Throws
 * `TryOnError('calibration-degenerate')` when the views do not constrain the focal length (all nearly
 * facing the camera, or all tilted about one axis) and `invalid-argument` on malformed input.
 */
export function calibrateFromCardViews(views: readonly CardCalibrationView[], options: CardCalibrationOptions): CardCalibrationResult {
  const { width, height } = options;
  if (!(width > 0) || !(height > 0)) throw new TryOnError('invalid-argument', 'card calibration: width and height must be positive');
  for (const v of views) {
    if (!v || v.corners.length !== 4 || !v.corners.every((p) => Number.isFinite(p?.x) && Number.isFinite(p?.y))) {
      throw new TryOnError('invalid-argument', 'card calibration: each view needs 4 finite corners {x, y} (TL, TR, BR, BL)');
    }
  }
  if (views.length < 3) throw new TryOnError('calibration-degenerate', `card calibration needs at least 3 tilted views (got ${views.length})`);
  const long = Math.max(width, height);
  const c0x = (width - 1) / 2;
  const c0y = (height - 1) / 2;
  const ppSigma = (options.principalPointSigma ?? 0.03) * long;
  const freePP = ppSigma > 0;
  const aspect = options.estimateAspect === true;
  const dist = options.estimateDistortion === true;
  const minSigma = options.minCornerSigmaPx ?? 0.15;
  const k1Sigma = options.distortionSigma ?? 0.1;
  const k1Prior = dist && Number.isFinite(k1Sigma) && k1Sigma > 0;

  // Closed form with the principal point at the centre; the long side judged with a 60 degree guess first.
  const guessF = long / 2 / Math.tan((30 * Math.PI) / 180);
  const models = views.map((v) => cardModel(longSideHorizontal(v.corners, guessF, c0x, c0y)));
  const hs = views.map((v, i) => homography(models[i]!.flat(), v.corners.flatMap((p) => [p.x, p.y]), 4));
  if (hs.some((h) => !h)) throw new TryOnError('calibration-degenerate', 'card calibration: a view has collinear corners');
  const closedFormF = closedFormFocal(hs as number[][], c0x, c0y);
  if (!(closedFormF > 0.1 * long && closedFormF < 20 * long)) {
    throw new TryOnError('calibration-degenerate', 'The card views do not fix the focal length: tilt the card more (about 20-40 degrees) in different directions.');
  }
  // Re-judge the long side with the closed-form focal length (matters only for near-square-looking views).
  const finalModels = views.map((v) => cardModel(longSideHorizontal(v.corners, closedFormF, c0x, c0y)));

  // Parameters: [f | fx, fy], cx, cy, [k1], then per view w (3), t (3).
  const nf = aspect ? 2 : 1;
  const iCx = nf, iCy = nf + 1, iK1 = nf + 2;
  const nIntr = nf + 2 + (dist ? 1 : 0);
  const V = views.length;
  const n = nIntr + 6 * V;
  const p = new Float64Array(n);
  p[0] = closedFormF;
  if (aspect) p[1] = closedFormF;
  p[iCx] = c0x;
  p[iCy] = c0y;
  views.forEach((v, i) => {
    const H = homography(finalModels[i]!.flat(), v.corners.flatMap((q) => [q.x, q.y]), 4)!;
    const { r, t } = poseFromHomography(H, closedFormF, closedFormF, c0x, c0y);
    const w = rotationToRodrigues(r);
    p.set([w[0], w[1], w[2], t[0], t[1], t[2]], nIntr + 6 * i);
  });
  const obs = views.flatMap((v) => v.corners.flatMap((q) => [q.x, q.y]));
  const nPix = 8 * V;
  const iPP = nPix;
  const nPP = freePP && Number.isFinite(ppSigma) ? 2 : 0;
  const nRes = nPix + nPP + (k1Prior ? 1 : 0);

  let sigma = 0.4; // pixel noise assumed for the prior's weight; re-estimated below.
  const residuals = (q: Float64Array, out: Float64Array) => {
    const fx = q[0]!, fy = aspect ? q[1]! : q[0]!;
    const cx = freePP ? q[iCx]! : c0x, cy = freePP ? q[iCy]! : c0y;
    const k1 = dist ? q[iK1]! : 0;
    for (let v = 0; v < V; v++) {
      const o = nIntr + 6 * v;
      const R = rodriguesArray([q[o]!, q[o + 1]!, q[o + 2]!]);
      const m = finalModels[v]!;
      for (let c = 0; c < 4; c++) {
        const P = applyMat3Array(R, [m[c]![0], m[c]![1], 0]);
        const z = P[2] + q[o + 5]!;
        let x = (P[0] + q[o + 3]!) / z, y = (P[1] + q[o + 4]!) / z;
        if (k1) { const d = 1 + k1 * (x * x + y * y); x *= d; y *= d; }
        const k = v * 8 + c * 2;
        out[k] = (fx * x + cx - obs[k]!) / sigma;
        out[k + 1] = (fy * y + cy - obs[k + 1]!) / sigma;
      }
    }
    if (nPP) {
      out[iPP] = (q[iCx]! - c0x) / ppSigma;
      out[iPP + 1] = (q[iCy]! - c0y) / ppSigma;
    }
    if (k1Prior) out[iPP + nPP] = q[iK1]! / k1Sigma;
  };
  const r0 = new Float64Array(nRes);
  const r1 = new Float64Array(nRes);
  const J = new Float64Array(nRes * n);
  const jacobian = (q: Float64Array) => {
    residuals(q, r0);
    const qq = Float64Array.from(q);
    for (let j = 0; j < n; j++) {
      if (!freePP && (j === iCx || j === iCy)) continue;
      const h = 1e-6 * Math.max(1, Math.abs(q[j]!));
      qq[j] = q[j]! + h;
      residuals(qq, r1);
      qq[j] = q[j]!;
      for (let i = 0; i < nRes; i++) J[i * n + j] = (r1[i]! - r0[i]!) / h;
    }
  };
  const cost = (q: Float64Array) => {
    residuals(q, r1);
    let s = 0;
    for (let i = 0; i < nRes; i++) s += r1[i]! * r1[i]!;
    return s;
  };
  const normal = () => {
    const A = new Float64Array(n * n);
    const g = new Float64Array(n);
    for (let i = 0; i < nRes; i++) {
      const row = i * n;
      for (let a = 0; a < n; a++) {
        const ja = J[row + a]!;
        if (ja === 0) continue;
        g[a]! += ja * r0[i]!;
        for (let b = a; b < n; b++) A[a * n + b]! += ja * J[row + b]!;
      }
    }
    for (let a = 0; a < n; a++) for (let b = 0; b < a; b++) A[a * n + b] = A[b * n + a]!;
    // Fixed parameters (principal point when fixed): keep the system regular.
    for (let a = 0; a < n; a++) if (A[a * n + a] === 0) A[a * n + a] = 1;
    return { A, g };
  };
  const solve = () => {
    let lambda = 1e-3;
    let c = cost(p);
    for (let it = 0; it < 100; it++) {
      jacobian(p);
      const { A, g } = normal();
      let improved = false;
      for (let tries = 0; tries < 12; tries++) {
        const M = Float64Array.from(A);
        for (let a = 0; a < n; a++) M[a * n + a]! *= 1 + lambda;
        if (!choleskyInPlace(M, n)) { lambda *= 10; continue; }
        const step = Float64Array.from(g);
        choleskySolveInPlace(M, n, step);
        const q = Float64Array.from(p);
        for (let a = 0; a < n; a++) q[a]! -= step[a]!;
        const cq = cost(q);
        if (cq < c) {
          const rel = (c - cq) / Math.max(c, 1e-30);
          p.set(q);
          c = cq;
          lambda = Math.max(lambda / 10, 1e-12);
          improved = true;
          if (rel < 1e-12) return;
          break;
        }
        lambda *= 10;
      }
      if (!improved) return;
    }
  };
  solve();
  // Noise estimate from the residuals, then one more solve with the prior weighted against it.
  const dof = nPix - 6 * V - (nf + (dist ? 1 : 0)) - (freePP && !Number.isFinite(ppSigma) ? 2 : 0);
  const pixRss = () => {
    residuals(p, r1);
    let s = 0;
    for (let i = 0; i < nPix; i++) s += (r1[i]! * sigma) ** 2;
    return s;
  };
  let rss = pixRss();
  const estSigma = () => Math.max(minSigma, Math.sqrt(rss / Math.max(1, dof)));
  sigma = estSigma();
  solve();
  rss = pixRss();
  sigma = estSigma();
  jacobian(p);
  const { A } = normal();
  const cov = spdInverse(A, n);
  if (!cov) throw new TryOnError('calibration-degenerate', 'The card views do not fix the camera: tilt the card in different directions (left, right, up, down).');
  const widen = studentWidening(dof);
  const sd = (j: number) => Math.sqrt(Math.max(0, cov[j * n + j]!)) * widen;

  const fx = p[0]!, fy = aspect ? p[1]! : p[0]!;
  const cx = freePP ? p[iCx]! : c0x, cy = freePP ? p[iCy]! : c0y;
  const k1 = dist ? p[iK1]! : 0;
  if (!(fx > 0.1 * long && fx < 20 * long)) {
    throw new TryOnError('calibration-degenerate', 'The card views do not fix the focal length: tilt the card more (about 20-40 degrees) in different directions.');
  }
  residuals(p, r1);
  const out: CardViewSolution[] = [];
  for (let v = 0; v < V; v++) {
    const o = nIntr + 6 * v;
    const R: Mat3 = rodriguesArray([p[o]!, p[o + 1]!, p[o + 2]!]);
    const t = { x: p[o + 3]!, y: p[o + 4]!, z: p[o + 5]! };
    const tn = Math.hypot(t.x, t.y, t.z);
    const cosT = Math.abs(R[2]! * t.x + R[5]! * t.y + R[8]! * t.z) / tn;
    let s = 0;
    for (let i = v * 8; i < v * 8 + 8; i++) s += (r1[i]! * sigma) ** 2;
    out.push({ rotation: R, translation: t, depthMm: t.z, tiltDeg: (Math.acos(Math.min(1, cosT)) * 180) / Math.PI, rmsPx: Math.sqrt(s / 4) });
  }
  const fxStd = sd(0);
  return {
    fx, fy, cx, cy, k1, width, height,
    fxStd,
    fyStd: aspect ? sd(1) : fxStd,
    cxStd: freePP ? sd(iCx) : 0,
    cyStd: freePP ? sd(iCy) : 0,
    relativeStd: fxStd / fx,
    rms: Math.sqrt(rss / nPix),
    cornerSigmaPx: sigma,
    closedFormF,
    views: out,
    method: 'card',
  };
}
