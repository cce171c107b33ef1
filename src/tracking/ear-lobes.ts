/**
 * Where each ear lobe is on the image. MediaPipe's face mesh stops at the cheek: it has no ear points, and
 * the generic head model's lobe misses real lobes by 7-18 mm (ears differ between people by more than
 * the face does). Where an ear stands out against the background, its outline is on the image, so this
 * module finds it there:
 *
 * 1. The search runs in the face's own frame: rows perpendicular to the eye line (unit: the distance
 *    between the iris centres, `u`), from the face contour at the ear's height (landmark 234 / 454) down
 *    to the jaw (172 / 397), each row sampled outwards from the contour, -0.05 u to 0.5 u.
 * 2. Two colour models (Gaussian in Rec. 601 luma and two colour differences): the head's skin, sampled
 *    just inside the contour, and the background, sampled 0.6 u outside it. Each sample is the nearer
 *    model's (log-likelihood). Where the two models are not told apart (a background as skin-coloured as
 *    the face), nothing is found.
 * 3. The ear is tracked down the rows as a run of head pixels outside the contour, each row's run the one
 *    overlapping the row above's most (so the run leaves the neck and a thin earring wire alone: runs
 *    narrower than 0.03 u do not count). The ear's extent is the run's outer end.
 * 4. The lobe's bottom is the last row before the extent falls below half the ear's median extent (its
 *    upper half), below the middle of the ear. The piercing is 0.075 u (about 5 mm) above the bottom, in
 *    the middle of the lobe's run: where hand labellers put it (a third of the lobe's height up).
 * 5. Refused (null): no ear run at the top, a run that breaks before the ear's middle, a run still going
 *    at the jaw (hair, or the neck), an ear shorter than 0.2 u, an ear standing out less than 0.1 u (the
 *    cheek) or reaching the rows' end (the background taken for skin).
 *
 * Measured on the hand-labelled lobes of test/fixtures/earlobe-labels.json (four people, one of them turned
 * 35 degrees): within 0.06 u of the labelled piercing on all seven (docs/items/earrings.md). Pure: it runs
 * in the tracking worker on two small RGBA boxes a frame.
 */
import type { Vec2 } from '../math/types.js';
import { det3, inverse3 } from '../math/linalg.js';
import { median } from '../math/median.js';

/** An RGBA block of a frame: pixel (i, j)'s centre lies at (x0 + i, y0 + j) in landmark coordinates. */
export interface RgbaBlock {
  width: number;
  height: number;
  data: ArrayLike<number>;
  x0: number;
  y0: number;
}

/** One ear lobe found on the image, source pixels. */
export interface EarLobePoints {
  /** Where an earring's hook passes through the lobe. */
  piercing: Vec2;
  /** The lowest point of the lobe's outline. */
  bottom: Vec2;
}

/** Both lobes of a face (the subject's own sides), null where not found, with the time it took. */
export interface FaceEarLobes {
  right: EarLobePoints | null;
  left: EarLobePoints | null;
  ms: number;
}

export type EarSideName = 'left' | 'right';

/** MediaPipe face-mesh contour from the ear's height to the jaw, per side; and the iris centres. */
const CONTOUR: Record<EarSideName, readonly number[]> = { right: [234, 93, 132, 58, 172], left: [454, 323, 361, 288, 397] };
const IRIS_RIGHT = 468;
const IRIS_LEFT = 473;

/** The search, in units of the distance between the iris centres. */
const SEARCH = {
  /** Rows run outwards from this far inside the contour... */
  inside: 0.05,
  /** ...to this far outside. */
  outside: 0.5,
  /** Skin samples this far inside the contour, background samples this far outside. */
  skinAt: 0.07,
  backgroundAt: 0.6,
  /** Half-spread of each sample's 3 x 3 neighbourhood: skin, background. */
  skinSpread: 0.02,
  backgroundSpread: 0.03,
  /** Rows go this far below the jaw landmark. */
  below: 0.1,
  /** Runs closer than this merge; runs narrower than `minRun` do not count (an earring's wire). */
  merge: 0.012,
  minRun: 0.03,
  /** The first ear row's run must reach this far out. */
  minExtent: 0.07,
  /** The ear's upper half must stand out this far on median (0.14-0.49 on the labelled lobes). */
  minEarExtent: 0.1,
  /** ...and not reach the rows' end on median (the background taken for the head). */
  maxExtent: 0.48,
  minEarHeight: 0.2,
  /** Below the lobe the extent stays under the threshold for this long. */
  dropHeight: 0.03,
  /** The piercing sits this far above the lobe's bottom. */
  piercingAboveBottom: 0.075,
} as const;

/** Least distance between the two colour models (Mahalanobis, each mean under the other's spread). */
const MIN_SEPARATION = 1.75;

interface Frame {
  origin: Vec2;
  x: Vec2;
  y: Vec2;
  u: number;
}

const at = (lm: ArrayLike<number>, i: number): Vec2 => ({ x: lm[i * 3]!, y: lm[i * 3 + 1]! });

function faceFrame(lm: ArrayLike<number>): Frame | null {
  const r = at(lm, IRIS_RIGHT), l = at(lm, IRIS_LEFT);
  const u = Math.hypot(l.x - r.x, l.y - r.y);
  if (!(u > 4)) return null;
  const x = { x: (l.x - r.x) / u, y: (l.y - r.y) / u };
  return { origin: r, x, y: { x: -x.y, y: x.x }, u };
}

const toImage = (f: Frame, a: number, b: number): Vec2 => ({ x: f.origin.x + f.x.x * a + f.y.x * b, y: f.origin.y + f.x.y * a + f.y.y * b });

/** The contour of one side in the face frame: rows (b) increasing, with the contour's a at each. */
function contourOf(lm: ArrayLike<number>, f: Frame, side: EarSideName): { a: number[]; b: number[] } | null {
  const a: number[] = [], b: number[] = [];
  for (const id of CONTOUR[side]) {
    const p = at(lm, id);
    const dx = p.x - f.origin.x, dy = p.y - f.origin.y;
    a.push(dx * f.x.x + dy * f.x.y);
    b.push(dx * f.y.x + dy * f.y.y);
  }
  for (let i = 1; i < b.length; i++) if (!(b[i]! > b[i - 1]!)) return null; // a head tilted past the contour's order
  return { a, b };
}

function interp(b: number, bs: readonly number[], as: readonly number[]): number {
  if (b <= bs[0]!) return as[0]!;
  for (let i = 1; i < bs.length; i++) {
    if (b <= bs[i]!) {
      const t = (b - bs[i - 1]!) / (bs[i]! - bs[i - 1]!);
      return as[i - 1]! + t * (as[i]! - as[i - 1]!);
    }
  }
  return as[as.length - 1]!;
}

/** Luma and two colour differences of a bilinear RGBA sample; null off the block. */
function colourAt(img: RgbaBlock, p: Vec2, out: Float64Array): boolean {
  const x = p.x - img.x0, y = p.y - img.y0;
  const ix = Math.floor(x), iy = Math.floor(y);
  if (!(ix >= 0 && iy >= 0 && ix + 1 < img.width && iy + 1 < img.height)) return false;
  const ax = x - ix, ay = y - iy;
  const w00 = (1 - ax) * (1 - ay), w10 = ax * (1 - ay), w01 = (1 - ax) * ay, w11 = ax * ay;
  const o = (iy * img.width + ix) * 4, s = img.width * 4;
  const d = img.data;
  const ch = (c: number) => d[o + c]! * w00 + d[o + 4 + c]! * w10 + d[o + s + c]! * w01 + d[o + s + 4 + c]! * w11;
  const r = ch(0), g = ch(1), bl = ch(2);
  const luma = 0.299 * r + 0.587 * g + 0.114 * bl;
  out[0] = luma;
  out[1] = bl - luma;
  out[2] = r - luma;
  return true;
}

/** A 3-channel Gaussian: mean, inverse covariance, log determinant. */
interface ColourModel {
  mean: [number, number, number];
  inv: number[];
  logDet: number;
}

/** Variance floor per channel (luma, blue and red differences): sensor noise, and a flat patch is not a point. */
const VARIANCE_FLOOR = [16, 4, 4] as const;

function colourModel(samples: readonly Float64Array[]): ColourModel | null {
  const n = samples.length;
  if (n < 12) return null;
  const m: [number, number, number] = [0, 0, 0];
  for (const s of samples) for (let c = 0; c < 3; c++) m[c] += s[c]! / n;
  const C = [0, 0, 0, 0, 0, 0, 0, 0, 0];
  for (const s of samples) for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) C[i * 3 + j] += ((s[i]! - m[i]) * (s[j]! - m[j])) / (n - 1);
  for (let c = 0; c < 3; c++) C[c * 4] += VARIANCE_FLOOR[c]!;
  const det = det3(C);
  if (!(det > 0)) return null;
  return { mean: m, inv: inverse3(C), logDet: Math.log(det) };
}

function mahalanobis2(m: ColourModel, v: ArrayLike<number>): number {
  const d0 = v[0]! - m.mean[0], d1 = v[1]! - m.mean[1], d2 = v[2]! - m.mean[2];
  const q = m.inv;
  return d0 * (q[0]! * d0 + q[1]! * d1 + q[2]! * d2) + d1 * (q[3]! * d0 + q[4]! * d1 + q[5]! * d2) + d2 * (q[6]! * d0 + q[7]! * d1 + q[8]! * d2);
}

function sampleModel(img: RgbaBlock, f: Frame, centres: readonly Vec2[], spread: number): ColourModel | null {
  const out: Float64Array[] = [];
  const s = spread * f.u;
  for (const c of centres) {
    for (const da of [-s, 0, s]) {
      for (const db of [-s, 0, s]) {
        const v = new Float64Array(3);
        if (colourAt(img, { x: c.x + f.x.x * da + f.y.x * db, y: c.y + f.x.y * da + f.y.y * db }, v)) out.push(v);
      }
    }
  }
  return colourModel(out);
}

/** The frame box (integer pixels, clamped) a side's search reads. */
export function earSearchBox(landmarks: ArrayLike<number>, side: EarSideName, frameWidth: number, frameHeight: number): { x: number; y: number; width: number; height: number } | null {
  const f = faceFrame(landmarks);
  if (!f) return null;
  const c = contourOf(landmarks, f, side);
  if (!c) return null;
  const sgn = side === 'right' ? -1 : 1;
  const pad = SEARCH.backgroundSpread + 0.02;
  const corners: Vec2[] = [];
  for (const b of [c.b[0]! - pad * f.u, c.b[c.b.length - 1]! + (SEARCH.below + pad) * f.u]) {
    const a0 = interp(b, c.b, c.a);
    for (const t of [-(SEARCH.skinAt + pad), SEARCH.backgroundAt + pad]) corners.push(toImage(f, a0 + sgn * t * f.u, b));
    // The contour bends: take its extreme a over the whole height too.
    for (const a of c.a) for (const t of [-(SEARCH.skinAt + pad), SEARCH.backgroundAt + pad]) corners.push(toImage(f, a + sgn * t * f.u, b));
  }
  const xs = corners.map((p) => p.x), ys = corners.map((p) => p.y);
  const x = Math.max(0, Math.floor(Math.min(...xs)) - 1), y = Math.max(0, Math.floor(Math.min(...ys)) - 1);
  const x1 = Math.min(frameWidth, Math.ceil(Math.max(...xs)) + 2), y1 = Math.min(frameHeight, Math.ceil(Math.max(...ys)) + 2);
  return x1 - x > 4 && y1 - y > 4 ? { x, y, width: x1 - x, height: y1 - y } : null;
}

/** One side's lobe on `img` (which must cover `earSearchBox`), or null when the ear is not seen standing out. */
export function findEarLobe(img: RgbaBlock, landmarks: ArrayLike<number>, side: EarSideName): EarLobePoints | null {
  const f = faceFrame(landmarks);
  if (!f) return null;
  const c = contourOf(landmarks, f, side);
  if (!c) return null;
  const u = f.u;
  const sgn = side === 'right' ? -1 : 1;
  const contourA = (b: number) => interp(b, c.b, c.a);
  const along = (from: number, to: number, n: number) => Array.from({ length: n }, (_, i) => from + ((to - from) * i) / (n - 1));
  const skin = sampleModel(img, f, along(c.b[0]!, c.b[3]!, 8).map((b) => toImage(f, contourA(b) - sgn * SEARCH.skinAt * u, b)), SEARCH.skinSpread);
  const background = sampleModel(img, f, along(c.b[0]!, c.b[4]!, 10).map((b) => toImage(f, contourA(b) + sgn * SEARCH.backgroundAt * u, b)), SEARCH.backgroundSpread);
  if (!skin || !background) return null;
  if (Math.sqrt(mahalanobis2(skin, background.mean)) < MIN_SEPARATION || Math.sqrt(mahalanobis2(background, skin.mean)) < MIN_SEPARATION) return null;

  const step = Math.max(0.5, u / 200);
  const ts: number[] = [];
  for (let t = -SEARCH.inside * u; t < SEARCH.outside * u; t += step) ts.push(t);
  const head = new Uint8Array(ts.length);
  const v = new Float64Array(3);
  const mid = (c.b[1]! + c.b[2]!) / 2;
  const end = c.b[4]! + SEARCH.below * u;
  /** Tracked rows: b, the contour's a, the run's inner and outer ends (t, outwards from the contour). */
  const track: { b: number; a: number; from: number; to: number }[] = [];
  let previous: { from: number; to: number } | null = null;
  let reachedEnd = true;
  for (let b = c.b[0]!; b < end; b += step) {
    const a = contourA(b);
    for (let i = 0; i < ts.length; i++) {
      const ok = colourAt(img, toImage(f, a + sgn * ts[i]!, b), v);
      head[i] = ok && mahalanobis2(skin, v) + skin.logDet < mahalanobis2(background, v) + background.logDet ? 1 : 0;
    }
    const runs = headRuns(head, ts, u);
    let current: { from: number; to: number } | null = null;
    if (!previous) {
      // The ear's top: the run attached to the head (innermost) that stands out far enough.
      for (const r of runs) if (r.to > SEARCH.minExtent * u && (!current || r.from < current.from)) current = r;
      if (!current) continue;
    } else {
      let best = 0;
      for (const r of runs) {
        const overlap = Math.min(r.to, previous.to) - Math.max(r.from, previous.from);
        if (overlap > best) { best = overlap; current = r; }
      }
      if (!current) { reachedEnd = false; break; }
    }
    track.push({ b, a, ...current });
    previous = current;
  }
  if (track.length === 0) return null;
  const upper = track.filter((r) => r.b < mid).map((r) => r.to);
  if (upper.length * step < 0.1 * u) return null;
  // An ear stands out of the cheek's contour (0.14-0.49 u on the labelled lobes); a run hugging the contour is the cheek.
  if (median(upper) < SEARCH.minEarExtent * u) return null;
  const threshold = Math.max(SEARCH.minExtent * u, 0.5 * median(upper));
  // The bottom: the first row below the ear's middle after which the extent stays under the threshold for
  // `dropRows` (or the run ends): a row or two of the concha's shadow taken for background is no bottom.
  const dropRows = Math.max(2, Math.round((SEARCH.dropHeight * u) / step));
  let k = -1;
  for (let i = 0; i < track.length && k < 0; i++) {
    if (!(track[i]!.b > mid && track[i]!.to < threshold)) continue;
    let stays = true;
    for (let j = i + 1; j < Math.min(track.length, i + dropRows); j++) if (track[j]!.to >= threshold) stays = false;
    if (stays) k = i - 1;
  }
  if (k < 0) {
    // No drop: the run ended on its own below the ear's middle (a free lobe over the background), or it
    // still stands out at the jaw (hair, a collar or the neck: not an ear).
    if (reachedEnd || track[track.length - 1]!.b <= mid) return null;
    k = track.length - 1;
  }
  const bottomRow = track[k]!;
  if (bottomRow.b - track[0]!.b < SEARCH.minEarHeight * u) return null;
  if (median(track.slice(0, k + 1).map((r) => r.to)) > SEARCH.maxExtent * u) return null;
  const lobeMiddle = (r: { a: number; from: number; to: number }) => r.a + (sgn * (Math.max(r.from, 0) + r.to)) / 2;
  const bottom = toImage(f, lobeMiddle(bottomRow), bottomRow.b);
  const piercingB = bottomRow.b - SEARCH.piercingAboveBottom * u;
  let j = 0;
  for (let i = 0; i <= k; i++) if (Math.abs(track[i]!.b - piercingB) < Math.abs(track[j]!.b - piercingB)) j = i;
  const pr = track[j]!;
  return { piercing: toImage(f, lobeMiddle(pr), pr.b), bottom };
}

/** Runs of head samples along a row (t outwards), gaps under `merge` closed, runs under `minRun` dropped. */
function headRuns(head: Uint8Array, ts: readonly number[], u: number): { from: number; to: number }[] {
  const runs: { from: number; to: number }[] = [];
  for (let i = 0; i < head.length; i++) {
    if (!head[i]) continue;
    let j = i;
    while (j + 1 < head.length && head[j + 1]) j++;
    const last = runs[runs.length - 1];
    if (last && ts[i]! - last.to <= SEARCH.merge * u) last.to = ts[j]!;
    else runs.push({ from: ts[i]!, to: ts[j]! });
    i = j;
  }
  return runs.filter((r) => r.to - r.from >= SEARCH.minRun * u);
}

/**
 * Both lobes of one face. `read(box)` returns a frame box's RGBA pixels (row-major, box.width wide), or null;
 * landmarks are packed (x, y, z per landmark) in pixels with pixel centres at integers.
 */
export function findFaceEarLobes(
  landmarks: ArrayLike<number>,
  frameWidth: number,
  frameHeight: number,
  read: (box: { x: number; y: number; width: number; height: number }) => ArrayLike<number> | null,
  now: () => number = () => (typeof performance !== 'undefined' ? performance.now() : Date.now()),
): FaceEarLobes {
  const started = now();
  const one = (side: EarSideName): EarLobePoints | null => {
    const box = earSearchBox(landmarks, side, frameWidth, frameHeight);
    const data = box ? read(box) : null;
    return box && data ? findEarLobe({ width: box.width, height: box.height, data, x0: box.x, y0: box.y }, landmarks, side) : null;
  };
  const right = one('right');
  const left = one('left');
  return { right, left, ms: now() - started };
}
