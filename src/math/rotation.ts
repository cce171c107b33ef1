/**
 * Rotations as row-major 3x3 arrays and axis-angle (Rodrigues) vectors; the nearest rotation to a matrix
 * and the Kabsch fit of a rigid transform. `Vec3` objects on the per-frame path, xyz arrays (`V3`) in
 * the calibration solvers (the `...Array` functions).
 */
import { det3, inverse3, symmetricEigen } from './linalg.js';
import type { V3, Vec3 } from './types.js';

export type Mat3 = number[];

export const identity3 = (): Mat3 => [1, 0, 0, 0, 1, 0, 0, 0, 1];

export function mulMat3(a: Mat3, b: Mat3): Mat3 {
  const out = new Array<number>(9);
  for (let r = 0; r < 3; r++) {
    for (let c = 0; c < 3; c++) {
      out[r * 3 + c] = a[r * 3]! * b[c]! + a[r * 3 + 1]! * b[3 + c]! + a[r * 3 + 2]! * b[6 + c]!;
    }
  }
  return out;
}

export function transpose3(m: Mat3): Mat3 {
  return [m[0]!, m[3]!, m[6]!, m[1]!, m[4]!, m[7]!, m[2]!, m[5]!, m[8]!];
}

export function applyMat3(m: Mat3, v: Vec3): Vec3 {
  return {
    x: m[0]! * v.x + m[1]! * v.y + m[2]! * v.z,
    y: m[3]! * v.x + m[4]! * v.y + m[5]! * v.z,
    z: m[6]! * v.x + m[7]! * v.y + m[8]! * v.z,
  };
}

/** The rotated xyz array at `offset` of the flat array `p` (m p), as an xyz array. */
export function applyMat3Array(m: Mat3, p: ArrayLike<number>, offset = 0): V3 {
  const x = p[offset]!;
  const y = p[offset + 1]!;
  const z = p[offset + 2]!;
  return [m[0]! * x + m[1]! * y + m[2]! * z, m[3]! * x + m[4]! * y + m[5]! * z, m[6]! * x + m[7]! * y + m[8]! * z];
}

/** Rotation matrix from an axis-angle vector (Rodrigues' formula). */
export function rodrigues(w: Vec3): Mat3 {
  return rodriguesXYZ(w.x, w.y, w.z);
}

/** Rotation matrix from an axis-angle vector given as an xyz array. */
export function rodriguesArray(w: ArrayLike<number>): Mat3 {
  return rodriguesXYZ(w[0]!, w[1]!, w[2]!);
}

/** Rodrigues' formula on the three components (no allocation of a vector: used in solver loops). */
export function rodriguesXYZ(wx: number, wy: number, wz: number): Mat3 {
  const theta = Math.hypot(wx, wy, wz);
  if (theta < 1e-12) return [1, -wz, wy, wz, 1, -wx, -wy, wx, 1];
  const kx = wx / theta;
  const ky = wy / theta;
  const kz = wz / theta;
  const c = Math.cos(theta);
  const s = Math.sin(theta);
  const v = 1 - c;
  return [
    c + kx * kx * v, kx * ky * v - kz * s, kx * kz * v + ky * s,
    ky * kx * v + kz * s, c + ky * ky * v, ky * kz * v - kx * s,
    kz * kx * v - ky * s, kz * ky * v + kx * s, c + kz * kz * v,
  ];
}

/** Axis-angle vector of a rotation matrix (inverse of `rodrigues`). */
export function axisAngle(m: Mat3): Vec3 {
  const cos = Math.min(1, Math.max(-1, (m[0]! + m[4]! + m[8]! - 1) / 2));
  const theta = Math.acos(cos);
  if (theta < 1e-9) return { x: (m[7]! - m[5]!) / 2, y: (m[2]! - m[6]!) / 2, z: (m[3]! - m[1]!) / 2 };
  if (Math.PI - theta < 1e-6) {
    // Near 180 degrees: take the axis from the diagonal.
    const x = Math.sqrt(Math.max(0, (m[0]! + 1) / 2));
    const y = Math.sqrt(Math.max(0, (m[4]! + 1) / 2)) * (m[1]! >= 0 ? 1 : -1);
    const z = Math.sqrt(Math.max(0, (m[8]! + 1) / 2)) * (m[2]! >= 0 ? 1 : -1);
    return { x: x * theta, y: y * theta, z: z * theta };
  }
  const k = theta / (2 * Math.sin(theta));
  return { x: (m[7]! - m[5]!) * k, y: (m[2]! - m[6]!) * k, z: (m[3]! - m[1]!) * k };
}

/**
 * Axis-angle vector of a rotation matrix as an xyz array, the calibration solvers' inverse of
 * `rodriguesArray`. Not `axisAngle` (per-frame path): the two take the angle's sine differently (here from
 * the skew part's length) and differ in the last bits and near 180 degrees.
 */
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
  // The eigenvector of the largest eigenvalue is the quaternion (w, x, y, z).
  const w = vectors[3]!, x = vectors[7]!, y = vectors[11]!, z = vectors[15]!;
  const norm = Math.hypot(w, x, y, z) || 1;
  return mat3FromQuaternion([x / norm, y / norm, z / norm, w / norm]);
}

/**
 * Nearest rotation by the polar decomposition's Newton iteration X <- (X + X^-T) / 2 (the card pose's
 * choice: it keeps a near-rotation's own rounding). A reflection is first turned into a rotation by
 * negating the third column.
 */
export function nearestRotationPolar(m: Mat3): Mat3 {
  let x = m.slice();
  if (det3(x) < 0) x = x.map((v, i) => (i % 3 === 2 ? -v : v));
  for (let it = 0; it < 30; it++) {
    const y = transpose3(inverse3(x));
    const nx = x.map((v, i) => 0.5 * (v + y[i]!));
    let diff = 0;
    for (let i = 0; i < 9; i++) diff = Math.max(diff, Math.abs(nx[i]! - x[i]!));
    x = nx;
    if (diff < 1e-15) break;
  }
  return x;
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
  const rc = applyMat3Array(r, cp);
  return { r, t: [cq[0]! - rc[0], cq[1]! - rc[1], cq[2]! - rc[2]] };
}

/** Nearest rotation to the rows r1, r2 (Gram-Schmidt, third row r1 x r2). */
export function rotationFromRows(r1: Vec3, r2: Vec3): Mat3 {
  const n1 = Math.hypot(r1.x, r1.y, r1.z);
  const a = { x: r1.x / n1, y: r1.y / n1, z: r1.z / n1 };
  const d = a.x * r2.x + a.y * r2.y + a.z * r2.z;
  let b = { x: r2.x - d * a.x, y: r2.y - d * a.y, z: r2.z - d * a.z };
  const n2 = Math.hypot(b.x, b.y, b.z);
  b = { x: b.x / n2, y: b.y / n2, z: b.z / n2 };
  const c = { x: a.y * b.z - a.z * b.y, y: a.z * b.x - a.x * b.z, z: a.x * b.y - a.y * b.x };
  return [a.x, a.y, a.z, b.x, b.y, b.z, c.x, c.y, c.z];
}

/** Unit quaternion [x, y, z, w] of a rotation matrix. */
export function quaternionFromMat3(m: Mat3): [number, number, number, number] {
  const [m00, m01, m02, m10, m11, m12, m20, m21, m22] = m as [number, number, number, number, number, number, number, number, number];
  const tr = m00 + m11 + m22;
  if (tr > 0) {
    const s = 0.5 / Math.sqrt(tr + 1);
    return [(m21 - m12) * s, (m02 - m20) * s, (m10 - m01) * s, 0.25 / s];
  }
  if (m00 > m11 && m00 > m22) {
    const s = 2 * Math.sqrt(1 + m00 - m11 - m22);
    return [0.25 * s, (m01 + m10) / s, (m02 + m20) / s, (m21 - m12) / s];
  }
  if (m11 > m22) {
    const s = 2 * Math.sqrt(1 + m11 - m00 - m22);
    return [(m01 + m10) / s, 0.25 * s, (m12 + m21) / s, (m02 - m20) / s];
  }
  const s = 2 * Math.sqrt(1 + m22 - m00 - m11);
  return [(m02 + m20) / s, (m12 + m21) / s, 0.25 * s, (m10 - m01) / s];
}

/** Rotation matrix of a unit quaternion [x, y, z, w]. */
export function mat3FromQuaternion(q: readonly number[]): Mat3 {
  const [x, y, z, w] = q as [number, number, number, number];
  return [
    1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w),
    2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w),
    2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y),
  ];
}
