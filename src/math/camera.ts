import type { Intrinsics, Vec2, Vec3 } from './types.js';

/**
 * The intrinsics prior used until a camera is calibrated: a horizontal field of view of 62 degrees over the
 * image's long side, principal point at the centre. Typical laptop and phone front cameras span about
 * 50-95 degrees, so metric depth under this prior can be off by 15 % or more; the viewer reports
 * `intrinsicsSource: 'prior'` so a page can suggest calibrating.
 */
export const PRIOR_HORIZONTAL_FOV_DEG = 62;
/** One standard deviation of the prior's focal length error, as a fraction. */
export const PRIOR_FOCAL_RELATIVE_ERROR = 0.15;

export function priorIntrinsics(width: number, height: number, fovDeg = PRIOR_HORIZONTAL_FOV_DEG): Intrinsics {
  const long = Math.max(width, height);
  const f = long / 2 / Math.tan((fovDeg * Math.PI) / 360);
  // The image's centre with pixel centres at integers (see Intrinsics).
  return { fx: f, fy: f, cx: (width - 1) / 2, cy: (height - 1) / 2, width, height };
}

/**
 * The same camera at another resolution of the same aspect (for example 1280x720 calibrated, 640x360 used).
 * The image's edges map onto each other: u + 0.5 scales (pixel centres at integers, see Intrinsics).
 */
export function rescaleIntrinsics(k: Intrinsics, width: number, height: number): Intrinsics {
  const sx = width / k.width;
  const sy = height / k.height;
  const out: Intrinsics = { fx: k.fx * sx, fy: k.fy * sy, cx: (k.cx + 0.5) * sx - 0.5, cy: (k.cy + 0.5) * sy - 0.5, width, height };
  if (k.k1 !== undefined) out.k1 = k.k1;
  if (k.k2 !== undefined) out.k2 = k.k2;
  return out;
}

/** Horizontal field of view in degrees. */
export function horizontalFovDeg(k: Intrinsics): number {
  return (2 * Math.atan(k.width / 2 / k.fx) * 180) / Math.PI;
}

/** OpenCV pinhole projection of a camera-frame point (y down, z forward) to pixels, with radial k1, k2. */
export function projectPoint(k: Intrinsics, p: Vec3): Vec2 {
  let x = p.x / p.z;
  let y = p.y / p.z;
  if (k.k1 || k.k2) {
    const r2 = x * x + y * y;
    const d = 1 + (k.k1 ?? 0) * r2 + (k.k2 ?? 0) * r2 * r2;
    x *= d;
    y *= d;
  }
  return { x: k.fx * x + k.cx, y: k.fy * y + k.cy };
}

/**
 * Pixel to undistorted normalised image coordinates (x / z, y / z): the inverse of `projectPoint`, radial
 * k1, k2 inverted by fixed-point iteration.
 */
export function normalizePoint(k: Intrinsics, p: Vec2): [number, number] {
  const xd = (p.x - k.cx) / k.fx;
  const yd = (p.y - k.cy) / k.fy;
  const k1 = k.k1 ?? 0;
  const k2 = k.k2 ?? 0;
  if (k1 === 0 && k2 === 0) return [xd, yd];
  let x = xd;
  let y = yd;
  for (let i = 0; i < 20; i++) {
    const r2 = x * x + y * y;
    const f = 1 + k1 * r2 + k2 * r2 * r2;
    x = xd / f;
    y = yd / f;
  }
  return [x, y];
}

/** The camera-frame point at depth `z` (mm) seen at pixel `p` (distortion ignored). */
export function backProject(k: Intrinsics, p: Vec2, z: number): Vec3 {
  return { x: ((p.x - k.cx) / k.fx) * z, y: ((p.y - k.cy) / k.fy) * z, z };
}

export function isValidIntrinsics(k: unknown): k is Intrinsics {
  if (typeof k !== 'object' || k === null) return false;
  const o = k as Record<string, unknown>;
  const pos = (v: unknown) => typeof v === 'number' && Number.isFinite(v) && v > 0;
  const fin = (v: unknown) => typeof v === 'number' && Number.isFinite(v);
  return pos(o.fx) && pos(o.fy) && fin(o.cx) && fin(o.cy) && pos(o.width) && pos(o.height);
}

/**
 * Image pixel coordinate of a MediaPipe normalised landmark coordinate: MediaPipe measures from the image's
 * edge (0 .. 1 across it), the SDK from pixel centres (OpenCV), so u = x * size - 0.5.
 */
export function landmarkToPixel(normalized: number, size: number): number {
  return normalized * size - 0.5;
}
