// The earrings' physics rig in the real ammo.js world (dist/physics.js, `npx rollup -c`; the wasm from
// /assets/ammo/, `npm run assets`), driven as the host drives it: update(frame) on tracker frames, step(dt)
// at the fixed 1/60 s through FixedStepper. The faces are synthetic poses (no tracker), so the motion is
// deterministic. Ground truths come from mechanics, computed here from the rig's mass distribution: the
// compound pendulum's period 2 pi sqrt(I_p / (m g d)) with the finite-amplitude correction, and the
// amplitude's decay exp(-c t / (2 I_p)) for the joint's viscous damper c; and from the world's own count of
// engine objects for the frees.
import { assert, assertBetween, assertClose, assertEqual } from './helpers/assert.js';
import { createAmmoWorld } from '/dist/physics.js';
import { FixedStepper } from '/src/physics/fixed-step.ts';
import earrings from '/src/items/earrings/index.ts';

const WASM_URL = '/assets/ammo/ammo.wasm.wasm';
const G = 9810; // mm/s^2
const STEP = 1 / 60;
const DEG = Math.PI / 180;

// The pendulum: a 4 g plate (4 x 30 x 2 mm) hung by its top edge from a pivot 2 mm below the hook (the
// joint sits at the drop bone's origin, the spec's default), on a hinge about the head's z axis (x and y
// locked), with a viscous angular damper c on that axis and no other damping.
const M = 0.004;
const HALF = { x: 2, y: 15, z: 1 };
const GAP = 2;
const C = 7.3e-4; // N mm s/rad
function pendulumSpec(sizes = [{ id: 'a', dropLength: 32, width: 4 }, { id: 'b', dropLength: 64, width: 8 }]) {
  return {
    type: 'earrings', id: 'pendulum', units: 'mm', wear: 'left', sizes,
    earring: {
      style: 'drop',
      rig: {
        length: 32,
        bones: [{ name: 'hook', rest: [0, 0, 0] }, { name: 'drop', parent: 'hook', rest: [0, -GAP, 0] }],
        bodies: [
          { name: 'hook', bone: 'hook', kind: 'bone', shape: { kind: 'sphere', radius: 0.6 } },
          { name: 'drop', bone: 'drop', kind: 'physics', mass: M, shape: { kind: 'box', halfExtents: [HALF.x, HALF.y, HALF.z] }, offset: [0, -HALF.y, 0] },
        ],
        constraints: [{ bodyA: 'hook', bodyB: 'drop', angular: { x: 'locked', y: [0, 0], z: 'free' }, damping: [0, 0, 0, 0, 0, C] }],
      },
    },
  };
}

/** The compound pendulum of the plate: inertia about the pivot, distance to the centre of mass, periods. */
function theory(thetaDeg) {
  const d = HALF.y; // pivot (the drop bone's origin, the plate's top edge) to the plate's centre
  const Ic = (M / 12) * ((2 * HALF.x) ** 2 + (2 * HALF.y) ** 2); // box about its centre, axis z (kg mm^2)
  const Ip = Ic + M * d * d;
  const T0 = 2 * Math.PI * Math.sqrt(Ip / (M * G * d));
  const th = thetaDeg * DEG;
  const T = T0 * (1 + th * th / 16 + (11 * th ** 4) / 3072);
  // Torque c w on I_p w' : amplitude envelope exp(-beta t), beta = c / (2 I_p) (N mm = 1000 kg mm^2 / s^2).
  const beta = (1000 * C) / (2 * Ip);
  return { d, Ip, T0, T, beta, effectiveLength: Ip / (M * d) };
}

/** A face state for the synthetic head: frontal at 500 mm, rolled by `rollDeg` about the view axis, moved by `dx` mm. */
function face(rollDeg = 0, dx = 0, time = 0) {
  const a = rollDeg * DEG;
  const c = Math.cos(a), s = Math.sin(a);
  // Canonical face (x subject's left, y up, z out of the face) to OpenCV camera: Rz(a) * diag(1, -1, -1).
  const rotation = [c, s, 0, s, -c, 0, 0, 0, -1];
  return { time, face: { pose: { rotation, translation: { x: dx, y: 0, z: 500 } }, modelScale: 1 } };
}

function hostFor(world) {
  const abort = new AbortController();
  return {
    resolveAsset: (p) => p,
    loadGltf: () => Promise.reject(new Error('no glTF here')),
    signal: abort.signal,
    occluders: { head: { enabled: true }, hands: { enabled: true }, add() {}, remove() {} },
    physics: () => (typeof world === 'function' ? world() : Promise.resolve(world)),
    fixedStep: STEP,
  };
}

/** The swing angle of a bone group (its y axis from the scene's up), radians. */
function angle(instance, name = 'left:drop') {
  const e = instance.group.getObjectByName(name).matrix.elements;
  return Math.atan2(-e[4], e[5]);
}

function zeroCrossings(xs, dt) {
  const out = [];
  for (let i = 1; i < xs.length; i++) if ((xs[i - 1] < 0) !== (xs[i] < 0)) out.push((i - 1 + xs[i - 1] / (xs[i - 1] - xs[i])) * dt);
  return out;
}

/** Peaks of |x| between zero crossings: [time, |x|] (parabolic interpolation around each sample maximum). */
function peaks(xs, dt) {
  const out = [];
  for (let i = 1; i < xs.length - 1; i++) {
    const a = Math.abs(xs[i - 1]), b = Math.abs(xs[i]), c = Math.abs(xs[i + 1]);
    if (b > a && b >= c && Math.sign(xs[i - 1]) === Math.sign(xs[i + 1])) {
      const den = a - 2 * b + c;
      const off = den === 0 ? 0 : (0.5 * (a - c)) / den;
      out.push([(i + off) * dt, b - 0.25 * (a - c) * off]);
    }
  }
  return out;
}

describe('earrings physics rig', function () {
  this.timeout(120_000);
  let world;
  before(async () => {
    world = await createAmmoWorld({ wasmUrl: WASM_URL });
  });
  after(() => world?.dispose());

  it('a drop released from 10 degrees after a head step swings with its compound-pendulum period and decays as its damper predicts', async () => {
    const product = earrings.validate(pendulumSpec());
    const item = await earrings.create(product, hostFor(world));
    await item.setSize('a');
    // 1 s upright: the drop hangs still along the head.
    const stepper = new FixedStepper(STEP);
    for (let i = 0; i < 60; i++) {
      if (i % 2 === 0) item.update(face(0, 0, (i * 1000) / 60));
      stepper.advance(STEP, (dt) => item.step(dt));
    }
    assertClose(angle(item), 0, 1e-4, 'hanging upright at rest');
    // The head step: tracking is lost, and found again rolled by 10 degrees: the drop starts along the head.
    item.update({ time: 1000, face: null });
    item.update(face(10, 0, 1033));
    const start = angle(item);
    assertClose(Math.abs(start), 10 * DEG, 1e-6, 'released at 10 degrees from the vertical');
    const xs = [];
    for (let i = 0; i < 4 / STEP; i++) {
      if (i % 2 === 0) item.update(face(10, 0, 1033 + (i * 1000) / 60));
      item.step(STEP);
      xs.push(angle(item));
    }
    const t = theory(10);
    const zc = zeroCrossings(xs, STEP);
    const halfPeriods = zc.slice(1).map((z, i) => z - zc[i]);
    const period = 2 * (halfPeriods.reduce((a, b) => a + b, 0) / halfPeriods.length);
    const pk = peaks(xs, STEP);
    // Least-squares slope of ln(peak) over time: the decay rate.
    const n = pk.length;
    const mt = pk.reduce((a, p) => a + p[0], 0) / n, ml = pk.reduce((a, p) => a + Math.log(p[1]), 0) / n;
    const beta = -pk.reduce((a, p) => a + (p[0] - mt) * (Math.log(p[1]) - ml), 0) / pk.reduce((a, p) => a + (p[0] - mt) ** 2, 0);
    const left = xs.slice(-Math.round(t.T / STEP)).reduce((a, x) => Math.max(a, Math.abs(x)), 0) / (10 * DEG);
    console.log(
      `pendulum: L_eff ${t.effectiveLength.toFixed(2)} mm (d ${t.d} mm, I_p ${t.Ip.toFixed(4)} kg mm^2); period ${(period * 1000).toFixed(1)} ms ` +
        `vs theory ${(t.T * 1000).toFixed(1)} ms (${(100 * (period / t.T - 1)).toFixed(2)} %; small-angle ${(t.T0 * 1000).toFixed(1)} ms); ` +
        `decay rate ${beta.toFixed(4)}/s vs c/(2 I_p) ${t.beta.toFixed(4)}/s (${(100 * (beta / t.beta - 1)).toFixed(1)} %); ` +
        `amplitude after 4 s ${(100 * left).toFixed(1)} % vs exp(-4 beta) ${(100 * Math.exp(-4 * t.beta)).toFixed(1)} %; ${n} peaks`,
    );
    assertBetween(period / t.T, 0.95, 1.05, 'period within 5 % of the compound pendulum');
    assertBetween(beta / t.beta, 0.9, 1.1, 'decay rate within 10 % of c / (2 I_p)');
    item.dispose();
  });

  it('moves the same at 30 and 60 Hz display stepping', async () => {
    const product = earrings.validate(pendulumSpec());
    const run = async (hz) => {
      const w = await createAmmoWorld({ wasmUrl: WASM_URL });
      const item = await earrings.create(product, hostFor(w));
      await item.setSize('a');
      const stepper = new FixedStepper(STEP);
      const out = [];
      // The tracker gives a frame every 1/30 s: the head sways sideways 20 mm at 1.5 Hz and rolls a little.
      for (let f = 0; f < 2 * hz; f++) {
        const t = f / hz;
        if (Math.round(t * 30 * 1000) % 1000 === 0) item.update(face(4 * Math.sin(2 * Math.PI * 0.7 * t), 20 * Math.sin(2 * Math.PI * 1.5 * t), t * 1000));
        stepper.advance(1 / hz, (dt) => {
          item.step(dt);
          out.push(angle(item));
        });
      }
      item.dispose();
      w.dispose();
      return out;
    };
    const a = await run(30);
    const b = await run(60);
    assertEqual(a.length, 120, '120 steps in 2 s at 30 Hz');
    assertEqual(b.length, 120, '120 steps in 2 s at 60 Hz');
    const worst = a.reduce((m, x, i) => Math.max(m, Math.abs(x - b[i])), 0);
    const swing = a.reduce((m, x) => Math.max(m, Math.abs(x)), 0);
    console.log(`30 vs 60 Hz: largest difference ${(worst / DEG).toExponential(2)} deg over 120 steps; the head sway swung the drop up to ${(swing / DEG).toFixed(1)} deg`);
    assert(swing > 2 * DEG, 'the head motion swings the drop');
    assert(worst < 1e-6, 'same motion');
  });

  it('swapping sizes rebuilds the rig at the new size, and 50 mount/unmount cycles free every engine object', async () => {
    const product = earrings.validate({ ...pendulumSpec(), wear: 'pair' });
    const before = world.stats();
    const item = await earrings.create(product, hostFor(world));
    await item.setSize('a');
    item.update(face(0, 0, 0));
    for (let i = 0; i < 30; i++) item.step(STEP);
    assertEqual(world.stats().bodies - before.bodies, 4, 'two bodies per ear');
    const extent = (name) => {
      item.group.updateMatrixWorld(true);
      const root = item.group.getObjectByName(name);
      let minY = Infinity;
      root.traverse((o) => {
        if (!o.isMesh) return;
        o.geometry.computeBoundingBox();
        const b = o.geometry.boundingBox;
        for (const x of [b.min.x, b.max.x]) for (const y of [b.min.y, b.max.y]) for (const z of [b.min.z, b.max.z]) {
          const v = { x, y, z };
          const e = o.matrixWorld.elements;
          minY = Math.min(minY, e[1] * v.x + e[5] * v.y + e[9] * v.z + e[13]);
        }
      });
      return minY;
    };
    const lobeY = item.group.getObjectByName('left:hook').matrix.elements[13];
    const dropA = lobeY - extent('earring-left');
    const ya = item.rigs[0].layout.bodies[1].centre.y;
    await item.setSize('b');
    for (let i = 0; i < 30; i++) item.step(STEP);
    const dropB = lobeY - extent('earring-left');
    assertClose(angle(item), 0, 1e-6, 'the new rig starts at rest, hanging along the head');
    const yb = item.rigs[0].layout.bodies[1].centre.y;
    console.log(`sizes: drawn drop ${dropA.toFixed(2)} mm (size a: 32) -> ${dropB.toFixed(2)} mm (size b: 64); pendant centre ${ya} -> ${yb} mm`);
    assertClose(dropA, 32, 1.5, 'size a hangs 32 mm below the piercing');
    assertClose(dropB, 64, 3, 'size b hangs 64 mm below the piercing');
    assertClose(yb / ya, 2, 1e-9, 'the rig was rebuilt at twice the length');
    assertEqual(world.stats().bodies - before.bodies, 4, 'the old rig was freed: still two bodies per ear');
    item.dispose();
    const afterOne = world.stats();
    assertEqual(afterOne.live, before.live, 'one mount: every engine object freed');
    for (let i = 0; i < 50; i++) {
      const it2 = await earrings.create(product, hostFor(world));
      await it2.setSize(i % 2 ? 'a' : 'b');
      it2.update(face(3, i, 0));
      for (let k = 0; k < 3; k++) it2.step(STEP);
      await it2.setSize(i % 2 ? 'b' : 'a');
      it2.update(face(-3, i, 33));
      it2.step(STEP);
      it2.dispose();
    }
    const afterMany = world.stats();
    console.log(`50 mount/unmount cycles: engine objects live ${before.live} before, ${afterMany.live} after (created ${afterMany.created - before.created}, destroyed ${afterMany.destroyed - before.destroyed})`);
    assertEqual(afterMany.live, before.live, 'every engine object freed');
    assert(afterMany.created - before.created > 50 * 8, 'the cycles did build rigs');
  });

  it('a physics-aligned body turns with the simulation and keeps its bone on the chain; a physics body drags its bone with it', async () => {
    // hook (follows the lobe) -> link (a 1 g capsule) -> bead (a 3 g sphere), both joints free to swing.
    const chain = (beadKind) => ({
      type: 'earrings', id: `chain-${beadKind}`, units: 'mm', wear: 'left', sizes: [{ id: 'a', dropLength: 30, width: 6 }],
      earring: {
        style: 'drop',
        rig: {
          bones: [{ name: 'hook', rest: [0, 0, 0] }, { name: 'link', parent: 'hook', rest: [0, -1, 0] }, { name: 'bead', parent: 'link', rest: [0, -14, 0] }],
          bodies: [
            { name: 'hook', bone: 'hook', kind: 'bone', shape: { kind: 'sphere', radius: 0.5 } },
            { name: 'link', bone: 'link', kind: 'physics', mass: 0.001, shape: { kind: 'capsule', radius: 0.6, height: 12 }, offset: [0, -7, 0] },
            { name: 'bead', bone: 'bead', kind: beadKind, mass: 0.003, shape: { kind: 'sphere', radius: 3 }, offset: [0, -3, 0] },
          ],
          constraints: [
            { bodyA: 'hook', bodyB: 'link', angular: { x: [-70, 70], y: [-20, 20], z: [-70, 70] } },
            { bodyA: 'link', bodyB: 'bead', angular: { x: [-60, 60], y: [-20, 20], z: [-60, 60] } },
          ],
        },
      },
    });
    const run = async (beadKind) => {
      const item = await earrings.create(earrings.validate(chain(beadKind)), hostFor(world));
      await item.setSize('a');
      let worstOffChain = 0, worstTurn = 0;
      for (let i = 0; i < 120; i++) {
        const t = i / 60;
        if (i % 2 === 0) item.update(face(0, 25 * Math.sin(2 * Math.PI * 1.8 * t), t * 1000));
        item.step(STEP);
        const link = item.group.getObjectByName('left:link').matrix;
        const bead = item.group.getObjectByName('left:bead').matrix;
        // Where the chain puts the bead's bone: the link's pose times the rest offset (0, -14, 0).
        const e = link.elements;
        const on = { x: e[12] - 14 * e[4], y: e[13] - 14 * e[5], z: e[14] - 14 * e[6] };
        const b = bead.elements;
        worstOffChain = Math.max(worstOffChain, Math.hypot(b[12] - on.x, b[13] - on.y, b[14] - on.z));
        // The bead's own turn relative to the link (angle between their y axes).
        const dot = (e[4] * b[4] + e[5] * b[5] + e[6] * b[6]) / Math.hypot(e[4], e[5], e[6]) / Math.hypot(b[4], b[5], b[6]);
        worstTurn = Math.max(worstTurn, Math.acos(Math.min(1, dot)));
      }
      item.dispose();
      return { worstOffChain, worstTurn };
    };
    const aligned = await run('physics-aligned');
    const free = await run('physics');
    console.log(`chain under a 25 mm, 1.8 Hz head sway: physics-aligned bead ${aligned.worstOffChain.toExponential(2)} mm off the chain, turned up to ${(aligned.worstTurn / DEG).toFixed(1)} deg from its link; physics bead ${free.worstOffChain.toFixed(3)} mm off, turned ${(free.worstTurn / DEG).toFixed(1)} deg`);
    assert(aligned.worstOffChain < 1e-6, 'the aligned bone stays on the chain');
    assert(aligned.worstTurn > 1 * DEG, 'and turns with the simulation');
    assert(free.worstOffChain > aligned.worstOffChain, 'a physics body moves its bone where the solver puts it (the joints stretch a little)');
    assert(free.worstOffChain < 1, 'but the joint holds');
  });

  it('a rig that runs away is reset to its rest pose and reported once', async () => {
    const spec = pendulumSpec();
    // A joint whose linear y axis is free: the drop falls off the hook under gravity.
    spec.earring.rig.constraints[0].linear = { y: 'free' };
    const item = await earrings.create(earrings.validate(spec), hostFor(world));
    await item.setSize('a');
    const warnings = [];
    const warn = console.warn;
    console.warn = (...args) => warnings.push(args.join(' '));
    try {
      item.update(face(0, 0, 0));
      for (let i = 0; i < 180; i++) item.step(STEP);
    } finally {
      console.warn = warn;
    }
    const y = item.group.getObjectByName('left:drop').matrix.elements[13] - item.group.getObjectByName('left:hook').matrix.elements[13];
    console.log(`runaway: ${item.faults} resets in 3 s, ${warnings.length} warning: ${warnings[0]}`);
    assert(item.faults >= 2, 'reset each time it runs away');
    assertEqual(warnings.length, 1, 'reported once');
    assert(/ran away/.test(warnings[0]), 'says what happened');
    assert(Number.isFinite(y) && Math.abs(y) < 4 * 32 + 30, 'the drop is back near the lobe');
    item.dispose();
  });

  it('without the physics engine the earring still shows, hanging still, and the host hears asset-load-failed once', async () => {
    const item = await earrings.create(earrings.validate(pendulumSpec()), hostFor(() => createAmmoWorld({ wasmUrl: '/assets/ammo/missing.wasm' })));
    const warnings = [];
    const warn = console.warn;
    console.warn = (...args) => warnings.push(args.join(' '));
    try {
      await item.setSize('a');
    } finally {
      console.warn = warn;
    }
    const update = item.update(face(10, 0, 0));
    assert(update.matrix, 'shown');
    const errors = [];
    for (let i = 0; i < 30; i++) {
      try {
        item.step(STEP);
      } catch (e) {
        errors.push(e);
      }
    }
    assertEqual(errors.length, 1, 'one error for the host');
    assertEqual(errors[0].code, 'asset-load-failed');
    assertEqual(warnings.length, 1, 'one console warning');
    assertClose(Math.abs(angle(item)), 10 * DEG, 1e-9, 'hangs still along the head');
    const g = item.group.getObjectByName('left:drop');
    assert(g.children.length > 0 && item.physicsWorld === null, 'the pendant is drawn without a world');
    item.dispose();
  });
});
