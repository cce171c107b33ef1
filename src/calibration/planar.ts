/**
 * Planar-target geometry: the seed paper's treatment of an open hand as a flat calibration target, the
 * homography / Zhang closed form used to initialise the bundle adjustment without OpenCV, and the paper's
 * method itself (OpenCV `calibrateCameraExtended` on per-view planar targets).
 */
import { crossArray, symmetricEigen } from '../math/linalg.js';
import { nearestRotation, type Mat3 } from '../math/rotation.js';
import type { CameraMatrix, V3, Vec2, Vec3 } from '../math/types.js';
import { fitPlane } from './hand-geometry.js';

/** The points expressed in 2D coordinates of their best-fit plane (mm in, mm out), centred on the centroid. */
export function planarTarget(points: readonly Vec3[]): { xy: Float64Array; rms: number } {
  const pl = fitPlane(points);
  const xy = new Float64Array(points.length * 2);
  points.forEach((p, i) => {
    const d = [p.x - pl.centroid[0], p.y - pl.centroid[1], p.z - pl.centroid[2]];
    xy[i * 2] = d[0]! * pl.u[0] + d[1]! * pl.u[1] + d[2]! * pl.u[2];
    xy[i * 2 + 1] = d[0]! * pl.v[0] + d[1]! * pl.v[1] + d[2]! * pl.v[2];
  });
  return { xy, rms: pl.rms };
}

/**
 * DLT homography H (row-major 3x3) with Hartley normalisation, mapping plane points (x, y) to image points
 * (u, v): [u v 1]^T ~ H [x y 1]^T.
 */
export function homography(src: ArrayLike<number>, dst: ArrayLike<number>, count: number): number[] | null {
  const norm = (a: ArrayLike<number>) => {
    let mx = 0, my = 0;
    for (let i = 0; i < count; i++) { mx += a[i * 2]! / count; my += a[i * 2 + 1]! / count; }
    let d = 0;
    for (let i = 0; i < count; i++) d += Math.hypot(a[i * 2]! - mx, a[i * 2 + 1]! - my) / count;
    const s = d > 0 ? Math.SQRT2 / d : 1;
    return { mx, my, s };
  };
  const ns = norm(src);
  const nd = norm(dst);
  const ata = new Float64Array(81);
  const row = new Float64Array(9);
  const add = () => {
    for (let a = 0; a < 9; a++) for (let b = 0; b < 9; b++) ata[a * 9 + b]! += row[a]! * row[b]!;
  };
  for (let i = 0; i < count; i++) {
    const x = (src[i * 2]! - ns.mx) * ns.s, y = (src[i * 2 + 1]! - ns.my) * ns.s;
    const u = (dst[i * 2]! - nd.mx) * nd.s, v = (dst[i * 2 + 1]! - nd.my) * nd.s;
    row.set([x, y, 1, 0, 0, 0, -u * x, -u * y, -u]);
    add();
    row.set([0, 0, 0, x, y, 1, -v * x, -v * y, -v]);
    add();
  }
  const { vectors } = symmetricEigen(ata, 9);
  const h = Array.from({ length: 9 }, (_, k) => vectors[k * 9]!);
  // Denormalise: H = Td^-1 Hn Ts.
  const ts = [ns.s, 0, -ns.s * ns.mx, 0, ns.s, -ns.s * ns.my, 0, 0, 1];
  const tdi = [1 / nd.s, 0, nd.mx, 0, 1 / nd.s, nd.my, 0, 0, 1];
  const mul = (a: number[], b: number[]) => {
    const r = new Array<number>(9).fill(0);
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) for (let k = 0; k < 3; k++) r[i * 3 + j]! += a[i * 3 + k]! * b[k * 3 + j]!;
    return r;
  };
  const H = mul(tdi, mul(h, ts));
  if (!H.every(Number.isFinite)) return null;
  return H;
}

/**
 * Zhang's closed form for a single focal length with the principal point known (square pixels, no skew):
 * each homography gives h1' w h2 = 0 and h1' w h1 = h2' w h2 with w = diag(1/f^2, 1/f^2, 1).
 * Returns NaN when the views do not constrain f (fronto-parallel).
 */
export function closedFormFocal(hs: readonly number[][], cx: number, cy: number): number {
  let saa = 0, sab = 0;
  for (const H0 of hs) {
    // Shift the principal point to the origin: H = T H0.
    const H = [
      H0[0]! - cx * H0[6]!, H0[1]! - cx * H0[7]!, H0[2]! - cx * H0[8]!,
      H0[3]! - cy * H0[6]!, H0[4]! - cy * H0[7]!, H0[5]! - cy * H0[8]!,
      H0[6]!, H0[7]!, H0[8]!,
    ];
    const h1 = [H[0]!, H[3]!, H[6]!];
    const h2 = [H[1]!, H[4]!, H[7]!];
    const sc = 1 / (Math.hypot(...h1) * Math.hypot(...h2));
    // (a x + b = 0) with x = 1/f^2.
    const eqs: [number, number][] = [
      [(h1[0]! * h2[0]! + h1[1]! * h2[1]!) * sc, h1[2]! * h2[2]! * sc],
      [(h1[0]! ** 2 + h1[1]! ** 2 - h2[0]! ** 2 - h2[1]! ** 2) * sc, (h1[2]! ** 2 - h2[2]! ** 2) * sc],
    ];
    for (const [a, b] of eqs) { saa += a * a; sab += a * b; }
  }
  const x = -sab / saa;
  return x > 0 ? 1 / Math.sqrt(x) : NaN;
}

/**
 * Pose of the plane frame (x, y in the plane, z = normal) from a homography and known intrinsics:
 * R = [r1 r2 r1 x r2] (made orthonormal), t in the plane points' unit.
 */
export function poseFromHomography(H: readonly number[], fx: number, fy: number, cx: number, cy: number): { r: Mat3; t: V3 } {
  const kinv = (c: number) => {
    const x = H[c]!, y = H[3 + c]!, z = H[6 + c]!;
    return [(x - cx * z) / fx, (y - cy * z) / fy, z];
  };
  const a1 = kinv(0), a2 = kinv(1), a3 = kinv(2);
  let lam = 2 / (Math.hypot(a1[0]!, a1[1]!, a1[2]!) + Math.hypot(a2[0]!, a2[1]!, a2[2]!));
  if (a3[2]! * lam < 0) lam = -lam;
  const r1 = a1.map((x) => x * lam);
  const r2 = a2.map((x) => x * lam);
  const r3 = crossArray(r1, r2);
  const m: Mat3 = [r1[0]!, r2[0]!, r3[0], r1[1]!, r2[1]!, r3[1], r1[2]!, r2[2]!, r3[2]];
  const r = nearestRotation(m);
  return { r, t: [a3[0]! * lam, a3[1]! * lam, a3[2]! * lam] };
}

/* ------------------------------------------------------------------------------------------------ */
/* The paper's method through OpenCV.                                                                 */

// opencv.js has no usable types for our purposes here: keep the surface we use explicit and loose.
// eslint-disable-next-line @typescript-eslint/no-explicit-any
export type OpenCV = any;

export interface PlanarCalibrationResult extends CameraMatrix {
  distortion: number[];
  rms: number;
  fxStd: number;
}

/**
 * Zhang's calibration (OpenCV `calibrateCameraExtended`) on per-view planar targets: each view's hand,
 * flattened onto its own best-fit plane, is its own target. Flags: CALIB_FIX_ASPECT_RATIO (fx = fy),
 * CALIB_ZERO_TANGENT_DIST, CALIB_FIX_K3 and, unless `estimateDistortion`, CALIB_FIX_K1 | CALIB_FIX_K2 (with
 * 21 noisy points per view free k1/k2 run away: k2 ~ 20 on the synthetic sets); principal point estimated
 * unless `fixPrincipalPoint`.
 * Every Mat created here is freed, also on error.
 */
export function calibratePlanarOpenCV(
  cv: OpenCV,
  targets: readonly Float64Array[],
  images: readonly (readonly Vec2[])[],
  imageSize: { width: number; height: number },
  fixPrincipalPoint: boolean,
  estimateDistortion = false,
): PlanarCalibrationResult {
  const mats: { delete(): void }[] = [];
  const track = <T extends { delete(): void }>(m: T): T => {
    mats.push(m);
    return m;
  };
  try {
    const objectPoints = track(new cv.MatVector());
    const imagePoints = track(new cv.MatVector());
    targets.forEach((xy, v) => {
      const n = xy.length / 2;
      const obj: number[] = [];
      const img: number[] = [];
      for (let i = 0; i < n; i++) {
        obj.push(xy[i * 2]!, xy[i * 2 + 1]!, 0);
        img.push(images[v]![i]!.x, images[v]![i]!.y);
      }
      const om = track(cv.matFromArray(n, 1, cv.CV_32FC3, obj));
      const im = track(cv.matFromArray(n, 1, cv.CV_32FC2, img));
      objectPoints.push_back(om);
      imagePoints.push_back(im);
    });
    const f0 = Math.max(imageSize.width, imageSize.height);
    const cameraMatrix = track(
      cv.matFromArray(3, 3, cv.CV_64F, [f0, 0, (imageSize.width - 1) / 2, 0, f0, (imageSize.height - 1) / 2, 0, 0, 1]),
    );
    const distCoeffs = track(cv.Mat.zeros(5, 1, cv.CV_64F));
    const rvecs = track(new cv.MatVector());
    const tvecs = track(new cv.MatVector());
    const stdIntr = track(new cv.Mat());
    const stdExtr = track(new cv.Mat());
    const perView = track(new cv.Mat());
    let flags = cv.CALIB_ZERO_TANGENT_DIST | cv.CALIB_FIX_ASPECT_RATIO | (estimateDistortion ? cv.CALIB_FIX_K3 : cv.CALIB_FIX_K1 | cv.CALIB_FIX_K2 | cv.CALIB_FIX_K3);
    if (fixPrincipalPoint) flags |= cv.CALIB_FIX_PRINCIPAL_POINT;
    const criteria = new cv.TermCriteria(cv.TermCriteria_COUNT + cv.TermCriteria_EPS, 100, 1e-9);
    const size = new cv.Size(imageSize.width, imageSize.height);
    const rms: number = cv.calibrateCameraExtended(
      objectPoints, imagePoints, size, cameraMatrix, distCoeffs, rvecs, tvecs, stdIntr, stdExtr, perView, flags, criteria,
    );
    // MatVector.get returns new Mat handles: free them too.
    for (let i = 0; i < rvecs.size(); i++) track(rvecs.get(i));
    for (let i = 0; i < tvecs.size(); i++) track(tvecs.get(i));
    const k = cameraMatrix.data64F as Float64Array;
    const d = Array.from(distCoeffs.data64F as Float64Array);
    const sd = stdIntr.rows > 0 ? (stdIntr.data64F as Float64Array) : new Float64Array(4);
    // With CALIB_FIX_ASPECT_RATIO OpenCV optimises fy and derives fx = fy: its std sits at index 1.
    const fxStd = sd[0]! > 0 ? sd[0]! : (sd[1] ?? NaN);
    return { fx: k[0]!, fy: k[4]!, cx: k[2]!, cy: k[5]!, distortion: d, rms, fxStd };
  } finally {
    for (const m of mats.reverse()) {
      try { m.delete(); } catch { /* already freed */ }
    }
  }
}
