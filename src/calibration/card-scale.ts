/**
 * An ID-1 card (ISO/IEC 7810: 85.60 x 53.98 mm: bank, ID and loyalty cards) as a metric ruler.
 *
 * `cardPoseFromCorners` turns the card's four image corners (the virtual sharp corners where the side
 * lines meet, in pixels, detected or dragged by the shopper) and the camera intrinsics into the card's
 * pose in millimetres: a homography from the metric card rectangle to normalised image coordinates,
 * decomposed into R, t and refined by Gauss-Newton on the reprojection error (lens distortion k1, k2
 * included). `faceScaleFromCard` then measures the shopper's iris diameter and pupillary distance, taking
 * the iris centres to lie `irisOffsetMm` behind the card plane (the card held flat on the forehead).
 *
 * Pure TypeScript, no opencv: runs in Node, in a Worker and on the try-on path.
 *
 * Card coordinates: origin at the card centre, x along the long side (towards the image-right corner TR),
 * y along the short side (towards BL), z = x cross y, pointing away from the camera for a card that faces
 * it. Camera coordinates: OpenCV (x right, y down, z forward), millimetres.
 */
import { TryOnError } from '../core/errors.js';
import { landmarkToPixel, normalizePoint, projectPoint } from '../math/camera.js';
import { crossArray, invertMatrix, solveLinear } from '../math/linalg.js';
import { mulMat3, nearestRotationPolar, rodriguesArray, type Mat3 } from '../math/rotation.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';
import { distance3 } from '../math/vec.js';

/** ISO/IEC 7810 ID-1, millimetres. */
export const ID1_CARD_MM = { width: 85.6, height: 53.98 } as const;
/** ID-1 thickness, millimetres (0.76 mm nominal). */
export const ID1_CARD_THICKNESS_MM = 0.76;

/**
 * Default offset of the iris plane behind the card plane, along the card normal, in millimetres.
 *
 * Measured on MediaPipe's canonical face model (face_model_with_iris.obj, centimetres): a card pressed
 * flat on the forehead with its lower edge on the brow ridge touches the midline at the glabella
 * (landmark 9: y 4.89, z 5.39) and near the hairline (landmark 10: y 8.26, z 4.48), so it lies tangent to
 * the forehead, tilted about 15 degrees back from the face's vertical. The iris centres (468/473: y 2.64,
 * z 3.83) then lie 20.9 mm behind that plane along its normal, plus the card's 0.76 mm thickness: 21.7 mm,
 * rounded to 22 mm. (Measured along the face's forward axis instead, the card centre sits only about 9.4 mm
 * in front of the iris plane, because the iris is 44 mm below the card centre and the card is tilted; the
 * plane-offset model captures both, whatever the head pose.) Forehead slope and brow prominence vary
 * between people, hence `IRIS_OFFSET_SIGMA_MM`.
 */
export const IRIS_OFFSET_MM = 22;
/** One standard deviation of the iris-plane offset between people and card placements (mm). */
export const IRIS_OFFSET_SIGMA_MM = 5;
/**
 * One sigma of FaceLandmarker's iris-centre landmark (468/473) per eye and coordinate, as a fraction of the
 * iris diameter in pixels: 0.06, measured on renders of face photos with a card at known geometry
 * (test/browser/card-designs.test.js: rms 5.8 % of the iris diameter per eye over 30 frames whose card
 * corners were within 1 px, median iris 12.5 px; one face-painted photo reads 6 % off in PD alone). Per-frame, not
 * averaged out by a single frozen frame.
 */
export const IRIS_CENTRE_SIGMA_REL = 0.06;
/**
 * Distance from the entrance pupil to the eye's centre of rotation (mm): about 13.5 mm from the corneal
 * apex to the centre of rotation, less about 3 mm from the apex to the entrance pupil.
 */
export const EYE_ROTATION_RADIUS_MM = 10.5;

export type CardCorners = readonly [Vec2, Vec2, Vec2, Vec2];

export interface CardPoseOptions {
  /** Card size in millimetres. Default ID-1. */
  cardMm?: { width: number; height: number };
  /** One standard deviation of each corner coordinate, pixels, for the error estimate. Default 0.5. */
  cornerSigmaPx?: number;
}

export interface CardPose extends Pose {
  /** Card centre in camera coordinates, mm (same as `translation`). */
  center: Vec3;
  /** Unit normal of the card (card +z) in camera coordinates; points away from the camera. */
  normal: Vec3;
  /** Corners TL, TR, BR, BL (in the order given) in camera coordinates, mm. */
  corners3d: [Vec3, Vec3, Vec3, Vec3];
  /** Euclidean distance from the camera centre to the card centre, mm. */
  distanceMm: number;
  /** Depth (camera z) of the card centre, mm. */
  depthMm: number;
  /**
   * Millimetres per pixel at the card: depth of the card centre / mean focal length. This is the size of a
   * pixel on a plane through the card centre facing the camera.
   */
  mmPerPixel: number;
  /** Angle between the card normal and the camera ray to the card centre, degrees. */
  tiltDeg: number;
  /** Root-mean-square reprojection error of the four corners, pixels. */
  reprojectionErrorPx: number;
  /** Whether the first image side (corners 0-1) was matched to the card's long side. */
  landscape: boolean;
  /** Expected one-sigma errors from `cornerSigmaPx` (first-order propagation through the solve). */
  sigma: { depthMm: number; distanceMm: number; mmPerPixelRel: number; tiltDeg: number };
}

// ---------------------------------------------------------------------------------------------------
// Pose from the four corners (camera model and linear algebra: math/)

function transform(R: Mat3, t: readonly number[], X: number, Y: number): [number, number, number] {
  return [R[0]! * X + R[1]! * Y + t[0]!, R[3]! * X + R[4]! * Y + t[1]!, R[6]! * X + R[7]! * Y + t[2]!];
}

function cardModel(width: number, height: number): [number, number][] {
  const w = width / 2;
  const h = height / 2;
  return [
    [-w, -h],
    [w, -h],
    [w, h],
    [-w, h],
  ];
}

/** Homography (h33 = 1) mapping model points to normalised image points, by the 8x8 DLT. */
function homography4(model: [number, number][], img: [number, number][]): number[] | null {
  const A: number[][] = [];
  const b: number[] = [];
  for (let i = 0; i < 4; i++) {
    const [X, Y] = model[i]!;
    const [u, v] = img[i]!;
    A.push([X, Y, 1, 0, 0, 0, -u * X, -u * Y]);
    b.push(u);
    A.push([0, 0, 0, X, Y, 1, -v * X, -v * Y]);
    b.push(v);
  }
  const h = solveLinear(A, b);
  return h ? [...h, 1] : null;
}

interface Solved {
  R: Mat3;
  t: number[];
  rms: number;
  J: number[][];
}

function residuals(K: Intrinsics, model: [number, number][], px: Vec2[], R: Mat3, t: number[]): number[] {
  const r: number[] = [];
  for (let i = 0; i < 4; i++) {
    const [X, Y, Z] = transform(R, t, model[i]![0], model[i]![1]);
    const p = projectPoint(K, { x: X, y: Y, z: Z });
    r.push(p.x - px[i]!.x, p.y - px[i]!.y);
  }
  return r;
}

function jacobian(K: Intrinsics, model: [number, number][], px: Vec2[], R: Mat3, t: number[]): number[][] {
  // Central differences on [w (rotation vector applied on the left), t]; 8 x 6.
  const J: number[][] = Array.from({ length: 8 }, () => new Array<number>(6).fill(0));
  for (let k = 0; k < 6; k++) {
    const hstep = k < 3 ? 1e-6 : 1e-4 * Math.max(1, Math.abs(t[2]!));
    const plus = (s: number): number[] => {
      if (k < 3) {
        const w = [0, 0, 0];
        w[k] = s * hstep;
        return residuals(K, model, px, mulMat3(rodriguesArray(w), R), t);
      }
      const tt = t.slice();
      tt[k - 3]! += s * hstep;
      return residuals(K, model, px, R, tt);
    };
    const rp = plus(1);
    const rm = plus(-1);
    for (let i = 0; i < 8; i++) J[i]![k] = (rp[i]! - rm[i]!) / (2 * hstep);
  }
  return J;
}

function solvePose(K: Intrinsics, model: [number, number][], px: Vec2[]): Solved | null {
  const norm = px.map((p) => normalizePoint(K, p));
  let H = homography4(model, norm);
  if (!H || !H.every(Number.isFinite)) return null;
  // H ~ [r1 r2 t]: scale so the rotation columns have unit length, and the card lies in front (t.z > 0).
  const n1 = Math.hypot(H[0]!, H[3]!, H[6]!);
  const n2 = Math.hypot(H[1]!, H[4]!, H[7]!);
  let s = 2 / (n1 + n2);
  if (H[8]! * s < 0) s = -s;
  H = H.map((v) => v * s);
  const r1 = [H[0]!, H[3]!, H[6]!];
  const r2 = [H[1]!, H[4]!, H[7]!];
  const r3 = crossArray(r1, r2);
  let R = nearestRotationPolar([r1[0]!, r2[0]!, r3[0]!, r1[1]!, r2[1]!, r3[1]!, r1[2]!, r2[2]!, r3[2]!]);
  let t = [H[2]!, H[5]!, H[8]!];

  // Gauss-Newton (Levenberg-damped) on the 8 pixel residuals.
  let r = residuals(K, model, px, R, t);
  let cost = r.reduce((a, v) => a + v * v, 0);
  let lambda = 1e-6;
  for (let it = 0; it < 50; it++) {
    const J = jacobian(K, model, px, R, t);
    const JtJ: number[][] = Array.from({ length: 6 }, () => new Array<number>(6).fill(0));
    const Jtr = new Array<number>(6).fill(0);
    for (let i = 0; i < 8; i++)
      for (let a = 0; a < 6; a++) {
        Jtr[a]! += J[i]![a]! * r[i]!;
        for (let b = 0; b < 6; b++) JtJ[a]![b]! += J[i]![a]! * J[i]![b]!;
      }
    let improved = false;
    for (let tries = 0; tries < 10; tries++) {
      const A = JtJ.map((row, a) => row.map((v, b) => (a === b ? v * (1 + lambda) + 1e-12 : v)));
      const d = solveLinear(A, Jtr.map((v) => -v));
      if (!d) break;
      const R2 = mulMat3(rodriguesArray([d[0]!, d[1]!, d[2]!]), R);
      const t2 = [t[0]! + d[3]!, t[1]! + d[4]!, t[2]! + d[5]!];
      const r2n = residuals(K, model, px, R2, t2);
      const c2 = r2n.reduce((a, v) => a + v * v, 0);
      if (c2 <= cost) {
        const step = Math.hypot(...d);
        R = nearestRotationPolar(R2);
        t = t2;
        r = r2n;
        const done = cost - c2 < 1e-18 + 1e-14 * cost || step < 1e-12;
        cost = c2;
        lambda = Math.max(lambda / 10, 1e-12);
        improved = true;
        if (done) it = 1e9;
        break;
      }
      lambda *= 10;
    }
    if (!improved) break;
  }
  if (!(t[2]! > 0)) return null;
  return { R, t, rms: Math.sqrt(cost / 4), J: jacobian(K, model, px, R, t) };
}

/**
 * Perspective-corrected aspect ratio (long side / short side) of the rectangle whose image is the quad
 * `corners` (pixels, in order around it), given intrinsics K: from the homography of the unit square,
 * H ~ [w r1, h r2, t] in normalised coordinates, so w / h = |h1| / |h2|. NaN when degenerate.
 */
export function rectangleAspect(corners: readonly Vec2[], K: Intrinsics): number {
  const norm = corners.map((p) => normalizePoint(K, p));
  const H = homography4(
    [
      [0, 0],
      [1, 0],
      [1, 1],
      [0, 1],
    ],
    norm,
  );
  if (!H) return NaN;
  const a = Math.hypot(H[0]!, H[3]!, H[6]!);
  const b = Math.hypot(H[1]!, H[4]!, H[7]!);
  return Math.max(a, b) / Math.min(a, b);
}

function checkIntrinsics(K: Intrinsics): void {
  if (!K || !(K.fx > 0) || !(K.fy > 0) || !Number.isFinite(K.cx) || !Number.isFinite(K.cy)) {
    throw new TryOnError('invalid-argument', 'card-scale: intrinsics need positive fx, fy and finite cx, cy');
  }
}

/**
 * The card's metric pose from its four image corners (pixels, ordered TL, TR, BR, BL around the card as it
 * appears; the long side may be either side: both assignments are solved and the better fit kept).
 * Throws `TryOnError('scale-failed')` when the corners do not form a plausible card in front of the camera.
 */
export function cardPoseFromCorners(corners: CardCorners | Vec2[], K: Intrinsics, options: CardPoseOptions = {}): CardPose {
  checkIntrinsics(K);
  if (!corners || corners.length !== 4 || !corners.every((p) => Number.isFinite(p?.x) && Number.isFinite(p?.y))) {
    throw new TryOnError('invalid-argument', 'card-scale: expected 4 finite corners {x, y} in pixels (TL, TR, BR, BL)');
  }
  const px = corners.map((p) => ({ x: p.x, y: p.y }));
  // A convex, non-degenerate quadrilateral with a consistent winding.
  let sign = 0;
  for (let i = 0; i < 4; i++) {
    const a = px[i]!;
    const b = px[(i + 1) % 4]!;
    const c = px[(i + 2) % 4]!;
    const cross = (b.x - a.x) * (c.y - b.y) - (b.y - a.y) * (c.x - b.x);
    if (Math.abs(cross) < 1e-9) sign = NaN;
    else if (sign === 0) sign = Math.sign(cross);
    else if (Math.sign(cross) !== sign) sign = NaN;
  }
  if (Number.isNaN(sign)) {
    throw new TryOnError('scale-failed', 'The card corners do not form a convex quadrilateral: place the four corners on the card again.');
  }
  const size = options.cardMm ?? ID1_CARD_MM;
  const candidates: { s: Solved; landscape: boolean; model: [number, number][] }[] = [];
  for (const landscape of [true, false]) {
    // Landscape: image side 0-1 is the card's long side. Portrait: model rotated by 90 degrees, so that
    // the card's x axis still runs along its long side.
    const base = cardModel(size.width, size.height);
    const model: [number, number][] = landscape ? base : [base[3]!, base[0]!, base[1]!, base[2]!];
    const s = solvePose(K, model, px);
    if (s) candidates.push({ s, landscape, model });
  }
  if (!candidates.length) {
    throw new TryOnError('scale-failed', 'The card pose could not be solved from these corners: hold the card flat, facing the camera.');
  }
  candidates.sort((a, b) => a.s.rms - b.s.rms);
  const { s, landscape, model } = candidates[0]!;
  const { R, t } = s;

  const corners3d = model.map(([X, Y]) => {
    const [x, y, z] = transform(R, t, X, Y);
    return { x, y, z };
  }) as [Vec3, Vec3, Vec3, Vec3];
  const normal = { x: R[2]!, y: R[5]!, z: R[8]! };
  const distanceMm = Math.hypot(t[0]!, t[1]!, t[2]!);
  const cosTilt = Math.abs(normal.x * t[0]! + normal.y * t[1]! + normal.z * t[2]!) / distanceMm;
  const fMean = Math.sqrt(K.fx * K.fy);

  // First-order error propagation: Cov(params) = sigma^2 (J^T J)^-1.
  const sigmaPx = options.cornerSigmaPx ?? 0.5;
  const JtJ: number[][] = Array.from({ length: 6 }, () => new Array<number>(6).fill(0));
  for (const row of s.J) for (let a = 0; a < 6; a++) for (let b = 0; b < 6; b++) JtJ[a]![b]! += row[a]! * row[b]!;
  const cov = invertMatrix(JtJ);
  let sDepth = NaN;
  let sDist = NaN;
  let sTilt = NaN;
  if (cov) {
    const v = (i: number, j: number): number => sigmaPx * sigmaPx * cov[i]![j]!;
    sDepth = Math.sqrt(Math.max(0, v(5, 5)));
    const g = [t[0]! / distanceMm, t[1]! / distanceMm, t[2]! / distanceMm];
    let vd = 0;
    for (let a = 0; a < 3; a++) for (let b = 0; b < 3; b++) vd += g[a]! * g[b]! * v(3 + a, 3 + b);
    sDist = Math.sqrt(Math.max(0, vd));
    // Tilt changes with rotations about axes perpendicular to the normal.
    sTilt = (Math.sqrt(Math.max(0, (v(0, 0) + v(1, 1) + v(2, 2)) / 1.5)) * 180) / Math.PI;
  }

  return {
    rotation: R.slice(),
    translation: { x: t[0]!, y: t[1]!, z: t[2]! },
    center: { x: t[0]!, y: t[1]!, z: t[2]! },
    normal,
    corners3d,
    distanceMm,
    depthMm: t[2]!,
    mmPerPixel: t[2]! / fMean,
    tiltDeg: (Math.acos(Math.min(1, cosTilt)) * 180) / Math.PI,
    reprojectionErrorPx: s.rms,
    landscape,
    sigma: { depthMm: sDepth, distanceMm: sDist, mmPerPixelRel: sDepth / t[2]!, tiltDeg: sTilt },
  };
}

// ---------------------------------------------------------------------------------------------------
// Face scale from the card

/**
 * One eye's iris landmarks in pixels, in MediaPipe's order: [centre, then the four boundary points]
 * (FaceLandmarker 468-472 for the subject's right eye, 473-477 for the left). Points 1 and 3 are the
 * horizontal pair, whose distance is the horizontal visible iris diameter.
 */
export type IrisLandmarks = readonly Vec2[];

export interface FaceScaleOptions {
  /** Iris plane behind the card plane, along the card normal, mm. Default `IRIS_OFFSET_MM` (22). */
  irisOffsetMm?: number;
  /** One sigma of that offset, mm. Default `IRIS_OFFSET_SIGMA_MM` (5). */
  irisOffsetSigmaMm?: number;
  /** One sigma of each iris landmark coordinate, pixels. Default 0.5. */
  irisSigmaPx?: number;
  /**
   * One sigma of the face tracker's iris-centre error per eye and coordinate, as a fraction of the iris
   * diameter in pixels, added in quadrature to `irisSigmaPx` for the PD's expected error. Default
   * `IRIS_CENTRE_SIGMA_REL` (0.06).
   */
  irisCentreSigmaRel?: number;
  /**
   * Correct the pupillary distance for convergence: the shopper looks at the camera, so each eye turns
   * inwards and the pupils sit closer than for distance vision. Default true.
   */
  convergenceCorrection?: boolean;
  /** Entrance pupil to centre of rotation, mm. Default `EYE_ROTATION_RADIUS_MM` (10.5). */
  eyeRotationRadiusMm?: number;
}

export interface FaceScale {
  /** Mean horizontal visible iris diameter of both eyes, mm. */
  irisDiameterMm: number;
  /** Per eye, in the order given (right, left). */
  irisDiametersMm: [number, number];
  /** Distance pupillary distance (for glasses), mm: the near value corrected for convergence. */
  pupillaryDistanceMm: number;
  /** Pupillary distance as seen, with the eyes converged on the camera, mm. */
  nearPupillaryDistanceMm: number;
  /** Iris centres in camera coordinates, mm. */
  irisCenters: [Vec3, Vec3];
  /** Card centre distance from the camera, mm. */
  cardDistanceMm: number;
  /** Mean depth (camera z) of the iris centres, mm. */
  irisDepthMm: number;
  /** Millimetres per pixel at the iris depth (depth / mean focal length). */
  mmPerPixelAtIris: number;
  /**
   * Expected one-sigma errors: corner noise (through the card pose), the iris plane offset's spread between
   * people, iris landmark noise and, for the PD, the face tracker's iris-centre error (`IRIS_CENTRE_SIGMA_REL`),
   * all in quadrature. `pupillaryDistanceMm` is for the corrected (distance) PD, `nearPupillaryDistanceMm` for
   * the PD as seen; `scaleRel` is the relative error of the depth (mm per pixel) at the iris.
   */
  expectedError: { irisDiameterMm: number; pupillaryDistanceMm: number; nearPupillaryDistanceMm: number; scaleRel: number };
  /**
   * False when the iris diameter falls outside 11.7 mm +/- 3 sigma, sigma combining the spread between adults
   * (0.5 mm) and this measurement's `expectedError.irisDiameterMm` (10.2-13.2 mm for a precise measurement,
   * wider for a small, noisy iris): check the card and landmarks.
   */
  plausible: boolean;
}

/** Iris landmarks (right eye, left eye) in pixels (centres at integers) from FaceLandmarker's 478 normalised landmarks. */
export function irisFromFaceLandmarks(
  landmarks: readonly { x: number; y: number }[],
  width: number,
  height: number,
): [Vec2[], Vec2[]] {
  if (!landmarks || landmarks.length < 478) {
    throw new TryOnError('invalid-argument', 'card-scale: face landmarks need the 10 iris points (478 landmarks)');
  }
  const pick = (from: number): Vec2[] =>
    [0, 1, 2, 3, 4].map((k) => ({ x: landmarkToPixel(landmarks[from + k]!.x, width), y: landmarkToPixel(landmarks[from + k]!.y, height) }));
  return [pick(468), pick(473)];
}

function rayPlane(K: Intrinsics, p: Vec2, n: Vec3, d: number): Vec3 | null {
  // Plane: n . X = d. Ray: X = s * (x, y, 1).
  const [x, y] = normalizePoint(K, p);
  const den = n.x * x + n.y * y + n.z;
  if (Math.abs(den) < 1e-9) return null;
  const s = d / den;
  if (!(s > 0)) return null;
  return { x: s * x, y: s * y, z: s };
}


/**
 * The shopper's iris diameter and pupillary distance from the card pose and the iris landmarks of both
 * eyes (pixels): each iris point's ray is intersected with the plane `irisOffsetMm` behind the card plane.
 */
export function faceScaleFromCard(
  pose: CardPose,
  K: Intrinsics,
  iris: readonly [IrisLandmarks, IrisLandmarks] | { right: IrisLandmarks; left: IrisLandmarks },
  options: FaceScaleOptions = {},
): FaceScale {
  checkIntrinsics(K);
  const eyes = Array.isArray(iris) ? iris : [(iris as { right: IrisLandmarks }).right, (iris as { left: IrisLandmarks }).left];
  if (eyes.length !== 2 || !eyes.every((e) => e && e.length >= 4)) {
    throw new TryOnError('invalid-argument', 'card-scale: need iris landmarks of both eyes ([centre, 4 boundary points] each)');
  }
  const offset = options.irisOffsetMm ?? IRIS_OFFSET_MM;
  const n = pose.normal;
  const d = n.x * pose.center.x + n.y * pose.center.y + n.z * pose.center.z + offset;
  const onPlane = (p: Vec2): Vec3 => {
    const X = rayPlane(K, p, n, d);
    if (!X) throw new TryOnError('scale-failed', 'The iris lies outside the card plane model: hold the card flat on the forehead.');
    return X;
  };
  const centers: Vec3[] = [];
  const diam: number[] = [];
  const diamPx: number[] = [];
  for (const eye of eyes) {
    const pts = eye.map(onPlane);
    // Horizontal pair: points 1 and 3 of [centre, 4 boundary]; with only 4 points (no centre): 0 and 2.
    const [a, b] = eye.length >= 5 ? [1, 3] : [0, 2];
    diam.push(distance3(pts[a]!, pts[b]!));
    diamPx.push(Math.hypot(eye[a]!.x - eye[b]!.x, eye[a]!.y - eye[b]!.y));
    if (eye.length >= 5) centers.push(pts[0]!);
    else centers.push({ x: (pts[0]!.x + pts[2]!.x) / 2, y: (pts[0]!.y + pts[2]!.y) / 2, z: (pts[0]!.z + pts[2]!.z) / 2 });
  }
  const near = distance3(centers[0]!, centers[1]!);
  const irisDepth = (centers[0]!.z + centers[1]!.z) / 2;
  const mid = { x: (centers[0]!.x + centers[1]!.x) / 2, y: (centers[0]!.y + centers[1]!.y) / 2, z: irisDepth };
  const fixation = Math.hypot(mid.x, mid.y, mid.z);
  const r = options.eyeRotationRadiusMm ?? EYE_ROTATION_RADIUS_MM;
  // Each eye turns by asin((PD/2) / D) towards the camera; its pupil moves r * sin of that inwards:
  // PD_near = PD_far * (1 - r / D) for a fixation distance D measured from the centres of rotation.
  const far = options.convergenceCorrection === false ? near : (near * (fixation + r)) / fixation;

  const fMean = Math.sqrt(K.fx * K.fy);
  const sOffset = options.irisOffsetSigmaMm ?? IRIS_OFFSET_SIGMA_MM;
  const sPx = options.irisSigmaPx ?? 0.5;
  const depthRel = Math.hypot(pose.sigma.depthMm, sOffset) / irisDepth;
  const nearPx = (near * fMean) / irisDepth;
  const meanDiam = (diam[0]! + diam[1]!) / 2;
  const meanDiamPx = (diamPx[0]! + diamPx[1]!) / 2;
  // Diameter: relative depth error and sqrt(2) sigma per eye, averaged over two eyes (/sqrt 2).
  const eDiam = meanDiam * Math.hypot(depthRel, sPx / meanDiamPx);
  // Each iris centre: pixel noise plus the face tracker's own iris-centre error, which scales with the iris
  // in the image (IRIS_CENTRE_SIGMA_REL); two eyes, so sqrt 2 on the distance between them.
  const sCentre = Math.hypot(sPx, (options.irisCentreSigmaRel ?? IRIS_CENTRE_SIGMA_REL) * meanDiamPx);
  const pdRel = Math.hypot(depthRel, (Math.SQRT2 * sCentre) / nearPx);
  const ePd = far * pdRel;
  return {
    irisDiameterMm: meanDiam,
    irisDiametersMm: [diam[0]!, diam[1]!],
    pupillaryDistanceMm: far,
    nearPupillaryDistanceMm: near,
    irisCenters: [centers[0]!, centers[1]!],
    cardDistanceMm: pose.distanceMm,
    irisDepthMm: irisDepth,
    mmPerPixelAtIris: irisDepth / fMean,
    expectedError: { irisDiameterMm: eDiam, pupillaryDistanceMm: ePd, nearPupillaryDistanceMm: near * pdRel, scaleRel: depthRel },
    // Adult HVID 11.7 +/- 0.5 mm (Rufer et al. 2005: 11.71 +/- 0.42), widened by this measurement's own error.
    plausible: Math.abs(meanDiam - 11.7) <= 3 * Math.hypot(0.5, eDiam),
  };
}
