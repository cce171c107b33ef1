/**
 * Synthetic waving-hand calibration sets, seeded and repeatable, for the unit tests and the benchmark.
 *
 * Model: an articulated, non-planar adult right hand in millimetres (hand frame: x across the palm towards
 * the pinky, y from the wrist towards the fingers, z out of the palm). The thumb sits 1-2 cm in front of the
 * palm plane, the fingers are slightly curled; each "user" gets their own size, proportions, splay and curl.
 * Every frame adds articulation jitter (a few degrees of flex, more at the tips). The hand waves across the
 * view at 25-50 cm (stepping back when the hand would leave the frame) with tilts of +/- 20-45 degrees
 * about both image axes and some roll.
 *
 * Observations: image landmarks = pinhole projection of the articulated hand plus 1-3 px Gaussian noise;
 * world landmarks = the articulated hand as MediaPipe reports it (metres, centred on the hand, rotated like
 * the camera) after a fixed per-user shape distortion (size, depth flattening, per-point offsets) and with
 * 3-6 mm per-frame noise, and the whole set rotated per frame by 3-5 degrees about a random axis (a
 * tracker's orientation is not exact).
 */
import { applyMat3Array, mulMat3, rodriguesArray, type Mat3 } from '../../src/math/rotation.js';
import type { CameraMatrix, Vec2, Vec3 } from '../../src/math/types.js';
import { gaussian, mulberry32 } from './random.js';

export interface SyntheticView {
  landmarks: Vec2[];
  worldLandmarks: Vec3[];
}

export interface SyntheticSetOptions {
  seed?: number;
  /** Number of frames (default 30). */
  views?: number;
  /** Image size; default one of 640x480, 1280x720, 480x640, 720x1280 picked by the seed. */
  width?: number;
  height?: number;
  /** Horizontal field of view in degrees; default uniform in [50, 95]. */
  fovDeg?: number;
  /** Principal point offset as a fraction of the image size; default uniform in [-0.02, 0.02] per axis. */
  principalOffset?: [number, number];
  /** Largest tilt in degrees (each frame: 45-100 % of it); default: each frame uniform in [20, 45]. 0 = fronto-parallel. */
  tiltDeg?: number;
  /** Landmark noise in pixels (std per coordinate); default uniform in [1, 3]. */
  pixelNoise?: number;
  /** World-landmark noise in mm (std per coordinate); default uniform in [3, 6]. */
  worldNoiseMm?: number;
  /** Scale of the per-frame articulation jitter (1 = default: 2-4 degrees of flex per joint). */
  articulation?: number;
  /** Per-user bias of the world landmarks (size, depth flattening, per-point offsets); default true. */
  worldBias?: boolean;
  /** Distance range in mm (default [250, 500]: a hand held at arm's length from a laptop or phone). */
  depthRangeMm?: [number, number];
  /**
   * Per-frame orientation error of the world landmarks, degrees: each frame's whole world-landmark set is
   * rotated about its centre by this angle about a random axis. Default: uniform in [3, 5] per frame. 0 = none.
   */
  worldRotationNoiseDeg?: number;
}

export interface SyntheticSet {
  views: SyntheticView[];
  imageSize: { width: number; height: number };
  truth: CameraMatrix & { fovDeg: number };
  /** The user's mean hand shape in mm (hand frame), for reference. */
  shapeMm: Vec3[];
}

export const CAMERA_PRESETS: readonly { width: number; height: number }[] = [
  { width: 640, height: 480 },
  { width: 1280, height: 720 },
  { width: 480, height: 640 },
  { width: 720, height: 1280 },
];

const DEG = Math.PI / 180;

export interface HandModel {
  scale: number;
  /** Per finger (index..pinky): MCP position (x, y), splay angle, phalanx lengths, base flex per joint. */
  fingers: { mcp: [number, number]; splay: number; lengths: [number, number, number]; flex: [number, number, number] }[];
  thumb: { cmc: [number, number, number]; dir: number; lengths: [number, number, number]; elev: [number, number, number] };
}

/** A random adult hand (seeded). `curl` scales the base finger flex (1 = slightly curled, 0 = straight). */
export function randomHandModel(rand: () => number, options: { curl?: number; flat?: boolean } = {}): HandModel {
  const u = (a: number, b: number) => a + (b - a) * rand();
  const scale = u(0.88, 1.12);
  const curl = options.curl ?? 1;
  const flat = options.flat ?? false;
  const base = [
    { mcp: [-24, 88], splay: -9, lengths: [40, 24, 19] },
    { mcp: [-3, 92], splay: -1, lengths: [45, 28, 20] },
    { mcp: [16, 88], splay: 6, lengths: [42, 27, 20] },
    { mcp: [32, 78], splay: 14, lengths: [33, 20, 18] },
  ] as const;
  const fingers = base.map((f) => ({
    mcp: [f.mcp[0] + u(-2, 2), f.mcp[1] + u(-3, 3)] as [number, number],
    splay: (f.splay + u(-3, 3)) * DEG,
    lengths: f.lengths.map((l) => l * u(0.94, 1.06)) as [number, number, number],
    flex: flat ? ([0, 0, 0] as [number, number, number]) : ([u(5, 15) * curl * DEG, u(10, 20) * curl * DEG, u(5, 12) * curl * DEG] as [number, number, number]),
  }));
  const tz = flat ? 0 : u(0.7, 1.3);
  const thumb = {
    cmc: [-20 + u(-2, 2), 26 + u(-3, 3), 6 * tz] as [number, number, number],
    dir: (-42 + u(-6, 6)) * DEG,
    lengths: [40 * u(0.94, 1.06), 32 * u(0.94, 1.06), 27 * u(0.94, 1.06)] as [number, number, number],
    elev: flat ? ([0, 0, 0] as [number, number, number]) : ([12 * tz * DEG, 4 * tz * DEG, -4 * DEG] as [number, number, number]),
  };
  return { scale, fingers, thumb };
}

/** The 21 landmarks in mm (hand frame) for a model with optional per-joint flex jitter (radians). */
export function handPoints(model: HandModel, jitter?: (joint: number) => number): number[] {
  const j = jitter ?? (() => 0);
  const out = new Array<number>(63).fill(0);
  const set = (i: number, p: number[]) => {
    out[i * 3] = p[0]! * model.scale;
    out[i * 3 + 1] = p[1]! * model.scale;
    out[i * 3 + 2] = p[2]! * model.scale;
  };
  set(0, [0, 0, 0]);
  // Thumb.
  let p = [...model.thumb.cmc];
  set(1, p);
  const dir = model.thumb.dir + j(100);
  for (let k = 0; k < 3; k++) {
    const e = model.thumb.elev[k]! + j(101 + k);
    const l = model.thumb.lengths[k]!;
    p = [p[0]! + l * Math.sin(dir) * Math.cos(e), p[1]! + l * Math.cos(dir) * Math.cos(e), p[2]! + l * Math.sin(e)];
    set(2 + k, p);
  }
  model.fingers.forEach((f, fi) => {
    let q = [f.mcp[0], f.mcp[1], 0];
    set(5 + fi * 4, q);
    const splay = f.splay + j(10 * fi + 9);
    let theta = 0;
    for (let k = 0; k < 3; k++) {
      theta += f.flex[k]! + j(10 * fi + k);
      const l = f.lengths[k]!;
      q = [q[0]! + l * Math.sin(splay) * Math.cos(theta), q[1]! + l * Math.cos(splay) * Math.cos(theta), q[2]! + l * Math.sin(theta)];
      set(6 + fi * 4 + k, q);
    }
  });
  return out;
}

function toVec3(a: ArrayLike<number>, scale = 1): Vec3[] {
  const out: Vec3[] = [];
  for (let i = 0; i < a.length / 3; i++) out.push({ x: a[i * 3]! * scale, y: a[i * 3 + 1]! * scale, z: a[i * 3 + 2]! * scale });
  return out;
}

/** A single hand in mm as Vec3s (for geometry tests). */
export function syntheticHand(seed: number, options: { curl?: number; flat?: boolean } = {}): Vec3[] {
  return toVec3(handPoints(randomHandModel(mulberry32(seed), options)));
}

/** One seeded waving-hand calibration set. */
export function syntheticCalibrationSet(options: SyntheticSetOptions = {}): SyntheticSet {
  const seed = options.seed ?? 1;
  const rand = mulberry32(seed * 7919 + 17);
  const u = (a: number, b: number) => a + (b - a) * rand();
  const g = () => gaussian(rand);
  const preset = CAMERA_PRESETS[Math.floor(rand() * CAMERA_PRESETS.length) % CAMERA_PRESETS.length]!;
  const width = options.width ?? preset.width;
  const height = options.height ?? preset.height;
  const fovDeg = options.fovDeg ?? u(50, 95);
  const fx = width / 2 / Math.tan((fovDeg * DEG) / 2);
  const po = options.principalOffset ?? [u(-0.02, 0.02), u(-0.02, 0.02)];
  const cx = width / 2 + po[0] * width;
  const cy = height / 2 + po[1] * height;
  const nViews = options.views ?? 30;
  const sigmaPx = options.pixelNoise ?? u(1, 3);
  const sigmaW = options.worldNoiseMm ?? u(3, 6);
  const art = options.articulation ?? 1;
  const [zMin, zMax] = options.depthRangeMm ?? [250, 500];
  // Separate stream for the world-landmark orientation noise, so the other draws match earlier versions.
  const randRot = mulberry32(seed * 104729 + 3);
  const rollAmp = u(10, 30) * DEG;

  const model = randomHandModel(rand);
  const mean = handPoints(model);
  // Per-user bias of the tracker's 3D shape: size error, depth flattening, fixed per-point offsets (mm).
  const bias = options.worldBias ?? true;
  const biasScale = u(0.9, 1.1);
  const biasDepth = u(0.7, 1.1);
  const biasOffsets = Array.from({ length: 63 }, () => 3 * g());
  if (!bias) {
    biasOffsets.fill(0);
  }

  const r0: Mat3 = [1, 0, 0, 0, -1, 0, 0, 0, -1]; // palm faces the camera, fingers up
  const centre = [0, 60 * model.scale, 0];
  const phase0 = u(0, 2 * Math.PI);
  const dirPhase = u(0, 2 * Math.PI);
  const cycles = u(1.5, 3);
  const views: SyntheticView[] = [];
  for (let v = 0; v < nViews; v++) {
    const ph = phase0 + (2 * Math.PI * cycles * v) / nViews;
    // Tilt: magnitude 20-45 deg (or up to tiltDeg), direction sweeping round the image axes, plus waving roll.
    const mag = (options.tiltDeg === undefined ? u(20, 45) : options.tiltDeg * u(0.45, 1)) * DEG;
    const psi = dirPhase + 2 * Math.PI * 0.382 * v + 0.3 * g();
    const roll = rollAmp * Math.sin(ph * 0.9);
    const r = mulMat3(rodriguesArray([mag * Math.cos(psi), mag * Math.sin(psi), 0]), mulMat3(rodriguesArray([0, 0, roll]), r0));
    const z0 = u(zMin, zMax);
    const jit = new Map<number, number>();
    const sd = (joint: number) => (joint >= 100 ? 3 : joint % 10 === 9 ? 1.5 : [2, 3, 4][joint % 10]!) * DEG * art;
    const pts = handPoints(model, (joint) => {
      if (!jit.has(joint)) jit.set(joint, sd(joint) * g());
      return jit.get(joint)!;
    });
    // Place the hand: waving across the view, shrinking the offset until the whole hand is inside.
    let fu = 0.3 * Math.sin(ph) + 0.05 * g();
    let fv = 0.18 * Math.sin(2 * ph + 1) + 0.05 * g();
    let img: Vec2[] = [];
    let z = z0;
    for (let attempt = 0; attempt < 24; attempt++) {
      const ccam = applyMat3Array(r, centre);
      const t = [((fu * width) / fx) * z - ccam[0], ((fv * height) / fx) * z - ccam[1], z - ccam[2]];
      img = [];
      let inside = true;
      for (let i = 0; i < 21; i++) {
        const pc = applyMat3Array(r, pts, i * 3);
        const X = pc[0] + t[0]!;
        const Y = pc[1] + t[1]!;
        const Z = pc[2] + t[2]!;
        const x = (fx * X) / Z + cx;
        const y = (fx * Y) / Z + cy;
        if (x < 0.02 * width || x > 0.98 * width || y < 0.02 * height || y > 0.98 * height) inside = false;
        img.push({ x, y });
      }
      if (inside) break;
      // The shopper keeps the hand inside the frame: first move it towards the centre, then step back.
      if (attempt < 12) {
        fu *= 0.7;
        fv *= 0.7;
      } else z *= 1.06;
    }
    const landmarks = img.map((p) => ({ x: p.x + sigmaPx * g(), y: p.y + sigmaPx * g() }));
    // World landmarks: biased, noisy, rotated like the camera, centred, in metres.
    // Their orientation follows the camera but with a few degrees of per-frame error (random axis).
    const rotDeg = options.worldRotationNoiseDeg ?? 3 + 2 * randRot();
    const ax = [gaussian(randRot), gaussian(randRot), gaussian(randRot)];
    const an = Math.hypot(ax[0]!, ax[1]!, ax[2]!) || 1;
    const rw = mulMat3(rodriguesArray(ax.map((a) => (a / an) * rotDeg * DEG)), r);
    const w: number[] = [];
    for (let i = 0; i < 21; i++) {
      const q = [
        pts[i * 3]! * (bias ? biasScale : 1) + biasOffsets[i * 3]!,
        pts[i * 3 + 1]! * (bias ? biasScale : 1) + biasOffsets[i * 3 + 1]!,
        pts[i * 3 + 2]! * (bias ? biasScale * biasDepth : 1) + biasOffsets[i * 3 + 2]!,
      ];
      const rc = applyMat3Array(rw, q);
      w.push(rc[0] + sigmaW * g(), rc[1] + sigmaW * g(), rc[2] + sigmaW * g());
    }
    const c = [0, 0, 0];
    for (let i = 0; i < 21; i++) for (let k = 0; k < 3; k++) c[k]! += w[i * 3 + k]! / 21;
    for (let i = 0; i < 21; i++) for (let k = 0; k < 3; k++) w[i * 3 + k]! -= c[k]!;
    views.push({ landmarks, worldLandmarks: toVec3(w, 0.001) });
  }
  return { views, imageSize: { width, height }, truth: { fx, fy: fx, cx, cy, fovDeg }, shapeMm: toVec3(mean) };
}
