import { describe, expect, it } from '@jest/globals';
import { refineLandmarks, type GrayImage } from '../../src/calibration/landmark-refine.js';
import { solveIntrinsics } from '../../src/calibration/solve-intrinsics.js';
import { applyMat3Array, mulMat3, rodriguesArray, transpose3, type Mat3 } from '../../src/math/rotation.js';
import { mulberry32 } from '../synthetic/random.js';
import { handPoints, randomHandModel } from '../synthetic/synthetic-hands.js';

// A flat hand (z = 0 in the hand frame) with a printed texture, seen by a 320x240 camera from several tilts.
const W = 320, H = 240, F = 300, CX = 160, CY = 120;
const DEG = Math.PI / 180;
const shape = Float64Array.from(handPoints(randomHandModel(mulberry32(3), { flat: true })));
const rand = mulberry32(77);
const blobs = Array.from({ length: 400 }, () => ({ x: -80 + 160 * rand(), y: -40 + 220 * rand(), s: 2 + 5 * rand(), a: -80 + 160 * rand() }));
// Sampled once on a 0.5 mm grid (bilinear lookup) to keep the renders fast.
const TX0 = -100, TY0 = -60, TS = 0.5, TW = 400, TH = 520;
const texGrid = new Float32Array(TW * TH);
for (let j = 0; j < TH; j++)
  for (let i = 0; i < TW; i++) {
    const x = TX0 + i * TS, y = TY0 + j * TS;
    let v = 128;
    for (const b of blobs) {
      const d2 = (x - b.x) ** 2 + (y - b.y) ** 2;
      if (d2 < 9 * b.s * b.s) v += b.a * Math.exp(-d2 / (2 * b.s * b.s));
    }
    texGrid[j * TW + i] = Math.max(0, Math.min(255, v));
  }
const texture = (x: number, y: number) => {
  const fx = (x - TX0) / TS, fy = (y - TY0) / TS;
  const i = Math.floor(fx), j = Math.floor(fy);
  if (i < 0 || j < 0 || i + 1 >= TW || j + 1 >= TH) return 128;
  const ax = fx - i, ay = fy - j;
  const o = j * TW + i;
  return (texGrid[o]! * (1 - ax) + texGrid[o + 1]! * ax) * (1 - ay) + (texGrid[o + TW]! * (1 - ax) + texGrid[o + TW + 1]! * ax) * ay;
};
const flip: Mat3 = [1, 0, 0, 0, -1, 0, 0, 0, -1]; // palm towards the camera, fingers up
const poses = [
  [0, 0, 0],
  [25, 0, 0],
  [-20, 10, 0],
  [0, 30, 5],
  [15, -25, -5],
  [-30, -10, 10],
].map(([ax, ay, az], k) => ({ r: mulMat3(rodriguesArray([ax! * DEG, ay! * DEG, az! * DEG]), flip), t: [k * 4 - 10, 40, 420 + 15 * k] as [number, number, number] }));

/** Renders the textured plane (ray-plane intersection per pixel; background: flat grey). */
function render(pose: { r: Mat3; t: [number, number, number] }, tex: (x: number, y: number) => number): GrayImage {
  const data = new Uint8Array(W * H);
  const rt = transpose3(pose.r);
  const o = applyMat3Array(rt, [-pose.t[0], -pose.t[1], -pose.t[2]]); // camera centre in the hand frame
  for (let y = 0; y < H; y++)
    for (let x = 0; x < W; x++) {
      const d = applyMat3Array(rt, [(x - CX) / F, (y - CY) / F, 1]);
      const s = -o[2] / d[2];
      data[y * W + x] = s > 0 ? Math.round(tex(o[0] + s * d[0], o[1] + s * d[1])) : 90;
    }
  return { width: W, height: H, data };
}

const project = (pose: { r: Mat3; t: [number, number, number] }, p: ArrayLike<number>, o = 0) => {
  const c = applyMat3Array(pose.r, p, o);
  return [(F * (c[0] + pose.t[0])) / (c[2] + pose.t[2]) + CX, (F * (c[1] + pose.t[1])) / (c[2] + pose.t[2]) + CY] as const;
};

/** The hand-plane point under an image position of a view. */
function backProject(pose: { r: Mat3; t: [number, number, number] }, u: number, v: number): [number, number, number] {
  const rt = transpose3(pose.r);
  const o = applyMat3Array(rt, [-pose.t[0], -pose.t[1], -pose.t[2]]);
  const d = applyMat3Array(rt, [(u - CX) / F, (v - CY) / F, 1]);
  const s = -o[2] / d[2];
  return [o[0] + s * d[0], o[1] + s * d[1], 0];
}

/**
 * 14 tilted views of the printed flat hand, for solveIntrinsics: the "tracker" sees too little
 * foreshortening (each view's landmarks pulled 4 % towards their centroid along the direction of the
 * strongest foreshortening) plus 1.5 px of noise; world landmarks exact. `tex(x, y, view)` paints the hand.
 */
function tiltedPlaneViews(tex: (x: number, y: number, view: number) => number) {
  const jit = mulberry32(21);
  return Array.from({ length: 14 }, (_, k) => {
    const dir = (k * 2.4) % (2 * Math.PI);
    const tilt = (22 + 16 * ((k * 0.618) % 1)) * DEG;
    const pose = { r: mulMat3(rodriguesArray([tilt * Math.cos(dir), tilt * Math.sin(dir), 0.2 * Math.sin(k)]), flip), t: [-8 + 2 * (k % 5), 38, 360 + 8 * (k % 4)] as [number, number, number] };
    const px = Array.from({ length: 21 }, (_, i) => project(pose, shape, i * 3));
    const cx = px.reduce((a, p) => a + p[0], 0) / 21, cy = px.reduce((a, p) => a + p[1], 0) / 21;
    const nx = -Math.sin(dir), ny = Math.cos(dir);
    const landmarks = px.map(([u, v]) => {
      const d = (u - cx) * nx + (v - cy) * ny;
      return { x: u - 0.04 * d * nx + 1.5 * (jit() - 0.5) * 2, y: v - 0.04 * d * ny + 1.5 * (jit() - 0.5) * 2 };
    });
    const worldLandmarks = Array.from({ length: 21 }, (_, i) => {
      const c = applyMat3Array(pose.r, shape, i * 3);
      return { x: c[0] / 1000, y: c[1] / 1000, z: c[2] / 1000 };
    });
    return { landmarks, worldLandmarks, image: render(pose, (x, y) => tex(x, y, k)) };
  });
}

/** Tracker-like landmarks: the true projections plus up to +/- `px` of error per axis that differs per view (seeded). */
function trackedLandmarks(views: readonly typeof poses[number][], px: number, seed: number): Float64Array[] {
  const err = mulberry32(seed);
  return views.map((pose) => {
    const a = new Float64Array(42);
    for (let i = 0; i < 21; i++) {
      const [u, v] = project(pose, shape, i * 3);
      a[i * 2] = u + px * (err() - 0.5) * 2;
      a[i * 2 + 1] = v + px * (err() - 0.5) * 2;
    }
    return a;
  });
}

describe('refineLandmarks', () => {
  const observed = trackedLandmarks(poses, 3, 5);

  it('follows the surface point under each reference landmark into every view to a fraction of a pixel', () => {
    const images = poses.map((p) => render(p, texture));
    const r = refineLandmarks(observed, images);
    expect(r.reference).toBeLessThan(2); // one of the two nearest, most frontal views
    expect(r.refined.filter(Boolean).length).toBeGreaterThanOrEqual(15);
    let worst = 0;
    let matched = 0;
    const errs: number[] = [];
    for (let v = 0; v < poses.length; v++) {
      if (v === r.reference) continue;
      for (let i = 0; i < 21; i++) {
        const x = r.image[v]![i * 2]!;
        if (Number.isNaN(x)) continue;
        // Truth: the plane point under the reference landmark, projected into view v.
        const p = backProject(poses[r.reference]!, observed[r.reference]![i * 2]!, observed[r.reference]![i * 2 + 1]!);
        const [u, w] = project(poses[v]!, p);
        worst = Math.max(worst, Math.hypot(x - u, r.image[v]![i * 2 + 1]! - w));
        errs.push(Math.hypot(x - u, r.image[v]![i * 2 + 1]! - w));
        matched++;
      }
    }
    expect(matched).toBeGreaterThan(60);
    errs.sort((a, b) => a - b);
    // Measured: median 0.04 px, worst 0.40 px (against up to 3 px of error in the guiding landmarks).
    expect(errs[errs.length >> 1]).toBeLessThan(0.1);
    expect(worst).toBeLessThan(0.6);
    // The reference view keeps the tracker's landmarks: they define the points.
    expect(Array.from(r.image[r.reference]!)).toEqual(Array.from(observed[r.reference]!));
  });

  it('reaches views too oblique to the reference through views in between', () => {
    // Tilts 0, 38 and 64 degrees about one axis: the 64 degree view is beyond the anisotropy limit (2) from
    // the frontal reference (1 / cos 64 = 2.3), but not from the 38 degree one (cos 38 / cos 64 = 1.8).
    const fan = [0, 38, 64].map((a, k) => ({ r: mulMat3(rodriguesArray([a * DEG, 4 * DEG, 0]), flip), t: [-6, 38, [360, 420, 380][k]!] as [number, number, number] }));
    const obs = trackedLandmarks(fan, 2, 9);
    const r = refineLandmarks(obs, fan.map((p) => render(p, texture)));
    expect(r.reference).toBe(0);
    let matched = 0;
    let worst = 0;
    for (let i = 0; i < 21; i++) {
      const x = r.image[2]![i * 2]!;
      if (Number.isNaN(x)) continue;
      const p = backProject(fan[0]!, obs[0]![i * 2]!, obs[0]![i * 2 + 1]!);
      const [u, w] = project(fan[2]!, p);
      worst = Math.max(worst, Math.hypot(x - u, r.image[2]![i * 2 + 1]! - w));
      matched++;
    }
    // Measured: 18 of 21 matched in the 64 degree view, worst 0.15 px from the truth (none without the
    // views in between).
    expect(matched).toBeGreaterThanOrEqual(12);
    expect(worst).toBeLessThan(0.8);
  });

  it('refines nothing on a textureless hand (a smooth shading gradient)', () => {
    const images = poses.map((p) => render(p, (x, y) => 100 + 0.3 * x + 0.2 * y));
    const r = refineLandmarks(observed, images);
    expect(r.refined.some(Boolean)).toBe(false);
  });

  it('accepts crops of the frame with their offset', () => {
    const full = poses.map((p) => render(p, texture));
    // Each view cropped to its landmarks' box plus a 40 % margin, as the capture flow keeps them.
    const crops = full.map((img, v) => {
      const xs = [], ys = [];
      for (let i = 0; i < 21; i++) { xs.push(observed[v]![i * 2]!); ys.push(observed[v]![i * 2 + 1]!); }
      const mx = 0.4 * (Math.max(...xs) - Math.min(...xs)), my = 0.4 * (Math.max(...ys) - Math.min(...ys));
      const x0 = Math.max(0, Math.floor(Math.min(...xs) - mx)), y0 = Math.max(0, Math.floor(Math.min(...ys) - my));
      const w = Math.min(W, Math.ceil(Math.max(...xs) + mx)) - x0, h = Math.min(H, Math.ceil(Math.max(...ys) + my)) - y0;
      const data = new Uint8Array(w * h);
      for (let y = 0; y < h; y++) for (let x = 0; x < w; x++) data[y * w + x] = img.data[(y + y0) * W + x + x0]!;
      return { width: w, height: h, data, x0, y0 };
    });
    const a = refineLandmarks(observed, full);
    const b = refineLandmarks(observed, crops);
    // Same matches (to the sub-pixel step tolerance), except where a search window reaches the crop's edge.
    let same = 0, both = 0;
    for (let v = 0; v < poses.length; v++)
      for (let k = 0; k < 42; k += 2) {
        const x = a.image[v]![k]!, y = b.image[v]![k]!;
        if (Number.isNaN(x) || Number.isNaN(y)) continue;
        both++;
        const d = Math.hypot(y - x, b.image[v]![k + 1]! - a.image[v]![k + 1]!);
        if (d < 0.02) same++;
      }
    expect(both).toBeGreaterThan(50);
    expect(same / both).toBeGreaterThan(0.9);
  });

  it('solveIntrinsics follows the landmarks on the images and keeps that solve when it is the more certain', async () => {
    const views = tiltedPlaneViews(texture);
    const size = { width: W, height: H };
    const plain = await solveIntrinsics(views.map(({ landmarks, worldLandmarks }) => ({ landmarks, worldLandmarks })), size);
    const followed = await solveIntrinsics(views, size);
    const err = (r: { fx: number }) => Math.abs(r.fx / F - 1);
    expect(plain.refinedLandmarks).toBe(0);
    expect(followed.refinedLandmarks).toBeGreaterThanOrEqual(15);
    expect(followed.fxStd / followed.fx).toBeLessThan(plain.fxStd / plain.fx);
    // Measured: without the images 13.6 % off (fxStd 2.3 %); with them 0.11 % (fxStd 0.14 %, 26 of the 31
    // landmarks and palm points followed).
    expect(err(followed)).toBeLessThan(0.02);
    expect(err(followed)).toBeLessThan(err(plain));
  });

  it('solveIntrinsics keeps the solve on the tracker when the followed points do not hold together', async () => {
    // The print stretches on the hand from view to view (a smooth random warp of 2 mm): patches still
    // match, but the matched points are not one surface point, so that solve is the less certain one.
    const AMP = 2;
    const rnd = mulberry32(4);
    const warps = Array.from({ length: 14 }, () => ({ p: 2 * Math.PI * rnd(), q: 2 * Math.PI * rnd() }));
    const views = tiltedPlaneViews((x, y, k) => texture(x + AMP * Math.sin(y / 12 + warps[k]!.p), y + AMP * Math.sin(x / 12 + warps[k]!.q)));
    const size = { width: W, height: H };
    const plain = await solveIntrinsics(views.map(({ landmarks, worldLandmarks }) => ({ landmarks, worldLandmarks })), size);
    const withImages = await solveIntrinsics(views, size);
    const rf = refineLandmarks(views.map((v) => Float64Array.from(v.landmarks.flatMap((p) => [p.x, p.y]))), views.map((v) => v.image));
    expect(rf.refined.filter(Boolean).length).toBeGreaterThanOrEqual(8); // so the solve on them was made (16)
    expect(withImages.refinedLandmarks).toBe(0);
    expect(withImages.fx).toBe(plain.fx);
  });
});
