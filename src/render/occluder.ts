/**
 * The depth-only head: invisible, but it hides whatever lies behind the head (the far temple of a pair of
 * glasses, the back of a hat brim). Two parts under one group placed by the head pose:
 * - the tracked face surface: MediaPipe's canonical face mesh (its 468 vertices, its 898 triangles), pulled
 *   in by 4 mm along its normals and 4 mm back, so that lenses, bridge and nose pads are never cut (the
 *   nose bridge, landmark 168, lies about 2 mm in front of the lens plane); it hides a far temple passing
 *   behind the cheek. Its triangles are loaded lazily (`loadFaceSurface`), when an item is
 *   mounted;
 * - the generic head model (render/head-model-mesh.ts, docs/head-model.md) for the back, the sides, the
 *   ears and the neck: aligned offline to the canonical face, its own face pushed behind the face surface.
 *   It downloads (`modelUrl`, the asset base's models/jeeliz_head_occluder.obj) the first time a face is
 *   fitted, that is only when an item that tracks the face is mounted;
 * - until it has loaded (or when it cannot), an ellipsoid for the back of the head instead: its sides follow
 *   the face width at ear level, its front stays behind the eyes.
 * All are in canonical-face millimetres (x to the subject's left, y up, z out of the face), scaled by the
 * face's `modelScale`.
 */
import { BufferAttribute, BufferGeometry, Group, Matrix4, Mesh, SphereGeometry } from 'three';
import { createOccluderMaterial } from './occluder-material.js';
import type { Pose } from '../math/types.js';
import { poseToMatrix } from './pose-matrix.js';
import { canonicalFace } from '../tracking/canonical-face.js';
import { headModelGeometry } from './head-model-mesh.js';

/** Ellipsoid in canonical-face millimetres (x to the subject's left, y up, z out of the face). */
export const HEAD_ELLIPSOID = {
  centre: { x: 0, y: 15, z: -47 },
  /** Semi-axes: half the head's breadth, half its height, half its length. */
  radii: { x: 76, y: 110, z: 93 },
} as const;

/**
 * How far the face surface occluder is pulled in (canonical mm): FACE_OCCLUDER_INSET along each vertex's
 * inward normal plus FACE_OCCLUDER_BACK along the face's -z. The nose bridge (about 2 mm in front of the
 * lens plane) moves 8 mm back, clear of the bridge; the sides move 4 mm in, clear of temples that hug the
 * head.
 */
export const FACE_OCCLUDER_INSET = 4;
export const FACE_OCCLUDER_BACK = 4;

export { createOccluderMaterial };

/** The face surface occluder geometry: canonical vertices (mm) pulled in (see FACE_OCCLUDER_INSET), canonical triangles. */
export function faceSurfaceGeometry(vertices: readonly { x: number; y: number; z: number }[], trianglesB64: string, triangleCount: number): BufferGeometry {
  const positions = new Float32Array(468 * 3);
  for (let i = 0; i < 468; i++) {
    const v = vertices[i]!;
    positions.set([v.x, v.y, v.z], i * 3);
  }
  const bin = atob(trianglesB64);
  const index = new Uint16Array(triangleCount * 3);
  let acc = 0, bits = 0, o = 0;
  for (let i = 0; i < bin.length && o < index.length; i++) {
    acc |= bin.charCodeAt(i) << bits;
    bits += 8;
    while (bits >= 9 && o < index.length) {
      index[o++] = acc & 0x1ff;
      acc >>>= 9;
      bits -= 9;
    }
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions, 3));
  geometry.setIndex(new BufferAttribute(index, 1));
  geometry.computeVertexNormals();
  const normals = geometry.getAttribute('normal');
  // Outward normals: the nose tip's (landmark 1) must point out of the face, +z.
  const out = normals.getZ(1) > 0 ? 1 : -1;
  for (let i = 0; i < 468; i++) {
    positions[i * 3] -= out * FACE_OCCLUDER_INSET * normals.getX(i);
    positions[i * 3 + 1] -= out * FACE_OCCLUDER_INSET * normals.getY(i);
    positions[i * 3 + 2] -= out * FACE_OCCLUDER_INSET * normals.getZ(i) + FACE_OCCLUDER_BACK;
  }
  geometry.deleteAttribute('normal');
  geometry.computeBoundingSphere();
  return geometry;
}

/** The head model's geometry per URL, shared by every viewer of the page (downloaded and parsed once). */
const headModels = new Map<string, Promise<BufferGeometry>>();

function headModelFor(url: string, init?: RequestInit): Promise<BufferGeometry> {
  let geometry = headModels.get(url);
  if (!geometry) {
    geometry = (async () => {
      const response = await fetch(url, init);
      if (!response.ok) throw new Error(`head model ${url}: HTTP ${response.status}`);
      return headModelGeometry(await response.text(), canonicalFace(), FACE_OCCLUDER_INSET + FACE_OCCLUDER_BACK);
    })();
    headModels.set(url, geometry);
    geometry.catch(() => headModels.delete(url));
  }
  return geometry;
}

export class HeadOccluder {
  /**
   * Named `tryon-head-occluder`; its children `tryon-head-ellipsoid` (the fallback), and once loaded
   * `tryon-face-occluder` (the tracked face surface) and `tryon-head-model` (which hides the ellipsoid).
   */
  readonly group = new Group();
  /** Where the head model comes from (null: no head model, the ellipsoid stays). Read on the first fitted face. */
  modelUrl: (() => string | null) | null = null;
  /** The head model's load: null before it started; rejects when it failed (the ellipsoid stays). */
  headModel: Promise<void> | null = null;
  private readonly ellipsoid: Mesh;
  private readonly ellipsoidMatrix = new Matrix4();
  private readonly scale = new Matrix4();
  private surface: Promise<void> | null = null;

  constructor() {
    this.group.name = 'tryon-head-occluder';
    this.group.matrixAutoUpdate = false;
    this.group.visible = false;
    const ellipsoid = new Mesh(new SphereGeometry(1, 32, 24), createOccluderMaterial());
    ellipsoid.name = 'tryon-head-ellipsoid';
    ellipsoid.renderOrder = -1;
    ellipsoid.matrixAutoUpdate = false;
    const c = HEAD_ELLIPSOID.centre;
    const r = HEAD_ELLIPSOID.radii;
    ellipsoid.matrix.copy(this.ellipsoidMatrix.makeScale(r.x, r.y, r.z).setPosition(c.x, c.y, c.z));
    this.group.add(ellipsoid);
    this.ellipsoid = ellipsoid;
  }

  /**
   * Downloads the head model (the jeeliz head's OBJ, about 1.1 MB, 320 KB gzipped) and puts it in place of
   * the ellipsoid. Once per occluder; a failed load leaves the ellipsoid (and a warning on the console).
   */
  loadHeadModel(url: string, init?: RequestInit): Promise<void> {
    if (this.headModel) return this.headModel;
    const load = headModelFor(url, init).then((geometry) => {
      const mesh = new Mesh(geometry, createOccluderMaterial());
      mesh.name = 'tryon-head-model';
      mesh.renderOrder = -1;
      this.group.add(mesh);
      this.ellipsoid.visible = false;
      this.onChange?.();
    });
    this.headModel = load;
    // A failed load is not retried every frame: the ellipsoid stays for this session.
    load.catch((e: unknown) => {
      console.warn(`truesize-tryon: the head model did not load (${e instanceof Error ? e.message : String(e)}); the head occluder stays an ellipsoid`);
    });
    return load;
  }

  /** Loads the face mesh's triangles (a lazy chunk, about 3 KB gzip) and adds the face surface. */
  loadFaceSurface(): Promise<void> {
    this.surface ??= import('./face-mesh-data.js').then((data) => {
      const mesh = new Mesh(faceSurfaceGeometry(canonicalFace(), data.FACE_TRIANGLES_B64, data.FACE_TRIANGLE_COUNT), createOccluderMaterial());
      mesh.name = 'tryon-face-occluder';
      mesh.renderOrder = -1;
      this.group.add(mesh);
    });
    return this.surface;
  }

  /** Called when the occluder's shape changed on its own (the head model arrived): the scene is to be drawn again. */
  onChange: (() => void) | null = null;

  /** Places the occluder on the tracked head (hidden without a face). */
  fit(face: { pose: Pose; modelScale: number } | null): void {
    this.group.visible = !!face;
    if (!face) return;
    if (!this.headModel && this.modelUrl) {
      const url = this.modelUrl();
      if (url) this.loadHeadModel(url).catch(() => {});
    }
    poseToMatrix(face.pose, undefined, this.group.matrix);
    this.group.matrix.multiply(this.scale.makeScale(face.modelScale, face.modelScale, face.modelScale));
    this.group.matrixWorldNeedsUpdate = true;
  }
}

export function createHeadOccluder(): HeadOccluder {
  return new HeadOccluder();
}
