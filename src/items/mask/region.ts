/**
 * Which part of the face the mask covers, on MediaPipe's canonical face mesh (mm, x to the subject's left,
 * y up, z out of the face). Pure: no three, no DOM, tested in Node.
 *
 * The region is the mesh clipped by one scalar field, f = min(top, side), linearly along the mesh's edges:
 * - top: below the curve MASK_TOP_EDGE, which runs over the nasal bridge (y 18 mm, between the bridge 168
 *   and the nose tip 1), about 12 mm under the lower eyelids and out to the ear line (the face outline 234 /
 *   454 at y 6.7);
 * - side: within a half arc (mm along the face's horizontal section at each vertex's height, from the
 *   midline) that the size sets: a 175 mm mask on the average face covers 87.5 mm of arc either side.
 * Below, the mesh's own edge (the jaw line, chin 152) bounds it, and a strip of `chinWrap` mm continues
 * under the chin and jaw (the fabric that wraps below the jaw line).
 *
 * Every mask vertex is a blend of two mesh vertices, (1 - w) V[a] + w V[b] (w = 0 for a mesh vertex), plus
 * a fixed offset in the face's frame (`extra`): the tent (the fabric spans from the nose tip to the chin
 * instead of following the lips) and the chin wrap. Per frame the deformer blends the tracked landmarks the
 * same way, so the mask deforms with the face.
 */
import type { Vec3 } from '../../plugin.js';
import { FACE_UV_B64 } from './face-uv-data.js';

/** The top edge: (|x|, y) mm on the canonical face, linear between the points, flat beyond the last. */
export const MASK_TOP_EDGE: readonly (readonly [number, number])[] = [[0, 18], [12, 16], [25, 11], [45, 9], [80, 6]];
/** The tent: a line from the nose tip (landmark 1) to the chin's front (175), falling off across the face as c x^2. */
export const TENT = { tip: 1, chin: 175, lateralCurvature: 0.015, aboveTipSlope: 0.6, fadeBelowTop: 15 } as const;
/** Direction of the chin wrap strip in the face's frame: down and back under the jaw. */
export const CHIN_WRAP_DIRECTION: Vec3 = (() => {
  const d = { x: 0, y: -0.55, z: -0.835 };
  const n = Math.hypot(d.x, d.y, d.z);
  return { x: d.x / n, y: d.y / n, z: d.z / n };
})();
/** Mesh boundary edges below this height (mm) are the jaw line, where the wrap strip starts. */
const JAW_LINE_BELOW_Y = -5;
/** The wrap strip's texture coordinates: its base's, moved this far down the UV layout (off the chin). */
const WRAP_UV_DROP = 0.04;

export interface MaskTopology {
  /** Vertex count. */
  count: number;
  /** Mask vertex = (1 - w) landmark a + w landmark b, + extra (mm, face frame, times the face's scale). */
  a: Uint16Array;
  b: Uint16Array;
  w: Float32Array;
  extra: Float32Array;
  /** 1 on the chin-wrap strip's outer vertices. */
  wrap: Uint8Array;
  uv: Float32Array;
  /** Triangles, counter-clockwise seen from outside. */
  index: Uint16Array;
  /** The mesh vertices (landmark ids) the mask blends, each once. */
  landmarks: Uint16Array;
  /** The half arc the sides were cut at, canonical mm. */
  halfArc: number;
  /**
   * Per vertex, 0..1: how much the fabric is smoothed over its neighbours each frame (1 where it spans the
   * tent over the lips, 0 on the mask's edges): the lips' landmarks must not print through.
   */
  smooth: Float32Array;
  /** Neighbours of vertex v: neighbours[neighbourStart[v] .. neighbourStart[v + 1]). */
  neighbourStart: Uint32Array;
  neighbours: Uint16Array;
}

/** The tent depth (mm beyond the standoff) at which the fabric is smoothed fully. */
const SMOOTH_FULL_AT_TENT = 3;

let uvCache: Float32Array | null = null;
/** The canonical mesh's texture coordinates, (u, v) per vertex, v up (face-uv-data.ts). */
export function faceUVs(): Float32Array {
  if (!uvCache) {
    const bin = atob(FACE_UV_B64);
    uvCache = new Float32Array(468 * 2);
    for (let i = 0; i < 468 * 2; i++) uvCache[i] = (bin.charCodeAt(i * 2) | (bin.charCodeAt(i * 2 + 1) << 8)) / 65535;
  }
  return uvCache;
}

/** The top edge's height at |x| (mm). */
export function topEdgeY(x: number): number {
  const ax = Math.abs(x);
  const e = MASK_TOP_EDGE;
  for (let i = 1; i < e.length; i++) {
    const [x1, y1] = e[i]!;
    if (ax <= x1) {
      const [x0, y0] = e[i - 1]!;
      return y0 + ((ax - x0) / (x1 - x0)) * (y1 - y0);
    }
  }
  return e[e.length - 1]![1];
}

/**
 * Arc length (mm) along the mesh's horizontal section at height y, from the midline (x = 0) out to x, on
 * x's side: the sum of the section's segments (each triangle's cut by the plane y) between 0 and |x|.
 */
export function sectionArc(vertices: readonly Vec3[], triangles: Uint16Array, x: number, y: number): number {
  const side = x < 0 ? -1 : 1;
  const ax = Math.abs(x);
  let arc = 0;
  const px = [0, 0], pz = [0, 0];
  for (let t = 0; t < triangles.length; t += 3) {
    let n = 0;
    for (let e = 0; e < 3 && n < 2; e++) {
      const p = vertices[triangles[t + e]!]!, q = vertices[triangles[t + ((e + 1) % 3)]!]!;
      if ((p.y - y) * (q.y - y) > 0 || p.y === q.y) continue;
      const s = (y - p.y) / (q.y - p.y);
      if (s < 0 || s >= 1) continue;
      px[n] = side * (p.x + s * (q.x - p.x));
      pz[n] = p.z + s * (q.z - p.z);
      n++;
    }
    if (n < 2) continue;
    let x0 = px[0]!, z0 = pz[0]!, x1 = px[1]!, z1 = pz[1]!;
    if (x0 > x1) { [x0, x1] = [x1, x0]; [z0, z1] = [z1, z0]; }
    if (x1 <= 0 || x0 >= ax || x1 === x0) continue;
    // The part of the segment between 0 and |x|.
    const lo = Math.max(0, x0), hi = Math.min(ax, x1);
    const dz = ((z1 - z0) / (x1 - x0)) * (hi - lo);
    arc += Math.hypot(hi - lo, dz);
  }
  return arc;
}

/** The tent's depth (mm, canonical z) at (x, y), given the nose tip and the chin's front. */
function tentZ(x: number, y: number, tip: Vec3, chin: Vec3): number {
  const slope = (tip.z - chin.z) / (tip.y - chin.y);
  const line = y <= tip.y ? tip.z + (y - tip.y) * slope : tip.z - (y - tip.y) * TENT.aboveTipSlope;
  return line - TENT.lateralCurvature * x * x;
}

export interface RegionOptions {
  /** Half arc of the side cut, canonical mm. */
  halfArc: number;
  /** Fabric standoff off the skin, mm (the tent adds only what lies beyond it). */
  standoff: number;
  /** Length of the chin wrap strip, mm (0: none). */
  chinWrap: number;
}

/** The canonical arc coordinate of each vertex near the mask (NaN elsewhere), cached per mesh. */
const arcCache = new WeakMap<Uint16Array, Float32Array>();
export function vertexArcs(vertices: readonly Vec3[], triangles: Uint16Array): Float32Array {
  let arcs = arcCache.get(triangles);
  if (!arcs) {
    arcs = new Float32Array(468).fill(NaN);
    for (let i = 0; i < 468; i++) {
      const v = vertices[i]!;
      if (v.y < topEdgeY(v.x) + 30) arcs[i] = sectionArc(vertices, triangles, v.x, v.y) * (v.x < 0 ? -1 : 1);
    }
    arcCache.set(triangles, arcs);
  }
  return arcs;
}

/**
 * The mask's topology on the canonical mesh (`vertices`: the 468 canonical vertices, mm; `triangles`: the
 * canonical triangles, plugin.faceTriangles()).
 */
export function maskTopology(vertices: readonly Vec3[], triangles: Uint16Array, options: RegionOptions): MaskTopology {
  const arcs = vertexArcs(vertices, triangles);
  const uvs = faceUVs();
  const field = new Float32Array(468);
  for (let i = 0; i < 468; i++) {
    const v = vertices[i]!;
    const top = topEdgeY(v.x) - v.y;
    field[i] = Number.isNaN(arcs[i]!) ? top : Math.min(top, options.halfArc - Math.abs(arcs[i]!));
  }
  const a: number[] = [], b: number[] = [], w: number[] = [];
  const keys = new Map<string, number>();
  const vertexOf = (i: number, j: number, t: number): number => {
    // One vertex per mesh vertex, one per cut edge (keyed by the edge, low id first).
    let key: string, lo = i, hi = j, wt = t;
    if (t <= 0) { key = `${i}`; hi = i; wt = 0; } else if (t >= 1) { key = `${j}`; lo = j; hi = j; wt = 0; } else {
      if (i > j) { lo = j; hi = i; wt = 1 - t; }
      key = `${lo}-${hi}`;
    }
    let k = keys.get(key);
    if (k === undefined) {
      k = a.length;
      keys.set(key, k);
      a.push(lo); b.push(hi); w.push(wt);
    }
    return k;
  };
  // Mesh edges used by one triangle: the outline (and the eye and mouth holes, if any).
  const edgeUse = new Map<number, number>();
  const edgeKey = (i: number, j: number) => (i < j ? i * 512 + j : j * 512 + i);
  for (let t = 0; t < triangles.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const k = edgeKey(triangles[t + e]!, triangles[t + ((e + 1) % 3)]!);
      edgeUse.set(k, (edgeUse.get(k) ?? 0) + 1);
    }
  }
  const index: number[] = [];
  /** Polygon edges (CCW) on the jaw line: where the wrap strip starts. */
  const jawEdges: [number, number][] = [];
  for (let t = 0; t < triangles.length; t += 3) {
    const tri = [triangles[t]!, triangles[t + 1]!, triangles[t + 2]!];
    const f = tri.map((i) => field[i]!);
    if (f[0]! < 0 && f[1]! < 0 && f[2]! < 0) continue;
    // Clip the triangle to f >= 0: its polygon's vertices, each with the mesh edge it lies on.
    const poly: { v: number; edge: [number, number] | null }[] = [];
    for (let e = 0; e < 3; e++) {
      const i = tri[e]!, j = tri[(e + 1) % 3]!;
      const fi = f[e]!, fj = f[(e + 1) % 3]!;
      if (fi >= 0) poly.push({ v: vertexOf(i, i, 0), edge: null });
      if ((fi >= 0) !== (fj >= 0)) poly.push({ v: vertexOf(i, j, fi / (fi - fj)), edge: [i, j] });
    }
    if (poly.length < 3) continue;
    for (let k = 1; k + 1 < poly.length; k++) index.push(poly[0]!.v, poly[k]!.v, poly[k + 1]!.v);
    // Polygon edges lying on a mesh outline edge below the jaw-line height.
    for (let k = 0; k < poly.length; k++) {
      const p = poly[k]!, q = poly[(k + 1) % poly.length]!;
      const support = new Set<number>([a[p.v]!, b[p.v]!, a[q.v]!, b[q.v]!]);
      if (support.size !== 2) continue;
      const [s0, s1] = [...support] as [number, number];
      if (edgeUse.get(edgeKey(s0, s1)) !== 1) continue;
      if (vertices[s0]!.y > JAW_LINE_BELOW_Y || vertices[s1]!.y > JAW_LINE_BELOW_Y) continue;
      jawEdges.push([p.v, q.v]);
    }
  }
  const baseCount = a.length;
  const extra: number[] = new Array(baseCount * 3).fill(0);
  const wrap: number[] = new Array(baseCount).fill(0);
  const uv: number[] = [];
  const tip = vertices[TENT.tip]!, chin = vertices[TENT.chin]!;
  for (let k = 0; k < baseCount; k++) {
    const va = vertices[a[k]!]!, vb = vertices[b[k]!]!, t = w[k]!;
    const x = va.x + t * (vb.x - va.x), y = va.y + t * (vb.y - va.y), z = va.z + t * (vb.z - va.z);
    const fade = Math.min(1, Math.max(0, (topEdgeY(x) - y) / TENT.fadeBelowTop));
    extra[k * 3 + 2] = fade * Math.max(0, tentZ(x, y, tip, chin) - (z + options.standoff));
    uv.push(uvs[a[k]! * 2]! + t * (uvs[b[k]! * 2]! - uvs[a[k]! * 2]!), uvs[a[k]! * 2 + 1]! + t * (uvs[b[k]! * 2 + 1]! - uvs[a[k]! * 2 + 1]!));
  }
  if (options.chinWrap > 0) {
    const outer = new Map<number, number>();
    const outerOf = (k: number): number => {
      let o = outer.get(k);
      if (o === undefined) {
        o = a.length;
        outer.set(k, o);
        a.push(a[k]!); b.push(b[k]!); w.push(w[k]!);
        const d = CHIN_WRAP_DIRECTION;
        extra.push(extra[k * 3]! + d.x * options.chinWrap, extra[k * 3 + 1]! + d.y * options.chinWrap, extra[k * 3 + 2]! + d.z * options.chinWrap);
        wrap.push(1);
        uv.push(uv[k * 2]!, uv[k * 2 + 1]! - WRAP_UV_DROP);
      }
      return o;
    };
    for (const [p, q] of jawEdges) {
      const p2 = outerOf(p), q2 = outerOf(q);
      index.push(q, p, p2, q, p2, q2);
    }
  }
  // Neighbours and the mask's own outline (edges of one triangle): the outline is never smoothed.
  const count = a.length;
  const adjacency: Set<number>[] = Array.from({ length: count }, () => new Set<number>());
  const maskEdges = new Map<number, number>();
  const mk = (i: number, j: number) => (i < j ? i * 65536 + j : j * 65536 + i);
  for (let t = 0; t < index.length; t += 3) {
    for (let e = 0; e < 3; e++) {
      const i = index[t + e]!, j = index[t + ((e + 1) % 3)]!;
      adjacency[i]!.add(j);
      adjacency[j]!.add(i);
      maskEdges.set(mk(i, j), (maskEdges.get(mk(i, j)) ?? 0) + 1);
    }
  }
  const onOutline = new Uint8Array(count);
  for (const [k, n] of maskEdges) if (n === 1) { onOutline[Math.floor(k / 65536)] = 1; onOutline[k % 65536] = 1; }
  const smooth = new Float32Array(count);
  // Nor is the jaw line the wrap strip hangs from (smoothing would pull it in towards the strip).
  for (let k = 0; k < count; k++) {
    const held = onOutline[k] || wrap[k] || [...adjacency[k]!].some((j) => wrap[j]);
    smooth[k] = held ? 0 : Math.min(1, extra[k * 3 + 2]! / SMOOTH_FULL_AT_TENT);
  }
  const neighbourStart = new Uint32Array(count + 1);
  for (let k = 0; k < count; k++) neighbourStart[k + 1] = neighbourStart[k]! + adjacency[k]!.size;
  const neighbours = new Uint16Array(neighbourStart[count]!);
  for (let k = 0; k < count; k++) neighbours.set([...adjacency[k]!], neighbourStart[k]!);
  const used = new Set<number>();
  for (let k = 0; k < a.length; k++) { used.add(a[k]!); if (w[k]! > 0) used.add(b[k]!); }
  return {
    count: a.length,
    a: Uint16Array.from(a),
    b: Uint16Array.from(b),
    w: Float32Array.from(w),
    extra: Float32Array.from(extra),
    wrap: Uint8Array.from(wrap),
    uv: Float32Array.from(uv),
    index: Uint16Array.from(index),
    landmarks: Uint16Array.from([...used].sort((x, y) => x - y)),
    halfArc: options.halfArc,
    smooth,
    neighbourStart,
    neighbours,
  };
}
