/**
 * The SDK's one dense linear algebra: symmetric eigen-decomposition (Jacobi), Cholesky factorisation and
 * solves, SPD inverse, Gaussian elimination, 3x3 determinant and inverse, and cross products and
 * normalisation on xyz arrays. Matrices are row-major `Float64Array`s or `number[]`s (`number[][]` for
 * `solveLinear`). Pure and deterministic; nothing here allocates more than O(n^2).
 * 3x3 rotations (Rodrigues, nearest rotation, Kabsch) are in ./rotation.ts.
 */
import type { V3 } from './types.js';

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

/**
 * Solves the n x n symmetric positive-definite system A x = b by Cholesky decomposition (A and b are left
 * as they are). A is row-major; only its lower triangle is read. Returns null when A is not positive
 * definite (a degenerate problem).
 */
export function solveSpd(a: ArrayLike<number>, b: ArrayLike<number>, n: number): Float64Array | null {
  const l = Float64Array.from(a);
  if (!choleskyInPlace(l, n)) return null;
  const x = Float64Array.from(b);
  choleskySolveInPlace(l, n, x);
  return x;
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

/**
 * Solves the general square system A x = b (A as rows) by Gauss-Jordan elimination with partial pivoting.
 * A and b are left as they are. Returns null when a pivot vanishes (A singular).
 */
export function solveLinear(A: readonly (readonly number[])[], b: readonly number[]): number[] | null {
  const n = b.length;
  const M = A.map((row, i) => [...row, b[i]!]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(M[r]![c]!) > Math.abs(M[p]![c]!)) p = r;
    if (Math.abs(M[p]![c]!) < 1e-300) return null;
    [M[c], M[p]] = [M[p]!, M[c]!];
    const pivot = M[c]![c]!;
    for (let r = 0; r < n; r++) {
      if (r === c) continue;
      const f = M[r]![c]! / pivot;
      if (f === 0) continue;
      for (let k = c; k <= n; k++) M[r]![k]! -= f * M[c]![k]!;
    }
  }
  return M.map((row, i) => row[n]! / row[i]!);
}

/** Inverse of a general square matrix (as rows), column by column with `solveLinear`; null when singular. */
export function invertMatrix(A: readonly (readonly number[])[]): number[][] | null {
  const n = A.length;
  const cols: number[][] = [];
  for (let j = 0; j < n; j++) {
    const e = new Array<number>(n).fill(0);
    e[j] = 1;
    const x = solveLinear(A, e);
    if (!x) return null;
    cols.push(x);
  }
  return A.map((_, i) => cols.map((c) => c[i]!));
}

/** Determinant of a row-major 3x3 matrix. */
export function det3(m: ArrayLike<number>): number {
  return (
    m[0]! * (m[4]! * m[8]! - m[5]! * m[7]!) -
    m[1]! * (m[3]! * m[8]! - m[5]! * m[6]!) +
    m[2]! * (m[3]! * m[7]! - m[4]! * m[6]!)
  );
}

/**
 * Inverse of a row-major 3x3 matrix by cofactors over `det3`. No singularity test: a singular matrix gives
 * non-finite entries, so callers that need one check `det3` first.
 */
export function inverse3(m: ArrayLike<number>): number[] {
  const d = det3(m);
  return [
    (m[4]! * m[8]! - m[5]! * m[7]!) / d,
    -(m[1]! * m[8]! - m[2]! * m[7]!) / d,
    (m[1]! * m[5]! - m[2]! * m[4]!) / d,
    -(m[3]! * m[8]! - m[5]! * m[6]!) / d,
    (m[0]! * m[8]! - m[2]! * m[6]!) / d,
    -(m[0]! * m[5]! - m[2]! * m[3]!) / d,
    (m[3]! * m[7]! - m[4]! * m[6]!) / d,
    -(m[0]! * m[7]! - m[1]! * m[6]!) / d,
    (m[0]! * m[4]! - m[1]! * m[3]!) / d,
  ];
}

/** Cross product of two xyz arrays (see ./vec.ts for `Vec3` objects). */
export function crossArray(a: ArrayLike<number>, b: ArrayLike<number>): V3 {
  return [a[1]! * b[2]! - a[2]! * b[1]!, a[2]! * b[0]! - a[0]! * b[2]!, a[0]! * b[1]! - a[1]! * b[0]!];
}

/** Unit vector of an xyz array; the zero vector stays zero. */
export function normalizeArray(a: ArrayLike<number>): V3 {
  const n = Math.hypot(a[0]!, a[1]!, a[2]!) || 1;
  return [a[0]! / n, a[1]! / n, a[2]! / n];
}
