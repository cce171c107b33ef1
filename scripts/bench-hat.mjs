#!/usr/bin/env node
/**
 * Hat item cost and download (`node scripts/bench-hat.mjs [--frames N] [--json OUT.json]`).
 *
 * Headless Chromium (scripts/bench-browser.mjs: the repository's static server, SwiftShader) loads the
 * built plugin (dist/hat.js; run `npx rollup -c` first). A fedora and a beanie are created with a host
 * stub and sized; a synthetic head turns (yaw +/- 45 degrees at 0.4 Hz, 10 degrees of pitch at 0.9 Hz, 20 mm
 * sideways) and each tracker frame calls the item's `update(frame)`: the hat's placement on the hat line,
 * its scene matrix and its occluder's, the head-circumference estimate and the size advice. "ms per frame"
 * is that call's time (timed over batches of 25 frames), median and p95 of the batches after a warm-up (no physics: a hat has no step). setSize (building
 * the meshes) is timed apart, once per size.
 *
 * Download: gzip -9 of dist/hat.js and the chunks it imports that the page does not already load with the
 * plugin entry (dist/plugin.js).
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
const FRAMES = Number(opt('--frames', 3000));
const WARMUP = 200;
const jsonOut = opt('--json', null);

const row = (name) => {
  const bytes = readFileSync(join(REPO, 'dist', name));
  return { name: `dist/${name}`, bytes: bytes.length, gzip: gzipSync(bytes, { level: 9 }).length };
};
const shared = chunks('plugin.js');
const own = [...chunks('hat.js')].filter((c) => c === 'hat.js' || !shared.has(c));

const stats = (xs) => {
  const s = [...xs].sort((a, b) => a - b);
  const q = (p) => s[Math.min(s.length - 1, Math.floor(p * s.length))];
  return { median: q(0.5), p95: q(0.95), mean: s.reduce((a, b) => a + b, 0) / s.length, n: s.length };
};

const bench = await openBenchPage({ isolated: true });
try {
  const result = await bench.page.evaluate(async ({ frames, warmup }) => {
    const { default: hat } = await import('/dist/hat.js');
    const specs = {
      fedora: { type: 'hat', id: 'bench-fedora', sizeSystem: 'us', sizes: [{ id: 's', size: '6 7/8' }, { id: 'm', size: '7 1/8' }, { id: 'l', size: '7 5/8' }], defaultSize: 'm', hat: { shape: 'fedora' } },
      beanie: { type: 'hat', id: 'bench-beanie', sizes: [{ id: 'm', system: 'letter', size: 'M' }, { id: 'l', system: 'letter', size: 'L' }], hat: { shape: 'beanie' } },
    };
    const rot = (yaw, pitch) => {
      // Frontal (canonical z towards the camera) turned by yaw about y, then pitch about x.
      const cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
      const ry = [cy, 0, sy, 0, 1, 0, -sy, 0, cy];
      const rx = [1, 0, 0, 0, cp, -sp, 0, sp, cp];
      const m = (a, b) => [0, 1, 2].flatMap((i) => [0, 1, 2].map((j) => a[i * 3] * b[j] + a[i * 3 + 1] * b[3 + j] + a[i * 3 + 2] * b[6 + j]));
      return m([1, 0, 0, 0, -1, 0, 0, 0, -1], m(ry, rx));
    };
    const frame = (t) => ({
      time: t * 1000,
      intrinsics: { fx: 600, fy: 600, cx: 320, cy: 240 }, intrinsicsSource: 'prior', imageSize: { width: 640, height: 480 },
      scale: { source: 'iris', expectedError: 0.043 },
      face: {
        pose: { rotation: rot((45 * Math.PI / 180) * Math.sin(2 * Math.PI * 0.4 * t), (10 * Math.PI / 180) * Math.sin(2 * Math.PI * 0.9 * t)), translation: { x: 20 * Math.sin(2 * Math.PI * 1.1 * t), y: -30, z: 550 } },
        modelScale: 0.98,
      },
      hands: [], segmentation: null, body: null,
    });
    const out = {};
    for (const [name, spec] of Object.entries(specs)) {
      const host = {
        resolveAsset: (p) => p, loadGltf: () => Promise.reject(new Error('none')), signal: new AbortController().signal,
        occluders: { head: { enabled: true }, hands: { enabled: true }, add() {}, remove() {} },
        physics: () => Promise.reject(new Error('none')), fixedStep: 1 / 60,
      };
      const product = hat.validate(spec);
      const item = await hat.create(product, host);
      const build = [];
      for (const s of product.sizes) { const t0 = performance.now(); await item.setSize(s.id); build.push(performance.now() - t0); }
      const times = [];
      let visible = 0;
      // Timed in batches of BATCH frames (performance.now() ticks at 5 us here, above one update's cost):
      // each sample is a batch's time over BATCH.
      const BATCH = 25;
      const states = Array.from({ length: frames + warmup }, (_, f) => frame(f / 30));
      for (let f = 0; f + BATCH <= frames + warmup; f += BATCH) {
        const t0 = performance.now();
        for (let k = f; k < f + BATCH; k++) if (item.update(states[k]).matrix) visible++;
        const dt = (performance.now() - t0) / BATCH;
        if (f >= warmup) times.push(dt);
      }
      out[name] = { times, build, visible };
      item.dispose();
    }
    return out;
  }, { frames: FRAMES, warmup: WARMUP });
  const kb = (n) => (n / 1024).toFixed(1);
  console.log(`Hat item per tracker frame (update: placement, matrices, head estimate, advice), ${FRAMES} frames after ${WARMUP} warm-up, headless Chromium:`);
  const summary = {};
  for (const [name, r] of Object.entries(result)) {
    const s = stats(r.times);
    summary[name] = { ...s, buildMs: r.build };
    console.log(`  ${name.padEnd(7)}: median ${s.median.toFixed(4)} ms, p95 ${s.p95.toFixed(4)} ms (mean ${s.mean.toFixed(4)}; ${s.n} batches of 25; drawn ${r.visible} of ${FRAMES + WARMUP}); setSize ${r.build.map((b) => b.toFixed(1)).join(' / ')} ms`);
  }
  const rows = own.map(row);
  console.log('Download (gzip -9), beyond truesize-tryon/plugin:');
  for (const r of rows) console.log(`  ${r.name.padEnd(34)} ${kb(r.bytes).padStart(8)} KiB  gzip ${kb(r.gzip).padStart(7)} KiB`);
  if (jsonOut) writeFileSync(jsonOut, JSON.stringify({ summary, download: rows }, null, 2));
} finally {
  await bench.close();
}
