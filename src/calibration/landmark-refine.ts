/**
 * Landmark refinement on the image, for calibration.
 *
 * MediaPipe's 2D hand landmarks are regressed, not measured: on a tilted hand they show less
 * foreshortening than there is, by a few pixels that grow with the tilt, and that bias goes straight into
 * the focal length. Where the hand has texture (skin creases, nails, a printed hand), the same surface point
 * can instead be followed from view to view by matching image patches: the point under each landmark in a
 * reference view is found in every other view by normalised cross-correlation of the reference patch,
 * warped by a local affine map fitted to the tracked landmarks around it (weighted by distance), searched
 * around the predicted position, with a sub-pixel peak. A view too oblique to the reference is reached
 * from an already matched view closer to it in pose.
 *
 * The result is per view and landmark: a refined pixel position, or NaN where the match is not trusted
 * (too little texture in both directions, a weak or clipped correlation peak). Landmarks that match in too
 * few views are reported as not refined; the caller decides what to use. Pure TypeScript, no DOM.
 */
import { bilinear } from '../math/bilinear.js';
import { choleskyInPlace, choleskySolveInPlace, det3, inverse3 } from '../math/linalg.js';
import type { GrayImage } from '../math/types.js';

export type { GrayImage };

export interface RefineOptions {
  /** Smallest normalised cross-correlation accepted. Default 0.8. */
  minCorrelation?: number;
  /** Smallest eigenvalue of the reference patch's mean gradient structure tensor, (grey levels / px)^2, at the working pyramid level. Default 0.2 (a linear shading gradient gives 0). */
  minTexture?: number;
  /** Largest ratio of the local warp's singular values (reference to view); more oblique views are not matched. Default 2. */
  maxAnisotropy?: number;
  /** Fraction of views in which a landmark must match to count as refined. Default 0.6. */
  minMatchRate?: number;
}

export interface RefineResult {
  /** Per view 2 numbers per point (x0, y0, ...), frame pixels; NaN where not matched. The reference view keeps its points. */
  image: Float64Array[];
  /** Per landmark: matched in at least `minMatchRate` of the views. */
  refined: boolean[];
  /** Per landmark: fraction of the other views in which it matched. */
  matchRate: number[];
  /** Index of the reference view. */
  reference: number;
}

/** Rounds of matching from already matched views (each can reach views the previous one could not). */
const CHAIN_ROUNDS = 3;

/** Bilinear sample in frame coordinates (the crop's offset applied); NaN outside the image. */
const sample = (img: GrayImage, x: number, y: number): number => bilinear(img.data, img.width, img.height, x - (img.x0 ?? 0), y - (img.y0 ?? 0));

/**
 * Local affine map from the reference view's image to view v's around reference point (mx, my): weighted
 * least squares over the tracked correspondences (landmarks and any extra points), weights falling off with the distance from the point
 * (sigma = `sigma` px), so it follows the hand's local plane (palm, a finger) rather than the whole hand.
 * Returns [a, b, tx, c, d, ty] (v = A ref + t) or null when degenerate.
 */
function localAffine(ref: Float64Array, view: Float64Array, mx: number, my: number, sigma: number): number[] | null {
  // Normal equations of [x y 1] rows, shared by the x and y outputs.
  const m = new Float64Array(9);
  const bx = new Float64Array(3);
  const by = new Float64Array(3);
  let used = 0;
  for (let j = 0; j < ref.length / 2; j++) {
    const x = ref[j * 2]!, y = ref[j * 2 + 1]!, u = view[j * 2]!, v = view[j * 2 + 1]!;
    if (Number.isNaN(x) || Number.isNaN(u)) continue;
    const w = Math.exp(-((x - mx) ** 2 + (y - my) ** 2) / (2 * sigma * sigma));
    const row = [x - mx, y - my, 1];
    for (let p = 0; p < 3; p++) {
      bx[p]! += w * row[p]! * u;
      by[p]! += w * row[p]! * v;
      for (let q = 0; q < 3; q++) m[p * 3 + q]! += w * row[p]! * row[q]!;
    }
    used++;
  }
  if (used < 4) return null;
  if (!(Math.abs(det3(m)) > 1e-12)) return null;
  const inv = inverse3(m);
  const sol = (b: Float64Array) => [0, 1, 2].map((p) => inv[p * 3]! * b[0]! + inv[p * 3 + 1]! * b[1]! + inv[p * 3 + 2]! * b[2]!);
  const ax = sol(bx), ay = sol(by);
  return [ax[0]!, ax[1]!, ax[2]!, ay[0]!, ay[1]!, ay[2]!];
}

/** The view whose landmarks cover the largest image area (near and frontal): its patches carry the most texture. */
function chooseReference(observed: readonly Float64Array[]): number {
  let best = 0;
  let bestArea = -Infinity;
  // Area of the palm polygon wrist - index MCP - middle tip - pinky MCP, a proxy for scale x cos(tilt).
  const ring = [0, 5, 12, 17];
  observed.forEach((o, v) => {
    let area = 0;
    for (let k = 0; k < ring.length; k++) {
      const p = ring[k]!, q = ring[(k + 1) % ring.length]!;
      area += o[p * 2]! * o[q * 2 + 1]! - o[q * 2]! * o[p * 2 + 1]!;
    }
    area = Math.abs(area) / 2;
    if (area > bestArea) {
      bestArea = area;
      best = v;
    }
  });
  return best;
}

/** Smallest eigenvalue of the mean structure tensor of a (2h+1)^2 patch (row-major, NaN-free). */
function textureStrength(patch: Float64Array, side: number): number {
  let sxx = 0, sxy = 0, syy = 0, n = 0;
  for (let y = 1; y < side - 1; y++) {
    for (let x = 1; x < side - 1; x++) {
      const gx = (patch[y * side + x + 1]! - patch[y * side + x - 1]!) / 2;
      const gy = (patch[(y + 1) * side + x]! - patch[(y - 1) * side + x]!) / 2;
      sxx += gx * gx;
      sxy += gx * gy;
      syy += gy * gy;
      n++;
    }
  }
  sxx /= n; sxy /= n; syy /= n;
  const tr = sxx + syy;
  const disc = Math.sqrt(Math.max(0, ((sxx - syy) / 2) ** 2 + sxy * sxy));
  return tr / 2 - disc;
}

/**
 * Refines the landmarks of every view against the reference view's by patch matching. Where and how each
 * patch appears in a view is predicted from the tracked landmarks themselves (a local affine map), so no
 * calibration is needed first. `observed`: per view 2 numbers per point, frame pixels: the 21 tracked
 * landmarks (MediaPipe order: the reference view is chosen and the patch size set from them), then any extra
 * points to follow (the solver adds palm points, ./palm-points.ts).
 */
export function refineLandmarks(observed: readonly Float64Array[], images: readonly GrayImage[], options: RefineOptions = {}): RefineResult {
  // Work at the pyramid level where the hand is about 60-120 px from wrist to middle knuckle: texture is
  // then measured at a comparable scale whatever the camera resolution (a magnified, soft image has weak
  // per-pixel gradients) and the search stays small.
  const ref = chooseReference(observed);
  const ref0 = observed[ref]!;
  const span0 = Math.hypot(ref0[18]! - ref0[0]!, ref0[19]! - ref0[1]!);
  // Images may come downsampled already (GrayImage.scale): never work finer than the coarsest of them.
  const have = images.map((img) => Math.round(Math.log2(img.scale ?? 1)));
  let level = Math.max(0, ...have);
  while (span0 / 2 ** level > 120 && level < 3) level++;
  if (level === 0) return refineAtLevel(observed, images, options, ref);
  const k = 2 ** level;
  // Level coordinates of a frame pixel position (pixel-centre convention): (u + 0.5) / k - 0.5.
  const toLevel = (a: Float64Array) => Float64Array.from(a, (u) => (u + 0.5) / k - 0.5);
  const r = refineAtLevel(observed.map(toLevel), images.map((img, v) => downsample(img, level - have[v]!)), options, ref);
  return { ...r, image: r.image.map((a) => Float64Array.from(a, (u) => (u + 0.5) * k - 0.5)) };
}

/** Halves a grey image `times` times (2x2 box filter), keeping frame alignment: the crop origin stays integral. */
export function downsample(img: GrayImage, times: number): GrayImage {
  let cur = img;
  for (let t = 0; t < times; t++) {
    // Start at an even frame pixel so the halved crop's origin is an integer in the halved frame.
    const sx = (cur.x0 ?? 0) % 2 === 0 ? 0 : 1;
    const sy = (cur.y0 ?? 0) % 2 === 0 ? 0 : 1;
    const w = Math.floor((cur.width - sx) / 2);
    const h = Math.floor((cur.height - sy) / 2);
    const data = new Uint8Array(Math.max(0, w * h));
    const d = cur.data;
    for (let y = 0; y < h; y++)
      for (let x = 0; x < w; x++) {
        const o = (sy + 2 * y) * cur.width + sx + 2 * x;
        data[y * w + x] = (d[o]! + d[o + 1]! + d[o + cur.width]! + d[o + cur.width + 1]! + 2) >> 2;
      }
    cur = { width: w, height: h, data, x0: ((cur.x0 ?? 0) + sx) / 2, y0: ((cur.y0 ?? 0) + sy) / 2, scale: (cur.scale ?? 1) * 2 };
  }
  return cur;
}

/** `ref`: the reference view (chosen once by the caller; the choice does not depend on the level). */
function refineAtLevel(observed: readonly Float64Array[], images: readonly GrayImage[], options: RefineOptions, ref: number): RefineResult {
  const minCorr = options.minCorrelation ?? 0.8;
  const minTex = options.minTexture ?? 0.2;
  const minRate = options.minMatchRate ?? 0.6;
  const maxAnisotropy = options.maxAnisotropy ?? 2;
  const views = observed.length;
  const refObs = observed[ref]!;
  const n = refObs.length / 2;
  const refImg = images[ref]!;
  // Patch size from the hand's size in the reference view (wrist to middle MCP).
  const span = Math.hypot(refObs[18]! - refObs[0]!, refObs[19]! - refObs[1]!);
  const h = Math.max(5, Math.min(10, Math.round(span * 0.1)));
  const side = 2 * h + 1;
  const refPatch = new Float64Array(side * side);
  const tmpl = new Float64Array(side * side);
  // Template statistics per sampling stride (1: every pixel, 2: every other row and column for the coarse
  // search), set per (view, landmark) before the search.
  const tn = [0, 0, 0], tMean = [0, 0, 0], tNorm = [0, 0, 0];
  const prepareTemplate = (): boolean => {
    for (const st of [1, 2]) {
      let sa = 0, saa = 0, n = 0;
      for (let y = 0; y < side; y += st)
        for (let x = 0; x < side; x += st) {
          const a = tmpl[y * side + x]!;
          if (Number.isNaN(a)) return false;
          sa += a; saa += a * a; n++;
        }
      tn[st] = n;
      tMean[st] = sa / n;
      tNorm[st] = saa - sa * (sa / n);
      if (!(tNorm[st]! > 1e-6)) return false;
    }
    return true;
  };
  /** Normalised cross-correlation of the template with the window centred at frame pixel (qx, qy); -1 when outside. */
  const ncc = (img: GrayImage, qx: number, qy: number, st = 1): number => {
    const x0 = qx - h - (img.x0 ?? 0);
    const y0 = qy - h - (img.y0 ?? 0);
    if (x0 < 0 || y0 < 0 || x0 + side > img.width || y0 + side > img.height) return -1;
    const d = img.data;
    const w = img.width;
    let sb = 0, sbb = 0, sab = 0;
    for (let y = 0; y < side; y += st) {
      const row = (y0 + y) * w + x0;
      const trow = y * side;
      for (let x = 0; x < side; x += st) {
        const b = d[row + x]!;
        sb += b; sbb += b * b; sab += tmpl[trow + x]! * b;
      }
    }
    const vb = sbb - (sb * sb) / tn[st]!;
    if (!(vb > 1e-6)) return -1;
    return (sab - tMean[st]! * sb) / Math.sqrt(tNorm[st]! * vb);
  };
  /**
   * Affine Lucas-Kanade of the reference patch into view `img`: position c + M o for reference offsets o,
   * starting at centre (x0, y0) and linear part m0; minimises sum (I(c + M o) - g T(o) - b)^2 with gain g and
   * offset b re-fitted each step. Refining M too removes the bias a slightly wrong warp leaves on c.
   * Returns the refined centre, or null when it does not settle within 1.5 px.
   */
  const vals = new Float64Array(side * side * 3);
  const lucasKanade = (img: GrayImage, x0: number, y0: number, m0: readonly number[]): [number, number] | null => {
    let cx = x0, cy = y0;
    const M = m0.slice();
    const JtJ = new Float64Array(36);
    const Jtr = new Float64Array(6);
    const row = new Float64Array(6);
    for (let it = 0; it < 8; it++) {
      let st = 0, stt = 0, si = 0, sti = 0, n = 0;
      for (let yy = 0; yy < side; yy++)
        for (let xx = 0; xx < side; xx++) {
          const k = yy * side + xx;
          const ox = xx - h, oy = yy - h;
          const sx = cx + M[0]! * ox + M[1]! * oy, sy = cy + M[2]! * ox + M[3]! * oy;
          const c = sample(img, sx, sy);
          const gx = sample(img, sx + 0.5, sy) - sample(img, sx - 0.5, sy);
          const gy = sample(img, sx, sy + 0.5) - sample(img, sx, sy - 0.5);
          if (Number.isNaN(c) || Number.isNaN(gx) || Number.isNaN(gy)) return null;
          vals[k * 3] = c; vals[k * 3 + 1] = gx; vals[k * 3 + 2] = gy;
          const t = refPatch[k]!;
          st += t; stt += t * t; si += c; sti += t * c; n++;
        }
      const den = n * stt - st * st;
      if (!(den > 1e-9)) return null;
      const g = (n * sti - st * si) / den;
      const b0 = (si - g * st) / n;
      JtJ.fill(0);
      Jtr.fill(0);
      for (let yy = 0; yy < side; yy++)
        for (let xx = 0; xx < side; xx++) {
          const k = yy * side + xx;
          const ox = xx - h, oy = yy - h;
          const r = vals[k * 3]! - g * refPatch[k]! - b0;
          const gx = vals[k * 3 + 1]!, gy = vals[k * 3 + 2]!;
          row[0] = gx; row[1] = gy; row[2] = gx * ox; row[3] = gx * oy; row[4] = gy * ox; row[5] = gy * oy;
          for (let p = 0; p < 6; p++) {
            Jtr[p]! -= row[p]! * r;
            for (let q = 0; q <= p; q++) JtJ[p * 6 + q]! += row[p]! * row[q]!;
          }
        }
      for (let p = 0; p < 6; p++) for (let q = p + 1; q < 6; q++) JtJ[p * 6 + q] = JtJ[q * 6 + p]!;
      if (!choleskyInPlace(JtJ, 6)) return null;
      choleskySolveInPlace(JtJ, 6, Jtr);
      const dx = Math.max(-1, Math.min(1, Jtr[0]!)), dy = Math.max(-1, Math.min(1, Jtr[1]!));
      cx += dx; cy += dy;
      M[0]! += Jtr[2]!; M[1]! += Jtr[3]!; M[2]! += Jtr[4]!; M[3]! += Jtr[5]!;
      if (Math.hypot(cx - x0, cy - y0) > 1.5) return null;
      if (Math.hypot(dx, dy) < 0.005) break;
    }
    return [cx, cy];
  };
  /** Anisotropy (ratio of singular values) of the linear part of an affine [a, b, tx, c, d, ty]. */
  const anisotropy = (aff: readonly number[]): number => {
    const [a, b, , c, d] = aff as [number, number, number, number, number, number];
    const det = a * d - b * c;
    const fro = a * a + b * b + c * c + d * d;
    const disc = Math.sqrt(Math.max(0, fro * fro - 4 * det * det));
    return Math.sqrt((fro + disc) / (fro - disc || 1e-12));
  };
  /**
   * Finds the surface point at (sx, sy) of view `src` in view `dst`: the patch around it, warped by the local
   * affine map between the two views' `guide` points, searched within R px of the predicted position by
   * normalised cross-correlation, then refined (affine Lucas-Kanade when `subPixel`). Null when not trusted.
   */
  const mapAt = (guide: readonly Float64Array[], src: number, dst: number, sx: number, sy: number) => localAffine(guide[src]!, guide[dst]!, sx, sy, span * 0.6);
  const matchInto = (
    src: number, sx: number, sy: number, dst: number, guide: readonly Float64Array[], R: number, subPixel: boolean,
    aff = mapAt(guide, src, dst, sx, sy),
  ): [number, number] | null => {
    const srcImg = images[src]!, img = images[dst]!;
    if (!aff) return null;
    const [a, b, tx, c, d, ty] = aff as [number, number, number, number, number, number];
    const det = a * d - b * c;
    if (!(Math.abs(det) > 0.05 && Math.abs(det) < 20)) return null;
    // Too oblique relative to the source view: the patch's appearance changes too much to match reliably.
    if (anisotropy(aff) > maxAnisotropy) return null;
    for (let y = 0; y < side; y++)
      for (let x = 0; x < side; x++) {
        const val = sample(srcImg, sx + x - h, sy + y - h);
        if (Number.isNaN(val)) return null;
        refPatch[y * side + x] = val;
      }
    // Predicted position in view dst (the affine is centred on the source point).
    const px = tx, py = ty;
    const qx = Math.round(px), qy = Math.round(py);
    // Template in view dst's pixel grid, centred on (qx, qy): T(o) = src(s + A^-1 (q + o - p)).
    const ia = d / det, ib = -b / det, ic = -c / det, id = a / det;
    for (let y = 0; y < side; y++)
      for (let x = 0; x < side; x++) {
        const ox = qx + x - h - px, oy = qy + y - h - py;
        tmpl[y * side + x] = sample(srcImg, sx + ia * ox + ib * oy, sy + ic * ox + id * oy);
      }
    if (!prepareTemplate()) return null;
    // Search: coarse grid (step 2), then every pixel around the best, then a parabola per axis.
    let best = -2, bx = 0, by = 0;
    for (let oy = -R; oy <= R; oy += 2)
      for (let ox = -R; ox <= R; ox += 2) {
        const sc = ncc(img, qx + ox, qy + oy, 2);
        if (sc > best) { best = sc; bx = ox; by = oy; }
      }
    const cx0 = bx, cy0 = by;
    best = -2;
    for (let oy = cy0 - 2; oy <= cy0 + 2; oy++)
      for (let ox = cx0 - 2; ox <= cx0 + 2; ox++) {
        const sc = ncc(img, qx + ox, qy + oy);
        if (sc > best) { best = sc; bx = ox; by = oy; }
      }
    if (best < minCorr || Math.abs(bx) >= R || Math.abs(by) >= R) return null;
    const l = ncc(img, qx + bx - 1, qy + by), rr = ncc(img, qx + bx + 1, qy + by);
    const u = ncc(img, qx + bx, qy + by - 1), dd = ncc(img, qx + bx, qy + by + 1);
    const peak = (m1: number, p1: number) => {
      const den = m1 - 2 * best + p1;
      return den < -1e-9 ? Math.max(-0.5, Math.min(0.5, (0.5 * (m1 - p1)) / den)) : 0;
    };
    const x1 = qx + bx + peak(l, rr), y1 = qy + by + peak(u, dd);
    if (!subPixel) return [px + (x1 - qx), py + (y1 - qy)];
    return lucasKanade(img, px + (x1 - qx), py + (y1 - qy), [a, b, c, d]);
  };
  // One matching pass: local affine maps fitted to `guide` (per view, 2 numbers per point), search radius R.
  // Each point is matched from the reference into every view it can be; then, where a view is too oblique
  // to the reference or its match failed, from the already matched view whose local map to it is the least
  // oblique (the same surface point, seen from closer), until no more views match.
  const pass = (guide: readonly Float64Array[], R: number, subPixel: boolean) => {
    const out = observed.map((o, v) => (v === ref ? Float64Array.from(o) : new Float64Array(2 * n).fill(NaN)));
    const matches = new Array<number>(n).fill(0);
    for (let i = 0; i < n; i++) {
      const mx = refObs[i * 2]!, my = refObs[i * 2 + 1]!;
      if (Number.isNaN(mx)) continue;
      // The reference patch must be textured in both directions, or no match can be trusted.
      let inside = true;
      for (let y = 0; y < side && inside; y++)
        for (let x = 0; x < side; x++) {
          const val = sample(refImg, mx + x - h, my + y - h);
          if (Number.isNaN(val)) { inside = false; break; }
          refPatch[y * side + x] = val;
        }
      if (!inside || textureStrength(refPatch, side) < minTex) continue;
      const found = (v: number, p: [number, number] | null) => {
        if (!p) return false;
        out[v]![i * 2] = p[0];
        out[v]![i * 2 + 1] = p[1];
        matches[i]!++;
        return true;
      };
      for (let v = 0; v < views; v++) if (v !== ref) found(v, matchInto(ref, mx, my, v, guide, R, subPixel));
      for (let round = 0; round < CHAIN_ROUNDS; round++) {
        let added = 0;
        for (let v = 0; v < views; v++) {
          if (v === ref || !Number.isNaN(out[v]![i * 2]!)) continue;
          let src = -1, bestAnis = Infinity, bestMap: number[] | null = null;
          for (let w = 0; w < views; w++) {
            if (w === v || Number.isNaN(out[w]![i * 2]!)) continue;
            const aff = mapAt(guide, w, v, out[w]![i * 2]!, out[w]![i * 2 + 1]!);
            const an = aff ? anisotropy(aff) : Infinity;
            if (an < bestAnis) { bestAnis = an; src = w; bestMap = aff; }
          }
          if (src >= 0 && bestAnis <= maxAnisotropy && found(v, matchInto(src, out[src]![i * 2]!, out[src]![i * 2 + 1]!, v, guide, R, subPixel, bestMap))) added++;
        }
        if (!added) break;
      }
    }
    return { out, matches };
  };
  // First pass guided by the tracked landmarks, wide search; the second re-fits the local maps to the
  // matched points (tracked ones where unmatched) and searches close by.
  const first = pass(observed, Math.max(6, h), false);
  const guide = first.out.map((o, v) => Float64Array.from(o, (x, k) => (Number.isNaN(x) ? observed[v]![k]! : x)));
  const { out, matches } = pass(guide, 4, true);
  const matchRate = matches.map((m) => m / Math.max(1, views - 1));
  return { image: out, refined: matchRate.map((r) => r >= minRate), matchRate, reference: ref };
}
