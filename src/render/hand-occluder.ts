/**
 * The depth-only hands: invisible, but they hide whatever of an item lies behind a hand (the back of a ring
 * behind its finger, a watch face behind the palm, an earring behind fingers raised over it). Per hand:
 * - a sphere at every joint and a cylinder along every bone of HAND_BONES (a capsule chain): radii from
 *   adult finger breadths (HAND_JOINT_RADII_MM), times the hand's scale factor;
 * - a palm slab: the convex outline through the wrist, thumb CMC and the four MCPs (HAND_PALM), thickened
 *   by HAND_PALM_HALF_THICKNESS_MM either side of its plane.
 * Built once for `maxHands` slots; `fit` only rewrites instance matrices and the slabs' 14 vertices (no
 * allocation per frame), packs the hands with joints into the first slots and hides the rest.
 *
 * Everything is in the scene frame (three.js: the OpenCV camera frame with y and z negated, mm), straight
 * from `HandState.joints` (camera frame, mm), so the group needs no matrix of its own.
 */
import {
  BufferAttribute, BufferGeometry, CylinderGeometry, Group, InstancedMesh, Matrix4, Mesh, Quaternion, SphereGeometry, Vector3,
} from 'three';
import type { HandState } from '../core/frame-state.js';
import type { Vec3 } from '../math/types.js';
import { HAND, HAND_BONES, HAND_PALM, HAND_TIPS } from '../tracking/hand/landmarks.js';
import { createOccluderMaterial } from './occluder-material.js';

/**
 * Joint radii (mm) of an average adult hand (scale factor 1), a little under half the joint breadths so
 * the occluder stays inside the skin (an item on the hand, a ring, must not be cut by it). Adult finger
 * breadths at the PIP joint are about 18-21 mm for the index and middle fingers, 16-19 mm for the ring
 * and 15-18 mm for the little finger, the thumb's at its IP joint about 20-23 mm (US Army hand
 * anthropometry, Greiner 1991, NATICK/TR-92/011; the DIP about 2 mm narrower, the MCP about 2 mm wider).
 * The fingers are thinner front to back than across, which the "little under half" also allows for.
 */
export const HAND_JOINT_RADII_MM: readonly number[] = (() => {
  const r = new Array<number>(21);
  r[HAND.wrist] = 12;
  r[HAND.thumbCmc] = 12; r[HAND.thumbMcp] = 10.5; r[HAND.thumbIp] = 10; r[HAND.thumbTip] = 8.5;
  r[HAND.indexMcp] = 10; r[HAND.indexPip] = 9; r[HAND.indexDip] = 8; r[HAND.indexTip] = 7;
  r[HAND.middleMcp] = 10; r[HAND.middlePip] = 9; r[HAND.middleDip] = 8; r[HAND.middleTip] = 7;
  r[HAND.ringMcp] = 9.5; r[HAND.ringPip] = 8.5; r[HAND.ringDip] = 7.5; r[HAND.ringTip] = 6.5;
  r[HAND.pinkyMcp] = 9; r[HAND.pinkyPip] = 7.5; r[HAND.pinkyDip] = 6.5; r[HAND.pinkyTip] = 6;
  return r;
})();

/**
 * Half the palm's thickness at the MCPs (mm, average hand): the landmarks lie at the joints' centres, mid
 * thickness; adult hand thickness at the metacarpals is about 25-33 mm (same source), so 11 mm each side
 * stays inside it and meets the MCP spheres.
 */
export const HAND_PALM_HALF_THICKNESS_MM = 11;

/** Cylinder radius of a bone: the smaller of its joints' (knuckles are the widest part of a finger). */
export function boneRadius(parent: number, child: number): number {
  return Math.min(HAND_JOINT_RADII_MM[parent]!, HAND_JOINT_RADII_MM[child]!);
}

export interface HandOccluderFitOptions {
  /**
   * Camera-frame depth (mm) the hands must lie in front of: a hand that covers the face in the image is in
   * front of it, while its prior-scaled depth can be 10 % off. A hand with a joint at or beyond this depth
   * is scaled about the camera centre (every joint along its own viewing ray, so its image is unchanged,
   * and its radii with it) until its farthest joint is at this depth. A number applies to every hand; a
   * function decides per hand (undefined: leave it).
   */
  frontOf?: number | ((hand: Readonly<HandState>, index: number) => number | undefined);
}

export interface HandOccluderOptions {
  /** Hand slots built (default 2). */
  maxHands?: number;
}

/**
 * The joints (camera frame, mm) scaled about the camera centre so that none is farther than `frontOf`, and
 * the factor used (1 when they already are, or when `frontOf` is not a positive depth).
 */
export function pushInFront(joints: readonly Vec3[], frontOf: number | undefined): { joints: Vec3[]; factor: number } {
  let far = -Infinity;
  for (const j of joints) if (j.z > far) far = j.z;
  const factor = frontOf !== undefined && frontOf > 0 && far > frontOf ? frontOf / far : 1;
  return { joints: factor === 1 ? joints.slice() : joints.map((j) => ({ x: j.x * factor, y: j.y * factor, z: j.z * factor })), factor };
}

/**
 * How far a fingertip's sphere is pulled back from the tip landmark (MediaPipe's tip is the finger's end),
 * in tip radii: the sphere then reaches half a radius (3-4 mm) beyond the landmark, so the landmark lies
 * inside the occluder's image whichever way the finger points, and no more than that beyond the finger.
 */
export const TIP_PULL_BACK = 0.5;

/** Where a tip's sphere sits: pulled back from the tip landmark by TIP_PULL_BACK radii, at most half the bone. */
function tipCentre(tip: Vec3, parent: Vec3, radius: number, out: Vec3): Vec3 {
  const dx = parent.x - tip.x, dy = parent.y - tip.y, dz = parent.z - tip.z;
  const len = Math.hypot(dx, dy, dz);
  const back = len > 1e-9 ? Math.min(TIP_PULL_BACK * radius, len / 2) / len : 0;
  out.x = tip.x + dx * back; out.y = tip.y + dy * back; out.z = tip.z + dz * back;
  return out;
}

const TIP_PARENT = new Map<number, number>(HAND_BONES.filter(([, c]) => HAND_TIPS.includes(c)).map(([p, c]) => [c, p]));

export class HandOccluder {
  /** Named `tryon-hand-occluder`; children `tryon-hand-joints`, `tryon-hand-bones` and `tryon-hand-palm-<slot>`. */
  readonly group = new Group();
  readonly maxHands: number;
  /** Instanced unit spheres: slot s's joint i is instance s * 21 + i. */
  readonly joints: InstancedMesh;
  /** Instanced unit cylinders along +y from 0 to 1: slot s's bone b (HAND_BONES order) is s * 21 + b. */
  readonly bones: InstancedMesh;
  readonly palms: Mesh[] = [];
  private readonly matrix = new Matrix4();
  private readonly position = new Vector3();
  private readonly direction = new Vector3();
  private readonly quaternion = new Quaternion();
  private readonly scale = new Vector3();
  private readonly up = new Vector3(0, 1, 0);
  private readonly scene: Vec3[] = Array.from({ length: 21 }, () => ({ x: 0, y: 0, z: 0 }));
  private readonly centre: Vec3 = { x: 0, y: 0, z: 0 };

  constructor(options: HandOccluderOptions = {}) {
    this.maxHands = options.maxHands ?? 2;
    this.group.name = 'tryon-hand-occluder';
    this.group.visible = false;
    const material = createOccluderMaterial();
    this.joints = new InstancedMesh(new SphereGeometry(1, 12, 8), material, 21 * this.maxHands);
    this.joints.name = 'tryon-hand-joints';
    const cylinder = new CylinderGeometry(1, 1, 1, 12, 1, true);
    cylinder.translate(0, 0.5, 0);
    this.bones = new InstancedMesh(cylinder, material, HAND_BONES.length * this.maxHands);
    this.bones.name = 'tryon-hand-bones';
    for (const m of [this.joints, this.bones]) {
      m.renderOrder = -1;
      // The instances move every frame: a cached bounding sphere would cull them wrongly.
      m.frustumCulled = false;
      m.count = 0;
      this.group.add(m);
    }
    // Palm slab: 6 outline points and their centre, on both faces; fans on the faces, quads round the rim.
    const n = HAND_PALM.length;
    const index: number[] = [];
    for (let i = 0; i < n; i++) {
      const a = i, b = (i + 1) % n;
      index.push(n, a, b); // top fan around vertex n (centre)
      index.push(2 * n + 1, n + 1 + b, n + 1 + a); // bottom fan around vertex 2n + 1
      index.push(a, n + 1 + a, n + 1 + b, a, n + 1 + b, b); // rim
    }
    for (let s = 0; s < this.maxHands; s++) {
      const geometry = new BufferGeometry();
      geometry.setAttribute('position', new BufferAttribute(new Float32Array((2 * n + 2) * 3), 3));
      geometry.setIndex(index);
      const palm = new Mesh(geometry, material);
      palm.name = `tryon-hand-palm-${s}`;
      palm.renderOrder = -1;
      palm.frustumCulled = false;
      palm.visible = false;
      this.palms.push(palm);
      this.group.add(palm);
    }
  }

  /**
   * Places the occluder on the tracked hands (their `joints`, camera frame, mm). Hands without joints are
   * skipped; slots beyond the hands are hidden, as is the whole group without a hand. Returns the joints
   * used per placed hand (after `frontOf`), in the order placed: what the occluder stands on.
   */
  fit(hands: readonly Readonly<HandState>[], options: HandOccluderFitOptions = {}): Vec3[][] {
    const placed: Vec3[][] = [];
    for (let h = 0; h < hands.length && placed.length < this.maxHands; h++) {
      const hand = hands[h]!;
      if (!hand.joints || hand.joints.length < 21) continue;
      const limit = typeof options.frontOf === 'function' ? options.frontOf(hand, h) : options.frontOf;
      const { joints, factor } = pushInFront(hand.joints, limit);
      this.place(placed.length, joints, (hand.scale?.factor ?? 1) * factor);
      placed.push(joints);
    }
    const used = placed.length;
    this.joints.count = used * 21;
    this.bones.count = used * HAND_BONES.length;
    this.joints.instanceMatrix.needsUpdate = true;
    this.bones.instanceMatrix.needsUpdate = true;
    this.palms.forEach((p, s) => (p.visible = s < used));
    this.group.visible = used > 0;
    return placed;
  }

  /** Writes slot `slot`'s instances and palm from camera-frame joints and a radius scale. */
  private place(slot: number, joints: readonly Vec3[], radiusScale: number): void {
    const scene = this.scene;
    for (let i = 0; i < 21; i++) {
      scene[i]!.x = joints[i]!.x; scene[i]!.y = -joints[i]!.y; scene[i]!.z = -joints[i]!.z;
    }
    const tip = this.centre;
    for (let i = 0; i < 21; i++) {
      const r = HAND_JOINT_RADII_MM[i]! * radiusScale;
      const parent = TIP_PARENT.get(i);
      const c = parent === undefined ? scene[i]! : tipCentre(scene[i]!, scene[parent]!, r, tip);
      this.matrix.compose(this.position.set(c.x, c.y, c.z), this.quaternion.identity(), this.scale.set(r, r, r));
      this.joints.setMatrixAt(slot * 21 + i, this.matrix);
    }
    HAND_BONES.forEach(([a, b], k) => {
      const pa = scene[a]!;
      const r = boneRadius(a, b) * radiusScale;
      // A bone to a tip ends at the tip's sphere centre; its sphere reaches past the tip landmark.
      const pb = TIP_PARENT.has(b) ? tipCentre(scene[b]!, pa, HAND_JOINT_RADII_MM[b]! * radiusScale, tip) : scene[b]!;
      this.direction.set(pb.x - pa.x, pb.y - pa.y, pb.z - pa.z);
      const len = this.direction.length();
      if (len > 1e-9) this.quaternion.setFromUnitVectors(this.up, this.direction.divideScalar(len));
      else this.quaternion.identity();
      this.matrix.compose(this.position.set(pa.x, pa.y, pa.z), this.quaternion, this.scale.set(r, Math.max(len, 1e-6), r));
      this.bones.setMatrixAt(slot * HAND_BONES.length + k, this.matrix);
    });
    this.placePalm(slot, radiusScale);
  }

  private placePalm(slot: number, radiusScale: number): void {
    const scene = this.scene;
    const n = HAND_PALM.length;
    // Newell's normal of the outline and its centre.
    let nx = 0, ny = 0, nz = 0, cx = 0, cy = 0, cz = 0;
    for (let i = 0; i < n; i++) {
      const p = scene[HAND_PALM[i]!]!, q = scene[HAND_PALM[(i + 1) % n]!]!;
      nx += (p.y - q.y) * (p.z + q.z);
      ny += (p.z - q.z) * (p.x + q.x);
      nz += (p.x - q.x) * (p.y + q.y);
      cx += p.x; cy += p.y; cz += p.z;
    }
    const len = Math.hypot(nx, ny, nz) || 1;
    const h = HAND_PALM_HALF_THICKNESS_MM * radiusScale;
    nx = (nx / len) * h; ny = (ny / len) * h; nz = (nz / len) * h;
    cx /= n; cy /= n; cz /= n;
    const attr = this.palms[slot]!.geometry.getAttribute('position') as BufferAttribute;
    const a = attr.array as Float32Array;
    const put = (v: number, x: number, y: number, z: number) => { a[v * 3] = x; a[v * 3 + 1] = y; a[v * 3 + 2] = z; };
    for (let i = 0; i < n; i++) {
      const p = scene[HAND_PALM[i]!]!;
      put(i, p.x + nx, p.y + ny, p.z + nz);
      put(n + 1 + i, p.x - nx, p.y - ny, p.z - nz);
    }
    put(n, cx + nx, cy + ny, cz + nz);
    put(2 * n + 1, cx - nx, cy - ny, cz - nz);
    attr.needsUpdate = true;
  }

  dispose(): void {
    this.joints.geometry.dispose();
    this.bones.geometry.dispose();
    for (const p of this.palms) p.geometry.dispose();
    (this.joints.material as { dispose(): void }).dispose();
  }
}
