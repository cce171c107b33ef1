/**
 * PhysicsWorld on ammo.js (Bullet compiled to wasm). Loaded lazily with the engine (see load.ts); nothing
 * imports this module statically.
 *
 * ammo.js pitfalls handled here:
 * - Every `new Ammo.X` lives in the wasm heap until `Ammo.destroy`: each object this world creates goes
 *   through `track()` and is freed in `remove()` / `dispose()` (`stats()` counts them); construction infos
 *   and other temporaries are freed at once; the per-step code reuses scratch btTransform / btVector3 /
 *   btQuaternion objects and allocates nothing in the heap.
 * - Bullet loses precision below about 0.1 units (collision margins are 0.04 units), so the engine runs in
 *   centimetres: the interface's millimetres are scaled by 0.1 on the way in and by 10 on the way out.
 * - Fixed internal step: `step(dt)` runs ceil(dt / internalStep) equal sub-steps (each one
 *   `stepSimulation(h, 0)`: exactly one Bullet step of h). The sub-stepping is done here rather than by
 *   `stepSimulation(dt, maxSubSteps, fixedTimeStep)` because Bullet's own sub-steps set a kinematic body to
 *   its new pose at the first sub-step (a jerk the joints feel) and keep a float32 time accumulator that
 *   can run one sub-step fewer or more per frame; here kinematic bodies move along their path sub-step by
 *   sub-step, and the number of sub-steps per dt is exact.
 * - Light bodies on long levers: a 5 g bead 40 mm below its hook has an inertia about its centre ~1000 times
 *   smaller than m d^2, and Bullet's sequential-impulse solver (Gauss-Seidel over the joint's rows) hardly
 *   converges on such a joint: it stretches by mm, swings 25 % slow and loses most of its energy in seconds.
 *   A joint therefore raises each dynamic body's inertia to at least `minInertiaRatio` x m d^2 (d: the
 *   distance from the body's centre to the joint's pivot; default 0.01, which lengthens a pendulum's period
 *   by at most 0.5 %), and the defaults are 30 solver iterations and 1/480 s sub-steps (measured in
 *   docs/physics.md: period within 0.1 % of the physical pendulum's, stretch 0.04 mm, 99 % of the
 *   amplitude left after 4 s).
 * - Springs and dampers: Bullet's btGeneric6DofSpringConstraint spring is a motor whose "damping" factor is
 *   not a viscous damping (it brakes the joint up to the spring force, and what a factor does depends on the
 *   units, the sub-step and the solver iterations). The spring is used undamped (factor 1e6: a Hooke spring,
 *   period within 0.2 % of 2 pi sqrt(m / k) here), and the joint's `damping` is a viscous damper applied by
 *   this world before each sub-step: an impulse -c v h on the joint's relative velocity along each of its
 *   axes (linear: at the pivots; angular: about frame A's axes), limited so it never reverses the motion.
 * - Kinematic bodies: CF_KINEMATIC_OBJECT and DISABLE_DEACTIVATION, moved through their motion state
 *   before each sub-step (Bullet derives their velocity from it). Dynamic bodies: DISABLE_DEACTIVATION too,
 *   so an earring at rest does not fall asleep and ignore the head when it moves again.
 */
import type AmmoModule from 'ammojs-typed/wasm';
import { TryOnError } from '../core/errors.js';
import type { Vec3 } from '../math/types.js';
import type {
  BodyKind, BodyShape, Constraint, PhysicsWorld, Quaternion, RigidBody, RigidBodyOptions, SpringConstraintOptions,
} from './world.js';

/** The ammo.js API object (what the factory resolves to). */
export type AmmoApi = typeof AmmoModule;

/** Engine units (cm) per interface unit (mm). */
const UNITS_PER_MM = 0.1;
const MM_PER_UNIT = 10;
/** Spring rates: N/mm = 1000 kg/s^2 (the same in every length unit); N mm/rad = 1e-3 kg m^2/s^2 = 10 kg cm^2/s^2. */
const LINEAR_RATE_TO_ENGINE = 1000;
const ANGULAR_RATE_TO_ENGINE = 10;
/** Dampers: N s/mm = 1000 kg/s; N mm s/rad = 10 kg cm^2/s (the same factors). */
const LINEAR_DAMPING_TO_ENGINE = 1000;
const ANGULAR_DAMPING_TO_ENGINE = 10;
/** Bullet's spring "damping" factor that leaves its motor spring undamped (see above). */
const UNDAMPED_SPRING = 1e6;

// Bullet's flags (btCollisionObject.h): not exported by ammo.js as constants.
const CF_KINEMATIC_OBJECT = 2;
const DISABLE_DEACTIVATION = 4;

export interface AmmoWorldOptions {
  /** mm/s^2 (default 0, -9810, 0). */
  gravity?: Vec3;
  /** The engine's internal step, seconds (default 1/480: eight sub-steps per 1/60 s host step). */
  internalStepSeconds?: number;
  /** Most sub-steps per `step(dt)` (default 20); beyond it the sub-steps get longer. */
  maxSubSteps?: number;
  /** Constraint solver iterations per sub-step (default 30; Bullet's own default is 10). */
  solverIterations?: number;
  /**
   * A joint raises each dynamic body's inertia about its centre to at least this x m d^2, d the distance
   * from the body's centre to the joint's pivot (default 0.01; 0 keeps the shapes' inertia). See above.
   */
  minInertiaRatio?: number;
}

/** Engine objects this world created and freed (`Ammo.destroy`). */
export interface AmmoWorldStats {
  created: number;
  destroyed: number;
  /** created - destroyed: what the world still holds. */
  live: number;
  bodies: number;
  constraints: number;
}

const invalid = (message: string): TryOnError => new TryOnError('invalid-argument', `Physics: ${message}`);
const finite = (v: Vec3 | undefined, name: string): Vec3 => {
  if (!v || !Number.isFinite(v.x) || !Number.isFinite(v.y) || !Number.isFinite(v.z)) {
    throw invalid(`${name} must be a finite {x, y, z} (got ${JSON.stringify(v)})`);
  }
  return v;
};
const positive = (value: number | undefined, name: string): number => {
  if (typeof value !== 'number' || !(value > 0) || !Number.isFinite(value)) throw invalid(`${name} must be a number > 0 (got ${value})`);
  return value;
};
function unitQuaternion(q: Quaternion | undefined, name: string): [number, number, number, number] {
  if (!q) return [0, 0, 0, 1];
  const n = Math.hypot(q[0], q[1], q[2], q[3]);
  if (!(n > 1e-9) || !Number.isFinite(n)) throw invalid(`${name} must be a non-zero quaternion [x, y, z, w] (got ${JSON.stringify(q)})`);
  return [q[0] / n, q[1] / n, q[2] / n, q[3] / n];
}

class AmmoBody implements RigidBody {
  readonly constraints = new Set<AmmoConstraint>();
  removed = false;
  /** kg, and the inertia about the centre (engine units, kg cm^2; after the floor), for the floor and the dampers. */
  mass = 0;
  readonly inertia = { x: 0, y: 0, z: 0 };
  /** The longest lever (engine units) from the centre to a joint pivot so far. */
  lever = 0;
  /** Kinematic: the pose at the start of the next step and the pose set for its end (mm). */
  readonly from = { x: 0, y: 0, z: 0, q: [0, 0, 0, 1] as [number, number, number, number] };
  readonly to = { x: 0, y: 0, z: 0, q: [0, 0, 0, 1] as [number, number, number, number] };

  constructor(
    private readonly world: AmmoWorld,
    readonly kind: BodyKind,
    readonly body: AmmoModule.btRigidBody,
    readonly motionState: AmmoModule.btDefaultMotionState,
    readonly shape: AmmoModule.btCollisionShape,
    position: Vec3,
    q: [number, number, number, number],
  ) {
    this.from.x = this.to.x = position.x;
    this.from.y = this.to.y = position.y;
    this.from.z = this.to.z = position.z;
    this.from.q = [...q];
    this.to.q = [...q];
  }

  position(out: Vec3 = { x: 0, y: 0, z: 0 }): Vec3 {
    this.world.check(this);
    if (this.kind === 'kinematic') {
      out.x = this.to.x;
      out.y = this.to.y;
      out.z = this.to.z;
      return out;
    }
    const o = this.body.getWorldTransform().getOrigin();
    out.x = o.x() * MM_PER_UNIT;
    out.y = o.y() * MM_PER_UNIT;
    out.z = o.z() * MM_PER_UNIT;
    return out;
  }

  quaternion(): [number, number, number, number] {
    this.world.check(this);
    if (this.kind === 'kinematic') return [...this.to.q];
    const r = this.body.getWorldTransform().getRotation();
    return [r.x(), r.y(), r.z(), r.w()];
  }

  setTransform(position: Vec3, quaternion?: Quaternion): void {
    this.world.check(this);
    finite(position, 'setTransform position');
    const q = quaternion ? unitQuaternion(quaternion, 'setTransform quaternion') : null;
    if (this.kind === 'kinematic') {
      this.to.x = position.x;
      this.to.y = position.y;
      this.to.z = position.z;
      if (q) this.to.q = q;
      return;
    }
    this.world.teleport(this, position, q ?? this.quaternion());
  }
}

/** A joint's viscous damper (engine units): coefficients per axis and the joint frames. */
interface Damper {
  /** Linear x y z (kg/s) then angular x y z (kg cm^2/s). */
  c: number[];
  /** Pivots in the bodies' local frames (cm) and frame A's rotation in body A. */
  pivotA: [number, number, number];
  pivotB: [number, number, number];
  rotationA: [number, number, number, number];
}

class AmmoConstraint implements Constraint {
  removed = false;
  constructor(
    readonly bodyA: AmmoBody,
    readonly bodyB: AmmoBody,
    readonly joint: AmmoModule.btGeneric6DofSpringConstraint,
    readonly damper: Damper | null,
  ) {}
}

type V3 = [number, number, number];
type Q4 = [number, number, number, number];
/** q ⊗ r. */
const qmul = (q: readonly number[], r: readonly number[]): Q4 => [
  q[3]! * r[0]! + q[0]! * r[3]! + q[1]! * r[2]! - q[2]! * r[1]!,
  q[3]! * r[1]! - q[0]! * r[2]! + q[1]! * r[3]! + q[2]! * r[0]!,
  q[3]! * r[2]! + q[0]! * r[1]! - q[1]! * r[0]! + q[2]! * r[3]!,
  q[3]! * r[3]! - q[0]! * r[0]! - q[1]! * r[1]! - q[2]! * r[2]!,
];
/** v rotated by q. */
function qrot(q: readonly number[], v: readonly number[]): V3 {
  const [x, y, z, w] = q as Q4;
  const tx = 2 * (y * v[2]! - z * v[1]!);
  const ty = 2 * (z * v[0]! - x * v[2]!);
  const tz = 2 * (x * v[1]! - y * v[0]!);
  return [v[0]! + w * tx + (y * tz - z * ty), v[1]! + w * ty + (z * tx - x * tz), v[2]! + w * tz + (x * ty - y * tx)];
}
const cross = (a: readonly number[], b: readonly number[]): V3 => [a[1]! * b[2]! - a[2]! * b[1]!, a[2]! * b[0]! - a[0]! * b[2]!, a[0]! * b[1]! - a[1]! * b[0]!];
const dot = (a: readonly number[], b: readonly number[]): number => a[0]! * b[0]! + a[1]! * b[1]! + a[2]! * b[2]!;

export class AmmoWorld implements PhysicsWorld {
  private readonly live = new Set<object>();
  private created = 0;
  private destroyed = 0;
  private disposed = false;
  private readonly bodies = new Set<AmmoBody>();
  private readonly kinematic = new Set<AmmoBody>();
  private readonly joints = new Set<AmmoConstraint>();
  private readonly dampers = new Set<AmmoConstraint>();
  private readonly internalStep: number;
  private readonly maxSubSteps: number;
  private readonly minInertiaRatio: number;

  private readonly config: AmmoModule.btDefaultCollisionConfiguration;
  private readonly dispatcher: AmmoModule.btCollisionDispatcher;
  private readonly broadphase: AmmoModule.btDbvtBroadphase;
  private readonly solver: AmmoModule.btSequentialImpulseConstraintSolver;
  private readonly world: AmmoModule.btDiscreteDynamicsWorld;
  // Scratch objects, reused by every call (no heap allocation per step).
  private readonly t0: AmmoModule.btTransform;
  private readonly t1: AmmoModule.btTransform;
  private readonly v0: AmmoModule.btVector3;
  private readonly v1: AmmoModule.btVector3;
  private readonly q0: AmmoModule.btQuaternion;

  constructor(private readonly ammo: AmmoApi, options: AmmoWorldOptions = {}) {
    this.internalStep = options.internalStepSeconds === undefined ? 1 / 480 : positive(options.internalStepSeconds, 'internalStepSeconds');
    const ratio = options.minInertiaRatio ?? 0.01;
    if (!Number.isFinite(ratio) || ratio < 0) throw invalid(`minInertiaRatio must be a number >= 0 (got ${ratio})`);
    this.minInertiaRatio = ratio;
    this.maxSubSteps = options.maxSubSteps === undefined ? 20 : Math.max(1, Math.floor(positive(options.maxSubSteps, 'maxSubSteps')));
    const iterations = options.solverIterations === undefined ? 30 : Math.max(1, Math.round(positive(options.solverIterations, 'solverIterations')));
    const gravity = finite(options.gravity ?? { x: 0, y: -9810, z: 0 }, 'gravity');
    const A = ammo;
    this.config = this.track(new A.btDefaultCollisionConfiguration());
    this.dispatcher = this.track(new A.btCollisionDispatcher(this.config));
    this.broadphase = this.track(new A.btDbvtBroadphase());
    this.solver = this.track(new A.btSequentialImpulseConstraintSolver());
    this.world = this.track(new A.btDiscreteDynamicsWorld(this.dispatcher, this.broadphase, this.solver, this.config));
    this.t0 = this.track(new A.btTransform());
    this.t1 = this.track(new A.btTransform());
    this.v0 = this.track(new A.btVector3(0, 0, 0));
    this.v1 = this.track(new A.btVector3(0, 0, 0));
    this.q0 = this.track(new A.btQuaternion(0, 0, 0, 1));
    this.world.getSolverInfo().set_m_numIterations(iterations);
    this.setGravity(gravity);
  }

  /** Counts of the engine objects this world created and freed. */
  stats(): AmmoWorldStats {
    return { created: this.created, destroyed: this.destroyed, live: this.live.size, bodies: this.bodies.size, constraints: this.joints.size };
  }

  setGravity(g: Vec3): void {
    this.alive();
    finite(g, 'gravity');
    this.v0.setValue(g.x * UNITS_PER_MM, g.y * UNITS_PER_MM, g.z * UNITS_PER_MM);
    this.world.setGravity(this.v0);
  }

  addBody(options: RigidBodyOptions): RigidBody {
    this.alive();
    const A = this.ammo;
    const kind = options.kind;
    if (kind !== 'dynamic' && kind !== 'kinematic') throw invalid(`body kind must be 'dynamic' or 'kinematic' (got ${JSON.stringify(kind)})`);
    const position = finite(options.position, 'body position');
    const q = unitQuaternion(options.quaternion, 'body quaternion');
    const mass = kind === 'dynamic' ? positive(options.mass, 'a dynamic body\'s mass (kg)') : 0;

    const shape = this.track(this.makeShape(options.shape));
    this.setPose(this.t0, position, q);
    const motionState = this.track(new A.btDefaultMotionState(this.t0));
    this.v0.setValue(0, 0, 0);
    if (mass > 0) shape.calculateLocalInertia(mass, this.v0);
    const info = this.track(new A.btRigidBodyConstructionInfo(mass, motionState, shape, this.v0));
    info.set_m_linearDamping(options.linearDamping ?? 0);
    info.set_m_angularDamping(options.angularDamping ?? 0);
    info.set_m_friction(options.friction ?? 0.5);
    info.set_m_restitution(options.restitution ?? 0);
    const rb = this.track(new A.btRigidBody(info));
    this.free(info);
    if (kind === 'kinematic') rb.setCollisionFlags(rb.getCollisionFlags() | CF_KINEMATIC_OBJECT);
    rb.setActivationState(DISABLE_DEACTIVATION);
    this.world.addRigidBody(rb);

    const body = new AmmoBody(this, kind, rb, motionState, shape, position, q);
    if (mass > 0) {
      shape.calculateLocalInertia(mass, this.v0);
      body.mass = mass;
      body.inertia.x = this.v0.x();
      body.inertia.y = this.v0.y();
      body.inertia.z = this.v0.z();
    }
    this.bodies.add(body);
    if (kind === 'kinematic') this.kinematic.add(body);
    return body;
  }

  addConstraint(options: SpringConstraintOptions): Constraint {
    this.alive();
    const A = this.ammo;
    const a = this.own(options.bodyA, 'bodyA');
    const b = this.own(options.bodyB, 'bodyB');
    if (a === b) throw invalid('a constraint needs two different bodies');
    // Everything is checked before the engine allocates anything (a throw leaks nothing).
    const pivotA = finite(options.pivotA, 'pivotA');
    const pivotB = finite(options.pivotB, 'pivotB');
    const rotationA = unitQuaternion(options.rotationA, 'rotationA');
    const rotationB = unitQuaternion(options.rotationB, 'rotationB');
    const zero = { x: 0, y: 0, z: 0 };
    const linearLower = finite(options.linearLower ?? zero, 'linearLower');
    const linearUpper = finite(options.linearUpper ?? zero, 'linearUpper');
    const angularLower = finite(options.angularLower ?? zero, 'angularLower');
    const angularUpper = finite(options.angularUpper ?? zero, 'angularUpper');
    const k: number[] = [];
    const c: number[] = [];
    for (let i = 0; i < 6; i++) {
      const ki = options.stiffness?.[i] ?? 0;
      if (!Number.isFinite(ki) || ki < 0) throw invalid(`stiffness[${i}] must be a number >= 0 (got ${ki})`);
      k.push(ki * (i < 3 ? LINEAR_RATE_TO_ENGINE : ANGULAR_RATE_TO_ENGINE));
      const di = options.damping?.[i] ?? 0;
      if (!Number.isFinite(di) || di < 0) throw invalid(`damping[${i}] must be a number >= 0 (got ${di})`);
      c.push(di * (i < 3 ? LINEAR_DAMPING_TO_ENGINE : ANGULAR_DAMPING_TO_ENGINE));
    }

    this.setPose(this.t0, pivotA, rotationA);
    this.setPose(this.t1, pivotB, rotationB);
    const joint = this.track(new A.btGeneric6DofSpringConstraint(a.body, b.body, this.t0, this.t1, true));
    const lin = (v: Vec3) => (this.v0.setValue(v.x * UNITS_PER_MM, v.y * UNITS_PER_MM, v.z * UNITS_PER_MM), this.v0);
    const ang = (v: Vec3) => (this.v0.setValue(v.x, v.y, v.z), this.v0);
    joint.setLinearLowerLimit(lin(linearLower));
    joint.setLinearUpperLimit(lin(linearUpper));
    joint.setAngularLowerLimit(ang(angularLower));
    joint.setAngularUpperLimit(ang(angularUpper));
    for (let i = 0; i < 6; i++) {
      if (k[i] === 0) continue;
      joint.enableSpring(i, true);
      joint.setStiffness(i, k[i]!);
      joint.setDamping(i, UNDAMPED_SPRING);
    }
    const damper: Damper | null = c.some((x) => x > 0)
      ? {
          c,
          pivotA: [pivotA.x * UNITS_PER_MM, pivotA.y * UNITS_PER_MM, pivotA.z * UNITS_PER_MM],
          pivotB: [pivotB.x * UNITS_PER_MM, pivotB.y * UNITS_PER_MM, pivotB.z * UNITS_PER_MM],
          rotationA,
        }
      : null;
    this.world.addConstraint(joint, true);
    if (k.some((x) => x > 0)) joint.setEquilibriumPoint();
    this.raiseInertia(a, pivotA);
    this.raiseInertia(b, pivotB);
    const constraint = new AmmoConstraint(a, b, joint, damper);
    a.constraints.add(constraint);
    b.constraints.add(constraint);
    this.joints.add(constraint);
    if (damper) this.dampers.add(constraint);
    return constraint;
  }

  remove(thing: RigidBody | Constraint): void {
    this.alive();
    if (thing instanceof AmmoConstraint) {
      if (!this.joints.has(thing)) throw invalid('remove: that constraint is not in this world (already removed?)');
      this.removeConstraint(thing);
      return;
    }
    const body = this.own(thing as RigidBody, 'remove');
    for (const c of [...body.constraints]) this.removeConstraint(c);
    this.world.removeRigidBody(body.body);
    this.free(body.body);
    this.free(body.motionState);
    this.free(body.shape);
    body.removed = true;
    this.bodies.delete(body);
    this.kinematic.delete(body);
  }

  step(dt: number): void {
    this.alive();
    if (!(dt > 0) || !Number.isFinite(dt)) return;
    const n = Math.min(this.maxSubSteps, Math.max(1, Math.ceil(dt / this.internalStep - 1e-9)));
    const h = dt / n;
    for (let i = 1; i <= n; i++) {
      const f = i / n;
      for (const body of this.kinematic) this.moveKinematic(body, f);
      for (const c of this.dampers) this.damp(c, h);
      this.world.stepSimulation(h, 0);
    }
    for (const body of this.kinematic) {
      const { from, to } = body;
      from.x = to.x;
      from.y = to.y;
      from.z = to.z;
      from.q = [...to.q];
    }
  }

  dispose(): void {
    if (this.disposed) return;
    for (const c of [...this.joints]) this.removeConstraint(c);
    for (const b of [...this.bodies]) this.remove(b);
    this.disposed = true;
    // In reverse order of creation: the world before the solver, broadphase, dispatcher and configuration.
    for (const obj of [this.q0, this.v1, this.v0, this.t1, this.t0, this.world, this.solver, this.broadphase, this.dispatcher, this.config]) this.free(obj);
  }

  /** @internal Throws when the world is disposed or the body was removed. */
  check(body: AmmoBody): void {
    this.alive();
    if (body.removed) throw invalid('that body was removed from its world');
  }

  /** @internal Teleports a dynamic body, zeroing its velocity. */
  teleport(body: AmmoBody, position: Vec3, q: [number, number, number, number]): void {
    this.setPose(this.t0, position, q);
    body.body.setWorldTransform(this.t0);
    body.body.setInterpolationWorldTransform(this.t0);
    body.motionState.setWorldTransform(this.t0);
    this.v0.setValue(0, 0, 0);
    body.body.setLinearVelocity(this.v0);
    body.body.setAngularVelocity(this.v0);
    body.body.setInterpolationLinearVelocity(this.v0);
    body.body.setInterpolationAngularVelocity(this.v0);
    body.body.clearForces();
  }

  /** A body's centre (cm), orientation, and linear and angular velocity, read from the engine. */
  private motion(body: AmmoBody): { x: V3; q: Q4; v: V3; w: V3 } {
    const t = body.body.getWorldTransform();
    const o = t.getOrigin();
    const x: V3 = [o.x(), o.y(), o.z()];
    const r = t.getRotation();
    const q: Q4 = [r.x(), r.y(), r.z(), r.w()];
    const lv = body.body.getLinearVelocity();
    const v: V3 = [lv.x(), lv.y(), lv.z()];
    const av = body.body.getAngularVelocity();
    return { x, q, v, w: [av.x(), av.y(), av.z()] };
  }

  /** The joint's viscous damper for one sub-step of h seconds (impulses, limited so they never reverse the motion). */
  private damp(c: AmmoConstraint, h: number): void {
    const d = c.damper!;
    const a = this.motion(c.bodyA);
    const b = this.motion(c.bodyB);
    const rA = qrot(a.q, d.pivotA);
    const rB = qrot(b.q, d.pivotB);
    const wA = cross(a.w, rA);
    const wB = cross(b.w, rB);
    const rel: V3 = [b.v[0] + wB[0] - a.v[0] - wA[0], b.v[1] + wB[1] - a.v[1] - wA[1], b.v[2] + wB[2] - a.v[2] - wA[2]];
    const relW: V3 = [b.w[0] - a.w[0], b.w[1] - a.w[1], b.w[2] - a.w[2]];
    const frame = qmul(a.q, d.rotationA);
    const dynA = c.bodyA.kind === 'dynamic';
    const dynB = c.bodyB.kind === 'dynamic';
    // The most an impulse may take: the relative motion of the (reduced) mass and inertia, so a strong
    // damper stops the joint's motion within a sub-step instead of reversing it.
    const reduced = (x: number, y: number) => (dynA && dynB ? (x * y) / (x + y) : dynA ? x : y);
    const mass = reduced(c.bodyA.mass, c.bodyB.mass);
    const least = (body: AmmoBody) => Math.min(body.inertia.x, body.inertia.y, body.inertia.z);
    const inertia = reduced(least(c.bodyA), least(c.bodyB));
    const lin: V3 = [0, 0, 0];
    const ang: V3 = [0, 0, 0];
    for (let i = 0; i < 3; i++) {
      const axis = qrot(frame, [i === 0 ? 1 : 0, i === 1 ? 1 : 0, i === 2 ? 1 : 0]);
      const cl = d.c[i]!;
      if (cl > 0) {
        const j = -Math.min(cl * h, mass) * dot(rel, axis);
        lin[0] += j * axis[0];
        lin[1] += j * axis[1];
        lin[2] += j * axis[2];
      }
      const ca = d.c[i + 3]!;
      if (ca > 0) {
        const j = -Math.min(ca * h, inertia) * dot(relW, axis);
        ang[0] += j * axis[0];
        ang[1] += j * axis[1];
        ang[2] += j * axis[2];
      }
    }
    const apply = (body: AmmoBody, sign: number, r: V3) => {
      this.v0.setValue(sign * lin[0], sign * lin[1], sign * lin[2]);
      this.v1.setValue(r[0], r[1], r[2]);
      body.body.applyImpulse(this.v0, this.v1);
      this.v0.setValue(sign * ang[0], sign * ang[1], sign * ang[2]);
      body.body.applyTorqueImpulse(this.v0);
    };
    if (dynB) apply(c.bodyB, 1, rB);
    if (dynA) apply(c.bodyA, -1, rA);
  }

  /** The inertia floor for a dynamic body on a joint whose pivot sits `pivot` (mm) from its centre. */
  private raiseInertia(body: AmmoBody, pivot: Vec3): void {
    if (body.kind !== 'dynamic' || this.minInertiaRatio === 0) return;
    const lever = Math.hypot(pivot.x, pivot.y, pivot.z) * UNITS_PER_MM;
    if (lever <= body.lever) return;
    body.lever = lever;
    const floor = this.minInertiaRatio * body.mass * lever * lever;
    const { x, y, z } = body.inertia;
    if (x >= floor && y >= floor && z >= floor) return;
    body.inertia.x = Math.max(x, floor);
    body.inertia.y = Math.max(y, floor);
    body.inertia.z = Math.max(z, floor);
    this.v0.setValue(body.inertia.x, body.inertia.y, body.inertia.z);
    body.body.setMassProps(body.mass, this.v0);
    body.body.updateInertiaTensor();
  }

  private moveKinematic(body: AmmoBody, f: number): void {
    const { from, to } = body;
    const x = from.x + (to.x - from.x) * f;
    const y = from.y + (to.y - from.y) * f;
    const z = from.z + (to.z - from.z) * f;
    // nlerp along the shorter arc (a kinematic body turns by a few degrees per step)
    const a = from.q;
    const b = to.q;
    const s = a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0 ? -1 : 1;
    let qx = a[0] + (s * b[0] - a[0]) * f;
    let qy = a[1] + (s * b[1] - a[1]) * f;
    let qz = a[2] + (s * b[2] - a[2]) * f;
    let qw = a[3] + (s * b[3] - a[3]) * f;
    const n = Math.hypot(qx, qy, qz, qw) || 1;
    qx /= n;
    qy /= n;
    qz /= n;
    qw /= n;
    this.t0.setIdentity();
    this.v0.setValue(x * UNITS_PER_MM, y * UNITS_PER_MM, z * UNITS_PER_MM);
    this.t0.setOrigin(this.v0);
    this.q0.setValue(qx, qy, qz, qw);
    this.t0.setRotation(this.q0);
    body.motionState.setWorldTransform(this.t0);
  }

  private makeShape(shape: BodyShape): AmmoModule.btCollisionShape {
    const A = this.ammo;
    switch (shape?.kind) {
      case 'sphere':
        return new A.btSphereShape(positive(shape.radius, 'sphere radius') * UNITS_PER_MM);
      case 'box': {
        const h = finite(shape.halfExtents, 'box halfExtents');
        positive(h.x, 'box halfExtents.x');
        positive(h.y, 'box halfExtents.y');
        positive(h.z, 'box halfExtents.z');
        this.v0.setValue(h.x * UNITS_PER_MM, h.y * UNITS_PER_MM, h.z * UNITS_PER_MM);
        return new A.btBoxShape(this.v0);
      }
      case 'capsule':
        return new A.btCapsuleShape(positive(shape.radius, 'capsule radius') * UNITS_PER_MM, positive(shape.height, 'capsule height') * UNITS_PER_MM);
      default:
        throw invalid(`shape kind must be 'sphere', 'box' or 'capsule' (got ${JSON.stringify((shape as { kind?: unknown } | undefined)?.kind)})`);
    }
  }

  private setPose(t: AmmoModule.btTransform, p: Vec3, q: readonly [number, number, number, number]): void {
    t.setIdentity();
    this.v0.setValue(p.x * UNITS_PER_MM, p.y * UNITS_PER_MM, p.z * UNITS_PER_MM);
    t.setOrigin(this.v0);
    this.q0.setValue(q[0], q[1], q[2], q[3]);
    t.setRotation(this.q0);
  }

  private removeConstraint(c: AmmoConstraint): void {
    this.world.removeConstraint(c.joint);
    this.free(c.joint);
    c.removed = true;
    c.bodyA.constraints.delete(c);
    c.bodyB.constraints.delete(c);
    this.joints.delete(c);
    this.dampers.delete(c);
  }

  private own(body: RigidBody, name: string): AmmoBody {
    if (!(body instanceof AmmoBody) || !this.bodies.has(body)) throw invalid(`${name}: that body is not in this world (removed, or from another world)`);
    return body;
  }

  private alive(): void {
    if (this.disposed) throw new TryOnError('invalid-argument', 'Physics: the world was disposed');
  }

  private track<T extends object>(obj: T): T {
    this.live.add(obj);
    this.created++;
    return obj;
  }

  private free(obj: object): void {
    if (!this.live.delete(obj)) return;
    this.ammo.destroy(obj);
    this.destroyed++;
  }
}
