/**
 * Finds an ID-1 card (85.60 x 53.98 mm) in a frame, for the card-on-forehead scale calibration.
 *
 * Coarse detection with opencv.js (lazy-loaded, calibration path only): grayscale, Gaussian blur, Canny,
 * dilate, findContours, approxPolyDP; keep convex quadrilaterals whose perspective-corrected aspect is
 * near 85.60 / 53.98 = 1.586 and whose area is plausible, optionally inside a search region (above the
 * eyes, from face landmarks). Then each side is refined to sub-pixel accuracy in TypeScript: points on the
 * straight middle part of each side (away from the rounded corners, radius 3.18 mm) are located at the
 * maximum of the image gradient across the side (parabolic interpolation), a line is fitted to them by
 * total least squares with outlier rejection, and neighbouring lines are intersected. The intersections
 * are the card's virtual sharp corners, which is what 85.60 x 53.98 mm refers to. Every cv.Mat is freed.
 *
 * With `expected` (the card pose the tracked face implies, `cardPriorFromFace`), each refined candidate's
 * pose is checked against the face (depth within a factor 1.25, normal within 30 degrees), consistent
 * candidates win and the outermost near-equal one is kept (a printed box is enclosed by the card), and the
 * four sides are also searched directly around the predicted outline, on grey and colour channels, for a
 * card whose outer edge is too faint to close a contour (docs/scale.md).
 */
import { TryOnError } from '../core/errors.js';
import { bilinear } from '../math/bilinear.js';
import { projectPoint } from '../math/camera.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';
import { ID1_CARD_MM, cardPoseFromCorners, rectangleAspect, type CardPose } from './card-scale.js';
import { loadOpenCV } from './opencv.js';
import type { ImageLike } from '../tracking/light.js';

// eslint-disable-next-line @typescript-eslint/no-explicit-any
type OpenCV = any;

export interface Rect {
  x: number;
  y: number;
  width: number;
  height: number;
}

export interface CardDetectOptions {
  /** An opencv.js instance already loaded; otherwise `loadOpenCV(openCVUrl)` is awaited. */
  cv?: OpenCV;
  /** Browser: URL of an ES module exporting `loadOpenCV` (see opencv.ts). */
  openCVUrl?: string;
  /**
   * Intrinsics for the perspective-corrected aspect test. Default: a prior with fx = fy = image width
   * and the principal point at the centre (a 53 degree horizontal field of view); the aspect test is
   * tolerant enough for real webcams (50-95 degrees).
   */
  intrinsics?: Intrinsics;
  /** Search only inside this rectangle (pixels). */
  region?: Rect;
  /** Relative tolerance of the aspect ratio (default 0.12: 1.40-1.78). */
  aspectTolerance?: number;
  /** Card area limits as fractions of the search area (default 0.003 and 0.6). */
  minAreaFraction?: number;
  maxAreaFraction?: number;
  /** Canny thresholds on the blurred gray image (default 30, 90). */
  cannyLow?: number;
  cannyHigh?: number;
  /**
   * Where the tracked face says the card should be (see `cardPriorFromFace`). Each candidate's pose (from
   * `cardPoseFromCorners` with `intrinsics`) is checked against it; consistent candidates are preferred, and
   * the outermost of them is taken (a printed box is enclosed by the card). A result that is not consistent
   * comes back with `faceConsistent: false`.
   */
  expected?: CardPrior;
  /** Receives diagnostic lines (candidates, why each was rejected). */
  debug?: (message: string) => void;
}

/** The card pose the tracked face implies, for the consistency check (camera frame, mm). */
export interface CardPrior {
  /** Expected depth (camera z) of the card centre, mm. */
  depthMm: number;
  /** Expected unit normal of the card, pointing away from the camera (into the head). Optional. */
  normal?: Vec3;
  /**
   * Largest accepted ratio between the candidate's depth and `depthMm` (either way). Default 1.25: the face's
   * depth comes from the iris (its spread between people and the landmarks' noise, a few per cent) and the
   * card's place on the forehead varies by a centimetre or two; both depths use the same intrinsics, so an
   * error in the focal length cancels.
   */
  depthRatio?: number;
  /** Largest accepted angle between the candidate's normal and `normal`, degrees. Default 30. */
  maxTiltDeg?: number;
  /**
   * Expected card centre (mm) and long-side direction (unit, towards the image-right corner TR), camera frame.
   * With both (and `normal`), the detector also searches the image for the card's four sides around the
   * expected outline (for cards whose outer edge has too little contrast to close a contour).
   */
  center?: Vec3;
  xAxis?: Vec3;
}

export type CardQuad = [Vec2, Vec2, Vec2, Vec2];

export interface CardDetection {
  /** Virtual sharp corners TL, TR, BR, BL as they appear in the image, sub-pixel. */
  corners: CardQuad;
  /** 0..1, from the aspect match, the edge support and the straightness of the sides. */
  confidence: number;
  /** Perspective-corrected aspect ratio of the refined quad. */
  aspect: number;
  /** RMS distance of the edge points from their fitted side lines, pixels. */
  edgeResidualPx: number;
  /** Fraction of the sampled side points that found a strong edge. */
  edgeSupport: number;
  /** Card centre depth from the refined corners and the intrinsics, mm (NaN when the pose does not solve). */
  depthMm: number;
  /** Present with `expected`: whether the card's depth and orientation agree with the face. */
  faceConsistent?: boolean;
  /** Present with `expected`: the candidate's depth over the expected depth. */
  depthRatio?: number;
  /** Present with `expected.normal`: angle between the card's normal and the expected one, degrees. */
  tiltFromFaceDeg?: number;
  /** When `faceConsistent` is false: why, for the shopper. */
  doubt?: string;
  /**
   * Present with `expected` when the card seems to go on beyond a side (0 TL-TR, 1 TR-BR, 2 BR-BL, 3 BL-TL):
   * just outside that side the image has the colour of the card's margin inside the opposite side, so the
   * outline is probably a printed box or band inside the card. `measureCardScale()` then opens the editor.
   */
  cardBeyondSide?: number;
  reason?: undefined;
}

export interface CardMiss {
  corners: null;
  confidence: 0;
  /** Why nothing was found, for the UI. */
  reason: string;
}

export type CardDetectResult = CardDetection | CardMiss;

const CARD_ASPECT = ID1_CARD_MM.width / ID1_CARD_MM.height;

/**
 * Search region for a card held flat on the forehead, from FaceLandmarker landmarks in pixels
 * (478 or 468 points; uses the eye corners 33/263 and the forehead top 10): from about 1.9 eye-corner
 * distances above the eye line down to just below it, 1.3 eye-corner distances either side of the centre.
 */
export function foreheadRegion(landmarks: readonly Vec2[], width: number, height: number): Rect {
  if (!landmarks || landmarks.length < 468) {
    throw new TryOnError('invalid-argument', 'card-detect: face landmarks (468 or 478 points, pixels) expected');
  }
  const a = landmarks[33]!;
  const b = landmarks[263]!;
  const eyeW = Math.hypot(b.x - a.x, b.y - a.y);
  const cx = (a.x + b.x) / 2;
  const eyeY = (a.y + b.y) / 2;
  const top = Math.min(landmarks[10]!.y, eyeY) - 1.9 * eyeW;
  const x0 = Math.max(0, Math.floor(cx - 1.3 * eyeW));
  const x1 = Math.min(width, Math.ceil(cx + 1.3 * eyeW));
  const y0 = Math.max(0, Math.floor(top));
  const y1 = Math.min(height, Math.ceil(eyeY + 0.15 * eyeW));
  return { x: x0, y: y0, width: Math.max(0, x1 - x0), height: Math.max(0, y1 - y0) };
}

/**
 * Forward offset of the card centre from the iris midpoint in the face's frame, mm (canonical face model):
 * 44 mm up, 9.4 mm forward (see IRIS_OFFSET_MM in card-scale.ts); the card leans back by about 15 degrees
 * (tangent to the forehead between the glabella and the hairline).
 */
const CARD_IN_FACE = { up: 44, forward: 9.4, leanDeg: 15 };

/**
 * The card pose a tracked face implies: its centre 44 mm above and 9.4 mm in front of the iris midpoint
 * along the face's axes, its normal the face's backward axis leaned back 15 degrees. `pose.rotation` maps the
 * face frame (x right, y up, z out of the face) to the camera frame, as in `FaceState`.
 */
export function cardPriorFromFace(face: { pose: Pose; irisRight: Vec3; irisLeft: Vec3 }): CardPrior {
  const R = face.pose.rotation;
  const col = (j: number): Vec3 => ({ x: R[j]!, y: R[3 + j]!, z: R[6 + j]! });
  const up = col(1);
  const out = col(2);
  const mid = { x: (face.irisRight.x + face.irisLeft.x) / 2, y: (face.irisRight.y + face.irisLeft.y) / 2, z: (face.irisRight.z + face.irisLeft.z) / 2 };
  const center = {
    x: mid.x + CARD_IN_FACE.up * up.x + CARD_IN_FACE.forward * out.x,
    y: mid.y + CARD_IN_FACE.up * up.y + CARD_IN_FACE.forward * out.y,
    z: mid.z + CARD_IN_FACE.up * up.z + CARD_IN_FACE.forward * out.z,
  };
  const depthMm = center.z;
  const a = (CARD_IN_FACE.leanDeg * Math.PI) / 180;
  // Normal into the head: -out, leaned back (its top further away): -(cos a) out - (sin a) up.
  const n = { x: -Math.cos(a) * out.x - Math.sin(a) * up.x, y: -Math.cos(a) * out.y - Math.sin(a) * up.y, z: -Math.cos(a) * out.z - Math.sin(a) * up.z };
  const nl = Math.hypot(n.x, n.y, n.z) || 1;
  return { depthMm, normal: { x: n.x / nl, y: n.y / nl, z: n.z / nl }, center, xAxis: col(0) };
}

/** Checks a card pose against the face's prior. */
function checkPrior(depthMm: number, normal: Vec3, prior: CardPrior): { ok: boolean; ratio: number; angle?: number; doubt?: string } {
  const ratio = depthMm / prior.depthMm;
  const limit = prior.depthRatio ?? 1.25;
  let angle: number | undefined;
  if (prior.normal) {
    const c = normal.x * prior.normal.x + normal.y * prior.normal.y + normal.z * prior.normal.z;
    angle = (Math.acos(Math.max(-1, Math.min(1, c))) * 180) / Math.PI;
  }
  if (!(ratio <= limit && ratio >= 1 / limit)) {
    return {
      ok: false, ratio, angle,
      doubt: ratio > 1
        ? 'the outline found is smaller than a card on your forehead would be (perhaps a printed box on the card)'
        : 'the outline found is larger than a card on your forehead would be',
    };
  }
  if (angle !== undefined && angle > (prior.maxTiltDeg ?? 30)) {
    return { ok: false, ratio, angle, doubt: 'the outline found is tilted against your face (perhaps a printed box on the card)' };
  }
  return { ok: true, ratio, angle };
}

/** Orders 4 points TL, TR, BR, BL (clockwise on screen, starting at the one nearest the top-left). */
export function orderCorners(pts: readonly Vec2[]): CardQuad {
  const cx = pts.reduce((s, p) => s + p.x, 0) / pts.length;
  const cy = pts.reduce((s, p) => s + p.y, 0) / pts.length;
  const sorted = pts.slice().sort((p, q) => Math.atan2(p.y - cy, p.x - cx) - Math.atan2(q.y - cy, q.x - cx));
  let start = 0;
  for (let i = 1; i < 4; i++) if (sorted[i]!.x + sorted[i]!.y < sorted[start]!.x + sorted[start]!.y) start = i;
  return [0, 1, 2, 3].map((k) => ({ ...sorted[(start + k) % 4]! })) as CardQuad;
}

// ---------------------------------------------------------------------------------------------------
// Sub-pixel side refinement on a float gray image

interface Gray {
  data: Float32Array;
  width: number;
  height: number;
}

const sample = (g: Gray, x: number, y: number): number => bilinear(g.data, g.width, g.height, x, y);

/** The shorter of a quad's first two sides (corners in order), px. */
function shortSide(q: readonly Vec2[]): number {
  return Math.min(Math.hypot(q[1]!.x - q[0]!.x, q[1]!.y - q[0]!.y), Math.hypot(q[2]!.x - q[1]!.x, q[2]!.y - q[1]!.y));
}

/**
 * Side i of a quad (corners in order, from corner i to corner i + 1): its ends, length, unit direction and
 * the unit normal pointing away from the quad's centre.
 */
function sideFrame(quad: readonly Vec2[], i: number): { a: Vec2; b: Vec2; len: number; ux: number; uy: number; nx: number; ny: number } {
  const a = quad[i]!;
  const b = quad[(i + 1) % 4]!;
  const cx = (quad[0]!.x + quad[1]!.x + quad[2]!.x + quad[3]!.x) / 4;
  const cy = (quad[0]!.y + quad[1]!.y + quad[2]!.y + quad[3]!.y) / 4;
  const len = Math.hypot(b.x - a.x, b.y - a.y) || 1;
  const ux = (b.x - a.x) / len;
  const uy = (b.y - a.y) / len;
  let nx = -(b.y - a.y) / len;
  let ny = (b.x - a.x) / len;
  if (nx * ((a.x + b.x) / 2 - cx) + ny * ((a.y + b.y) / 2 - cy) < 0) {
    nx = -nx;
    ny = -ny;
  }
  return { a, b, len, ux, uy, nx, ny };
}

interface Line {
  /** Point on the line and unit direction. */
  px: number;
  py: number;
  dx: number;
  dy: number;
}

function fitLineTLS(pts: Vec2[], weights: number[]): Line | null {
  let sw = 0;
  let mx = 0;
  let my = 0;
  for (let i = 0; i < pts.length; i++) {
    sw += weights[i]!;
    mx += weights[i]! * pts[i]!.x;
    my += weights[i]! * pts[i]!.y;
  }
  if (sw <= 0) return null;
  mx /= sw;
  my /= sw;
  let sxx = 0;
  let syy = 0;
  let sxy = 0;
  for (let i = 0; i < pts.length; i++) {
    const ex = pts[i]!.x - mx;
    const ey = pts[i]!.y - my;
    sxx += weights[i]! * ex * ex;
    syy += weights[i]! * ey * ey;
    sxy += weights[i]! * ex * ey;
  }
  const th = 0.5 * Math.atan2(2 * sxy, sxx - syy);
  return { px: mx, py: my, dx: Math.cos(th), dy: Math.sin(th) };
}

function intersect(a: Line, b: Line): Vec2 | null {
  const den = a.dx * b.dy - a.dy * b.dx;
  if (Math.abs(den) < 1e-9) return null;
  const s = ((b.px - a.px) * b.dy - (b.py - a.py) * b.dx) / den;
  return { x: a.px + s * a.dx, y: a.py + s * a.dy };
}

interface SideFit {
  line: Line;
  residual: number;
  support: number;
}

/**
 * Refines the side from p to q: samples the middle part (trim at each end); at each sample, every local
 * maximum of the gradient across the side within +/- `search` px is a candidate (sub-pixel by a
 * parabola). A line is chosen among candidates by a deterministic RANSAC that maximises the number of
 * samples it explains (the card border runs along the whole side; printed bands, text and background
 * texture do not), preferring the outermost of near-equal lines (`outward` is the unit normal pointing
 * away from the card), then fitted by total least squares with outlier rejection.
 */
function refineSide(g: Gray, p: Vec2, q: Vec2, search: number, trim: number, outward: Vec2, minEdge = 3): SideFit | null {
  const len = Math.hypot(q.x - p.x, q.y - p.y);
  if (len < 8) return null;
  const ux = (q.x - p.x) / len;
  const uy = (q.y - p.y) / len;
  const nx = outward.x;
  const ny = outward.y;
  const n = Math.max(8, Math.floor(len * (1 - 2 * trim)));
  const step = 0.5;
  const m = Math.ceil(search / step);
  const prof = new Float64Array(2 * m + 3);
  interface Hit { x: number; y: number; o: number; mag: number; k: number }
  const hits: Hit[] = [];
  let globalMax = 0;
  for (let k = 0; k < n; k++) {
    const s = len * (trim + ((1 - 2 * trim) * (k + 0.5)) / n);
    const bx = p.x + ux * s;
    const by = p.y + uy * s;
    let ok = true;
    for (let j = 0; j < prof.length; j++) {
      const o = (j - m - 1) * step;
      const v = sample(g, bx + nx * o, by + ny * o);
      if (Number.isNaN(v)) {
        ok = false;
        break;
      }
      prof[j] = v;
    }
    if (!ok) continue;
    const der = (j: number): number => Math.abs(prof[j + 1]! - prof[j - 1]!);
    let localMax = 0;
    for (let j = 1; j < prof.length - 1; j++) localMax = Math.max(localMax, der(j));
    for (let j = 2; j < prof.length - 2; j++) {
      const d = der(j);
      if (d < 0.25 * localMax || d < der(j - 1) || d < der(j + 1) || d < minEdge) continue;
      const a = der(j - 1);
      const c = der(j + 1);
      const den = a - 2 * d + c;
      const off = den < 0 ? (0.5 * (a - c)) / den : 0;
      const o = (j - m - 1 + off) * step;
      hits.push({ x: bx + nx * o, y: by + ny * o, o, mag: d, k });
      globalMax = Math.max(globalMax, d);
    }
  }
  if (hits.length < 6) return null;
  const strong = hits.filter((h) => h.mag >= 0.15 * globalMax);
  // RANSAC over pairs of hits from samples far apart (deterministic LCG).
  let seed = 12345;
  const rnd = (N: number): number => {
    seed = (Math.imul(seed, 1664525) + 1013904223) >>> 0;
    return seed % N;
  };
  const inlierTol = 0.75;
  let best: { score: number; o0: number; slope: number } | null = null;
  const hyps: { score: number; o0: number; slope: number }[] = [];
  for (let it = 0; it < 300; it++) {
    const h1 = strong[rnd(strong.length)]!;
    const h2 = strong[rnd(strong.length)]!;
    if (Math.abs(h1.k - h2.k) < n / 4) continue;
    // Line in side coordinates: o = o0 + slope * (k - h1.k).
    const slope = (h2.o - h1.o) / (h2.k - h1.k);
    if (Math.abs(slope * n) > 2 * search) continue;
    const o0 = h1.o - slope * h1.k;
    const seen = new Set<number>();
    let score = 0;
    for (const h of strong) {
      if (seen.has(h.k)) continue;
      if (Math.abs(h.o - (o0 + slope * h.k)) <= inlierTol) {
        seen.add(h.k);
        score += 1;
      }
    }
    const hyp = { score, o0, slope };
    hyps.push(hyp);
    if (!best || score > best.score) best = hyp;
  }
  if (!best || best.score < Math.max(6, 0.3 * n)) return null;
  // Of the lines explaining nearly as many samples, take the outermost (at the side's middle).
  for (const h of hyps) {
    if (h.score >= 0.85 * best.score && h.o0 + h.slope * (n / 2) > best.o0 + best.slope * (n / 2) + inlierTol) best = h;
  }
  const pts: Vec2[] = [];
  const w: number[] = [];
  const byK = new Map<number, Hit>();
  for (const h of hits) {
    const d = Math.abs(h.o - (best.o0 + best.slope * h.k));
    const prev = byK.get(h.k);
    if (d <= 1.5 && (!prev || d < Math.abs(prev.o - (best.o0 + best.slope * prev.k)))) byK.set(h.k, h);
  }
  for (const h of byK.values()) {
    pts.push({ x: h.x, y: h.y });
    w.push(1);
  }
  let line = fitLineTLS(pts, w);
  if (!line) return null;
  let residual = 0;
  for (let round = 0; round < 3; round++) {
    const dist = pts.map((pt) => Math.abs((pt.x - line!.px) * -line!.dy + (pt.y - line!.py) * line!.dx));
    const sorted = dist.filter((_, i) => w[i]! > 0).sort((x, y) => x - y);
    const mad = sorted[sorted.length >> 1]! * 1.4826 + 0.05;
    const lim = Math.max(0.3, 2.5 * mad);
    for (let i = 0; i < pts.length; i++) w[i] = dist[i]! <= lim ? 1 : 0;
    const next = fitLineTLS(pts, w);
    if (!next) return null;
    line = next;
    let ss = 0;
    let cnt = 0;
    for (let i = 0; i < pts.length; i++) {
      if (!w[i]) continue;
      const d = (pts[i]!.x - line.px) * -line.dy + (pts[i]!.y - line.py) * line.dx;
      ss += d * d;
      cnt++;
    }
    residual = Math.sqrt(ss / Math.max(1, cnt));
  }
  const inliers = w.reduce((a2, v) => a2 + v, 0);
  return { line, residual, support: inliers / n };
}

function refineQuad(
  g: Gray | readonly Gray[],
  quad: CardQuad,
  log?: (m: string) => void,
  firstSearch?: number,
): { corners: CardQuad; residual: number; support: number } | null {
  let cur = quad;
  let res = 0;
  let sup = 0;
  for (let pass = 0; pass < 3; pass++) {
    const lines: Line[] = [];
    let rs = 0;
    let ss = 0;
    const size = shortSide(cur);
    // Corner radius 3.18 mm is 5.9 % of the short side: trim 12 % of every side at each end.
    const search = pass === 0 ? firstSearch ?? Math.max(4, Math.min(7, size * 0.07)) : 2;
    for (let i = 0; i < 4; i++) {
      const { a: p0, b: p1, nx, ny } = sideFrame(cur, i);
      // A quad from the outline search is already on its sides: faint edges count there (1.5 grey levels).
      const fit = refineSide(Array.isArray(g) ? (g as readonly Gray[])[i]! : (g as Gray), p0, p1, search, 0.12, { x: nx, y: ny }, firstSearch === undefined ? 3 : 1.5);
      if (!fit) {
        log?.(`refine: side ${i} found too few edge points (pass ${pass})`);
        return null;
      }
      lines.push(fit.line);
      rs += fit.residual * fit.residual;
      ss += fit.support;
    }
    const next: Vec2[] = [];
    for (let i = 0; i < 4; i++) {
      const c = intersect(lines[(i + 3) % 4]!, lines[i]!);
      if (!c) return null;
      next.push(c);
    }
    let moved = 0;
    for (let i = 0; i < 4; i++) moved = Math.max(moved, Math.hypot(next[i]!.x - cur[i]!.x, next[i]!.y - cur[i]!.y));
    if (moved > size * 0.25) {
      log?.(`refine: corners moved ${moved.toFixed(1)} px (pass ${pass})`);
      return null;
    }
    cur = next as CardQuad;
    res = Math.sqrt(rs / 4);
    sup = ss / 4;
    if (moved < 0.01) break;
  }
  return { corners: cur, residual: res, support: sup };
}

// ---------------------------------------------------------------------------------------------------
// Side search around the outline the face predicts

/** The card outline the prior predicts, image pixels (TL, TR, BR, BL), or null without centre and axes. */
export function priorOutline(prior: CardPrior, K: Intrinsics): CardQuad | null {
  const { center: c, xAxis: x, normal: n } = prior;
  if (!c || !x || !n) return null;
  // Card y (towards BL) = normal x xAxis.
  const y = { x: n.y * x.z - n.z * x.y, y: n.z * x.x - n.x * x.z, z: n.x * x.y - n.y * x.x };
  const w = ID1_CARD_MM.width / 2;
  const h = ID1_CARD_MM.height / 2;
  const pts = [[-w, -h], [w, -h], [w, h], [-w, h]].map(([a, b]) =>
    projectPoint(K, { x: c.x + a! * x.x + b! * y.x, y: c.y + a! * x.y + b! * y.y, z: c.z + a! * x.z + b! * y.z }),
  );
  if (!pts.every((p) => Number.isFinite(p.x) && Number.isFinite(p.y))) return null;
  return orderCorners(pts);
}

/** The weakest side an enclosing outline may have (of the best side line's score) to count as the card's. */
const OUTER_MIN_SIDE = 0.45;
/**
 * How many quads of the outline search are refined. Three missed the card's outline where printed edges
 * make many card-shaped quads (31 of 43 frames measured on the printed designs with 3, 35 with 10).
 */
const OUTLINE_CANDIDATES = 10;

interface LineHyp {
  line: Line;
  score: number;
  /** Signed offset along the side's outward normal from the predicted side, pixels. */
  offset: number;
  /** Which image (grey, red, green, blue) shows the edge best. */
  channel: number;
  /** The line's angle from the predicted side, radians. */
  angle: number;
}

/**
 * For one side of the predicted outline (p to q, outward unit normal n): scores lines at angles within
 * +/- 12 degrees and offsets within +/- `range` px of the side by the straight, one-signed edge they run
 * along (the mean of the clipped signed gradient across the line over the middle 60 % of the side, the
 * better of the two polarities: hair or skin texture has both signs and averages out, a card border has
 * one). Returns the best few local maxima.
 */
function scoreSideLines(gs: readonly Gray[], p: Vec2, q: Vec2, n: Vec2, range: number): LineHyp[] {
  const len = Math.hypot(q.x - p.x, q.y - p.y);
  if (len < 10) return [];
  const mx = (p.x + q.x) / 2;
  const my = (p.y + q.y) / 2;
  const ux = (q.x - p.x) / len;
  const uy = (q.y - p.y) / len;
  const samples = Math.max(12, Math.min(60, Math.round(len * 0.6)));
  /** The line at angle `a` (radians from the side) through the side's middle moved `o` px along n. */
  const lineAt = (a: number, o: number): Line => ({
    px: mx + n.x * o,
    py: my + n.y * o,
    dx: ux * Math.cos(a) - uy * Math.sin(a),
    dy: ux * Math.sin(a) + uy * Math.cos(a),
  });
  /**
   * The median signed gradient across the line on image g: high only where most of the span runs along
   * one edge of one polarity.
   */
  const edgeScore = (g: Gray, a: number, o: number): number => {
    const { px: bx, py: by, dx, dy } = lineAt(a, o);
    // The rotated line's normal on the same side as n.
    const nn = -dy * n.x + dx * n.y >= 0 ? [-dy, dx] : [dy, -dx];
    const ds: number[] = [];
    for (let k = 0; k < samples; k++) {
      const t = len * 0.6 * ((k + 0.5) / samples - 0.5);
      const sx = bx + dx * t;
      const sy = by + dy * t;
      const v1 = sample(g, sx + nn[0]! * 1.2, sy + nn[1]! * 1.2);
      const v0 = sample(g, sx - nn[0]! * 1.2, sy - nn[1]! * 1.2);
      if (Number.isNaN(v0) || Number.isNaN(v1)) continue;
      ds.push((v1 - v0) / 2.4);
    }
    if (ds.length < samples * 0.6) return 0;
    ds.sort((x, y) => x - y);
    return Math.abs(ds[ds.length >> 1]!);
  };
  const ANGLE_STEP = 1.5;
  const angles: number[] = [];
  for (let a = -12; a <= 12; a += ANGLE_STEP) angles.push((a * Math.PI) / 180);
  const steps = Math.ceil(range);
  const grid: number[][] = [];
  const gridCh: number[][] = [];
  for (const a of angles) {
    const row: number[] = [];
    const rowCh: number[] = [];
    for (let o = -steps; o <= steps; o++) {
      let best = 0;
      let bestCh = 0;
      for (let ch = 0; ch < gs.length; ch++) {
        const v = edgeScore(gs[ch]!, a, o);
        if (v > best) {
          best = v;
          bestCh = ch;
        }
      }
      row.push(best);
      rowCh.push(bestCh);
    }
    grid.push(row);
    gridCh.push(rowCh);
  }
  const out: LineHyp[] = [];
  let top = 0;
  for (const row of grid) for (const v of row) top = Math.max(top, v);
  if (!(top >= 1.5)) return [];
  for (let i = 0; i < angles.length; i++) {
    for (let j = 0; j < grid[i]!.length; j++) {
      const v = grid[i]![j]!;
      if (v < 0.1 * top || v < 1) continue;
      let isMax = true;
      for (let di = -1; di <= 1 && isMax; di++)
        for (let dj = -2; dj <= 2; dj++) {
          const w = grid[i + di]?.[j + dj];
          if ((di || dj) && w !== undefined && (w > v || (w === v && (di < 0 || (di === 0 && dj < 0))))) {
            isMax = false;
            break;
          }
        }
      // A maximum on the window's border is where the search stopped, not an edge.
      if (!isMax || j === 0 || j === grid[i]!.length - 1) continue;
      out.push({ line: lineAt(angles[i]!, j - steps), score: v / top, offset: j - steps, channel: gridCh[i]![j]!, angle: angles[i]! });
    }
  }
  out.sort((a, b) => b.score - a.score);
  // The grid's 1.5 degrees and 1 px are coarse: over a small card's side that is 1-2 px at the corners, enough
  // to read a right quad's perspective aspect 15-20 % off. Each kept line is refined on its own image
  // (0.25 degrees, 0.25 px) before quads are built from them.
  const kept = out.slice(0, 10);
  for (const h of kept) {
    const g = gs[h.channel]!;
    let best = { a: h.angle, o: h.offset, v: edgeScore(g, h.angle, h.offset) };
    for (let da = -ANGLE_STEP; da <= ANGLE_STEP + 1e-9; da += 0.25) {
      for (let doff = -1; doff <= 1 + 1e-9; doff += 0.25) {
        // The start is scored above (the steps are exact binary fractions, so it comes up as 0, 0).
        if (da === 0 && doff === 0) continue;
        const a = h.angle + (da * Math.PI) / 180;
        const o = h.offset + doff;
        const v = edgeScore(g, a, o);
        if (v > best.v) best = { a, o, v };
      }
    }
    h.line = lineAt(best.a, best.o);
    h.offset = best.o;
    h.angle = best.a;
  }
  return kept;
}

/**
 * Searches the four sides of the card around the outline the face predicts (region coordinates) and
 * returns the quads whose sides score best together at the card's shape, the card's likely outline first:
 * a pair of long sides and a pair of short sides whose spacing gives the card's aspect (so a barcode band
 * or a printed panel edge cannot stand in for a card edge) at 0.75-1.33 times the predicted size, whose
 * pose agrees with the face; an outline enclosing the best-scoring quad with real edges on all four sides
 * goes before it.
 */
function searchAroundOutline(
  gs: readonly Gray[], outline: CardQuad, toFull: (p: Vec2) => Vec2, K: Intrinsics, prior: CardPrior, log?: (m: string) => void,
): { quad: CardQuad; channels: Gray[] }[] {
  const range = Math.max(6, 0.45 * shortSide(outline));
  const sides: LineHyp[][] = [];
  for (let i = 0; i < 4; i++) {
    const { a: p, b: q, nx, ny } = sideFrame(outline, i);
    sides.push(scoreSideLines(gs, p, q, { x: nx, y: ny }, range));
  }
  log?.(`outline search: side lines ${sides.map((s) => s.map((h) => `${h.offset}:${h.score.toFixed(2)}`).join(' ')).join(' | ')}`);
  if (sides.some((s) => !s.length)) return [];
  const area0 = quadArea(outline);
  const found: { quad: CardQuad; score: number; ch: number[]; weakest: number; aspectErr: number; fitPx: number }[] = [];
  for (const a of sides[0]!)
    for (const b of sides[1]!)
      for (const cc of sides[2]!)
        for (const d of sides[3]!) {
          const ls = [a.line, b.line, cc.line, d.line];
          const pts: Vec2[] = [];
          for (let i = 0; i < 4; i++) {
            const x = intersect(ls[(i + 3) % 4]!, ls[i]!);
            if (!x) break;
            pts.push(x);
          }
          if (pts.length < 4) continue;
          const quad = pts as CardQuad;
          const area = quadArea(quad);
          const rel = Math.sqrt(area / area0);
          if (!(rel >= 0.75 && rel <= 1.33)) continue;
          const full = quad.map(toFull);
          const aspect = rectangleAspect(full, K);
          if (!(Math.abs(aspect / CARD_ASPECT - 1) <= 0.15)) continue;
          // The card's pose from these four lines must agree with the face (distance and orientation).
          let pose: CardPose;
          try {
            pose = cardPoseFromCorners(orderCorners(full), K);
          } catch {
            continue;
          }
          if (pose.reprojectionErrorPx > 2 || !checkPrior(pose.depthMm, pose.normal, { ...prior, depthRatio: 1.2, maxTiltDeg: 25 }).ok) continue;
          // Tie-break towards the outer quad (a printed frame just inside the edge scores alike).
          found.push({
            quad, score: a.score + b.score + cc.score + d.score + 0.1 * rel, ch: [a.channel, b.channel, cc.channel, d.channel],
            weakest: Math.min(a.score, b.score, cc.score, d.score), aspectErr: Math.abs(aspect / CARD_ASPECT - 1), fitPx: pose.reprojectionErrorPx,
          });
        }
  found.sort((x, y) => y.score - x.score);
  log?.(`outline search: ${found.length} card-shaped quads consistent with the face, best ${found.slice(0, 3).map((f) => f.score.toFixed(2)).join(', ')}`);
  const ordered: typeof found = [];
  if (found.length) {
    const best = found[0]!;
    // A printed panel, band or frame edge is often stronger than the card's own edge against skin or hair,
    // so the best-scoring quad can be an inner one; the card's outline then encloses it with every side a
    // real edge (on the renders of six printed designs, test/browser/card-designs.test.js, 5-30 % larger in
    // area). The largest such quad that is card-shaped and consistent with the face goes first.
    const outer = found
      .filter((f) => f.weakest >= OUTER_MIN_SIDE && f.aspectErr <= 0.1 && f.fitPx <= 1 && quadArea(f.quad) <= 1.35 * quadArea(best.quad) && encloses(f.quad, best.quad, 1.5))
      .sort((x, y) => quadArea(y.quad) - quadArea(x.quad))[0];
    if (outer) ordered.push(outer);
    // Then, of the quads nearly as well supported as the best, the two outermost, the best, and the rest.
    const near = found.filter((f) => f.score >= best.score - 0.45).sort((x, y) => quadArea(y.quad) - quadArea(x.quad));
    const taken = new Set(ordered);
    for (const f of [...near.slice(0, 2), best, ...near.slice(2), ...found]) {
      if (ordered.length >= OUTLINE_CANDIDATES) break;
      if (!taken.has(f)) {
        taken.add(f);
        ordered.push(f);
      }
    }
  }
  // Each side is refined on the image that showed it (a white card on light skin differs in blue, not grey).
  return ordered.map((f) => {
    const corners = orderCorners(f.quad);
    // orderCorners may rotate the start: side i of `corners` runs from corners[i], which is f.quad[k + i].
    const k = f.quad.findIndex((p) => p.x === corners[0].x && p.y === corners[0].y);
    return { quad: corners, channels: [0, 1, 2, 3].map((i) => gs[f.ch[(k + i) % 4]!]!) };
  });
}

/**
 * How far (of the card's short side) a printed frame may lie inside the card's edge for the enclosing
 * outline to win over it: an ID's frame 1.5-2 mm inside is 3-4 % of the 54 mm side.
 */
const PRINTED_FRAME_MARGIN = 0.12;

/**
 * A margin is smooth when the median grey step between neighbouring samples along it is at most this
 * (grey levels) or 0.3 times the step just outside it. On the renders of six printed designs the right
 * outlines' margins read 0-0.3 (those of an ID card's printed frame up to 6), outlines through hair or a
 * photo box 2-11 on the side that is wrong.
 */
const SMOOTH_MARGIN = 0.5;

/**
 * The texture of the band 2.5 px inside and 2.5 px outside each side of a quad (image `g`'s coordinates):
 * the median absolute grey step between samples 1 px apart along the middle 70 % of the side.
 */
export function marginTexture(g: Gray, quad: readonly Vec2[]): { inside: number; outside: number }[] {
  const out: { inside: number; outside: number }[] = [];
  for (let i = 0; i < 4; i++) {
    const { a, len, ux, uy, nx, ny } = sideFrame(quad, i);
    const band = (offset: number): number => {
      const steps: number[] = [];
      let prev = NaN;
      for (let t = 0.15 * len; t <= 0.85 * len; t += 1) {
        const v = sample(g, a.x + ux * t + nx * offset, a.y + uy * t + ny * offset);
        if (Number.isFinite(prev) && Number.isFinite(v)) steps.push(Math.abs(v - prev));
        prev = v;
      }
      if (!steps.length) return Infinity;
      steps.sort((x, y) => x - y);
      return steps[steps.length >> 1]!;
    };
    out.push({ inside: band(-2.5), outside: band(2.5) });
  }
  return out;
}

/**
 * Colour distance (RGB, 0-255 a channel) under which the band just outside a side counts as the card's own
 * margin colour. On the renders of six printed designs: 0-2 for outlines on a printed box inside the card
 * (the card's pale margin beyond an ID's photo box), at least 24 beyond a right outline (a dark card against
 * dark hair), and 40-400 elsewhere.
 */
const CARD_COLOUR_BEYOND = 12;

/**
 * The side of `quad` (region coordinates, corners in order) just outside which the image has the colour of
 * the band just inside the opposite side (median colours along the middle 60 %, 2.5 px from the sides), or
 * null: the card then goes on beyond that side.
 */
export function cardBeyondSide(rgb: readonly Gray[], quad: readonly Vec2[]): number | null {
  const band = (i: number, offset: number): number[] | null => {
    const { a, len, ux, uy, nx, ny } = sideFrame(quad, i);
    const medians: number[] = [];
    for (const g of rgb) {
      const v: number[] = [];
      for (let t = 0.2 * len; t <= 0.8 * len; t += 1) {
        const x = sample(g, a.x + ux * t + nx * offset, a.y + uy * t + ny * offset);
        if (Number.isFinite(x)) v.push(x);
      }
      if (v.length < 4) return null;
      v.sort((p, q) => p - q);
      medians.push(v[v.length >> 1]!);
    }
    return medians;
  };
  for (let i = 0; i < 4; i++) {
    const outside = band(i, 2.5);
    const opposite = band((i + 2) % 4, -2.5);
    if (!outside || !opposite) continue;
    if (Math.hypot(...outside.map((v, k) => v - opposite[k]!)) < CARD_COLOUR_BEYOND) return i;
  }
  return null;
}

/** `quad` (corners in order) with side i (corner i to i + 1) moved `delta` px along its outward normal; null when sides do not meet. */
export function moveSide(quad: CardQuad, i: number, delta: number): CardQuad | null {
  const lines: Line[] = [0, 1, 2, 3].map((k) => {
    const { a, ux, uy, nx, ny } = sideFrame(quad, k);
    const d = k === i ? delta : 0;
    return { px: a.x + nx * d, py: a.y + ny * d, dx: ux, dy: uy };
  });
  const pts: Vec2[] = [];
  for (let k = 0; k < 4; k++) {
    const x = intersect(lines[(k + 3) % 4]!, lines[k]!);
    if (!x) return null;
    pts.push(x);
  }
  return pts as CardQuad;
}

/** A refined outline whose aspect is this far off the card's is tried with each side moved to fit it. */
const ASPECT_COMPLETION_MIN = 0.03;
/** Those tries run only while no consistent candidate is at least this confident. */
const COMPLETION_BELOW_CONFIDENCE = 0.9;

/**
 * The quads made from `quad` (region coordinates, corners in order) by moving one side parallel to
 * itself, outwards by up to 35 % of the short side, until the perspective aspect (`rectangleAspect`
 * through K, full-image coordinates by `toFull`) is the card's: one per side (of `sides`) where such a place exists
 * (a move under 1 px is left out). Exported for tests.
 */
export function aspectCompletions(quad: CardQuad, toFull: (p: Vec2) => Vec2, K: Intrinsics, sides: readonly number[] = [0, 1, 2, 3]): CardQuad[] {
  const short = shortSide(quad);
  const out: CardQuad[] = [];
  for (const i of sides) {
    const moved = (delta: number): CardQuad | null => moveSide(quad, i, delta);
    const err = (delta: number): number => {
      const q = moved(delta);
      return q ? Math.log(rectangleAspect(q.map(toFull), K) / CARD_ASPECT) : NaN;
    };
    // Scan outwards for a sign change of the log-aspect error, then bisect. Only outwards: printed edges lie
    // inside the card, so an outline on one is too small, never too large (moved inwards, a side of a
    // card read on its edge jumps to a printed frame inside it and gives the aspect back).
    const steps = 14;
    const span = 0.35 * short;
    let best: number | null = null;
    let prevD = 0;
    let prevE = err(prevD);
    for (let k = 1; k <= steps; k++) {
      const d = (span * k) / steps;
      const e = err(d);
      if (Number.isFinite(prevE) && Number.isFinite(e) && Math.sign(prevE) !== Math.sign(e)) {
        let lo = prevD;
        let hi = d;
        let elo = prevE;
        for (let it = 0; it < 30; it++) {
          const mid = (lo + hi) / 2;
          const em = err(mid);
          if (!Number.isFinite(em)) break;
          if (Math.sign(em) === Math.sign(elo)) {
            lo = mid;
            elo = em;
          } else hi = mid;
        }
        const root = (lo + hi) / 2;
        if (best === null || Math.abs(root) < Math.abs(best)) best = root;
      }
      prevD = d;
      prevE = e;
    }
    if (best === null || Math.abs(best) < 1) continue;
    const q = moved(best);
    if (q) out.push(q);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------------

function quadArea(q: readonly Vec2[]): number {
  let a = 0;
  for (let i = 0; i < q.length; i++) {
    const p = q[i]!;
    const r = q[(i + 1) % q.length]!;
    a += p.x * r.y - r.x * p.y;
  }
  return Math.abs(a) / 2;
}

/** Whether every corner of `inner` lies inside (or within `tolPx` of) the convex quad `outer`. */
function encloses(outer: readonly Vec2[], inner: readonly Vec2[], tolPx = 1): boolean {
  let sign = 0;
  for (let i = 0; i < 4; i++) {
    const a = outer[i]!;
    const b = outer[(i + 1) % 4]!;
    const c = (b.x - a.x) * (outer[(i + 2) % 4]!.y - a.y) - (b.y - a.y) * (outer[(i + 2) % 4]!.x - a.x);
    sign += Math.sign(c);
  }
  const s = Math.sign(sign) || 1;
  return inner.every((p) => {
    for (let i = 0; i < 4; i++) {
      const a = outer[i]!;
      const b = outer[(i + 1) % 4]!;
      const len = Math.hypot(b.x - a.x, b.y - a.y) || 1;
      if ((s * ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x))) / len < -tolPx) return false;
    }
    return true;
  });
}

/** Detects the card with an opencv.js instance already loaded (synchronous). */
export function detectCardWithCv(cv: OpenCV, image: ImageLike, options: CardDetectOptions = {}): CardDetectResult {
  const W = image.width;
  const H = image.height;
  if (!(image.data instanceof Uint8ClampedArray) || image.data.length < W * H * 4 || W < 16 || H < 16) {
    throw new TryOnError('invalid-argument', 'card-detect: expected an RGBA ImageData-like image of at least 16x16');
  }
  const K: Intrinsics = options.intrinsics ?? { fx: W, fy: W, cx: (W - 1) / 2, cy: (H - 1) / 2, width: W, height: H };
  const r = options.region ?? { x: 0, y: 0, width: W, height: H };
  const rx = Math.max(0, Math.floor(r.x));
  const ry = Math.max(0, Math.floor(r.y));
  const rw = Math.min(W - rx, Math.ceil(r.width));
  const rh = Math.min(H - ry, Math.ceil(r.height));
  if (rw < 16 || rh < 16) return { corners: null, confidence: 0, reason: 'The search region is empty or too small.' };
  const tol = options.aspectTolerance ?? 0.12;
  const minArea = (options.minAreaFraction ?? 0.003) * rw * rh;
  const maxArea = (options.maxAreaFraction ?? 0.6) * rw * rh;

  const mats: { delete(): void }[] = [];
  const keep = <T extends { delete(): void }>(m: T): T => {
    mats.push(m);
    return m;
  };
  try {
    const rgba = keep(cv.matFromImageData({ data: image.data, width: W, height: H }));
    const rect = new cv.Rect(rx, ry, rw, rh);
    const roi = keep(rgba.roi(rect));
    const gray = keep(new cv.Mat());
    cv.cvtColor(roi, gray, cv.COLOR_RGBA2GRAY);
    const blurred = keep(new cv.Mat());
    cv.GaussianBlur(gray, blurred, new cv.Size(5, 5), 0, 0, cv.BORDER_DEFAULT);
    const kernel = keep(cv.getStructuringElement(cv.MORPH_RECT, new cv.Size(3, 3)));
    const edges = keep(new cv.Mat());
    const contours = keep(new cv.MatVector());
    const hierarchy = keep(new cv.Mat());
    const contourSets: number[][] = [];
    // Several Canny thresholds: a card edge against a similar background (a bright window, light
    // hair) is weak, and one weak side opens the contour.
    /** Keeps the contours of `binary` whose area could be the card's (a little slack either way). */
    const collectContours = (binary: unknown, mode: number) => {
      cv.findContours(binary, contours, hierarchy, mode, cv.CHAIN_APPROX_SIMPLE);
      const n = contours.size();
      for (let i = 0; i < n; i++) {
        const c = contours.get(i);
        try {
          const area = Math.abs(cv.contourArea(c));
          if (area >= minArea * 0.7 && area <= maxArea * 1.3) contourSets.push(Array.from(c.data32S as Int32Array));
        } finally {
          c.delete();
        }
      }
    };
    const lo = options.cannyLow ?? 30;
    const hi = options.cannyHigh ?? 90;
    const blurred3 = keep(new cv.Mat());
    cv.GaussianBlur(gray, blurred3, new cv.Size(3, 3), 0, 0, cv.BORDER_DEFAULT);
    // (blur, threshold factor, dilate): the light blur without dilation keeps a small card's border apart
    // from printing a few pixels inside it.
    const passes: [unknown, number, boolean][] = [
      [blurred, 1, true],
      [blurred, 0.5, true],
      [blurred, 0.25, true],
      [blurred3, 1, false],
      [blurred3, 0.5, false],
    ];
    for (const [src, f, dil] of passes) {
      cv.Canny(src, edges, lo * f, hi * f, 3, true);
      if (dil) cv.dilate(edges, edges, kernel);
      collectContours(edges, cv.RETR_LIST);
    }

    // Bright-blob passes: the card's light face against a darker surround (Otsu and two higher levels),
    // opened to cut thin bridges to hair or background.
    const bin = keep(new cv.Mat());
    const otsu = cv.threshold(blurred, bin, 0, 255, cv.THRESH_BINARY + cv.THRESH_OTSU);
    for (const level of [otsu, otsu + (255 - otsu) / 3, otsu + (2 * (255 - otsu)) / 3]) {
      cv.threshold(blurred, bin, level, 255, cv.THRESH_BINARY);
      cv.morphologyEx(bin, bin, cv.MORPH_OPEN, kernel);
      collectContours(bin, cv.RETR_EXTERNAL);
    }

    // Lightly smoothed float copy for the sub-pixel step (sigma 1 px).
    const fine = keep(new cv.Mat());
    cv.GaussianBlur(gray, fine, new cv.Size(5, 5), 1, 1, cv.BORDER_DEFAULT);
    const g: Gray = { data: Float32Array.from(fine.data as Uint8Array), width: rw, height: rh };
    /** The region's grey as it is (no smoothing), for the texture of the card's margins. */
    const raw: Gray = { data: Float32Array.from(gray.data as Uint8Array), width: rw, height: rh };
    /** Red, green and blue of the region, smoothed like `g` (the outline search) or as they are (the margins' colour). */
    let rgb: Gray[] | null = null;
    let rgbRaw: Gray[] | null = null;
    const colourChannels = (): Gray[] => (rgb ??= splitColour(true));
    const rawColourChannels = (): Gray[] => (rgbRaw ??= splitColour(false));
    const splitColour = (smooth: boolean): Gray[] => {
      const planes = keep(new cv.MatVector());
      cv.split(roi, planes);
      const out: Gray[] = [];
      for (let c = 0; c < 3; c++) {
        const plane = planes.get(c);
        const sm = new cv.Mat();
        try {
          if (smooth) cv.GaussianBlur(plane, sm, new cv.Size(5, 5), 1, 1, cv.BORDER_DEFAULT);
          out.push({ data: Float32Array.from((smooth ? sm : plane).data as Uint8Array), width: rw, height: rh });
        } finally {
          plane.delete();
          sm.delete();
        }
      }
      return out;
    };

    /** Refines a coarse quad (region coordinates) and scores it; null when it is not a card. */
    const refineCandidate = (gray: Gray | readonly Gray[], quad: CardQuad, coarseAspectErr: number, firstSearch?: number): CardDetection | null => {
      const log = options.debug;
      log?.(`candidate ${JSON.stringify(quad.map((p) => [+(p.x + rx).toFixed(1), +(p.y + ry).toFixed(1)]))} aspect error ${coarseAspectErr.toFixed(3)}`);
      const ref = refineQuad(gray, quad, log, firstSearch);
      if (!ref) return null;
      const full = ref.corners.map((p) => ({ x: p.x + rx, y: p.y + ry })) as CardQuad;
      const aspect = rectangleAspect(full, K);
      const aspectErr = Math.abs(aspect / CARD_ASPECT - 1);
      // The card model fitted to the corners: its reprojection error is the aspect mismatch in pixels,
      // meaningful at any card size (the aspect ratio itself is noisy for small, tilted cards).
      let pose: CardPose | null = null;
      try {
        pose = cardPoseFromCorners(full, K);
      } catch {
        pose = null;
      }
      const fitPx = pose ? pose.reprojectionErrorPx : Infinity;
      if (!(aspectErr <= tol) && !(fitPx <= 0.75)) {
        log?.(`refined aspect error ${aspectErr.toFixed(3)}, card fit ${fitPx.toFixed(2)} px: too large`);
        return null;
      }
      const shape = Math.min(aspectErr / (tol / 2), fitPx / 0.5);
      // Scattered edge points say the outline may follow texture instead of an edge, unless the card's
      // margins inside every side are smooth: then the scatter comes from beyond the edge (a dark card
      // against dark hair), and the line through them is still the card's.
      const margins = marginTexture(raw, ref.corners);
      const smooth = margins.every((m) => m.inside <= SMOOTH_MARGIN || (Number.isFinite(m.outside) && m.inside <= 0.3 * m.outside));
      const scatter = smooth ? 1 : Math.exp(-((ref.residual / 0.6) ** 2));
      const confidence = Math.min(1, ref.support / 0.9) * Math.exp(-(shape ** 2)) * scatter;
      log?.(`  margins inside|outside ${margins.map((m) => `${m.inside.toFixed(1)}|${m.outside.toFixed(1)}`).join(' ')}${smooth ? ' smooth' : ''}`);
      const det: CardDetection = { corners: full, confidence, aspect, edgeResidualPx: ref.residual, edgeSupport: ref.support, depthMm: pose ? pose.depthMm : NaN };
      if (options.expected && !pose) {
        det.faceConsistent = false;
        det.doubt = 'the outline found does not give a card pose';
      } else if (options.expected && pose) {
        const check = checkPrior(pose.depthMm, pose.normal, options.expected);
        det.faceConsistent = check.ok;
        det.depthRatio = check.ratio;
        if (check.angle !== undefined) det.tiltFromFaceDeg = check.angle;
        if (check.doubt) det.doubt = check.doubt;
        log?.(`  refined: confidence ${confidence.toFixed(2)}, depth ${pose.depthMm.toFixed(0)} mm (x${check.ratio.toFixed(2)} expected), tilt from face ${check.angle?.toFixed(1)} deg: ${check.ok ? 'consistent' : 'inconsistent'}`);
        const beyond = cardBeyondSide(rawColourChannels(), ref.corners);
        if (beyond !== null) {
          det.cardBeyondSide = beyond;
          log?.(`  the card's margin colour continues beyond side ${beyond}`);
        }
      }
      return det;
    };
    /**
     * With a face prior: of the candidates consistent with the face, the most confident one, or the outermost
     * quad enclosing it that is at least 0.85 times as confident, at most 1.2 times its area and with every
     * corner within 12 % of the short side (3 px at least) of its corners (a printed frame just inside the
     * edge is enclosed by the card and, at a near-card size, passes the distance check too; a larger quad,
     * or one with a side far out, is the card plus its surroundings). Without one, or when none is consistent:
     * confident, then larger quads.
     */
    const pickCard = (list: CardDetection[]): CardDetection | null => {
      const consistent = list.filter((d) => d.faceConsistent === true);
      if (consistent.length) {
        const best = consistent.reduce((a, b) => (b.confidence > a.confidence ? b : a));
        // An enclosing quad nearly as confident, every corner close to the best's, is the card around a
        // printed frame just inside its edge. One side far out is the card plus an edge beside it (a white
        // card's side taken on the skin 15 px beyond it, 0.82 confident against the card's 0.93).
        const frameMargin = Math.max(3, PRINTED_FRAME_MARGIN * shortSide(best.corners));
        const outer = consistent.filter(
          (d) =>
            d.confidence >= 0.85 * best.confidence &&
            quadArea(d.corners) <= 1.2 * quadArea(best.corners) &&
            encloses(d.corners, best.corners) &&
            d.corners.every((c, i) => Math.hypot(c.x - best.corners[i]!.x, c.y - best.corners[i]!.y) <= frameMargin),
        );
        return outer.sort((a, b) => quadArea(b.corners) - quadArea(a.corners))[0] ?? best;
      }
      let best: CardDetection | null = null;
      let bestScore = -1;
      for (const d of list) {
        const score = d.confidence * (1 + 0.2 * Math.sqrt(quadArea(d.corners) / (rw * rh)));
        if (score > bestScore) {
          best = d;
          bestScore = score;
        }
      }
      return best;
    };
    interface Cand {
      quad: CardQuad;
      aspectErr: number;
      area: number;
    }
    const cands: Cand[] = [];
    let quads = 0;
    for (const pts of contourSets) {
      const c = cv.matFromArray(pts.length / 2, 1, cv.CV_32SC2, pts);
      const hull = new cv.Mat();
      const approx = new cv.Mat();
      try {
        cv.convexHull(c, hull, false, true);
        const peri = cv.arcLength(hull, true);
        for (const eps of [0.02, 0.035, 0.05]) {
          cv.approxPolyDP(hull, approx, eps * peri, true);
          if (approx.rows === 4) break;
        }
        if (approx.rows !== 4 || !cv.isContourConvex(approx)) {
          if (options.debug) {
            const r2 = cv.boundingRect(hull);
            options.debug(`contour bbox ${r2.x + rx},${r2.y + ry},${r2.width}x${r2.height}: ${approx.rows} vertices`);
          }
          continue;
        }
        quads++;
        const d = approx.data32S as Int32Array;
        const quad = orderCorners([0, 1, 2, 3].map((k) => ({ x: d[2 * k]!, y: d[2 * k + 1]! })));
        const qa = quadArea(quad);
        if (qa < minArea || qa > maxArea) continue;
        const full = quad.map((p) => ({ x: p.x + rx, y: p.y + ry }));
        const aspect = rectangleAspect(full, K);
        const aspectErr = Math.abs(aspect / CARD_ASPECT - 1);
        // Small quads make the perspective-corrected aspect unreliable before refinement: also let through
        // quads whose plain side ratio is roughly card-like; the refined corners decide.
        const sideRatio =
          (Math.hypot(full[1]!.x - full[0]!.x, full[1]!.y - full[0]!.y) + Math.hypot(full[2]!.x - full[3]!.x, full[2]!.y - full[3]!.y)) /
          (Math.hypot(full[3]!.x - full[0]!.x, full[3]!.y - full[0]!.y) + Math.hypot(full[2]!.x - full[1]!.x, full[2]!.y - full[1]!.y));
        const ratio = Math.max(sideRatio, 1 / sideRatio) / CARD_ASPECT;
        if (!(aspectErr <= tol * 1.5) && !(ratio > 0.7 && ratio < 1.4)) {
          options.debug?.(`quad ${JSON.stringify(full.map((p) => [p.x, p.y]))} rejected: aspect ${aspect.toFixed(3)}`);
          continue;
        }
        // Skip near-duplicates (inner and outer side of one dilated edge, the same card at each threshold).
        if (cands.some((o) => o.quad.every((p, k) => Math.hypot(p.x - quad[k]!.x, p.y - quad[k]!.y) < 1.5))) continue;
        cands.push({ quad, aspectErr, area: qa });
      } finally {
        c.delete();
        hull.delete();
        approx.delete();
      }
    }
    if (!cands.length && !(options.expected && priorOutline(options.expected, K))) {
      return {
        corners: null,
        confidence: 0,
        reason: quads
          ? 'No card-shaped rectangle found (aspect 85.6 x 54 mm): hold the whole card flat, facing the camera.'
          : 'No card found: hold the card flat on your forehead, fully in view, against a contrasting background.',
      };
    }
    const refined = cands.map((c) => refineCandidate(g, c.quad, c.aspectErr)).filter((d): d is CardDetection => d !== null);
    // Around the outline the face predicts: the four sides searched directly (a card whose outer edge
    // is faint against hair or skin does not close a contour).
    const outline = options.expected ? priorOutline(options.expected, K) : null;
    if (outline) {
      options.debug?.(`predicted outline ${JSON.stringify(outline.map((p) => [+p.x.toFixed(1), +p.y.toFixed(1)]))}`);
      const toFull = (p: Vec2): Vec2 => ({ x: p.x + rx, y: p.y + ry });
      const toRegion = (p: Vec2): Vec2 => ({ x: p.x - rx, y: p.y - ry });
      const local = outline.map(toRegion) as CardQuad;
      const channels = [g, ...colourChannels()];
      const outlined: { det: CardDetection; sideImages: Gray[] }[] = [];
      for (const { quad, channels: sideImages } of searchAroundOutline(channels, local, toFull, K, options.expected!, options.debug)) {
        const d = refineCandidate(sideImages, quad, NaN, 2.5);
        if (d) {
          refined.push(d);
          outlined.push({ det: d, sideImages });
        }
      }
      // Three sides right and the fourth on a printed edge (a barcode band's lower edge 5 mm inside the
      // card's) make an outline that is not card-shaped: the card's known aspect says where the fourth side
      // must be, so each side in turn is moved there and refined; a more confident result replaces the
      // outline. Only while nothing confident is found (each try is a refinement), on the three most
      // confident consistent outlines.
      const confident = refined.some((d) => d.faceConsistent === true && d.confidence >= COMPLETION_BELOW_CONFIDENCE);
      if (!confident) {
        const tries = outlined
          .filter(({ det }) => det.faceConsistent === true && Math.abs(det.aspect / CARD_ASPECT - 1) >= ASPECT_COMPLETION_MIN)
          .sort((a, b) => b.det.confidence - a.det.confidence)
          .slice(0, 3);
        for (const { det, sideImages } of tries) {
          let best: CardDetection | null = null;
          for (const moved of aspectCompletions(det.corners.map(toRegion) as CardQuad, toFull, K)) {
            const c = refineCandidate(sideImages, moved, NaN, 2.5);
            if (c && c.faceConsistent === true && c.confidence > (best?.confidence ?? det.confidence)) best = c;
          }
          if (best) refined[refined.indexOf(det)] = best;
        }
      }
      // A consistent outline past one side of which the card's own margin colour goes on has that side on a
      // printed edge inside the card (an ID's frame 1.5 mm in, a barcode band's edge 1-2 mm in). That side
      // alone is searched further out, at every pixel up to `PRINTED_FRAME_MARGIN` of the short side (a
      // small card's perspective aspect is too noisy to say where), each start refined; the most confident
      // result that is consistent and past which the card's colour no longer goes on replaces the outline,
      // whatever its confidence: the outline itself is known to be inside the card, and the replacement's
      // own confidence decides between measuring and the corner editor (pre-filled nearer the card).
      for (const { det, sideImages } of outlined) {
        const at = refined.indexOf(det);
        if (at < 0 || det.faceConsistent !== true || det.cardBeyondSide === undefined) continue;
        const side = det.cardBeyondSide;
        const local = det.corners.map(toRegion) as CardQuad;
        const reach = Math.max(3, PRINTED_FRAME_MARGIN * shortSide(local));
        let best: CardDetection | null = null;
        for (let delta = 1.5; delta <= reach + 1e-9; delta += 1) {
          const moved = moveSide(local, side, delta);
          const c = moved && refineCandidate(sideImages, moved, NaN, 1.5);
          if (c && c.faceConsistent === true && c.cardBeyondSide === undefined && c.confidence > (best?.confidence ?? 0)) best = c;
        }
        options.debug?.(`  beyond side ${side}: ${best ? `completed, confidence ${best.confidence.toFixed(2)}` : 'no completion'}`);
        if (best) refined[at] = best;
      }
    }
    const best = pickCard(refined);
    if (!best) {
      return {
        corners: null,
        confidence: 0,
        reason: 'The card edges could not be located precisely: hold the card still, fully in view, without covering its edges.',
      };
    }
    return best;
  } finally {
    for (const m of mats.reverse()) m.delete();
  }
}

/** Loads opencv.js if needed (`options.cv` or `loadOpenCV(options.openCVUrl)`) and detects the card. */
export async function detectCard(image: ImageLike, options: CardDetectOptions = {}): Promise<CardDetectResult> {
  const cv = options.cv ?? (await loadOpenCV(options.openCVUrl));
  return detectCardWithCv(cv, image, options);
}
