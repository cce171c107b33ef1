/**
 * Rigid-hand bundle adjustment with per-frame articulation, solved by robust Levenberg-Marquardt with a
 * Schur complement over the per-view pose blocks.
 *
 * Unknowns: intrinsics (f shared by x and y, or fx and fy; optionally cx, cy), one 21-point hand shape S in
 * mm shared by every view (Gaussian prior: the tracker's mean world landmarks), and a pose (R_v, t_v) per
 * view. Each view also has an articulation offset d_vi per point with prior N(0, a_i^2 I), a_i tight at the
 * palm and loose at the fingertips: the image point is proj(R_v (S_i + d_vi) + t_v). The d_vi are
 * eliminated exactly in the Gauss-Newton system (their Schur complement): each point's 2D residual is
 * whitened by (s^2 I + a_i^2 Jp Jp^T)^-1/2, where s is the landmark noise and Jp the 2x3 projection
 * Jacobian. That keeps the system at 1 + 63 + 6V unknowns instead of 1 + 63 + 69V. A Huber loss on the
 * whitened residual handles mislabelled landmarks.
 */
import { choleskyInPlace, choleskySolveInPlace, mat3Mul, mat3Transpose, rodrigues, rotationToRodrigues, spdInverse, type Mat3, type V3 } from './linalg.js';

export interface BundleState {
  fx: number;
  fy: number;
  cx: number;
  cy: number;
  /** Shape, 63 numbers (21 xyz), mm, in the hand frame. */
  shape: Float64Array;
  poses: { r: Mat3; t: V3 }[];
}

export interface BundleData {
  /** Per view 42 numbers: x0, y0, x1, y1, ... in pixels. */
  image: Float64Array[];
  /** Prior mean of the shape (63 numbers, mm). */
  shapePrior: Float64Array;
  /** Optional per-view rotation prior (hand frame -> camera), from the tracker's world landmarks. */
  rotationPrior?: Mat3[];
}

export interface BundleOptions {
  /** Landmark noise, px (std per coordinate). */
  pixelNoise: number;
  /** Prior std of each shape coordinate around the tracker's mean, mm. */
  shapePriorMm: number;
  /** Articulation std per landmark (21 values), mm. */
  articulationMm: readonly number[];
  /** Huber threshold on the whitened residual norm (in units of its std). */
  huber: number;
  /** Which intrinsics are free. */
  estimateFocal: boolean;
  shareFocal: boolean;
  estimatePrincipalPoint: boolean;
  /** Whether the shape is free (else fixed at state.shape). */
  estimateShape: boolean;
  maxIterations: number;
  /** Std of the rotation prior, degrees; 0 or undefined = no rotation prior. */
  rotationPriorDeg?: number;
  /** Gaussian prior on the principal point when it is estimated (mean and std per axis, px); none = free. */
  principalPointPrior?: { cx: number; cy: number; stdX: number; stdY: number };
}

export interface BundleResult {
  state: BundleState;
  /** Robust cost (data + prior), at the last linearisation's whitening. */
  cost: number;
  iterations: number;
  /** Covariance of [intrinsics...] (free ones, in the order fx|f, fy, cx, cy), scaled by the residual variance. */
  intrinsicsCov: Float64Array | null;
  /** Names of the free intrinsics, in the order of intrinsicsCov. */
  intrinsicsNames: string[];
  /** Residual variance factor (whitened): ~1 when the noise model fits. */
  sigma2: number;
  /** Per-view RMS reprojection error in pixels (unwhitened). */
  viewRms: number[];
  /** Overall RMS reprojection error in pixels. */
  rms: number;
}

const N = 21;

interface Layout {
  names: string[];
  nI: number;
  ng: number;
  shapeOffset: number; // -1 when the shape is fixed
}

function layout(o: BundleOptions): Layout {
  const names: string[] = [];
  if (o.estimateFocal) {
    if (o.shareFocal) names.push('f');
    else names.push('fx', 'fy');
  }
  if (o.estimatePrincipalPoint) names.push('cx', 'cy');
  const nI = names.length;
  return { names, nI, ng: nI + (o.estimateShape ? 3 * N : 0), shapeOffset: o.estimateShape ? nI : -1 };
}

function cloneState(s: BundleState): BundleState {
  return {
    fx: s.fx,
    fy: s.fy,
    cx: s.cx,
    cy: s.cy,
    shape: Float64Array.from(s.shape),
    poses: s.poses.map((p) => ({ r: p.r.slice(), t: [p.t[0], p.t[1], p.t[2]] as V3 })),
  };
}

/** Whitening factors per (view, point): l11, l21, l22 of the Cholesky factor of the residual covariance. */
function computeWhitening(s: BundleState, o: BundleOptions, out: Float64Array): boolean {
  const s2 = o.pixelNoise * o.pixelNoise;
  for (let v = 0; v < s.poses.length; v++) {
    const { r, t } = s.poses[v]!;
    for (let i = 0; i < N; i++) {
      const sx = s.shape[i * 3]!, sy = s.shape[i * 3 + 1]!, sz = s.shape[i * 3 + 2]!;
      const X = r[0]! * sx + r[1]! * sy + r[2]! * sz + t[0];
      const Y = r[3]! * sx + r[4]! * sy + r[5]! * sz + t[1];
      const Z = r[6]! * sx + r[7]! * sy + r[8]! * sz + t[2];
      if (!(Z > 1)) return false;
      const a2 = o.articulationMm[i]! * o.articulationMm[i]!;
      const iz = 1 / Z;
      // Jp = [[fx/Z, 0, -fx X/Z^2], [0, fy/Z, -fy Y/Z^2]]
      const j00 = s.fx * iz, j02 = -s.fx * X * iz * iz;
      const j11 = s.fy * iz, j12 = -s.fy * Y * iz * iz;
      const a = s2 + a2 * (j00 * j00 + j02 * j02);
      const b = a2 * (j02 * j12);
      const c = s2 + a2 * (j11 * j11 + j12 * j12);
      const l11 = Math.sqrt(a);
      const l21 = b / l11;
      const l22 = Math.sqrt(Math.max(1e-12, c - l21 * l21));
      const k = (v * N + i) * 3;
      out[k] = l11;
      out[k + 1] = l21;
      out[k + 2] = l22;
    }
  }
  return true;
}

function huberCost(e: number, k: number): number {
  return e <= k ? 0.5 * e * e : k * e - 0.5 * k * k;
}

interface Normal {
  U: Float64Array; // ng x ng
  bg: Float64Array; // ng
  V: Float64Array[]; // per view 36
  W: Float64Array[]; // per view 6 x ng
  bv: Float64Array[]; // per view 6
  cost: number;
  sumWE2: number;
  count: number;
}

/**
 * Evaluates the robust cost; when `normal` is given, also accumulates J^T J (Huber-weighted) and -J^T e.
 * Returns Infinity when a point falls behind the camera.
 */
function evaluate(s: BundleState, data: BundleData, o: BundleOptions, lay: Layout, wh: Float64Array, normal: Normal | null): number {
  const ng = lay.ng;
  const nI = lay.nI;
  let cost = 0;
  let sumWE2 = 0;
  const jr0 = new Float64Array(nI + 9);
  const jr1 = new Float64Array(nI + 9);
  const gIdx = new Int32Array(nI + 3);
  for (let v = 0; v < s.poses.length; v++) {
    const { r, t } = s.poses[v]!;
    const obs = data.image[v]!;
    const V = normal?.V[v];
    const W = normal?.W[v];
    const bv = normal?.bv[v];
    for (let i = 0; i < N; i++) {
      const sx = s.shape[i * 3]!, sy = s.shape[i * 3 + 1]!, sz = s.shape[i * 3 + 2]!;
      const rx = r[0]! * sx + r[1]! * sy + r[2]! * sz;
      const ry = r[3]! * sx + r[4]! * sy + r[5]! * sz;
      const rz = r[6]! * sx + r[7]! * sy + r[8]! * sz;
      const X = rx + t[0], Y = ry + t[1], Z = rz + t[2];
      if (!(Z > 1)) return Infinity;
      const iz = 1 / Z;
      const xn = X * iz, yn = Y * iz;
      const r0 = s.fx * xn + s.cx - obs[i * 2]!;
      const r1 = s.fy * yn + s.cy - obs[i * 2 + 1]!;
      const k3 = (v * N + i) * 3;
      const l11 = wh[k3]!, l21 = wh[k3 + 1]!, l22 = wh[k3 + 2]!;
      const e0 = r0 / l11;
      const e1 = (r1 - l21 * e0) / l22;
      const en = Math.hypot(e0, e1);
      cost += huberCost(en, o.huber);
      const w = en <= o.huber ? 1 : o.huber / en;
      sumWE2 += w * en * en;
      if (!normal) continue;
      // Unwhitened Jacobian rows: columns [intr | shape xyz | rot xyz | trans xyz].
      const j00 = s.fx * iz, j02 = -s.fx * xn * iz;
      const j11 = s.fy * iz, j12 = -s.fy * yn * iz;
      let c = 0;
      for (const name of lay.names) {
        if (name === 'f') { jr0[c] = xn; jr1[c] = yn; }
        else if (name === 'fx') { jr0[c] = xn; jr1[c] = 0; }
        else if (name === 'fy') { jr0[c] = 0; jr1[c] = yn; }
        else if (name === 'cx') { jr0[c] = 1; jr1[c] = 0; }
        else { jr0[c] = 0; jr1[c] = 1; }
        c++;
      }
      // d(Xc)/d(shape) = R; row0 = [j00, 0, j02] R, row1 = [0, j11, j12] R.
      for (let k = 0; k < 3; k++) {
        jr0[nI + k] = j00 * r[k]! + j02 * r[6 + k]!;
        jr1[nI + k] = j11 * r[3 + k]! + j12 * r[6 + k]!;
      }
      // d(Xc)/d(omega) = -R [S]x = [R S]x ... (R (w x S) = (R w) x (R S)); use -[rS]x R.
      // -[p]x = [[0, pz, -py], [-pz, 0, px], [py, -px, 0]] with p = R S; then times R.
      const m00 = 0, m01 = rz, m02 = -ry;
      const m10 = -rz, m11 = 0, m12 = rx;
      const m20 = ry, m21 = -rx, m22 = 0;
      // row vectors a = Jp * (-[p]x)
      const a00 = j00 * m00 + j02 * m20, a01 = j00 * m01 + j02 * m21, a02 = j00 * m02 + j02 * m22;
      const a10 = j11 * m10 + j12 * m20, a11 = j11 * m11 + j12 * m21, a12 = j11 * m12 + j12 * m22;
      for (let k = 0; k < 3; k++) {
        jr0[nI + 3 + k] = a00 * r[k]! + a01 * r[3 + k]! + a02 * r[6 + k]!;
        jr1[nI + 3 + k] = a10 * r[k]! + a11 * r[3 + k]! + a12 * r[6 + k]!;
      }
      jr0[nI + 6] = j00; jr0[nI + 7] = 0; jr0[nI + 8] = j02;
      jr1[nI + 6] = 0; jr1[nI + 7] = j11; jr1[nI + 8] = j12;
      // Whiten the rows and apply the Huber weight (sqrt on both rows).
      const sw = Math.sqrt(w);
      const m = nI + 9;
      for (let q = 0; q < m; q++) {
        const a = jr0[q]! / l11;
        jr1[q] = ((jr1[q]! - l21 * a) / l22) * sw;
        jr0[q] = a * sw;
      }
      const we0 = e0 * sw, we1 = e1 * sw;
      // Global indices of the first nI + 3 columns.
      for (let q = 0; q < nI; q++) gIdx[q] = q;
      const hasShape = lay.shapeOffset >= 0;
      for (let k = 0; k < 3; k++) gIdx[nI + k] = hasShape ? lay.shapeOffset + i * 3 + k : -1;
      const U = normal.U, bg = normal.bg;
      for (let p = 0; p < nI + 3; p++) {
        const gp = gIdx[p]!;
        if (gp < 0) continue;
        const ap = jr0[p]!, cp = jr1[p]!;
        bg[gp]! -= ap * we0 + cp * we1;
        for (let q = 0; q < nI + 3; q++) {
          const gq = gIdx[q]!;
          if (gq < 0) continue;
          U[gp * ng + gq]! += ap * jr0[q]! + cp * jr1[q]!;
        }
        for (let q = 0; q < 6; q++) W![q * ng + gp]! += jr0[nI + 3 + q]! * ap + jr1[nI + 3 + q]! * cp;
      }
      for (let p = 0; p < 6; p++) {
        const ap = jr0[nI + 3 + p]!, cp = jr1[nI + 3 + p]!;
        bv![p]! -= ap * we0 + cp * we1;
        for (let q = 0; q < 6; q++) V![p * 6 + q]! += ap * jr0[nI + 3 + q]! + cp * jr1[nI + 3 + q]!;
      }
    }
  }
  // Rotation prior (Jacobian of log(Rp^T R exp(w)) approximated by the identity).
  if (data.rotationPrior && o.rotationPriorDeg && o.rotationPriorDeg > 0) {
    const pr = 1 / (o.rotationPriorDeg * (Math.PI / 180)) ** 2;
    for (let v = 0; v < s.poses.length; v++) {
      const d = rotationToRodrigues(mat3Mul(mat3Transpose(data.rotationPrior[v]!), s.poses[v]!.r));
      cost += 0.5 * pr * (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
      if (normal) {
        for (let k = 0; k < 3; k++) {
          normal.V[v]![k * 6 + k]! += pr;
          normal.bv[v]![k]! -= pr * d[k]!;
        }
      }
    }
  }
  // Shape prior.
  const ps = 1 / (o.shapePriorMm * o.shapePriorMm);
  for (let k = 0; k < 3 * N; k++) {
    const d = s.shape[k]! - data.shapePrior[k]!;
    cost += 0.5 * d * d * ps;
    if (normal && lay.shapeOffset >= 0) {
      const g = lay.shapeOffset + k;
      normal.U[g * ng + g]! += ps;
      normal.bg[g]! -= d * ps;
    }
  }
  // Principal-point prior.
  const pp = o.principalPointPrior;
  if (pp && o.estimatePrincipalPoint) {
    const ic = lay.names.indexOf('cx');
    const dx = s.cx - pp.cx, dy = s.cy - pp.cy;
    const px = 1 / (pp.stdX * pp.stdX), py = 1 / (pp.stdY * pp.stdY);
    cost += 0.5 * (dx * dx * px + dy * dy * py);
    if (normal) {
      normal.U[ic * ng + ic]! += px;
      normal.U[(ic + 1) * ng + ic + 1]! += py;
      normal.bg[ic]! -= dx * px;
      normal.bg[ic + 1]! -= dy * py;
    }
  }
  if (normal) {
    normal.cost = cost;
    normal.sumWE2 = sumWE2;
    normal.count = s.poses.length * N * 2;
  }
  return cost;
}

function newNormal(lay: Layout, views: number): Normal {
  return {
    U: new Float64Array(lay.ng * lay.ng),
    bg: new Float64Array(lay.ng),
    V: Array.from({ length: views }, () => new Float64Array(36)),
    W: Array.from({ length: views }, () => new Float64Array(6 * lay.ng)),
    bv: Array.from({ length: views }, () => new Float64Array(6)),
    cost: 0,
    sumWE2: 0,
    count: 0,
  };
}

function resetNormal(n: Normal): void {
  n.U.fill(0);
  n.bg.fill(0);
  for (const a of n.V) a.fill(0);
  for (const a of n.W) a.fill(0);
  for (const a of n.bv) a.fill(0);
}

/**
 * Solves the damped system by the Schur complement over the pose blocks. Returns the step
 * [globals (ng) | per-view poses (6 each)] or null when a block is not positive definite.
 */
function solveSchur(n: Normal, lay: Layout, lambda: number, reducedOut?: Float64Array): Float64Array | null {
  const ng = lay.ng;
  const views = n.V.length;
  const S = Float64Array.from(n.U);
  for (let i = 0; i < ng; i++) S[i * ng + i] = S[i * ng + i]! * (1 + lambda) + 1e-12;
  const rhs = Float64Array.from(n.bg);
  const Ls: Float64Array[] = [];
  const Ys: Float64Array[] = [];
  const ybs: Float64Array[] = [];
  for (let v = 0; v < views; v++) {
    const Vd = Float64Array.from(n.V[v]!);
    for (let i = 0; i < 6; i++) Vd[i * 6 + i] = Vd[i * 6 + i]! * (1 + lambda) + 1e-9;
    if (!choleskyInPlace(Vd, 6)) return null;
    Ls.push(Vd);
    const W = n.W[v]!;
    // Y = V^-1 W (6 x ng), column by column.
    const Y = new Float64Array(6 * ng);
    const col = new Float64Array(6);
    for (let g = 0; g < ng; g++) {
      for (let p = 0; p < 6; p++) col[p] = W[p * ng + g]!;
      choleskySolveInPlace(Vd, 6, col);
      for (let p = 0; p < 6; p++) Y[p * ng + g] = col[p]!;
    }
    Ys.push(Y);
    const yb = Float64Array.from(n.bv[v]!);
    choleskySolveInPlace(Vd, 6, yb);
    ybs.push(yb);
    for (let a = 0; a < ng; a++) {
      for (let p = 0; p < 6; p++) {
        const wpa = W[p * ng + a]!;
        if (wpa === 0) continue;
        rhs[a]! -= wpa * yb[p]!;
        const row = p * ng;
        const base = a * ng;
        for (let b = 0; b < ng; b++) S[base + b]! -= wpa * Y[row + b]!;
      }
    }
  }
  if (reducedOut) reducedOut.set(S);
  if (!choleskyInPlace(S, ng)) return null;
  choleskySolveInPlace(S, ng, rhs);
  const step = new Float64Array(ng + 6 * views);
  step.set(rhs, 0);
  for (let v = 0; v < views; v++) {
    const W = n.W[v]!;
    const Y = Ys[v]!;
    const yb = ybs[v]!;
    for (let p = 0; p < 6; p++) {
      // dp = V^-1 (bv - W dg) = yb - Y dg
      let s = yb[p]!;
      for (let g = 0; g < ng; g++) s -= Y[p * ng + g]! * rhs[g]!;
      step[ng + v * 6 + p] = s;
    }
    void W;
  }
  return step;
}

function applyStep(s: BundleState, lay: Layout, step: Float64Array): BundleState {
  const out = cloneState(s);
  let c = 0;
  for (const name of lay.names) {
    const d = step[c++]!;
    if (name === 'f') { out.fx += d; out.fy += d; }
    else if (name === 'fx') out.fx += d;
    else if (name === 'fy') out.fy += d;
    else if (name === 'cx') out.cx += d;
    else out.cy += d;
  }
  if (lay.shapeOffset >= 0) for (let k = 0; k < 3 * N; k++) out.shape[k]! += step[lay.shapeOffset + k]!;
  for (let v = 0; v < out.poses.length; v++) {
    const o = lay.ng + v * 6;
    const p = out.poses[v]!;
    p.r = mat3Mul(p.r, rodrigues([step[o]!, step[o + 1]!, step[o + 2]!]));
    p.t = [p.t[0] + step[o + 3]!, p.t[1] + step[o + 4]!, p.t[2] + step[o + 5]!];
  }
  return out;
}

/** Runs robust LM from `initial`. */
export function bundleAdjust(initial: BundleState, data: BundleData, o: BundleOptions): BundleResult {
  const lay = layout(o);
  const views = initial.poses.length;
  const wh = new Float64Array(views * N * 3);
  let s = cloneState(initial);
  let ok = computeWhitening(s, o, wh);
  const normal = newNormal(lay, views);
  let cost = ok ? evaluate(s, data, o, lay, wh, null) : Infinity;
  let lambda = 1e-3;
  let it = 0;
  for (; it < o.maxIterations && Number.isFinite(cost); it++) {
    resetNormal(normal);
    cost = evaluate(s, data, o, lay, wh, normal);
    let improved = false;
    let converged = false;
    for (let tries = 0; tries < 8; tries++) {
      const step = solveSchur(normal, lay, lambda);
      if (!step) { lambda *= 10; continue; }
      const trial = applyStep(s, lay, step);
      const trialCost = evaluate(trial, data, o, lay, wh, null);
      if (trialCost < cost) {
        converged = (cost - trialCost) < 1e-6 * cost;
        s = trial;
        lambda = Math.max(1e-9, lambda / 4);
        improved = true;
        break;
      }
      lambda *= 6;
    }
    if (!improved || converged) break;
    ok = computeWhitening(s, o, wh);
    if (!ok) break;
    cost = evaluate(s, data, o, lay, wh, null);
  }
  // Covariance at the solution (undamped reduced system = marginal information of the globals).
  resetNormal(normal);
  cost = evaluate(s, data, o, lay, wh, normal);
  let intrinsicsCov: Float64Array | null = null;
  const nParams = lay.nI + 6 * views; // the shape's 63 unknowns are matched by its 63 prior rows
  const sigma2 = normal.count > nParams ? normal.sumWE2 / (normal.count - nParams) : 1;
  if (lay.nI > 0 && Number.isFinite(cost)) {
    const red = new Float64Array(lay.ng * lay.ng);
    if (solveSchur(normal, lay, 0, red)) {
      const inv = spdInverse(red, lay.ng);
      if (inv) {
        intrinsicsCov = new Float64Array(lay.nI * lay.nI);
        for (let a = 0; a < lay.nI; a++)
          for (let b = 0; b < lay.nI; b++) intrinsicsCov[a * lay.nI + b] = inv[a * lay.ng + b]! * sigma2;
      }
    }
  }
  const { viewRms, rms } = reprojection(s, data);
  return { state: s, cost, iterations: it, intrinsicsCov, intrinsicsNames: lay.names, sigma2, viewRms, rms };
}

/** Per-view and overall RMS reprojection error (px) of the rigid shape. */
export function reprojection(s: BundleState, data: BundleData): { viewRms: number[]; rms: number } {
  const viewRms: number[] = [];
  let total = 0;
  for (let v = 0; v < s.poses.length; v++) {
    const { r, t } = s.poses[v]!;
    const obs = data.image[v]!;
    let sum = 0;
    for (let i = 0; i < N; i++) {
      const sx = s.shape[i * 3]!, sy = s.shape[i * 3 + 1]!, sz = s.shape[i * 3 + 2]!;
      const X = r[0]! * sx + r[1]! * sy + r[2]! * sz + t[0];
      const Y = r[3]! * sx + r[4]! * sy + r[5]! * sz + t[1];
      const Z = r[6]! * sx + r[7]! * sy + r[8]! * sz + t[2];
      const dx = (s.fx * X) / Z + s.cx - obs[i * 2]!;
      const dy = (s.fy * Y) / Z + s.cy - obs[i * 2 + 1]!;
      sum += dx * dx + dy * dy;
    }
    total += sum;
    viewRms.push(Math.sqrt(sum / N));
  }
  return { viewRms, rms: Math.sqrt(total / Math.max(1, s.poses.length * N)) };
}

/**
 * Noise model from the residuals at a solution (variance components): the landmark noise s (px) and a scale
 * k of the articulation profile that maximise the Gaussian likelihood of the 2D residuals, each point's
 * covariance being s^2 I + k^2 a_i^2 Jp Jp^T. Residuals beyond `huber` stds are down-weighted (Huber) so a
 * few mislabelled landmarks do not inflate it. Both variances are then scaled by points / degrees of freedom
 * (the poses and intrinsics absorb part of the residual). Returns the noise and the scaled articulation.
 */
export function estimateNoiseModel(
  s: BundleState,
  data: BundleData,
  o: BundleOptions,
  freeIntrinsics: number,
): { pixelNoise: number; articulationScale: number } {
  const views = s.poses.length;
  const rr: number[] = []; // per point: r0, r1, A00, A01, A11
  for (let v = 0; v < views; v++) {
    const { r, t } = s.poses[v]!;
    const obs = data.image[v]!;
    for (let i = 0; i < N; i++) {
      const sx = s.shape[i * 3]!, sy = s.shape[i * 3 + 1]!, sz = s.shape[i * 3 + 2]!;
      const X = r[0]! * sx + r[1]! * sy + r[2]! * sz + t[0];
      const Y = r[3]! * sx + r[4]! * sy + r[5]! * sz + t[1];
      const Z = r[6]! * sx + r[7]! * sy + r[8]! * sz + t[2];
      if (!(Z > 1)) continue;
      const iz = 1 / Z;
      const a2 = o.articulationMm[i]! * o.articulationMm[i]!;
      const j00 = s.fx * iz, j02 = -s.fx * X * iz * iz;
      const j11 = s.fy * iz, j12 = -s.fy * Y * iz * iz;
      rr.push(s.fx * X * iz + s.cx - obs[i * 2]!, s.fy * Y * iz + s.cy - obs[i * 2 + 1]!, a2 * (j00 * j00 + j02 * j02), a2 * j02 * j12, a2 * (j11 * j11 + j12 * j12));
    }
  }
  const pts = rr.length / 5;
  const k = o.huber;
  const nll = (ls: number, lk: number): number => {
    const s2 = Math.exp(2 * ls), k2 = Math.exp(2 * lk);
    let sum = 0;
    for (let p = 0; p < rr.length; p += 5) {
      const r0 = rr[p]!, r1 = rr[p + 1]!;
      const a = s2 + k2 * rr[p + 2]!, b = k2 * rr[p + 3]!, c = s2 + k2 * rr[p + 4]!;
      const det = a * c - b * b;
      const q = (c * r0 * r0 - 2 * b * r0 * r1 + a * r1 * r1) / det;
      const e = Math.sqrt(q);
      sum += (e <= k ? q : 2 * k * e - k * k) + Math.log(det);
    }
    return sum;
  };
  // Coordinate descent by golden-section search in log space.
  const golden = (f: (x: number) => number, lo: number, hi: number): number => {
    const g = 0.5 * (Math.sqrt(5) - 1);
    let a = lo, b = hi, c = b - g * (b - a), d = a + g * (b - a);
    let fc = f(c), fd = f(d);
    for (let it = 0; it < 24; it++) {
      if (fc < fd) { b = d; d = c; fd = fc; c = b - g * (b - a); fc = f(c); }
      else { a = c; c = d; fc = fd; d = a + g * (b - a); fd = f(d); }
    }
    return 0.5 * (a + b);
  };
  let ls = Math.log(o.pixelNoise), lk = 0;
  for (let round = 0; round < 3; round++) {
    ls = golden((x) => nll(x, lk), Math.log(0.3), Math.log(12));
    lk = golden((x) => nll(ls, x), Math.log(0.05), Math.log(3));
  }
  const dofScale = Math.sqrt((2 * pts) / Math.max(1, 2 * pts - 6 * views - freeIntrinsics));
  return { pixelNoise: Math.exp(ls) * dofScale, articulationScale: Math.exp(lk) * dofScale };
}
