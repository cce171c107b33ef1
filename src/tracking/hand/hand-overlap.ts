/**
 * Whether a hand covers the face in the image: what decides that a hand must be put in front of the face
 * (`HandOccluder.fit`'s `frontOf`). A hand beside the head (holding an earring, behind the ear) does not
 * cover it and keeps its own depth.
 *
 * Image-level and cheap: the face's outline is the convex hull of its landmarks; the hand covers it when
 * one of its landmarks or a point along one of its bones lies inside that hull (grown by `marginPx`), or
 * when the face's centre lies inside the hand's hull (a hand near the camera over the whole face).
 */
import type { Vec2 } from '../../math/types.js';
import { HAND_BONES } from './landmarks.js';

/** Convex hull (counter-clockwise in image coordinates, y down: clockwise on screen), Andrew's monotone chain. */
export function convexHull(points: readonly Vec2[]): Vec2[] {
  const p = [...points].sort((a, b) => a.x - b.x || a.y - b.y);
  if (p.length < 3) return p;
  const cross = (o: Vec2, a: Vec2, b: Vec2) => (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  const lower: Vec2[] = [];
  for (const q of p) {
    while (lower.length >= 2 && cross(lower[lower.length - 2]!, lower[lower.length - 1]!, q) <= 0) lower.pop();
    lower.push(q);
  }
  const upper: Vec2[] = [];
  for (let i = p.length - 1; i >= 0; i--) {
    const q = p[i]!;
    while (upper.length >= 2 && cross(upper[upper.length - 2]!, upper[upper.length - 1]!, q) <= 0) upper.pop();
    upper.push(q);
  }
  lower.pop();
  upper.pop();
  return lower.concat(upper);
}

/** Signed distance of a point from a convex hull (from `convexHull`): negative inside, px. */
export function hullDistance(hull: readonly Vec2[], q: Vec2): number {
  const n = hull.length;
  if (n === 0) return Infinity;
  let inside = n >= 3;
  let best = Infinity;
  for (let i = 0; i < n; i++) {
    const a = hull[i]!, b = hull[(i + 1) % n]!;
    const ex = b.x - a.x, ey = b.y - a.y;
    const len2 = ex * ex + ey * ey;
    const t = len2 > 0 ? Math.max(0, Math.min(1, ((q.x - a.x) * ex + (q.y - a.y) * ey) / len2)) : 0;
    best = Math.min(best, Math.hypot(q.x - a.x - t * ex, q.y - a.y - t * ey));
    // Counter-clockwise in the monotone chain's sense: inside is to the left of every edge.
    if (ex * (q.y - a.y) - ey * (q.x - a.x) < 0) inside = false;
  }
  return inside ? -best : best;
}

/**
 * Whether the hand (21 image landmarks) covers the face (its image landmarks, any number) in the image.
 * @param marginPx grows the face outline by this much (a finger's half width, say)
 */
export function handOverlapsFace(hand: readonly Vec2[], face: readonly Vec2[], marginPx = 0): boolean {
  if (hand.length < 21 || face.length < 3) return false;
  const faceHull = convexHull(face);
  const within = (q: Vec2) => hullDistance(faceHull, q) <= marginPx;
  for (const q of hand) if (within(q)) return true;
  for (const [a, b] of HAND_BONES) {
    for (const s of [0.25, 0.5, 0.75]) {
      if (within({ x: hand[a]!.x + s * (hand[b]!.x - hand[a]!.x), y: hand[a]!.y + s * (hand[b]!.y - hand[a]!.y) })) return true;
    }
  }
  let cx = 0, cy = 0;
  for (const q of face) { cx += q.x; cy += q.y; }
  return hullDistance(convexHull(hand), { x: cx / face.length, y: cy / face.length }) <= 0;
}
