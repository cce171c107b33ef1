// Worker that runs MediaPipe FaceLandmarker (tasks-vision 1.2.3) off the main thread, used by
// test/browser/worker-mediapipe.test.js to prove the lead's worker plan. The file has no import/export
// statements, so the same file runs as a classic Worker and as a module Worker ({ type: 'module' }).
//
// Protocol (postMessage):
//   -> { type: 'init', bundle: 'iife' | 'esm', wasmLoader: 'classic' | 'module', wasmBase, modelAssetPath }
//   <- { type: 'ready', workerKind, bundle, wasmLoader, initMs }
//   -> { type: 'detect', bitmap }          (ImageBitmap, transferred)
//   <- { type: 'result', faces, landmarks, blendshapes, matrices, firstPoint, ms }
//   <- { type: 'error', stage, message }    (stage: 'bundle' | 'wasm' | 'detect')
//
// bundle 'iife': importScripts(vision_bundle.js), which defines the global `Vision` (classic worker only;
//   the same as an IIFE worker bundle with tasks-vision inlined).
// bundle 'esm':  await import(vision_bundle.mjs) (works in classic and module workers).
// wasmLoader 'classic': FilesetResolver.forVisionTasks(base) -> vision_wasm_internal.js, which tasks-vision
//   loads with importScripts(); it defines `var ModuleFactory`.
// wasmLoader 'module': FilesetResolver.forVisionTasks(base, true) -> vision_wasm_module_internal.js, an ES
//   module that tasks-vision loads with import() when importScripts throws (module workers).

const TASKS_VISION = '/node_modules/@mediapipe/tasks-vision';
const workerKind = (() => {
  try {
    importScripts(); // no-op in a classic worker, TypeError in a module worker
    return 'classic';
  } catch {
    return 'module';
  }
})();

let landmarker;

async function init(msg) {
  const t0 = performance.now();
  let vision;
  try {
    if (msg.bundle === 'iife') {
      importScripts(`${TASKS_VISION}/vision_bundle.js`);
      vision = self.Vision;
      if (!vision?.FaceLandmarker) throw new Error('vision_bundle.js did not define self.Vision');
    } else {
      vision = await import(`${TASKS_VISION}/vision_bundle.mjs`);
    }
  } catch (err) {
    throw Object.assign(new Error(String(err?.message ?? err)), { stage: 'bundle' });
  }
  try {
    landmarker?.close(); // a second init replaces the task (proves a worker can create several tasks)
    const fileset = await vision.FilesetResolver.forVisionTasks(msg.wasmBase, msg.wasmLoader === 'module');
    landmarker = await vision.FaceLandmarker.createFromOptions(fileset, {
      baseOptions: { modelAssetPath: msg.modelAssetPath, delegate: 'CPU' },
      runningMode: 'IMAGE',
      numFaces: 1,
      outputFaceBlendshapes: true,
      outputFacialTransformationMatrixes: true,
    });
  } catch (err) {
    throw Object.assign(new Error(String(err?.message ?? err)), { stage: 'wasm' });
  }
  return { type: 'ready', workerKind, bundle: msg.bundle, wasmLoader: msg.wasmLoader, initMs: Math.round(performance.now() - t0) };
}

function detect(bitmap) {
  const t0 = performance.now();
  try {
    const r = landmarker.detect(bitmap);
    const first = r.faceLandmarks[0]?.[1];
    return {
      type: 'result',
      faces: r.faceLandmarks.length,
      landmarks: r.faceLandmarks[0]?.length ?? 0,
      blendshapes: r.faceBlendshapes[0]?.categories.length ?? 0,
      matrices: r.facialTransformationMatrixes.length,
      firstPoint: first ? [first.x, first.y, first.z] : null,
      ms: Math.round(performance.now() - t0),
    };
  } catch (err) {
    throw Object.assign(new Error(String(err?.message ?? err)), { stage: 'detect' });
  } finally {
    bitmap.close();
  }
}

self.onmessage = async ({ data }) => {
  try {
    if (data.type === 'init') self.postMessage(await init(data));
    else if (data.type === 'detect') self.postMessage(detect(data.bitmap));
    else if (data.type === 'close') {
      landmarker?.close();
      self.postMessage({ type: 'closed' });
    }
  } catch (err) {
    self.postMessage({ type: 'error', stage: err.stage ?? 'unknown', message: err.message, workerKind });
  }
};
