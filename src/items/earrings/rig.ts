/**
 * An earring rig in a physics world: the spec's bones, bodies and constraints laid out for one ear and one
 * size (scaled, mirrored for the right ear), built at the lobe's pose, stepped with the lobe's pose
 * interpolated over the step, and read back as bone poses for the meshes. Frames: the earring frame is the
 * head's (x to the subject's left, y up, z out of the face) placed at the piercing; the world is the scene
 * frame (mm, y up). Bones have rest positions only: at rest every bone's frame is the earring frame.
 */
import { Matrix4, Quaternion, Vector3 } from 'three';
import type { PhysicsWorld, RigidBody, SpringConstraintOptions, Vec3 } from '../../plugin.js';
import { boneOrigins, type AxisLimit, type EarSide, type EarringRig, type RigBodyKind, type RigShape } from './spec.js';

export interface LaidOutBody {
  name: string;
  bone: number;
  kind: RigBodyKind;
  shape: RigShape;
  /** Centre at rest, earring frame (mm). */
  centre: Vec3;
  /** Centre from the bone origin, bone frame (mm). */
  offset: Vec3;
  mass: number;
  linearDamping: number;
  angularDamping: number;
  restitution: number;
  friction: number;
}

export interface LaidOutConstraint {
  bodyA: number;
  bodyB: number;
  pivot: Vec3;
  linearLower: Vec3; linearUpper: Vec3;
  angularLower: Vec3; angularUpper: Vec3;
  stiffness: number[];
  damping: number[];
}

/** A rig for one ear and one size: everything in the earring frame, mm, kg, radians. */
export interface RigLayout {
  side: EarSide;
  bones: { name: string; parent: number; rest: Vec3; origin: Vec3 }[];
  /** Bones ordered parents first. */
  order: number[];
  bodies: LaidOutBody[];
  /** Index of the body on each bone, or -1. */
  bodyOfBone: number[];
  constraints: LaidOutConstraint[];
  pendantBone: number;
  /** Largest distance of a bone origin or body centre from the piercing, mm (for the runaway check). */
  extent: number;
}

const scaleV = (v: Vec3, k: number, mirror: boolean): Vec3 => ({ x: (mirror ? -v.x : v.x) * k, y: v.y * k, z: v.z * k });

function shapeScaled(s: RigShape, k: number): RigShape {
  if (s.kind === 'sphere') return { kind: 'sphere', radius: s.radius * k };
  if (s.kind === 'capsule') return { kind: 'capsule', radius: s.radius * k, height: s.height * k };
  return { kind: 'box', halfExtents: { x: s.halfExtents.x * k, y: s.halfExtents.y * k, z: s.halfExtents.z * k } };
}

/** Free / locked / limited axis as the world's lower-upper pair (lower > upper: free). */
function pair(a: AxisLimit, k: number): [number, number] {
  if (a === 'locked') return [0, 0];
  if (a === 'free') return [1, -1];
  return [a[0] * k, a[1] * k];
}

/**
 * Lays a rig out for an ear and a size: lengths times `k` (masses times k^3); the right ear's rig is the
 * mirror image in the head's x (positions' x negated; linear x limits and angular y, z limits reflected).
 */
export function layoutRig(rig: EarringRig, side: EarSide, k: number, mirror: boolean): RigLayout {
  const origins = boneOrigins(rig.bones);
  const bones = rig.bones.map((b, i) => ({ name: b.name, parent: b.parent, rest: scaleV(b.rest, k, mirror), origin: scaleV(origins[i]!, k, mirror) }));
  const depth = (i: number): number => (bones[i]!.parent < 0 ? 0 : 1 + depth(bones[i]!.parent));
  const order = bones.map((_, i) => i).sort((a, b) => depth(a) - depth(b));
  const k3 = k * k * k;
  const bodies: LaidOutBody[] = rig.bodies.map((b) => {
    const offset = scaleV(b.offset, k, mirror);
    const o = bones[b.bone]!.origin;
    return {
      name: b.name, bone: b.bone, kind: b.kind, shape: shapeScaled(b.shape, k), offset,
      centre: { x: o.x + offset.x, y: o.y + offset.y, z: o.z + offset.z },
      mass: b.mass * k3, linearDamping: b.linearDamping, angularDamping: b.angularDamping, restitution: b.restitution, friction: b.friction,
    };
  });
  const bodyOfBone = bones.map(() => -1);
  bodies.forEach((b, i) => (bodyOfBone[b.bone] = i));
  const constraints = rig.constraints.map((c): LaidOutConstraint => {
    const lin = c.linear.map((a) => pair(a, k));
    const ang = c.angular.map((a) => pair(a, 1));
    // Reflection in x: x translations and the rotations about y and z change sign.
    const reflect = (p: [number, number]): [number, number] => (p[0] > p[1] ? p : [-p[1], -p[0]]);
    if (mirror) {
      lin[0] = reflect(lin[0]!);
      ang[1] = reflect(ang[1]!);
      ang[2] = reflect(ang[2]!);
    }
    return {
      bodyA: c.bodyA, bodyB: c.bodyB, pivot: scaleV(c.pivot, k, mirror),
      linearLower: { x: lin[0]![0], y: lin[1]![0], z: lin[2]![0] }, linearUpper: { x: lin[0]![1], y: lin[1]![1], z: lin[2]![1] },
      angularLower: { x: ang[0]![0], y: ang[1]![0], z: ang[2]![0] }, angularUpper: { x: ang[0]![1], y: ang[1]![1], z: ang[2]![1] },
      stiffness: [...c.stiffness], damping: [...c.damping],
    };
  });
  let extent = 0;
  for (const b of bones) extent = Math.max(extent, Math.hypot(b.origin.x, b.origin.y, b.origin.z));
  for (const b of bodies) extent = Math.max(extent, Math.hypot(b.centre.x, b.centre.y, b.centre.z));
  return { side, bones, order, bodies, bodyOfBone, constraints, pendantBone: rig.pendantBone, extent };
}

const tmpV = new Vector3();
const tmpQ = new Quaternion();
const tmpM = new Matrix4();

/** Why a rig was reset: a body's pose went NaN, or a body ran away from the ear lobe. */
export type RigFault = 'nan' | 'runaway';

/** A laid-out rig simulated in a world; the bone poses (scene frame) after each step. */
export class RigSimulation {
  /** Each bone's pose in the scene frame after the last step (or the rest pose at the lobe). */
  readonly bonePoses: Matrix4[];
  private bodies: (RigidBody | null)[] = [];
  private readonly lobe = new Matrix4();

  constructor(private readonly world: PhysicsWorld, readonly layout: RigLayout, lobe: Matrix4) {
    this.bonePoses = layout.bones.map(() => new Matrix4());
    this.build(lobe);
  }

  /** Whether any body is simulated (a rig of bone bodies only moves rigidly with the lobe). */
  get simulated(): boolean {
    return this.layout.bodies.some((b) => b.kind !== 'bone');
  }

  private build(lobe: Matrix4): void {
    this.lobe.copy(lobe);
    const q = new Quaternion().setFromRotationMatrix(lobe);
    const quat = [q.x, q.y, q.z, q.w] as const;
    this.bodies = this.layout.bodies.map((b) => {
      const p = tmpV.set(b.centre.x, b.centre.y, b.centre.z).applyMatrix4(lobe);
      return this.world.addBody({
        kind: b.kind === 'bone' ? 'kinematic' : 'dynamic',
        shape: b.shape,
        mass: b.kind === 'bone' ? undefined : b.mass,
        position: { x: p.x, y: p.y, z: p.z },
        quaternion: quat,
        linearDamping: b.linearDamping, angularDamping: b.angularDamping, restitution: b.restitution, friction: b.friction,
      });
    });
    for (const c of this.layout.constraints) {
      const a = this.layout.bodies[c.bodyA]!, b = this.layout.bodies[c.bodyB]!;
      const options: SpringConstraintOptions = {
        bodyA: this.bodies[c.bodyA]!, bodyB: this.bodies[c.bodyB]!,
        pivotA: { x: c.pivot.x - a.centre.x, y: c.pivot.y - a.centre.y, z: c.pivot.z - a.centre.z },
        pivotB: { x: c.pivot.x - b.centre.x, y: c.pivot.y - b.centre.y, z: c.pivot.z - b.centre.z },
        linearLower: c.linearLower, linearUpper: c.linearUpper, angularLower: c.angularLower, angularUpper: c.angularUpper,
        stiffness: c.stiffness, damping: c.damping,
      };
      this.world.addConstraint(options);
    }
    this.restPoses(lobe);
  }

  /** Bone poses of the rest pose at `lobe` (every bone frame = the lobe's, at its rest origin). */
  restPoses(lobe: Matrix4): void {
    this.layout.bones.forEach((b, i) => {
      this.bonePoses[i]!.copy(lobe).multiply(tmpM.makeTranslation(b.origin.x, b.origin.y, b.origin.z));
    });
  }

  /** Frees the rig's bodies and constraints (the world frees a body's constraints with it). */
  destroy(): void {
    for (const b of this.bodies) if (b) this.world.remove(b);
    this.bodies = [];
  }

  /** Rebuilds the rig in its rest pose at `lobe` (after a fault, or when tracking is found again). */
  reset(lobe: Matrix4): void {
    this.destroy();
    this.build(lobe);
  }

  /** Sets the bone-following bodies to their poses under `lobe`, the lobe's pose at the end of the coming step. */
  drive(lobe: Matrix4): void {
    this.lobe.copy(lobe);
    tmpQ.setFromRotationMatrix(lobe);
    const quat = [tmpQ.x, tmpQ.y, tmpQ.z, tmpQ.w] as const;
    this.layout.bodies.forEach((b, i) => {
      if (b.kind !== 'bone') return;
      const p = tmpV.set(b.centre.x, b.centre.y, b.centre.z).applyMatrix4(lobe);
      this.bodies[i]!.setTransform({ x: p.x, y: p.y, z: p.z }, quat);
    });
  }

  /**
   * Reads the bodies back into bone poses (after `world.step`). Returns a fault when a body's pose is not
   * finite or a body is farther from the lobe than four times the rig's extent plus 30 mm.
   */
  read(): RigFault | null {
    const L = this.layout;
    const limit = 4 * L.extent + 30;
    const lobePos = new Vector3().setFromMatrixPosition(this.lobe);
    const scratch = { x: 0, y: 0, z: 0 };
    for (const i of L.order) {
      const bone = L.bones[i]!;
      const out = this.bonePoses[i]!;
      const parent = bone.parent >= 0 ? this.bonePoses[bone.parent]! : this.lobe;
      const bi = L.bodyOfBone[i]!;
      const body = bi >= 0 ? L.bodies[bi]! : null;
      if (!body || body.kind === 'bone') {
        out.copy(parent).multiply(tmpM.makeTranslation(bone.rest.x, bone.rest.y, bone.rest.z));
        continue;
      }
      const rb = this.bodies[bi]!;
      const p = rb.position(scratch);
      const q = rb.quaternion();
      if (![p.x, p.y, p.z, q[0], q[1], q[2], q[3]].every(Number.isFinite)) return 'nan';
      if (Math.hypot(p.x - lobePos.x, p.y - lobePos.y, p.z - lobePos.z) > limit) return 'runaway';
      tmpQ.set(q[0], q[1], q[2], q[3]);
      if (body.kind === 'physics') {
        // The bone origin is the body's centre less its offset, turned with the body.
        const o = tmpV.set(body.offset.x, body.offset.y, body.offset.z).applyQuaternion(tmpQ);
        out.makeRotationFromQuaternion(tmpQ).setPosition(p.x - o.x, p.y - o.y, p.z - o.z);
      } else {
        // physics-aligned: the simulated rotation at the bone chain's position.
        const o = tmpV.set(bone.rest.x, bone.rest.y, bone.rest.z).applyMatrix4(parent);
        out.makeRotationFromQuaternion(tmpQ).setPosition(o.x, o.y, o.z);
      }
    }
    return null;
  }
}
