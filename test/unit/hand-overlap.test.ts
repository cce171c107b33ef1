/** handOverlapsFace (src/tracking/hand/hand-overlap.ts): which hands must be put in front of the face. */
import { readFileSync } from 'node:fs';
import { convexHull, handOverlapsFace, hullDistance } from '../../src/tracking/hand/hand-overlap.js';
import type { Vec2 } from '../../src/math/types.js';
import { K_720, OPEN_HAND_MM, axisAngleMatrix, imageOf, placeHand } from '../synthetic/hand-synthetic.js';

const square: Vec2[] = [{ x: 0, y: 0 }, { x: 10, y: 0 }, { x: 10, y: 10 }, { x: 0, y: 10 }, { x: 5, y: 5 }, { x: 2, y: 7 }];

describe('convexHull and hullDistance', () => {
  it('the hull of a square with inner points is its four corners; distances signed', () => {
    const hull = convexHull(square);
    expect(hull).toHaveLength(4);
    expect(hullDistance(hull, { x: 5, y: 5 })).toBeCloseTo(-5, 9);
    expect(hullDistance(hull, { x: 9, y: 5 })).toBeCloseTo(-1, 9);
    expect(hullDistance(hull, { x: 13, y: 14 })).toBeCloseTo(5, 9);
    expect(hullDistance(hull, { x: -2, y: 5 })).toBeCloseTo(2, 9);
  });
});

describe('handOverlapsFace', () => {
  // A face: MediaPipe's landmarks of a recorded face (test/fixtures/face-landmarks-photos.json).
  const photos = JSON.parse(readFileSync(new URL('../fixtures/face-landmarks-photos.json', import.meta.url), 'utf8')) as { landmarks: number[][] }[];
  const face: Vec2[] = photos[0]!.landmarks.map(([x, y]) => ({ x: x!, y: y! }));
  let minX = Infinity, maxX = -Infinity, minY = Infinity, maxY = -Infinity;
  for (const p of face) { minX = Math.min(minX, p.x); maxX = Math.max(maxX, p.x); minY = Math.min(minY, p.y); maxY = Math.max(maxY, p.y); }
  const cx = (minX + maxX) / 2, cy = (minY + maxY) / 2, w = maxX - minX;
  /** A hand image whose palm centre sits at pixel (u, v), about `sizePx` tall. */
  const handAt = (u: number, v: number, sizePx: number): Vec2[] => {
    const z = (K_720.fx * 190) / sizePx;
    const pts = imageOf(K_720, placeHand(OPEN_HAND_MM, axisAngleMatrix(0, 0, 0), { x: 0, y: 0, z }));
    const mx = pts.reduce((s, p) => s + p.x, 0) / 21, my = pts.reduce((s, p) => s + p.y, 0) / 21;
    return pts.map((p) => ({ x: p.x - mx + u, y: p.y - my + v }));
  };

  it('reads a face', () => {
    expect(face.length).toBeGreaterThanOrEqual(468);
    expect(w).toBeGreaterThan(20);
  });
  it('a hand over the face covers it; beside the head it does not', () => {
    expect(handOverlapsFace(handAt(cx, cy, w), face)).toBe(true);
    // Fingers reaching over the cheek from the side.
    expect(handOverlapsFace(handAt(maxX + 0.3 * w, cy, w), face)).toBe(true);
    // Beside the head, a hand width away.
    expect(handOverlapsFace(handAt(maxX + 1.2 * w, cy, w), face)).toBe(false);
    // Within the margin: a gap smaller than it counts.
    const near = handAt(maxX + 0.75 * w, cy, w);
    const gap = Math.min(...near.map((p) => hullDistance(convexHull(face), p)));
    expect(gap).toBeGreaterThan(0);
    expect(handOverlapsFace(near, face, 0)).toBe(false);
    expect(handOverlapsFace(near, face, gap + 1)).toBe(true);
  });
  it('a hand near the camera over the whole face covers it', () => {
    expect(handOverlapsFace(handAt(cx, cy, 6 * w), face)).toBe(true);
  });
});
