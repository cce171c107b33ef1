/**
 * The mask's per-frame shape: every landmark the mask blends is lifted to 3D (its image point
 * back-projected to the depth of its canonical point under the head pose, as glasses' measureFace does),
 * so the mask follows the tracked face (an open jaw, a smile), not the rigid canonical model; then each
 * mask vertex blends its two landmarks, stands off the skin along the normal, and adds its tent or chin
 * wrap offset in the head's frame. Positions are in the OpenCV camera frame (mm); the item's matrix flips
 * them into the scene. Writes into preallocated arrays: nothing is allocated per frame. Pure (no three).
 */
import type { FaceState, Intrinsics } from '../../plugin.js';
import type { MaskTopology } from './region.js';

/** Area-weighted vertex normals of an indexed triangle mesh, normalised, into `out` (zeroed first). */
export function vertexNormals(positions: Float32Array, index: Uint16Array, out: Float32Array): void {
  out.fill(0);
  for (let t = 0; t < index.length; t += 3) {
    const i = index[t]! * 3, j = index[t + 1]! * 3, k = index[t + 2]! * 3;
    const ux = positions[j]! - positions[i]!, uy = positions[j + 1]! - positions[i + 1]!, uz = positions[j + 2]! - positions[i + 2]!;
    const vx = positions[k]! - positions[i]!, vy = positions[k + 1]! - positions[i + 1]!, vz = positions[k + 2]! - positions[i + 2]!;
    const nx = uy * vz - uz * vy, ny = uz * vx - ux * vz, nz = ux * vy - uy * vx;
    out[i] += nx; out[i + 1] += ny; out[i + 2] += nz;
    out[j] += nx; out[j + 1] += ny; out[j + 2] += nz;
    out[k] += nx; out[k + 1] += ny; out[k + 2] += nz;
  }
  for (let v = 0; v < out.length; v += 3) {
    const l = Math.hypot(out[v]!, out[v + 1]!, out[v + 2]!) || 1;
    out[v] /= l; out[v + 1] /= l; out[v + 2] /= l;
  }
}

/** Smoothing passes over the tent each frame. */
export const SMOOTHING_PASSES = 3;

export class MaskDeformer {
  /** Lifted landmarks, camera mm, 468 x 3 (only the mask's are written). */
  readonly lifted = new Float32Array(468 * 3);
  /** Skin positions (before standoff and offsets), camera mm. */
  readonly base: Float32Array;
  /** Output: positions and normals, camera mm (OpenCV frame), for the geometry's attributes. */
  readonly positions: Float32Array;
  readonly normals: Float32Array;
  private readonly scratch: Float32Array;

  constructor(readonly topology: MaskTopology) {
    this.scratch = new Float32Array(topology.count * 3);
    this.base = new Float32Array(topology.count * 3);
    this.positions = new Float32Array(topology.count * 3);
    this.normals = new Float32Array(topology.count * 3);
  }

  /** Lifts one landmark: its pixel back-projected (pinhole, as plugin.backProject) to its canonical point's depth. */
  private lift(face: Readonly<FaceState>, k: Intrinsics, id: number): void {
    const p = face.landmarks[id]!;
    const z = face.points[id]!.z;
    this.lifted[id * 3] = ((p.x - k.cx) / k.fx) * z;
    this.lifted[id * 3 + 1] = ((p.y - k.cy) / k.fy) * z;
    this.lifted[id * 3 + 2] = z;
  }

  /** The mask on this frame's face; `standoff` in mm (scaled with the face like the offsets). */
  update(face: Readonly<FaceState>, k: Intrinsics, standoff: number): void {
    const t = this.topology;
    for (let i = 0; i < t.landmarks.length; i++) this.lift(face, k, t.landmarks[i]!);
    const L = this.lifted, base = this.base;
    for (let v = 0; v < t.count; v++) {
      const a = t.a[v]! * 3, b = t.b[v]! * 3, w = t.w[v]!;
      base[v * 3] = L[a]! + w * (L[b]! - L[a]!);
      base[v * 3 + 1] = L[a + 1]! + w * (L[b + 1]! - L[a + 1]!);
      base[v * 3 + 2] = L[a + 2]! + w * (L[b + 2]! - L[a + 2]!);
    }
    // The skin's normals (outward: the canonical triangles are counter-clockwise seen from outside, and the
    // camera frame is right-handed like the face's).
    vertexNormals(base, t.index, this.normals);
    const r = face.pose.rotation;
    const s = face.modelScale;
    const n = this.normals, out = this.positions, e = t.extra;
    for (let v = 0; v < t.count; v++) {
      const i = v * 3;
      // The wrap strip's outer edge takes its base's normal standoff too (its own normal points down).
      const ex = e[i]! * s, ey = e[i + 1]! * s, ez = e[i + 2]! * s;
      const off = t.wrap[v] ? 0 : standoff * s;
      // Where the fabric spans the tent it stands off along the face's forward axis, not the (creased)
      // skin's normal at the lips.
      const q = t.smooth[v]!, nx = n[i]! * (1 - q) + r[2]! * q, ny = n[i + 1]! * (1 - q) + r[5]! * q, nz = n[i + 2]! * (1 - q) + r[8]! * q;
      out[i] = base[i]! + nx * off + r[0]! * ex + r[1]! * ey + r[2]! * ez;
      out[i + 1] = base[i + 1]! + ny * off + r[3]! * ex + r[4]! * ey + r[5]! * ez;
      out[i + 2] = base[i + 2]! + nz * off + r[6]! * ex + r[7]! * ey + r[8]! * ez;
    }
    this.smoothFabric(SMOOTHING_PASSES);
    vertexNormals(out, t.index, this.normals);
  }

  /** Laplacian smoothing of the positions, weighted per vertex by topology.smooth, in place. */
  private smoothFabric(passes: number): void {
    const t = this.topology, out = this.positions, tmp = this.scratch;
    for (let pass = 0; pass < passes; pass++) {
      tmp.set(out);
      for (let v = 0; v < t.count; v++) {
        const q = t.smooth[v]!;
        if (q === 0) continue;
        const start = t.neighbourStart[v]!, end = t.neighbourStart[v + 1]!;
        let x = 0, y = 0, z = 0;
        for (let j = start; j < end; j++) {
          const o = t.neighbours[j]! * 3;
          x += tmp[o]!; y += tmp[o + 1]!; z += tmp[o + 2]!;
        }
        const m = end - start, i = v * 3;
        out[i] = tmp[i]! + q * (x / m - tmp[i]!);
        out[i + 1] = tmp[i + 1]! + q * (y / m - tmp[i + 1]!);
        out[i + 2] = tmp[i + 2]! + q * (z / m - tmp[i + 2]!);
      }
    }
  }
}
