/**
 * The physics world an item gets from its host (`host.physics()`): rigid bodies and spring constraints,
 * stepped at a fixed rate. The interface is engine-neutral; the implementation (ammo.js, loaded lazily by
 * dynamic import only when an item asks for physics) lives beside it. Units at this interface: millimetres,
 * kilograms, seconds, the scene's frame (three.js camera frame: y up, -z forward).
 */
import type { Vec3 } from '../math/types.js';

export type BodyShape =
  | { kind: 'sphere'; radius: number }
  | { kind: 'box'; halfExtents: Vec3 }
  /** A capsule along its local y axis: `radius`, and `height` between the two hemisphere centres. */
  | { kind: 'capsule'; radius: number; height: number };

/**
 * `dynamic`: moved by the simulation. `kinematic`: moved by the item (`setTransform` each step), pushes
 * dynamic bodies and carries constraints (the body that follows the ear lobe).
 */
export type BodyKind = 'dynamic' | 'kinematic';

export interface RigidBodyOptions {
  shape: BodyShape;
  kind: BodyKind;
  /** kg; ignored for kinematic bodies. */
  mass?: number;
  position: Vec3;
  /** Unit quaternion [x, y, z, w]. */
  quaternion?: readonly [number, number, number, number];
  linearDamping?: number;
  angularDamping?: number;
  restitution?: number;
  friction?: number;
}

export interface RigidBody {
  /** The body's current transform (interpolated to the last step). */
  position(out?: Vec3): Vec3;
  quaternion(): [number, number, number, number];
  /** Places a kinematic body (or teleports a dynamic one, zeroing its velocity). */
  setTransform(position: Vec3, quaternion?: readonly [number, number, number, number]): void;
}

/** Per-axis limits and springs of a 6-DOF constraint; lower > upper leaves an axis free. */
export interface SpringConstraintOptions {
  bodyA: RigidBody;
  bodyB: RigidBody;
  /** The joint's frame in each body's local frame (mm). */
  pivotA: Vec3;
  pivotB: Vec3;
  linearLower?: Vec3;
  linearUpper?: Vec3;
  /** Radians. */
  angularLower?: Vec3;
  angularUpper?: Vec3;
  /** Per axis, linear x y z then angular x y z; 0 or absent disables the spring on that axis. */
  stiffness?: readonly number[];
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
  addConstraint(options: SpringConstraintOptions): Constraint;
  /** Removes and frees a body (and the constraints on it) or a constraint. */
  remove(thing: RigidBody | Constraint): void;
  /** Advances the simulation by `dt` seconds (the host's fixed step). */
  step(dt: number): void;
  /** Frees everything the world allocated in the engine. */
  dispose(): void;
}
