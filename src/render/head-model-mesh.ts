/**
 * The generic head model as a depth-only occluder mesh: jeeliz_head_occluder.obj (a bald head with ears
 * and neck, Apache-2.0), parsed here (its `v` and `f` lines only: no OBJ loader in the bundle), moved into
 * canonical-face millimetres by HEAD_MODEL_TRANSFORM (scripts/head-model-fit.mjs) and pulled in:
 * - everywhere by HEAD_MODEL_INSET along the inward vertex normal, so that things that hug the head (the
 *   near temple between the hinge and the ear, a sweatband) stay in front of it although a shopper's head
 *   differs from the generic one;
 * - on the face (the head model's vertices that lie on MediaPipe's canonical face) further back, behind the
 *   tracked face surface occluder (FACE_OCCLUDER_INSET + FACE_OCCLUDER_BACK), by HEAD_MODEL_FACE_BACK more,
 *   fading to nothing over HEAD_MODEL_FACE_FADE mm beyond the face mesh: the tracked face surface is the
 *   front (exactly where MediaPipe put the face, never hiding lenses, bridge or nose pads) and the head
 *   model gives the back, the sides, the ears and the neck. The mesh stays closed: no slit between the two
 *   where a far temple could show through.
 */
import { BufferAttribute, BufferGeometry } from 'three';
import type { Vec3 } from '../math/types.js';
import { HEAD_MODEL_TRANSFORM } from './head-model-data.js';

/** Inset of the whole head model along its inward normals, mm (canonical head). */
export const HEAD_MODEL_INSET = 3;
/** How far the head model's face lies behind the face surface occluder, mm. */
export const HEAD_MODEL_FACE_BACK = 6;
/** Distance beyond the canonical face mesh over which the face push-back fades out, mm. */
export const HEAD_MODEL_FACE_FADE = 15;

/** Positions (flat xyz) and triangle indices of an OBJ's first object (polygons fanned to triangles). */
export function parseObj(text: string): { positions: Float32Array; index: Uint32Array } {
  const pos: number[] = [];
  const idx: number[] = [];
  let start = 0;
  const n = text.length;
  while (start < n) {
    let end = text.indexOf('\n', start);
    if (end < 0) end = n;
    const c0 = text.charCodeAt(start), c1 = text.charCodeAt(start + 1);
    if (c0 === 118 /* v */ && (c1 === 32 || c1 === 9)) {
      const parts = text.slice(start + 2, end).trim().split(/\s+/);
      pos.push(Number(parts[0]), Number(parts[1]), Number(parts[2]));
    } else if (c0 === 102 /* f */ && (c1 === 32 || c1 === 9)) {
      const parts = text.slice(start + 2, end).trim().split(/\s+/);
      const count = pos.length / 3;
      const ids = parts.map((p) => {
        const i = parseInt(p, 10);
        return i < 0 ? count + i : i - 1;
      });
      for (let k = 1; k + 1 < ids.length; k++) idx.push(ids[0]!, ids[k]!, ids[k + 1]!);
    }
    start = end + 1;
  }
  const positions = new Float32Array(pos);
  for (const v of positions) if (!Number.isFinite(v)) throw new Error('head model: a vertex is not a number');
  const vertexCount = positions.length / 3;
  for (const i of idx) if (!(i >= 0 && i < vertexCount)) throw new Error(`head model: face index ${i + 1} out of range (${vertexCount} vertices)`);
  if (vertexCount < 100 || idx.length < 300) throw new Error(`head model: ${vertexCount} vertices, ${idx.length / 3} triangles: not a head`);
  return { positions, index: new Uint32Array(idx) };
}

/**
 * The occluder geometry (canonical mm) from the head model's OBJ text and the canonical face vertices
 * (mm; the first 468 are the mesh). `faceBack` is how far the face surface occluder sits behind the face
 * along -z (its inset plus its back offset).
 */
export function headModelGeometry(objText: string, canonical: readonly Vec3[], faceBack: number): BufferGeometry {
  const { positions, index } = parseObj(objText);
  const { scale: s, rotation: R, translation: t } = HEAD_MODEL_TRANSFORM;
  const count = positions.length / 3;
  for (let i = 0; i < count; i++) {
    const x = positions[i * 3]!, y = positions[i * 3 + 1]!, z = positions[i * 3 + 2]!;
    positions[i * 3] = s * (R[0][0] * x + R[0][1] * y + R[0][2] * z) + t[0];
    positions[i * 3 + 1] = s * (R[1][0] * x + R[1][1] * y + R[1][2] * z) + t[1];
    positions[i * 3 + 2] = s * (R[2][0] * x + R[2][1] * y + R[2][2] * z) + t[2];
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions, 3));
  geometry.setIndex(new BufferAttribute(index, 1));
  geometry.computeVertexNormals();
  const normals = geometry.getAttribute('normal');
  // Outward normals: the frontmost vertex (nose) must point to +z.
  let front = 0;
  for (let i = 1; i < count; i++) if (positions[i * 3 + 2]! > positions[front * 3 + 2]!) front = i;
  const out = normals.getZ(front) > 0 ? 1 : -1;
  // Face weight: 1 on the canonical face mesh, fading to 0 HEAD_MODEL_FACE_FADE mm beyond it. "On the
  // mesh": within 8 mm of a canonical vertex (the canonical mesh's vertex spacing is 5-10 mm) and in front
  // of the plane through the face contour at the ears (the mesh covers only the face).
  const face = canonical.slice(0, 468);
  const grid = new Map<string, number[]>();
  const CELL = 10;
  const key = (x: number, y: number, z: number) => `${Math.floor(x / CELL)},${Math.floor(y / CELL)},${Math.floor(z / CELL)}`;
  face.forEach((p, i) => {
    const k = key(p.x, p.y, p.z);
    const list = grid.get(k);
    if (list) list.push(i); else grid.set(k, [i]);
  });
  const reach = 8 + HEAD_MODEL_FACE_FADE;
  const cells = Math.ceil(reach / CELL);
  for (let i = 0; i < count; i++) {
    const x = positions[i * 3]!, y = positions[i * 3 + 1]!, z = positions[i * 3 + 2]!;
    let best = Infinity;
    const cx = Math.floor(x / CELL), cy = Math.floor(y / CELL), cz = Math.floor(z / CELL);
    for (let a = -cells; a <= cells; a++) for (let b = -cells; b <= cells; b++) for (let c = -cells; c <= cells; c++) {
      const list = grid.get(`${cx + a},${cy + b},${cz + c}`);
      if (!list) continue;
      for (const j of list) {
        const p = face[j]!;
        const d = Math.hypot(p.x - x, p.y - y, p.z - z);
        if (d < best) best = d;
      }
    }
    const w = best <= 8 ? 1 : best >= reach ? 0 : 1 - (best - 8) / HEAD_MODEL_FACE_FADE;
    // Smooth step, so that the push-back does not crease the surface.
    const ws = w * w * (3 - 2 * w);
    const inset = HEAD_MODEL_INSET;
    positions[i * 3] = x - out * inset * normals.getX(i);
    positions[i * 3 + 1] = y - out * inset * normals.getY(i);
    positions[i * 3 + 2] = z - out * inset * normals.getZ(i) - ws * (faceBack + HEAD_MODEL_FACE_BACK - inset * Math.max(0, out * normals.getZ(i)));
  }
  geometry.deleteAttribute('normal');
  geometry.getAttribute('position').needsUpdate = true;
  geometry.computeBoundingSphere();
  return geometry;
}
