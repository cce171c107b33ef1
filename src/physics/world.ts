/**
 * The physics world an item gets from its host (`host.physics()`): rigid bodies and spring constraints,
 * stepped at a fixed rate. The interface is engine-neutral; the implementation (ammo.js, loaded lazily by
 * dynamic import only when an item asks for physics) lives beside it (ammo-world.ts, load.ts).
 *
 * Units at this interface: millimetres, kilograms, seconds, radians, in the scene's frame (three.js camera
 * frame: y up, -z forward). Forces are in newtons where they appear (spring rates: N/mm, N mm/rad). The
 * engine may simulate in other units internally (the ammo.js world uses centimetres); nothing here shows it.
 */
import type { Vec3 } from '../math/types.js';

/** A unit quaternion [x, y, z, w]. */
export type Quaternion = readonly [number, number, number, number];

export type BodyShape =
  | { kind: 'sphere'; radius: number }
  | { kind: 'box'; halfExtents: Vec3 }
  /** A capsule along its local y axis: `radius`, and `height` between the two hemisphere centres. */
  | { kind: 'capsule'; radius: number; height: number };

/**
 * `dynamic`: moved by the simulation. `kinematic`: moved by the item (`setTransform` before each step; the
 * world moves it there smoothly over the step's sub-steps), pushes dynamic bodies and carries constraints
 * (the body that follows the ear lobe).
 */
export type BodyKind = 'dynamic' | 'kinematic';

export interface RigidBodyOptions {
  shape: BodyShape;
  kind: BodyKind;
  /** kg, > 0; required for dynamic bodies, ignored for kinematic ones. */
  mass?: number;
  position: Vec3;
  /** Unit quaternion [x, y, z, w] (default identity). */
  quaternion?: Quaternion;
  /** Fraction of the linear / angular velocity lost per second, 0-1 (default 0). */
  linearDamping?: number;
  angularDamping?: number;
  /** 0-1 (default 0). */
  restitution?: number;
  /** Coulomb friction coefficient (default 0.5). */
  friction?: number;
}

export interface RigidBody {
  readonly kind: BodyKind;
  /** The body's position (mm) after the last step; a kinematic body's is the one last set. */
  position(out?: Vec3): Vec3;
  /** The body's orientation after the last step (a kinematic body's: the one last set). */
  quaternion(): [number, number, number, number];
  /**
   * Places a kinematic body: the next `step` moves it there from where it was, interpolating over the
   * step's sub-steps (so the constraints and contacts see a smooth motion and its velocity). On a dynamic
   * body: teleports it, zeroing its velocity.
   */
  setTransform(position: Vec3, quaternion?: Quaternion): void;
}

/**
 * A 6-DOF joint between two bodies with per-axis limits and springs. Axes: x y z of the joint frame, which
 * is placed in each body by `pivotA` / `pivotB` (and `rotationA` / `rotationB`). Per axis, lower == upper
 * locks it (the default: 0, 0), lower < upper limits it, lower > upper leaves it free. Angular axes are
 * Euler angles x, y, z of B's frame relative to A's; y must stay within +-90 degrees (limit it there).
 */
export interface SpringConstraintOptions {
  bodyA: RigidBody;
  bodyB: RigidBody;
  /** The joint's origin in each body's local frame (mm). */
  pivotA: Vec3;
  pivotB: Vec3;
  /** The joint frame's orientation in each body's local frame (default identity). */
  rotationA?: Quaternion;
  rotationB?: Quaternion;
  /** mm. */
  linearLower?: Vec3;
  linearUpper?: Vec3;
  /** Radians. */
  angularLower?: Vec3;
  angularUpper?: Vec3;
  /**
   * Spring rates per axis, linear x y z (N/mm) then angular x y z (N mm/rad); 0 or absent: no spring on
   * that axis. A spring pulls towards the pose the joint has when it is added.
   */
  stiffness?: readonly number[];
  /**
   * Viscous dampers per axis on the joint's relative motion, linear x y z (N s/mm) then angular x y z
   * (N mm s/rad); 0 or absent: none. For a damping ratio zeta on a spring k (these units): linear
   * c = 2 zeta sqrt(k m / 1000) with m in kg; angular c = 2 zeta sqrt(k I / 1000) with I, the inertia about
   * the axis, in kg mm^2.
   */
  damping?: readonly number[];
}

export interface Constraint {
  readonly bodyA: RigidBody;
  readonly bodyB: RigidBody;
}

export interface PhysicsWorld {
  /** Gravity in mm/s^2 in the scene frame (default 9810 mm/s^2 along -y). */
  setGravity(g: Vec3): void;
  addBody(options: RigidBodyOptions): RigidBody;
  /** Adds a joint; the two bodies it joins no longer collide with each other. */
  addConstraint(options: SpringConstraintOptions): Constraint;
  /** Removes and frees a body (and the constraints on it) or a constraint. */
  remove(thing: RigidBody | Constraint): void;
  /** Advances the simulation by `dt` seconds (the host's fixed step), in the engine's own sub-steps. */
  step(dt: number): void;
  /** Frees everything the world allocated in the engine; the world is unusable afterwards. */
  dispose(): void;
}
