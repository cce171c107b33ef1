#!/usr/bin/env node
// Ring: per-frame cost of the ring item and of the hand image it reads, and the ring entry's download
// (`node scripts/bench-ring.mjs [--runs N]`; Node, the SDK's own modules bundled with esbuild, seconds).
//
// The input is the unit test's synthetic right hand (test/unit/ring-measure.test.ts), palm to the camera
// 400 mm from K (fx 900, 1280 x 720), drawn into an RGBA frame: fingers as capsules of known breadth
// (the ring finger 17.3 mm) with a 1.5 px erf edge, skin on a darker background, seeded noise (no palm). Timed:
//   - grayHandCrop(frame, landmarks, 640): what the worker adds per frame when an item asks for hand
//     images (`needs.handImages`), on top of HandLandmarker itself (whose ms per frame are bench-trackers');
//   - measureFinger: the cross-sections and edges on that crop;
//   - webPosition: the webs beside the ring finger on that crop (the sections walked down the finger), which
//     place the band with the default `fit.anchor: 'webs'` (this hand has no palm drawn: the walk goes on to
//     the end of the fingers' capsules, more than a palm would let it);
//   - the ring instance's update: placement, measurement, advice and matrices (three.js, no WebGL).
// Median and p95 ms over N runs after a warm-up, and the measured breadth against the drawn one.
// Download: gzip -9 of dist/ring.js and the chunks it imports that the plugin entry does not (run
// `npx rollup -c` first).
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

const outDir = join(root, 'node_modules', '.cache', 'bench-ring');
mkdirSync(outDir, { recursive: true });
const bundle = async (entry, name) => {
  const outfile = join(outDir, `${name}.mjs`);
  await build({ entryPoints: [join(root, entry)], bundle: true, format: 'esm', platform: 'node', target: 'es2022', outfile, logLevel: 'error', external: ['three'] });
  return import(pathToFileURL(outfile).href);
};
const ringPlugin = await bundle('src/items/ring/index.ts', 'ring');
const { grayHandCrop } = await bundle('src/tracking/hand-crop.ts', 'hand-crop');

const time = (fn, runs) => timeRuns(fn, runs, WARMUP);
const f = (x) => x.toFixed(3);

// ------------------------------------------------------------------------------------------- the hand
const K = { fx: 900, fy: 900, cx: 639.5, cy: 359.5, width: 1280, height: 720 };
const { WRITTEN_HAND_MM: base } = await bundle('test/synthetic/written-hand.ts', 'written-hand');
const joints = base.map(([x, y, z]) => ({ x: x * 1.25 - 10, y: y * 0.9, z: z + 400 }));
const landmarks = joints.map((p) => ({ x: (K.fx * p.x) / p.z + K.cx, y: (K.fy * p.y) / p.z + K.cy }));
const RING_MM = 17.3;
const pxPerMm = K.fx / 400;
// Index, middle, ring, little (MCP to tip), breadth mm (the palm is not drawn: the sections lie on the fingers).
const bones = [[5, 8, 18.5], [9, 12, 18.8], [13, 16, RING_MM], [17, 20, 15.2]];

function erf(x) {
  const s = Math.sign(x), a = Math.abs(x), t = 1 / (1 + 0.3275911 * a);
  return s * (1 - ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t * Math.exp(-a * a));
}
function segDist(x, y, a, b) {
  const vx = b.x - a.x, vy = b.y - a.y;
  const t = Math.max(0, Math.min(1, ((x - a.x) * vx + (y - a.y) * vy) / (vx * vx + vy * vy)));
  return Math.hypot(x - a.x - t * vx, y - a.y - t * vy);
}
let seed = 17;
const rand = () => { seed = (seed * 1664525 + 1013904223) >>> 0; return seed / 4294967296; };
const frame = { width: K.width, height: K.height, data: new Uint8ClampedArray(K.width * K.height * 4) };
for (let y = 0; y < K.height; y++) {
  for (let x = 0; x < K.width; x++) {
    let inside = 0;
    if (x > 380 && x < 900 && y > 150 && y < 700) {
      for (const [a, b, mm] of bones) inside = Math.max(inside, 0.5 * (1 + erf(((mm * pxPerMm) / 2 - segDist(x, y, landmarks[a], landmarks[b])) / (1.5 * Math.SQRT2))));
    }
    const n = (rand() - 0.5) * 8;
    const o = (y * K.width + x) * 4;
    frame.data[o] = 70 + 140 * inside + n; frame.data[o + 1] = 70 + 90 * inside + n; frame.data[o + 2] = 75 + 60 * inside + n; frame.data[o + 3] = 255;
  }
}
const flat = new Float32Array(63);
landmarks.forEach((p, i) => { flat[i * 3] = p.x; flat[i * 3 + 1] = p.y; });

// ------------------------------------------------------------------------------------------- timings
let crop = null;
const cropT = time(() => { crop = grayHandCrop(frame, flat, 640); }, RUNS);
const hand = {
  id: 1, handedness: 'Right', score: 0.95, landmarks, worldLandmarks: joints,
  pose: { rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: { x: 0, y: 0, z: 400 } },
  joints, scale: { source: 'card', factor: 1, expectedError: 0.015 }, image: crop,
};
const state = { time: 0, intrinsics: K, intrinsicsSource: 'explicit', scale: { source: 'iris', expectedError: 0.043 }, imageSize: { width: K.width, height: K.height }, face: null, hands: [hand], segmentation: null, body: null };
const placement = ringPlugin.placeRing(joints, 'Right', 'ring', 0.5);
let m = null;
const measureT = time(() => { m = ringPlugin.measureFinger(state, hand, placement, 'ring', 13, 14, 0.5); }, RUNS);
let w = null;
const websT = time(() => { w = ringPlugin.webPosition(state, hand, placement, 'ring', 3); }, RUNS);
const product = ringPlugin.default.validate({ type: 'ring', id: 'bench', sizes: [5, 6, 7, 8, 9].map((s) => ({ id: `us-${s}`, size: s })) });
const host = { signal: new AbortController().signal, resolveAsset: (u) => u, loadGltf: async () => { throw new Error('no glTF'); }, occluders: { head: { enabled: false }, hands: { enabled: false }, add() {}, remove() {} }, physics: async () => { throw new Error('no physics'); }, fixedStep: 1 / 60 };
const instance = await ringPlugin.default.create(product, host);
await instance.setSize('us-7');
let update = null;
const updateT = time(() => { update = instance.update({ ...state, time: state.time++ }); }, RUNS);

console.log(`  ring per frame (Node, a 1280 x 720 frame, the hand ${crop.width} x ${crop.height} px at 1/${crop.scale}):`);
console.log(`    worker: grayHandCrop at 640 px ${f(cropT.median)} / ${f(cropT.p95)} ms (median / p95), added to HandLandmarker's own time (bench-trackers)`);
console.log(`    main thread: measureFinger ${f(measureT.median)} / ${f(measureT.p95)} ms; the ring's whole update (placement, measurement, advice, matrices) ${f(updateT.median)} / ${f(updateT.p95)} ms`);
console.log(`    main thread: webPosition ${f(websT.median)} / ${f(websT.p95)} ms (${w ? `webs at ${[w.webs.left, w.webs.right].map((t) => (t === null ? '-' : t.toFixed(2))).join(' / ')} of MCP-PIP, band at ${w.position.toFixed(2)}` : 'no web found'}), part of the update`);
console.log(`    breadth ${m ? `${m.breadth.toFixed(2)} mm on ${m.px.sections} sections against ${RING_MM} drawn (${(m.breadth - RING_MM >= 0 ? '+' : '') + (m.breadth - RING_MM).toFixed(2)} mm)` : 'NOT MEASURED'}; fit ${update?.fit ? `${update.fit.fit}, recommends ${update.fit.recommendedSize}` : 'none'}`);

const own = ownChunksGzip('ring.js');
if (own.length) {
  console.log(`  download when a ring is first mounted: ${(own.reduce((a, c) => a + c.bytes, 0) / 1024).toFixed(2)} KiB gzip (${own.map((c) => `${c.chunk} ${(c.bytes / 1024).toFixed(2)}`).join(', ')}), beyond the plugin entry's chunks`);
} else {
  console.log('  download: dist/ring.js missing (run `npx rollup -c`)');
}
