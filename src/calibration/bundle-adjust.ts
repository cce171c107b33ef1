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
import type { ArticulationGroup } from './articulation.js';
import { choleskyInPlace, choleskySolveInPlace, crossArray, spdInverse } from '../math/linalg.js';
import { mulMat3, rodriguesArray, rotationToRodrigues, transpose3, type Mat3 } from '../math/rotation.js';
import type { CameraMatrix, V3 } from '../math/types.js';

/** The solver's state: the camera matrix's four numbers (pixels), the shared shape and every view's pose. */
export interface BundleState extends CameraMatrix {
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
  /** Articulation groups (joint model, ./articulation.ts); default: every landmark independent. */
  articulation?: readonly ArticulationGroup[];
}

export interface BundleOptions {
  /** Landmark noise, px (std per coordinate). */
  pixelNoise: number;
  /** Prior std of each shape coordinate around the tracker's mean, mm. */
  shapePriorMm: number;
  /** Articulation std per landmark (21 values), mm. */
  articulationMm: readonly number[];
  /** Scale of the joint term of the articulation groups (1 = their basis as given). */
  jointScale?: number;
  /** Huber threshold on the whitened residual norm (in units of its std). */
  huber: number;
  /** Which intrinsics are free. */
  estimateFocal: boolean;
  shareFocal: boolean;
  estimatePrincipalPoint: boolean;
  /** Whether the shape is free (else fixed at state.shape). */
  estimateShape: boolean;
  maxIterations: number;
  /** Compute the intrinsics' covariance at the solution (default true; intermediate solves skip it). */
  covariance?: boolean;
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
  /**
   * Covariance of [intrinsics...] (free ones, in the order fx|f, fy, cx, cy): the model-based one (scaled by
   * the residual variance) or a cluster-robust one (views as clusters, or views and articulation groups),
   * whichever gives f the largest variance.
   */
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

/** Points of a state: 21 hand landmarks, plus any extra surface points the caller tracks (palm points). */
const pointsOf = (s: { shape: Float64Array }): number => s.shape.length / 3;

interface Layout {
  names: string[];
  /** names as codes for the hot loop: 0 f, 1 fx, 2 fy, 3 cx, 4 cy. */
  kinds: Int8Array;
  nI: number;
  ng: number;
  shapeOffset: number; // -1 when the shape is fixed
}

function layout(o: BundleOptions, n: number): Layout {
  const names: string[] = [];
  if (o.estimateFocal) {
    if (o.shareFocal) names.push('f');
    else names.push('fx', 'fy');
  }
  if (o.estimatePrincipalPoint) names.push('cx', 'cy');
  const nI = names.length;
  const kinds = Int8Array.from(names, (n) => ['f', 'fx', 'fy', 'cx', 'cy'].indexOf(n));
  return { names, kinds, nI, ng: nI + (o.estimateShape ? 3 * n : 0), shapeOffset: o.estimateShape ? nI : -1 };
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

/** The groups of the default model: every point alone, no joint term (independent articulation). */
const singletons = new Map<number, ArticulationGroup[]>();
const groupsOf = (data: BundleData): readonly ArticulationGroup[] => {
  if (data.articulation) return data.articulation;
  const n = data.shapePrior.length / 3;
  let g = singletons.get(n);
  if (!g) singletons.set(n, (g = Array.from({ length: n }, (_, i) => ({ points: [i], basis: new Float64Array(0), m: 0 }))));
  return g;
};
/** Stride of one (view, group) factor in the whitening array: up to 6 x 6. */
const WS = 36;

/** Pinhole projection of shape point i in view pose (r, t): camera point and the 2x3 Jacobian entries. */
function camPoint(s: BundleState, r: Mat3, t: V3, i: number, out: Float64Array): boolean {
  const sx = s.shape[i * 3]!, sy = s.shape[i * 3 + 1]!, sz = s.shape[i * 3 + 2]!;
  const rx = r[0]! * sx + r[1]! * sy + r[2]! * sz;
  const ry = r[3]! * sx + r[4]! * sy + r[5]! * sz;
  const rz = r[6]! * sx + r[7]! * sy + r[8]! * sz;
  const Z = rz + t[2];
  if (!(Z > 1)) return false;
  const iz = 1 / Z;
  const xn = (rx + t[0]) * iz, yn = (ry + t[1]) * iz;
  out[0] = rx; out[1] = ry; out[2] = rz;
  out[3] = xn; out[4] = yn; out[5] = iz;
  // Jp = [[fx/Z, 0, -fx X/Z^2], [0, fy/Z, -fy Y/Z^2]]
  out[6] = s.fx * iz; out[7] = -s.fx * xn * iz;
  out[8] = s.fy * iz; out[9] = -s.fy * yn * iz;
  return true;
}

/**
 * Image-space articulation covariance of one group in one view (d x d, d = 2 * points), without the pixel
 * noise: per point a_i^2 Jp Jp^T (isotropic term) plus G G^T with G = Jp R B (joint term).
 */
function groupCovariance(s: BundleState, r: Mat3, t: V3, g: ArticulationGroup, o: BundleOptions, out: Float64Array, cp: Float64Array, obs?: Float64Array): boolean {
  const k = g.points.length;
  const d = 2 * k;
  out.fill(0, 0, d * d);
  const js = o.jointScale ?? 1;
  const G = g.m ? scratchG : null;
  for (let p = 0; p < k; p++) {
    const i = g.points[p]!;
    if (!camPoint(s, r, t, i, cp)) {
      // A point this view does not observe may sit anywhere (its variance is made huge anyway).
      if (obs && Number.isNaN(obs[i * 2]!)) continue;
      return false;
    }
    const j00 = cp[6]!, j02 = cp[7]!, j11 = cp[8]!, j12 = cp[9]!;
    const a2 = o.articulationMm[i]! * o.articulationMm[i]!;
    const r0 = 2 * p, r1 = 2 * p + 1;
    out[r0 * d + r0]! += a2 * (j00 * j00 + j02 * j02);
    out[r0 * d + r1]! += a2 * j02 * j12;
    out[r1 * d + r0]! += a2 * j02 * j12;
    out[r1 * d + r1]! += a2 * (j11 * j11 + j12 * j12);
    if (!G) continue;
    for (let c = 0; c < g.m; c++) {
      const bx = g.basis[(3 * p) * g.m + c]! * js, by = g.basis[(3 * p + 1) * g.m + c]! * js, bz = g.basis[(3 * p + 2) * g.m + c]! * js;
      const cx = r[0]! * bx + r[1]! * by + r[2]! * bz;
      const cy = r[3]! * bx + r[4]! * by + r[5]! * bz;
      const cz = r[6]! * bx + r[7]! * by + r[8]! * bz;
      G[r0 * g.m + c] = j00 * cx + j02 * cz;
      G[r1 * g.m + c] = j11 * cy + j12 * cz;
    }
  }
  if (G) {
    for (let a = 0; a < d; a++)
      for (let b = 0; b < d; b++) {
        let sum = 0;
        for (let c = 0; c < g.m; c++) sum += G[a * g.m + c]! * G[b * g.m + c]!;
        out[a * d + b]! += sum;
      }
  }
  return true;
}

/** Variance given to a missing observation (NaN): it is then marginalised out of its group. */
const MISSING_VAR = 1e10;

/** Adds MISSING_VAR on the diagonal of the points of `g` that view `obs` does not observe. */
function addMissing(cov: Float64Array, d: number, g: ArticulationGroup, obs: Float64Array): number {
  let missing = 0;
  g.points.forEach((i, p) => {
    if (Number.isNaN(obs[i * 2]!)) {
      cov[2 * p * d + 2 * p]! += MISSING_VAR;
      cov[(2 * p + 1) * d + 2 * p + 1]! += MISSING_VAR;
      missing++;
    }
  });
  return missing;
}

/** Scratch for groupCovariance's joint term G (at most 6 rows x 4 joints). */
const scratchG = new Float64Array(6 * 8);

/** Whitening factors per (view, group): the Cholesky factor of s^2 I + the group's articulation covariance. */
function computeWhitening(s: BundleState, data: BundleData, o: BundleOptions, out: Float64Array): boolean {
  const s2 = o.pixelNoise * o.pixelNoise;
  const groups = groupsOf(data);
  const cp = new Float64Array(10);
  const cov = new Float64Array(WS);
  for (let v = 0; v < s.poses.length; v++) {
    const { r, t } = s.poses[v]!;
    for (let gi = 0; gi < groups.length; gi++) {
      const g = groups[gi]!;
      const d = 2 * g.points.length;
      if (!groupCovariance(s, r, t, g, o, cov, cp, data.image[v])) return false;
      for (let a = 0; a < d; a++) cov[a * d + a]! += s2;
      addMissing(cov, d, g, data.image[v]!);
      if (!choleskyInPlace(cov, d)) return false;
      const base = (v * groups.length + gi) * WS;
      for (let k = 0; k < d * d; k++) out[base + k] = cov[k]!;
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
  /**
   * Per view, each articulation group's share of bg (groups x ng) and of bv (groups x 6), for the robust
   * covariance: set only for the covariance's evaluation.
   */
  bgg?: Float64Array[];
  bvg?: Float64Array[];
  cost: number;
  sumWE2: number;
  count: number;
}

/**
 * Evaluates the robust cost; when `normal` is given, also accumulates J^T J (Huber-weighted) and -J^T e.
 * Returns Infinity when a point falls behind the camera. Residuals are whitened per articulation group.
 */
function evaluate(s: BundleState, data: BundleData, o: BundleOptions, lay: Layout, wh: Float64Array, normal: Normal | null): number {
  const ng = lay.ng;
  const nI = lay.nI;
  const groups = groupsOf(data);
  let cost = 0;
  let sumWE2 = 0;
  const cp = new Float64Array(10);
  // Group Jacobian: up to 6 rows x (nI + 9 shape + 6 pose) columns, and the residual.
  const maxCols = nI + 9 + 6;
  const J = new Float64Array(6 * maxCols);
  const e = new Float64Array(6);
  const gIdx = new Int32Array(nI + 9);
  const hasShape = lay.shapeOffset >= 0;
  let missing = 0;
  for (let v = 0; v < s.poses.length; v++) {
    const { r, t } = s.poses[v]!;
    const obs = data.image[v]!;
    const V = normal?.V[v];
    const W = normal?.W[v];
    const bv = normal?.bv[v];
    const bgg = normal?.bgg?.[v];
    const bvg = normal?.bvg?.[v];
    for (let gi = 0; gi < groups.length; gi++) {
      const g = groups[gi]!;
      const k = g.points.length;
      const d = 2 * k;
      const cols = nI + 3 * k + 6;
      const po = nI + 3 * k; // first pose column
      if (normal) J.fill(0, 0, d * cols);
      for (let p = 0; p < k; p++) {
        const i = g.points[p]!;
        const ox = obs[i * 2]!;
        if (Number.isNaN(ox)) {
          // Not observed: no residual, no Jacobian (its rows stay zero).
          e[2 * p] = 0;
          e[2 * p + 1] = 0;
          missing++;
          continue;
        }
        if (!camPoint(s, r, t, i, cp)) return Infinity;
        const rx = cp[0]!, ry = cp[1]!, rz = cp[2]!, xn = cp[3]!, yn = cp[4]!;
        const j00 = cp[6]!, j02 = cp[7]!, j11 = cp[8]!, j12 = cp[9]!;
        e[2 * p] = s.fx * xn + s.cx - ox;
        e[2 * p + 1] = s.fy * yn + s.cy - obs[i * 2 + 1]!;
        if (!normal) continue;
        const row0 = 2 * p * cols, row1 = (2 * p + 1) * cols;
        let c = 0;
        for (; c < nI; c++) {
          const kind = lay.kinds[c]!;
          if (kind === 0) { J[row0 + c] = xn; J[row1 + c] = yn; }
          else if (kind === 1) J[row0 + c] = xn;
          else if (kind === 2) J[row1 + c] = yn;
          else if (kind === 3) J[row0 + c] = 1;
          else J[row1 + c] = 1;
        }
        // d(Xc)/d(shape_i) = R.
        for (let q = 0; q < 3; q++) {
          J[row0 + nI + 3 * p + q] = j00 * r[q]! + j02 * r[6 + q]!;
          J[row1 + nI + 3 * p + q] = j11 * r[3 + q]! + j12 * r[6 + q]!;
        }
        // d(Xc)/d(omega) = -[R S]x R (right-multiplied rotation update).
        const a00 = j02 * ry, a01 = j00 * rz - j02 * rx, a02 = -j00 * ry;
        const a10 = -j11 * rz + j12 * ry, a11 = -j12 * rx, a12 = j11 * rx;
        for (let q = 0; q < 3; q++) {
          J[row0 + po + q] = a00 * r[q]! + a01 * r[3 + q]! + a02 * r[6 + q]!;
          J[row1 + po + q] = a10 * r[q]! + a11 * r[3 + q]! + a12 * r[6 + q]!;
        }
        J[row0 + po + 3] = j00; J[row0 + po + 5] = j02;
        J[row1 + po + 4] = j11; J[row1 + po + 5] = j12;
      }
      // Whiten: e <- L^-1 e, J <- L^-1 J (forward substitution, row by row).
      const L0 = (v * groups.length + gi) * WS;
      for (let a = 0; a < d; a++) {
        const la = wh[L0 + a * d + a]!;
        let x = e[a]!;
        for (let b = 0; b < a; b++) x -= wh[L0 + a * d + b]! * e[b]!;
        e[a] = x / la;
        if (!normal) continue;
        for (let q = 0; q < cols; q++) {
          let y = J[a * cols + q]!;
          for (let b = 0; b < a; b++) y -= wh[L0 + a * d + b]! * J[b * cols + q]!;
          J[a * cols + q] = y / la;
        }
      }
      let en2 = 0;
      for (let a = 0; a < d; a++) en2 += e[a]! * e[a]!;
      const en = Math.sqrt(en2);
      const hk = o.huber * Math.sqrt(k);
      cost += huberCost(en, hk);
      const w = en <= hk ? 1 : hk / en;
      sumWE2 += w * en2;
      if (!normal) continue;
      for (let q = 0; q < nI; q++) gIdx[q] = q;
      for (let p = 0; p < k; p++)
        for (let q = 0; q < 3; q++) gIdx[nI + 3 * p + q] = hasShape ? lay.shapeOffset + g.points[p]! * 3 + q : -1;
      const U = normal.U, bg = normal.bg;
      for (let a = 0; a < d; a++) {
        const row = a * cols;
        const we = e[a]! * w;
        for (let p = 0; p < po; p++) {
          const gp = gIdx[p]!;
          if (gp < 0) continue;
          const jp = J[row + p]! * w;
          if (jp === 0) continue;
          bg[gp]! -= J[row + p]! * we;
          if (bgg) bgg[gi * ng + gp]! -= J[row + p]! * we;
          for (let q = 0; q < po; q++) {
            const gq = gIdx[q]!;
            if (gq >= 0) U[gp * ng + gq]! += jp * J[row + q]!;
          }
          for (let q = 0; q < 6; q++) W![q * ng + gp]! += J[row + po + q]! * jp;
        }
        for (let p = 0; p < 6; p++) {
          const jp = J[row + po + p]! * w;
          bv![p]! -= J[row + po + p]! * we;
          if (bvg) bvg[gi * 6 + p]! -= J[row + po + p]! * we;
          for (let q = 0; q < 6; q++) V![p * 6 + q]! += jp * J[row + po + q]!;
        }
      }
    }
  }
  // Rotation prior (Jacobian of log(Rp^T R exp(w)) approximated by the identity).
  if (data.rotationPrior && o.rotationPriorDeg && o.rotationPriorDeg > 0) {
    const pr = 1 / (o.rotationPriorDeg * (Math.PI / 180)) ** 2;
    for (let v = 0; v < s.poses.length; v++) {
      const d = rotationToRodrigues(mulMat3(transpose3(data.rotationPrior[v]!), s.poses[v]!.r));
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
  for (let k = 0; k < s.shape.length; k++) {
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
    normal.count = (s.poses.length * pointsOf(s) - missing) * 2;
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
  for (const a of n.bgg ?? []) a.fill(0);
  for (const a of n.bvg ?? []) a.fill(0);
}

/**
 * Scores of the global unknowns with each view's pose eliminated, at the undamped solution: per view,
 * s_v = g_v - W_v^T V_v^-1 b_v (g_v: the view's share of the globals' gradient, b_v its pose gradient, the
 * view's own prior terms included), and per (view, articulation group) the group's share of it,
 * s_vg = g_vg - W_v^T V_v^-1 b_vg. Their spread is what the data really say about the globals: errors
 * correlated within a view, or within a point across views, included. `cells[v]` holds G x ng numbers.
 */
function clusterScores(n: Normal, lay: Layout, G: number): { views: Float64Array[]; cells: Float64Array[] } | null {
  const ng = lay.ng;
  const views: Float64Array[] = [];
  const cells: Float64Array[] = [];
  const L = new Float64Array(36);
  const y = new Float64Array(6);
  // s -= W^T V^-1 b, with L the Cholesky factor of V (two triangular solves).
  const eliminate = (s: Float64Array, offset: number, W: Float64Array, b: Float64Array) => {
    y.set(b);
    choleskySolveInPlace(L, 6, y);
    for (let p = 0; p < 6; p++) {
      const yp = y[p]!;
      if (yp !== 0) for (let q = 0; q < ng; q++) s[offset + q]! -= W[p * ng + q]! * yp;
    }
  };
  for (let v = 0; v < n.V.length; v++) {
    L.set(n.V[v]!);
    for (let i = 0; i < 6; i++) L[i * 6 + i]! += 1e-9;
    if (!choleskyInPlace(L, 6)) return null;
    const W = n.W[v]!;
    const gg = n.bgg![v]!;
    const sv = new Float64Array(ng);
    for (let g = 0; g < G; g++) for (let q = 0; q < ng; q++) sv[q]! += gg[g * ng + q]!;
    eliminate(sv, 0, W, n.bv[v]!);
    const sc = Float64Array.from(gg);
    for (let g = 0; g < G; g++) eliminate(sc, g * ng, W, n.bvg![v]!.subarray(g * 6, g * 6 + 6));
    views.push(sv);
    cells.push(sc);
  }
  return { views, cells };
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
  // Per view, with V = L L^T: Z = L^-1 W (6 x ng) and z = L^-1 bv. Then S -= Z^T Z, rhs -= Z^T z, and
  // later dp = L^-T (z - Z dg).
  const Ls: Float64Array[] = [];
  const Zs: Float64Array[] = [];
  const zs: Float64Array[] = [];
  for (let v = 0; v < views; v++) {
    const L = Float64Array.from(n.V[v]!);
    for (let i = 0; i < 6; i++) L[i * 6 + i] = L[i * 6 + i]! * (1 + lambda) + 1e-9;
    if (!choleskyInPlace(L, 6)) return null;
    Ls.push(L);
    const Z = Float64Array.from(n.W[v]!);
    for (let p = 0; p < 6; p++) {
      const row = p * ng;
      for (let k = 0; k < p; k++) {
        const l = L[p * 6 + k]!;
        if (l === 0) continue;
        const rk = k * ng;
        for (let g = 0; g < ng; g++) Z[row + g]! -= l * Z[rk + g]!;
      }
      const inv = 1 / L[p * 6 + p]!;
      for (let g = 0; g < ng; g++) Z[row + g]! *= inv;
    }
    Zs.push(Z);
    const z = Float64Array.from(n.bv[v]!);
    for (let p = 0; p < 6; p++) {
      let x = z[p]!;
      for (let k = 0; k < p; k++) x -= L[p * 6 + k]! * z[k]!;
      z[p] = x / L[p * 6 + p]!;
    }
    zs.push(z);
    // Only the lower triangle of S is updated: the Cholesky factorisations below read nothing else.
    for (let p = 0; p < 6; p++) {
      const row = p * ng;
      const zp = z[p]!;
      for (let a = 0; a < ng; a++) {
        const za = Z[row + a]!;
        if (za === 0) continue;
        rhs[a]! -= za * zp;
        const base = a * ng;
        for (let b = 0; b <= a; b++) S[base + b]! -= za * Z[row + b]!;
      }
    }
  }
  if (reducedOut) reducedOut.set(S);
  if (!choleskyInPlace(S, ng)) return null;
  choleskySolveInPlace(S, ng, rhs);
  const step = new Float64Array(ng + 6 * views);
  step.set(rhs, 0);
  const t = new Float64Array(6);
  for (let v = 0; v < views; v++) {
    const L = Ls[v]!;
    const Z = Zs[v]!;
    const z = zs[v]!;
    for (let p = 0; p < 6; p++) {
      let x = z[p]!;
      const row = p * ng;
      for (let g = 0; g < ng; g++) x -= Z[row + g]! * rhs[g]!;
      t[p] = x;
    }
    // Back substitution with L^T.
    for (let p = 5; p >= 0; p--) {
      let x = t[p]!;
      for (let k = p + 1; k < 6; k++) x -= L[k * 6 + p]! * t[k]!;
      t[p] = x / L[p * 6 + p]!;
    }
    for (let p = 0; p < 6; p++) step[ng + v * 6 + p] = t[p]!;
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
  if (lay.shapeOffset >= 0) for (let k = 0; k < out.shape.length; k++) out.shape[k]! += step[lay.shapeOffset + k]!;
  for (let v = 0; v < out.poses.length; v++) {
    const o = lay.ng + v * 6;
    const p = out.poses[v]!;
    p.r = mulMat3(p.r, rodriguesArray([step[o]!, step[o + 1]!, step[o + 2]!]));
    p.t = [p.t[0] + step[o + 3]!, p.t[1] + step[o + 4]!, p.t[2] + step[o + 5]!];
  }
  return out;
}

/** Runs robust LM from `initial`. */
export function bundleAdjust(initial: BundleState, data: BundleData, o: BundleOptions): BundleResult {
  const lay = layout(o, pointsOf(initial));
  const views = initial.poses.length;
  const wh = new Float64Array(views * groupsOf(data).length * WS);
  let s = cloneState(initial);
  let ok = computeWhitening(s, data, o, wh);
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
        converged = (cost - trialCost) < 1e-5 * cost;
        s = trial;
        lambda = Math.max(1e-9, lambda / 4);
        improved = true;
        break;
      }
      lambda *= 6;
    }
    if (!improved || converged) break;
    ok = computeWhitening(s, data, o, wh);
    if (!ok) break;
    cost = evaluate(s, data, o, lay, wh, null);
  }
  // Covariance at the solution (undamped reduced system = marginal information of the globals): only the
  // intrinsics' block of its inverse, and only when asked (intermediate solves skip it).
  let intrinsicsCov: Float64Array | null = null;
  let sigma2 = 1;
  if (o.covariance === false || lay.nI === 0) {
    cost = evaluate(s, data, o, lay, wh, null);
  } else {
    // The (view, group) shares of the gradient are kept only here, for the cluster-robust covariance (not
    // every iteration).
    const G = groupsOf(data).length;
    normal.bgg = Array.from({ length: views }, () => new Float64Array(G * lay.ng));
    normal.bvg = Array.from({ length: views }, () => new Float64Array(G * 6));
    resetNormal(normal);
    cost = evaluate(s, data, o, lay, wh, normal);
    const nParams = lay.nI + 6 * views; // the shape's 63 unknowns are matched by its 63 prior rows
    sigma2 = normal.count > nParams ? normal.sumWE2 / (normal.count - nParams) : 1;
    const red = new Float64Array(lay.ng * lay.ng);
    if (Number.isFinite(cost) && solveSchur(normal, lay, 0, red) && choleskyInPlace(red, lay.ng)) {
      const nI = lay.nI;
      intrinsicsCov = new Float64Array(nI * nI);
      const cols: Float64Array[] = [];
      for (let b = 0; b < nI; b++) {
        const col = new Float64Array(lay.ng);
        col[b] = 1;
        choleskySolveInPlace(red, lay.ng, col);
        cols.push(col);
        for (let a = 0; a < nI; a++) intrinsicsCov[a * nI + b] = col[a]! * sigma2;
      }
      // Cluster-robust (sandwich) covariance: H^-1 (sum over clusters of s s^T) H^-1. A tracker's errors are
      // correlated within a frame (a whole finger or palm off together), which the model-based covariance
      // counts as independent evidence; on real MediaPipe views it was 1.6x too confident (by bootstrap).
      // Errors can also persist for a point across views: a followed patch that drifts the same way as the
      // hand tilts, a tracker's per-landmark bias that follows the pose. On a photo plane whose points were
      // followed to 0.45 px, f was 1.3 % off with a one-way fxStd of 0.16 %. Two-way clustering (views and
      // articulation groups: V_views + V_groups - V_cells, Cameron, Gelbach and Miller 2011) counts both.
      // On the synthetic sets (independent noise) all agree on average, but the sandwiches are noisy with few
      // clusters, so whichever says f is least certain is reported: the capture flow stops on fxStd, and
      // stopping early is the worse mistake.
      const scores = views > 1 ? clusterScores(normal, lay, G) : null;
      if (scores) {
        // Projected on the intrinsics (H^-1 columns . s), then summed as outer products.
        const project = (s: Float64Array, offset: number, out: Float64Array) => {
          for (let a = 0; a < nI; a++) {
            let x = 0;
            const col = cols[a]!;
            for (let q = 0; q < lay.ng; q++) x += col[q]! * s[offset + q]!;
            out[a] = x;
          }
        };
        const addOuter = (acc: Float64Array, x: Float64Array) => {
          for (let a = 0; a < nI; a++) for (let b = 0; b < nI; b++) acc[a * nI + b]! += x[a]! * x[b]!;
        };
        const byView = new Float64Array(nI * nI);
        const byGroup = new Float64Array(nI * nI);
        const byCell = new Float64Array(nI * nI);
        const x = new Float64Array(nI);
        const groupSums = Array.from({ length: G }, () => new Float64Array(nI));
        for (let v = 0; v < views; v++) {
          project(scores.views[v]!, 0, x);
          addOuter(byView, x);
          for (let g = 0; g < G; g++) {
            project(scores.cells[v]!, g * lay.ng, x);
            addOuter(byCell, x);
            for (let a = 0; a < nI; a++) groupSums[g]![a]! += x[a]!;
          }
        }
        let groups = 0;
        for (const sg of groupSums) {
          if (!sg.some((u) => u !== 0)) continue; // a group no view observes
          addOuter(byGroup, sg);
          groups++;
        }
        // Small-sample corrections (CR1): clusters / (clusters - 1) x observations / (observations - parameters).
        const obsCorr = normal.count > nParams ? normal.count / (normal.count - nParams) : 1;
        const cv = (views / (views - 1)) * obsCorr;
        const oneWay = byView.map((u) => u * cv);
        if (oneWay[0]! > intrinsicsCov[0]!) intrinsicsCov.set(oneWay);
        if (groups > 1) {
          const cg = (groups / (groups - 1)) * obsCorr;
          const twoWay = byView.map((u, k) => u * cv + byGroup[k]! * cg - byCell[k]! * obsCorr);
          if (twoWay[0]! > intrinsicsCov[0]!) intrinsicsCov.set(twoWay);
        }
      }
    }
  }
  const { viewRms, rms } = reprojection(s, data);
  return { state: s, cost, iterations: it, intrinsicsCov, intrinsicsNames: lay.names, sigma2, viewRms, rms };
}

/**
 * Mean per-axis variance (rad^2) of the view rotations at `s`, each conditional on the shared unknowns (the
 * inverse of its 6 x 6 pose information block, rotation part). It underestimates the marginal variance, so
 * what it is subtracted from stays on the safe (larger) side.
 */
export function meanRotationVariance(s: BundleState, data: BundleData, o: BundleOptions): number {
  const lay = layout(o, pointsOf(s));
  const views = s.poses.length;
  const wh = new Float64Array(views * groupsOf(data).length * WS);
  if (!computeWhitening(s, data, o, wh)) return NaN;
  const normal = newNormal(lay, views);
  if (!Number.isFinite(evaluate(s, data, o, lay, wh, normal))) return NaN;
  let sum = 0;
  for (const V of normal.V) {
    const inv = spdInverse(V, 6);
    if (!inv) return NaN;
    sum += (inv[0]! + inv[7]! + inv[14]!) / 3;
  }
  return sum / Math.max(1, views);
}

/** Per-view and overall RMS reprojection error (px) of the rigid shape. */
export function reprojection(s: BundleState, data: BundleData): { viewRms: number[]; rms: number } {
  const viewRms: number[] = [];
  let total = 0;
  let count = 0;
  for (let v = 0; v < s.poses.length; v++) {
    const { r, t } = s.poses[v]!;
    const obs = data.image[v]!;
    let sum = 0;
    let seen = 0;
    for (let i = 0; i < pointsOf(s); i++) {
      const sx = s.shape[i * 3]!, sy = s.shape[i * 3 + 1]!, sz = s.shape[i * 3 + 2]!;
      const X = r[0]! * sx + r[1]! * sy + r[2]! * sz + t[0];
      const Y = r[3]! * sx + r[4]! * sy + r[5]! * sz + t[1];
      const Z = r[6]! * sx + r[7]! * sy + r[8]! * sz + t[2];
      if (Number.isNaN(obs[i * 2]!)) continue;
      const dx = (s.fx * X) / Z + s.cx - obs[i * 2]!;
      const dy = (s.fy * Y) / Z + s.cy - obs[i * 2 + 1]!;
      sum += dx * dx + dy * dy;
      seen++;
    }
    total += sum;
    count += seen;
    viewRms.push(Math.sqrt(sum / Math.max(1, seen)));
  }
  return { viewRms, rms: Math.sqrt(total / Math.max(1, count)) };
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
  const groups = groupsOf(data);
  // Per (view, group): its size d, residual (d) and articulation covariance A (d x d), packed.
  const items: { d: number; r: Float64Array; A: Float64Array; k: number; gone: number[] }[] = [];
  const cp = new Float64Array(10);
  let pts = 0;
  for (let v = 0; v < views; v++) {
    const { r, t } = s.poses[v]!;
    const obs = data.image[v]!;
    for (const g of groups) {
      const d = 2 * g.points.length;
      const A = new Float64Array(d * d);
      if (!groupCovariance(s, r, t, g, o, A, cp, obs)) continue;
      const gone: number[] = [];
      g.points.forEach((i, p) => { if (Number.isNaN(obs[i * 2]!)) gone.push(2 * p, 2 * p + 1); });
      const miss = gone.length / 2;
      if (miss === g.points.length) continue;
      const res = new Float64Array(d);
      g.points.forEach((i, p) => {
        if (Number.isNaN(obs[i * 2]!)) return;
        camPoint(s, r, t, i, cp);
        res[2 * p] = s.fx * cp[3]! + s.cx - obs[i * 2]!;
        res[2 * p + 1] = s.fy * cp[4]! + s.cy - obs[i * 2 + 1]!;
      });
      items.push({ d, r: res, A, k: g.points.length - miss, gone });
      pts += g.points.length - miss;
    }
  }
  const hub = o.huber;
  const M = new Float64Array(WS);
  const y = new Float64Array(6);
  const nll = (ls: number, lk: number): number => {
    const s2 = Math.exp(2 * ls), k2 = Math.exp(2 * lk);
    let sum = 0;
    for (const it of items) {
      const d = it.d;
      for (let a = 0; a < d * d; a++) M[a] = k2 * it.A[a]!;
      for (let a = 0; a < d; a++) M[a * d + a]! += s2;
      // Missing points: marginalised by a huge variance, added after scaling so the log-determinant's
      // dependence on s and k stays that of the observed points.
      for (const a of it.gone) M[a * d + a]! += MISSING_VAR;
      if (!choleskyInPlace(M, d)) return Infinity;
      let logdet = 0;
      let q = 0;
      for (let a = 0; a < d; a++) {
        let x = it.r[a]!;
        for (let b = 0; b < a; b++) x -= M[a * d + b]! * y[b]!;
        y[a] = x / M[a * d + a]!;
        q += y[a]! * y[a]!;
        logdet += 2 * Math.log(M[a * d + a]!);
      }
      const hk = hub * Math.sqrt(it.k);
      const e = Math.sqrt(q);
      sum += (e <= hk ? q : 2 * hk * e - hk * hk) + logdet;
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

/**
 * The other pose a near-planar hand can take for the same image (the planar pose ambiguity): the hand-plane
 * normal reflected about the line of sight to the hand's centre, the centre kept in place.
 */
export function twinPose(s: BundleState, pose: { r: Mat3; t: V3 }): { r: Mat3; t: V3 } {
  const { r, t } = pose;
  let cx = 0, cy = 0, cz = 0;
  const np = pointsOf(s);
  for (let i = 0; i < np; i++) {
    cx += s.shape[i * 3]! / np;
    cy += s.shape[i * 3 + 1]! / np;
    cz += s.shape[i * 3 + 2]! / np;
  }
  const c: V3 = [r[0]! * cx + r[1]! * cy + r[2]! * cz + t[0], r[3]! * cx + r[4]! * cy + r[5]! * cz + t[1], r[6]! * cx + r[7]! * cy + r[8]! * cz + t[2]];
  const cl = Math.hypot(c[0], c[1], c[2]);
  const l: V3 = [c[0] / cl, c[1] / cl, c[2] / cl];
  const n: V3 = [r[2]!, r[5]!, r[8]!];
  const nl = n[0] * l[0] + n[1] * l[1] + n[2] * l[2];
  const n2: V3 = [2 * nl * l[0] - n[0], 2 * nl * l[1] - n[1], 2 * nl * l[2] - n[2]];
  // Minimal rotation taking n to n2, applied in the camera frame.
  const ax: V3 = crossArray(n, n2);
  const sa = Math.hypot(ax[0], ax[1], ax[2]);
  const ca = n[0] * n2[0] + n[1] * n2[1] + n[2] * n2[2];
  const ang = Math.atan2(sa, ca);
  if (sa < 1e-9) return { r: r.slice(), t: [t[0], t[1], t[2]] };
  const q = rodriguesArray([(ax[0] / sa) * ang, (ax[1] / sa) * ang, (ax[2] / sa) * ang]);
  const r2 = mulMat3(q, r);
  // Keep the centre: t2 = c - R2 centre_shape.
  const t2: V3 = [
    c[0] - (r2[0]! * cx + r2[1]! * cy + r2[2]! * cz),
    c[1] - (r2[3]! * cx + r2[4]! * cy + r2[5]! * cz),
    c[2] - (r2[6]! * cx + r2[7]! * cy + r2[8]! * cz),
  ];
  return { r: r2, t: t2 };
}

/**
 * Re-examines every view's pose with the intrinsics and shape held: refines the current pose and its planar
 * twin (pose only) and keeps the better. A view caught in the wrong branch of the planar ambiguity otherwise
 * stays there, and drags the focal length or ends up rejected as an outlier. `views`: the indices to
 * examine. Returns the number of views whose pose changed branch.
 */
export function resolvePoseAmbiguities(s: BundleState, data: BundleData, o: BundleOptions, views: readonly number[], iterations = 10): number {
  let flipped = 0;
  const po: BundleOptions = { ...o, estimateFocal: false, estimateShape: false, estimatePrincipalPoint: false, maxIterations: iterations };
  for (const v of views) {
    const one = (pose: { r: Mat3; t: V3 }) =>
      bundleAdjust(
        { fx: s.fx, fy: s.fy, cx: s.cx, cy: s.cy, shape: s.shape, poses: [pose] },
        { image: [data.image[v]!], shapePrior: data.shapePrior, rotationPrior: data.rotationPrior ? [data.rotationPrior[v]!] : undefined, articulation: data.articulation },
        po,
      );
    const a = one(s.poses[v]!);
    const b = one(twinPose(s, s.poses[v]!));
    // The shape prior is the same constant in both; compare the view's own terms.
    if (b.cost < a.cost - 1e-9) {
      s.poses[v] = b.state.poses[0]!;
      flipped++;
    } else s.poses[v] = a.state.poses[0]!;
  }
  return flipped;
}
