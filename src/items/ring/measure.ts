/**
 * The finger's breadth at the ring position, from an image: cross-sections perpendicular to the proximal
 * phalanx (in the image), each with a sub-pixel edge on either side, the median of many. Pure: the image
 * is a `GrayImage` (the hand's grey crop, or the person mask as a 0-255 image), so it runs in Node.
 *
 * Each section is sampled every 0.25 px across the finger (bilinear; three parallel lines 0.75 px apart
 * averaged, then smoothed with a 1 px Gaussian), differentiated, and on each side of the phalanx's centre
 * line the edge is the strongest gradient peak outwards, from 0.35 expected half-breadths to whichever
 * comes first of 1.7 half-breadths and just past halfway to the neighbouring finger's centre line (its
 * MCP-PIP line, where the caller gives one): a neighbour's edge lies beyond that halfway point when the
 * fingers are apart, and fingers that touch meet at about it. Sub-pixel by a parabola through the peak and
 * its neighbours; where fingers touch, the contact line: the darkest point of a narrow crease whose two
 * flanks are both strong edges. Why the strongest and not the first: a lit finger darkens gently towards
 * its sides (its own shading, a few grey levels per px), and the background beside it can be as bright as
 * the finger's middle, so no rule on grey levels alone tells the silhouette's step from the shading; the
 * step is the stronger. Sections with a weak edge, or whose breadth is more than 35 % off the median, are
 * dropped. A mask is read the same way (its confidence falls from 255 to 0
 * across the edge), with its resolution limit: a 256 px mask of a 1280 px frame has 5-px cells.
 */
import type { GrayImage, Intrinsics, Vec2 } from '../../plugin.js';

export interface BreadthOptions {
  /** Expected half-breadth of the finger in source px (from the hand's depth and an average finger). */
  expectedHalfPx: number;
  /** Section positions along the phalanx, as fractions from the MCP (default 0.2 to 0.5; the ring uses its position - 0.05 to + 0.2). */
  from?: number;
  to?: number;
  /** Number of sections (default 17). */
  sections?: number;
  /** Minimum edge gradient, grey levels per source px (default 2: a finger against a background of nearly its own grey; a mask: 12). */
  minGradient?: number;
  /**
   * The neighbouring fingers' centre lines (their MCP and PIP, source px): each side's search ends just
   * past halfway to the nearest one it crosses on that side.
   */
  neighbours?: readonly (readonly [Vec2, Vec2])[];
}

export interface BreadthMeasure {
  /** Median breadth in source px, perpendicular to the phalanx in the image. */
  breadthPx: number;
  /** Robust spread of the sections' breadths (1.4826 x MAD), px. */
  spreadPx: number;
  /** Sections kept. */
  sections: number;
  /** Unit direction across the finger in the image (the sections' direction). */
  across: Vec2;
  /** Each kept section's left and right edge points (source px), for drawing and tests. */
  edges: { left: Vec2; right: Vec2 }[];
  /** Source px per image px (the image's resolution limit). */
  pixelPitch: number;
}

/** Bilinear sample of a GrayImage at a source-frame pixel position; NaN outside. */
function sampler(img: GrayImage): { at(u: number, v: number): number; pitch: number } {
  const s = img.scale ?? 1, x0 = img.x0 ?? 0, y0 = img.y0 ?? 0;
  const { width, height, data } = img;
  return {
    pitch: s,
    at(u, v) {
      const x = (u + 0.5) / s - 0.5 - x0;
      const y = (v + 0.5) / s - 0.5 - y0;
      if (!(x >= 0 && y >= 0 && x <= width - 1 && y <= height - 1)) return NaN;
      const i = Math.min(width - 2, Math.floor(x)), j = Math.min(height - 2, Math.floor(y));
      const fx = x - i, fy = y - j;
      const o = j * width + i;
      const a = data[o]!, b = data[o + 1]!, c = data[o + width]!, d = data[o + width + 1]!;
      return (a * (1 - fx) + b * fx) * (1 - fy) + (c * (1 - fx) + d * fx) * fy;
    },
  };
}

const median = (v: number[]): number => {
  const s = [...v].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m]! : (s[m - 1]! + s[m]!) / 2;
};

/** One cross-section: the signed offsets of the finger's two edges from the centre line (source px) and their gradients. */
export interface Section {
  /** The section's centre on the MCP-PIP line (source px). */
  centre: Vec2;
  /** Edge offsets along `across` (left negative), null where that side has no clear edge. */
  left: number | null;
  right: number | null;
  /** The edges' gradient magnitudes, grey levels per source px (0 where none). */
  leftGradient: number;
  rightGradient: number;
}

/**
 * The cross-section reader behind `measureBreadth` (see the module comment), for sections at any fraction
 * t of the way from `mcp` to `pip` (t < 0 lies proximal of the MCP landmark, towards the palm), sampled every
 * `sampleStep` source px across (0.25 for the breadth's sub-pixel edges). Null when the phalanx or the
 * expected breadth is too small to read.
 */
export function sectionReader(
  img: GrayImage, mcp: Vec2, pip: Vec2, o: Omit<BreadthOptions, 'from' | 'to' | 'sections'>, sampleStep = 0.25,
): { across: Vec2; lengthPx: number; pixelPitch: number; at(t: number): Section | null } | null {
  const S = sampler(img);
  const len = Math.hypot(pip.x - mcp.x, pip.y - mcp.y);
  if (!(len > 4) || !(o.expectedHalfPx > 2)) return null;
  const u = { x: (pip.x - mcp.x) / len, y: (pip.y - mcp.y) / len };
  const n = { x: -u.y, y: u.x };
  const minGrad = o.minGradient ?? 2;
  const step = sampleStep;
  const reach = 1.7 * o.expectedHalfPx;
  const m = Math.ceil(reach / step);
  const N = 2 * m + 1;
  // Gaussian smoothing kernel, sigma 1 source px (or one image px of a coarser image).
  const sigma = Math.max(1, 0.5 * S.pitch) / step;
  const kr = Math.ceil(2.5 * sigma);
  const kernel: number[] = [];
  for (let k = -kr; k <= kr; k++) kernel.push(Math.exp(-(k * k) / (2 * sigma * sigma)));
  const ksum = kernel.reduce((a, b) => a + b, 0);
  const raw = new Float64Array(N), prof = new Float64Array(N), grad = new Float64Array(N);
  const inner = Math.round((0.35 * o.expectedHalfPx) / step);
  // A crease's flanks lie about two blur widths apart (the 1 px smoothing and the image's own blur: up to
  // 3.5 px); a gap of 4 px with background between is wider.
  const creaseWidth = Math.max(3.6, 0.15 * o.expectedHalfPx) / step;
  /** Sub-pixel offset of the maximum of v at k, by a parabola through k - 1, k and k + 1 (within half a sample). */
  const parabola = (v: (k: number) => number, k: number): number => {
    const a = v(k - 1), b = v(k), cc = v(k + 1);
    const den = a - 2 * b + cc;
    return den < 0 ? Math.max(-0.5, Math.min(0.5, (0.5 * (a - cc)) / den)) : 0;
  };
  // How far a side's search may reach from the section's centre c (in samples): just past halfway to the
  // nearest neighbouring centre line the section's line crosses on that side (a twentieth of a half-breadth
  // past: fingers that touch meet within about that of halfway, and a neighbour 4 px away begins beyond it).
  const sideLimit = (c: Vec2, dir: 1 | -1): number => {
    let d = reach;
    for (const [p, q] of o.neighbours ?? []) {
      const e = { x: q.x - p.x, y: q.y - p.y };
      const den = n.x * e.y - n.y * e.x;
      if (Math.abs(den) < 1e-9) continue;
      // c + n t = p + e s: t is the signed distance to the neighbour's line along the section, s where it
      // meets that line (0 at its MCP, 1 at its PIP; only near the phalanx itself does the neighbour lie there).
      const t = ((p.x - c.x) * e.y - (p.y - c.y) * e.x) / den;
      const sAt = ((p.x - c.x) * n.y - (p.y - c.y) * n.x) / den;
      if (t * dir > 0 && sAt >= -0.5 && sAt <= 1.5) d = Math.min(d, Math.abs(t) / 2 + 0.05 * o.expectedHalfPx);
    }
    return Math.max(d, 0.5 * o.expectedHalfPx) / step;
  };
  const at = (t: number): Section | null => {
    const c = { x: mcp.x + u.x * len * t, y: mcp.y + u.y * len * t };
    for (let k = 0; k < N; k++) {
      const d = (k - m) * step;
      let sum = 0;
      for (const off of [-0.75, 0, 0.75]) {
        const val = S.at(c.x + n.x * d + u.x * off, c.y + n.y * d + u.y * off);
        if (Number.isNaN(val)) return null;
        sum += val;
      }
      raw[k] = sum / 3;
    }
    for (let k = 0; k < N; k++) {
      let acc = 0, w = 0;
      for (let j = -kr; j <= kr; j++) {
        const q = k + j;
        if (q < 0 || q >= N) continue;
        acc += raw[q]! * kernel[j + kr]!;
        w += kernel[j + kr]!;
      }
      prof[k] = acc / (w || ksum);
    }
    for (let k = 1; k < N - 1; k++) grad[k] = (prof[k + 1]! - prof[k - 1]!) / (2 * step);
    const edge = (dir: 1 | -1, limit: number): { at: number; gradient: number } | null => {
      // Fingers that touch meet at a dark crease: a darkening and a brightening, both strong, close together.
      // The strongest of the two is either flank; the contact line is the crease's darkest point. The far
      // flank may lie a little past the limit (the contact line is at about the limit).
      const peaks: number[] = [];
      let bestK = -1, best = 0;
      for (let k = m + dir * inner; k > 1 && k < N - 2 && Math.abs(k - m) <= limit + creaseWidth; k += dir) {
        const g = Math.abs(grad[k]!);
        if (g < Math.abs(grad[k - 1]!) || g < Math.abs(grad[k + 1]!)) continue;
        peaks.push(k);
        if (g > best && Math.abs(k - m) <= limit) { best = g; bestK = k; }
      }
      if (best < minGrad || bestK < 0) return null;
      // The other flank: the strongest peak of the opposite sense within a crease's width (outwards of a
      // darkening, inwards of a brightening).
      const darkens = dir * grad[bestK]! < 0;
      let other = -1;
      for (const k of peaks) {
        const outwards = dir * (k - bestK);
        if (k === bestK || (darkens ? outwards <= 0 : outwards >= 0) || Math.abs(k - bestK) > creaseWidth) continue;
        if ((dir * grad[k]! > 0) !== darkens || Math.abs(grad[k]!) < 0.5 * best) continue;
        if (other < 0 || Math.abs(grad[k]!) > Math.abs(grad[other]!)) other = k;
      }
      if (other >= 0) {
        const [k1, k2] = darkens ? [bestK, other] : [other, bestK];
        let km = k1;
        for (let k = k1; k !== k2; k += dir) if (prof[k]! < prof[km]!) km = k;
        if (km !== k1) return { at: (km + parabola((k) => -prof[k]!, km) - m) * step, gradient: best };
      }
      return { at: (bestK + parabola((k) => Math.abs(grad[k]!), bestK) - m) * step, gradient: best };
    };
    const r = edge(1, sideLimit(c, 1)), l = edge(-1, sideLimit(c, -1));
    return { centre: c, left: l?.at ?? null, right: r?.at ?? null, leftGradient: l?.gradient ?? 0, rightGradient: r?.gradient ?? 0 };
  };
  return { across: n, lengthPx: len, pixelPitch: S.pitch, at };
}

/**
 * Measures the breadth of the finger whose proximal phalanx runs from `mcp` to `pip` (source px). Returns
 * null when fewer than 5 sections give two clear edges (the finger is off the image, blurred, or merged
 * with its neighbours).
 */
export function measureBreadth(img: GrayImage, mcp: Vec2, pip: Vec2, o: BreadthOptions): BreadthMeasure | null {
  const reader = sectionReader(img, mcp, pip, o);
  if (!reader) return null;
  const n = reader.across;
  const count = o.sections ?? 17;
  const from = o.from ?? 0.2, to = o.to ?? 0.5;
  const widths: number[] = [];
  const edges: { left: Vec2; right: Vec2 }[] = [];
  for (let s = 0; s < count; s++) {
    const t = count === 1 ? (from + to) / 2 : from + ((to - from) * s) / (count - 1);
    const sec = reader.at(t);
    if (!sec || sec.left === null || sec.right === null) continue;
    const { centre: c, left: l, right: r } = sec;
    widths.push(r - l);
    edges.push({ left: { x: c.x + n.x * l, y: c.y + n.y * l }, right: { x: c.x + n.x * r, y: c.y + n.y * r } });
  }
  if (widths.length < 5) return null;
  const med0 = median(widths);
  const keep = widths.map((w, i) => ({ w, i })).filter(({ w }) => Math.abs(w - med0) <= 0.35 * med0);
  if (keep.length < 5) return null;
  const ws = keep.map((k) => k.w);
  const med = median(ws);
  const spread = 1.4826 * median(ws.map((w) => Math.abs(w - med)));
  return { breadthPx: med, spreadPx: spread, sections: ws.length, across: n, edges: keep.map((k) => edges[k.i]!), pixelPitch: reader.pixelPitch };
}

/**
 * A length across the image at depth `depthMm`, from px to mm: `px` along the image direction `dir` (unit)
 * is (px dir.x Z / fx, px dir.y Z / fy) in the plane at that depth.
 */
export function pxToMm(px: number, dir: Vec2, depthMm: number, K: Intrinsics): number {
  return px * depthMm * Math.hypot(dir.x / K.fx, dir.y / K.fy);
}
