/**
 * The watch's wrist skeleton (src/items/watch/skeleton.ts) on shapes drawn here: bars of several
 * thicknesses and angles, a cross, a ring, blobs with holes, an arm-like mask (a tapered forearm with a
 * hand: palm, four fingers, a thumb, and its 21 landmarks), seeded random blobs and noise.
 *
 * - The fast (worklist) Zhang-Suen equals the textbook algorithm written out below (whole image scanned
 *   every subiteration, A(P1) and B(P1) counted around P2..P9), pixel for pixel, also with keepSquares.
 * - The final skeleton (`skeletonize`) is one pixel wide: no 2 x 2 block of skeleton pixels, and the
 *   stricter "no redundant corner": no skeleton pixel with two perpendicular skeleton 4-neighbours is a
 *   simple point (its deletion would change nothing topologically), checked by counting components in its
 *   3 x 3 neighbourhood rather than with the module's table. It is 8-connected within each 8-connected
 *   component of the input, and keeps the topology: conventions foreground 8-connected, background
 *   4-connected, outside the image background; same number of foreground components and of holes (4-
 *   connected background components that do not reach the border).
 * - The walk, the try-on point and the cross-section on the arm and on bars of known width.
 */
import {
  awayFromHand, binarize, crossSectionWidth, handBaseEnd, pathTangent, pickTryOnPoint, removeStaircases, skeletonize, thinZhangSuen, walkSkeleton,
} from '../../src/items/watch/skeleton.js';
import type { RoiImage, TryOnPoint } from '../../src/items/watch/skeleton.js';
import type { SegmentationMask, Vec2 } from '../../src/plugin.js';
import { mulberry32 } from '../synthetic/random.js';

// ------------------------------------------------------------------------------------------ reference

/** Textbook Zhang-Suen: the whole image every subiteration, outside = background. */
function referenceZhangSuen(src: Uint8Array, w: number, h: number, keepSquares = false): Uint8Array {
  const img = Uint8Array.from(src, (v) => (v ? 1 : 0));
  const at = (x: number, y: number): number => (x >= 0 && y >= 0 && x < w && y < h ? img[y * w + x]! : 0);
  // An isolated 2 x 2 square with (x, y) its top-left pixel: all four set, the 12 pixels around it clear.
  const isolatedSquareTopLeft = (x: number, y: number): boolean => {
    for (let yy = y - 1; yy <= y + 2; yy++) {
      for (let xx = x - 1; xx <= x + 2; xx++) {
        const inside = xx >= x && xx <= x + 1 && yy >= y && yy <= y + 1;
        if (at(xx, yy) !== (inside ? 1 : 0)) return false;
      }
    }
    return true;
  };
  let changed = true;
  while (changed) {
    changed = false;
    for (const step of [1, 2]) {
      const del: number[] = [];
      for (let y = 0; y < h; y++) {
        for (let x = 0; x < w; x++) {
          if (!img[y * w + x]) continue;
          const P = [at(x, y - 1), at(x + 1, y - 1), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1), at(x - 1, y + 1), at(x - 1, y), at(x - 1, y - 1)];
          const [p2, , p4, , p6, , p8] = P as [number, number, number, number, number, number, number, number];
          const B = P.reduce((a, b) => a + b, 0);
          let A = 0;
          for (let k = 0; k < 8; k++) if (P[k] === 0 && P[(k + 1) % 8] === 1) A++;
          if (B < 2 || B > 6 || A !== 1) continue;
          if (step === 1 && (p2 * p4 * p6 !== 0 || p4 * p6 * p8 !== 0)) continue;
          if (step === 2 && (p2 * p4 * p8 !== 0 || p2 * p6 * p8 !== 0)) continue;
          if (keepSquares && isolatedSquareTopLeft(x, y)) continue;
          del.push(y * w + x);
        }
      }
      for (const p of del) img[p] = 0;
      if (del.length) changed = true;
    }
  }
  return img;
}

// ---------------------------------------------------------------------------------- topology helpers

/** Labels of the foreground's 8-connected (conn 8) or 4-connected (conn 4) components; 0 = background. */
function label(img: Uint8Array, w: number, h: number, conn: 4 | 8, value = 1): { labels: Int32Array; count: number } {
  const labels = new Int32Array(w * h);
  const nb = conn === 8 ? [[1, 0], [-1, 0], [0, 1], [0, -1], [1, 1], [1, -1], [-1, 1], [-1, -1]] : [[1, 0], [-1, 0], [0, 1], [0, -1]];
  let count = 0;
  for (let p = 0; p < w * h; p++) {
    if ((img[p] ? 1 : 0) !== value || labels[p]) continue;
    labels[p] = ++count;
    const stack = [p];
    while (stack.length) {
      const q = stack.pop()!;
      const x = q % w, y = (q - x) / w;
      for (const [dx, dy] of nb) {
        const xx = x + dx!, yy = y + dy!;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        const r = yy * w + xx;
        if ((img[r] ? 1 : 0) === value && !labels[r]) {
          labels[r] = count;
          stack.push(r);
        }
      }
    }
  }
  return { labels, count };
}

/** Holes: 4-connected background components of the image padded by one background pixel, less the outside. */
function holes(img: Uint8Array, w: number, h: number): number {
  const pw = w + 2, ph = h + 2, pad = new Uint8Array(pw * ph);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) pad[(y + 1) * pw + x + 1] = img[y * w + x] ? 1 : 0;
  return label(pad, pw, ph, 4, 0).count - 1;
}

/** Simple point by definition: one 8-component of foreground among the 8 neighbours, and one 4-component
 * of background among them that is 4-adjacent to the centre. */
function isSimple(img: Uint8Array, w: number, h: number, x: number, y: number): boolean {
  const at = (xx: number, yy: number): number => (xx >= 0 && yy >= 0 && xx < w && yy < h && img[yy * w + xx] ? 1 : 0);
  const win = new Uint8Array(9);
  for (let j = 0; j < 3; j++) for (let i = 0; i < 3; i++) win[j * 3 + i] = at(x + i - 1, y + j - 1);
  win[4] = 0;
  const fg = label(win, 3, 3, 8, 1);
  const fgCount = fg.count;
  // Background of the window without the centre, 4-connected; count those touching a 4-neighbour.
  const bgWin = Uint8Array.from(win);
  bgWin[4] = 1; // the centre is excluded from the background components
  const bg = label(bgWin, 3, 3, 4, 0);
  const touching = new Set([1, 3, 5, 7].filter((k) => !win[k]).map((k) => bg.labels[k]));
  return fgCount === 1 && touching.size === 1;
}

interface Shape { name: string; w: number; h: number; data: Uint8Array }

function draw(name: string, w: number, h: number, inside: (x: number, y: number) => boolean): Shape {
  const data = new Uint8Array(w * h);
  for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) data[y * w + x] = inside(x, y) ? 1 : 0;
  return { name, w, h, data };
}

/** Distance from (x, y) to segment (ax, ay)-(bx, by). */
function segDist(x: number, y: number, ax: number, ay: number, bx: number, by: number): number {
  const vx = bx - ax, vy = by - ay;
  const t = Math.max(0, Math.min(1, ((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy || 1)));
  return Math.hypot(x - ax - t * vx, y - ay - t * vy);
}

/**
 * A bar of `thickness` px (pixel centres within thickness / 2 of the centre line) at `deg` through
 * `barCentre(w, h, thickness)`: on a pixel centre for odd thicknesses, between two for even ones, so that
 * an axis-aligned bar is exactly `thickness` pixels across.
 */
function barCentre(w: number, h: number, thickness: number): Vec2 {
  const o = thickness % 2 === 1 ? 0 : -0.5;
  return { x: Math.floor(w / 2) + o, y: Math.floor(h / 2) + o };
}

function bar(w: number, h: number, deg: number, thickness: number, length: number): Shape {
  const c = Math.cos((deg * Math.PI) / 180), s = Math.sin((deg * Math.PI) / 180);
  const { x: cx, y: cy } = barCentre(w, h, thickness);
  return draw(`bar ${deg} deg ${thickness} px`, w, h, (x, y) => {
    const along = (x - cx) * c + (y - cy) * s, across = -(x - cx) * s + (y - cy) * c;
    return Math.abs(along) <= length / 2 && Math.abs(across) <= thickness / 2;
  });
}

function shapes(): Shape[] {
  const out: Shape[] = [];
  for (const t of [1, 2, 3, 5, 8, 13]) {
    out.push(bar(64, 64, 0, t, 44), bar(64, 64, 90, t, 44), bar(72, 72, 45, t, 50), bar(72, 72, -30, t, 50), bar(72, 72, 63, t, 50));
  }
  out.push(draw('cross', 80, 80, (x, y) => (Math.abs(x - 40) <= 5 && y > 8 && y < 72) || (Math.abs(y - 40) <= 4 && x > 5 && x < 75)));
  out.push(draw('diagonal cross', 80, 80, (x, y) => segDist(x, y, 8, 8, 72, 72) <= 4.5 || segDist(x, y, 8, 72, 72, 8) <= 4.5));
  out.push(draw('ring', 80, 80, (x, y) => { const r = Math.hypot(x - 39.5, y - 40); return r >= 18 && r <= 30; }));
  out.push(draw('thin ring', 60, 60, (x, y) => { const r = Math.hypot(x - 30, y - 30); return r >= 20 && r <= 22.5; }));
  out.push(draw('blob with 2 holes', 96, 80, (x, y) => ((x - 48) / 42) ** 2 + ((y - 40) / 34) ** 2 <= 1 && Math.hypot(x - 30, y - 40) > 9 && Math.hypot(x - 64, y - 36) > 7));
  out.push(draw('blob with 3 holes', 90, 90, (x, y) => Math.hypot(x - 45, y - 45) <= 40 && Math.hypot(x - 30, y - 30) > 6 && Math.hypot(x - 60, y - 32) > 6 && Math.hypot(x - 45, y - 62) > 8));
  out.push(draw('filled square', 40, 40, (x, y) => x >= 5 && x < 35 && y >= 8 && y < 32));
  out.push(draw('2x2 squares and pixels', 20, 12, (x, y) => (x >= 2 && x <= 3 && y >= 2 && y <= 3) || (x >= 8 && x <= 9 && y >= 5 && y <= 6) || (x === 14 && y === 3) || (x === 16 && y === 8)));
  out.push(draw('touching the border', 40, 30, (x, y) => x < 20 || y < 6));
  return out;
}

/** Seeded random blobs: a union of ellipses less a few discs (holes, bites); and thresholded noise. */
function randomBlob(seed: number, w = 96, h = 96): Shape {
  const r = mulberry32(seed);
  const ellipses = Array.from({ length: 2 + Math.floor(r() * 6) }, () => ({ x: r() * w, y: r() * h, a: 4 + r() * 30, b: 3 + r() * 20, t: r() * Math.PI }));
  const discs = Array.from({ length: Math.floor(r() * 5) }, () => ({ x: r() * w, y: r() * h, r: 2 + r() * 8 }));
  return draw(`random blob ${seed}`, w, h, (x, y) => {
    const inE = ellipses.some((e) => {
      const c = Math.cos(e.t), s = Math.sin(e.t), dx = x - e.x, dy = y - e.y;
      return ((dx * c + dy * s) / e.a) ** 2 + ((-dx * s + dy * c) / e.b) ** 2 <= 1;
    });
    return inE && !discs.some((d) => Math.hypot(x - d.x, y - d.y) < d.r);
  });
}

function randomNoise(seed: number, w = 40, h = 40, density = 0.5): Shape {
  const r = mulberry32(seed);
  const data = Uint8Array.from({ length: w * h }, () => (r() < density ? 1 : 0));
  return { name: `noise ${seed} (${density})`, w, h, data };
}

function checkSkeleton(sh: Shape): string[] {
  const { w, h, data } = sh;
  const skel = skeletonize(Uint8Array.from(data), w, h);
  const problems: string[] = [];
  for (let p = 0; p < w * h; p++) if (skel[p] && !data[p]) problems.push(`pixel ${p} not in the input`);
  // One pixel wide: no 2 x 2 block, except where none of its four pixels is simple (a four-way junction
  // whose every pixel carries its own diagonal branch: deleting any one cuts that branch off).
  for (let y = 0; y + 1 < h; y++) {
    for (let x = 0; x + 1 < w; x++) {
      const o = y * w + x;
      if (!(skel[o] && skel[o + 1] && skel[o + w] && skel[o + w + 1])) continue;
      if ([[x, y], [x + 1, y], [x, y + 1], [x + 1, y + 1]].some(([i, j]) => isSimple(skel, w, h, i!, j!))) problems.push(`2x2 block at ${x},${y}`);
    }
  }
  for (let y = 0; y < h; y++) {
    for (let x = 0; x < w; x++) {
      if (!skel[y * w + x]) continue;
      const at = (xx: number, yy: number): boolean => xx >= 0 && yy >= 0 && xx < w && yy < h && skel[yy * w + xx] === 1;
      const n = at(x, y - 1), e = at(x + 1, y), s = at(x, y + 1), ww = at(x - 1, y);
      if (((n && e) || (e && s) || (s && ww) || (ww && n)) && isSimple(skel, w, h, x, y)) problems.push(`redundant corner at ${x},${y}`);
    }
  }
  // Topology.
  const inL = label(data, w, h, 8), skL = label(skel, w, h, 8);
  if (inL.count !== skL.count) problems.push(`components ${inL.count} -> ${skL.count}`);
  const perInput = new Map<number, Set<number>>();
  for (let p = 0; p < w * h; p++) {
    if (!skel[p]) continue;
    const k = inL.labels[p]!;
    if (!perInput.has(k)) perInput.set(k, new Set());
    perInput.get(k)!.add(skL.labels[p]!);
  }
  for (let k = 1; k <= inL.count; k++) if ((perInput.get(k)?.size ?? 0) !== 1) problems.push(`input component ${k} has ${perInput.get(k)?.size ?? 0} skeleton pieces`);
  const hIn = holes(data, w, h), hSk = holes(skel, w, h);
  if (hIn !== hSk) problems.push(`holes ${hIn} -> ${hSk}`);
  return problems;
}

// --------------------------------------------------------------------------------------------- tests

describe('Zhang-Suen equals the textbook algorithm', () => {
  const all = [...shapes(), ...Array.from({ length: 40 }, (_, k) => randomBlob(1000 + k)), ...Array.from({ length: 20 }, (_, k) => randomNoise(77 + k, 40, 40, 0.3 + 0.02 * k))];
  it.each(all.map((s) => [s.name, s] as const))('%s', (_name, sh) => {
    for (const keepSquares of [false, true]) {
      const fast = thinZhangSuen(Uint8Array.from(sh.data), sh.w, sh.h, { keepSquares });
      const ref = referenceZhangSuen(sh.data, sh.w, sh.h, keepSquares);
      expect(Array.from(fast).join('')).toBe(Array.from(ref).join(''));
    }
  });

  it('the same array comes back, binary (any non-zero input counts as foreground)', () => {
    const sh = bar(30, 30, 0, 5, 20);
    const bin = Uint8Array.from(sh.data, (v) => v * 200);
    const out = thinZhangSuen(bin, sh.w, sh.h);
    expect(out).toBe(bin);
    expect(Array.from(out).join('')).toBe(Array.from(referenceZhangSuen(sh.data, sh.w, sh.h)).join(''));
  });

  it('classic Zhang-Suen leaves staircases on some slopes and deletes isolated 2x2 squares (why the post-pass and keepSquares)', () => {
    let redundant = 0;
    for (const diag of [bar(72, 72, 30, 3, 50), bar(72, 72, 63, 8, 50), bar(72, 72, 20, 5, 50)]) {
      const raw = thinZhangSuen(Uint8Array.from(diag.data), diag.w, diag.h);
      for (let y = 1; y + 1 < diag.h; y++) {
        for (let x = 1; x + 1 < diag.w; x++) {
          const at = (xx: number, yy: number): number => raw[yy * diag.w + xx]!;
          if (at(x, y) && ((at(x, y - 1) && at(x + 1, y)) || (at(x + 1, y) && at(x, y + 1)) || (at(x, y + 1) && at(x - 1, y)) || (at(x - 1, y) && at(x, y - 1))) && isSimple(raw, diag.w, diag.h, x, y)) redundant++;
        }
      }
      expect(checkSkeleton(diag)).toEqual([]);
    }
    expect(redundant).toBeGreaterThan(10);
    const sq = draw('square', 6, 6, (x, y) => x >= 2 && x <= 3 && y >= 2 && y <= 3);
    expect(thinZhangSuen(Uint8Array.from(sq.data), 6, 6).some((v) => v)).toBe(false);
    expect(thinZhangSuen(Uint8Array.from(sq.data), 6, 6, { keepSquares: true }).reduce((a, b) => a + b, 0)).toBe(1);
  });
});

describe('the final skeleton: one pixel wide, 8-connected, same topology', () => {
  const all = [...shapes(), ...Array.from({ length: 60 }, (_, k) => randomBlob(2000 + k)), ...Array.from({ length: 30 }, (_, k) => randomNoise(500 + k, 40, 40, 0.25 + 0.02 * k))];
  it.each(all.map((s) => [s.name, s] as const))('%s', (_name, sh) => {
    expect(checkSkeleton(sh)).toEqual([]);
  });

  it('a ring stays one closed loop and a blob with 2 holes keeps 2', () => {
    const ring = shapes().find((s) => s.name === 'ring')!;
    const sk = skeletonize(Uint8Array.from(ring.data), ring.w, ring.h);
    expect(holes(sk, ring.w, ring.h)).toBe(1);
    // A closed loop: every pixel has exactly two skeleton 8-neighbours.
    for (let p = 0; p < sk.length; p++) {
      if (!sk[p]) continue;
      const x = p % ring.w, y = (p - x) / ring.w;
      let n = 0;
      for (let dy = -1; dy <= 1; dy++) for (let dx = -1; dx <= 1; dx++) if ((dx || dy) && sk[(y + dy) * ring.w + x + dx]) n++;
      expect(n).toBe(2);
    }
    const blob = shapes().find((s) => s.name === 'blob with 2 holes')!;
    expect(holes(skeletonize(Uint8Array.from(blob.data), blob.w, blob.h), blob.w, blob.h)).toBe(2);
  });

  it('the diagonal cross keeps its four-way junction as the one irreducible 2x2 block', () => {
    const x = shapes().find((s) => s.name === 'diagonal cross')!;
    const sk = skeletonize(Uint8Array.from(x.data), x.w, x.h);
    const blocks: Vec2[] = [];
    for (let y = 0; y + 1 < x.h; y++) for (let i = 0; i + 1 < x.w; i++) {
      const o = y * x.w + i;
      if (sk[o] && sk[o + 1] && sk[o + x.w] && sk[o + x.w + 1]) blocks.push({ x: i + 0.5, y: y + 0.5 });
    }
    // One block, at the crossing (40, 40), and it is irreducible (checkSkeleton passes on this shape).
    expect(blocks).toHaveLength(1);
    expect(Math.hypot(blocks[0]!.x - 40, blocks[0]!.y - 40)).toBeLessThan(1.5);
  });

  it('a horizontal bar thins to its centre line', () => {
    const sh = draw('bar', 40, 20, (x, y) => x >= 5 && x < 35 && y >= 7 && y <= 11);
    const sk = skeletonize(Uint8Array.from(sh.data), sh.w, sh.h);
    const rows = new Set<number>();
    for (let p = 0; p < sk.length; p++) if (sk[p]) rows.add(Math.floor(p / sh.w));
    expect([...rows]).toEqual([9]);
  });

  it('removeStaircases alone keeps end points and never disconnects', () => {
    // An L corner and a 4-connected staircase.
    const sh = draw('stairs', 12, 12, (x, y) => (y === 1 && x >= 1 && x <= 6) || (x === 6 && y >= 1 && y <= 6) || (y === 9 && x === 2) || (y === 9 && x === 3) || (y === 10 && x === 3) || (y === 10 && x === 4));
    const before = label(sh.data, 12, 12, 8).count;
    const out = removeStaircases(Uint8Array.from(sh.data), 12, 12);
    expect(out[6 + 12]).toBe(0); // the L's corner went
    expect(out[1 + 12]).toBe(1); // its ends stayed
    expect(out[6 + 6 * 12]).toBe(1);
    expect(label(out, 12, 12, 8).count).toBe(before);
  });
});

// --------------------------------------------------------------------------------------------- arm

interface Arm { mask: SegmentationMask; landmarks: Vec2[]; wrist: Vec2; dir: Vec2; radiusAt: (t: number) => number }

/**
 * A forearm tapering from 30 px (half-width, 150 px back) to 22 px at the wrist, a palm, four fingers
 * and a thumb, pointing along `deg` from the wrist; confidence 255 inside with a 1 px linear edge (128
 * at the outline). Landmarks in MediaPipe's order (0 wrist, 1-4 thumb, 5-8 index ... 17-20 little).
 */
function arm(deg: number, mw = 480, mh = 400, wrist: Vec2 = { x: 240, y: 200 }): Arm {
  const d = { x: Math.cos((deg * Math.PI) / 180), y: Math.sin((deg * Math.PI) / 180) }, n = { x: -d.y, y: d.x };
  const at = (t: number, s: number): Vec2 => ({ x: wrist.x + t * d.x + s * n.x, y: wrist.y + t * d.y + s * n.y });
  const rw = 22, re = 30, L = 150;
  const radiusAt = (t: number): number => (t >= 0 ? rw : rw + (re - rw) * Math.min(1, -t / L));
  const rot = (v: Vec2, a: number): Vec2 => ({ x: v.x * Math.cos(a) - v.y * Math.sin(a), y: v.x * Math.sin(a) + v.y * Math.cos(a) });
  const fingers = [-24, -8, 8, 24].map((o, k) => {
    const base = at(66, o), dirF = rot(d, ((k - 1.5) * 6 * Math.PI) / 180);
    return { base, dir: dirF, len: 44, half: 6 };
  });
  const thumbDir = rot(d, (55 * Math.PI) / 180);
  const thumb = { base: at(18, 24), dir: thumbDir, len: 46, half: 7.5 };
  const parts = [...fingers, thumb].map((f) => ({ ...f, ex: f.base.x + f.dir.x * f.len, ey: f.base.y + f.dir.y * f.len }));
  const inside = (x: number, y: number): number => {
    const t = (x - wrist.x) * d.x + (y - wrist.y) * d.y, s = (x - wrist.x) * n.x + (y - wrist.y) * n.y;
    let best = -Infinity;
    if (t <= 12) best = Math.max(best, radiusAt(t) - Math.abs(s)); // the forearm runs off the ROI
    // Palm: ellipse centred 38 px out, semi-axes 40 (along) and 33 (across).
    const pt = (t - 38) / 40, ps = s / 33;
    best = Math.max(best, (1 - Math.hypot(pt, ps)) * 33);
    if (t < 0 || t > 130 || Math.abs(s) > 90) return best; // nothing of the fingers or thumb out there
    for (const f of parts) best = Math.max(best, f.half - segDist(x, y, f.base.x, f.base.y, f.ex, f.ey));
    return best;
  };
  const data = new Uint8Array(mw * mh);
  for (let y = 0; y < mh; y++) for (let x = 0; x < mw; x++) data[y * mw + x] = Math.round(255 * Math.max(0, Math.min(1, 0.5 + inside(x, y))));
  const landmarks: Vec2[] = [{ ...wrist }];
  for (const f of [thumb, ...fingers]) {
    const fracs = f === thumb ? [0, 0.3, 0.65, 0.98] : [0.02, 0.35, 0.65, 0.98];
    const pts = fracs.map((q) => ({ x: f.base.x + f.dir.x * f.len * q, y: f.base.y + f.dir.y * f.len * q }));
    if (f === thumb) pts[0] = at(14, 16); // thumb CMC, close to the wrist
    landmarks.push(...pts);
  }
  return { mask: { width: mw, height: mh, data }, landmarks, wrist, dir: d, radiusAt };
}

function armSkeleton(a: Arm): RoiImage {
  const roi = binarize(a.mask, { x: a.wrist.x - 128, y: a.wrist.y - 128, width: 256, height: 256 });
  skeletonize(roi.data, roi.width, roi.height);
  return roi;
}

const angleDeg = (u: Vec2, v: Vec2): number => (Math.acos(Math.max(-1, Math.min(1, (u.x * v.x + u.y * v.y) / Math.hypot(u.x, u.y) / Math.hypot(v.x, v.y)))) * 180) / Math.PI;

describe('the walk, the try-on point and the wrist width on an arm', () => {
  it.each([0, 35, 150, -70, 200])('arm at %d degrees', (deg) => {
    const a = arm(deg);
    expect(a.landmarks).toHaveLength(21);
    const skel = armSkeleton(a);
    const walk = walkSkeleton(skel, a.wrist, { searchRadius: 15 });
    expect(walk).not.toBeNull();
    expect(Math.hypot(walk!.start.x - a.wrist.x, walk!.start.y - a.wrist.y)).toBeLessThan(6);
    const t = (p: Vec2): number => (p.x - a.wrist.x) * a.dir.x + (p.y - a.wrist.y) * a.dir.y;
    const s = (p: Vec2): number => -(p.x - a.wrist.x) * a.dir.y + (p.y - a.wrist.y) * a.dir.x;
    // Some path reaches the forearm side, 100+ px back towards the elbow (the ROI's edge is 128 px away).
    expect(walk!.paths.some((p) => t(p[p.length - 1]!) < -100)).toBe(true);
    // And some go into the hand (fingers, thumb).
    expect(walk!.paths.some((p) => t(p[p.length - 1]!) > 60)).toBe(true);
    for (const path of walk!.paths) {
      for (let k = 1; k < path.length; k++) expect(Math.max(Math.abs(path[k]!.x - path[k - 1]!.x), Math.abs(path[k]!.y - path[k - 1]!.y))).toBe(1);
    }

    const pick = pickTryOnPoint(walk!.paths, a.landmarks, { minDistance: 30 });
    expect(pick).not.toBeNull();
    const p = pick!.point;
    expect(pick!.distanceAlong).toBeGreaterThanOrEqual(30);
    expect(t(p)).toBeLessThan(-25); // on the forearm, behind the wrist
    expect(t(p)).toBeGreaterThan(-40);
    expect(Math.abs(s(p))).toBeLessThan(2.5); // on its centre line
    expect(awayFromHand(p, a.landmarks)).toBe(true);
    expect(angleDeg(pick!.tangent, { x: -a.dir.x, y: -a.dir.y })).toBeLessThan(3);
    expect(Math.hypot(pick!.tangent.x, pick!.tangent.y)).toBeCloseTo(1, 9);

    // The wrist width there, from the confidence mask (sub-pixel) and from the 0/1 ROI.
    const truth = 2 * a.radiusAt(t(p));
    const cs = crossSectionWidth(a.mask, p, pick!.tangent)!;
    expect(Math.abs(cs.width - truth)).toBeLessThan(1);
    const bin = binarize(a.mask, { x: a.wrist.x - 128, y: a.wrist.y - 128, width: 256, height: 256 });
    const csBin = crossSectionWidth(bin, p, pick!.tangent, { threshold: 0.5 })!;
    expect(Math.abs(csBin.width - truth)).toBeLessThan(1);
    expect(Math.abs(s(cs.center))).toBeLessThan(1);
    expect(Math.hypot(cs.b.x - cs.a.x, cs.b.y - cs.a.y)).toBeCloseTo(cs.width, 9);
  });

  it('only the forearm qualifies on the arm; a custom score can choose between candidates', () => {
    const a = arm(0);
    const walk = walkSkeleton(armSkeleton(a), a.wrist, { searchRadius: 15 })!;
    const seen: TryOnPoint[] = [];
    pickTryOnPoint(walk.paths, a.landmarks, { minDistance: 30, score: (c) => { seen.push(c); return 0; } });
    expect(seen).toHaveLength(1); // the fingers' and the thumb's paths have no point away from the hand
    expect(seen[0]!.point.x).toBeLessThan(a.wrist.x - 25);
    // The hand's part of each path alone: nothing qualifies.
    const fingerPaths = walk.paths.filter((p) => p[p.length - 1]!.x > a.wrist.x + 60).map((p) => p.filter((q) => q.x > a.wrist.x + 40));
    expect(fingerPaths.length).toBeGreaterThanOrEqual(4);
    expect(pickTryOnPoint(fingerPaths, a.landmarks, { minDistance: 5 })).toBeNull();
    // Two straight paths from the wrist: back along the arm and sideways, away from the thumb's side.
    const w = a.wrist;
    const back = Array.from({ length: 60 }, (_, k) => ({ x: w.x - k, y: w.y }));
    const side = Array.from({ length: 60 }, (_, k) => ({ x: w.x, y: w.y - k }));
    const dflt = pickTryOnPoint([side, back], a.landmarks, { minDistance: 30 })!;
    expect(dflt.path).toBe(back);
    expect(dflt.index).toBe(30);
    expect(dflt.tangent.x).toBeCloseTo(-1, 9);
    const custom = pickTryOnPoint([side, back], a.landmarks, { minDistance: 30, score: (c) => -c.tangent.y })!;
    expect(custom.path).toBe(side);
    expect(custom.tangent.y).toBeCloseTo(-1, 9);
    expect(awayFromHand(custom.point, a.landmarks)).toBe(true);
  });

  it('minBranchLength drops short spurs, maxSteps bounds the walk', () => {
    const a = arm(35);
    const skel = armSkeleton(a);
    const all = walkSkeleton(skel, a.wrist)!;
    const pruned = walkSkeleton(skel, a.wrist, { minBranchLength: 8 })!;
    expect(pruned.paths.length).toBeLessThanOrEqual(all.paths.length);
    expect(pruned.paths[0]).toEqual(all.paths[0]);
    // Every kept path but the first has 8+ pixels on no earlier path; the forearm is still reached.
    const seen = new Set(pruned.paths[0]!.map((q) => `${q.x},${q.y}`));
    for (const path of pruned.paths.slice(1)) {
      expect(path.filter((q) => !seen.has(`${q.x},${q.y}`)).length).toBeGreaterThanOrEqual(8);
      for (const q of path) seen.add(`${q.x},${q.y}`);
    }
    const t = (q: Vec2): number => (q.x - a.wrist.x) * a.dir.x + (q.y - a.wrist.y) * a.dir.y;
    expect(pruned.paths.some((p) => t(p[p.length - 1]!) < -100)).toBe(true);
    const huge = walkSkeleton(skel, a.wrist, { minBranchLength: 10000 })!;
    expect(huge.paths).toHaveLength(1);
    const short = walkSkeleton(skel, a.wrist, { maxSteps: 20 })!;
    for (const p of short.paths) expect(p.length).toBeLessThanOrEqual(21);
  });
});

describe('cross-section of bars of known thickness', () => {
  it.each([0, 90, 45, 30, 120, -17])('bar at %d degrees', (deg) => {
    for (const th of [3, 6, 9, 15, 24, 41]) {
      const sh = bar(120, 120, deg, th, 90);
      const c = barCentre(120, 120, th);
      const rad = (deg * Math.PI) / 180;
      const tangent = { x: Math.cos(rad), y: Math.sin(rad) };
      const grid: RoiImage = { data: sh.data, width: sh.w, height: sh.h, x: 10, y: 20 }; // origin shifted
      const atOrigin = { x: c.x + 10, y: c.y + 20 };
      const r = crossSectionWidth(grid, atOrigin, tangent, { threshold: 0.5 });
      expect(r).not.toBeNull();
      expect(Math.abs(r!.width - th)).toBeLessThanOrEqual(1);
      const mask: SegmentationMask = { width: sh.w, height: sh.h, data: Uint8Array.from(sh.data, (v) => v * 255) };
      expect(Math.abs(crossSectionWidth(mask, c, tangent)!.width - th)).toBeLessThanOrEqual(1);
      // With the skeleton's own tangent at the bar's middle.
      if (th >= 3) {
        const skel: RoiImage = { data: skeletonize(Uint8Array.from(sh.data), sh.w, sh.h), width: sh.w, height: sh.h, x: 0, y: 0 };
        const walk = walkSkeleton(skel, c, { searchRadius: 3 })!;
        const path = walk.paths[0]!;
        const mid = path.reduce((bi, q, k) => (Math.hypot(q.x - c.x, q.y - c.y) < Math.hypot(path[bi]!.x - c.x, path[bi]!.y - c.y) ? k : bi), 0);
        const tan = pathTangent(path, mid, 12);
        const r2 = crossSectionWidth(mask, path[mid]!, tan)!;
        expect(Math.abs(r2.width - th)).toBeLessThanOrEqual(1);
      }
    }
  });

  it('null outside the mask or with a zero tangent; bounded by maxHalfWidth', () => {
    const sh = bar(40, 40, 0, 6, 30);
    const g: RoiImage = { data: sh.data, width: 40, height: 40, x: 0, y: 0 };
    expect(crossSectionWidth(g, { x: 2, y: 2 }, { x: 1, y: 0 }, { threshold: 0.5 })).toBeNull();
    expect(crossSectionWidth(g, { x: 19.5, y: 19.5 }, { x: 0, y: 0 }, { threshold: 0.5 })).toBeNull();
    expect(crossSectionWidth(g, { x: 19.5, y: 19.5 }, { x: 1, y: 0 }, { threshold: 0.5, maxHalfWidth: 2 })).toBeNull();
    expect(crossSectionWidth(g, { x: 19.5, y: 19.5 }, { x: 1, y: 0 }, { threshold: 0.5 })!.width).toBeCloseTo(6, 6);
  });
});

describe('where the hand\'s base ends along the arm', () => {
  /** A vertical silhouette, centred on x = 50, `widthAt(y)` px wide on row y; the path runs down its middle from y0. */
  const silhouette = (widthAt: (y: number) => number, y0 = 0) => {
    const w = 100, h = 160;
    const data = new Uint8Array(w * h);
    for (let y = 0; y < h; y++) {
      const half = widthAt(y) / 2;
      for (let x = 0; x < w; x++) if (Math.abs(x + 0.5 - 50) <= half) data[y * w + x] = 1;
    }
    const path: Vec2[] = [];
    for (let y = y0; y < h; y++) path.push({ x: 49.5, y });
    return { grid: { data, width: w, height: h, x: 0, y: 0 } as RoiImage, path };
  };

  it('the heel of the hand (70 px) narrowing to a 40 px wrist over rows 20-50: ends where the width is within 10 % of the narrowest', () => {
    const { grid, path } = silhouette((y) => (y < 20 ? 70 : y < 50 ? 70 - (y - 20) : 40 + (y - 50) * 0.05));
    const end = handBaseEnd(grid, path, 0, { searchLength: 100 });
    // 1.1 x 40 = 44 px: row 46, give or take a pixel of the mask's rounding and the median of five.
    expect(Math.abs(path[end]!.y - 46)).toBeLessThanOrEqual(2);
    // Can fail: a stricter ratio goes further up the arm.
    expect(path[handBaseEnd(grid, path, 0, { searchLength: 100, ratio: 1.02 })]!.y).toBeGreaterThan(48);
  });

  it('a forearm already narrow at the start (a bar, or one that widens towards the elbow) ends at once', () => {
    expect(handBaseEnd(silhouette(() => 40).grid, silhouette(() => 40).path, 3, { searchLength: 100 })).toBe(3);
    const widening = silhouette((y) => 40 + 0.2 * y);
    expect(handBaseEnd(widening.grid, widening.path, 0, { searchLength: 100 })).toBe(0);
  });

  it('one narrow row (a gap in the mask) does not end the base; the search stops at searchLength', () => {
    const { grid, path } = silhouette((y) => (y === 10 ? 10 : y < 60 ? 70 : 40));
    expect(path[handBaseEnd(grid, path, 0, { searchLength: 120 })]!.y).toBeGreaterThanOrEqual(58);
    // Looking only 40 px along, the narrowing at row 60 is not seen: the hand's width is the narrowest there.
    expect(handBaseEnd(grid, path, 0, { searchLength: 40 })).toBe(0);
  });

  it('returns the start when too few widths can be read', () => {
    const { grid } = silhouette(() => 40);
    expect(handBaseEnd(grid, [{ x: 49.5, y: 0 }, { x: 49.5, y: 1 }], 0, { searchLength: 100 })).toBe(0);
    expect(handBaseEnd(grid, [{ x: 5, y: 5 }, { x: 5, y: 6 }, { x: 5, y: 7 }, { x: 5, y: 8 }, { x: 5, y: 9 }, { x: 5, y: 10 }], 2, { searchLength: 100 })).toBe(2);
  });
});

describe('edge cases', () => {
  it('an empty mask', () => {
    const mask: SegmentationMask = { width: 50, height: 40, data: new Uint8Array(2000) };
    const roi = binarize(mask, { x: 0, y: 0, width: 50, height: 40 });
    skeletonize(roi.data, roi.width, roi.height);
    expect(roi.data.every((v) => v === 0)).toBe(true);
    expect(walkSkeleton(roi, { x: 25, y: 20 })).toBeNull();
    expect(pickTryOnPoint([], [{ x: 1, y: 1 }], { minDistance: 5 })).toBeNull();
    expect(crossSectionWidth(mask, { x: 25, y: 20 }, { x: 1, y: 0 })).toBeNull();
  });

  it('an ROI partly or wholly outside the image is clipped', () => {
    const data = new Uint8Array(50 * 40).map((_, p) => (p * 37) % 256);
    const mask: SegmentationMask = { width: 50, height: 40, data };
    const roi = binarize(mask, { x: -20, y: 30, width: 40, height: 30 }, 100);
    expect(roi).toMatchObject({ x: 0, y: 30, width: 20, height: 10 });
    for (let j = 0; j < 10; j++) for (let i = 0; i < 20; i++) expect(roi.data[j * 20 + i]).toBe(data[(30 + j) * 50 + i]! >= 100 ? 1 : 0);
    const frac = binarize(mask, { x: 10.5, y: 5.2, width: 3, height: 2 });
    expect(frac).toMatchObject({ x: 10, y: 5, width: 4, height: 3 });
    const out = binarize(mask, { x: 60, y: -50, width: 10, height: 10 });
    expect(out.width * out.height).toBe(0);
    expect(() => skeletonize(out.data, out.width, out.height)).not.toThrow();
    expect(walkSkeleton(out, { x: 60, y: -50 })).toBeNull();
  });

  it('with a scale, an ROI is sampled down, unclipped: outside the mask reads 0', () => {
    const data = new Uint8Array(50 * 40).map((_, p) => (p * 37) % 256);
    const mask: SegmentationMask = { width: 50, height: 40, data };
    const roi = binarize(mask, { x: -10, y: 20, width: 40, height: 40 }, 100, 0.5);
    expect(roi).toMatchObject({ x: -10, y: 20, width: 20, height: 20 });
    for (let j = 0; j < 20; j++) for (let i = 0; i < 20; i++) {
      const u = Math.floor(-10 + (i + 0.5) / 0.5), v = Math.floor(20 + (j + 0.5) / 0.5);
      const inside = u >= 0 && u < 50 && v >= 0 && v < 40;
      expect(roi.data[j * 20 + i]).toBe(inside && data[v * 50 + u]! >= 100 ? 1 : 0);
    }
    // At scale 1 it samples every pixel (the same values as the clipped ROI where both exist).
    const full = binarize(mask, { x: 5, y: 5, width: 10, height: 10 }, 100, 1);
    const clipped = binarize(mask, { x: 5, y: 5, width: 10, height: 10 }, 100);
    expect(Array.from(full.data)).toEqual(Array.from(clipped.data));
  });

  it('a start far from any skeleton pixel gives null', () => {
    const sh = bar(64, 64, 0, 5, 20);
    const skel: RoiImage = { data: skeletonize(Uint8Array.from(sh.data), 64, 64), width: 64, height: 64, x: 100, y: 100 };
    expect(walkSkeleton(skel, { x: 100, y: 100 }, { searchRadius: 10 })).toBeNull();
    expect(walkSkeleton(skel, { x: 131.5, y: 131.5 }, { searchRadius: 3 })).not.toBeNull(); // in mask px
    expect(walkSkeleton(skel, { x: NaN, y: 0 })).toBeNull();
  });

  it('a single pixel, a 1-px line, 1 x n images', () => {
    const one = new Uint8Array(25);
    one[12] = 1;
    expect(Array.from(thinZhangSuen(Uint8Array.from(one), 5, 5))).toEqual(Array.from(one));
    expect(Array.from(skeletonize(Uint8Array.from(one), 5, 5))).toEqual(Array.from(one));
    const walk = walkSkeleton({ data: one, width: 5, height: 5, x: 0, y: 0 }, { x: 2, y: 2 })!;
    expect(walk.paths).toEqual([[{ x: 2, y: 2 }]]);
    expect(pickTryOnPoint(walk.paths, [{ x: 2, y: 2 }], { minDistance: 1 })).toBeNull();
    expect(pathTangent(walk.paths[0]!, 0)).toEqual({ x: 0, y: 0 });
    const row = new Uint8Array(9).fill(1);
    expect(Array.from(skeletonize(Uint8Array.from(row), 9, 1))).toEqual(Array.from(row));
    expect(Array.from(skeletonize(Uint8Array.from(row), 1, 9))).toEqual(Array.from(row));
    expect(thinZhangSuen(new Uint8Array(0), 0, 0)).toHaveLength(0);
  });

  it('a loop is walked both ways round', () => {
    const ring = shapes().find((s) => s.name === 'ring')!;
    const sk: RoiImage = { data: skeletonize(Uint8Array.from(ring.data), ring.w, ring.h), width: ring.w, height: ring.h, x: 0, y: 0 };
    const walk = walkSkeleton(sk, { x: 39.5 + 24, y: 40 })!;
    expect(walk.paths.length).toBeGreaterThanOrEqual(2);
    const count = sk.data.reduce((a, b) => a + b, 0);
    const visited = new Set(walk.paths.flat().map((p) => `${p.x},${p.y}`));
    expect(visited.size).toBe(count);
  });
});
