/**
 * Small dense linear algebra for the calibration solvers: symmetric eigen (Jacobi), Cholesky, 3x3 rotation
 * helpers (Rodrigues, nearest rotation, Kabsch). Matrices are row-major `Float64Array`s or `number[]`s.
 * Nothing here allocates more than O(n^2); everything is deterministic.
 */

import { rodriguesXYZ } from '../math/rotation.js';

export type Mat3 = number[]; // row-major 3x3
export type V3 = [number, number, number];

/** Eigen-decomposition of a symmetric n x n matrix (row-major). Values ascending, vectors as columns. */
export function symmetricEigen(a: ArrayLike<number>, n: number): { values: number[]; vectors: Float64Array } {
  const m = Float64Array.from(a as ArrayLike<number>);
  const v = new Float64Array(n * n);
  for (let i = 0; i < n; i++) v[i * n + i] = 1;
  for (let sweep = 0; sweep < 60; sweep++) {
    let off = 0;
    for (let p = 0; p < n; p++) for (let q = p + 1; q < n; q++) off += m[p * n + q]! * m[p * n + q]!;
    if (off < 1e-30) break;
    for (let p = 0; p < n; p++) {
      for (let q = p + 1; q < n; q++) {
        const apq = m[p * n + q]!;
        if (Math.abs(apq) < 1e-300) continue;
        const app = m[p * n + p]!;
        const aqq = m[q * n + q]!;
        const theta = (aqq - app) / (2 * apq);
        const t = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
        const c = 1 / Math.sqrt(t * t + 1);
        const s = t * c;
        for (let k = 0; k < n; k++) {
          const mkp = m[k * n + p]!;
          const mkq = m[k * n + q]!;
          m[k * n + p] = c * mkp - s * mkq;
          m[k * n + q] = s * mkp + c * mkq;
        }
        for (let k = 0; k < n; k++) {
          const mpk = m[p * n + k]!;
          const mqk = m[q * n + k]!;
          m[p * n + k] = c * mpk - s * mqk;
          m[q * n + k] = s * mpk + c * mqk;
        }
        for (let k = 0; k < n; k++) {
          const vkp = v[k * n + p]!;
          const vkq = v[k * n + q]!;
          v[k * n + p] = c * vkp - s * vkq;
          v[k * n + q] = s * vkp + c * vkq;
        }
      }
    }
  }
  const order = Array.from({ length: n }, (_, i) => i).sort((i, j) => m[i * n + i]! - m[j * n + j]!);
  const values = order.map((i) => m[i * n + i]!);
  const vectors = new Float64Array(n * n);
  order.forEach((src, dst) => {
    for (let k = 0; k < n; k++) vectors[k * n + dst] = v[k * n + src]!;
  });
  return { values, vectors };
}

/** In-place Cholesky factorisation (lower triangle) of an SPD n x n matrix. Returns false if not SPD. */
export function choleskyInPlace(a: Float64Array, n: number): boolean {
  for (let j = 0; j < n; j++) {
    let d = a[j * n + j]!;
    for (let k = 0; k < j; k++) d -= a[j * n + k]! * a[j * n + k]!;
    if (!(d > 0)) return false;
    const l = Math.sqrt(d);
    a[j * n + j] = l;
    for (let i = j + 1; i < n; i++) {
      let s = a[i * n + j]!;
      for (let k = 0; k < j; k++) s -= a[i * n + k]! * a[j * n + k]!;
      a[i * n + j] = s / l;
    }
  }
  return true;
}

/** Solves L L^T x = b with a factor from `choleskyInPlace`; b is overwritten with x. */
export function choleskySolveInPlace(l: Float64Array, n: number, b: Float64Array, offset = 0): void {
  for (let i = 0; i < n; i++) {
    let s = b[offset + i]!;
    for (let k = 0; k < i; k++) s -= l[i * n + k]! * b[offset + k]!;
    b[offset + i] = s / l[i * n + i]!;
  }
  for (let i = n - 1; i >= 0; i--) {
    let s = b[offset + i]!;
    for (let k = i + 1; k < n; k++) s -= l[k * n + i]! * b[offset + k]!;
    b[offset + i] = s / l[i * n + i]!;
  }
}

/** Inverse of an SPD matrix, or null when it is not positive definite. */
export function spdInverse(a: ArrayLike<number>, n: number): Float64Array | null {
  const l = Float64Array.from(a as ArrayLike<number>);
  if (!choleskyInPlace(l, n)) return null;
  const inv = new Float64Array(n * n);
  const col = new Float64Array(n);
  for (let j = 0; j < n; j++) {
    col.fill(0);
    col[j] = 1;
    choleskySolveInPlace(l, n, col);
    for (let i = 0; i < n; i++) inv[i * n + j] = col[i]!;
  }
  return inv;
}

export function mat3Mul(a: Mat3, b: Mat3): Mat3 {
  const r = new Array<number>(9);
  for (let i = 0; i < 3; i++)
    for (let j = 0; j < 3; j++) r[i * 3 + j] = a[i * 3]! * b[j]! + a[i * 3 + 1]! * b[3 + j]! + a[i * 3 + 2]! * b[6 + j]!;
  return r;
}

export function mat3Transpose(a: Mat3): Mat3 {
  return [a[0]!, a[3]!, a[6]!, a[1]!, a[4]!, a[7]!, a[2]!, a[5]!, a[8]!];
}

export function mat3Apply(r: Mat3, p: ArrayLike<number>, o = 0): V3 {
  const x = p[o]!;
  const y = p[o + 1]!;
  const z = p[o + 2]!;
  return [r[0]! * x + r[1]! * y + r[2]! * z, r[3]! * x + r[4]! * y + r[5]! * z, r[6]! * x + r[7]! * y + r[8]! * z];
}

/** Rotation matrix of a Rodrigues vector (see math/rotation.ts). */
export function rodrigues(w: ArrayLike<number>): Mat3 {
  return rodriguesXYZ(w[0]!, w[1]!, w[2]!);
}

/** Rodrigues vector of a rotation matrix. */
export function rotationToRodrigues(r: Mat3): V3 {
  const c = Math.max(-1, Math.min(1, (r[0]! + r[4]! + r[8]! - 1) / 2));
  const th = Math.acos(c);
  const vx = r[7]! - r[5]!;
  const vy = r[2]! - r[6]!;
  const vz = r[3]! - r[1]!;
  const s = Math.hypot(vx, vy, vz) / 2;
  if (s < 1e-9) {
    if (c > 0) return [vx / 2, vy / 2, vz / 2];
    // Angle near pi: axis from the largest diagonal of (R + I) / 2.
    const xx = Math.sqrt(Math.max(0, (r[0]! + 1) / 2));
    const yy = Math.sqrt(Math.max(0, (r[4]! + 1) / 2)) * (r[1]! + r[3]! < 0 ? -1 : 1);
    const zz = Math.sqrt(Math.max(0, (r[8]! + 1) / 2)) * (r[2]! + r[6]! < 0 ? -1 : 1);
    return [xx * th, yy * th, zz * th];
  }
  const k = th / (2 * s);
  return [vx * k, vy * k, vz * k];
}

function quatToMat(w: number, x: number, y: number, z: number): Mat3 {
  const n = Math.hypot(w, x, y, z) || 1;
  w /= n; x /= n; y /= n; z /= n;
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y),
    2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
    2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y),
  ];
}

/**
 * The rotation R maximising trace(R^T M) (Horn's quaternion method): the nearest rotation to M, and the
 * Kabsch rotation when M = sum q_i p_i^T.
 */
export function nearestRotation(m: Mat3): Mat3 {
  // S = M^T in Horn's notation (S_ab = sum p_a q_b).
  const sxx = m[0]!, syx = m[1]!, szx = m[2]!;
  const sxy = m[3]!, syy = m[4]!, szy = m[5]!;
  const sxz = m[6]!, syz = m[7]!, szz = m[8]!;
  const n = [
    sxx + syy + szz, syz - szy, szx - sxz, sxy - syx,
    syz - szy, sxx - syy - szz, sxy + syx, szx + sxz,
    szx - sxz, sxy + syx, -sxx + syy - szz, syz + szy,
    sxy - syx, szx + sxz, syz + szy, -sxx - syy + szz,
  ];
  const { vectors } = symmetricEigen(n, 4);
  return quatToMat(vectors[3]!, vectors[7]!, vectors[11]!, vectors[15]!);
}

/** Rigid transform (R, t) minimising sum |R p_i + t - q_i|^2; points as flat xyz arrays. */
export function kabsch(p: ArrayLike<number>, q: ArrayLike<number>, count: number): { r: Mat3; t: V3 } {
  const cp = [0, 0, 0];
  const cq = [0, 0, 0];
  for (let i = 0; i < count; i++)
    for (let k = 0; k < 3; k++) {
      cp[k]! += p[i * 3 + k]! / count;
      cq[k]! += q[i * 3 + k]! / count;
    }
  const m = new Array<number>(9).fill(0);
  for (let i = 0; i < count; i++)
    for (let a = 0; a < 3; a++)
      for (let b = 0; b < 3; b++) m[a * 3 + b]! += (q[i * 3 + a]! - cq[a]!) * (p[i * 3 + b]! - cp[b]!);
  const r = nearestRotation(m);
  const rc = mat3Apply(r, cp);
  return { r, t: [cq[0]! - rc[0], cq[1]! - rc[1], cq[2]! - rc[2]] };
}

export function cross(a: ArrayLike<number>, b: ArrayLike<number>): V3 {
  return [a[1]! * b[2]! - a[2]! * b[1]!, a[2]! * b[0]! - a[0]! * b[2]!, a[0]! * b[1]! - a[1]! * b[0]!];
}

export function normalize(a: ArrayLike<number>): V3 {
  const n = Math.hypot(a[0]!, a[1]!, a[2]!) || 1;
  return [a[0]! / n, a[1]! / n, a[2]! / n];
}

/** Small seeded PRNG (mulberry32) and a Gaussian from it; used by the synthetic generator. */
export function mulberry32(seed: number): () => number {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

export function gaussian(rand: () => number): number {
  const u = Math.max(rand(), 1e-12);
  const v = rand();
  return Math.sqrt(-2 * Math.log(u)) * Math.cos(2 * Math.PI * v);
}
