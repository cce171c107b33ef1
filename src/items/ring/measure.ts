/**
 * The finger's breadth at the ring position, from an image: cross-sections perpendicular to the proximal
 * phalanx (in the image), each with a sub-pixel edge on either side, the median of many. Pure: the image
 * is a `GrayImage` (the hand's grey crop, or the person mask as a 0-255 image), so it runs in Node.
 *
 * Each section is sampled every 0.25 px across the finger (bilinear; three parallel lines 0.75 px apart
 * averaged, then smoothed with a 1 px Gaussian), differentiated, and on each side of the phalanx's centre
 * line the edge is the first gradient peak outwards (from 0.35 to 1.7 expected half-breadths) that leads
 * away from the finger's own grey level and reaches half the strongest such peak, so a neighbouring
 * finger's edge further out (which leads back towards the finger's level) is not taken; sub-pixel by a
 * parabola through the peak and its neighbours. Sections with a weak edge, or whose breadth is more
 * than 35 % off the median, are dropped. A mask is read the same way (its confidence falls from 255 to 0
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
  /** Minimum edge gradient, grey levels per source px (default 3; a mask: 12). */
  minGradient?: number;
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

/**
 * Measures the breadth of the finger whose proximal phalanx runs from `mcp` to `pip` (source px). Returns
 * null when fewer than 5 sections give two clear edges (the finger is off the image, blurred, or merged
 * with its neighbours).
 */
export function measureBreadth(img: GrayImage, mcp: Vec2, pip: Vec2, o: BreadthOptions): BreadthMeasure | null {
  const S = sampler(img);
  const len = Math.hypot(pip.x - mcp.x, pip.y - mcp.y);
  if (!(len > 4) || !(o.expectedHalfPx > 2)) return null;
  const u = { x: (pip.x - mcp.x) / len, y: (pip.y - mcp.y) / len };
  const n = { x: -u.y, y: u.x };
  const count = o.sections ?? 17;
  const from = o.from ?? 0.2, to = o.to ?? 0.5;
  const minGrad = o.minGradient ?? 3;
  const step = 0.25;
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
  const widths: number[] = [];
  const edges: { left: Vec2; right: Vec2 }[] = [];
  for (let s = 0; s < count; s++) {
    const t = count === 1 ? (from + to) / 2 : from + ((to - from) * s) / (count - 1);
    const c = { x: mcp.x + u.x * len * t, y: mcp.y + u.y * len * t };
    let ok = true;
    for (let k = 0; k < N && ok; k++) {
      const d = (k - m) * step;
      let sum = 0;
      for (const off of [-0.75, 0, 0.75]) {
        const val = S.at(c.x + n.x * d + u.x * off, c.y + n.y * d + u.y * off);
        if (Number.isNaN(val)) { ok = false; break; }
        sum += val;
      }
      raw[k] = sum / 3;
    }
    if (!ok) continue;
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
    const inner = Math.round((0.35 * o.expectedHalfPx) / step);
    // The finger's own grey level: the profile's mean within a fifth of a half-breadth of the centre line.
    const core = Math.max(1, Math.round((0.2 * o.expectedHalfPx) / step));
    let c0 = 0;
    for (let k = m - core; k <= m + core; k++) c0 += prof[k]!;
    c0 /= 2 * core + 1;
    const delta = Math.max(2, Math.round(1.5 / step));
    // On each side: of the gradient peaks outwards from the centre line that lead away from the finger's
    // grey level (the level beyond differs more from it than the level before: a dark gap's far side,
    // where a neighbouring finger begins, leads back towards it and is not the finger's edge), the first
    // that reaches half the strongest such peak; sub-pixel by a parabola.
    const edge = (dir: 1 | -1): number | null => {
      const peaks: number[] = [];
      let best = 0;
      for (let k = m + dir * inner; k > 1 && k < N - 2; k += dir) {
        const g = Math.abs(grad[k]!);
        if (g < Math.abs(grad[k - 1]!) || g < Math.abs(grad[k + 1]!)) continue;
        const before = prof[Math.max(0, Math.min(N - 1, k - dir * delta))]!;
        const beyond = prof[Math.max(0, Math.min(N - 1, k + dir * delta))]!;
        if (!(Math.abs(beyond - c0) > Math.abs(before - c0))) continue;
        peaks.push(k);
        best = Math.max(best, g);
      }
      if (best < minGrad) return null;
      const bestK = peaks.find((k) => Math.abs(grad[k]!) >= 0.5 * best);
      if (bestK === undefined) return null;
      const a = Math.abs(grad[bestK - 1]!), b = Math.abs(grad[bestK]!), cc = Math.abs(grad[bestK + 1]!);
      const den = a - 2 * b + cc;
      const off = den < 0 ? (0.5 * (a - cc)) / den : 0;
      return (bestK + Math.max(-0.5, Math.min(0.5, off)) - m) * step;
    };
    const r = edge(1), l = edge(-1);
    if (r === null || l === null) continue;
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
  return { breadthPx: med, spreadPx: spread, sections: ws.length, across: n, edges: keep.map((k) => edges[k.i]!), pixelPitch: S.pitch };
}

/**
 * A length across the image at depth `depthMm`, from px to mm: `px` along the image direction `dir` (unit)
 * is (px dir.x Z / fx, px dir.y Z / fy) in the plane at that depth.
 */
export function pxToMm(px: number, dir: Vec2, depthMm: number, K: Intrinsics): number {
  return px * depthMm * Math.hypot(dir.x / K.fx, dir.y / K.fy);
}
