#!/usr/bin/env node
/**
 * Calibration benchmark: `npm run bench:calibration`.
 * Generates seeded synthetic waving-hand sets across the camera range (test/synthetic/synthetic-hands.ts),
 * runs 'bundle' (ours) and 'planar' (the seed paper, opencv.js) on the same sets and prints a table.
 * Then times 30-view 'bundle' solves in headless Chromium when /usr/bin/chromium and playwright-core exist.
 *
 * Options (env): SETS (default 40), VIEWS (30), SEED (1), METHODS (bundle,planar), BUNDLE_OPTS (JSON options
 * for 'bundle'), CHROMIUM=0 to skip the browser timing. Also prints the honesty figures (truth within 2 sigma;
 * under-determined runs); frame acceptance on the real clips is scripts/bench-acceptance.mjs (ACCEPTANCE=0
 * skips it), run at the end of this script.
 */
import { build } from 'esbuild';
import { existsSync, mkdirSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const outDir = join(root, 'node_modules', '.cache', 'bench-calibration');
mkdirSync(outDir, { recursive: true });
const SETS = Number(process.env.SETS ?? 40);
const VIEWS = Number(process.env.VIEWS ?? 30);
const SEED = Number(process.env.SEED ?? 1);
const BUNDLE_OPTS = JSON.parse(process.env.BUNDLE_OPTS ?? '{}'); // extra solveIntrinsics options for 'bundle'
const METHODS = (process.env.METHODS ?? 'bundle,planar').split(',');

const entry = {
  contents: [
    "export { solveIntrinsics } from './src/calibration/solve-intrinsics.ts';",
    "export { syntheticCalibrationSet } from './test/synthetic/synthetic-hands.ts';",
  ].join('\n'),
  resolveDir: root,
  loader: 'ts',
  sourcefile: 'bench-entry.ts',
};
const esmFile = join(outDir, 'calibration.mjs');
await build({ stdin: entry, bundle: true, format: 'esm', platform: 'neutral', target: 'es2022', outfile: esmFile, external: ['@opencvjs/web'], logLevel: 'error' });
const { solveIntrinsics, syntheticCalibrationSet } = await import(pathToFileURL(esmFile).href);

const sets = [];
for (let k = 0; k < SETS; k++) sets.push(syntheticCalibrationSet({ seed: SEED + k, views: VIEWS }));

const median = (a) => {
  if (!a.length) return NaN;
  const s = a.slice().sort((x, y) => x - y);
  const m = Math.floor(s.length / 2);
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2;
};
const max = (a) => (a.length ? Math.max(...a) : NaN);

async function runMethod(method) {
  const errs = [];
  const ms = [];
  const stdRatio = [];
  let failures = 0;
  const failReasons = new Map();
  if (method === 'planar') {
    // Load opencv once, outside the timings (it is cached by the loader).
    const t0 = performance.now();
    await solveIntrinsics(sets[0].views, sets[0].imageSize, { method }).catch(() => {});
    console.log(`opencv.js load + first planar solve: ${(performance.now() - t0).toFixed(0)} ms`);
  } else {
    for (let w = 0; w < Math.min(3, sets.length); w++) await solveIntrinsics(sets[w].views, sets[w].imageSize, { method }).catch(() => {}); // JIT warm-up
  }
  for (const set of sets) {
    const t = performance.now();
    try {
      const r = await solveIntrinsics(set.views, set.imageSize, { method, ...(method === 'bundle' ? BUNDLE_OPTS : {}) });
      ms.push(performance.now() - t);
      const e = Math.abs(r.fx / set.truth.fx - 1) * 100;
      errs.push(e);
      if (r.fxStd > 0) stdRatio.push(Math.abs(r.fx - set.truth.fx) / r.fxStd);
    } catch (err) {
      ms.push(performance.now() - t);
      failures++;
      const key = err?.code ?? String(err);
      failReasons.set(key, (failReasons.get(key) ?? 0) + 1);
    }
  }
  return { method, errs, ms, failures, failReasons, stdRatio };
}

const t0 = performance.now();
const results = [];
for (const m of METHODS) results.push(await runMethod(m));
const pad = (s, n) => String(s).padStart(n);
console.log(`\n${SETS} synthetic sets x ${VIEWS} views (seed ${SEED}); cameras 640x480, 1280x720, 480x640, 720x1280; 50-95 deg HFOV; 1-3 px noise`);
console.log(`Node ${process.version}\n`);
console.log(`${'method'.padEnd(8)}${pad('median |fx err| %', 19)}${pad('p90 %', 8)}${pad('worst %', 9)}${pad('median ms', 11)}${pad('worst ms', 10)}${pad('failures', 10)}${pad('median |err|/fxStd', 20)}`);
for (const r of results) {
  const s = r.errs.slice().sort((a, b) => a - b);
  const p90 = s.length ? s[Math.min(s.length - 1, Math.floor(0.9 * s.length))] : NaN;
  console.log(
    `${r.method.padEnd(8)}${pad(median(r.errs).toFixed(2), 19)}${pad(p90.toFixed(2), 8)}${pad(max(r.errs).toFixed(2), 9)}${pad(median(r.ms).toFixed(0), 11)}${pad(max(r.ms).toFixed(0), 10)}${pad(r.failures, 10)}${pad(median(r.stdRatio).toFixed(2), 20)}`,
  );
  if (r.failures) console.log(`  failures: ${[...r.failReasons].map(([k, v]) => `${v} ${k}`).join(', ')}`);
}

// Honesty: how often the truth lies within 2 sigma of the result (failures count as outside), with the
// defaults (focal-length prior, shared landmark bias) and with both off (the solve's own covariance); and
// what an under-determined run (8 views, 3 px) gives: a plausible result or a 'Not enough tilt' rejection.
if (METHODS.includes('bundle')) {
  const coverage = async (opts) => {
    let inside = 0, runs = 0, rejected = 0;
    const z = [];
    for (const set of sets) {
      runs++;
      try {
        const r = await solveIntrinsics(set.views, set.imageSize, { ...BUNDLE_OPTS, ...opts });
        const zz = Math.abs(r.fx - set.truth.fx) / r.fxStd;
        z.push(zz);
        if (zz <= 2) inside++;
      } catch { rejected++; }
    }
    return { inside, runs, rejected, z };
  };
  console.log(`\nHonesty ('bundle', ${SETS} sets x ${VIEWS} views): truth within 2 sigma of fx`);
  for (const [label, opts] of [['defaults (focal prior + 2 % shared bias)', {}], ['prior and shared bias off', { focalPrior: false, sharedBiasStd: 0 }]]) {
    const c = await coverage(opts);
    const zs = c.z.slice().sort((a, b) => a - b);
    console.log(`  ${label.padEnd(42)} ${((100 * c.inside) / c.runs).toFixed(1)} % (${c.inside}/${c.runs}; ${c.rejected} rejected; median |err|/fxStd ${median(zs).toFixed(2)}, worst ${max(zs).toFixed(2)})`);
  }
  let plausible = 0, tilt = 0, covered = 0;
  const n = Math.min(SETS, 20);
  for (let k = 0; k < n; k++) {
    const set = syntheticCalibrationSet({ seed: SEED + 1000 + k, views: 8, pixelNoise: 3 });
    try {
      const r = await solveIntrinsics(set.views, set.imageSize, BUNDLE_OPTS);
      plausible++;
      if (Math.abs(r.fx - set.truth.fx) <= 2 * r.fxStd) covered++;
    } catch (e) {
      if (/Not enough tilt/.test(String(e?.message))) tilt++;
    }
  }
  console.log(`  under-determined (${n} sets x 8 views, 3 px): ${plausible} plausible results (truth within 2 sigma in ${covered}), ${tilt} 'Not enough tilt', ${n - plausible - tilt} other rejections`);
}
console.log(`\nNode part: ${((performance.now() - t0) / 1000).toFixed(1)} s`);

// Chromium timing of the default method.
const chromiumPath = '/usr/bin/chromium';
if (process.env.CHROMIUM !== '0' && existsSync(chromiumPath)) {
  let chromium;
  try {
    ({ chromium } = await import('playwright-core'));
  } catch {
    console.log('playwright-core not installed: Chromium timing skipped');
  }
  if (chromium) {
    const iife = join(outDir, 'calibration.iife.js');
    await build({ stdin: entry, bundle: true, format: 'iife', globalName: 'Calib', platform: 'browser', target: 'es2022', outfile: iife, external: ['@opencvjs/web'], logLevel: 'error' });
    const browser = await chromium.launch({
      executablePath: chromiumPath,
      args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
    });
    try {
      const page = await browser.newPage();
      await page.setContent('<!doctype html><title>bench</title>');
      await page.addScriptTag({ content: readFileSync(iife, 'utf8') });
      const n = Math.min(SETS, 20);
      const out = await page.evaluate(async ({ n, views, seed }) => {
        const C = globalThis.Calib;
        const sets = [];
        for (let k = 0; k < n; k++) sets.push(C.syntheticCalibrationSet({ seed: seed + k, views }));
        for (let w = 0; w < Math.min(3, sets.length); w++) await C.solveIntrinsics(sets[w].views, sets[w].imageSize).catch(() => {});
        const ms = [];
        const errs = [];
        for (const s of sets) {
          const t = performance.now();
          try {
            const r = await C.solveIntrinsics(s.views, s.imageSize);
            errs.push(Math.abs(r.fx / s.truth.fx - 1) * 100);
          } catch { /* counted in Node */ }
          ms.push(performance.now() - t);
        }
        return { ms, errs, ua: navigator.userAgent };
      }, { n, views: VIEWS, seed: SEED });
      const version = out.ua.match(/Chrome\/([\d.]+)/)?.[1] ?? '?';
      console.log(`\nChromium ${version} (headless), bundle, ${n} sets x ${VIEWS} views: median ${median(out.ms).toFixed(0)} ms, worst ${max(out.ms).toFixed(0)} ms (median |fx err| ${median(out.errs).toFixed(2)} %)`);
    } finally {
      await browser.close();
    }
  }
}

// Frame acceptance on the real clips (scripts/bench-acceptance.mjs), in its own process.
if (process.env.ACCEPTANCE !== '0') {
  const { spawnSync } = await import('node:child_process');
  spawnSync(process.execPath, [join(root, 'scripts/bench-acceptance.mjs')], { cwd: root, stdio: 'inherit' });
}
