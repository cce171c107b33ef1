#!/usr/bin/env node
// What each tracking-worker task costs per frame: the real dist/tracking-worker.js (build it first with
// `npx rollup -c`) in headless Chromium (scripts/bench-browser.mjs: system Chromium, SwiftShader), on the
// frames of the 640x480 clip assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg (one face, a
// thumbs-up hand, dim: light normalisation 'auto' applies as it would for a shopper).
//
// One worker for the whole run, reconfigured between the task sets (`configure`, as a session does): face
// alone, face with the ear-lobe search (what earrings ask for: `earLobes`), face + hands, face + hands +
// segmentation, all four, then hands, segmentation and pose alone.
// Every set runs the same frames (BENCH_WARMUP not counted, then BENCH_FRAMES) with 30 fps timestamps that
// keep increasing across sets. Printed: the median worker ms per frame (`inferenceMs`: light, every task,
// landmark conversion), the median of each task's own ms (`taskMs`), the page's round trip, and how long
// each `configure` took; "lobes" is the ear-lobe search's own ms within the face task (reading its two boxes
// and the search). Figures only, no timed assertions (the machine may be shared and noisy).
//
// "found" counts the frames with a face, a hand, a mask, a pose: a task created for a set starts cold (the
// hand and the pose detectors find them late in the clip's first frames), a task kept from the set before
// goes on tracking what it had.
//
//   node scripts/bench-trackers.mjs     env: BENCH_FRAMES (40), BENCH_WARMUP (5), BENCH_VERBOSE=1,
//                                       BENCH_SETS (e.g. "face;face,hands;pose": the task sets, in order)
import { existsSync } from 'node:fs';
import { join } from 'node:path';
import { cpus, loadavg } from 'node:os';
import { REPO, openBenchPage } from './bench-browser.mjs';

const FRAMES = Number(process.env.BENCH_FRAMES ?? 40);
const WARMUP = Number(process.env.BENCH_WARMUP ?? 5);
const CLIP = '/assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg';
const MODELS = {
  face: '/assets/models/face_landmarker.task',
  hands: '/assets/models/hand_landmarker.task',
  segmentation: '/assets/models/selfie_segmentation.tflite',
  pose: '/assets/models/pose_landmarker_lite.task',
};
const SETS = process.env.BENCH_SETS ? process.env.BENCH_SETS.split(';').map((s) => s.split(',')) : [['face'], ['face', 'earLobes'], ['face', 'hands'], ['face', 'hands', 'segmentation'], ['face', 'hands', 'segmentation', 'pose'], ['hands'], ['segmentation'], ['pose']];

for (const f of ['dist/tracking-worker.js', ...Object.values(MODELS).map((m) => m.slice(1)), CLIP.slice(1)]) {
  if (!existsSync(join(REPO, f))) {
    console.error(`bench-trackers: ${f} is missing (${f.startsWith('dist') ? 'npx rollup -c' : 'npm run assets'})`);
    process.exit(1);
  }
}

const bench = await openBenchPage();
try {
  const out = await bench.page.evaluate(async ({ clip, models, sets, frames, warmup }) => {
    // The clip's JPEG frames: from each SOI (FF D8) to the EOI (FF D9) that closes it.
    const bytes = new Uint8Array(await (await fetch(clip)).arrayBuffer());
    const jpegs = [];
    for (let i = 0; i + 1 < bytes.length && jpegs.length < frames + warmup; i++) {
      if (bytes[i] !== 0xff || bytes[i + 1] !== 0xd8) continue;
      let j = i + 2;
      while (j + 1 < bytes.length && !(bytes[j] === 0xff && bytes[j + 1] === 0xd9)) j++;
      jpegs.push(bytes.subarray(i, j + 2));
      i = j + 1;
    }
    const decoded = await Promise.all(jpegs.map((b) => createImageBitmap(new Blob([b], { type: 'image/jpeg' }))));

    const worker = new Worker('/dist/tracking-worker.js', { name: 'bench-trackers' });
    let nextId = 1;
    const waiting = new Map();
    worker.onmessage = ({ data }) => {
      const w = waiting.get(data.type === 'ready' ? 0 : data.id);
      if (!w) return;
      waiting.delete(data.type === 'ready' ? 0 : data.id);
      if (data.type === 'error') w.reject(new Error(`${data.code}: ${data.message}`));
      else w.resolve(data);
    };
    worker.onerror = (e) => { for (const w of waiting.values()) w.reject(new Error(e.message)); };
    const ask = (id, message, transfer = []) => new Promise((resolve, reject) => {
      waiting.set(id, { resolve, reject });
      worker.postMessage(message, transfer);
    });
    const abs = (u) => new URL(u, location.href).href;
    const taskConfig = (kinds) => Object.fromEntries(kinds.filter((k) => k in models).map((k) => [k, k === 'hands' ? { modelUrl: abs(models[k]), numHands: 1 } : { modelUrl: abs(models[k]) }]));

    const t0 = performance.now();
    await ask(0, {
      type: 'init', wasmBase: abs('/assets/mediapipe/wasm'), tasks: {}, lightNormalization: 'auto',
      minFaceDetectionConfidence: 0.5, minFacePresenceConfidence: 0.6, minHandDetectionConfidence: 0.5,
    });
    const initMs = performance.now() - t0;
    const median = (xs) => {
      if (!xs.length) return null;
      const s = [...xs].sort((a, b) => a - b);
      return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
    };
    let time = 0;
    const rows = [];
    for (const kinds of sets) {
      const c0 = performance.now();
      await ask(nextId, { type: 'configure', id: nextId++, tasks: taskConfig(kinds) });
      const configureMs = performance.now() - c0;
      const worker = [], trip = [], lobes = [], per = { face: [], hands: [], segmentation: [], pose: [] };
      let found = { faces: 0, hands: 0, masks: 0, poses: 0, lobes: 0 }, normalized = 0;
      for (let k = 0; k < warmup + frames; k++) {
        const bitmap = await createImageBitmap(decoded[k % decoded.length]);
        const s0 = performance.now();
        const id = nextId++;
        const r = await ask(id, {
          type: 'frame', id, timestamp: (time += 1000 / 30), bitmap,
          face: kinds.includes('face'), hands: kinds.includes('hands'), segmentation: kinds.includes('segmentation'), pose: kinds.includes('pose'),
          earLobes: kinds.includes('earLobes'),
        }, [bitmap]);
        if (k < warmup) continue;
        trip.push(performance.now() - s0);
        worker.push(r.inferenceMs);
        for (const [task, ms] of Object.entries(r.taskMs)) per[task].push(ms);
        found.faces += r.faces.length ? 1 : 0;
        const ear = r.faces[0]?.earLobes;
        if (ear) { lobes.push(ear.ms); found.lobes += (ear.right ? 1 : 0) + (ear.left ? 1 : 0); }
        found.hands += r.hands.length ? 1 : 0;
        found.masks += r.segmentation ? 1 : 0;
        found.poses += r.poses.length ? 1 : 0;
        normalized += r.lightNormalized ? 1 : 0;
      }
      rows.push({
        kinds, configureMs, worker: median(worker), trip: median(trip), lobes: lobes.length ? median(lobes) : null,
        task: Object.fromEntries(Object.entries(per).map(([t, xs]) => [t, median(xs)])), found, normalized,
      });
    }
    worker.terminate();
    return { initMs, rows, frames: decoded.length, size: `${decoded[0].width}x${decoded[0].height}`, ua: navigator.userAgent.match(/Chrome\/[\d.]+/)?.[0] };
  }, { clip: CLIP, models: MODELS, sets: SETS, frames: FRAMES, warmup: WARMUP });

  const f = (x) => (x == null ? '     -' : x.toFixed(1).padStart(6));
  console.log(`tracking worker per frame, ${FRAMES} frames (+${WARMUP} warm-up) of ${CLIP.split('/').pop()} (${out.size}), ${out.ua}, headless, CPU delegate, SwiftShader;`);
  console.log(`${cpus().length} CPUs, load ${loadavg().map((l) => l.toFixed(1)).join(' ')}; worker init (no task yet) ${out.initMs.toFixed(0)} ms, the first configure compiles the wasm; medians in ms`);
  console.log('');
  console.log(`${'tasks'.padEnd(34)}${'worker'.padStart(7)}${'trip'.padStart(7)}${'face'.padStart(7)}${'lobes'.padStart(7)}${'hands'.padStart(7)}${'segm.'.padStart(7)}${'pose'.padStart(7)}   configure  found (faces/hands/masks/poses; lobes)  light-normalised`);
  for (const r of out.rows) {
    console.log(
      `${r.kinds.join(' + ').padEnd(34)} ${f(r.worker)} ${f(r.trip)} ${f(r.task.face)} ${f(r.lobes)} ${f(r.task.hands)} ${f(r.task.segmentation)} ${f(r.task.pose)}   ${r.configureMs.toFixed(0).padStart(6)} ms  ` +
        `${([r.found.faces, r.found.hands, r.found.masks, r.found.poses].join('/') + (r.lobes == null ? '' : `; ${r.found.lobes} lobes`)).padEnd(38)}  ${r.normalized}/${FRAMES}`,
    );
  }
  console.log('\nworker: inferenceMs (light normalisation + the tasks + conversion); trip: page post to result; face..pose: taskMs; configure: adding/dropping tasks before the set (models fetched once, then reused).');
} finally {
  await bench.close();
}
