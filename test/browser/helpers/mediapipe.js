// Shared MediaPipe setup for browser tests: everything comes from the local asset base (no CDN).
export const ASSET_BASE = '/assets';
export const VISION_BUNDLE = '/node_modules/@mediapipe/tasks-vision/vision_bundle.mjs';
export const WASM_BASE = `${ASSET_BASE}/mediapipe/wasm`;
export const MODELS = {
  face: `${ASSET_BASE}/models/face_landmarker.task`,
  hand: `${ASSET_BASE}/models/hand_landmarker.task`,
  handLite: `${ASSET_BASE}/models/hand_landmarker_lite.task`,
  selfie: `${ASSET_BASE}/models/selfie_segmentation.tflite`,
};

let visionPromise;
/** Imports tasks-vision once and resolves its wasm fileset from the asset base. */
export function loadVision() {
  visionPromise ??= (async () => {
    const vision = await import(VISION_BUNDLE);
    const fileset = await vision.FilesetResolver.forVisionTasks(WASM_BASE);
    return { vision, fileset };
  })();
  return visionPromise;
}

/** A FaceLandmarker on the CPU delegate (IMAGE mode unless told otherwise). */
export async function createFaceLandmarker(options = {}) {
  const { vision, fileset } = await loadVision();
  return vision.FaceLandmarker.createFromOptions(fileset, {
    baseOptions: { modelAssetPath: MODELS.face, delegate: 'CPU' },
    runningMode: 'IMAGE',
    numFaces: 1,
    ...options,
  });
}
