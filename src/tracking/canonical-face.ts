/** MediaPipe's canonical face model, decoded once on first use, in millimetres (model frame: x to the subject's left, y up, z out of the face). */
import type { Vec3 } from '../math/types.js';
import { CANONICAL_FACE_B64, PROCRUSTES_BASIS } from './canonical-face-data.js';

/** Landmark ids used across the SDK (MediaPipe face mesh numbering). */
export const FACE = {
  noseBridge: 168,
  noseTip: 1,
  foreheadTop: 10,
  chin: 152,
  rightEyeOuter: 33,
  rightEyeInner: 133,
  leftEyeInner: 362,
  leftEyeOuter: 263,
  /** Face silhouette at the level of the ears (subject's right, left). */
  rightCheekContour: 234,
  leftCheekContour: 454,
  rightTemple: 127,
  leftTemple: 356,
  rightIrisCentre: 468,
  leftIrisCentre: 473,
  /** Iris boundary points: horizontal pair, vertical pair. */
  rightIris: [469, 471, 470, 472] as const,
  leftIris: [474, 476, 475, 477] as const,
} as const;

/**
 * The head's yaw in degrees under a camera-frame rotation of the canonical face (`FaceState.pose.rotation`,
 * row-major): 0 facing the camera; the sign follows the rotation about the camera's y axis (down in OpenCV).
 */
export function headYawDeg(rotation: ArrayLike<number>): number {
  // The face's forward axis (model +z, out of the face) in the camera frame is the rotation's third column;
  // facing the camera it is (0, 0, -1).
  return (Math.atan2(rotation[2]!, -rotation[8]!) * 180) / Math.PI;
}

/** Iris diameter of the canonical model, mm. */
export const CANONICAL_IRIS_MM = 12;
/** Horizontal visible iris diameter of adults, mm (mean, SD 0.5 mm). */
export const DEFAULT_IRIS_DIAMETER_MM = 11.7;
export const IRIS_DIAMETER_SD_MM = 0.5;

let decoded: Vec3[] | null = null;

function decodeBase64(b64: string): Uint8Array {
  if (typeof atob === 'function') {
    const bin = atob(b64);
    const out = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) out[i] = bin.charCodeAt(i);
    return out;
  }
  const table = 'ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/';
  const clean = b64.replace(/=+$/, '');
  const out = new Uint8Array(Math.floor((clean.length * 3) / 4));
  let bits = 0, acc = 0, o = 0;
  for (const ch of clean) {
    acc = (acc << 6) | table.indexOf(ch);
    bits += 6;
    if (bits >= 8) { bits -= 8; out[o++] = (acc >> bits) & 0xff; }
  }
  return out;
}

/** All 478 canonical vertices in mm. */
export function canonicalFace(): readonly Vec3[] {
  if (!decoded) {
    const bytes = decodeBase64(CANONICAL_FACE_B64);
    const view = new DataView(bytes.buffer, bytes.byteOffset, bytes.byteLength);
    decoded = [];
    for (let i = 0; i < bytes.byteLength / 6; i++) {
      decoded.push({ x: view.getInt16(i * 6, true) / 10, y: view.getInt16(i * 6 + 2, true) / 10, z: view.getInt16(i * 6 + 4, true) / 10 });
    }
  }
  return decoded;
}

/** Landmark ids and weights for the pose fit: MediaPipe's Procrustes basis (stable, rigid points). */
export const POSE_LANDMARKS: readonly number[] = PROCRUSTES_BASIS.map(([id]) => id);
export const POSE_WEIGHTS: readonly number[] = PROCRUSTES_BASIS.map(([, w]) => w);
