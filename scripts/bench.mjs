#!/usr/bin/env node
// `npm run bench` (= `npm run build && node scripts/bench.mjs`): what the SDK costs the shopper, before and
// after (a baseline build of an older commit beside the current dist/), side by side in one run.
//  (a) SDK main-thread ms per frame in headless Chromium: a real <tryon-viewer> (define.js) with a glasses
//      product mounted; its session's process(result) is fed TrackerResults built from the recorded camera
//      clip (test/fixtures/face-landmarks-sequence.json, real MediaPipe output), so the timing covers exactly
//      the per-frame SDK work (landmark conversion, face gate, PnP, iris scale, One Euro filter, occluders,
//      item update, fit, scene matrices) and excludes inference. stage.render() is timed apart (WebGL
//      through SwiftShader on the CPU here: not part of the SDK budget).
//      Before: the baseline build (scripts/bench-baseline.mjs: env BENCH_BASELINE, default 85d676e, the
//      commit before the platform work; BENCH_BASELINE=none skips it) in its own page; after: dist/ in
//      another page. Both get the same face-only results (the current session also runs a hand task for hand
//      occlusion: it simply gets no hands). Rounds alternate (before, after, after + all tasks, before, ...)
//      so that load spikes of the shared machine hit every column; each column pools its rounds' frames.
//  (a') Face + hands + segmentation (current build only, a third page): a probe item plugin registered with
//      registerItemType, needs { face, hands: 2, segmentation }, mounted beside the glasses
//      (mount(spec, { add: true })); the results carry the recorded face, two recorded MediaPipe hands
//      (test/fixtures/hand-landmarks-photos.json: px landmarks, world landmarks in metres, Float32Array(63)
//      as the worker sends them; one hand partly over the face, one beside it) and a 512x384 person mask.
//  (b) a bare integration: convert MediaPipe's 478 normalised landmarks, place a three.js object from a
//      facialTransformationMatrixes-style 4x4 (a fixed head matrix moved to the landmark centroid), and
//      render the same glasses meshes with the same renderer settings (current build's meshes).
//  (c) worker ms per frame per task set: scripts/bench-trackers.mjs (its own browser), run from here; then
//      each item type's own per-frame cost: scripts/bench-hat.mjs, bench-earrings.mjs, bench-watch.mjs and bench-ring.mjs (BENCH_ITEMS=0 skips).
//  (d) gzip -9 sizes of dist/*.js before and after (hashed chunks grouped by the name before the hash), and
//      the first-load closure of index + define + glasses with every chunk they import statically
//      (followed recursively), against the 60 KB budget. three is external; MediaPipe lives in the tracking
//      worker (counted apart); dynamic import() targets are listed apart.
// Budgets: at most 2 ms p95 of SDK main-thread code per frame; 60 KiB gzip first load. Figures only.
// Env: BENCH_FRAMES (300 per round), BENCH_WARMUP (30), BENCH_ROUNDS (4), BENCH_BLOCK (30 frames a turn), BENCH_BASELINE (85d676e | <ref> |
// none), BENCH_TRACKERS=0 (skip the worker bench), CHROMIUM_PATH, BENCH_VERBOSE=1 (page logs).
import { readFileSync, readdirSync, statSync, existsSync } from 'node:fs';
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { gzipSync } from 'node:zlib';
import { cpus, loadavg } from 'node:os';
import { REPO, openBenchPage } from './bench-browser.mjs';
import { ensureBaseline } from './bench-baseline.mjs';

const FRAMES = Number(process.env.BENCH_FRAMES ?? 300);
const WARMUP = Number(process.env.BENCH_WARMUP ?? 30);
const ROUNDS = Number(process.env.BENCH_ROUNDS ?? 4);
const BLOCK = Number(process.env.BENCH_BLOCK ?? 30);
const SDK_BUDGET_MS = 2;
const SIZE_BUDGET_BYTES = 60 * 1024;
const DIST = join(REPO, 'dist');
const HASHED = /-[\w-]{8}\.js$/;

// ---------------------------------------------------------------------------------------------- sizes
function sizes(dist) {
  if (!existsSync(join(dist, 'index.js'))) throw new Error(`${dist}/index.js is missing: run \`npx rollup -c\` (or \`npm run bench\`)`);
  const files = readdirSync(dist).filter((f) => f.endsWith('.js') && statSync(join(dist, f)).isFile()).sort();
  const info = new Map();
  for (const f of files) {
    const code = readFileSync(join(dist, f));
    const text = code.toString('utf8');
    const statics = new Set();
    const dynamics = new Set();
    // Minified ESM: import{a as b}from"./x.js" / import"./x.js" / export{a}from"./x.js" / export*from"./x.js"
    for (const m of text.matchAll(/(?<![\w$.])(?:import|export)(?!\s*\()[^;"'`()]*?["'](\.\/[\w.-]+\.js)["']/g)) statics.add(m[1].slice(2));
    for (const m of text.matchAll(/(?<![\w$.])import\(\s*["'](\.\/[\w.-]+\.js)["']\s*\)/g)) dynamics.add(m[1].slice(2));
    for (const m of text.matchAll(/new URL\(\s*["'](\.\/[\w.-]+\.js)["']\s*,\s*import\.meta\.url/g)) dynamics.add(m[1].slice(2));
    info.set(f, { raw: code.length, gzip: gzipSync(code, { level: 9 }).length, statics, dynamics });
  }
  const closure = (roots) => {
    const seen = new Set();
    const visit = (f) => {
      if (seen.has(f) || !info.has(f)) return;
      seen.add(f);
      for (const s of info.get(f).statics) visit(s);
    };
    roots.forEach(visit);
    return seen;
  };
  const entries = ['index.js', 'define.js', 'glasses.js'];
  const first = closure(entries);
  const dynamicTargets = new Set();
  for (const f of first) for (const d of info.get(f).dynamics) if (!first.has(d)) dynamicTargets.add(d);
  const referenced = closure([...files.filter((f) => !HASHED.test(f))]);
  for (let grew = true; grew;) {
    grew = false;
    for (const f of [...referenced]) for (const d of info.get(f).dynamics) for (const g of closure([d])) if (!referenced.has(g)) { referenced.add(g); grew = true; }
  }
  // Chunks by the name before the hash (rollup's hashes differ between builds); stale build output left out.
  const groups = new Map();
  for (const f of referenced) {
    const name = f.replace(HASHED, '.js');
    const g = groups.get(name) ?? { files: [], raw: 0, gzip: 0, first: false, lazy: false };
    g.files.push(f);
    g.raw += info.get(f).raw;
    g.gzip += info.get(f).gzip;
    g.first ||= first.has(f);
    g.lazy ||= dynamicTargets.has(f);
    groups.set(name, g);
  }
  const stale = files.filter((f) => !referenced.has(f));
  return { files, info, first, dynamicTargets, referenced, groups, stale, sum: [...first].reduce((a, f) => a + info.get(f).gzip, 0) };
}

// ---------------------------------------------------------------------------------------------- inputs
const sequence = JSON.parse(readFileSync(join(REPO, 'test/fixtures/face-landmarks-sequence.json'), 'utf8'));
const handPhotos = JSON.parse(readFileSync(join(REPO, 'test/fixtures/hand-landmarks-photos.json'), 'utf8')).hands;
// Two recorded hands moved into the 640x480 clip: the subject's right (open palm, 3 consecutive frames) with
// its box over the lower-left ~15 % of the face box (it stays under the face gate's 50 % and goes in front of
// the face: the hand-occlusion path), the left (thumb up, 2 frames) beside the face. Cycled frame by frame.
const handTrack = (photo, handedness, dx, dy) =>
  handPhotos.filter((h) => h.photo === photo && h.handedness === handedness).map((h) => ({
    handedness: h.handedness, score: h.score,
    landmarks: h.landmarks.flatMap(([x, y]) => [x + dx, y + dy, 0]),
    worldLandmarks: h.worldLandmarks.flat(),
  }));
const hands = [handTrack('hand_palm_open_wrist_videoframe.jpg', 'Right', -77, 160), handTrack('hand_thumb_up.jpg', 'Left', 257, 71)];
if (hands.some((h) => !h.length)) throw new Error('hand-landmarks-photos.json: the recorded hands the bench uses are missing');

// ---------------------------------------------------------------------------------------------- page code
/** Mounts a viewer of `dist` in the page and leaves window.__bench.run(round) to time rounds. */
async function setupPage(page, opts) {
  return page.evaluate(
    async ({ dist, sequence, frames, warmup, probe, hands }) => {
      await import(`${dist}/define.js`);
      const W = sequence.width;
      const H = sequence.height;
      const spec = {
        type: 'glasses', id: 'bench-frame', units: 'mm',
        frame: { shape: 'rectangle', color: '#202020', lensOpacity: 0.2 },
        sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
      };
      const seq = [];
      const period = sequence.frames[sequence.frames.length - 1].t_ms + 33;
      for (let i = 0; i < warmup + frames; i++) {
        const f = sequence.frames[i % sequence.frames.length];
        seq.push({ t: Math.floor(i / sequence.frames.length) * period + f.t_ms, lm: f.landmarks });
      }
      // The probe item: asks for face + two hands + segmentation; its update reads the hands' joints and the mask.
      const probeStats = { ms: 0, calls: 0, joints: 0, masks: 0, checksum: 0 };
      if (probe) {
        const THREE = await import('three');
        const { registerItemType } = await import(`${dist}/index.js`);
        registerItemType('bench-probe', {
          type: 'bench-probe',
          validate: (s) => ({ type: 'bench-probe', id: s.id, sizes: [{ id: 'one' }] }),
          needs: () => ({ face: true, hands: 2, segmentation: true }),
          sizes: () => [{ id: 'one', label: 'one' }],
          create: () => ({
            group: new THREE.Group(),
            setSize: async () => {},
            update(frame) {
              const a = performance.now();
              let sum = 0;
              for (const hand of frame.hands) {
                if (!hand.joints) continue;
                for (const j of hand.joints) sum += j.z;
                probeStats.joints++;
              }
              const m = frame.segmentation;
              if (m) {
                // The mask under each hand landmark (source px to mask px), as an occlusion test would.
                for (const hand of frame.hands) for (const p of hand.landmarks) {
                  const u = Math.min(m.width - 1, Math.max(0, Math.round((p.x * m.width) / frame.imageSize.width)));
                  const v = Math.min(m.height - 1, Math.max(0, Math.round((p.y * m.height) / frame.imageSize.height)));
                  sum += m.data[v * m.width + u];
                }
                probeStats.masks++;
              }
              probeStats.checksum += sum;
              probeStats.calls++;
              probeStats.ms += performance.now() - a;
              return { matrix: null };
            },
            dispose() {},
          }),
        });
      }
      const still = new Image();
      still.src = '/assets/media/faces/face_frontal_obama_pd.jpg';
      await still.decode();
      const viewer = document.createElement('tryon-viewer');
      viewer.setAttribute('asset-base', '/assets/');
      viewer.style.width = `${W}px`;
      viewer.style.height = `${H}px`;
      viewer.src = still.src; // a still photo, so the fake camera does not run beside the benchmark
      document.body.append(viewer);
      const t0 = performance.now();
      await viewer.mount(spec);
      if (probe) await viewer.mount({ type: 'bench-probe', id: 'probe' }, { add: true });
      const mountMs = performance.now() - t0;
      const session = viewer['session'];
      const stage = viewer.stage;
      session.stop(); // no rAF loop: only our calls run
      await new Promise((r) => setTimeout(r, 1000)); // let an in-flight worker result land before timing
      stage.configure(viewer.activeIntrinsics && viewer.activeIntrinsics.width === W ? viewer.activeIntrinsics : { fx: W / 2 / Math.tan((62 * Math.PI) / 360), fy: W / 2 / Math.tan((62 * Math.PI) / 360), cx: W / 2, cy: H / 2, width: W, height: H },
        { width: W, height: H, fit: 'cover', mirror: false }, 1);
      // A person mask as the worker sends it for a 640x480 frame: 512x384, 0-255 (an ellipse round the subject).
      const MW = 512;
      const MH = 384;
      const mask = new Uint8Array(MW * MH);
      for (let v = 0; v < MH; v++) for (let u = 0; u < MW; u++) {
        const d = ((u - MW / 2) / (MW * 0.3)) ** 2 + ((v - MH * 0.6) / (MH * 0.55)) ** 2;
        mask[v * MW + u] = d < 1 ? 255 : d < 1.1 ? 128 : 0;
      }
      const f32 = (a) => Float32Array.from(a);
      const results = seq.map((f, i) => {
        const lm = new Float32Array(478 * 3);
        if (f.lm) f.lm.forEach(([x, y], j) => { lm[j * 3] = x; lm[j * 3 + 1] = y; });
        const base = { type: 'result', id: i, timestamp: f.t + 100000, width: W, height: H, faces: f.lm ? [{ landmarks: lm }] : [], hands: [], poses: [], taskMs: {}, meanLuma: null, lightNormalized: false, inferenceMs: 0 };
        if (!probe) return base;
        return {
          ...base,
          hands: hands.map((track) => {
            const h = track[i % track.length];
            return { handedness: h.handedness, score: h.score, landmarks: f32(h.landmarks), worldLandmarks: f32(h.worldLandmarks) };
          }),
          segmentation: { width: MW, height: MH, data: mask },
        };
      });
      const isGlasses = (o) => o.name.startsWith('tryon-glasses') && o.visible;
      const anyGlassesVisible = (root) => { let v = false; root.traverse((o) => { if (isGlasses(o)) v = true; }); return v; };
      window.__bench = {
        /** Frames [from, to) of round `round` (each round restarts the clip after a 1000 s gap: warm-up again). */
        run(round, from = 0, to = results.length) {
          const sdkMs = [];
          const renderMs = [];
          const selfMs = [];
          let faces = 0;
          let visible = 0;
          let handsPosed = 0;
          const p0 = { ...probeStats };
          for (let i = from; i < Math.min(to, results.length); i++) {
            const result = { ...results[i], timestamp: results[i].timestamp + round * 1e6 };
            const a = performance.now();
            const frame = session.process(result);
            const b = performance.now();
            stage.render();
            const c = performance.now();
            if (i >= warmup) {
              sdkMs.push(b - a);
              renderMs.push(c - b);
              selfMs.push(session.lastSdkMs);
              if (frame.face) faces++;
              if (frame.hands) handsPosed += frame.hands.filter((h) => h.pose).length;
              if (anyGlassesVisible(stage.root)) visible++;
            }
          }
          return { sdkMs, renderMs, selfMs, faces, visible, handsPosed, probeMs: probeStats.ms - p0.ms, probeCalls: probeStats.calls - p0.calls, probeMasks: probeStats.masks - p0.masks };
        },
        fit() {
          const f = viewer.fitReport;
          if (!f) return null;
          const m = f.measures ?? f; // the baseline's fit report is flat, the current one has `measures`
          return { pupillaryDistance: m.pupillaryDistance, faceWidth: m.faceWidth, frameWidth: m.frameWidth, scaleSource: f.scaleSource };
        },
        renderer() {
          const gl = stage.renderer.getContext();
          return gl.getParameter(gl.getExtension('WEBGL_debug_renderer_info')?.UNMASKED_RENDERER_WEBGL ?? gl.RENDERER);
        },
      };
      return {
        mountMs, isolated: globalThis.crossOriginIsolated === true,
        needs: (() => { try { return typeof session.needs === 'function' ? session.needs() : null; } catch { return null; } })(),
        timerResolution: (() => { let a = performance.now(), b; while ((b = performance.now()) === a); return b - a; })(),
      };
    },
    { ...opts, sequence, frames: FRAMES, warmup: WARMUP, hands },
  );
}

/** (b) bare tasks-vision + three.js: same meshes, same renderer settings, no SDK. */
async function bareBench(page) {
  return page.evaluate(
    async ({ sequence, frames, warmup, rounds }) => {
      const THREE = await import('three');
      const glassesModule = await import('/dist/glasses.js');
      const W = sequence.width;
      const H = sequence.height;
      const spec = {
        type: 'glasses', id: 'bench-frame', units: 'mm',
        frame: { shape: 'rectangle', color: '#202020', lensOpacity: 0.2 },
        sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
      };
      const stats = (a) => {
        const s = [...a].sort((x, y) => x - y);
        const q = (f) => s[Math.min(s.length - 1, Math.round(f * (s.length - 1)))];
        return { median: q(0.5), p95: q(0.95), mean: s.reduce((x, y) => x + y, 0) / s.length, max: s[s.length - 1], n: s.length };
      };
      const seq = [];
      for (let i = 0; i < warmup + frames; i++) seq.push({ lm: sequence.frames[i % sequence.frames.length].landmarks });
      const canvas = document.createElement('canvas');
      canvas.style.width = `${W}px`;
      canvas.style.height = `${H}px`;
      document.body.append(canvas);
      const r3 = new THREE.WebGLRenderer({ canvas, alpha: true, antialias: true, premultipliedAlpha: true, preserveDrawingBuffer: true });
      r3.setPixelRatio(1);
      r3.setSize(W, H, false);
      r3.outputColorSpace = THREE.SRGBColorSpace;
      r3.setClearColor(0x000000, 0);
      const scene = new THREE.Scene();
      scene.add(new THREE.HemisphereLight(0xffffff, 0x555566, 1.6), new THREE.AmbientLight(0xffffff, 0.3));
      const key = new THREE.DirectionalLight(0xffffff, 1.8);
      key.position.set(200, 400, 600);
      scene.add(key);
      // MediaPipe's face geometry camera: 63 deg vertical, centimetres.
      const camera = new THREE.PerspectiveCamera(63, W / H, 1, 10000);
      const product = glassesModule.validateGlasses(spec);
      const meshes = glassesModule.buildFrame(product.sizes[0], product.frame);
      const holder = new THREE.Group();
      holder.add(meshes.group);
      holder.scale.setScalar(0.1); // mm meshes in a cm world
      const anchor = new THREE.Object3D();
      anchor.add(holder);
      scene.add(anchor);
      // What tasks-vision hands a page: normalised {x, y, z} objects and a column-major 4x4 (cm).
      const mpResults = seq.map((f) => ({
        faceLandmarks: f.lm ? [f.lm.map(([x, y]) => ({ x: x / W, y: y / H, z: 0, visibility: 0 }))] : [],
        facialTransformationMatrixes: f.lm ? [{ rows: 4, columns: 4, data: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, -45, 1] }] : [],
      }));
      const points = Array.from({ length: 478 }, () => new THREE.Vector3());
      const matrix = new THREE.Matrix4();
      const centroid = new THREE.Vector3();
      const bareMs = [];
      const bareRenderMs = [];
      for (let round = 0; round < rounds; round++) {
        for (let i = 0; i < mpResults.length; i++) {
          const a = performance.now();
          const res = mpResults[i];
          const lm = res.faceLandmarks[0];
          if (lm) {
            centroid.set(0, 0, 0);
            for (let j = 0; j < lm.length; j++) {
              points[j].set((lm[j].x - 0.5) * W, (0.5 - lm[j].y) * H, -lm[j].z * W);
              centroid.add(points[j]);
            }
            centroid.divideScalar(lm.length);
            matrix.fromArray(res.facialTransformationMatrixes[0].data);
            matrix.decompose(anchor.position, anchor.quaternion, anchor.scale);
            anchor.position.x += centroid.x * 0.01; // a trivial follow of the face centre
            anchor.position.y += centroid.y * 0.01;
            anchor.visible = true;
          } else {
            anchor.visible = false;
          }
          scene.updateMatrixWorld();
          const b = performance.now();
          r3.render(scene, camera);
          const c = performance.now();
          if (i >= warmup) {
            bareMs.push(b - a);
            bareRenderMs.push(c - b);
          }
        }
      }
      r3.dispose();
      canvas.remove();
      return { bare: stats(bareMs), bareRender: stats(bareRenderMs) };
    },
    { sequence, frames: FRAMES, warmup: WARMUP, rounds: ROUNDS },
  );
}

// ---------------------------------------------------------------------------------------------- run
const stats = (a) => {
  const s = [...a].sort((x, y) => x - y);
  if (!s.length) return null;
  const q = (f) => s[Math.min(s.length - 1, Math.round(f * (s.length - 1)))];
  return { median: q(0.5), p95: q(0.95), mean: s.reduce((x, y) => x + y, 0) / s.length, max: s[s.length - 1], n: s.length };
};
const started = Date.now();
const baseline = await ensureBaseline();
const baselineBuildS = baseline ? (Date.now() - started) / 1000 : 0;
const sizeAfter = sizes(DIST);
const sizeBefore = baseline ? sizes(baseline.dist) : null;

const browser = await openBenchPage({ isolated: true });
const columns = [];
let bare;
try {
  // One page per column, each its own browser context (each defines <tryon-viewer> from its own dist).
  if (baseline) columns.push({ key: 'before', label: `before (${baseline.short})`, page: await browser.newPage(), dist: baseline.url, probe: false });
  columns.push({ key: 'after', label: 'after (dist/)', page: browser.page, dist: '/dist', probe: false });
  columns.push({ key: 'all', label: 'after, face+hands+segm.', page: await browser.newPage(), dist: '/dist', probe: true });
  for (const c of columns) {
    c.setup = await setupPage(c.page, { dist: c.dist, probe: c.probe });
    c.rounds = [];
  }
  // Interleaved in blocks of BLOCK frames (before, after, all, before, ...), so a load spike of a few seconds
  // falls on every column; a round is WARMUP + FRAMES frames of each column.
  for (let round = 0; round < ROUNDS; round++) {
    const parts = new Map(columns.map((c) => [c, []]));
    for (let from = 0; from < WARMUP + FRAMES; from += from === 0 ? WARMUP + BLOCK : BLOCK) {
      const to = from === 0 ? WARMUP + BLOCK : from + BLOCK;
      for (const c of columns) parts.get(c).push(await c.page.evaluate(([r, a, b]) => window.__bench.run(r, a, b), [round, from, to]));
    }
    for (const c of columns) {
      const p = parts.get(c);
      const sum = (k) => p.reduce((a, x) => a + x[k], 0);
      c.rounds.push({
        sdkMs: p.flatMap((x) => x.sdkMs), renderMs: p.flatMap((x) => x.renderMs), selfMs: p.flatMap((x) => x.selfMs),
        faces: sum('faces'), visible: sum('visible'), handsPosed: sum('handsPosed'), probeMs: sum('probeMs'), probeCalls: sum('probeCalls'), probeMasks: sum('probeMasks'),
      });
    }
  }
  for (const c of columns) {
    c.fit = await c.page.evaluate(() => window.__bench.fit());
    c.renderer = await c.page.evaluate(() => window.__bench.renderer());
  }
  bare = await bareBench(browser.page);
} finally {
  await browser.close();
}
for (const c of columns) {
  const pool = (k) => c.rounds.flatMap((r) => r[k]);
  c.sdk = stats(pool('sdkMs'));
  c.self = stats(pool('selfMs'));
  c.render = stats(pool('renderMs'));
  c.p95s = c.rounds.map((r) => stats(r.sdkMs).p95);
  c.medians = c.rounds.map((r) => stats(r.sdkMs).median);
  const n = c.rounds.length * FRAMES;
  c.faces = c.rounds.reduce((a, r) => a + r.faces, 0);
  c.visible = c.rounds.reduce((a, r) => a + r.visible, 0);
  c.handsPosed = c.rounds.reduce((a, r) => a + r.handsPosed, 0);
  c.probeMs = c.rounds.reduce((a, r) => a + r.probeMs, 0) / Math.max(1, c.rounds.reduce((a, r) => a + r.probeCalls, 0));
  c.probeMasks = c.rounds.reduce((a, r) => a + r.probeMasks, 0);
  c.n = n;
}
const col = Object.fromEntries(columns.map((c) => [c.key, c]));

// ---------------------------------------------------------------------------------------------- report
const f3 = (v) => (v == null || Number.isNaN(v) ? '       -' : v.toFixed(3).padStart(8));
const kb = (b) => (b == null ? '          -' : (b / 1024).toFixed(2).padStart(7) + ' KiB');
const ratio = (a, b) => (a && b ? `${(b / a).toFixed(2)}x` : '-');
const after = col.after;
const before = col.before;
const all = col.all;

console.log(`\nTrueSize Try-On bench: ${ROUNDS} rounds x ${FRAMES} frames (+${WARMUP} warm-up) of the recorded 640x480 camera clip per column, headless Chromium, WebGL: ${after.renderer}`);
console.log(baseline
  ? `before = ${baseline.short} "${baseline.subject}" (${baseline.url}; ${baseline.reused ? 'reused build' : `built now: +${(baseline.buildMs / 1000).toFixed(1)} s`}); after = dist/ as last built from the working tree (HEAD ${spawnSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: REPO, encoding: 'utf8' }).stdout.trim()}, uncommitted edits included)`
  : 'before: skipped (BENCH_BASELINE=none)');
console.log(`timer resolution ${after.setup.timerResolution.toFixed(3)} ms; cross-origin isolated: ${after.setup.isolated}; load average ${loadavg().map((v) => v.toFixed(1)).join(' ')} on ${cpus().length} cores; columns take turns every ${BLOCK} frames (${columns.map((c) => c.key).join(', ')}, ...); each column pools its ${ROUNDS} rounds`);
for (const c of columns) {
  console.log(`  ${c.label.padEnd(26)} mount ${c.setup.mountMs.toFixed(0).padStart(5)} ms; face tracked ${c.faces}/${c.n}, glasses shown ${c.visible}/${c.n}${c.probe ? `, hands posed ${c.handsPosed}/${2 * c.n}, mask seen ${c.probeMasks}/${c.n + ROUNDS * WARMUP}` : ''}` +
    (c.setup.needs ? `; worker tasks ${Object.entries(c.setup.needs).filter(([, v]) => v).map(([k, v]) => (v === true ? k : `${k} ${v}`)).join(' + ')}` : '') +
    (c.fit ? `; last fit PD ${c.fit.pupillaryDistance?.toFixed(1)} mm, face ${c.fit.faceWidth?.toFixed(1)} mm, frame ${c.fit.frameWidth} mm (${c.fit.scaleSource})` : ''));
}

console.log('\nSDK main-thread ms per frame: session.process(result), inference excluded');
console.log(`  ${''.padEnd(40)}${'median'.padStart(8)} ${'p95'.padStart(8)} ${'max'.padStart(8)}   per-round p95`);
const line = (name, s, extra = '') => console.log(`  ${name.padEnd(40)}${f3(s?.median)} ${f3(s?.p95)} ${f3(s?.max)}   ${extra}`);
const rp = (c) => c.p95s.map((v) => v.toFixed(2)).join(' ');
if (before) line(`before, face only (${baseline.short})`, before.sdk, rp(before));
line('after, face only (+ hand task, no hand)', after.sdk, rp(after));
if (before) console.log(`  ${'ratio after / before'.padEnd(40)}${ratio(before.sdk.median, after.sdk.median).padStart(8)} ${ratio(before.sdk.p95, after.sdk.p95).padStart(8)} ${ratio(before.sdk.max, after.sdk.max).padStart(8)}   per round: median ${before.medians.map((b, i) => ratio(b, after.medians[i])).join(' ')}, p95 ${before.p95s.map((b, i) => ratio(b, after.p95s[i])).join(' ')}`);
line('after, face + 2 hands + segmentation', all.sdk, rp(all));
console.log(`  ${'ratio to after, face only'.padEnd(40)}${ratio(after.sdk.median, all.sdk.median).padStart(8)} ${ratio(after.sdk.p95, all.sdk.p95).padStart(8)} ${ratio(after.sdk.max, all.sdk.max).padStart(8)}   (the probe item's own update: ${all.probeMs.toFixed(3)} ms a frame, included)`);
line('bare tasks-vision + three.js loop', bare.bare, '(landmarks + pose, no SDK; one page, not alternated)');
if (before) line('  session.lastSdkMs, before', before.self);
line('  session.lastSdkMs, after', after.self);
line('  session.lastSdkMs, face+hands+segm.', all.self);
console.log('  stage.render() / renderer.render() (SwiftShader on the CPU, not budgeted):');
if (before) line('    before', before.render);
line('    after', after.render);
line('    after, face+hands+segm.', all.render);
line('    bare loop, same meshes', bare.bareRender);

// ---------------------------------------------------------------------------------------------- worker
let trackersOk = null;
if (process.env.BENCH_TRACKERS !== '0') {
  console.log('\nTracking worker ms per frame per task set (scripts/bench-trackers.mjs, its own browser):');
  const t = spawnSync(process.execPath, [join(REPO, 'scripts/bench-trackers.mjs')], { cwd: REPO, encoding: 'utf8', env: process.env, maxBuffer: 1 << 24 });
  const out = (t.stdout ?? '').trimEnd();
  console.log(out.split('\n').map((l) => `  ${l}`).join('\n'));
  if (t.status !== 0) console.log(`  bench-trackers exited ${t.status}: ${(t.stderr ?? '').split('\n').filter((l) => !/^\[page\] (?:WARNING|INFO)/.test(l)).slice(-5).join(' | ')}`);
  trackersOk = t.status === 0;
}

// ---------------------------------------------------------------------------------------------- items
// Each item type's own per-frame cost (its update and, for earrings, the physics steps) and its entry's size.
if (process.env.BENCH_ITEMS !== '0') {
  for (const [name, script] of [['hats', 'bench-hat.mjs'], ['earrings (physics)', 'bench-earrings.mjs'], ['watch (Node: skeleton, placement)', 'bench-watch.mjs'], ['ring (Node: hand image, measurement, placement)', 'bench-ring.mjs']]) {
    console.log(`\nItem: ${name} (scripts/${script}):`);
    const t = spawnSync(process.execPath, [join(REPO, 'scripts', script)], { cwd: REPO, encoding: 'utf8', env: process.env, maxBuffer: 1 << 24 });
    console.log((t.stdout ?? '').trimEnd().split('\n').map((l) => `  ${l}`).join('\n'));
    if (t.status !== 0) console.log(`  ${script} exited ${t.status}: ${(t.stderr ?? '').split('\n').slice(-3).join(' | ')}`);
  }
}

// ---------------------------------------------------------------------------------------------- sizes
console.log(`\ngzip -9 of dist/*.js, ${sizeBefore ? 'before / after' : 'after'} (hashed chunks grouped by the name before the hash; F = first load, L = lazy from it)`);
console.log(`  ${'file'.padEnd(34)}${'before'.padStart(11)} ${'after'.padStart(11)} ${'change'.padStart(10)}  load`);
const names = [...new Set([...(sizeBefore ? sizeBefore.groups.keys() : []), ...sizeAfter.groups.keys()])].sort();
for (const name of names) {
  const b = sizeBefore?.groups.get(name);
  const a = sizeAfter.groups.get(name);
  const d = a && b ? a.gzip - b.gzip : null;
  const tag = (g) => (!g ? ' ' : g.first ? 'F' : g.lazy ? 'L' : ' ');
  const count = (g) => (g && g.files.length > 1 ? ` (${g.files.length} chunks)` : '');
  console.log(`  ${(name + count(a ?? b)).padEnd(34)}${kb(b?.gzip)} ${kb(a?.gzip)} ${d == null ? (b ? '   removed' : '       new') : `${d >= 0 ? '+' : ''}${(d / 1024).toFixed(2)} KiB`.padStart(10)}  ${tag(b)} ${tag(a)}`);
}
if (sizeAfter.stale.length) console.log(`  (${sizeAfter.stale.length} unreferenced files in dist/ left out: stale output of earlier builds)`);
const firstLine = (s, label) => console.log(`  ${label.padEnd(7)} ${kb(s.sum)} of ${kb(SIZE_BUDGET_BYTES)}: ${s.sum <= SIZE_BUDGET_BYTES ? 'within' : 'OVER'}  (${[...s.first].join(', ')})`);
console.log('\n  first load: index + define + glasses and their static imports (three external, MediaPipe in the worker)');
if (sizeBefore) firstLine(sizeBefore, 'before');
firstLine(sizeAfter, 'after');
if (sizeBefore) console.log(`  change  ${(sizeAfter.sum - sizeBefore.sum >= 0 ? '+' : '') + ((sizeAfter.sum - sizeBefore.sum) / 1024).toFixed(2)} KiB (${ratio(sizeBefore.sum, sizeAfter.sum)})`);
console.log(`  lazily loaded from it (after): ${[...sizeAfter.dynamicTargets].join(', ') || 'none'}`);
const worker = (s) => s?.info.get('tracking-worker.js')?.gzip;
console.log(`  tracking-worker.js (MediaPipe tasks-vision glue + SDK worker): before ${kb(worker(sizeBefore))}, after ${kb(worker(sizeAfter))}; wasm and models from the asset base`);

// ---------------------------------------------------------------------------------------------- verdicts
console.log('\nBudgets (figures from this run; a shared 2-core machine: compare the side-by-side ratios)');
const verdict = (ok) => (ok ? 'within' : 'OVER');
const budgetLine = (name, text) => console.log(`  ${name.padEnd(42)}${text}`);
budgetLine('main thread, face only, after:', `p95 ${after.sdk.p95.toFixed(3)} ms vs ${SDK_BUDGET_MS} ms: ${verdict(after.sdk.p95 <= SDK_BUDGET_MS)}${before ? ` (before ${before.sdk.p95.toFixed(3)} ms: ${verdict(before.sdk.p95 <= SDK_BUDGET_MS)}; after/before ${ratio(before.sdk.p95, after.sdk.p95)})` : ''}`);
budgetLine('main thread, face + hands + segm., after:', `p95 ${all.sdk.p95.toFixed(3)} ms vs ${SDK_BUDGET_MS} ms: ${verdict(all.sdk.p95 <= SDK_BUDGET_MS)} (median ${all.sdk.median.toFixed(3)} ms, ${ratio(after.sdk.median, all.sdk.median)} face only)`);
budgetLine('first load, after:', `${(sizeAfter.sum / 1024).toFixed(2)} KiB vs ${(SIZE_BUDGET_BYTES / 1024).toFixed(0)} KiB: ${verdict(sizeAfter.sum <= SIZE_BUDGET_BYTES)}${sizeBefore ? ` (before ${(sizeBefore.sum / 1024).toFixed(2)} KiB; ${(sizeAfter.sum - sizeBefore.sum >= 0 ? '+' : '') + ((sizeAfter.sum - sizeBefore.sum) / 1024).toFixed(2)} KiB)` : ''}`);
if (trackersOk === false) console.log('  worker bench: FAILED (see above)');

// What calibration buys: item errors with the prior K vs a card-calibrated K (Node, pure modules, < 1 s).
await import('./bench-value.mjs');
const took = (Date.now() - started) / 1000;
console.log(`\nbench took ${took.toFixed(1)} s${baseline ? ` (of which the baseline build ${baseline.reused ? '0 s: reused .bench-baseline/' + baseline.short : `${baselineBuildS.toFixed(1)} s`}; \`npm run build\` before it is not counted)` : ''}`);
