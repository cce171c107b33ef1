/**
 * The earrings product spec and its physics rig: every rejection is a TryOnError('invalid-spec') whose
 * `path` (and message) names the JSON field; the rig's layout for the right ear is the left one's mirror.
 */
import { TryOnError } from '../../src/core/errors.js';
import { validateEarrings, defaultRig } from '../../src/items/earrings/spec.js';
import { layoutRig } from '../../src/items/earrings/rig.js';
import { loadItemPlugin } from '../../src/items/registry.js';

const SIZES = [{ id: 's', dropLength: 30, width: 8 }, { id: 'l', dropLength: 45, width: 12 }];

/** A two-bone rig: a hook that follows the lobe, a pendant on a limited, sprung joint. */
function rig(): Record<string, any> {
  return {
    length: 30,
    bones: [{ name: 'hook', rest: [0, 0, 0] }, { name: 'drop', parent: 'hook', rest: [0, -2, 0] }],
    bodies: [
      { name: 'hook', bone: 'hook', kind: 'bone', shape: { kind: 'sphere', radius: 0.6 } },
      { name: 'drop', bone: 'drop', kind: 'physics', mass: 0.004, shape: { kind: 'box', halfExtents: [3, 14, 1] }, offset: [0, -14, 0], angularDamping: 0.1 },
    ],
    constraints: [{
      bodyA: 'hook', bodyB: 'drop',
      linear: { x: 'locked' },
      angular: { x: [-60, 60], y: [-20, 30], z: [-50, 70] },
      stiffness: [0, 0, 0, 0.001, 0.001, 0.001], damping: [0, 0, 0, 1e-5, 1e-5, 1e-5],
    }],
  };
}
const spec = (earring: Record<string, unknown> = { style: 'drop', rig: rig() }, extra: Record<string, unknown> = {}) => ({
  type: 'earrings', id: 'drop-1', units: 'mm', sizes: SIZES, earring, ...extra,
});

function expectInvalid(input: unknown, path: string, words?: RegExp): void {
  let error: unknown = null;
  try {
    validateEarrings(input);
  } catch (e) {
    error = e;
  }
  expect(error).toBeInstanceOf(TryOnError);
  const e = error as TryOnError;
  expect(e.code).toBe('invalid-spec');
  expect(e.path).toBe(path);
  expect(e.message).toContain(path);
  if (words) expect(e.message).toMatch(words);
}

describe('validateEarrings', () => {
  it('accepts a rigged drop and reads sizes, rig and wear', () => {
    const p = validateEarrings(spec());
    expect(p.sizes.map((s) => [s.dropLength, s.width])).toEqual([[30, 8], [45, 12]]);
    expect(p.wear).toBe('pair');
    expect(p.rightGiven).toBe(false);
    const r = p.left.rig!;
    expect(r.bones.map((b) => [b.name, b.parent])).toEqual([['hook', -1], ['drop', 0]]);
    expect(r.bodies[1]!.mass).toBe(0.004);
    // Angular limits are degrees in the spec, radians inside; the joint sits at the child bone's origin by default.
    expect(r.constraints[0]!.angular[2]).toEqual([(-50 * Math.PI) / 180, (70 * Math.PI) / 180]);
    expect(r.constraints[0]!.pivot).toEqual({ x: 0, y: -2, z: 0 });
  });

  it('rejects a constraint naming a missing body', () => {
    const r = rig();
    r.constraints[0].bodyB = 'pendant';
    expectInvalid(spec({ style: 'drop', rig: r }), 'earring.rig.constraints[0].bodyB', /no rigid body is named "pendant"/);
  });

  it('rejects a non-positive mass', () => {
    for (const mass of [0, -0.002]) {
      const r = rig();
      r.bodies[1].mass = mass;
      expectInvalid(spec({ style: 'drop', rig: r }), 'earring.rig.bodies[1].mass', /positive mass/);
    }
    expectInvalid(spec({ style: 'drop', mass: 0 }), 'earring.mass');
    const r = rig();
    delete r.bodies[1].mass;
    expectInvalid(spec({ style: 'drop', rig: r }), 'earring.rig.bodies[1].mass', /required/);
  });

  it('rejects a bone cycle', () => {
    const r = rig();
    r.bones = [
      { name: 'hook', rest: [0, 0, 0] },
      { name: 'a', parent: 'b', rest: [0, -2, 0] },
      { name: 'b', parent: 'a', rest: [0, -2, 0] },
      { name: 'drop', parent: 'b', rest: [0, -2, 0] },
    ];
    expectInvalid(spec({ style: 'drop', rig: r }), 'earring.rig.bones[1].parent', /cycle/);
    const self = rig();
    self.bones[1].parent = 'drop';
    expectInvalid(spec({ style: 'drop', rig: self }), 'earring.rig.bones[1].parent', /own parent/);
  });

  it('rejects limits with min above max', () => {
    const r = rig();
    r.constraints[0].angular.z = [40, -40];
    expectInvalid(spec({ style: 'drop', rig: r }), 'earring.rig.constraints[0].angular.z', /min 40 is above max -40/);
    const l = rig();
    l.constraints[0].linear = { y: [1, 0] };
    expectInvalid(spec({ style: 'drop', rig: l }), 'earring.rig.constraints[0].linear.y', /above max/);
  });

  it('rejects other rig mistakes with their paths', () => {
    const bone = rig();
    bone.bodies[1].bone = 'nose';
    expectInvalid(spec({ style: 'drop', rig: bone }), 'earring.rig.bodies[1].bone', /no bone is named "nose"/);
    const parent = rig();
    parent.bones[1].parent = 'ear';
    expectInvalid(spec({ style: 'drop', rig: parent }), 'earring.rig.bones[1].parent');
    const y = rig();
    y.constraints[0].angular.y = 'free';
    expectInvalid(spec({ style: 'drop', rig: y }), 'earring.rig.constraints[0].angular.y', /90/);
    const loose = rig();
    loose.constraints = [];
    expectInvalid(spec({ style: 'drop', rig: loose }), 'earring.rig.bodies[1].name', /no constraint/);
    const noAnchor = rig();
    noAnchor.bodies[0].kind = 'physics';
    noAnchor.bodies[0].mass = 0.001;
    expectInvalid(spec({ style: 'drop', rig: noAnchor }), 'earring.rig.bodies', /kind "bone"/);
    const shape = rig();
    shape.bodies[1].shape = { kind: 'box', halfExtents: [3, 0, 1] };
    expectInvalid(spec({ style: 'drop', rig: shape }), 'earring.rig.bodies[1].shape.halfExtents.y');
    const kinematicBelow = rig();
    kinematicBelow.bones.push({ name: 'tip', parent: 'drop', rest: [0, -28, 0] });
    kinematicBelow.bodies.push({ name: 'tip', bone: 'tip', kind: 'bone', shape: { kind: 'sphere', radius: 1 } });
    expectInvalid(spec({ style: 'drop', rig: kinematicBelow }), 'earring.rig.bodies[2].kind', /hangs below/);
    expectInvalid({ ...spec(), sizes: [{ id: 's', width: 8 }] }, 'sizes[0].dropLength');
    expectInvalid(spec({ style: 'pearl' }), 'earring.style');
    expectInvalid(spec({ style: 'drop', model: { url: 'x.glb' } }), 'earring.model.units');
    expectInvalid(spec(undefined, { wear: 'both' }), 'wear');
  });

  it('warns about fields it does not read, with a suggestion', () => {
    const warnings: string[] = [];
    validateEarrings(spec({ style: 'drop', rig: rig(), colour: '#fff' }), (w) => warnings.push(`${w.path}:${w.suggestion ?? ''}`));
    expect(warnings).toEqual(['earring.colour:color']);
  });

  it('studs have no rig; a drop without one gets the built-in rig; "rig": null hangs still', async () => {
    const plugin = await loadItemPlugin('earrings');
    const stud = validateEarrings(spec({ style: 'stud' }));
    expect(stud.left.rig).toBeNull();
    // The face, and its ear lobes found on the image; no physics tracker: ammo.js loads with a rig.
    expect(plugin.needs(stud)).toEqual({ face: true, earLobes: true });
    const drop = validateEarrings(spec({ style: 'drop' }));
    expect(drop.left.rig).toBeNull();
    expect(drop.left.hangsStill).toBe(false);
    expect(validateEarrings(spec({ style: 'drop', rig: null })).left.hangsStill).toBe(true);
    expect(plugin.sizes(drop).map((s) => s.description)).toEqual(['30 mm drop · 8 mm wide', '45 mm drop · 12 mm wide']);
  });
});

describe('rig layout', () => {
  it('scales a rig to a size (lengths by dropLength / length, masses by the cube)', () => {
    const r = validateEarrings(spec()).left.rig!;
    const a = layoutRig(r, 'left', 1, false);
    const b = layoutRig(r, 'left', 45 / 30, false);
    expect(a.bodies[1]!.centre).toEqual({ x: 0, y: -16, z: 0 });
    expect(b.bodies[1]!.centre.y).toBeCloseTo(-24, 10);
    expect(b.bodies[1]!.mass).toBeCloseTo(0.004 * 1.5 ** 3, 12);
    expect(b.bodies[1]!.shape).toEqual({ kind: 'box', halfExtents: { x: 4.5, y: 21, z: 1.5 } });
    expect(b.extent).toBeCloseTo(24, 10); // centres and bone origins: the pendant's centre, 24 mm down
  });

  it('mirrors the right ear: x negated, linear x and angular y, z limits reflected, free axes stay free', () => {
    const r = validateEarrings(spec()).left.rig!;
    const raw = rig();
    raw.bones[1].rest = [1.5, -2, 0.5];
    raw.constraints[0].linear = { x: [0.2, 0.5] };
    const skew = validateEarrings(spec({ style: 'drop', rig: raw })).left.rig!;
    const L = layoutRig(skew, 'left', 1, false);
    const R = layoutRig(skew, 'right', 1, true);
    expect(R.bones[1]!.origin).toEqual({ x: -1.5, y: -2, z: 0.5 });
    expect(R.constraints[0]!.pivot).toEqual({ x: -1.5, y: -2, z: 0.5 });
    expect([R.constraints[0]!.linearLower.x, R.constraints[0]!.linearUpper.x]).toEqual([-0.5, -0.2]);
    const d = Math.PI / 180;
    expect(L.constraints[0]!.angularLower.y).toBeCloseTo(-20 * d);
    expect(R.constraints[0]!.angularLower.y).toBeCloseTo(-30 * d);
    expect(R.constraints[0]!.angularUpper.y).toBeCloseTo(20 * d);
    expect(R.constraints[0]!.angularLower.z).toBeCloseTo(-70 * d);
    expect(R.constraints[0]!.angularUpper.x).toBeCloseTo(60 * d);
    const free = layoutRig({ ...r, constraints: [{ ...r.constraints[0]!, angular: ['free', [-0.1, 0.1], 'free'] }] }, 'right', 1, true);
    expect(free.constraints[0]!.angularLower.z).toBeGreaterThan(free.constraints[0]!.angularUpper.z);
  });

  it('the built-in rig hangs the pendant from a hook that follows the lobe, damped at 5 % of critical', () => {
    const r = defaultRig('drop', 30, 8, 0.003);
    expect(r.bodies.map((b) => b.kind)).toEqual(['bone', 'physics']);
    const half = (30 - 0.8) / 2;
    // zeta = c / (2 sqrt(k_eff I / 1000)) with k_eff = k + m g d / 1000 (N mm/rad) and I about the hook (kg mm^2).
    const I = 0.003 * ((8 * 8 + 4 * half * half) / 12 + half * half);
    const keff = r.constraints[0]!.stiffness[5]! + (0.003 * 9810 * half) / 1000;
    expect(r.constraints[0]!.damping[5]! / (2 * Math.sqrt((keff * I) / 1000))).toBeCloseTo(0.05, 6);
  });
});
