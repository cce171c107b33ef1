// card-detect.ts helpers. aspectCompletions: an outline with three of the card's sides and the fourth
// on a printed edge inside the card is completed by moving that side to where the card's aspect puts it.
import { describe, expect, it } from '@jest/globals';
import { aspectCompletions, cardBeyondSide, marginTexture, moveSide, orderCorners, type CardQuad } from '../../src/calibration/card-detect.js';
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

describe('moveSide', () => {
  it('moves one side along its outward normal and keeps the other three lines', () => {
    const quad: CardQuad = [{ x: 100, y: 100 }, { x: 200, y: 100 }, { x: 200, y: 160 }, { x: 100, y: 160 }];
    // Side 2 runs from corner 2 to corner 3 (the lower side): outwards is down.
    expect(moveSide(quad, 2, 4)).toEqual([{ x: 100, y: 100 }, { x: 200, y: 100 }, { x: 200, y: 164 }, { x: 100, y: 164 }]);
    // Side 3 (the left side) inwards by 2.5 px.
    const left = moveSide(quad, 3, -2.5)!;
    expect(left[0]!.x).toBeCloseTo(102.5, 9);
    expect(left[3]!.x).toBeCloseTo(102.5, 9);
    expect(left[1]).toEqual(quad[1]);
    // A tilted quad: the moved side stays parallel, `delta` px from where it was.
    const tilted = cardAt(450, 10, -8);
    const moved = moveSide(tilted, 1, 3)!;
    const { x: ax, y: ay } = tilted[1]!;
    const dx = tilted[2]!.x - ax, dy = tilted[2]!.y - ay, l = Math.hypot(dx, dy);
    for (const p of [moved[1]!, moved[2]!]) expect(Math.abs(((p.x - ax) * dy - (p.y - ay) * dx) / l)).toBeCloseTo(3, 6);
  });
});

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

describe('marginTexture', () => {
  // A 120x90 image: a smooth card (grey 40) on hair-like texture (grey 10-70 at random per pixel).
  const W = 120;
  const H = 90;
  const data = new Float32Array(W * H);
  let seed = 99;
  const rnd = () => {
    seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0;
    return seed / 4294967296;
  };
  const card = { x0: 30, y0: 25, x1: 90, y1: 63 };
  for (let y = 0; y < H; y++)
    for (let x = 0; x < W; x++) {
      const inCard = x >= card.x0 && x <= card.x1 && y >= card.y0 && y <= card.y1;
      data[y * W + x] = inCard ? 40 : 10 + 60 * rnd();
    }
  const g = { data, width: W, height: H };
  const quad = (dx: number): Vec2[] => [
    { x: card.x0, y: card.y0 }, { x: card.x1 + dx, y: card.y0 }, { x: card.x1 + dx, y: card.y1 }, { x: card.x0, y: card.y1 },
  ];

  it('reads the card margins smooth and the surround textured', () => {
    for (const m of marginTexture(g, quad(0))) {
      expect(m.inside).toBeLessThan(0.5);
      expect(m.outside).toBeGreaterThan(3);
    }
  });

  it('reads the margin of a side moved out onto the texture as textured', () => {
    const m = marginTexture(g, quad(8));
    // Side 1 (the right one) now lies 8 px out in the texture: its inside band is texture too.
    expect(m[1]!.inside).toBeGreaterThan(3);
    expect(m[3]!.inside).toBeLessThan(0.5);
  });
});

describe('cardBeyondSide', () => {
  // RGB planes, 130x90: skin-coloured surround, a pale card (x 20-100, y 20-70) with a brown photo box
  // (x 30-55, y 28-62) printed on it.
  const W = 130;
  const H = 90;
  const plane = (skin: number, pale: number, box: number) => {
    const data = new Float32Array(W * H);
    for (let y = 0; y < H; y++)
      for (let x = 0; x < W; x++) {
        const inCard = x >= 20 && x <= 100 && y >= 20 && y <= 70;
        const inBox = x >= 30 && x <= 55 && y >= 28 && y <= 62;
        data[y * W + x] = inBox ? box : inCard ? pale : skin;
      }
    return { data, width: W, height: H };
  };
  const rgb = [plane(200, 233, 141), plane(150, 239, 127), plane(130, 228, 114)];
  const quad = (left: number): Vec2[] => [{ x: left, y: 20 }, { x: 100, y: 20 }, { x: 100, y: 70 }, { x: left, y: 70 }];

  it('finds the side past which the card goes on (an outline whose left side is the photo box edge)', () => {
    expect(cardBeyondSide(rgb, quad(30))).toBe(3);
  });

  it('finds none on the card outline itself', () => {
    expect(cardBeyondSide(rgb, quad(20))).toBeNull();
  });
});
