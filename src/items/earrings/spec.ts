/**
 * The earrings product spec (docs/items/earrings.md): sizes by drop length and width (mm), parametric
 * studs, drops and hoops or a glTF model, worn as a pair (mirrored unless both sides are given) or single,
 * and an optional physics rig (bones, rigid bodies bound to them, 6-DOF spring constraints: the paper's
 * Figure 7). Every rig error is an `invalid-spec` naming its JSON path.
 */
import { specValidation, type ProductBase, type SpecWarning, type Vec3 } from '../../plugin.js';

const { baseProduct, color, join, numberInRange, object, oneOf, positive, string, withUnknownFieldWarnings } = specValidation;
type Json = specValidation.Json;

/** `specValidation.invalid` as a declared function, so that TypeScript narrows after it. */
function fail(path: string, problem: string): never {
  return specValidation.invalid(path, problem);
}

export type EarringStyle = 'stud' | 'drop' | 'hoop';
export type EarSide = 'left' | 'right';
/** `bone`: follows its bone (kinematic); `physics`: driven by the simulation; `physics-aligned`: simulated rotation, position kept on the bone chain. */
export type RigBodyKind = 'bone' | 'physics' | 'physics-aligned';

export interface EarringSize {
  id: string;
  label: string;
  /** How far the earring reaches below the piercing, mm (a stud: its diameter). */
  dropLength: number;
  /** Its horizontal extent, mm. */
  width: number;
}

export interface RigBone {
  name: string;
  /** Index of the parent bone, or -1 for a root (hung at the piercing). */
  parent: number;
  /** Rest offset from the parent's origin (a root: from the piercing), mm, earring frame. */
  rest: Vec3;
}

export type RigShape =
  | { kind: 'sphere'; radius: number }
  | { kind: 'box'; halfExtents: Vec3 }
  | { kind: 'capsule'; radius: number; height: number };

export interface RigBody {
  name: string;
  /** Index of its bone. */
  bone: number;
  kind: RigBodyKind;
  shape: RigShape;
  /** The body's centre from its bone's origin, mm, bone frame. */
  offset: Vec3;
  /** kg (physics kinds). */
  mass: number;
  linearDamping: number;
  angularDamping: number;
  restitution: number;
  friction: number;
}

/** One axis of a joint: locked, free, or limited to [lower, upper] (mm for linear, radians for angular). */
export type AxisLimit = 'locked' | 'free' | readonly [number, number];

export interface RigConstraint {
  bodyA: number;
  bodyB: number;
  /** The joint's origin at rest, mm, earring frame. */
  pivot: Vec3;
  linear: readonly [AxisLimit, AxisLimit, AxisLimit];
  /** Radians (the spec gives degrees). */
  angular: readonly [AxisLimit, AxisLimit, AxisLimit];
  /** Linear x y z (N/mm), angular x y z (N mm/rad). */
  stiffness: readonly number[];
  /** Linear x y z (N s/mm), angular x y z (N mm s/rad). */
  damping: readonly number[];
}

export interface EarringRig {
  /** The drop length (mm) the rig is drawn for: a size scales lengths by dropLength / length (masses by its cube). */
  length: number | null;
  bones: RigBone[];
  bodies: RigBody[];
  constraints: RigConstraint[];
  /** The bone the pendant (drop, hoop, model) hangs from. */
  pendantBone: number;
}

export interface EarringModel {
  url: string;
  /** Units of the glTF's coordinates; `unknown`: the model is scaled to the size's drop length (its height). */
  units: 'm' | 'cm' | 'mm' | 'in' | 'unknown';
}

/** One earring's design, as worn on the subject's left ear (the other side is its mirror image). */
export interface EarringDesign {
  style: EarringStyle;
  color: string;
  gemColor: string;
  /** Wire thickness of hooks, links and hoops, mm. */
  wire: number;
  /** Mass of the pendant for the built-in rig, kg. */
  mass: number;
  model: EarringModel | null;
  /** The spec's own physics rig, or null (the built-in one of its style: none for studs). */
  rig: EarringRig | null;
  /** `"rig": null`: a drop or hoop that hangs still (no physics). */
  hangsStill: boolean;
}

export interface EarringsProduct extends ProductBase {
  type: 'earrings';
  sizes: EarringSize[];
  /** Which ears: a pair or a single earring. */
  wear: 'pair' | EarSide;
  left: EarringDesign;
  right: EarringDesign;
  /** Whether `right` was given (else it is the mirror of `left`). */
  rightGiven: boolean;
  /** The piercing from the head model's lowest ear-lobe point, mm, head frame (x to the subject's left, y up, z out of the face; x mirrored on the right ear). */
  piercing: Vec3;
}

const STYLES: readonly EarringStyle[] = ['stud', 'drop', 'hoop'];
const KINDS: readonly RigBodyKind[] = ['bone', 'physics', 'physics-aligned'];
const AXES = ['x', 'y', 'z'] as const;

export function validateEarrings(spec: unknown, onWarning?: (warning: SpecWarning) => void): EarringsProduct {
  return withUnknownFieldWarnings(() => parseEarrings(spec), onWarning);
}

function finite(v: unknown, path: string, what = 'a number'): number {
  if (typeof v !== 'number' || !Number.isFinite(v)) fail(path, `expected ${what}, got ${JSON.stringify(v) ?? String(v)}`);
  return v;
}

function vec3(o: Json, key: string, path: string, fallback: Vec3): Vec3 {
  const v = o[key];
  if (v === undefined) return { ...fallback };
  const p = join(path, key);
  if (Array.isArray(v)) {
    if (v.length !== 3) fail(p, 'expected [x, y, z] (mm)');
    return { x: finite(v[0], join(p, 0)), y: finite(v[1], join(p, 1)), z: finite(v[2], join(p, 2)) };
  }
  const j = object(v, p);
  return { x: finite(j.x ?? 0, join(p, 'x')), y: finite(j.y ?? 0, join(p, 'y')), z: finite(j.z ?? 0, join(p, 'z')) };
}

function nonNegative(o: Json, key: string, path: string, fallback: number, max = Infinity): number {
  const v = o[key];
  if (v === undefined) return fallback;
  if (typeof v !== 'number' || !Number.isFinite(v) || v < 0 || v > max) fail(join(path, key), `expected a number from 0 to ${max}, got ${JSON.stringify(v)}`);
  return v;
}

function sixNumbers(o: Json, key: string, path: string): number[] {
  const v = o[key];
  if (v === undefined) return [0, 0, 0, 0, 0, 0];
  const p = join(path, key);
  if (!Array.isArray(v) || v.length !== 6) fail(p, 'expected six numbers: linear x y z, angular x y z');
  return v.map((x, i) => {
    const n = finite(x, join(p, i));
    if (n < 0) fail(join(p, i), `expected a number >= 0, got ${n}`);
    return n;
  });
}

function axisLimits(o: Json, key: string, path: string, fallback: readonly AxisLimit[], toUnits: number, angular: boolean): [AxisLimit, AxisLimit, AxisLimit] {
  const v = o[key];
  const out = [...fallback] as [AxisLimit, AxisLimit, AxisLimit];
  if (v === undefined) return out;
  const p = join(path, key);
  const j = object(v, p);
  AXES.forEach((axis, i) => {
    const a = j[axis];
    if (a === undefined) return;
    const ap = join(p, axis);
    if (a === 'locked' || a === 'free') {
      if (a === 'free' && angular && axis === 'y') fail(ap, 'the angular y axis cannot be free: limit it within -90 to 90 degrees (the joint\'s Euler angles are singular there)');
      out[i] = a;
      return;
    }
    if (!Array.isArray(a) || a.length !== 2) fail(ap, 'expected [min, max], "locked" or "free"');
    const lo = finite(a[0], join(ap, 0));
    const hi = finite(a[1], join(ap, 1));
    if (lo > hi) fail(ap, `min ${lo} is above max ${hi}`);
    if (angular && axis === 'y' && (lo <= -90 || hi >= 90)) fail(ap, 'the angular y limits must lie within -90 to 90 degrees');
    out[i] = [lo * toUnits, hi * toUnits];
  });
  return out;
}

function shape(o: Json, path: string): RigShape {
  const p = join(path, 'shape');
  const s = object(o.shape, p);
  const kind = oneOf(s, 'kind', p, ['sphere', 'box', 'capsule'] as const);
  if (kind === 'sphere') return { kind, radius: positive(s, 'radius', p) };
  if (kind === 'capsule') return { kind, radius: positive(s, 'radius', p), height: positive(s, 'height', p) };
  const h = vec3(s, 'halfExtents', p, { x: NaN, y: NaN, z: NaN });
  for (const axis of AXES) if (!(h[axis] > 0)) fail(join(join(p, 'halfExtents'), axis), `expected a positive half extent (mm), got ${h[axis]}`);
  return { kind, halfExtents: h };
}

function names(list: readonly { name: string }[]): Map<string, number> {
  return new Map(list.map((b, i) => [b.name, i]));
}

/** Parses and checks a rig: unique names, existing parents and bodies, no bone cycles, min <= max limits. */
export function parseRig(value: unknown, path: string): EarringRig {
  const r = object(value, path);
  const length = r.length === undefined ? null : positive(r, 'length', path);
  const bp = join(path, 'bones');
  if (!Array.isArray(r.bones) || r.bones.length === 0) fail(bp, 'expected a non-empty array of bones');
  const rawBones = (r.bones as unknown[]).map((b, i) => object(b, join(bp, i)));
  const boneNames = new Map<string, number>();
  rawBones.forEach((b, i) => {
    const name = string(b, 'name', join(bp, i));
    if (boneNames.has(name)) fail(join(join(bp, i), 'name'), `duplicate bone name "${name}"`);
    boneNames.set(name, i);
  });
  const bones: RigBone[] = rawBones.map((b, i) => {
    const p = join(bp, i);
    let parent = -1;
    if (b.parent !== undefined && b.parent !== null) {
      const pn = string(b, 'parent', p);
      const idx = boneNames.get(pn);
      if (idx === undefined) fail(join(p, 'parent'), `no bone is named "${pn}"`);
      if (idx === i) fail(join(p, 'parent'), `bone "${String(b.name)}" is its own parent`);
      parent = idx;
    }
    return { name: b.name as string, parent, rest: vec3(b, 'rest', p, { x: 0, y: 0, z: 0 }) };
  });
  // Cycles: follow each bone's parents; more steps than bones means a loop.
  bones.forEach((b, i) => {
    let j = b.parent;
    for (let n = 0; j >= 0; n++) {
      if (n > bones.length || j === i) fail(join(join(bp, i), 'parent'), `bone "${b.name}" is its own ancestor (a cycle through "${bones[b.parent]!.name}")`);
      j = bones[j]!.parent;
    }
  });
  const bdp = join(path, 'bodies');
  if (!Array.isArray(r.bodies) || r.bodies.length === 0) fail(bdp, 'expected a non-empty array of rigid bodies');
  const bodyOfBone = new Map<number, number>();
  const bodies: RigBody[] = (r.bodies as unknown[]).map((raw, i) => {
    const p = join(bdp, i);
    const b = object(raw, p);
    const name = string(b, 'name', p);
    const boneName = string(b, 'bone', p);
    const bone = boneNames.get(boneName);
    if (bone === undefined) fail(join(p, 'bone'), `no bone is named "${boneName}"`);
    if (bodyOfBone.has(bone)) fail(join(p, 'bone'), `bone "${boneName}" already has a body ("${String((r.bodies as Json[])[bodyOfBone.get(bone)!]!.name)}")`);
    bodyOfBone.set(bone, i);
    const kind = oneOf(b, 'kind', p, KINDS);
    let mass = 0;
    if (b.mass !== undefined) {
      if (typeof b.mass !== 'number' || !Number.isFinite(b.mass) || b.mass <= 0) fail(join(p, 'mass'), `expected a positive mass in kg, got ${JSON.stringify(b.mass)}`);
      mass = b.mass;
    } else if (kind !== 'bone') {
      fail(join(p, 'mass'), 'is required for a simulated body (kg, > 0)');
    }
    return {
      name, bone, kind, mass,
      shape: shape(b, p),
      offset: vec3(b, 'offset', p, { x: 0, y: 0, z: 0 }),
      linearDamping: nonNegative(b, 'linearDamping', p, 0, 1),
      angularDamping: nonNegative(b, 'angularDamping', p, 0, 1),
      restitution: nonNegative(b, 'restitution', p, 0, 1),
      friction: nonNegative(b, 'friction', p, 0.5),
    };
  });
  const bodyNames = names(bodies);
  if (bodyNames.size !== bodies.length) {
    const dup = bodies.findIndex((b, i) => bodyNames.get(b.name) !== i);
    const first = bodies.findIndex((b) => b.name === bodies[dup === -1 ? 0 : dup]!.name);
    fail(join(join(bdp, first === dup ? first : Math.max(first, dup)), 'name'), `duplicate body name "${bodies[first]!.name}"`);
  }
  // A body that follows its bone must hang from bones that follow the piercing, not from simulated ones.
  bodies.forEach((b, i) => {
    if (b.kind !== 'bone') return;
    for (let j = bones[b.bone]!.parent; j >= 0; j = bones[j]!.parent) {
      const k = bodyOfBone.get(j);
      if (k !== undefined && bodies[k]!.kind !== 'bone') fail(join(join(bdp, i), 'kind'), `"bone" body "${b.name}" hangs below the simulated body "${bodies[k]!.name}"`);
    }
  });
  if (!bodies.some((b) => b.kind === 'bone')) fail(bdp, 'expected a body of kind "bone" (the one that follows the ear lobe)');
  const cp = join(path, 'constraints');
  const rawConstraints = r.constraints === undefined ? [] : r.constraints;
  if (!Array.isArray(rawConstraints)) fail(cp, 'expected an array of constraints');
  const restWorld = boneOrigins(bones);
  const constraints: RigConstraint[] = (rawConstraints as unknown[]).map((raw, i) => {
    const p = join(cp, i);
    const c = object(raw, p);
    const body = (key: string): number => {
      const n = string(c, key, p);
      const idx = bodyNames.get(n);
      if (idx === undefined) fail(join(p, key), `no rigid body is named "${n}"`);
      return idx;
    };
    const bodyA = body('bodyA');
    const bodyB = body('bodyB');
    if (bodyA === bodyB) fail(join(p, 'bodyB'), 'a constraint joins two different bodies');
    const deg = Math.PI / 180;
    return {
      bodyA, bodyB,
      pivot: vec3(c, 'pivot', p, restWorld[bodies[bodyB]!.bone]!),
      linear: axisLimits(c, 'linear', p, ['locked', 'locked', 'locked'], 1, false),
      angular: axisLimits(c, 'angular', p, ['free', [-80 * deg, 80 * deg], 'free'], deg, true),
      stiffness: sixNumbers(c, 'stiffness', p),
      damping: sixNumbers(c, 'damping', p),
    };
  });
  // Every simulated body must be held by a constraint (else it falls away).
  bodies.forEach((b, i) => {
    if (b.kind !== 'bone' && !constraints.some((c) => c.bodyA === i || c.bodyB === i)) fail(join(join(bdp, i), 'name'), `simulated body "${b.name}" is in no constraint (it would fall away)`);
  });
  let pendantBone = bones.length - 1;
  if (r.pendantBone !== undefined) {
    const n = string(r, 'pendantBone', path);
    const idx = boneNames.get(n);
    if (idx === undefined) fail(join(path, 'pendantBone'), `no bone is named "${n}"`);
    pendantBone = idx;
  }
  return { length, bones, bodies, constraints, pendantBone };
}

/** Each bone's origin at rest, earring frame (mm). */
export function boneOrigins(bones: readonly RigBone[]): Vec3[] {
  const out: (Vec3 | undefined)[] = new Array(bones.length);
  const at = (i: number): Vec3 => {
    const cached = out[i];
    if (cached) return cached;
    const b = bones[i]!;
    const base = b.parent >= 0 ? at(b.parent) : { x: 0, y: 0, z: 0 };
    const p = { x: base.x + b.rest.x, y: base.y + b.rest.y, z: base.z + b.rest.z };
    out[i] = p;
    return p;
  };
  return bones.map((_, i) => at(i));
}

/**
 * The built-in rig of a drop or hoop (lengths for a drop length of `length` mm): a hook bone at the
 * piercing that follows the lobe and a pendant that swings from it on a joint with soft angular limits
 * (forwards/backwards and sideways +-70 degrees, a twist of +-30), a little return spring and damping.
 */
export function defaultRig(style: 'drop' | 'hoop', length: number, width: number, mass: number): EarringRig {
  const deg = Math.PI / 180;
  const hook = 0.8;
  const halfY = Math.max(0.5, (length - hook) / 2);
  // Inertia of the pendant plate about its pivot (box: m/12 (w^2 + l^2) + m d^2), for a damping ratio of 0.05.
  const d = halfY;
  const I = mass * ((width * width + 4 * halfY * halfY) / 12 + d * d);
  const k = 0.0005 * mass / 0.003; // N mm/rad: a slight return to hanging along the bone
  const c = 2 * 0.05 * Math.sqrt((mass * 9810 * d / 1000 + k) * I / 1000);
  return {
    length,
    bones: [
      { name: 'hook', parent: -1, rest: { x: 0, y: 0, z: 0 } },
      { name: 'pendant', parent: 0, rest: { x: 0, y: -hook, z: 0 } },
    ],
    bodies: [
      { name: 'hook', bone: 0, kind: 'bone', shape: { kind: 'sphere', radius: 0.6 }, offset: { x: 0, y: 0, z: 0 }, mass: 0, linearDamping: 0, angularDamping: 0, restitution: 0, friction: 0.5 },
      {
        name: 'pendant', bone: 1, kind: 'physics',
        shape: { kind: 'box', halfExtents: { x: Math.max(0.3, width / 2), y: halfY, z: style === 'hoop' ? Math.max(0.3, width / 2) : 1 } },
        offset: { x: 0, y: -halfY, z: 0 }, mass, linearDamping: 0.05, angularDamping: 0.05, restitution: 0, friction: 0.5,
      },
    ],
    constraints: [{
      bodyA: 0, bodyB: 1, pivot: { x: 0, y: -hook, z: 0 },
      linear: ['locked', 'locked', 'locked'],
      angular: [[-70 * deg, 70 * deg], [-30 * deg, 30 * deg], [-70 * deg, 70 * deg]],
      stiffness: [0, 0, 0, k, k, k],
      damping: [0, 0, 0, c, c, c],
    }],
    pendantBone: 1,
  };
}

function parseDesign(value: unknown, path: string, fallback: EarringDesign | null): EarringDesign {
  const d = object(value, path);
  const style = oneOf(d, 'style', path, STYLES, fallback?.style ?? 'drop');
  let model: EarringModel | null = fallback?.model ?? null;
  if (d.model !== undefined) {
    if (d.model === null) model = null;
    else {
      const m = object(d.model, join(path, 'model'));
      model = { url: string(m, 'url', join(path, 'model')), units: oneOf(m, 'units', join(path, 'model'), ['m', 'cm', 'mm', 'in', 'unknown'] as const) };
    }
  }
  const design: EarringDesign = {
    style,
    color: color(d, 'color', path, fallback?.color ?? '#d4af37'),
    gemColor: color(d, 'gemColor', path, fallback?.gemColor ?? '#3fa86b'),
    wire: d.wire === undefined ? fallback?.wire ?? 0.9 : positive(d, 'wire', path),
    mass: d.mass === undefined ? fallback?.mass ?? 0.003 : (() => {
      const v = d.mass;
      if (typeof v !== 'number' || !Number.isFinite(v) || v <= 0) fail(join(path, 'mass'), `expected a positive mass in kg, got ${JSON.stringify(v)}`);
      return v;
    })(),
    model,
    rig: null,
    hangsStill: d.rig === null || (d.rig === undefined && !!fallback?.hangsStill),
  };
  if (d.rig !== undefined && d.rig !== null) design.rig = parseRig(d.rig, join(path, 'rig'));
  else if (d.rig === undefined && fallback && fallback.style === style) design.rig = fallback.rig;
  return design;
}

function parseEarrings(spec: unknown): EarringsProduct {
  const { base, sizes, root } = baseProduct(spec, 'earrings');
  const parsedSizes = sizes.map((s, i): EarringSize => {
    const path = join('sizes', i);
    return {
      id: s.id as string,
      label: s.label === undefined ? String(s.id) : string(s, 'label', path),
      dropLength: numberInRange(s, 'dropLength', path, 1, 150, NaN),
      width: numberInRange(s, 'width', path, 0.5, 80, NaN),
    };
  });
  parsedSizes.forEach((s, i) => {
    if (!Number.isFinite(s.dropLength)) fail(join(join('sizes', i), 'dropLength'), 'is required (mm below the piercing)');
    if (!Number.isFinite(s.width)) fail(join(join('sizes', i), 'width'), 'is required (mm)');
  });
  const wear = oneOf(root, 'wear', '', ['pair', 'left', 'right'] as const, 'pair');
  const earring = root.earring === undefined ? {} : root.earring;
  const left = parseDesign(earring, 'earring', null);
  const rightGiven = root.earringRight !== undefined;
  const right = rightGiven ? parseDesign(root.earringRight, 'earringRight', left) : left;
  const fitJson: Json = root.fit === undefined ? {} : object(root.fit, 'fit');
  const piercing = vec3(fitJson, 'piercing', 'fit', { x: 0, y: 0, z: 0 });
  for (const axis of AXES) if (Math.abs(piercing[axis]) > 15) fail(join(join('fit', 'piercing'), axis), `expected within 15 mm of the lobe, got ${piercing[axis]}`);
  return { ...base, type: 'earrings', sizes: parsedSizes, wear, left, right, rightGiven, piercing };
}

/** The rig a design gets: its own, else the built-in one of a drop or hoop, else none (studs, or `"rig": null`). */
export function rigFor(design: EarringDesign, size: EarringSize): EarringRig | null {
  if (design.rig) return design.rig;
  if (design.hangsStill || design.style === 'stud') return null;
  return defaultRig(design.style, size.dropLength, size.width, design.mass);
}
