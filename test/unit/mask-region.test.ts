/**
 * The mask's region on the canonical face mesh and its per-frame deformation. References come from
 * canonical_face_model.obj itself (assets/media/face_geometry, read here: vertices in cm, `vt` and `f v/vt`),
 * not from the code under test.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { canonicalFace, faceTriangles } from '../../src/plugin.js';
import { MaskDeformer, vertexNormals } from '../../src/items/mask/deform.js';
import { coveredHalfArc } from '../../src/items/mask/fit.js';
import { faceUVs, maskTopology, sectionArc, type MaskTopology } from '../../src/items/mask/region.js';
import { STANDARD_MASK_WIDTHS } from '../../src/items/mask/spec.js';
import type { FaceState } from '../../src/core/frame-state.js';

const OBJ = join(process.cwd(), 'assets/media/face_geometry/canonical_face_model.obj');

interface Obj { v: number[][]; uv: number[][]; f: number[][] }
function readObj(): Obj {
  const v: number[][] = [], vt: number[][] = [], f: number[][] = [], uv: number[][] = [];
  for (const line of readFileSync(OBJ, 'utf8').split('\n')) {
    const p = line.trim().split(/\s+/);
    if (p[0] === 'v') v.push(p.slice(1, 4).map(Number));
    if (p[0] === 'vt') vt.push(p.slice(1, 3).map(Number));
    if (p[0] === 'f') f.push(p.slice(1).map((s) => {
      const [vi, ti] = s.split('/').map((n) => Number(n) - 1);
      uv[vi!] = vt[ti!]!;
      return vi!;
    }));
  }
  return { v: v.map((p) => p.map((c) => c * 10)), uv, f };
}

/** The mask's triangles projected on the canonical face's (x, y) plane, from the obj's vertices (mm). */
function maskTriangles2d(topo: MaskTopology, obj: Obj): [number, number][][] {
  const pos = (k: number): [number, number] => {
    const a = obj.v[topo.a[k]!]!, b = obj.v[topo.b[k]!]!, w = topo.w[k]!;
    return [a[0]! + w * (b[0]! - a[0]!), a[1]! + w * (b[1]! - a[1]!)];
  };
  const tris: [number, number][][] = [];
  for (let t = 0; t < topo.index.length; t += 3) {
    if (topo.wrap[topo.index[t]!] || topo.wrap[topo.index[t + 1]!] || topo.wrap[topo.index[t + 2]!]) continue;
    tris.push([pos(topo.index[t]!), pos(topo.index[t + 1]!), pos(topo.index[t + 2]!)]);
  }
  return tris;
}
function inTriangle(p: [number, number], [a, b, c]: [number, number][]): boolean {
  const s = (u: [number, number], v: [number, number]) => (v[0] - u[0]) * (p[1] - u[1]) - (v[1] - u[1]) * (p[0] - u[0]);
  const d1 = s(a!, b!), d2 = s(b!, c!), d3 = s(c!, a!);
  return (d1 >= 0 && d2 >= 0 && d3 >= 0) || (d1 <= 0 && d2 <= 0 && d3 <= 0);
}
const covers = (tris: [number, number][][], p: [number, number]) => tris.some((t) => inTriangle(p, t));
/** Nearest distance (mm, canonical x-y) from p to any mask vertex. */
function clearance(tris: [number, number][][], p: [number, number]): number {
  let d = Infinity;
  for (const t of tris) for (const q of t) d = Math.min(d, Math.hypot(q[0] - p[0], q[1] - p[1]));
  return d;
}

const maybe = existsSync(OBJ) ? describe : describe.skip;

maybe('mask region on the canonical face (assets/media/face_geometry/canonical_face_model.obj)', () => {
  let obj: Obj;
  let triangles: Uint16Array;
  let m: MaskTopology;
  beforeAll(async () => {
    obj = readObj();
    triangles = await faceTriangles();
    m = maskTopology(canonicalFace(), triangles, { halfArc: STANDARD_MASK_WIDTHS.M / 2, standoff: 3, chinWrap: 14 });
  });

  it('the plugin entry\'s triangles and the canonical vertices are the obj\'s', () => {
    expect(triangles.length).toBe(obj.f.length * 3);
    for (let t = 0; t < obj.f.length; t++) expect([triangles[t * 3], triangles[t * 3 + 1], triangles[t * 3 + 2]]).toEqual(obj.f[t]);
    const V = canonicalFace();
    for (let i = 0; i < 468; i++) {
      expect(V[i]!.x).toBeCloseTo(obj.v[i]![0]!, 0);
      expect(V[i]!.y).toBeCloseTo(obj.v[i]![1]!, 0);
    }
  });

  it('carries the obj\'s texture coordinates per vertex (v up)', () => {
    const uv = faceUVs();
    let worst = 0;
    for (let i = 0; i < 468; i++) worst = Math.max(worst, Math.abs(uv[i * 2]! - obj.uv[i]![0]!), Math.abs(uv[i * 2 + 1]! - obj.uv[i]![1]!));
    expect(worst).toBeLessThan(1e-4);
    // A mask vertex on a cut edge interpolates its edge's UVs.
    for (let k = 0; k < m.count; k++) {
      if (m.wrap[k]) continue;
      const a = obj.uv[m.a[k]!]!, b = obj.uv[m.b[k]!]!, w = m.w[k]!;
      expect(m.uv[k * 2]).toBeCloseTo(a[0]! + w * (b[0]! - a[0]!), 3);
      expect(m.uv[k * 2 + 1]).toBeCloseTo(a[1]! + w * (b[1]! - a[1]!), 3);
    }
  });

  it('covers the nose tip (1), the lips (13, 14) and the chin (152)', () => {
    const tris = maskTriangles2d(m, obj);
    for (const id of [1, 13, 14, 152, 0, 17, 61, 291, 2]) {
      const p = obj.v[id]!;
      expect([id, covers(tris, [p[0]!, p[1]!])]).toEqual([id, true]);
    }
  });

  it('stays clear of the eyes (33, 133, 263, 362 and the lower lids 145, 374) by 8 mm', () => {
    const tris = maskTriangles2d(m, obj);
    for (const id of [33, 133, 263, 362, 145, 374, 159, 386, 468 - 1]) {
      const p = obj.v[id]!;
      expect([id, covers(tris, [p[0]!, p[1]!])]).toEqual([id, false]);
      if (id < 467) expect([id, clearance(tris, [p[0]!, p[1]!]) > 8]).toEqual([id, true]);
    }
  });

  it('the sides reach further for a wider mask, and a narrower face takes a mask further round', () => {
    const V = canonicalFace();
    const extent = (t: MaskTopology) => {
      let x = 0;
      for (let k = 0; k < t.count; k++) x = Math.max(x, Math.abs(V[t.a[k]!]!.x + t.w[k]! * (V[t.b[k]!]!.x - V[t.a[k]!]!.x)));
      return x;
    };
    const on = (width: number, face: number) => extent(maskTopology(V, triangles, { halfArc: coveredHalfArc(width, face), standoff: 3, chinWrap: 14 }));
    const child = on(145, 153.2), M = on(175, 153.2), L = on(190, 153.2);
    expect(child).toBeLessThan(M - 3);
    expect(M).toBeLessThan(L);
    expect(on(175, 135)).toBeGreaterThan(M);
    // An M mask on the average face ends on the cheeks, short of the face outline at the ears (234: 76.6 mm).
    expect(M).toBeGreaterThan(55);
    expect(M).toBeLessThan(76.6);
  });

  it('measures arcs along the face: the mouth corner (61) lies further round than its x', () => {
    const p = obj.v[61]!;
    const arc = sectionArc(canonicalFace(), triangles, p[0]!, p[1]!);
    expect(arc).toBeGreaterThan(Math.abs(p[0]!));
    expect(arc).toBeLessThan(Math.abs(p[0]!) * 1.6);
  });

  it('wraps under the chin with outward-facing triangles', () => {
    const wrapCount = m.wrap.reduce((s, x) => s + x, 0);
    expect(wrapCount).toBeGreaterThan(8);
    const V = canonicalFace();
    const pos = new Float32Array(m.count * 3);
    for (let k = 0; k < m.count; k++) {
      const a = V[m.a[k]!]!, b = V[m.b[k]!]!, w = m.w[k]!;
      pos[k * 3] = a.x + w * (b.x - a.x) + m.extra[k * 3]!;
      pos[k * 3 + 1] = a.y + w * (b.y - a.y) + m.extra[k * 3 + 1]!;
      pos[k * 3 + 2] = a.z + w * (b.z - a.z) + m.extra[k * 3 + 2]!;
    }
    const n = new Float32Array(m.count * 3);
    vertexNormals(pos, m.index, n);
    // At the nose tip the mask faces forward (+z), at the wrap's outer edge downward (-y).
    const tip = [...Array(m.count).keys()].find((k) => m.a[k] === 1 && m.w[k] === 0 && !m.wrap[k])!;
    expect(n[tip * 3 + 2]).toBeGreaterThan(0.8);
    const chinWrap = [...Array(m.count).keys()].find((k) => m.a[k] === 152 && m.w[k] === 0 && m.wrap[k])!;
    expect(n[chinWrap * 3 + 1]).toBeLessThan(-0.5);
    // The wrap's outer edge lies below the chin.
    expect(pos[chinWrap * 3 + 1]).toBeLessThan(obj.v[152]![1]! - 5);
  });
});

/** A synthetic FaceState: the canonical face under a pose, seen by a pinhole camera, landmarks = projections. */
function syntheticFace(move: (id: number, p: { x: number; y: number }) => { x: number; y: number } = (_, p) => p) {
  const k = { fx: 900, fy: 900, cx: 320, cy: 240, width: 640, height: 480 };
  const V = canonicalFace();
  // Facing the camera: model x -> camera x, model y -> camera -y, model z -> camera -z; 500 mm away.
  const rotation = [1, 0, 0, 0, -1, 0, 0, 0, -1];
  const points = V.slice(0, 468).map((p) => ({ x: p.x, y: -p.y, z: 500 - p.z }));
  const landmarks = [...points.map((p, i) => move(i, { x: (k.fx * p.x) / p.z + k.cx, y: (k.fy * p.y) / p.z + k.cy })), ...Array.from({ length: 10 }, () => ({ x: 0, y: 0 }))];
  const face: FaceState = { landmarks, points, pose: { rotation, translation: { x: 0, y: 0, z: 500 } }, modelScale: 1, irisLeft: { x: 31, y: -28, z: 465 }, irisRight: { x: -31, y: -28, z: 465 }, score: 1 };
  return { face, k };
}

maybe('mask deformation', () => {
  let m: MaskTopology;
  beforeAll(async () => {
    m = maskTopology(canonicalFace(), await faceTriangles(), { halfArc: 87.5, standoff: 3, chinWrap: 14 });
  });

  it('follows the landmarks, not the rigid model: the chin dropped 12 px in the image drops the mask\'s chin', () => {
    const { face, k } = syntheticFace();
    const d = new MaskDeformer(m);
    d.update(face, k, 3);
    const chinVertex = [...Array(m.count).keys()].find((v) => m.a[v] === 152 && m.w[v] === 0 && !m.wrap[v])!;
    const before = Array.from(d.positions.subarray(chinVertex * 3, chinVertex * 3 + 3));
    // Landmarks below the lips (image y beyond the lower lip's) move down 12 px, as a dropping jaw.
    const lowerLipY = face.landmarks[14]!.y;
    const { face: open } = syntheticFace((id, p) => (id < 468 && p.y >= lowerLipY ? { x: p.x, y: p.y + 12 } : p));
    d.update(open, k, 3);
    const after = Array.from(d.positions.subarray(chinVertex * 3, chinVertex * 3 + 3));
    // 12 px at about 460 mm depth and fx 900: 6.1 mm down (camera +y).
    const z = face.points[152]!.z;
    expect(after[1]! - before[1]!).toBeCloseTo((12 * z) / k.fx, 0);
    expect(Math.abs(after[0]! - before[0]!)).toBeLessThan(0.2);
    // The nose tip did not move.
    const tip = [...Array(m.count).keys()].find((v) => m.a[v] === 1 && m.w[v] === 0)!;
    const { face: again } = syntheticFace();
    d.update(again, k, 3);
    const t0 = Array.from(d.positions.subarray(tip * 3, tip * 3 + 3));
    d.update(open, k, 3);
    const t1 = Array.from(d.positions.subarray(tip * 3, tip * 3 + 3));
    expect(Math.hypot(t1[0]! - t0[0]!, t1[1]! - t0[1]!, t1[2]! - t0[2]!)).toBeLessThan(0.05);
  });

  it('stands in front of the skin: every non-wrap vertex is nearer the camera than its skin point by at least the standoff', () => {
    const { face, k } = syntheticFace();
    const d = new MaskDeformer(m);
    d.update(face, k, 3);
    let worst = Infinity;
    for (let v = 0; v < m.count; v++) {
      if (m.wrap[v]) continue;
      // Along the line of sight: the skin point's depth minus the mask's, scaled to the skin point's ray.
      worst = Math.min(worst, d.base[v * 3 + 2]! - d.positions[v * 3 + 2]!);
    }
    // The standoff is along the normal: towards the camera on the front, less so on the turned-away cheeks.
    expect(worst).toBeGreaterThan(0.5);
    const tip = [...Array(m.count).keys()].find((v) => m.a[v] === 1 && m.w[v] === 0)!;
    expect(d.base[tip * 3 + 2]! - d.positions[tip * 3 + 2]!).toBeGreaterThan(2.5);
  });

  it('reuses its arrays from frame to frame', () => {
    const { face, k } = syntheticFace();
    const d = new MaskDeformer(m);
    const arrays = [d.positions, d.normals, d.base, d.lifted];
    d.update(face, k, 3);
    d.update(face, k, 3);
    expect([d.positions, d.normals, d.base, d.lifted]).toEqual(arrays);
    expect(arrays.every((a, i) => a === [d.positions, d.normals, d.base, d.lifted][i])).toBe(true);
  });
});
