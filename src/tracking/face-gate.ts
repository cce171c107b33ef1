/**
 * Rejects detections that are not a usable face. MediaPipe's face landmarker can report a "face" on a
 * raised hand and tiny faces in the background; the try-on must ignore both.
 */
import type { Vec2 } from '../math/types.js';

export interface FaceGateOptions {
  /** Smallest face width as a fraction of the image's shorter side (default 0.12). */
  minFaceSize?: number;
  /** Largest share of the face box that a tracked hand may cover (default 0.5). */
  maxHandOverlap?: number;
}

export type FaceGateVerdict = { ok: true } | { ok: false; reason: 'too-small' | 'hand-overlap' | 'implausible-shape' };

export interface Box { minX: number; minY: number; maxX: number; maxY: number }

export function boundingBox(points: readonly Vec2[]): Box {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  for (const p of points) {
    if (p.x < minX) minX = p.x;
    if (p.y < minY) minY = p.y;
    if (p.x > maxX) maxX = p.x;
    if (p.y > maxY) maxY = p.y;
  }
  return { minX, minY, maxX, maxY };
}

function overlapShare(a: Box, b: Box): number {
  const w = Math.max(0, Math.min(a.maxX, b.maxX) - Math.max(a.minX, b.minX));
  const h = Math.max(0, Math.min(a.maxY, b.maxY) - Math.max(a.minY, b.minY));
  const area = (a.maxX - a.minX) * (a.maxY - a.minY);
  return area > 0 ? (w * h) / area : 0;
}

export function gateFace(
  landmarks: readonly Vec2[], image: { width: number; height: number }, hands: readonly (readonly Vec2[])[], options: FaceGateOptions = {},
): FaceGateVerdict {
  const box = boundingBox(landmarks.slice(0, 468));
  const width = box.maxX - box.minX;
  if (width < (options.minFaceSize ?? 0.12) * Math.min(image.width, image.height)) return { ok: false, reason: 'too-small' };
  for (const hand of hands) {
    if (overlapShare(box, boundingBox(hand)) > (options.maxHandOverlap ?? 0.5)) return { ok: false, reason: 'hand-overlap' };
  }
  // A real face is about as wide as it is tall (the mesh spans forehead to chin): reject slivers.
  const aspect = width / Math.max(1e-6, box.maxY - box.minY);
  if (aspect < 0.45 || aspect > 1.6) return { ok: false, reason: 'implausible-shape' };
  return { ok: true };
}
