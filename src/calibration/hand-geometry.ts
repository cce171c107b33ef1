/**
 * Geometry tests on the 21 MediaPipe hand landmarks (any unit, any frame): plane fit, planarity and
 * openness. Pure functions, reused by the calibration solver and the capture flow (to tell the shopper to
 * open the hand before a frame is kept).
 *
 * Landmark order (MediaPipe): 0 wrist; thumb 1 CMC, 2 MCP, 3 IP, 4 tip; index 5 MCP, 6 PIP, 7 DIP, 8 tip;
 * middle 9-12; ring 13-16; pinky 17-20.
 */
import { crossArray, symmetricEigen } from '../math/linalg.js';
import type { V3, Vec3 } from '../math/types.js';
import { distance3 } from '../math/vec.js';

export const HAND_LANDMARKS = 21;
export const WRIST = 0;
/** Wrist and the five knuckles that stay rigid while the fingers flex. */
export const PALM_INDICES: readonly number[] = [0, 1, 5, 9, 13, 17];
/** MCP, PIP, DIP, TIP of index, middle, ring, pinky. */
export const FINGER_CHAINS: readonly (readonly [number, number, number, number])[] = [
  [5, 6, 7, 8],
  [9, 10, 11, 12],
  [13, 14, 15, 16],
  [17, 18, 19, 20],
];
export const THUMB_CHAIN: readonly number[] = [1, 2, 3, 4];

/** Planarity above this (RMS distance to the best plane over palm length) is "not flat". */
export const DEFAULT_PLANARITY_THRESHOLD = 0.2;
/** Openness below this (mean straightness of the four fingers, 1 = straight) is "not open". */
export const DEFAULT_OPENNESS_THRESHOLD = 0.78;

export interface PlaneFit {
  /** Centroid of the points. */
  centroid: V3;
  /** Unit normal (eigenvector of the smallest scatter eigenvalue). Sign: arbitrary but deterministic. */
  normal: V3;
  /** In-plane unit axes; (u, v, normal) is right-handed. */
  u: V3;
  v: V3;
  /** RMS distance of the points to the plane, in the points' unit. */
  rms: number;
}

function toArray(points: readonly Vec3[]): number[] {
  const out: number[] = [];
  for (const p of points) out.push(p.x, p.y, p.z);
  return out;
}

/** Least-squares plane through points (flat xyz array or Vec3s). */
export function fitPlane(points: readonly Vec3[] | ArrayLike<number>): PlaneFit {
  const a: ArrayLike<number> = Array.isArray(points) && typeof points[0] === 'object' ? toArray(points as Vec3[]) : (points as ArrayLike<number>);
  const n = Math.floor(a.length / 3);
  const c: V3 = [0, 0, 0];
  for (let i = 0; i < n; i++) for (let k = 0; k < 3; k++) c[k] += a[i * 3 + k]! / n;
  const s = new Array<number>(9).fill(0);
  for (let i = 0; i < n; i++)
    for (let p = 0; p < 3; p++)
      for (let q = 0; q < 3; q++) s[p * 3 + q]! += (a[i * 3 + p]! - c[p]) * (a[i * 3 + q]! - c[q]);
  const { values, vectors } = symmetricEigen(s, 3);
  const col = (j: number): V3 => [vectors[j]!, vectors[3 + j]!, vectors[6 + j]!];
  const normal = col(0);
  const v = col(1);
  const u = col(2);
  // Make (u, v, normal) right-handed.
  const cr = crossArray(u, v);
  if (cr[0]! * normal[0] + cr[1]! * normal[1] + cr[2]! * normal[2] < 0) {
    normal[0] = -normal[0];
    normal[1] = -normal[1];
    normal[2] = -normal[2];
  }
  return { centroid: c, normal, u, v, rms: Math.sqrt(Math.max(0, values[0]!) / Math.max(1, n)) };
}

/** Palm length: wrist to middle-finger MCP (about 95 mm on an adult hand). */
export function palmLength(points: readonly Vec3[]): number {
  return distance3(points[0]!, points[9]!);
}

/** RMS distance to the best-fit plane divided by palm length (0 = flat). An open adult hand: ~0.05-0.10. */
export function planarity(points: readonly Vec3[]): number {
  const size = palmLength(points);
  if (!(size > 0)) return Infinity;
  return fitPlane(points).rms / size;
}

/**
 * Finger extension: for each of the four fingers, MCP-to-tip distance over the summed phalanx lengths
 * (1 = straight, about 0.6 for a loose fist); returns the mean of the four.
 */
export function openness(points: readonly Vec3[]): number {
  let sum = 0;
  for (const chain of FINGER_CHAINS) {
    let len = 0;
    for (let k = 1; k < chain.length; k++) len += distance3(points[chain[k - 1]!]!, points[chain[k]!]!);
    sum += len > 0 ? distance3(points[chain[0]!]!, points[chain[chain.length - 1]!]!) / len : 0;
  }
  return sum / FINGER_CHAINS.length;
}

/** True when every coordinate of every point is a finite number and there are at least `count` points. */
export function allFinite(points: readonly { x: number; y: number; z?: number }[] | undefined, count = HAND_LANDMARKS): boolean {
  if (!points || points.length < count) return false;
  for (let i = 0; i < count; i++) {
    const p = points[i];
    if (!p || !Number.isFinite(p.x) || !Number.isFinite(p.y)) return false;
    if ('z' in p && p.z !== undefined && !Number.isFinite(p.z)) return false;
  }
  return true;
}
