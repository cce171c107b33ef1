// The ammo.js physics world (src/physics/ammo-world.ts) loaded for real: the built loader (dist/physics.js,
// `npx rollup -c`) dynamic-imports the engine chunk and instantiates its wasm from /assets/ammo/
// (`npm run assets`). Ground truths come from mechanics, not from the engine: a pendulum's period
// 2 pi sqrt(L / g), the lag of a hanging bob behind a pivot that moves, and the engine's own object count
// and heap for the frees.
import { assert, assertBetween, assertRejects } from './helpers/assert.js';
import { createAmmoWorld, loadAmmo } from '/dist/physics.js';
import { FixedStepper } from '/src/physics/fixed-step.ts';

const WASM_URL = '/assets/ammo/ammo.wasm.wasm';
const G = 9810; // mm/s^2
const L = 40; // mm
const STEP = 1 / 60;

/** A kinematic pivot and a 5 g sphere hung `L` mm below it on a 6-DOF joint (linear locked, angular free). */
function pendulum(world, thetaDeg = 20, pivotAt = { x: 0, y: 0, z: -300 }) {
  const th = (thetaDeg * Math.PI) / 180;
  const pivot = world.addBody({ kind: 'kinematic', shape: { kind: 'sphere', radius: 1 }, position: pivotAt });
  const offset = { x: L * Math.sin(th), y: -L * Math.cos(th), z: 0 };
  const bob = world.addBody({
    kind: 'dynamic',
    mass: 0.005,
    shape: { kind: 'sphere', radius: 2 },
    position: { x: pivotAt.x + offset.x, y: pivotAt.y + offset.y, z: pivotAt.z + offset.z },
  });
  const joint = world.addConstraint({
    bodyA: pivot,
    bodyB: bob,
    pivotA: { x: 0, y: 0, z: 0 },
    pivotB: { x: -offset.x, y: -offset.y, z: -offset.z },
    linearLower: { x: 0, y: 0, z: 0 },
    linearUpper: { x: 0, y: 0, z: 0 },
    angularLower: { x: 1, y: 1, z: 1 }, // lower > upper: free
    angularUpper: { x: -1, y: -1, z: -1 },
  });
  return { pivot, bob, joint };
}

/** Times (s) at which `xs` (sampled every `dt`) crosses zero, linearly interpolated. */
function zeroCrossings(xs, dt) {
  const out = [];
  for (let i = 1; i < xs.length; i++) {
    if ((xs[i - 1] < 0) !== (xs[i] < 0)) out.push((i - 1 + xs[i - 1] / (xs[i - 1] - xs[i])) * dt);
  }
  return out;
}

describe('ammo.js physics world', function () {
  this.timeout(120_000);

  it('swings a 40 mm pendulum released at 20 degrees with the period 2 pi sqrt(L/g) (within 5 %)', async () => {
    const t0 = performance.now();
    const world = await createAmmoWorld({ wasmUrl: WASM_URL });
    console.log(`first world (engine chunk imported, wasm fetched and instantiated): ${(performance.now() - t0).toFixed(0)} ms`);
    try {
      const { pivot, bob } = pendulum(world, 20);
      const p0 = pivot.position();
      const xs = [];
      let worstLength = 0;
      for (let i = 0; i < 4 / STEP; i++) {
        world.step(STEP);
        const p = bob.position();
        xs.push(p.x - p0.x);
        worstLength = Math.max(worstLength, Math.abs(Math.hypot(p.x - p0.x, p.y - p0.y, p.z - p0.z) - L));
      }
      const crossings = zeroCrossings(xs, STEP);
      assert(crossings.length >= 15, `expected >= 15 zero crossings in 4 s, got ${crossings.length}`);
      const period = (2 * (crossings[crossings.length - 1] - crossings[0])) / (crossings.length - 1);
      const truth = 2 * Math.PI * Math.sqrt(L / G);
      // the finite-amplitude period (the small-angle formula is 0.77 % short at 20 degrees), for the log
      const th = (20 * Math.PI) / 180;
      const truthLarge = truth * (1 + th ** 2 / 16 + (11 * th ** 4) / 3072);
      const amplitude = Math.max(...xs.slice(-30).map(Math.abs));
      console.log(`pendulum L=${L} mm: period ${(period * 1000).toFixed(1)} ms, 2pi sqrt(L/g) ${(truth * 1000).toFixed(1)} ms ` +
        `(${(((period - truth) / truth) * 100).toFixed(2)} %; finite-amplitude ${(truthLarge * 1000).toFixed(1)} ms), ` +
        `joint length error <= ${worstLength.toFixed(3)} mm, amplitude after 4 s ${amplitude.toFixed(2)} mm of ${(L * Math.sin(th)).toFixed(2)}`);
      assertBetween(period, truth * 0.95, truth * 1.05, 'period');
      assert(worstLength < 0.5, `the locked joint stretched by ${worstLength} mm`);
      assertBetween(amplitude, 0.8 * L * Math.sin(th), 1.05 * L * Math.sin(th), 'the swing neither dies out nor gains energy');
    } finally {
      world.dispose();
    }
  });

  it('moves the same from a 30 Hz and a 60 Hz display through FixedStepper (within 1 mm after 1 s)', async () => {
    async function run(displayHz) {
      const world = await createAmmoWorld({ wasmUrl: WASM_URL });
      try {
        const { pivot, bob } = pendulum(world, 20);
        const stepper = new FixedStepper(STEP, 5);
        let t = 0;
        let steps = 0;
        for (let frame = 0; frame < displayHz; frame++) {
          steps += stepper.advance(1 / displayHz, (dt) => {
            t += dt;
            // the head moves: the pivot follows a 10 mm, 1.5 Hz sway (set at the end time of each step)
            pivot.setTransform({ x: 10 * Math.sin(2 * Math.PI * 1.5 * t), y: 0, z: -300 });
            world.step(dt);
          });
        }
        return { position: bob.position(), steps };
      } finally {
        world.dispose();
      }
    }
    const a = await run(30);
    const b = await run(60);
    const d = Math.hypot(a.position.x - b.position.x, a.position.y - b.position.y, a.position.z - b.position.z);
    console.log(`30 Hz vs 60 Hz display after 1 s: ${a.steps} vs ${b.steps} steps, bob ${d.toFixed(4)} mm apart`);
    assert(Math.abs(a.steps - b.steps) <= 1, `steps ${a.steps} vs ${b.steps}`);
    assert(d < 1, `the bob ends ${d} mm apart`);
  });

  it('makes a hanging bob lag behind a pivot that moves sideways, then swing back past it', async () => {
    const world = await createAmmoWorld({ wasmUrl: WASM_URL });
    try {
      const { pivot, bob } = pendulum(world, 0, { x: 0, y: 0, z: -300 });
      for (let i = 0; i < 10; i++) world.step(STEP); // at rest
      assert(Math.abs(bob.position().x) < 1e-3, `a bob at rest drifted to x = ${bob.position().x}`);
      // the pivot moves +10 mm in x over 0.1 s (smooth start and stop), then holds
      const moveSteps = 6;
      let lagDuringMove = 0;
      for (let i = 1; i <= moveSteps; i++) {
        const s = i / moveSteps;
        pivot.setTransform({ x: 10 * (s - Math.sin(2 * Math.PI * s) / (2 * Math.PI)), y: 0, z: -300 });
        world.step(STEP);
        lagDuringMove = Math.min(lagDuringMove, bob.position().x - pivot.position().x);
      }
      let swingBack = -Infinity;
      for (let i = 0; i < 0.5 / STEP; i++) {
        world.step(STEP);
        swingBack = Math.max(swingBack, bob.position().x - pivot.position().x);
      }
      console.log(`pivot +10 mm in 0.1 s: bob lags by ${(-lagDuringMove).toFixed(2)} mm, then swings ${swingBack.toFixed(2)} mm past`);
      assert(lagDuringMove < -1, `the bob should trail the pivot (relative x < -1 mm), got ${lagDuringMove}`);
      assert(swingBack > 1, `the bob should swing past the stopped pivot (relative x > 1 mm), got ${swingBack}`);
      assert(bob.position().y < pivot.position().y - 30, 'the bob still hangs below the pivot');
    } finally {
      world.dispose();
    }
  });

  it('springs and dampers in physical units: period 2 pi sqrt(m/k) and damping ratio c / (2 sqrt(k m)), linear and angular', async () => {
    const world = await createAmmoWorld({ wasmUrl: WASM_URL, gravity: { x: 0, y: 0, z: 0 } });
    try {
      /** Peaks of a sampled signal: the damped period and the damping ratio from the logarithmic decrement. */
      const measure = (xs, dt) => {
        const peaks = [];
        for (let i = 1; i < xs.length - 1; i++) if (xs[i] > xs[i - 1] && xs[i] >= xs[i + 1] && xs[i] > 0) peaks.push([i * dt, xs[i]]);
        const n = peaks.length - 1;
        const delta = Math.log(peaks[0][1] / peaks[n][1]) / n;
        return { peaks: peaks.length, period: (peaks[n][0] - peaks[0][0]) / n, measured: delta / Math.sqrt(4 * Math.PI ** 2 + delta ** 2) };
      };
      const m = 0.01; // kg
      const r = 3; // mm
      const results = [];
      for (const zeta of [0, 0.1]) {
        // linear: x free within +-10 mm on a 0.05 N/mm spring (50 N/m), released 3 mm out
        const k = 0.05;
        const c = (zeta * 2 * Math.sqrt(k * 1000 * m)) / 1000; // N s/mm
        const anchor = world.addBody({ kind: 'kinematic', shape: { kind: 'sphere', radius: 1 }, position: { x: 0, y: 0, z: -300 } });
        const bead = world.addBody({ kind: 'dynamic', mass: m, shape: { kind: 'sphere', radius: r }, position: { x: 0, y: 0, z: -300 } });
        world.addConstraint({
          bodyA: anchor, bodyB: bead, pivotA: { x: 0, y: 0, z: 0 }, pivotB: { x: 0, y: 0, z: 0 },
          linearLower: { x: -10, y: 0, z: 0 }, linearUpper: { x: 10, y: 0, z: 0 },
          stiffness: [k, 0, 0, 0, 0, 0], damping: [c, 0, 0, 0, 0, 0],
        });
        bead.setTransform({ x: 3, y: 0, z: -300 });
        const xs = [];
        for (let i = 0; i < 240; i++) {
          world.step(STEP / 4);
          xs.push(bead.position().x);
        }
        const w0 = Math.sqrt((k * 1000) / m);
        results.push({ axis: 'linear', zeta, truth: (2 * Math.PI) / (w0 * Math.sqrt(1 - zeta ** 2)), ...measure(xs, STEP / 4) });
        world.remove(anchor);
        world.remove(bead);
      }
      for (const zeta of [0, 0.1]) {
        // angular: a 3 mm, 10 g bead turning about z (within +-1 rad) on a 0.005 N mm/rad spring, released at 0.3 rad
        const k = 0.005;
        const inertia = 0.4 * m * (r / 1000) ** 2; // kg m^2
        const c = zeta * 2 * Math.sqrt(k * 1e-3 * inertia) * 1e3; // N mm s/rad
        const anchor = world.addBody({ kind: 'kinematic', shape: { kind: 'sphere', radius: 1 }, position: { x: 0, y: 0, z: -300 } });
        const bead = world.addBody({ kind: 'dynamic', mass: m, shape: { kind: 'sphere', radius: r }, position: { x: 0, y: 0, z: -300 } });
        world.addConstraint({
          bodyA: anchor, bodyB: bead, pivotA: { x: 0, y: 0, z: 0 }, pivotB: { x: 0, y: 0, z: 0 },
          angularLower: { x: 0, y: 0, z: -1 }, angularUpper: { x: 0, y: 0, z: 1 },
          stiffness: [0, 0, 0, 0, 0, k], damping: [0, 0, 0, 0, 0, c],
        });
        bead.setTransform({ x: 0, y: 0, z: -300 }, [0, 0, Math.sin(0.15), Math.cos(0.15)]);
        const angles = [];
        for (let i = 0; i < 150; i++) {
          world.step(STEP);
          const q = bead.quaternion();
          angles.push(2 * Math.atan2(q[2], q[3]));
        }
        const w0 = Math.sqrt((k * 1e-3) / inertia);
        results.push({ axis: 'angular', zeta, truth: (2 * Math.PI) / (w0 * Math.sqrt(1 - zeta ** 2)), ...measure(angles, STEP) });
        world.remove(anchor);
        world.remove(bead);
      }
      for (const e of results) {
        console.log(`${e.axis} spring, damping ratio ${e.zeta}: period ${(e.period * 1000).toFixed(1)} ms (truth ${(e.truth * 1000).toFixed(1)}), ` +
          `damping ratio measured ${e.measured.toFixed(4)} over ${e.peaks} peaks`);
        assert(e.peaks >= 3, `${e.axis}: ${e.peaks} peaks`);
        assertBetween(e.period, e.truth * 0.98, e.truth * 1.02, `${e.axis} period`);
      }
      const [l0, l1, a0, a1] = results;
      assert(l0.measured < 0.005 && a0.measured < 0.005, `undamped springs keep their energy (measured ratios ${l0.measured}, ${a0.measured})`);
      assertBetween(l1.measured, 0.09, 0.11, 'linear damping ratio (0.1)');
      assertBetween(a1.measured, 0.09, 0.11, 'angular damping ratio (0.1)');
    } finally {
      world.dispose();
    }
  });

  it('frees every engine object it created, and 50 worlds created and disposed do not grow the heap', async () => {
    const ammo = await loadAmmo({ wasmUrl: WASM_URL });
    const build = (world) => {
      const parts = [];
      for (let i = 0; i < 5; i++) parts.push(pendulum(world, 10 + i, { x: 30 * i, y: 0, z: -300 }));
      world.addBody({ kind: 'dynamic', mass: 0.01, shape: { kind: 'box', halfExtents: { x: 3, y: 2, z: 1 } }, position: { x: 0, y: -80, z: -300 } });
      world.addBody({ kind: 'kinematic', shape: { kind: 'capsule', radius: 2, height: 6 }, position: { x: 0, y: -120, z: -300 } });
      for (let i = 0; i < 10; i++) world.step(STEP);
      return parts;
    };

    const world = await createAmmoWorld({ wasmUrl: WASM_URL });
    const parts = build(world);
    const before = world.stats();
    assert(before.created > 0 && before.live === before.created - before.destroyed, JSON.stringify(before));
    assert(before.bodies === 12 && before.constraints === 5, JSON.stringify(before));
    // invalid arguments throw invalid-argument before the engine allocates anything
    const codeOf = (fn) => {
      try {
        fn();
      } catch (e) {
        return e.code;
      }
      return null;
    };
    const badJoint = { bodyA: parts[2].pivot, bodyB: parts[2].bob, pivotA: { x: 0, y: 0, z: 0 }, pivotB: { x: 0, y: 0, z: 0 }, stiffness: [0, 0, 0, -1, 0, 0] };
    assert(codeOf(() => world.addConstraint(badJoint)) === 'invalid-argument', 'a negative stiffness is refused');
    assert(codeOf(() => world.addBody({ kind: 'dynamic', shape: { kind: 'sphere', radius: 1 }, position: { x: 0, y: 0, z: 0 } })) === 'invalid-argument', 'a dynamic body needs a mass');
    assert(codeOf(() => world.addBody({ kind: 'dynamic', mass: 1, shape: { kind: 'box', halfExtents: { x: 1, y: 0, z: 1 } }, position: { x: 0, y: 0, z: 0 } })) === 'invalid-argument', 'a flat box is refused');
    assert(world.stats().created === before.created, `refused calls allocated ${world.stats().created - before.created} engine objects`);
    // removing a pendulum's bob frees its body, motion state, shape and the joint on it
    world.remove(parts[0].bob);
    const afterRemove = world.stats();
    assert(afterRemove.destroyed - before.destroyed === 4, `remove(bob) freed ${afterRemove.destroyed - before.destroyed} objects, expected 4`);
    assert(afterRemove.constraints === 4 && afterRemove.bodies === 11, JSON.stringify(afterRemove));
    world.remove(parts[1].joint);
    assert(world.stats().destroyed - afterRemove.destroyed === 1, 'remove(joint) frees the joint');
    world.dispose();
    const after = world.stats();
    console.log(`engine objects: ${after.created} created, ${after.destroyed} destroyed`);
    assert(after.live === 0 && after.destroyed === after.created, `after dispose: ${JSON.stringify(after)}`);
    let threw = false;
    try {
      world.step(STEP);
    } catch (e) {
      threw = e.name === 'TryOnError';
    }
    assert(threw, 'a disposed world refuses to step');

    // heap: where a fresh 1 MB block lands (ammo.js exports malloc, not free: each probe keeps its block).
    // The allocator reuses freed memory, so after worlds that freed everything the next probe lands about
    // one block above the last one; leaked worlds push it further up.
    const BLOCK = 1 << 20;
    const probe = () => ammo._malloc(BLOCK);
    const cycle = async (dispose) => {
      const w = await createAmmoWorld({ wasmUrl: WASM_URL });
      build(w);
      if (dispose) w.dispose();
    };
    await cycle(true);
    const heap0 = ammo.HEAP8.length;
    const probe0 = probe();
    for (let i = 0; i < 50; i++) await cycle(true);
    const probe1 = probe();
    const grown = probe1 - probe0 - BLOCK;
    const heapGrown = ammo.HEAP8.length - heap0;
    // control: the probe sees a leak (worlds never disposed)
    for (let i = 0; i < 3; i++) await cycle(false);
    const leaked = probe() - probe1 - BLOCK;
    console.log(`50 worlds created and disposed: probe moved ${grown} bytes, heap ${heap0} -> ${heap0 + heapGrown} bytes; ` +
      `3 worlds not disposed move it ${leaked} bytes`);
    assert(grown <= 64 * 1024, `the heap's free space moved up by ${grown} bytes after 50 worlds`);
    assert(heapGrown <= 2 * BLOCK, `the wasm heap grew by ${heapGrown} bytes (the two probes take ${2 * BLOCK})`);
    assert(leaked > 64 * 1024, `control: undisposed worlds should move the probe by more than the bound (moved ${leaked})`);
  });

  it('steps 10 bodies fast enough for a frame budget', async () => {
    const world = await createAmmoWorld({ wasmUrl: WASM_URL });
    try {
      // a chain: a kinematic anchor and 10 dynamic links of 4 mm, each on a 6-DOF joint with angular springs
      const anchor = world.addBody({ kind: 'kinematic', shape: { kind: 'sphere', radius: 1 }, position: { x: 0, y: 0, z: -300 } });
      let prev = anchor;
      for (let i = 1; i <= 10; i++) {
        const link = world.addBody({ kind: 'dynamic', mass: 0.001, shape: { kind: 'capsule', radius: 0.8, height: 2.4 }, position: { x: 0, y: -4 * i, z: -300 }, angularDamping: 0.2 });
        world.addConstraint({
          bodyA: prev, bodyB: link, pivotA: { x: 0, y: i === 1 ? 0 : -2, z: 0 }, pivotB: { x: 0, y: 2, z: 0 },
          angularLower: { x: -1, y: -0.5, z: -1 }, angularUpper: { x: 1, y: 0.5, z: 1 },
          stiffness: [0, 0, 0, 0.05, 0.05, 0.05],
        });
        prev = link;
      }
      for (let i = 0; i < 30; i++) world.step(STEP); // warm-up (JIT)
      const n = 600;
      const t0 = performance.now();
      for (let i = 0; i < n; i++) {
        anchor.setTransform({ x: 10 * Math.sin(i / 20), y: 0, z: -300 }); // the head sways
        world.step(STEP);
      }
      const ms = (performance.now() - t0) / n;
      const tip = prev.position();
      console.log(`10 dynamic bodies, 10 joints: ${ms.toFixed(3)} ms per 1/60 s step (8 sub-steps of 1/480 s, 30 solver iterations); chain tip at y = ${tip.y.toFixed(1)} mm`);
      assert(Number.isFinite(tip.x) && tip.y < -20, `the chain hangs (tip ${JSON.stringify(tip)})`);
      assert(ms < 4, `${ms} ms per step`);
    } finally {
      world.dispose();
    }
  });

  it('rejects a missing wasm with asset-load-failed naming the URL', async () => {
    const url = new URL('/assets/ammo/no-such-engine.wasm', location.href).href;
    const err = await assertRejects(() => createAmmoWorld({ wasmUrl: '/assets/ammo/no-such-engine.wasm' }), /asset-load-failed/);
    assert(err.name === 'TryOnError', `a TryOnError, got ${err.name}: ${err.message}`);
    assert(err.code === 'asset-load-failed', `code ${err.code}`);
    assert(err.url === url, `url ${err.url}, expected ${url}`);
    assert(err.message.includes(url), `the message names the URL: ${err.message}`);
    // a failure is not cached: the right URL still loads afterwards
    const world = await createAmmoWorld({ wasmUrl: WASM_URL });
    world.dispose();
  });
});
