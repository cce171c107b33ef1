/**
 * Perspective-n-point: the rigid pose of a known 3D model from its 2D projections, by a scaled-orthographic
 * initialisation (or the previous frame's pose) refined with Levenberg-Marquardt on the weighted
 * reprojection error. Small and allocation-light: it runs every frame on the try-on path.
 */
import { solveSpd } from './linalg.js';
import { applyMat3, mulMat3, rodrigues, rotationFromRows } from './rotation.js';
import type { Intrinsics, Pose, Vec2, Vec3 } from './types.js';

export interface PnpOptions {
  /** Per-point weights (default 1). */
  weights?: readonly number[];
  /** Starting pose, for example the previous frame's. */
  initial?: Pose;
  /** Levenberg-Marquardt iterations (default 12). */
  iterations?: number;
}

export interface PnpResult {
  pose: Pose;
  /** Weighted RMS reprojection error in pixels. */
  rms: number;
}

/** Scaled-orthographic pose estimate: good enough to start LM for objects far from the camera vs. their depth. */
export function weakPerspectivePose(model: readonly Vec3[], image: readonly Vec2[], k: Intrinsics): Pose {
  const n = model.length;
  let mx = 0, my = 0, mz = 0, ux = 0, uy = 0;
  for (let i = 0; i < n; i++) {
    mx += model[i]!.x; my += model[i]!.y; mz += model[i]!.z;
    ux += image[i]!.x; uy += image[i]!.y;
  }
  mx /= n; my /= n; mz /= n; ux /= n; uy /= n;
  // Normalised image coordinates so that fx != fy is handled.
  const a = new Float64Array(9);
  const bx = new Float64Array(3);
  const by = new Float64Array(3);
  for (let i = 0; i < n; i++) {
    const p = [model[i]!.x - mx, model[i]!.y - my, model[i]!.z - mz];
    const u = (image[i]!.x - ux) / k.fx;
    const v = (image[i]!.y - uy) / k.fy;
    for (let r = 0; r < 3; r++) {
      for (let c = 0; c < 3; c++) a[r * 3 + c]! += p[r]! * p[c]!;
      bx[r]! += p[r]! * u;
      by[r]! += p[r]! * v;
    }
  }
  for (let r = 0; r < 3; r++) a[r * 4]! += 1e-9;
  const r1 = solveSpd(a, bx, 3);
  const r2 = solveSpd(a, by, 3);
  if (!r1 || !r2) throw new Error('degenerate model points');
  const v1 = { x: r1[0]!, y: r1[1]!, z: r1[2]! };
  const v2 = { x: r2[0]!, y: r2[1]!, z: r2[2]! };
  const s = (Math.hypot(v1.x, v1.y, v1.z) + Math.hypot(v2.x, v2.y, v2.z)) / 2;
  const rotation = rotationFromRows(v1, v2);
  const z = 1 / s;
  const centre = applyMat3(rotation, { x: mx, y: my, z: mz });
  return {
    rotation,
    translation: {
      x: ((ux - k.cx) / k.fx) * z - centre.x,
      y: ((uy - k.cy) / k.fy) * z - centre.y,
      z: z - centre.z,
    },
  };
}

/** Reprojection residuals and the 2n x 6 Jacobian for a left-multiplied rotation increment and translation. */
function linearise(
  model: readonly Vec3[], image: readonly Vec2[], k: Intrinsics, pose: Pose, w: readonly number[] | undefined,
  jtj: Float64Array, jtr: Float64Array,
): number {
  jtj.fill(0);
  jtr.fill(0);
  const R = pose.rotation;
  const t = pose.translation;
  let cost = 0;
  const jx = new Float64Array(6);
  const jy = new Float64Array(6);
  for (let i = 0; i < model.length; i++) {
    const m = model[i]!;
    const rx = R[0]! * m.x + R[1]! * m.y + R[2]! * m.z;
    const ry = R[3]! * m.x + R[4]! * m.y + R[5]! * m.z;
    const rz = R[6]! * m.x + R[7]! * m.y + R[8]! * m.z;
    const X = rx + t.x, Y = ry + t.y, Z = rz + t.z;
    if (Z <= 1e-6) continue;
    const iz = 1 / Z;
    const ex = k.fx * X * iz + k.cx - image[i]!.x;
    const ey = k.fy * Y * iz + k.cy - image[i]!.y;
    const wi = w ? w[i]! : 1;
    cost += wi * (ex * ex + ey * ey);
    // d(pixel)/d(camera point)
    const a = k.fx * iz, b = -k.fx * X * iz * iz;
    const c = k.fy * iz, d = -k.fy * Y * iz * iz;
    // d(camera point)/d(omega) = -[R m]x ; d/dt = I
    // dP/dω columns: for P = R m, d(exp(ω)P)/dω = -[P]x = [[0, rz, -ry], [-rz, 0, rx], [ry, -rx, 0]]
    jx[0] = a * 0 + b * ry;      jx[1] = a * rz + b * -rx;   jx[2] = a * -ry + b * 0;
    jy[0] = c * -rz + d * ry;    jy[1] = c * 0 + d * -rx;    jy[2] = c * rx + d * 0;
    jx[3] = a; jx[4] = 0; jx[5] = b;
    jy[3] = 0; jy[4] = c; jy[5] = d;
    for (let r = 0; r < 6; r++) {
      jtr[r]! += wi * (jx[r]! * ex + jy[r]! * ey);
      for (let s = 0; s <= r; s++) jtj[r * 6 + s]! += wi * (jx[r]! * jx[s]! + jy[r]! * jy[s]!);
    }
  }
  for (let r = 0; r < 6; r++) for (let s = r + 1; s < 6; s++) jtj[r * 6 + s] = jtj[s * 6 + r]!;
  return cost;
}

function cost(model: readonly Vec3[], image: readonly Vec2[], k: Intrinsics, pose: Pose, w: readonly number[] | undefined): number {
  const R = pose.rotation, t = pose.translation;
  let c = 0;
  for (let i = 0; i < model.length; i++) {
    const m = model[i]!;
    const X = R[0]! * m.x + R[1]! * m.y + R[2]! * m.z + t.x;
    const Y = R[3]! * m.x + R[4]! * m.y + R[5]! * m.z + t.y;
    const Z = R[6]! * m.x + R[7]! * m.y + R[8]! * m.z + t.z;
    if (Z <= 1e-6) return Infinity;
    const ex = (k.fx * X) / Z + k.cx - image[i]!.x;
    const ey = (k.fy * Y) / Z + k.cy - image[i]!.y;
    c += (w ? w[i]! : 1) * (ex * ex + ey * ey);
  }
  return c;
}

export function solvePnp(model: readonly Vec3[], image: readonly Vec2[], k: Intrinsics, options: PnpOptions = {}): PnpResult {
  if (model.length !== image.length || model.length < 4) throw new Error('solvePnp needs at least 4 matching points');
  const w = options.weights;
  let pose = options.initial ?? weakPerspectivePose(model, image, k);
  const jtj = new Float64Array(36);
  const jtr = new Float64Array(6);
  const h = new Float64Array(36);
  let lambda = 1e-3;
  let current = linearise(model, image, k, pose, w, jtj, jtr);
  const iterations = options.iterations ?? 12;
  for (let it = 0; it < iterations; it++) {
    let improved = false;
    for (let attempt = 0; attempt < 8 && !improved; attempt++) {
      h.set(jtj);
      for (let d = 0; d < 6; d++) h[d * 7] = jtj[d * 7]! * (1 + lambda) + 1e-12;
      const neg = jtr.map((v) => -v);
      const step = solveSpd(h, neg, 6);
      if (!step) { lambda *= 10; continue; }
      const candidate: Pose = {
        rotation: mulMat3(rodrigues({ x: step[0]!, y: step[1]!, z: step[2]! }), pose.rotation),
        translation: { x: pose.translation.x + step[3]!, y: pose.translation.y + step[4]!, z: pose.translation.z + step[5]! },
      };
      const c = cost(model, image, k, candidate, w);
      if (c < current) {
        const small = Math.abs(current - c) < 1e-10 * (1 + current);
        pose = candidate;
        current = linearise(model, image, k, pose, w, jtj, jtr);
        lambda = Math.max(lambda / 10, 1e-9);
        improved = true;
        if (small) it = iterations;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  let wsum = 0;
  for (let i = 0; i < model.length; i++) wsum += w ? w[i]! : 1;
  return { pose, rms: Math.sqrt(current / Math.max(wsum, 1e-12)) };
}
