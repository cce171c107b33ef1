/** Rotations as row-major 3x3 arrays and axis-angle (Rodrigues) vectors. */
import type { Vec3 } from './types.js';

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

/** Rotation matrix from an axis-angle vector (Rodrigues' formula). */
export function rodrigues(w: Vec3): Mat3 {
  return rodriguesXYZ(w.x, w.y, w.z);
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
