/**
 * The head occluder's generic head (src/render/head-model-mesh.ts) and its lazy load (src/render/occluder.ts):
 * the head model's face lies behind the tracked face surface everywhere on the face (so the face surface,
 * MediaPipe's own, is the front), the rest of the head is the model pulled in by its inset, the ears stay;
 * the mesh downloads only on the first fitted face, once, and the ellipsoid stays until (or unless) it has.
 * Rays are cast with three's Raycaster: the ground truth is the geometry, not the code that builds it.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { BufferGeometry, DoubleSide, Mesh, MeshBasicMaterial, Raycaster, Vector3 } from 'three';
import { canonicalFace, FACE } from '../../src/tracking/canonical-face.js';
import { HEAD_MODEL_INSET, headModelGeometry, parseObj } from '../../src/render/head-model-mesh.js';
import { FACE_OCCLUDER_BACK, FACE_OCCLUDER_INSET, HeadOccluder } from '../../src/render/occluder.js';
import { HEAD_MODEL_TRANSFORM } from '../../src/render/head-model-data.js';
import type { Pose } from '../../src/math/types.js';

const OBJ = [join(process.cwd(), 'assets/models/jeeliz_head_occluder.obj'), join(process.cwd(), 'assets/media/occluder/jeeliz_head_occluder.obj'), join(process.cwd(), '../shared/media/occluder/jeeliz_head_occluder.obj')].find((p) => existsSync(p));
const C = canonicalFace();
const FRONTAL: Pose = { rotation: [1, 0, 0, 0, -1, 0, 0, 0, -1], translation: { x: 0, y: 0, z: 600 } };

describe('parseObj', () => {
  it('reads vertices and fans polygons (quads, negative indices) into triangles', () => {
    const { positions, index } = parseObj(`# a quad and a triangle\no x\n${Array.from({ length: 100 }, (_, i) => `v ${i} ${i * 2} ${-i}`).join('\n')}\n` +
      `${Array.from({ length: 100 }, () => 'f 1//1 2//2 3//3 4//4').join('\n')}\nf -1 -2 -3\n`);
    expect(positions.length).toBe(300);
    expect(Array.from(positions.slice(297))).toEqual([99, 198, -99]);
    expect(index.length).toBe(100 * 6 + 3);
    expect(Array.from(index.slice(0, 6))).toEqual([0, 1, 2, 0, 2, 3]);
    expect(Array.from(index.slice(-3))).toEqual([99, 98, 97]);
  });

  it('rejects what is not a head mesh', () => {
    expect(() => parseObj('<html>404</html>')).toThrow(/not a head/);
    expect(() => parseObj(`${'v 0 0 0\n'.repeat(200)}${'f 1 2 300\n'.repeat(200)}`)).toThrow(/out of range/);
  });
});

(OBJ ? describe : describe.skip)(`the generic head occluder mesh (${OBJ})`, () => {
  const text = OBJ ? readFileSync(OBJ, 'utf8') : '';
  const geometry: BufferGeometry = OBJ ? headModelGeometry(text, C, FACE_OCCLUDER_INSET + FACE_OCCLUDER_BACK) : new BufferGeometry();
  const mesh = new Mesh(geometry, new MeshBasicMaterial({ side: DoubleSide }));
  mesh.updateMatrixWorld(true);
  const ray = new Raycaster();
  /** The frontmost point of the occluder on the line (x, y) seen from +z, or null. */
  const frontZ = (x: number, y: number) => {
    ray.set(new Vector3(x, y, 500), new Vector3(0, 0, -1));
    const hit = ray.intersectObject(mesh)[0];
    return hit ? hit.point.z : null;
  };
  /** The outermost x of the occluder on the line (y, z) seen from the side `sign`. */
  const sideX = (sign: number, y: number, z: number) => {
    ray.set(new Vector3(sign * 500, y, z), new Vector3(-sign, 0, 0));
    const hit = ray.intersectObject(mesh)[0];
    return hit ? hit.point.x : null;
  };
  // The raw head model moved by the committed transform: the reference the occluder is pulled in from.
  const raw = OBJ ? parseObj(text) : { positions: new Float32Array(), index: new Uint32Array() };
  const rawGeometry = new BufferGeometry();
  if (OBJ) {
    const p = raw.positions, { scale: s, rotation: R, translation: t } = HEAD_MODEL_TRANSFORM;
    const q = new Float32Array(p.length);
    for (let i = 0; i < p.length; i += 3) for (let r = 0; r < 3; r++) q[i + r] = s * (R[r]![0]! * p[i]! + R[r]![1]! * p[i + 1]! + R[r]![2]! * p[i + 2]!) + t[r]!;
    rawGeometry.setAttribute('position', new (geometry.getAttribute('position').constructor as never)(q, 3));
    rawGeometry.setIndex(Array.from(raw.index));
  }
  const rawMesh = new Mesh(rawGeometry, new MeshBasicMaterial({ side: DoubleSide }));
  rawMesh.updateMatrixWorld(true);
  const rawSideX = (sign: number, y: number, z: number) => {
    ray.set(new Vector3(sign * 500, y, z), new Vector3(-sign, 0, 0));
    const hit = ray.intersectObject(rawMesh)[0];
    return hit ? hit.point.x : null;
  };

  it('keeps every vertex and triangle of the head (6110 vertices, ears and neck)', () => {
    expect(geometry.getAttribute('position').count).toBe(6110);
    expect(geometry.index!.count / 3).toBe(12100);
  });

  it('lies behind the tracked face surface occluder on the whole face: nothing of the front, the lenses or the bridge is hidden by it', () => {
    // The face surface occluder sits FACE_OCCLUDER_INSET along the normal plus FACE_OCCLUDER_BACK behind
    // the canonical face: at most 4 + 4 = 8 mm behind it along z (face-on normal), less where the surface
    // turns sideways. So the head model, seen from the front, must be more than 8 mm behind the canonical
    // face at every canonical vertex (it then never covers the face surface occluder, the lenses or the
    // bridge, which lie in front of the face).
    const worst: { id: number; behind: number }[] = [];
    for (let id = 0; id < 468; id++) {
      const c = C[id]!;
      const z = frontZ(c.x, c.y);
      if (z === null) continue;
      worst.push({ id, behind: c.z - z });
    }
    worst.sort((a, b) => a.behind - b.behind);
    expect(worst.length).toBeGreaterThan(440);
    // The lens and bridge region (eyes, nose bridge, nose): well behind.
    for (const id of [FACE.noseBridge, FACE.noseTip, FACE.rightEyeInner, FACE.leftEyeInner, FACE.rightEyeOuter, FACE.leftEyeOuter, 6, 197, 195]) {
      const z = frontZ(C[id]!.x, C[id]!.y)!;
      expect([id, C[id]!.z - z > 9]).toEqual([id, true]);
    }
    expect(worst[0]!.behind).toBeGreaterThan(FACE_OCCLUDER_INSET + FACE_OCCLUDER_BACK);
  });

  it('is the head model pulled in by its inset behind the face: at the sides, the back and the top', () => {
    for (const [sign, y, z] of [[1, 28, -60], [-1, 28, -100], [1, 60, -40], [-1, -40, -80], [1, 100, -60]] as const) {
      const got = sideX(sign, y, z)!, want = rawSideX(sign, y, z)!;
      expect(sign * (want - got)).toBeGreaterThan(HEAD_MODEL_INSET - 1.2);
      expect(sign * (want - got)).toBeLessThan(HEAD_MODEL_INSET + 1.2);
    }
    // the back of the head: seen from behind
    ray.set(new Vector3(0, 40, -500), new Vector3(0, 0, 1));
    const back = ray.intersectObject(mesh)[0]!.point.z;
    const rawBack = ray.intersectObject(rawMesh)[0]!.point.z;
    expect(back - rawBack).toBeGreaterThan(HEAD_MODEL_INSET - 1);
    expect(back - rawBack).toBeLessThan(HEAD_MODEL_INSET + 1);
  });

  it('keeps the ears: at ear height behind the contour it reaches further out than the skull above and below them', () => {
    const ear = sideX(1, 15, -60)!;
    const above = sideX(1, 75, -60)!;
    const neck = sideX(1, -60, -60)!;
    expect(ear).toBeGreaterThan(80);
    expect(ear - above).toBeGreaterThan(8);
    expect(ear - neck).toBeGreaterThan(8);
  });

  it('downloads only on the first fitted face, once, then replaces the ellipsoid', async () => {
    const calls: string[] = [];
    const realFetch = globalThis.fetch;
    globalThis.fetch = (async (url: string) => {
      calls.push(String(url));
      return new Response(text, { status: 200 });
    }) as typeof fetch;
    try {
      const occ = new HeadOccluder();
      occ.modelUrl = () => 'https://assets.example/models/jeeliz_head_occluder.obj';
      occ.fit(null);
      expect(calls).toEqual([]);
      expect(occ.group.getObjectByName('tryon-head-ellipsoid')!.visible).toBe(true);
      occ.fit({ pose: FRONTAL, modelScale: 1 });
      occ.fit({ pose: FRONTAL, modelScale: 1 });
      await occ.headModel;
      expect(calls).toEqual(['https://assets.example/models/jeeliz_head_occluder.obj']);
      expect(occ.group.getObjectByName('tryon-head-model')).toBeTruthy();
      expect(occ.group.getObjectByName('tryon-head-ellipsoid')!.visible).toBe(false);
      occ.fit({ pose: FRONTAL, modelScale: 1.1 });
      expect(calls.length).toBe(1);
    } finally {
      globalThis.fetch = realFetch;
    }
  });

  it('keeps the ellipsoid when the download fails, without retrying every frame', async () => {
    let calls = 0;
    const realFetch = globalThis.fetch;
    const warn = console.warn;
    const warnings: string[] = [];
    console.warn = (m: string) => { warnings.push(m); };
    globalThis.fetch = (async () => { calls++; return new Response('nope', { status: 404 }); }) as typeof fetch;
    try {
      const occ = new HeadOccluder();
      occ.modelUrl = () => 'https://assets.example/missing.obj';
      occ.fit({ pose: FRONTAL, modelScale: 1 });
      await expect(occ.headModel).rejects.toThrow(/404/);
      occ.fit({ pose: FRONTAL, modelScale: 1 });
      expect(calls).toBe(1);
      expect(occ.group.getObjectByName('tryon-head-model')).toBeUndefined();
      expect(occ.group.getObjectByName('tryon-head-ellipsoid')!.visible).toBe(true);
      expect(warnings.join(' ')).toMatch(/ellipsoid/);
    } finally {
      globalThis.fetch = realFetch;
      console.warn = warn;
    }
  });

  it('without a model URL (a session with no asset base hook) never downloads', () => {
    const realFetch = globalThis.fetch;
    let calls = 0;
    globalThis.fetch = (async () => { calls++; return new Response(''); }) as typeof fetch;
    try {
      const occ = new HeadOccluder();
      occ.fit({ pose: FRONTAL, modelScale: 1 });
      expect(calls).toBe(0);
      expect(occ.headModel).toBeNull();
    } finally {
      globalThis.fetch = realFetch;
    }
  });
});
