// Feasibility of running MediaPipe FaceLandmarker (tasks-vision 1.2.3) in a Worker, with ImageBitmap frames
// transferred in and wasm + model from the local asset base. See helpers/face-landmarker-worker.js.
//
// What works (Chromium 156, CPU delegate):
//   classic Worker + tasks-vision as a classic script (importScripts of the IIFE vision_bundle.js, which is what an
//     IIFE worker bundle with tasks-vision inlined amounts to) + FilesetResolver.forVisionTasks(base)
//     -> vision_wasm_internal.js loaded by importScripts.
//   module Worker + import(vision_bundle.mjs) + FilesetResolver.forVisionTasks(base, true)
//     -> vision_wasm_module_internal.js loaded by import().
// What does not: module Worker + the classic wasm loader ("ModuleFactory not set."), classic Worker + the module
// wasm loader (importScripts of an ES module), module Worker + importScripts (not supported).
import { assert, assertBetween, assertEqual } from './helpers/assert.js';
import { loadImageBitmap } from './helpers/images.js';
import { startFaceWorker } from './helpers/worker-client.js';

const INIT = { type: 'init', wasmBase: '/assets/mediapipe/wasm', modelAssetPath: '/assets/models/face_landmarker.task' };
const FACE = '/assets/media/faces/face_frontal_obama_pd.jpg';
const NO_FACE = '/assets/media/hands/hand_thumb_up.jpg';

async function detectIn(w, url) {
  const bitmap = await loadImageBitmap(url);
  const res = await w.request({ type: 'detect', bitmap }, [bitmap]);
  assertEqual(bitmap.width, 0, 'the ImageBitmap was transferred (detached) rather than copied');
  assertEqual(res.type, 'result', `detect failed: ${res.message}`);
  return res;
}

function assertOneFace(res) {
  assertEqual(res.faces, 1, 'faces');
  assertEqual(res.landmarks, 478, 'landmarks');
  assertEqual(res.blendshapes, 52, 'blendshape categories');
  assertEqual(res.matrices, 1, 'facial transformation matrices');
  // landmark 1 (nose tip) lies near the image's horizontal centre on this frontal portrait
  assertBetween(res.firstPoint[0], 0.4, 0.6, 'nose tip x');
}

describe('MediaPipe FaceLandmarker in a Worker', () => {
  describe('classic Worker, importScripts(vision_bundle.js) (IIFE), classic wasm loader', () => {
    let w;
    before(() => (w = startFaceWorker({ module: false })));
    after(() => w?.terminate());

    it('initialises', async () => {
      const ready = await w.request({ ...INIT, bundle: 'iife', wasmLoader: 'classic' });
      assertEqual(ready.type, 'ready', `init failed at ${ready.stage}: ${ready.message}`);
      assertEqual(ready.workerKind, 'classic');
      console.log(`classic worker ready in ${ready.initMs} ms`);
    });
    it('finds one face with 478 landmarks in a transferred ImageBitmap', async () => {
      assertOneFace(await detectIn(w, FACE));
    });
    it('finds no face on a hand photo', async () => {
      assertEqual((await detectIn(w, NO_FACE)).faces, 0, 'faces');
    });
    it('can create a second task in the same worker', async () => {
      const ready = await w.request({ ...INIT, bundle: 'iife', wasmLoader: 'classic' });
      assertEqual(ready.type, 'ready', `second init failed at ${ready.stage}: ${ready.message}`);
      assertOneFace(await detectIn(w, FACE));
    });
  });

  describe('module Worker, import(vision_bundle.mjs), module wasm loader (forVisionTasks(base, true))', () => {
    let w;
    before(() => (w = startFaceWorker({ module: true })));
    after(() => w?.terminate());

    it('initialises and finds one face', async () => {
      const ready = await w.request({ ...INIT, bundle: 'esm', wasmLoader: 'module' });
      assertEqual(ready.type, 'ready', `init failed at ${ready.stage}: ${ready.message}`);
      assertEqual(ready.workerKind, 'module');
      console.log(`module worker ready in ${ready.initMs} ms`);
      assertOneFace(await detectIn(w, FACE));
    });
  });

  describe('combinations that do not work (fail fast, with these messages)', () => {
    const cases = [
      { module: true, bundle: 'esm', wasmLoader: 'classic', stage: 'wasm', message: /ModuleFactory not set/ },
      { module: false, bundle: 'esm', wasmLoader: 'module', stage: 'wasm', message: /import\.meta|outside a module/ },
      { module: true, bundle: 'iife', wasmLoader: 'classic', stage: 'bundle', message: /importScripts/ },
    ];
    for (const c of cases) {
      it(`${c.module ? 'module' : 'classic'} Worker, ${c.bundle} bundle, ${c.wasmLoader} wasm loader`, async () => {
        const w = startFaceWorker({ module: c.module });
        try {
          const res = await w.request({ ...INIT, bundle: c.bundle, wasmLoader: c.wasmLoader }, [], 30_000);
          assertEqual(res.type, 'error', 'expected this combination to fail');
          assertEqual(res.stage, c.stage, 'stage');
          assert(c.message.test(res.message), `unexpected message: ${res.message}`);
        } finally {
          w.terminate();
        }
      });
    }
  });
});
