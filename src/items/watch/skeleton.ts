/**
 * The wrist from the person mask, by the paper's method (issue 15): binarize a region of interest of the
 * segmentation mask, thin it to a one-pixel skeleton (Zhang-Suen; opencv.js has no thinning), walk the
 * skeleton from hand landmark 0, take the first point away from the hand as the try-on point, and measure
 * the mask's width across the arm there.
 *
 * Pure and synchronous (no DOM, no three): it runs on every frame in the page and in Node for the tests
 * (test/unit/watch-skeleton.test.ts) and the bench (scripts/bench-watch-thinning.mjs).
 *
 * Pixel frames. The thinning functions work on a bare 0/1 array of an ROI, row major (`width` x `height`).
 * Everything with coordinates (`walkSkeleton`, `pickTryOnPoint`, `crossSectionWidth`) works in MASK pixels
 * with pixel centres at integers (the SDK's OpenCV convention, see `Intrinsics`): pixel (i, j) of an
 * `RoiImage` is mask pixel (x + i, y + j). The mask may be coarser than the source image (see
 * `SegmentationMask`): a source point (u, v) is mask point ((u + 0.5) * mask.width / imageWidth - 0.5, same
 * for v); the caller maps hand landmarks in and results out, and converts widths to mm with its own scale.
 *
 * Connectivity: foreground (the person, the skeleton) is 8-connected, background 4-connected, the usual
 * dual pair for which "keeps the topology" is well defined; pixels outside the ROI are background.
 */
import type { SegmentationMask, Vec2 } from '../../plugin.js';

/** A rectangle of the mask in mask pixels (integers; a fractional one is widened to whole pixels). */
export interface Roi {
  x: number;
  y: number;
  width: number;
  height: number;
}

/**
 * A 0/1 image of an ROI (binary mask or skeleton): pixel (i, j) of `data`, row major, is mask pixel
 * (x + i, y + j). Carries its origin so that the walk and the measurement can answer in mask pixels.
 */
export interface RoiImage {
  data: Uint8Array;
  width: number;
  height: number;
  x: number;
  y: number;
}

/**
 * Any grey grid that `crossSectionWidth` can sample: the segmentation mask itself (confidence 0-255,
 * origin 0, 0) or an `RoiImage` (0/1, origin x, y). Pixels outside the grid read as 0.
 */
export interface PixelGrid {
  readonly width: number;
  readonly height: number;
  readonly data: ArrayLike<number>;
  readonly x?: number;
  readonly y?: number;
}

// --------------------------------------------------------------------------------------------- binarize

/**
 * The ROI of the mask as 0/1 (1 where confidence >= threshold), clipped to the mask. Thinning wants a
 * binary image, and cutting the ROI first keeps every later step proportional to the ROI, not the frame.
 * An ROI wholly outside the mask gives a 0 x 0 image.
 *
 * With `scale` (0 < scale <= 1) the ROI is sampled down instead, not clipped: an image of
 * round(width x scale) x round(height x scale) px (at least 1) whose pixel (i, j) is mask pixel
 * (floor(x + (i + 0.5) / scale), floor(y + (j + 0.5) / scale)), 0 outside the mask; its origin is the
 * ROI's own (x, y rounded). The watch samples a large wrist's ROI down to at most 256 px so that thinning
 * costs the same whatever the hand's size.
 */
export function binarize(mask: SegmentationMask, roi: Roi, threshold = 128, scale?: number): RoiImage {
  if (scale !== undefined) return sampleDown(mask, roi, threshold, scale);
  const x0 = Math.max(0, Math.floor(roi.x)), y0 = Math.max(0, Math.floor(roi.y));
  const x1 = Math.min(mask.width, Math.ceil(roi.x + roi.width)), y1 = Math.min(mask.height, Math.ceil(roi.y + roi.height));
  const width = Math.max(0, x1 - x0), height = Math.max(0, y1 - y0);
  const data = new Uint8Array(width * height);
  const src = mask.data, mw = mask.width;
  for (let j = 0; j < height; j++) {
    const s = (y0 + j) * mw + x0, d = j * width;
    for (let i = 0; i < width; i++) data[d + i] = src[s + i]! >= threshold ? 1 : 0;
  }
  return { data, width, height, x: x0, y: y0 };
}

function sampleDown(mask: SegmentationMask, roi: Roi, threshold: number, scale: number): RoiImage {
  const x0 = Math.round(roi.x), y0 = Math.round(roi.y);
  const width = Math.max(1, Math.round(roi.width * scale)), height = Math.max(1, Math.round(roi.height * scale));
  const data = new Uint8Array(width * height);
  for (let j = 0; j < height; j++) {
    const v = Math.floor(y0 + (j + 0.5) / scale);
    if (v < 0 || v >= mask.height) continue;
    for (let i = 0; i < width; i++) {
      const u = Math.floor(x0 + (i + 0.5) / scale);
      if (u >= 0 && u < mask.width && mask.data[v * mask.width + u]! >= threshold) data[j * width + i] = 1;
    }
  }
  return { data, width, height, x: x0, y: y0 };
}

// ------------------------------------------------------------------------------------ neighbourhood codes

// A pixel's 8-neighbourhood as one byte, clockwise from north: Zhang and Suen's P2 .. P9.
const N = 1, NE = 2, E = 4, SE = 8, S = 16, SW = 32, W = 64, NW = 128;

/** Per neighbourhood code, 1 where: ZS1 / ZS2, Zhang-Suen deletes in subiteration 1 / 2; STAIR, a redundant corner. */
const ZS1 = new Uint8Array(256), ZS2 = new Uint8Array(256), STAIR = new Uint8Array(256);
for (let c = 0; c < 256; c++) {
  let b = 0, a = 0;
  for (let k = 0; k < 8; k++) {
    if (c & (1 << k)) b++;
    if (!(c & (1 << k)) && c & (1 << ((k + 1) & 7))) a++;
  }
  const n = c & N ? 1 : 0, e = c & E ? 1 : 0, s = c & S ? 1 : 0, w = c & W ? 1 : 0;
  const base = b >= 2 && b <= 6 && a === 1;
  ZS1[c] = base && !(n & e & s) && !(e & s & w) ? 1 : 0;
  ZS2[c] = base && !(n & e & w) && !(n & s & w) ? 1 : 0;
  // Yokoi's 8-connectivity number: sum over the 4-neighbours k of ~x_k - ~x_k ~x_k+1 ~x_k+2 (counter-
  // clockwise from east); the pixel is simple (deleting it keeps 8-connected foreground and 4-connected
  // background as they were) exactly when it is 1.
  const ring = [E, NE, N, NW, W, SW, S, SE].map((bit) => (c & bit ? 0 : 1));
  let yokoi = 0;
  for (let k = 0; k < 8; k += 2) yokoi += ring[k]! - ring[k]! * ring[(k + 1) & 7]! * ring[(k + 2) & 7]!;
  const corner = (n & e) | (e & s) | (s & w) | (w & n);
  STAIR[c] = yokoi === 1 && corner ? 1 : 0;
}

/** Neighbourhood code of pixel p of a zero-padded 0/1 image with row stride s (no bounds checks). */
function paddedCode(img: Uint8Array, p: number, s: number): number {
  return img[p - s]! | (img[p - s + 1]! << 1) | (img[p + 1]! << 2) | (img[p + s + 1]! << 3)
    | (img[p + s]! << 4) | (img[p + s - 1]! << 5) | (img[p - 1]! << 6) | (img[p - s - 1]! << 7);
}

/** Whether p (code E|SE|S) is the top-left pixel of an isolated 2 x 2 square: its partners' codes are closed too. */
function isolatedSquare(img: Uint8Array, p: number, s: number): boolean {
  return paddedCode(img, p + 1, s) === (W | SW | S) && paddedCode(img, p + s, s) === (N | NE | E) && paddedCode(img, p + s + 1, s) === (N | NW | W);
}

// Scratch buffers reused across frames (grown on demand): the ROI with a one-pixel zero border (outside
// the ROI is background, and no neighbour read needs a bounds check), two worklists with their membership
// bits, and a subiteration's deletions. Not observable: every call initialises what it reads.
let padded = new Uint8Array(0);
let inList = new Uint8Array(0);
let list1 = new Int32Array(0), list2 = new Int32Array(0), doomed = new Int32Array(0);

/** Copies a 0/non-zero ROI into the padded scratch image as 0/1; returns the stride (width + 2). */
function loadPadded(bin: Uint8Array, width: number, height: number): number {
  const s = width + 2, n = s * (height + 2);
  if (padded.length < n) {
    padded = new Uint8Array(n);
    inList = new Uint8Array(n);
    list1 = new Int32Array(n);
    list2 = new Int32Array(n);
    doomed = new Int32Array(n);
  }
  padded.fill(0, 0, n);
  inList.fill(0, 0, n);
  for (let j = 0; j < height; j++) {
    const src = j * width, dst = (j + 1) * s + 1;
    for (let i = 0; i < width; i++) padded[dst + i] = bin[src + i] ? 1 : 0;
  }
  return s;
}

function storePadded(bin: Uint8Array, width: number, height: number, s: number): Uint8Array {
  for (let j = 0; j < height; j++) bin.set(padded.subarray((j + 1) * s + 1, (j + 1) * s + 1 + width), j * width);
  return bin;
}

// ------------------------------------------------------------------------------------------- thinning

export interface ThinOptions {
  /**
   * Keep one pixel of an isolated 2 x 2 square. Classic Zhang-Suen deletes all four pixels of such a square
   * in one subiteration (every one of them meets the conditions), so a component vanishes: its one
   * topology fault (the tests find no other). Off by default: the classic algorithm, pixel for pixel.
   */
  keepSquares?: boolean;
}

/**
 * Zhang-Suen thinning (T. Y. Zhang and C. Y. Suen, "A fast parallel algorithm for thinning digital
 * patterns", CACM 27(3), 1984), in place on a 0/1 (or 0/non-zero) image; returns `bin`, now 0/1.
 *
 * Exactly the classic result: two subiterations per iteration, each deleting in parallel (decided on the
 * image as it was when the subiteration began) every foreground pixel P1 with 2 <= B(P1) <= 6 foreground
 * neighbours, A(P1) = 1 (one 0-to-1 transition around P2, P3, ..., P9, P2), and P2 P4 P6 = P4 P6 P8 = 0
 * (subiteration 1) or P2 P4 P8 = P2 P6 P8 = 0 (subiteration 2), until an iteration deletes nothing.
 *
 * Fast for every frame: instead of rescanning the image, each subiteration evaluates only a worklist of
 * pixels whose neighbourhood changed since that subiteration last evaluated them (at the start, every
 * foreground pixel with a background 4-neighbour: a pixel with all four 4-neighbours set fails both
 * subiterations' product conditions). A pixel left off the list would give the same answer as last time,
 * so the deletions are the classic ones; the cost is about two evaluations per deleted pixel plus the
 * ROI's area twice (the copies into and out of the padded buffer). The conditions are one 256-entry table
 * per subiteration on the neighbourhood byte.
 *
 * The classic result can be two pixels thick on diagonal staircases: see `removeStaircases`, and
 * `skeletonize` for the whole chain.
 */
export function thinZhangSuen(bin: Uint8Array, width: number, height: number, options: ThinOptions = {}): Uint8Array {
  if (width <= 0 || height <= 0) return bin;
  const s = loadPadded(bin, width, height);
  zhangSuenPadded(s, width, height, options.keepSquares === true);
  return storePadded(bin, width, height, s);
}

/** Zhang-Suen on the padded scratch image (stride s) with the worklists described at `thinZhangSuen`. */
function zhangSuenPadded(s: number, width: number, height: number, keepSquares: boolean): void {
  const img = padded, flag = inList, l1 = list1, l2 = list2, del = doomed;
  let n1 = 0, n2 = 0;
  for (let j = 1; j <= height; j++) {
    for (let p = j * s + 1, end = p + width; p < end; p++) {
      if (img[p] && !(img[p - s]! & img[p + 1]! & img[p + s]! & img[p - 1]!)) {
        l1[n1++] = p;
        l2[n2++] = p;
        flag[p] = 3;
      }
    }
  }
  const offsets = new Int32Array([-s - 1, -s, -s + 1, -1, 1, s - 1, s, s + 1]);
  while (n1 > 0 || n2 > 0) {
    for (let sub = 1; sub <= 2; sub++) {
      // Evaluate this subiteration's list on the image as it is now; delete afterwards (parallel).
      const list = sub === 1 ? l1 : l2, table = sub === 1 ? ZS1 : ZS2, keep = sub === 1 ? 2 : 1;
      const len = sub === 1 ? n1 : n2;
      let nd = 0;
      for (let k = 0; k < len; k++) {
        const p = list[k]!;
        flag[p] = flag[p]! & keep;
        if (!img[p]) continue;
        const c = paddedCode(img, p, s);
        if (table[c] && !(keepSquares && c === (E | SE | S) && isolatedSquare(img, p, s))) del[nd++] = p;
      }
      if (sub === 1) n1 = 0;
      else n2 = 0;
      for (let k = 0; k < nd; k++) img[del[k]!] = 0;
      // Whatever neighbours a deleted pixel leaves behind are re-evaluated by both subiterations.
      for (let k = 0; k < nd; k++) {
        const p = del[k]!;
        for (let o = 0; o < 8; o++) {
          const q = p + offsets[o]!;
          if (!img[q]) continue;
          const f = flag[q]!;
          if (f === 3) continue;
          if (!(f & 1)) l1[n1++] = q;
          if (!(f & 2)) l2[n2++] = q;
          flag[q] = 3;
        }
      }
    }
  }
}

/**
 * Makes a Zhang-Suen skeleton one pixel wide, in place; returns `skel`. Zhang-Suen's A(P1) = 1 test keeps a
 * pixel whose two foreground 4-neighbours are perpendicular (north and east, say) although they touch each
 * other diagonally, so some slopes come out as 4-connected staircases and junctions as 2 x 2 blocks.
 * This pass deletes, one at a time (raster order, then a queue of the neighbours of each deletion, until
 * none is left), every skeleton pixel that has two perpendicular foreground 4-neighbours and is simple (Yokoi's 8-connectivity number 1:
 * deleting it changes neither the 8-connected foreground nor the 4-connected background). Deleting simple
 * pixels one at a time preserves topology; end points (one neighbour) are never touched, so no branch
 * shortens. Afterwards no skeleton pixel is such a redundant corner, and a 2 x 2 block remains only where
 * each of its four pixels carries its own diagonal branch (a four-way crossing: deleting any cuts one off).
 */
export function removeStaircases(skel: Uint8Array, width: number, height: number): Uint8Array {
  if (width <= 0 || height <= 0) return skel;
  const s = loadPadded(skel, width, height);
  staircasesPadded(s, width, height);
  return storePadded(skel, width, height, s);
}

function staircasesPadded(s: number, width: number, height: number): void {
  // A FIFO of pixels to (re)check, in raster order first; a deletion queues the neighbours it leaves.
  // Membership bits in inList (all clear after Zhang-Suen and after loadPadded); a ring of cap entries.
  const img = padded, queued = inList, q = list1, cap = q.length, s1 = s;
  let head = 0, size = 0;
  for (let j = 1; j <= height; j++) {
    for (let p = j * s + 1, end = p + width; p < end; p++) {
      if (img[p]) {
        q[size++] = p;
        queued[p] = 1;
      }
    }
  }
  const offsets = [-s1 - 1, -s1, -s1 + 1, -1, 1, s1 - 1, s1, s1 + 1];
  while (size > 0) {
    const p = q[head]!;
    head = head + 1 === cap ? 0 : head + 1;
    size--;
    queued[p] = 0;
    if (!img[p] || !STAIR[paddedCode(img, p, s)]) continue;
    img[p] = 0;
    for (let o = 0; o < 8; o++) {
      const r = p + offsets[o]!;
      if (img[r] && !queued[r]) {
        queued[r] = 1;
        let tail = head + size;
        if (tail >= cap) tail -= cap;
        q[tail] = r;
        size++;
      }
    }
  }
}

/**
 * The watch's skeleton of a binary ROI, in place: Zhang-Suen keeping isolated 2 x 2 squares, then
 * `removeStaircases` (on the same padded buffer: one copy in, one out). One pixel wide in the sense
 * above, 8-connected within each 8-connected component of the input, with the input's number of
 * components and of holes (4-connected background). Returns `bin`.
 */
export function skeletonize(bin: Uint8Array, width: number, height: number): Uint8Array {
  if (width <= 0 || height <= 0) return bin;
  const s = loadPadded(bin, width, height);
  zhangSuenPadded(s, width, height, true);
  staircasesPadded(s, width, height);
  return storePadded(bin, width, height, s);
}

// -------------------------------------------------------------------------------------------- the walk

export interface WalkOptions {
  /** The start snaps to the nearest skeleton pixel within this many mask px (default 20); none: null. */
  searchRadius?: number;
  /** Stop walking this many steps (pixels) from the start (default: no limit). */
  maxSteps?: number;
  /**
   * Drop spurs (from the outline's bumps, a blunt end's fork): taking paths longest first, a path is kept
   * only if at least this many of its pixels lie on no path already kept (default 0: keep all). The
   * longest path is always kept.
   */
  minBranchLength?: number;
}

export interface SkeletonWalk {
  /** The skeleton pixel the walk starts from (mask px). */
  start: Vec2;
  /**
   * Every way out from the start, each an ordered list of 8-neighbouring skeleton pixels (mask px) from
   * `start` to an end point, a loop's far side or `maxSteps`; longest first. Paths share their common
   * prefix up to the fork where they part.
   */
  paths: Vec2[][];
}

/**
 * Walks the skeleton from the pixel nearest `start` (mask px) through 8-neighbouring skeleton pixels, and
 * returns every branch as its own path rather than choosing: at the wrist the skeleton forks into the
 * fingers, the thumb and the forearm, and only the caller knows the hand (`pickTryOnPoint` chooses the
 * branch that leaves it). The walk is breadth-first, so each path is a shortest route along the skeleton
 * (in 8-neighbour steps), a junction's pixel cluster cannot trap it, and a loop is walked both ways round
 * to where the two meet. Null when no skeleton pixel lies within `searchRadius`.
 */
export function walkSkeleton(skel: RoiImage, start: Vec2, options: WalkOptions = {}): SkeletonWalk | null {
  const { width, height, data } = skel;
  const radius = options.searchRadius ?? 20;
  const maxSteps = options.maxSteps ?? Infinity;
  const minBranch = options.minBranchLength ?? 0;
  const sx = start.x - skel.x, sy = start.y - skel.y;
  if (!(Number.isFinite(sx) && Number.isFinite(sy)) || width <= 0 || height <= 0) return null;
  let root = -1, best = radius * radius;
  const i0 = Math.max(0, Math.ceil(sx - radius)), i1 = Math.min(width - 1, Math.floor(sx + radius));
  const j0 = Math.max(0, Math.ceil(sy - radius)), j1 = Math.min(height - 1, Math.floor(sy + radius));
  for (let j = j0; j <= j1; j++) {
    for (let i = i0; i <= i1; i++) {
      if (!data[j * width + i]) continue;
      const d = (i - sx) ** 2 + (j - sy) ** 2;
      if (d <= best && (root < 0 || d < best)) {
        best = d;
        root = j * width + i;
      }
    }
  }
  if (root < 0) return null;

  // Breadth-first over the skeleton pixels: parent links, step counts, child counts.
  const parent = new Map<number, number>([[root, -1]]);
  const steps = new Map<number, number>([[root, 0]]);
  const children = new Map<number, number>();
  const queue = [root];
  // 4-neighbours first, so that a pixel reachable both ways hangs off its edge-sharing neighbour.
  const di = [0, 1, 0, -1, 1, 1, -1, -1], dj = [-1, 0, 1, 0, -1, 1, 1, -1];
  for (let h = 0; h < queue.length; h++) {
    const p = queue[h]!;
    const d = steps.get(p)!;
    if (d >= maxSteps) continue;
    const i = p % width, j = (p - i) / width;
    for (let k = 0; k < 8; k++) {
      const x = i + di[k]!, y = j + dj[k]!;
      if (x < 0 || y < 0 || x >= width || y >= height) continue;
      const q = y * width + x;
      if (!data[q] || parent.has(q)) continue;
      parent.set(q, p);
      steps.set(q, d + 1);
      children.set(p, (children.get(p) ?? 0) + 1);
      queue.push(q);
    }
  }

  const toMask = (p: number): Vec2 => {
    const i = p % width;
    return { x: skel.x + i, y: skel.y + (p - i) / width };
  };
  // Leaves, farthest first (the queue is in step order); then each path from the leaf back to the root.
  const leaves = queue.filter((p) => !children.has(p)).reverse();
  const kept: number[][] = [];
  const onKept = new Set<number>();
  for (const leaf of leaves) {
    let own = 0;
    for (let p = leaf; p >= 0 && !onKept.has(p); p = parent.get(p)!) own++;
    if (kept.length > 0 && own < minBranch) continue;
    const path: number[] = [];
    for (let p = leaf; p >= 0; p = parent.get(p)!) {
      path.push(p);
      onKept.add(p);
    }
    kept.push(path.reverse());
  }
  const paths = kept.map((path) => path.map(toMask));
  paths.sort((a, b) => b.length - a.length);
  return { start: toMask(root), paths };
}

// ------------------------------------------------------------------------------------ the try-on point

export interface TryOnPointOptions {
  /** The point lies at least this far along the path from its start (mask px): clear of the wrist crease. */
  minDistance: number;
  /** Half-width of the tangent's fit window, in path points either side of the point (default 10). */
  tangentWindow?: number;
  /**
   * Ranks the candidates (one per path that has a qualifying point); the highest wins. Default: how
   * directly the tangent points away from the palm, -tangent . unit(landmark 9 - landmark 0), ties to
   * the longer path.
   */
  score?: (candidate: TryOnPoint) => number;
}

export interface TryOnPoint {
  /** The try-on point, a skeleton pixel (mask px). */
  point: Vec2;
  /** The path it lies on and its index there. */
  path: readonly Vec2[];
  index: number;
  /** Length along the path from its start to the point (mask px; steps of 1 and sqrt 2). */
  distanceAlong: number;
  /** Unit direction of the skeleton at the point, pointing along the path, away from the hand. */
  tangent: Vec2;
}

/**
 * True where point p counts as "away from all other hand landmarks" (the paper's rule, made precise):
 * it is closer to the wrist (landmark 0) than to every other landmark given (1..20), or it lies on the far
 * side of the wrist from the palm: (p - landmark 0) . (landmark 9 - landmark 0) < 0, landmark 9 being the
 * middle finger's MCP. The second clause keeps points on a short, wide forearm behind the wrist that a
 * thumb landmark near the wrist would otherwise veto.
 */
export function awayFromHand(p: Vec2, landmarks: readonly Vec2[]): boolean {
  const w = landmarks[0];
  if (!w) return false;
  const mcp = landmarks[9];
  if (mcp && (p.x - w.x) * (mcp.x - w.x) + (p.y - w.y) * (mcp.y - w.y) < 0) return true;
  const d0 = (p.x - w.x) ** 2 + (p.y - w.y) ** 2;
  for (let k = 1; k < landmarks.length; k++) {
    const q = landmarks[k]!;
    if ((p.x - q.x) ** 2 + (p.y - q.y) ** 2 <= d0) return false;
  }
  return true;
}

/**
 * Unit tangent of a path at `index`: the principal axis (least squares / PCA) of the points within
 * `half` points either side, signed to point along the path. A fit rather than a neighbour difference
 * because single skeleton steps only take 8 directions.
 */
export function pathTangent(path: readonly Vec2[], index: number, half = 10): Vec2 {
  const lo = Math.max(0, index - half), hi = Math.min(path.length - 1, index + half);
  if (hi <= lo) return { x: 0, y: 0 };
  let mx = 0, my = 0;
  for (let k = lo; k <= hi; k++) {
    mx += path[k]!.x;
    my += path[k]!.y;
  }
  const m = hi - lo + 1;
  mx /= m;
  my /= m;
  let sxx = 0, sxy = 0, syy = 0;
  for (let k = lo; k <= hi; k++) {
    const dx = path[k]!.x - mx, dy = path[k]!.y - my;
    sxx += dx * dx;
    sxy += dx * dy;
    syy += dy * dy;
  }
  const theta = 0.5 * Math.atan2(2 * sxy, sxx - syy);
  let tx = Math.cos(theta), ty = Math.sin(theta);
  const ax = path[hi]!.x - path[lo]!.x, ay = path[hi]!.y - path[lo]!.y;
  if (tx * ax + ty * ay < 0) {
    tx = -tx;
    ty = -ty;
  }
  return { x: tx, y: ty };
}

/**
 * The paper's try-on point: walking each path from the wrist, the first point that is away from the hand
 * (`awayFromHand`) and at least `minDistance` along the path; of the paths that have one, the best by
 * `score` (default: the branch leaving the palm most directly, i.e. the forearm). `landmarks` are the 21
 * hand landmarks in mask px, like the paths (from `walkSkeleton` started at landmark 0). Null when no path
 * qualifies (the skeleton too short, or all of it among the fingers).
 */
export function pickTryOnPoint(paths: readonly (readonly Vec2[])[], landmarks: readonly Vec2[], options: TryOnPointOptions): TryOnPoint | null {
  const half = options.tangentWindow ?? 10;
  const w = landmarks[0], mcp = landmarks[9];
  let palm: Vec2 | null = null;
  if (w && mcp) {
    const len = Math.hypot(mcp.x - w.x, mcp.y - w.y);
    if (len > 0) palm = { x: (mcp.x - w.x) / len, y: (mcp.y - w.y) / len };
  }
  const score = options.score ?? ((c: TryOnPoint) => (palm ? -(c.tangent.x * palm.x + c.tangent.y * palm.y) : 0));
  let best: TryOnPoint | null = null, bestScore = -Infinity;
  for (const path of paths) {
    let along = 0;
    for (let k = 0; k < path.length; k++) {
      if (k > 0) along += Math.hypot(path[k]!.x - path[k - 1]!.x, path[k]!.y - path[k - 1]!.y);
      if (along < options.minDistance || !awayFromHand(path[k]!, landmarks)) continue;
      const candidate: TryOnPoint = { point: path[k]!, path, index: k, distanceAlong: along, tangent: pathTangent(path, k, half) };
      const sc = score(candidate);
      if (sc > bestScore || (sc === bestScore && best && path.length > best.path.length)) {
        best = candidate;
        bestScore = sc;
      }
      break;
    }
  }
  return best;
}

// --------------------------------------------------------------------------------- the hand's base

export interface HandBaseOptions {
  /** The narrowest width is looked for this far along the path (px, the path's units). */
  searchLength: number;
  /** The base has ended where the width is within this factor of the narrowest (default 1.1). */
  ratio?: number;
  /** Half-width of the tangent's fit window, in path points (default 10). */
  tangentWindow?: number;
  /** The widths are read on this grid at this level (default 0.5, a 0/1 `RoiImage`). */
  threshold?: number;
  /** Cross-sections wider than this (px) are left out (they have run into the other hand or the body). */
  maxHalfWidth?: number;
}

/**
 * Where the hand's base ends along a path that leaves the hand: the first index from `fromIndex` whose
 * cross-section width (median of five, across the path's tangent) is within `ratio` of the narrowest width
 * found within `searchLength` along the path. The silhouette narrows from the heel of the hand (about a palm's
 * width) to the wrist and then stays near that width up the forearm, so this is where the forearm starts.
 * Hand landmark 0 is not always there: on the rendered hand MediaPipe puts it about 24 mm into the palm
 * (docs/items/watch.md). Returns `fromIndex` when no width could be read.
 */
export function handBaseEnd(grid: PixelGrid, path: readonly Vec2[], fromIndex: number, options: HandBaseOptions): number {
  const ratio = options.ratio ?? 1.1;
  const half = options.tangentWindow ?? 10;
  const section: CrossSectionOptions = { threshold: options.threshold ?? 0.5, ...(options.maxHalfWidth !== undefined ? { maxHalfWidth: options.maxHalfWidth } : {}) };
  const widths: { index: number; width: number }[] = [];
  let along = 0;
  for (let i = fromIndex; i < path.length; i++) {
    if (i > fromIndex) along += Math.hypot(path[i]!.x - path[i - 1]!.x, path[i]!.y - path[i - 1]!.y);
    if (along > options.searchLength) break;
    const cut = crossSectionWidth(grid, path[i]!, pathTangent(path, i, half), section);
    if (cut) widths.push({ index: i, width: cut.width });
  }
  if (widths.length < 5) return fromIndex;
  // A median of five: one section through a gap of the mask or along a finger does not end the base.
  const smooth = widths.map((w, k) => {
    const near = widths.slice(Math.max(0, k - 2), Math.min(widths.length, k + 3)).map((v) => v.width).sort((a, b) => a - b);
    return { index: w.index, width: near[near.length >> 1]! };
  });
  const narrowest = Math.min(...smooth.map((w) => w.width));
  return smooth.find((w) => w.width <= ratio * narrowest)!.index;
}

// ------------------------------------------------------------------------------------- cross-section

export interface CrossSectionOptions {
  /**
   * The mask's edge level (default 128, for a 0-255 confidence mask; pass 0.5 for a 0/1 `RoiImage`, whose
   * edge then falls on the pixel boundary).
   */
  threshold?: number;
  /** Sampling step along the normal, px (default 0.5; the crossing is then refined by bisection). */
  step?: number;
  /** Give up (null) if an edge is farther than this from the point, px (default: the grid's diagonal). */
  maxHalfWidth?: number;
}

export interface CrossSection {
  /** Width of the mask through the point across the tangent, mask px. */
  width: number;
  /** The edge points on the -normal and +normal sides (normal = tangent turned +90 degrees, (-t.y, t.x)). */
  a: Vec2;
  b: Vec2;
  /** Midway between the edges: the arm's centre across at this point. */
  center: Vec2;
}

/** Bilinear sample of a grid at a mask-px position; outside reads 0. */
function sample(g: PixelGrid, u: number, v: number): number {
  const x = u - (g.x ?? 0), y = v - (g.y ?? 0);
  const i = Math.floor(x), j = Math.floor(y);
  const fx = x - i, fy = y - j;
  const { width, height, data } = g;
  const at = (a: number, b: number): number => (a >= 0 && b >= 0 && a < width && b < height ? data[b * width + a]! : 0);
  return (at(i, j) * (1 - fx) + at(i + 1, j) * fx) * (1 - fy) + (at(i, j + 1) * (1 - fx) + at(i + 1, j + 1) * fx) * fy;
}

/**
 * The wrist's width in the image: from `point` (mask px) along the normal to `tangent`, both ways, to
 * where the mask falls below `threshold`, each edge to sub-pixel precision (bilinear interpolation of the
 * grid, bisected): from the confidence values when given the segmentation mask itself, from the pixel
 * boundaries when given a 0/1 image. Null when the point is not inside the mask, the tangent is zero, or
 * an edge lies beyond `maxHalfWidth`. The caller converts px to mm with the hand's metric scale.
 */
export function crossSectionWidth(grid: PixelGrid, point: Vec2, tangent: Vec2, options: CrossSectionOptions = {}): CrossSection | null {
  const thr = options.threshold ?? 128;
  const step = options.step ?? 0.5;
  const maxHalf = options.maxHalfWidth ?? Math.hypot(grid.width, grid.height) + 2;
  const tl = Math.hypot(tangent.x, tangent.y);
  if (!(tl > 0) || !(step > 0) || sample(grid, point.x, point.y) < thr) return null;
  const nx = -tangent.y / tl, ny = tangent.x / tl;
  const edge = (sign: number): number | null => {
    const at = (t: number): number => sample(grid, point.x + sign * t * nx, point.y + sign * t * ny);
    let inside = 0;
    for (let t = step; ; t += step) {
      if (t > maxHalf + step) return null;
      if (at(t) < thr) {
        let lo = inside, hi = t;
        for (let k = 0; k < 20; k++) {
          const mid = 0.5 * (lo + hi);
          if (at(mid) >= thr) lo = mid;
          else hi = mid;
        }
        const e = 0.5 * (lo + hi);
        return e <= maxHalf ? e : null;
      }
      inside = t;
    }
  };
  const ta = edge(-1), tb = edge(1);
  if (ta === null || tb === null) return null;
  const a = { x: point.x - ta * nx, y: point.y - ta * ny }, b = { x: point.x + tb * nx, y: point.y + tb * ny };
  return { width: ta + tb, a, b, center: { x: 0.5 * (a.x + b.x), y: 0.5 * (a.y + b.y) } };
}
