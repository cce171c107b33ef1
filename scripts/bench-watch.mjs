#!/usr/bin/env node
// Watch: per-frame cost of the wrist skeleton and of the whole placement, and the watch entry's download
// (`node scripts/bench-watch.mjs [--runs N]`; Node, the SDK's own modules, a few seconds).
//
// src/items/watch/skeleton.ts is bundled with esbuild (so the bench runs the SDK's own code) and timed on
// 256 x 256 ROIs of a 640 x 480 confidence mask (0-255):
//   - arm:   a forearm tapering from 60 to 44 px wide with a palm, four fingers and a thumb at 30 degrees,
//            the wrist at the ROI's centre (the test's arm, test/unit/watch-skeleton.test.ts);
//   - blob:  a filled ellipse 220 x 180 px (the deepest erosion: the most Zhang-Suen iterations);
//   - noise: every pixel person with probability 0.5 (seeded; the most skeleton and the most branches).
// For each: binarize + thinZhangSuen (classic) and binarize + skeletonize (Zhang-Suen keeping isolated 2x2
// squares, then removeStaircases: what the watch runs), median and p95 ms over N runs after a warm-up;
// the textbook Zhang-Suen (whole image every subiteration, as in the test) on the same input for the
// side-by-side ratio. Then, on the arm, walkSkeleton + pickTryOnPoint + crossSectionWidth, and the result
// against the drawn truth (try-on point behind the wrist, tangent error, wrist width error). Then the
// plugin's whole per-frame pipeline on that arm (readSkeleton: ROI, thinning, walk, the walk on to the
// offset with a 3D lift per step, the cross-section, the placement) for a flat hand 450 mm away, and the
// watch instance's update (the wrist's median, the advice, the matrices). The segmentation itself runs in
// the worker: its ms per frame are bench-trackers' (face + hands + segmentation). Download: gzip -9 of
// dist/watch.js and the chunks it imports that the plugin entry does not (run `npx rollup -c` first).
import { build } from 'esbuild';
import { mkdirSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';
import { ownChunksGzip, timeRuns } from './bench-browser.mjs';

const root = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const argv = process.argv.slice(2);
const runsArg = argv.indexOf('--runs');
const RUNS = runsArg >= 0 ? Number(argv[runsArg + 1]) : 200;
const WARMUP = 20;
const REF_RUNS = Math.max(3, Math.round(RUNS / 20));

const outDir = join(root, 'node_modules', '.cache', 'bench-watch-thinning');
mkdirSync(outDir, { recursive: true });
const esmFile = join(outDir, 'skeleton.mjs');
await build({
  entryPoints: [join(root, 'src/items/watch/skeleton.ts')],
  bundle: true, format: 'esm', platform: 'neutral', target: 'es2022', outfile: esmFile, logLevel: 'error',
});
const sk = await import(pathToFileURL(esmFile).href);

// ------------------------------------------------------------------------------------------- inputs
const MW = 640, MH = 480;

function mulberry32(seed) {
  let s = seed >>> 0;
  return () => {
    s = (s + 0x6d2b79f5) >>> 0;
    let t = s;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function segDist(x, y, ax, ay, bx, by) {
  const vx = bx - ax, vy = by - ay;
  const t = Math.max(0, Math.min(1, ((x - ax) * vx + (y - ay) * vy) / (vx * vx + vy * vy || 1)));
  return Math.hypot(x - ax - t * vx, y - ay - t * vy);
}

/** The test's arm: forearm half-width 30 -> 22 px over 150 px, palm, fingers, thumb; 21 landmarks. */
function arm(deg, wrist) {
  const d = { x: Math.cos((deg * Math.PI) / 180), y: Math.sin((deg * Math.PI) / 180) }, n = { x: -d.y, y: d.x };
  const at = (t, s) => ({ x: wrist.x + t * d.x + s * n.x, y: wrist.y + t * d.y + s * n.y });
  const radiusAt = (t) => (t >= 0 ? 22 : 22 + 8 * Math.min(1, -t / 150));
  const rot = (v, a) => ({ x: v.x * Math.cos(a) - v.y * Math.sin(a), y: v.x * Math.sin(a) + v.y * Math.cos(a) });
  const fingers = [-24, -8, 8, 24].map((o, k) => ({ base: at(66, o), dir: rot(d, ((k - 1.5) * 6 * Math.PI) / 180), len: 44, half: 6 }));
  const thumb = { base: at(18, 24), dir: rot(d, (55 * Math.PI) / 180), len: 46, half: 7.5 };
  const data = new Uint8Array(MW * MH);
  for (let y = 0; y < MH; y++) {
    for (let x = 0; x < MW; x++) {
      const t = (x - wrist.x) * d.x + (y - wrist.y) * d.y, s = (x - wrist.x) * n.x + (y - wrist.y) * n.y;
      let best = -Infinity;
      if (t <= 12) best = radiusAt(t) - Math.abs(s);
      best = Math.max(best, (1 - Math.hypot((t - 38) / 40, s / 33)) * 33);
      for (const f of [...fingers, thumb]) best = Math.max(best, f.half - segDist(x, y, f.base.x, f.base.y, f.base.x + f.dir.x * f.len, f.base.y + f.dir.y * f.len));
      data[y * MW + x] = Math.round(255 * Math.max(0, Math.min(1, 0.5 + best)));
    }
  }
  const landmarks = [{ ...wrist }];
  for (const f of [thumb, ...fingers]) {
    const fr = f === thumb ? [0, 0.3, 0.65, 0.98] : [0.02, 0.35, 0.65, 0.98];
    const pts = fr.map((q) => ({ x: f.base.x + f.dir.x * f.len * q, y: f.base.y + f.dir.y * f.len * q }));
    if (f === thumb) pts[0] = at(14, 16);
    landmarks.push(...pts);
  }
  return { mask: { width: MW, height: MH, data }, landmarks, wrist, dir: d, radiusAt };
}

const wrist = { x: 320, y: 240 };
const roi = { x: wrist.x - 128, y: wrist.y - 128, width: 256, height: 256 };
const theArm = arm(30, wrist);
const blob = { width: MW, height: MH, data: new Uint8Array(MW * MH) };
for (let y = 0; y < MH; y++) for (let x = 0; x < MW; x++) blob.data[y * MW + x] = ((x - 320) / 110) ** 2 + ((y - 240) / 90) ** 2 <= 1 ? 255 : 0;
const noise = { width: MW, height: MH, data: new Uint8Array(MW * MH) };
const rand = mulberry32(15);
for (let i = 0; i < MW * MH; i++) noise.data[i] = rand() < 0.5 ? 255 : 0;

// ---------------------------------------------------------------------------------------- reference
/** The test's textbook Zhang-Suen: whole image every subiteration, outside = background. */
function referenceZhangSuen(src, w, h) {
  const img = Uint8Array.from(src, (v) => (v ? 1 : 0));
  const at = (x, y) => (x >= 0 && y >= 0 && x < w && y < h ? img[y * w + x] : 0);
  let changed = true;
  while (changed) {
    changed = false;
    for (const step of [1, 2]) {
      const del = [];
      for (let y = 0; y < h; y++) {
        for (let x = 0; x < w; x++) {
          if (!img[y * w + x]) continue;
          const P = [at(x, y - 1), at(x + 1, y - 1), at(x + 1, y), at(x + 1, y + 1), at(x, y + 1), at(x - 1, y + 1), at(x - 1, y), at(x - 1, y - 1)];
          const B = P.reduce((a, b) => a + b, 0);
          let A = 0;
          for (let k = 0; k < 8; k++) if (P[k] === 0 && P[(k + 1) % 8] === 1) A++;
          if (B < 2 || B > 6 || A !== 1) continue;
          if (step === 1 && (P[0] * P[2] * P[4] || P[2] * P[4] * P[6])) continue;
          if (step === 2 && (P[0] * P[2] * P[6] || P[0] * P[4] * P[6])) continue;
          del.push(y * w + x);
        }
      }
      for (const p of del) img[p] = 0;
      if (del.length) changed = true;
    }
  }
  return img;
}

// ------------------------------------------------------------------------------------------- timing
const time = (fn, runs, warmup = WARMUP) => timeRuns(fn, runs, warmup);
const f = (x) => x.toFixed(3).padStart(8);
const count = (a) => a.reduce((s, v) => s + v, 0);

console.log(`Watch wrist skeleton, Node ${process.version}, 256 x 256 ROIs of a ${MW} x ${MH} mask: ms per frame, median / p95 of ${RUNS} runs (textbook reference: ${REF_RUNS} runs)`);
console.log(`  ${'mask'.padEnd(7)}${'fg px'.padStart(7)}${'skel px'.padStart(9)}   ${'binarize+ZS'.padStart(18)}   ${'binarize+skeletonize'.padStart(21)}   ${'textbook ZS'.padStart(11)}  ratio  same`);
for (const [name, mask] of [['arm', theArm.mask], ['blob', blob], ['noise', noise]]) {
  const bin = sk.binarize(mask, roi);
  const fg = count(bin.data);
  const classic = sk.thinZhangSuen(Uint8Array.from(bin.data), bin.width, bin.height);
  const skel = sk.skeletonize(Uint8Array.from(bin.data), bin.width, bin.height);
  const zs = time(() => { const b = sk.binarize(mask, roi); sk.thinZhangSuen(b.data, b.width, b.height); }, RUNS);
  const full = time(() => { const b = sk.binarize(mask, roi); sk.skeletonize(b.data, b.width, b.height); }, RUNS);
  let ref = null;
  const refT = time(() => { ref = referenceZhangSuen(bin.data, bin.width, bin.height); }, REF_RUNS, 1);
  const same = ref.every((v, i) => v === classic[i]);
  console.log(`  ${name.padEnd(7)}${String(fg).padStart(7)}${String(count(skel)).padStart(9)}   ${f(zs.median)} /${f(zs.p95)}   ${f(full.median)} / ${f(full.p95)}     ${f(refT.median)}  ${(refT.median / zs.median).toFixed(0).padStart(4)}x  ${same ? 'yes' : 'NO'}`);
}

// Walk, pick, cross-section on the arm (the skeleton computed once; these run after it every frame).
const armBin = sk.binarize(theArm.mask, roi);
sk.skeletonize(armBin.data, armBin.width, armBin.height);
let walk = null, pick = null, cs = null;
const rest = time(() => {
  walk = sk.walkSkeleton(armBin, wrist, { searchRadius: 15 });
  pick = sk.pickTryOnPoint(walk.paths, theArm.landmarks, { minDistance: 30 });
  cs = sk.crossSectionWidth(theArm.mask, pick.point, pick.tangent);
}, RUNS);
const d = theArm.dir;
const tBack = (pick.point.x - wrist.x) * d.x + (pick.point.y - wrist.y) * d.y;
const off = -(pick.point.x - wrist.x) * d.y + (pick.point.y - wrist.y) * d.x;
const tanErr = (Math.acos(Math.min(1, -(pick.tangent.x * d.x + pick.tangent.y * d.y))) * 180) / Math.PI;
const truth = 2 * theArm.radiusAt(tBack);
console.log(`  arm: walkSkeleton + pickTryOnPoint + crossSectionWidth ${f(rest.median).trim()} / ${f(rest.p95).trim()} ms (${walk.paths.length} paths, ${count(walk.paths.map((p) => p.length))} path px)`);
console.log(`       try-on point ${(-tBack).toFixed(1)} px behind the wrist (${pick.distanceAlong.toFixed(1)} px along the skeleton, ${off.toFixed(2)} px off the centre line), tangent ${tanErr.toFixed(2)} deg off the arm; wrist width ${cs.width.toFixed(2)} px vs ${truth.toFixed(2)} drawn (${(cs.width - truth >= 0 ? '+' : '') + (cs.width - truth).toFixed(2)} px)`);

// ------------------------------------------------------------------------------ the whole placement
const pluginFile = join(outDir, 'watch.mjs');
await build({
  entryPoints: [join(root, 'src/items/watch/index.ts')],
  bundle: true, format: 'esm', platform: 'node', target: 'es2022', outfile: pluginFile, logLevel: 'error', external: ['three'],
});
const watchPlugin = await import(pathToFileURL(pluginFile).href);
const K = { fx: 600, fy: 600, cx: 319.5, cy: 239.5, width: MW, height: MH };
// A flat hand facing the camera at 450 mm: the landmarks back-projected (its joints project onto them).
const joints = theArm.landmarks.map((p) => ({ x: ((p.x - K.cx) / K.fx) * 450, y: ((p.y - K.cy) / K.fy) * 450, z: 450 }));
const hand = { id: 1, handedness: 'Left', score: 1, landmarks: theArm.landmarks, worldLandmarks: joints, pose: null, joints, scale: { source: 'prior', factor: 1, expectedError: 0.07 } };
const frame = { time: 0, intrinsics: K, intrinsicsSource: 'prior', scale: { source: 'iris', expectedError: 0.043 }, imageSize: { width: MW, height: MH }, face: null, hands: [hand], segmentation: theArm.mask, body: null };
let reading = null;
const pipeline = time(() => { reading = watchPlugin.readSkeleton(theArm.mask, hand, frame, 18); }, RUNS);
const product = watchPlugin.default.validate({ type: 'watch', id: 'bench', hand: 'left', sizes: [{ id: 'm', strap: { min: 150, max: 190 } }], case: { diameter: 40 } });
const host = { signal: new AbortController().signal, resolveAsset: (u) => u, loadGltf: async () => { throw new Error('no glTF'); }, occluders: { head: false, hands: false, add() {}, remove() {} }, physics: async () => { throw new Error('no physics'); }, fixedStep: 1 / 60 };
const instance = await watchPlugin.default.create(product, host);
await instance.setSize('m');
const update = time(() => instance.update({ ...frame, time: frame.time++ }), RUNS);
console.log(`  watch per frame (main thread, a 640 x 480 mask): readSkeleton ${f(pipeline.median).trim()} / ${f(pipeline.p95).trim()} ms; the item's update (placement, wrist median, advice, matrices) ${f(update.median).trim()} / ${f(update.p95).trim()} ms`);
console.log(`       try-on point ${reading ? `${reading.placement.distance.toFixed(1)} mm up the arm, width ${reading.widthPx?.toFixed(1)} px` : 'NOT FOUND'}; the segmentation itself: bench-trackers (worker)`);

const own = ownChunksGzip('watch.js');
if (own.length) {
  console.log(`  download when a watch is first mounted: ${(own.reduce((a, c) => a + c.bytes, 0) / 1024).toFixed(2)} KiB gzip (${own.map((c) => `${c.chunk} ${(c.bytes / 1024).toFixed(2)}`).join(', ')}), beyond the plugin entry's chunks`);
} else {
  console.log('  download: dist/watch.js missing (run `npx rollup -c`)');
}
