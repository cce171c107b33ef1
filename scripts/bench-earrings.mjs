#!/usr/bin/env node
/**
 * Earrings physics cost and download (`node scripts/bench-earrings.mjs [--frames N] [--json OUT.json]`).
 *
 * Headless Chromium (scripts/bench-browser.mjs: the repository's static server, SwiftShader) loads the
 * built plugin (dist/earrings.js) and the ammo.js world (dist/physics.js, wasm from assets/ammo/; run
 * `npx rollup -c` and `npm run assets` first). A drop earring (the built-in rig: a hook that follows the
 * lobe, a pendant on a 6-DOF spring joint) is mounted as one earring and as a pair; a synthetic head sways
 * (20 mm sideways at 1.3 Hz, 6 degrees of roll at 0.7 Hz) with tracker frames at 30 Hz, and the item is
 * stepped at the host's fixed 1/60 s. "Physics ms per frame" is the time of one display frame's physics at
 * 60 Hz: the item's `step(1/60)` (kinematic targets, the world's 8 sub-steps, reading the bodies back into
 * the bone matrices), median and p95 over the measured frames after a warm-up.
 *
 * Download: gzip -9 sizes of what the first rigged earring fetches (the engine chunks that dist/physics.js
 * imports, the wasm) and of the plugin chunk itself (studs need only the latter).
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { REPO, chunks, openBenchPage } from './bench-browser.mjs';

const args = process.argv.slice(2);
const opt = (name, dflt) => {
  const i = args.indexOf(name);
  return i >= 0 ? args[i + 1] : dflt;
};
const FRAMES = Number(opt('--frames', 1200));
const WARMUP = 120;
const jsonOut = opt('--json', null);


function sizes() {
  const row = (name, bytes) => ({ name, bytes: bytes.length, gzip: gzipSync(bytes, { level: 9 }).length });
  const plugin = [...chunks('earrings.js')];
  const physics = [...chunks('physics.js')].filter((c) => !plugin.includes(c));
  const wasm = readFileSync(join(REPO, 'assets/ammo/ammo.wasm.wasm'));
  return {
    plugin: plugin.map((c) => row(`dist/${c}`, readFileSync(join(REPO, 'dist', c)))),
    physics: [...physics.map((c) => row(`dist/${c}`, readFileSync(join(REPO, 'dist', c)))), row('assets/ammo/ammo.wasm.wasm', wasm)],
  };
}

const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.floor(p * s.length))];
  return { median: q(0.5), p95: q(0.95), p99: q(0.99), max: s[s.length - 1], mean: s.reduce((a, b) => a + b, 0) / s.length, n: s.length };
};

const bench = await openBenchPage({ isolated: true });
try {
  const result = await bench.page.evaluate(async ({ frames, warmup }) => {
    const { default: earrings } = await import('/dist/earrings.js');
    const { createAmmoWorld } = await import('/dist/physics.js');
    const spec = (wear) => ({
      type: 'earrings', id: `bench-${wear}`, units: 'mm', wear, sizes: [{ id: 'm', dropLength: 40, width: 12 }],
      earring: { style: 'drop' },
    });
    const face = (t) => {
      const a = (6 * Math.PI / 180) * Math.sin(2 * Math.PI * 0.7 * t);
      const c = Math.cos(a), s = Math.sin(a);
      return { time: t * 1000, face: { pose: { rotation: [c, s, 0, s, -c, 0, 0, 0, -1], translation: { x: 20 * Math.sin(2 * Math.PI * 1.3 * t), y: 0, z: 500 } }, modelScale: 1 } };
    };
    const out = {};
    for (const wear of ['left', 'pair']) {
      const world = await createAmmoWorld({ wasmUrl: '/assets/ammo/ammo.wasm.wasm' });
      const host = {
        resolveAsset: (p) => p, loadGltf: () => Promise.reject(new Error('none')), signal: new AbortController().signal,
        occluders: { head: { enabled: true }, hands: { enabled: true }, add() {}, remove() {} },
        physics: () => Promise.resolve(world), fixedStep: 1 / 60,
      };
      const item = await earrings.create(earrings.validate(spec(wear)), host);
      await item.setSize('m');
      const times = [];
      for (let f = 0; f < frames + warmup; f++) {
        const t = f / 60;
        if (f % 2 === 0) item.update(face(t));
        const t0 = performance.now();
        item.step(1 / 60);
        const dt = performance.now() - t0;
        if (f >= warmup) times.push(dt);
      }
      out[wear] = { times, bodies: world.stats().bodies, faults: item.faults };
      item.dispose();
      world.dispose();
    }
    return out;
  }, { frames: FRAMES, warmup: WARMUP });
  const one = stats(result.left.times);
  const two = stats(result.pair.times);
  const dl = sizes();
  const kb = (n) => (n / 1024).toFixed(1);
  console.log(`Earrings physics per 60 Hz frame (one step of 1/60 s, 8 sub-steps), ${FRAMES} frames after ${WARMUP} warm-up, headless Chromium:`);
  console.log(`  one earring : median ${one.median.toFixed(3)} ms, p95 ${one.p95.toFixed(3)} ms (p99 ${one.p99.toFixed(3)}, max ${one.max.toFixed(1)}, mean ${one.mean.toFixed(3)}; ${result.left.bodies} bodies; ${result.left.faults} resets)`);
  console.log(`  two earrings: median ${two.median.toFixed(3)} ms, p95 ${two.p95.toFixed(3)} ms (p99 ${two.p99.toFixed(3)}, max ${two.max.toFixed(1)}, mean ${two.mean.toFixed(3)}; ${result.pair.bodies} bodies; ${result.pair.faults} resets)`);
  const total = (rows) => rows.reduce((a, r) => ({ bytes: a.bytes + r.bytes, gzip: a.gzip + r.gzip }), { bytes: 0, gzip: 0 });
  console.log('Download (gzip -9):');
  for (const r of [...dl.plugin, ...dl.physics]) console.log(`  ${r.name.padEnd(34)} ${kb(r.bytes).padStart(8)} KiB  gzip ${kb(r.gzip).padStart(7)} KiB`);
  const p = total(dl.plugin), ph = total(dl.physics);
  console.log(`  earrings plugin (studs: all they load)  gzip ${kb(p.gzip)} KiB; physics for a rigged earring: + gzip ${kb(ph.gzip)} KiB (${kb(ph.bytes)} KiB raw)`);
  if (jsonOut) writeFileSync(jsonOut, JSON.stringify({ one, two, download: dl }, null, 2));
} finally {
  await bench.close();
}
