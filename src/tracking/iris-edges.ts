/**
 * Sub-pixel horizontal limbus edges of an iris on the image: the measured ruler behind the iris scale.
 *
 * MediaPipe's iris landmarks are a regression, not a measurement: on a 12-40 px iris they are off by a
 * pixel or more, and the eyelids pull their vertical pair inwards. The scale is the horizontal visible iris
 * diameter (HVID, white to white), so this module finds, on the image, where the dark iris meets the bright
 * sclera on each side of the iris along the eye's horizontal axis:
 *
 * 1. Rows parallel to the axis are sampled (bilinear) across the iris's middle (offsets -0.5 .. 0.5 of the
 *    landmark radius in steps of 0.05), each over +/- 1.6 radii. The rows are closer than the pixels on a
 *    small iris (0.4 px at R = 7.5): in a smile's 7 px lid opening at 640x360, steps of 0.1 left two or three
 *    rows with sclera beside both edges, too few for the colour-checked fit on either of the Obama
 *    portrait's eyes, and the frame took the landmarks' scale (7-8 % large); the finer rows find the
 *    opening's edge rows and fit both eyes within 4 % (docs/scale.md).
 * 2. On each row, each side's edge is a local maximum of the smoothed intensity gradient of the right
 *    sign (bright sclera outside, dark iris inside) within +/- 30 % of the landmark radius of where the
 *    landmarks' circle crosses the row: the strongest after weighting by closeness to that point
 *    (catchlights inside the iris and lid margins beyond the sclera make same-sign edges further away),
 *    located to sub-pixel precision by a parabola through the three gradient samples around it. An edge
 *    counts only with enough contrast (sclera brighter than the iris by `minContrast` grey levels, and at
 *    least half the best step on that side): where a lid, lashes or a lid's shadow cover the sclera it fails.
 *    Where the frame has colour, the pixels outside an edge must also be far less saturated than the skin
 *    around the eye: on a smile's upper rows the bright side is eyelid skin beyond the lashes, not sclera.
 *    A blurred step (erf) fitted to the row samples across the edge gives the edge's blur width.
 * 3. A circle is fitted to the edge points of both sides (algebraic least squares, refitted without the
 *    points far from it): its centre need not be the landmark centre (often a pixel or two off). The
 *    result is its diameter and the two ends of its diameter along the axis (the horizontal diameter).
 *    When neither side's points span 0.3 radii vertically (a squint), the curvature is not seen and
 *    the chords of the rows with both edges are used instead, with the curvature a circle must have
 *    (`chordCircle`). (Half a radius with rows 0.1 radii apart; with twice the points the circle holds at
 *    0.3, and it keeps the one-sided points the chords drop: on the Obama portrait's smile at 1280x720 the
 *    chords drew four of five frames 1.7-2.4 % small, the circle all five 0.03-1.4 % small; docs/scale.md.)
 *    The radius is corrected for the blur: a Gaussian blur of sigma px moves a disc's half-way contour
 *    inwards by sigma^2 / (2 R).
 *    The band of rows is tried at three heights (landmark centre, +/- 0.15 radii) and the trusted fit with
 *    the smallest relative residual kept (a landmark centre off the iris's middle puts rows on a lid).
 * 4. The fit is refused (`ok: false`, with a reason) when either side has too few edge points, when the
 *    points do not lie on a circle (residual), when the centre is far from the landmark centre, when the
 *    edges are blurred past a pixel and a fifth of the radius (out of focus), or when the diameter disagrees with the
 *    landmarks' by more than the bounds; callers then use the landmarks.
 *
 * Pure and small: it runs in the tracking worker on two grey eye crops per frame (well under a millisecond).
 */
import { bilinear } from '../math/bilinear.js';
import type { Vec2 } from '../math/types.js';

/** A grey image whose pixel (i, j) centre lies at (x0 + i, y0 + j) in the coordinates of the points passed in. */
export interface EyeImage {
  width: number;
  height: number;
  data: ArrayLike<number>;
  /**
   * Colour saturation of the same pixels ((max - min) / max of R, G, B, as 0-255), when the caller has colour.
   * It tells sclera (nearly white) from eyelid skin: see `scleraSaturation`.
   */
  saturation?: ArrayLike<number>;
  /**
   * Whether the saturation comes from a dim frame's raw pixels (the light normalisation's gain was above 1: a
   * mean luma under 40 of 255). There the channels of sclera and skin are a few tens of levels, their noise
   * a large part of (max - min) / max, and the colour test fails on real sclera: see `colourNoiseBound`.
   */
  dim?: boolean;
  x0: number;
  y0: number;
}

export interface IrisEdgeOptions {
  /** Row offsets across the axis, in landmark radii (default -0.5 .. 0.5 in steps of 0.05). */
  rows?: readonly number[];
  /** The band of rows is also tried this far (landmark radii) above and below the landmark centre; 0: only around it. */
  bandShift?: number;
  /** Least vertical spread of the edge points (landmark radii, the better side) for the circle's radius to count; below it the chords are used. */
  minCurvatureBand?: number;
  /** Largest offset of the fitted centre row from the landmark centre, in landmark radii. */
  maxCentreShift?: number;
  /** A row's edge needs at least this fraction of the best row's contrast on that side (lids and shadows fail). */
  relativeContrast?: number;
  /** Search window around the landmark edge, in landmark radii (each side). */
  window?: number;
  /** Least sclera-minus-iris step, grey levels (0-255). */
  minContrast?: number;
  /** Least number of edge points on each side (one a row). */
  minRows?: number;
  /**
   * Least spread of each side's edge points across the axis, px. Rows closer than a pixel sample the same
   * pixels (bilinear): on a 16 px iris three rows 0.4 px apart are one row read three times, and one such fit
   * on a dim clip's frame read the iris 9 % small.
   */
  minSpanPx?: number;
  /** Accepted diameter relative to the landmarks' horizontal diameter: [min, max]. */
  landmarkBounds?: readonly [number, number];
  /** Largest RMS row residual of the circle fit, px, and relative to the radius (the larger applies). */
  maxResidualPx?: number;
  maxResidualRel?: number;
  /**
   * Largest edge blur (the fitted step's sigma) relative to the radius, once the blur exceeds `blurFloorPx`.
   * Beyond it the first-order curvature correction no longer holds (-sigma^2 / R^2 is 5 % at 0.22 R and grows
   * fast) and the gradient maximum wanders: an eye out of focus behind a hand held to the camera read 22 %
   * small at 0.25-0.36 R (1.5-2.2 px).
   */
  maxBlurRel?: number;
  /**
   * Blur below this (px) is not held against the radius: up to about a pixel the estimate is mostly the
   * pixels' and the profile sampling's own (0.5 px for a sharp edge), not a defocused eye, and a 4-8 px iris
   * would always exceed 0.22 R.
   */
  blurFloorPx?: number;
  /**
   * With `EyeImage.saturation`: an edge counts only where the pixels just outside it (1-2.5 px) are at most
   * this fraction as saturated as the skin around the eye (the crop's pixels beyond 1.2 landmark radii above
   * and below the centre). Sclera is nearly white; where the lids cover it, a row's bright side is the lid's
   * skin, and the edge there is the lashes', wider than the iris: on a smile's narrow lid opening those
   * rows fitted a circle 5-10 % large whose centre sat above the iris's.
   */
  scleraSaturation?: number;
  /** Skin less saturated than this (0-255) does not tell sclera from skin (a grey image, pale skin under cool light): the test is off. */
  minSkinSaturation?: number;
}

export const IRIS_EDGE_DEFAULTS: Required<IrisEdgeOptions> = {
  rows: Array.from({ length: 21 }, (_, i) => +(-0.5 + 0.05 * i).toFixed(2)),
  bandShift: 0.15,
  minCurvatureBand: 0.3,
  maxCentreShift: 0.35,
  relativeContrast: 0.5,
  window: 0.3,
  minContrast: 12,
  minRows: 3,
  minSpanPx: 1,
  landmarkBounds: [0.72, 1.08],
  maxResidualPx: 0.6,
  maxResidualRel: 0.07,
  maxBlurRel: 0.22,
  blurFloorPx: 1,
  scleraSaturation: 0.5,
  minSkinSaturation: 40,
};

export type IrisEdgeFailure = 'outside' | 'rows' | 'residual' | 'landmarks' | 'blur';

export interface IrisEdgeFit {
  /** Whether the image fit is trusted; otherwise use the landmarks. */
  ok: boolean;
  reason?: IrisEdgeFailure;
  /** Iris diameter along the axis, px (NaN when no fit). */
  diameter: number;
  /** The landmarks' horizontal diameter along the axis, px. */
  landmarkDiameter: number;
  /** Edge points of the fitted horizontal diameter (image coordinates): `a` on the -axis side, `b` on the +axis side. */
  a: Vec2;
  b: Vec2;
  /** Edge points found on the side with fewer (after the contrast test), and kept by the circle fit. */
  rowsFound: number;
  rowsUsed: number;
  /** RMS residual of the kept rows' edges, px. */
  residual: number;
  /** Median sclera-minus-iris step of the kept edges, grey levels. */
  contrast: number;
  /** The edges' blur (Gaussian sigma, px) from the fitted step widths; the diameter is corrected for it. NaN when unknown. */
  blur: number;
  /**
   * Whether this is the fit on grey alone after the colour-checked fit (`scleraSaturation`) failed: its bright
   * side may be a lid's skin, which the colour test refused. The face weighs its two eyes by it when they
   * disagree (face-pose.ts). False when the colour-checked fit was kept, and when there was no colour test
   * (no colour, or skin too grey to tell).
   */
  greyFallback: boolean;
  /**
   * Whether a fallback's colour test ran on a dim frame (`EyeImage.dim`), where it fails on noise as often as on
   * skin: on the dim clip face_thumbsup_dim both eyes fall back on frames whose fits are right. The face
   * believes two agreeing fallbacks only when both are noise-bound (face-pose.ts). False for a kept
   * colour-checked fit.
   */
  colourNoiseBound: boolean;
}

export interface IrisInput {
  /** Iris centre (landmark 468 / 473). */
  centre: Vec2;
  /** The landmarks' horizontal boundary points (469 and 471, or 474 and 476), either order. */
  edgeA: Vec2;
  edgeB: Vec2;
  /** Unit direction of the eye's horizontal axis in the image (for example from one iris centre to the other). */
  axis: Vec2;
}

interface EdgeHit {
  t: number;
  contrast: number;
  /** Blur width of the step along the row (the fitted erf's sigma, px); NaN when the model fit did not converge. */
  width: number;
}

/** Standard normal CDF (Abramowitz-Stegun 7.1.26 erf, |error| < 1.5e-7). */
function normalCdf(z: number): number {
  const x = Math.abs(z) / Math.SQRT2;
  const t = 1 / (1 + 0.3275911 * x);
  const y = 1 - ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t * Math.exp(-x * x);
  return z >= 0 ? 0.5 * (1 + y) : 0.5 * (1 - y);
}

/**
 * Model fit of one edge around its gradient maximum t: the row samples in [t - inner, t + outer] (outward
 * positive) are fitted by a blurred step, level + step * Phi(outward (x - t0) / s), by damped Gauss-Newton
 * on (level, step, t0, s). The fitted width s is the edge's blur along the row, which the curvature
 * correction needs (see fitIrisEdges). Null when the fit does not converge to a plausible step.
 */
function refineEdge(p: Float64Array, span: number, t: number, outward: 1 | -1, inner: number, outer: number): { t: number; width: number } | null {
  const xs: number[] = [], ys: number[] = [];
  for (let d = -inner; d <= outer + 1e-9; d += STEP) {
    const x = t + outward * d;
    const v = p[Math.round((x + span) / STEP)];
    if (v === undefined || !Number.isFinite(v)) return null;
    xs.push(outward * (Math.round((x + span) / STEP) * STEP - span - t));
    ys.push(v);
  }
  const n = xs.length;
  if (n < 6) return null;
  // Start: levels from the window's ends, t0 at the gradient maximum, s 1 px.
  const lo = ys.slice(0, 3).reduce((a, b) => a + b, 0) / 3, hi = ys.slice(-3).reduce((a, b) => a + b, 0) / 3;
  let q = [lo, hi - lo, 0, 1];
  const residuals = (a: number[]) => xs.map((x, i) => a[0]! + a[1]! * normalCdf((x - a[2]!) / a[3]!) - ys[i]!);
  const cost = (a: number[]) => residuals(a).reduce((sum, r) => sum + r * r, 0);
  let c = cost(q), lambda = 1e-3;
  for (let iter = 0; iter < 30; iter++) {
    const r = residuals(q);
    // Analytic Jacobian.
    const J = xs.map((x) => {
      const z = (x - q[2]!) / q[3]!;
      const phi = Math.exp(-0.5 * z * z) / Math.sqrt(2 * Math.PI);
      return [1, normalCdf(z), (-q[1]! * phi) / q[3]!, (-q[1]! * phi * z) / q[3]!];
    });
    const A = Array.from({ length: 16 }, () => 0), g = [0, 0, 0, 0];
    for (let i = 0; i < n; i++) for (let a = 0; a < 4; a++) {
      g[a]! += J[i]![a]! * r[i]!;
      for (let b = 0; b < 4; b++) A[a * 4 + b]! += J[i]![a]! * J[i]![b]!;
    }
    let improved = false;
    for (let tries = 0; tries < 8 && !improved; tries++) {
      const M = A.slice();
      for (let a = 0; a < 4; a++) M[a * 5]! *= 1 + lambda;
      const step = solve4(M, g.map((v) => -v));
      if (!step) { lambda *= 10; continue; }
      const next = q.map((v, k) => v + step[k]!);
      next[3] = Math.max(0.2, Math.min(6, next[3]!));
      const cn = cost(next);
      if (cn < c) {
        const moved = Math.max(...step.map(Math.abs));
        q = next; c = cn; lambda = Math.max(1e-6, lambda / 3); improved = true;
        if (moved < 1e-4) iter = 99;
      } else lambda *= 10;
    }
    if (!improved) break;
  }
  // A plausible step: brighter outside, its centre inside the window, not wider than the window.
  if (!(q[1]! > 0 && Math.abs(q[2]!) <= 1.5 && q[2]! > -inner && q[2]! < outer && q[3]! < Math.max(inner, outer))) return null;
  return { t: t + outward * q[2]!, width: q[3]! };
}

/** Solves the 4x4 system m x = rhs (row-major m) by Gaussian elimination with partial pivoting; null when singular. */
function solve4(m: number[], rhs: number[]): number[] | null {
  const a = [0, 1, 2, 3].map((i) => [...m.slice(i * 4, i * 4 + 4), rhs[i]!]);
  for (let col = 0; col < 4; col++) {
    let piv = col;
    for (let r = col + 1; r < 4; r++) if (Math.abs(a[r]![col]!) > Math.abs(a[piv]![col]!)) piv = r;
    if (!(Math.abs(a[piv]![col]!) > 1e-12)) return null;
    [a[col], a[piv]] = [a[piv]!, a[col]!];
    for (let r = 0; r < 4; r++) {
      if (r === col) continue;
      const f = a[r]![col]! / a[col]![col]!;
      for (let k = col; k < 5; k++) a[r]![k]! -= f * a[col]![k]!;
    }
  }
  return a.map((row, i) => row[4]! / row[i]!);
}

const STEP = 0.5;

/** Intensity profile along `axis` through `origin`, t from -span to span at STEP px; NaN off the image. */
function profile(img: EyeImage, origin: Vec2, axis: Vec2, span: number): Float64Array {
  const n = Math.floor((2 * span) / STEP) + 1;
  const out = new Float64Array(n);
  for (let i = 0; i < n; i++) {
    const t = -span + i * STEP;
    out[i] = bilinear(img.data, img.width, img.height, origin.x + t * axis.x - img.x0, origin.y + t * axis.y - img.y0);
  }
  return out;
}

/** Mean of the profile samples from `from` to `to` px outward of t (NaN where none is on the image). */
function meanAlong(p: Float64Array, span: number, t: number, outward: 1 | -1, from: number, to: number): number {
  let sum = 0, count = 0;
  for (let d = from; d <= to + 1e-9; d += STEP) {
    const v = p[Math.round((t + outward * d + span) / STEP)];
    if (v !== undefined && Number.isFinite(v)) { sum += v; count++; }
  }
  return count ? sum / count : NaN;
}

/**
 * The edge on one side: among the gradient values with the sign that means "brighter outside" in
 * [lo, hi] (t values), the one that is strongest after weighting by closeness to the landmark edge `prior`
 * (Gaussian, `sigma` px): a catchlight inside the iris or the lid beyond the sclera makes edges of the same
 * sign further away. Only candidates that `accept` (sclera outside, when colour tells) count. Sub-pixel by a
 * parabola through the gradient around that sample; null without enough contrast.
 */
function findEdge(
  p: Float64Array, span: number, lo: number, hi: number, outward: 1 | -1, minContrast: number, radius: number, prior: number, sigma: number,
  accept: (t: number) => boolean = () => true,
): EdgeHit | null {
  const n = p.length;
  // [1 2 1] smoothing, then a central difference over +/- 1 px (two samples each way).
  const s = new Float64Array(n).fill(NaN);
  for (let i = 1; i < n - 1; i++) s[i] = (p[i - 1]! + 2 * p[i]! + p[i + 1]!) / 4;
  const g = (i: number) => (i >= 3 && i < n - 3 ? (s[i + 2]! - s[i - 2]!) * outward : NaN);
  const i0 = Math.max(3, Math.ceil((lo + span) / STEP));
  const i1 = Math.min(n - 4, Math.floor((hi + span) / STEP));
  let best = -1, bestScore = 0;
  for (let i = i0; i <= i1; i++) {
    const v = g(i);
    if (!(Number.isFinite(v) && v > 0)) continue;
    // Local maxima only: the sub-pixel step needs a peak.
    if (!(v >= (g(i - 1) || 0) && v >= (g(i + 1) || 0))) continue;
    const d = (-span + i * STEP - prior) / sigma;
    const score = v * Math.exp(-0.5 * d * d);
    if (score > bestScore && accept(-span + i * STEP)) { bestScore = score; best = i; }
  }
  if (best < 0) return null;
  const gm = g(best - 1), g0 = g(best), gp = g(best + 1);
  let offset = 0;
  if (Number.isFinite(gm) && Number.isFinite(gp)) {
    const den = gm - 2 * g0 + gp;
    if (den < 0) offset = Math.max(-0.5, Math.min(0.5, (0.5 * (gm - gp)) / den));
  }
  const t = -span + (best + offset) * STEP;
  // Contrast: mean intensity outside (sclera) minus inside (iris), 1-3 px from the edge, capped at a third
  // of the radius inside so the pupil does not count as iris on small irises.
  const inner = Math.max(1.5, Math.min(3, radius * 0.3));
  const contrast = meanAlong(p, span, t, outward, 1, 3) - meanAlong(p, span, t, outward, -inner, -1);
  if (!(contrast >= minContrast)) return null;
  // Blur width from a model fit over the iris ring inside (up to 0.35 radii: the pupil starts about
  // 0.5-0.6 radii in) and the sclera outside (up to 0.6 radii or 4 px).
  const refined = refineEdge(p, span, t, outward, Math.max(1.5, 0.35 * radius), Math.max(2.5, Math.min(4, 0.6 * radius)));
  // The edge stays at the gradient maximum: the step's fitted centre was tried as the edge and read real
  // 14 px irises 1-3 % small (business and face-painted photos downscaled, against their labels: the
  // sclera beside a small iris is no plateau, it darkens towards the lids and corners within the window),
  // while the gradient maximum with the curvature correction read them within about 1.5 %. The fitted
  // width is the blur the correction needs.
  return refined ? { t, contrast, width: refined.width } : { t, contrast, width: NaN };
}

/**
 * Horizontal limbus edges of one iris; see the module comment. MediaPipe's iris centre is often a pixel or
 * two above or below the iris's middle on a small iris; the band of rows around it then reaches a lid,
 * whose edges do not lie on the iris's circle and pull the fit (measured on a 16 px iris at 640x480: 8 %
 * wide, RMS residual 0.3 px, against 0.08 px and the right size with the band 1.3 px lower). The band is
 * therefore placed three times, around the landmark centre and +/- `bandShift` radii across the axis, and the
 * trusted fit with the smallest residual (relative to its radius) is kept.
 *
 * With colour (`img.saturation`) only edges with sclera outside them count (`scleraSaturation`). Where that
 * leaves too few rows for a trusted fit, the eye is fitted on grey alone, as without colour: refusing it
 * would leave the face's scale to the other eye alone, and one eye carries the head pose's depth error
 * (the two eyes' errors are opposite and cancel in their mean; docs/scale.md).
 */
export function fitIrisEdges(img: EyeImage, iris: IrisInput, options: IrisEdgeOptions = {}): IrisEdgeFit {
  const o = { ...IRIS_EDGE_DEFAULTS, ...options };
  if (!img.saturation) return fitBands(img, iris, o);
  const checked = fitBands(img, iris, o);
  if (checked.ok) return checked;
  const { saturation: _colour, ...grey } = img;
  const fallback = fitBands(grey, iris, o);
  return fallback.ok ? { ...fallback, greyFallback: true, colourNoiseBound: !!img.dim } : fallback;
}

/** The fit at the three band heights (see fitIrisEdges). */
function fitBands(img: EyeImage, iris: IrisInput, o: Required<IrisEdgeOptions>): IrisEdgeFit {
  const norm = Math.hypot(iris.axis.x, iris.axis.y) || 1;
  const nrm = { x: -iris.axis.y / norm, y: iris.axis.x / norm };
  const r0 = Math.abs((iris.edgeB.x - iris.edgeA.x) * iris.axis.x + (iris.edgeB.y - iris.edgeA.y) * iris.axis.y) / norm / 2;
  const moved = (k: number): IrisInput => {
    const d = { x: k * r0 * nrm.x, y: k * r0 * nrm.y };
    const add = (p: Vec2) => ({ x: p.x + d.x, y: p.y + d.y });
    return { centre: add(iris.centre), edgeA: add(iris.edgeA), edgeB: add(iris.edgeB), axis: iris.axis };
  };
  const centred = fitIrisEdgesOnce(img, iris, o);
  if (!(o.bandShift > 0)) return centred;
  let best = centred;
  for (const k of [-o.bandShift, o.bandShift]) {
    const fit = fitIrisEdgesOnce(img, moved(k), o);
    // The shifted band is judged against the landmark centre, not its own.
    if (!fit.ok) continue;
    const rel = (f: IrisEdgeFit) => f.residual / (f.diameter / 2);
    if (!best.ok || rel(fit) < rel(best)) best = fit;
  }
  return best;
}

/**
 * Median saturation of the crop's pixels more than `beyond` px above or below the line through `centre`
 * along the axis (`nrm` its unit normal): the lids' skin around the eye. NaN without saturation or pixels.
 */
function skinSaturation(img: EyeImage, centre: Vec2, nrm: Vec2, beyond: number): number {
  const sat = img.saturation;
  if (!sat) return NaN;
  const values: number[] = [];
  for (let j = 0; j < img.height; j++) {
    for (let i = 0; i < img.width; i++) {
      const across = (img.x0 + i - centre.x) * nrm.x + (img.y0 + j - centre.y) * nrm.y;
      if (Math.abs(across) > beyond) values.push(sat[j * img.width + i]!);
    }
  }
  if (!values.length) return NaN;
  values.sort((a, b) => a - b);
  return values[values.length >> 1]!;
}

function fitIrisEdgesOnce(img: EyeImage, iris: IrisInput, options: IrisEdgeOptions = {}): IrisEdgeFit {
  const o = { ...IRIS_EDGE_DEFAULTS, ...options };
  const ax = iris.axis;
  const norm = Math.hypot(ax.x, ax.y) || 1;
  const u = { x: ax.x / norm, y: ax.y / norm };
  const nrm = { x: -u.y, y: u.x };
  const c = iris.centre;
  const along = (p: Vec2) => (p.x - c.x) * u.x + (p.y - c.y) * u.y;
  const ta = along(iris.edgeA), tb = along(iris.edgeB);
  const landmarkDiameter = Math.abs(tb - ta);
  const r0 = landmarkDiameter / 2;
  const failed = (reason: IrisEdgeFailure, extra: Partial<IrisEdgeFit> = {}): IrisEdgeFit => ({
    ok: false, reason, diameter: NaN, landmarkDiameter, a: { ...c }, b: { ...c }, rowsFound: 0, rowsUsed: 0, residual: NaN, contrast: NaN, blur: NaN, greyFallback: false, colourNoiseBound: false, ...extra,
  });
  if (!(r0 > 2)) return failed('outside');
  // Landmark edge positions along the axis (-side and +side) relative to the centre.
  const left = Math.min(ta, tb), right = Math.max(ta, tb);
  const mid0 = (left + right) / 2;
  const span = 1.6 * r0 + 3;
  const w = o.window * r0 + 0.75;
  const sigma = 0.2 * r0 + 0.5;
  // Sclera or skin beside an edge (see `scleraSaturation`): the limit on the outside's saturation, when the
  // skin around the eye is saturated enough to tell them apart.
  const skin = skinSaturation(img, c, nrm, 1.2 * r0);
  const maxOutsideSaturation = img.saturation && skin >= o.minSkinSaturation ? o.scleraSaturation * skin : Infinity;
  // Edge points (t along the axis, v across it, relative to the landmark centre) per side.
  let points: { t: number; v: number; side: -1 | 1; contrast: number; width: number }[] = [];
  let offImage = 0;
  for (const rel of o.rows) {
    const v = rel * r0;
    const origin = { x: c.x + v * nrm.x, y: c.y + v * nrm.y };
    const p = profile(img, origin, u, span);
    const within = (t: number) => Number.isFinite(p[Math.round((t + span) / STEP)]!);
    if (!within(left - w - 3) || !within(right + w + 3)) { offImage++; continue; }
    // Where the landmarks' circle crosses this row.
    const half = Math.sqrt(Math.max(0, r0 * r0 - v * v));
    // With colour, an edge candidate counts only with sclera outside it (1-2.5 px out).
    const sp = maxOutsideSaturation < Infinity ? profile({ ...img, data: img.saturation! }, origin, u, span) : null;
    const onSclera = (outward: 1 | -1) => (t: number) => !sp || meanAlong(sp, span, t, outward, 1, 2.5) <= maxOutsideSaturation;
    const l = findEdge(p, span, mid0 - half - w, Math.min(mid0 - half + w, mid0 - 0.4 * r0), -1, o.minContrast, r0, mid0 - half, sigma, onSclera(-1));
    const r = findEdge(p, span, Math.max(mid0 + half - w, mid0 + 0.4 * r0), mid0 + half + w, 1, o.minContrast, r0, mid0 + half, sigma, onSclera(1));
    if (l) points.push({ t: l.t, v, side: -1, contrast: l.contrast, width: l.width });
    if (r) points.push({ t: r.t, v, side: 1, contrast: r.contrast, width: r.width });
  }
  if (offImage === o.rows.length) return failed('outside');
  // Where a lid or its shadow covers the sclera beside the iris the step is weak: keep the edges with at
  // least `relativeContrast` of the best one on their side.
  for (const side of [-1, 1] as const) {
    const best = Math.max(0, ...points.filter((q) => q.side === side).map((q) => q.contrast));
    points = points.filter((q) => q.side !== side || q.contrast >= o.relativeContrast * best);
  }
  const count = (side: number) => points.filter((q) => q.side === side).length;
  const rowsFound = Math.min(count(-1), count(1));
  if (rowsFound < o.minRows) return failed('rows', { rowsFound });
  // Circle through the edge points (algebraic least squares, t^2 + v^2 + D t + E v + F = 0), refitted
  // without the points far from it; each side keeps at least minRows points.
  let kept = points.slice();
  let ct = mid0, cv = 0, R = r0;
  const fit = (): boolean => {
    // Normal equations of [t v 1] [D E F]^T = -(t^2 + v^2).
    const m = [0, 0, 0, 0, 0, 0, 0, 0, 0], rhs = [0, 0, 0];
    for (const q of kept) {
      const row = [q.t, q.v, 1];
      const y = -(q.t * q.t + q.v * q.v);
      for (let i = 0; i < 3; i++) {
        rhs[i]! += row[i]! * y;
        for (let j = 0; j < 3; j++) m[i * 3 + j]! += row[i]! * row[j]!;
      }
    }
    const sol = solve3(m, rhs);
    if (!sol) return false;
    const [D, E, F] = sol;
    ct = -D / 2;
    cv = -E / 2;
    const R2 = ct * ct + cv * cv - F;
    if (!(R2 > 0)) return false;
    R = Math.sqrt(R2);
    return true;
  };
  const residualOf = (q: { t: number; v: number }) => Math.hypot(q.t - ct, q.v - cv) - R;
  if (!fit()) return failed('residual', { rowsFound });
  for (let pass = 0; pass < 4; pass++) {
    const res = kept.map((q) => Math.abs(residualOf(q)));
    const sorted = [...res].sort((x, y) => x - y);
    const bound = Math.max(0.4, 3 * sorted[sorted.length >> 1]!);
    const next = kept.filter((_, i) => res[i]! <= bound);
    if (next.length === kept.length) break;
    if (next.filter((q) => q.side < 0).length < o.minRows || next.filter((q) => q.side > 0).length < o.minRows) break;
    kept = next;
    if (!fit()) return failed('residual', { rowsFound });
  }
  const spread = (side: number) => {
    const vs = kept.filter((q) => q.side === side).map((q) => q.v);
    return Math.max(...vs) - Math.min(...vs);
  };
  if (Math.min(spread(-1), spread(1)) < o.minSpanPx) return failed('rows', { rowsFound });
  let residual = Math.sqrt(kept.reduce((sum, q) => sum + residualOf(q) ** 2, 0) / kept.length);
  // A narrow band of rows (a squint, a small iris under low lids) does not show the circle's curvature:
  // its radius is then unreliable. Use the chords instead, with the curvature a circle must have
  // (`chordCircle`): where a smile's lids hide the centre row, every visible chord is short of the diameter,
  // and their median read the Obama portrait's eyes 6-8 % small (a chord 0.35 R off the centre is 6 % short;
  // docs/scale.md).
  if (Math.max(spread(-1), spread(1)) < o.minCurvatureBand * r0) {
    const widths: { w: number; mid: number; v: number }[] = [];
    for (const l of kept.filter((q) => q.side < 0)) {
      const r = kept.find((q) => q.side > 0 && q.v === l.v);
      if (r) widths.push({ w: r.t - l.t, mid: (r.t + l.t) / 2, v: l.v });
    }
    if (widths.length < o.minRows) return failed('rows', { rowsFound });
    widths.sort((x, y) => x.w - y.w);
    const med = widths[widths.length >> 1]!;
    const chords = chordCircle(widths, r0);
    R = chords.R;
    ct = widths.reduce((sum, q) => sum + q.mid, 0) / widths.length;
    cv = chords.cv;
    residual = Math.sqrt(widths.reduce((sum, q) => sum + ((q.w - med.w) / 2) ** 2, 0) / widths.length);
  }
  // Curvature: blurring a disc (optics, focus, resampling: Gaussian sigma px) moves its half-way contour
  // inwards by sigma^2 / (2 R) to first order (the blur kernel sees more outside than inside a convex
  // boundary), so a small, soft iris reads small: -3 % of the diameter at R = 8.5 px (a 17 px iris, 640x480)
  // and sigma 1.5 px, -0.4 % at R = 25 px with the same blur. sigma is each edge's fitted step width along
  // its row times the cosine of the angle between the row and the circle's normal there (the row crosses
  // the boundary obliquely away from the centre row); the median over the kept edges is the eye's blur.
  const blurs = kept
    .filter((q) => Number.isFinite(q.width))
    .map((q) => q.width * Math.min(1, Math.abs(q.t - ct) / R))
    .sort((x, y) => x - y);
  const blur = blurs.length ? blurs[blurs.length >> 1]! : NaN;
  if (Number.isFinite(blur)) R += (blur * blur) / (2 * R);
  // The fitted centre may sit off the landmark centre by a fraction of the radius only.
  if (Math.abs(cv) > o.maxCentreShift * r0 + 1 || Math.abs(ct - mid0) > o.maxCentreShift * r0 + 1) {
    return failed('landmarks', { rowsFound, diameter: 2 * R });
  }
  const contrasts = kept.map((q) => q.contrast).sort((x, y) => x - y);
  const contrast = contrasts[contrasts.length >> 1]!;
  const centreLine = { x: c.x + cv * nrm.x + ct * u.x, y: c.y + cv * nrm.y + ct * u.y };
  const a = { x: centreLine.x - R * u.x, y: centreLine.y - R * u.y };
  const b = { x: centreLine.x + R * u.x, y: centreLine.y + R * u.y };
  const diameter = 2 * R;
  const rowsUsed = Math.min(kept.filter((q) => q.side < 0).length, kept.filter((q) => q.side > 0).length);
  const result: IrisEdgeFit = { ok: true, diameter, landmarkDiameter, a, b, rowsFound, rowsUsed, residual, contrast, blur, greyFallback: false, colourNoiseBound: false };
  if (!(residual <= Math.max(o.maxResidualPx, o.maxResidualRel * R))) return { ...result, ok: false, reason: 'residual' };
  if (blur > o.blurFloorPx && blur > o.maxBlurRel * R) return { ...result, ok: false, reason: 'blur' };
  const ratio = diameter / landmarkDiameter;
  if (!(ratio >= o.landmarkBounds[0] && ratio <= o.landmarkBounds[1])) return { ...result, ok: false, reason: 'landmarks' };
  return result;
}

/**
 * The circle a band of chords lies on, with the curvature a circle must have: a chord of width w at offset v
 * across the axis satisfies w^2 / 4 + v^2 = (R^2 - cv^2) + 2 cv v, linear in v, so a least-squares line
 * through the chords gives the centre row cv (half its slope) and then R, even where the band is too narrow
 * for the circle fit's own curvature and no row crosses the centre. Refitted once without the chords far off
 * it. The centre row is kept within `CHORD_CENTRE_REACH` radii of the band's middle: beyond it the slope is
 * more noise than geometry. A band on the centre row gives a flat line and R the chords' own half-width.
 */
function chordCircle(widths: readonly { w: number; v: number }[], r0: number): { R: number; cv: number } {
  const line = (rows: readonly { w: number; v: number }[]) => {
    const n = rows.length;
    const mv = rows.reduce((s, q) => s + q.v, 0) / n;
    const ys = rows.map((q) => (q.w * q.w) / 4 + q.v * q.v);
    const my = ys.reduce((s, y) => s + y, 0) / n;
    let sxy = 0, sxx = 0;
    rows.forEach((q, i) => { sxy += (q.v - mv) * (ys[i]! - my); sxx += (q.v - mv) ** 2; });
    const B = sxx > 1e-9 ? sxy / sxx : 0;
    return { mv, B };
  };
  const solve = (rows: readonly { w: number; v: number }[]) => {
    const { mv, B } = line(rows);
    const reach = CHORD_CENTRE_REACH * r0;
    const cv = Math.max(mv - reach, Math.min(mv + reach, B / 2));
    const R2 = rows.reduce((s, q) => s + (q.w * q.w) / 4 + (q.v - cv) ** 2, 0) / rows.length;
    return { R: Math.sqrt(Math.max(R2, 0)), cv };
  };
  const half = (R: number, cv: number, v: number) => Math.sqrt(Math.max(0, R * R - (v - cv) ** 2));
  let rows = widths;
  let c = solve(rows);
  const off = rows.map((q) => Math.abs(q.w / 2 - half(c.R, c.cv, q.v)));
  const bound = Math.max(0.3, 3 * [...off].sort((x, y) => x - y)[off.length >> 1]!);
  const kept = rows.filter((_, i) => off[i]! <= bound);
  if (kept.length >= 3 && kept.length < rows.length) { rows = kept; c = solve(rows); }
  return c;
}
/** How far (landmark radii) the chords may put the iris's centre row from the band's middle: 0.5, where a chord is 13 % short. */
const CHORD_CENTRE_REACH = 0.5;

/** Solves the 3x3 system m x = rhs (row-major m) by Cramer's rule; null when singular. */
function solve3(m: number[], rhs: number[]): [number, number, number] | null {
  const det = (a: number[]) => a[0]! * (a[4]! * a[8]! - a[5]! * a[7]!) - a[1]! * (a[3]! * a[8]! - a[5]! * a[6]!) + a[2]! * (a[3]! * a[7]! - a[4]! * a[6]!);
  const d = det(m);
  if (!(Math.abs(d) > 1e-12)) return null;
  const col = (k: number) => m.map((v, i) => (i % 3 === k ? rhs[Math.floor(i / 3)]! : v));
  return [det(col(0)) / d, det(col(1)) / d, det(col(2)) / d];
}

/**
 * The grey crop around one iris that `fitIrisEdges` needs: a square of side 2 * (1.8 r + 4) px around the
 * centre (r the landmarks' iris radius), cut from RGBA pixels whose pixel (i, j) centre is at
 * (i + centreOffset, j + centreOffset) in landmark coordinates (0.5 for MediaPipe's x * width).
 * Returns the crop box in frame pixels too, so a caller that reads pixels itself can use it.
 */
export function eyeCropBox(centre: Vec2, landmarkRadius: number, frameWidth: number, frameHeight: number): { x: number; y: number; width: number; height: number } {
  const half = Math.ceil(1.8 * landmarkRadius + 4);
  const x = Math.max(0, Math.floor(centre.x) - half);
  const y = Math.max(0, Math.floor(centre.y) - half);
  return { x, y, width: Math.max(0, Math.min(frameWidth, Math.floor(centre.x) + half + 1) - x), height: Math.max(0, Math.min(frameHeight, Math.floor(centre.y) + half + 1) - y) };
}

/** The pixels of an eye box that `fitIrisEdges` reads: grey, and the colour saturation where there is colour. */
export interface EyePixels {
  grey: ArrayLike<number>;
  saturation?: ArrayLike<number>;
  /** The frame was dim and light-normalised (`EyeImage.dim`). */
  dim?: boolean;
}

/**
 * Rec. 601 grey and saturation ((max - min) / max, 0-255) of an RGBA block (`rgba` is `stride` pixels wide;
 * the block starts at (bx, by) in it). With a `gain` (the light normalisation's, read from the frame before
 * it), the grey is the raw grey times the gain, not clamped: the same grey levels the trackers see, without
 * the normalisation's clipping. Clipping flattens the sclera's side of the limbus step and moves the fitted
 * edge inwards by an amount that depends on the gain, and the gain on the frame's mean, so one dim clip
 * read its iris 1.5-2.7 % smaller at 1280x720 than at a 640x480 crop of it (docs/scale.md).
 */
export function eyePixelsOf(rgba: ArrayLike<number>, stride: number, bx: number, by: number, width: number, height: number, gain = 1): { grey: Uint8Array | Float32Array; saturation: Uint8Array; dim: boolean } {
  const grey = gain === 1 ? new Uint8Array(width * height) : new Float32Array(width * height);
  const saturation = new Uint8Array(width * height);
  for (let y = 0; y < height; y++) {
    let o = ((by + y) * stride + bx) * 4;
    for (let x = 0; x < width; x++, o += 4) {
      const r = rgba[o]!, g = rgba[o + 1]!, b = rgba[o + 2]!;
      const max = Math.max(r, g, b), min = Math.min(r, g, b);
      const luma = 0.299 * r + 0.587 * g + 0.114 * b;
      grey[y * width + x] = gain === 1 ? Math.round(luma) : luma * gain;
      saturation[y * width + x] = max > 0 ? Math.round((255 * (max - min)) / max) : 0;
    }
  }
  return { grey, saturation, dim: gain > 1 };
}

/** Both irises of a 478-point face (x, y interleaved with z: 3 numbers a landmark, image pixels). */
export interface FaceIrisEdges {
  right: IrisEdgeFit;
  left: IrisEdgeFit;
  /** Time spent reading the crops and fitting, ms. */
  ms: number;
}

/** MediaPipe ids: right iris centre and horizontal pair, left iris centre and horizontal pair. */
const RIGHT = { centre: 468, a: 469, b: 471 } as const;
const LEFT = { centre: 473, a: 474, b: 476 } as const;

/** The inputs of both irises from packed landmarks (x, y, z per landmark): the axis runs from the right iris centre to the left. */
export function irisInputs(landmarks: ArrayLike<number>): { right: IrisInput; left: IrisInput } {
  const at = (i: number): Vec2 => ({ x: landmarks[i * 3]!, y: landmarks[i * 3 + 1]! });
  const rc = at(RIGHT.centre), lc = at(LEFT.centre);
  const d = Math.hypot(lc.x - rc.x, lc.y - rc.y) || 1;
  const axis = { x: (lc.x - rc.x) / d, y: (lc.y - rc.y) / d };
  return {
    right: { centre: rc, edgeA: at(RIGHT.a), edgeB: at(RIGHT.b), axis },
    left: { centre: lc, edgeA: at(LEFT.a), edgeB: at(LEFT.b), axis },
  };
}

/**
 * Fits both irises of one face. `read(box)` returns the pixels of a frame box (row-major, box.width
 * wide): grey, with their saturation where the frame has colour; `centreOffset` is where pixel (i, j)'s centre lies in landmark coordinates minus (i, j) (0.5 for
 * MediaPipe's normalised x * width).
 */
export function fitFaceIrises(
  landmarks: ArrayLike<number>,
  frameWidth: number,
  frameHeight: number,
  read: (box: { x: number; y: number; width: number; height: number }) => EyePixels | null,
  centreOffset = 0.5,
  options: IrisEdgeOptions = {},
  now: () => number = () => (typeof performance !== 'undefined' ? performance.now() : Date.now()),
): FaceIrisEdges {
  const started = now();
  const inputs = irisInputs(landmarks);
  const one = (iris: IrisInput): IrisEdgeFit => {
    const r = Math.hypot(iris.edgeA.x - iris.edgeB.x, iris.edgeA.y - iris.edgeB.y) / 2;
    const box = eyeCropBox(iris.centre, r, frameWidth, frameHeight);
    const pixels = box.width > 2 && box.height > 2 ? read(box) : null;
    if (!pixels) return fitIrisEdges({ width: 0, height: 0, data: [], x0: 0, y0: 0 }, iris, options);
    const { grey: data, saturation, dim } = pixels;
    return fitIrisEdges({ width: box.width, height: box.height, data, ...(saturation ? { saturation } : {}), ...(dim ? { dim } : {}), x0: box.x + centreOffset, y0: box.y + centreOffset }, iris, options);
  };
  const right = one(inputs.right);
  const left = one(inputs.left);
  return { right, left, ms: now() - started };
}
