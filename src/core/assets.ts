/**
 * Where models, wasm and optional heavy libraries come from. One configurable asset base (the viewer's
 * `asset-base` attribute); by default models come from the official MediaPipe model host. Layout under a
 * self-hosted base (docs/self-hosting.md):
 *   <base>/mediapipe/wasm/vision_wasm_internal.{js,wasm}
 *   <base>/models/face_landmarker.task, hand_landmarker.task, selfie_segmentation.tflite (person mask),
 *                pose_landmarker_lite.task (body pose)
 *   <base>/models/jeeliz_head_occluder.obj (the head occluder's generic head, when a face item is mounted)
 *   <base>/opencv/index.js (calibration path only)
 */
/** The tasks-vision wasm as MediaPipe's own guides load it, pinned to the bundled version. */
export const OFFICIAL_WASM_BASE = 'https://cdn.jsdelivr.net/npm/@mediapipe/tasks-vision@1.2.3/wasm';

/** opencv.js as an ES module (the card ruler's detector), pinned to the version the SDK is tested with. */
export const OFFICIAL_OPENCV_URL = 'https://cdn.jsdelivr.net/npm/@opencvjs/web@5.0.0-release.2/lib/index.js';

/** The generic head model of the head occluder (jeeliz, Apache-2.0), pinned to a commit (docs/head-model.md). */
export const OFFICIAL_HEAD_MODEL_URL = 'https://raw.githubusercontent.com/jeeliz/jeelizFaceFilter/171048f0/demos/threejs/glassesVTO/dev/face.obj';

export const OFFICIAL_MODEL_URLS = {
  face: 'https://storage.googleapis.com/mediapipe-models/face_landmarker/face_landmarker/float16/1/face_landmarker.task',
  hand: 'https://storage.googleapis.com/mediapipe-models/hand_landmarker/hand_landmarker/float16/1/hand_landmarker.task',
  /** ImageSegmenter's selfie model (one class: the person); self-hosted as models/selfie_segmentation.tflite. */
  segmentation: 'https://storage.googleapis.com/mediapipe-models/image_segmenter/selfie_segmenter/float16/1/selfie_segmenter.tflite',
  pose: 'https://storage.googleapis.com/mediapipe-models/pose_landmarker/pose_landmarker_lite/float16/1/pose_landmarker_lite.task',
} as const;

export interface AssetUrls {
  wasmBase: string;
  faceModel: string;
  handModel: string;
  /** The tracking worker's segmentation task (items that need the person mask). */
  segmentationModelUrl: string;
  /** The tracking worker's pose task (items that need the body). */
  poseModelUrl: string;
  /** The head occluder's generic head (OBJ), loaded when a face item is mounted. */
  headModel: string;
  opencv: string;
}

function resolveUrl(path: string, base: string): string {
  try {
    return new URL(path, base).href;
  } catch {
    return path;
  }
}

/**
 * The URLs for an asset base. Without a base, models come from the official MediaPipe model host, the
 * wasm and opencv.js from their pinned npm packages on jsDelivr; production sites should self-host (set
 * `asset-base`).
 */
export function assetUrls(assetBase: string | null, pageUrl: string): AssetUrls {
  if (assetBase) {
    const base = resolveUrl(assetBase.endsWith('/') ? assetBase : `${assetBase}/`, pageUrl);
    return {
      wasmBase: resolveUrl('mediapipe/wasm', base),
      faceModel: resolveUrl('models/face_landmarker.task', base),
      handModel: resolveUrl('models/hand_landmarker.task', base),
      segmentationModelUrl: resolveUrl('models/selfie_segmentation.tflite', base),
      poseModelUrl: resolveUrl('models/pose_landmarker_lite.task', base),
      headModel: resolveUrl('models/jeeliz_head_occluder.obj', base),
      opencv: resolveUrl('opencv/index.js', base),
    };
  }
  return {
    wasmBase: OFFICIAL_WASM_BASE,
    faceModel: OFFICIAL_MODEL_URLS.face,
    handModel: OFFICIAL_MODEL_URLS.hand,
    segmentationModelUrl: OFFICIAL_MODEL_URLS.segmentation,
    poseModelUrl: OFFICIAL_MODEL_URLS.pose,
    headModel: OFFICIAL_HEAD_MODEL_URL,
    opencv: OFFICIAL_OPENCV_URL,
  };
}

/** Resolves a product's own asset URL (a glTF) against the page. */
export function resolveProductAsset(path: string, pageUrl: string): string {
  return resolveUrl(path, pageUrl);
}
