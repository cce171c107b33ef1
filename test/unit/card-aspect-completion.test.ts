// aspectCompletions (src/calibration/card-detect.ts): an outline with three of the card's sides and the fourth
// on a printed edge inside the card is completed by moving that side to where the card's aspect puts it.
import { describe, expect, it } from '@jest/globals';
import { aspectCompletions, orderCorners, type CardQuad } from '../../src/calibration/card-detect.js';
import { ID1_CARD_MM, rectangleAspect } from '../../src/calibration/card-scale.js';
import { projectPoint } from '../../src/math/camera.js';
import type { Intrinsics, Vec2 } from '../../src/math/types.js';

const K: Intrinsics = { fx: 560, fy: 560, cx: 319.5, cy: 239.5, width: 640, height: 480 };
const id = (p: Vec2): Vec2 => p;

/** The card's corners (TL, TR, BR, BL) at depth z, turned `yawDeg` about the vertical and `pitchDeg` about x. */
function cardAt(z: number, yawDeg: number, pitchDeg: number, yCutMm = ID1_CARD_MM.height / 2): CardQuad {
  const w = ID1_CARD_MM.width / 2;
  const h = ID1_CARD_MM.height / 2;
  const ya = (yawDeg * Math.PI) / 180;
  const pa = (pitchDeg * Math.PI) / 180;
  const pts = [[-w, -h], [w, -h], [w, yCutMm], [-w, yCutMm]].map(([x, y]) => {
    // yaw about y, then pitch about x
    const x1 = x! * Math.cos(ya);
    const z1 = -x! * Math.sin(ya);
    const y2 = y! * Math.cos(pa) - z1 * Math.sin(pa);
    const z2 = y! * Math.sin(pa) + z1 * Math.cos(pa);
    return projectPoint(K, { x: x1 + 10, y: y2 - 60, z: z2 + z });
  });
  return orderCorners(pts);
}

const maxDist = (a: readonly Vec2[], b: readonly Vec2[]) => Math.max(...a.map((p, i) => Math.hypot(p.x - b[i]!.x, p.y - b[i]!.y)));

describe('aspectCompletions', () => {
  it('moves the side on a band edge 5 mm inside the card back onto the card edge', () => {
    for (const [z, yaw, pitch] of [[450, 0, 0], [520, 10, -8], [380, -12, 6]] as const) {
      const truth = cardAt(z, yaw, pitch);
      // The lower side on a band edge 5 mm above the card's lower edge.
      const inner = cardAt(z, yaw, pitch, ID1_CARD_MM.height / 2 - 5);
      expect(Math.abs(rectangleAspect(inner, K) / (ID1_CARD_MM.width / ID1_CARD_MM.height) - 1)).toBeGreaterThan(0.08);
      const moved = aspectCompletions(inner, id, K);
      const best = Math.min(...moved.map((q) => maxDist(q, truth)));
      // Moving the side parallel to itself in the image is exact for a fronto-parallel card and close
      // under 12 degrees of tilt (the refinement that follows searches 2.5 px around it).
      expect(best).toBeLessThan(1.5);
      for (const q of moved) expect(rectangleAspect(q, K) / (ID1_CARD_MM.width / ID1_CARD_MM.height)).toBeCloseTo(1, 3);
    }
  });

  it('gives nothing for an outline that is already card-shaped', () => {
    expect(aspectCompletions(cardAt(450, 5, 5), id, K)).toEqual([]);
  });
});
