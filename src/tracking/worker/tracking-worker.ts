/**
 * The tracking worker: MediaPipe inference off the main thread so rendering never waits for it. Built as
 * one classic script (dist/tracking-worker.js) with tasks-vision inside, because MediaPipe's wasm loader
 * needs `importScripts`. Frames arrive as transferred ImageBitmaps; results go back as plain arrays in
 * source pixels. Nothing leaves the device: the worker only fetches the model and wasm files, and a network
 * guard refuses every other request (tasks-vision's usage telemetry included).
 */
import { FaceLandmarker, FilesetResolver, HandLandmarker } from '@mediapipe/tasks-vision';
import { LIGHT_DEFAULTS, meanLuma, normalizeLight } from '../light.js';
import { grayHandCrop } from '../hand-crop.js';
import { LEFT_HAND_LABEL, MIRROR_PATIENCE_FRAMES, mirrorHandLandmarks, shouldMirrorHand, unmirrorLabel } from '../hand-mirror.js';
import { landmarkToPixel } from '../../math/camera.js';
import { fitFaceIrises, greyOf } from '../iris-edges.js';
import { assetAllowList, installNetworkGuard } from './network-guard.js';
import type { FromWorker, ToWorker, TrackedFace, TrackedHand, TrackerFrame, TrackerInit } from '../protocol.js';

interface WorkerScope {
  onmessage: ((event: MessageEvent<ToWorker>) => void) | null;
  postMessage(message: FromWorker): void;
  close(): void;
}
const scope = globalThis as unknown as WorkerScope;

let config: TrackerInit | null = null;
let face: FaceLandmarker | null = null;
let hands: HandLandmarker | null = null;
let lastTimestamp = 0;
let canvas: OffscreenCanvas | null = null;
let context: OffscreenCanvasRenderingContext2D | null = null;
let probe: OffscreenCanvasRenderingContext2D | null = null;
let dim = false;
let frameCount = 0;
let toldBlocked = false;

class AssetError extends Error {
  constructor(readonly url: string, message: string) {
    super(message);
  }
}

async function fetchModel(url: string): Promise<Uint8Array> {
  let response: Response;
  try {
    response = await fetch(url);
  } catch (error) {
    throw new AssetError(url, `could not fetch ${url} (${(error as Error).message})`);
  }
  if (!response.ok) throw new AssetError(url, `${url} answered HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/** Model URLs the network guard lets through: those of `init` and of every later `load`. */
const modelUrls = new Set<string>();

function guard(init: TrackerInit): void {
  // Before tasks-vision starts: its telemetry POSTs are refused from the first one on. Installing again
  // (a later `load` with a new model URL) replaces the rule.
  installNetworkGuard({
    allow: assetAllowList([...modelUrls], [init.wasmBase], (globalThis as { location?: { href: string } }).location?.href ?? 'http://localhost/'),
    onBlocked: (method, url) => {
      if (toldBlocked) return;
      toldBlocked = true;
      console.info(`TrueSize Try-On: refused ${method} ${new URL(url).origin} from the tracking worker; it only fetches its own model and wasm files (docs/self-hosting.md).`);
    },
  });
}

/** What tasks-vision's emscripten loader leaves on the worker's global scope. */
interface EmscriptenScope {
  ModuleFactory?: unknown;
  Module?: Record<string, unknown>;
  importScripts(...urls: string[]): void;
}

interface WasmRuntime {
  /** The loader script's module factory (emscripten MODULARIZE: one call per instance). */
  factory: unknown;
  /** The wasm, compiled once. */
  module: WebAssembly.Module;
  wasmBinaryPath: string;
}

let runtime: Promise<WasmRuntime> | null = null;

/**
 * MediaPipe's wasm, fetched and compiled once for the worker's life. tasks-vision runs the loader script
 * and fetches and compiles the 14 MB binary again for every landmarker it creates (face, then hands), so
 * the worker loads both itself and hands each landmarker the same factory and compiled module (through
 * emscripten's `instantiateWasm` hook). Same requests as before (no blob: URLs), so the CSP stays as
 * documented in docs/self-hosting.md.
 */
function wasmRuntime(wasmBase: string): Promise<WasmRuntime> {
  runtime ??= (async () => {
    const resolved = await FilesetResolver.forVisionTasks(wasmBase);
    const bytes = await fetchModel(resolved.wasmBinaryPath);
    let module: WebAssembly.Module;
    try {
      module = await WebAssembly.compile(bytes as BufferSource);
    } catch (error) {
      throw new AssetError(resolved.wasmBinaryPath, `could not compile MediaPipe wasm (${(error as Error).message})`);
    }
    const em = globalThis as unknown as EmscriptenScope;
    try {
      em.importScripts(resolved.wasmLoaderPath);
    } catch (error) {
      throw new AssetError(resolved.wasmLoaderPath, `could not load ${resolved.wasmLoaderPath} (${(error as Error).message})`);
    }
    const factory = em.ModuleFactory;
    if (typeof factory !== 'function') throw new AssetError(resolved.wasmLoaderPath, `${resolved.wasmLoaderPath} defined no ModuleFactory`);
    return { factory, module, wasmBinaryPath: resolved.wasmBinaryPath };
  })();
  runtime.catch(() => { runtime = null; });
  return runtime;
}

/**
 * Creates one tasks-vision task on the shared runtime: the factory and an `instantiateWasm` that
 * instantiates the compiled module are put where tasks-vision's loader looks (`self.ModuleFactory`,
 * `self.Module`; it clears both after use), and an empty loader path tells it not to run the script again.
 * Creations run one at a time (`loadModels`), so the globals belong to this one.
 */
async function createTask<T>(rt: WasmRuntime, create: (fileset: { wasmLoaderPath: string; wasmBinaryPath: string }) => Promise<T>): Promise<T> {
  const em = globalThis as unknown as EmscriptenScope;
  let failed: (error: unknown) => void = () => {};
  const failure = new Promise<never>((_, reject) => { failed = reject; });
  em.ModuleFactory = rt.factory;
  em.Module = {
    instantiateWasm: (imports: WebAssembly.Imports, done: (instance: WebAssembly.Instance) => void) => {
      WebAssembly.instantiate(rt.module, imports).then(done, failed);
      return {};
    },
  };
  try {
    return await Promise.race([create({ wasmLoaderPath: '', wasmBinaryPath: rt.wasmBinaryPath }), failure]);
  } finally {
    em.ModuleFactory = undefined;
    em.Module = undefined;
  }
}

/** Loads run one after another, so two overlapping requests never create the same landmarker twice. */
let loading: Promise<void> = Promise.resolve();
function loadModels(urls: { faceModelUrl?: string | undefined; handModelUrl?: string | undefined }): Promise<void> {
  const next = loading.then(() => createLandmarkers(urls));
  loading = next.catch(() => {});
  return next;
}

/** Creates the landmarkers asked for that do not run yet; models already loaded are not fetched again. */
async function createLandmarkers(urls: { faceModelUrl?: string | undefined; handModelUrl?: string | undefined }): Promise<void> {
  const init = config!;
  const wantFace = !face && urls.faceModelUrl ? urls.faceModelUrl : null;
  const wantHand = !hands && urls.handModelUrl ? urls.handModelUrl : null;
  if (!wantFace && !wantHand) return;
  for (const u of [wantFace, wantHand]) if (u) modelUrls.add(u);
  guard(init);
  const wasmBase = init.wasmBase.replace(/\/$/, '');
  // Downloads run in parallel; a failure is reported in a fixed order (face model, hand model, wasm).
  const settled = await Promise.allSettled([
    wantFace ? fetchModel(wantFace) : Promise.resolve(null),
    wantHand ? fetchModel(wantHand) : Promise.resolve(null),
    wasmRuntime(wasmBase),
  ] as const);
  for (const r of settled) if (r.status === 'rejected') throw r.reason;
  const faceModel = (settled[0] as PromiseFulfilledResult<Uint8Array | null>).value;
  const handModel = (settled[1] as PromiseFulfilledResult<Uint8Array | null>).value;
  const rt = (settled[2] as PromiseFulfilledResult<WasmRuntime>).value;
  try {
    if (faceModel && !face) {
      face = await createTask(rt, (files) => FaceLandmarker.createFromOptions(files, {
        baseOptions: { modelAssetBuffer: faceModel, delegate: 'CPU' },
        runningMode: 'VIDEO',
        numFaces: 1,
        minFaceDetectionConfidence: init.minFaceDetectionConfidence,
        minFacePresenceConfidence: init.minFacePresenceConfidence,
        minTrackingConfidence: init.minFacePresenceConfidence,
      }));
    }
    if (handModel && !hands) {
      hands = await createTask(rt, (files) => HandLandmarker.createFromOptions(files, {
        baseOptions: { modelAssetBuffer: handModel, delegate: 'CPU' },
        runningMode: 'VIDEO',
        numHands: init.numHands ?? 1,
        minHandDetectionConfidence: init.minHandDetectionConfidence,
        minHandPresenceConfidence: init.minHandDetectionConfidence,
        minTrackingConfidence: init.minHandDetectionConfidence,
      }));
    }
  } catch (error) {
    const url = `${wasmBase}/vision_wasm_internal.wasm`;
    throw new AssetError(url, `could not start MediaPipe from ${wasmBase} (${(error as Error).message})`);
  }
}

async function initialise(init: TrackerInit): Promise<void> {
  config = init;
  guard(init);
  await loadModels(init);
}

/** Decides whether this frame needs light normalisation; measures the mean on a 64x48 thumbnail. */
function measureLight(bitmap: ImageBitmap): number | null {
  if (!config || config.lightNormalization === 'off') return null;
  if (config.lightNormalization === 'on') return null;
  // Re-measure every 10th frame: light changes slowly.
  if (frameCount % 10 !== 0) return null;
  if (!probe) probe = new OffscreenCanvas(64, 48).getContext('2d', { willReadFrequently: true });
  if (!probe) return null;
  probe.drawImage(bitmap, 0, 0, 64, 48);
  const mean = meanLuma(probe.getImageData(0, 0, 64, 48));
  dim = mean < LIGHT_DEFAULTS.dimThreshold;
  return mean;
}

/** Handedness (unmirrored terms) of the first hand of the last frame, for the mirrored tracking of left hands. */
let lastHandLabel: 'Left' | 'Right' | null = null;
let mirrorMisses = 0;
let mirrorBuffer: ImageData | null = null;

/** The image mirrored left to right (into a reused buffer). */
function mirrorImage(image: ImageData): ImageData {
  const { width, height } = image;
  if (!mirrorBuffer || mirrorBuffer.width !== width || mirrorBuffer.height !== height) mirrorBuffer = new ImageData(width, height);
  const src = new Uint32Array(image.data.buffer, image.data.byteOffset, width * height);
  const dst = new Uint32Array(mirrorBuffer.data.buffer, mirrorBuffer.data.byteOffset, width * height);
  for (let y = 0, row = 0; y < height; y++, row += width) for (let x = 0; x < width; x++) dst[row + x] = src[row + width - 1 - x]!;
  return mirrorBuffer;
}

function pixels(bitmap: ImageBitmap): ImageData {
  if (!canvas || canvas.width !== bitmap.width || canvas.height !== bitmap.height) {
    canvas = new OffscreenCanvas(bitmap.width, bitmap.height);
    context = canvas.getContext('2d', { willReadFrequently: true });
  }
  context!.drawImage(bitmap, 0, 0);
  return context!.getImageData(0, 0, bitmap.width, bitmap.height);
}

let eyeContext: OffscreenCanvasRenderingContext2D | null = null;

/**
 * Grey pixels of a frame box for the iris edge fit: from the frame's pixels when they have been read
 * anyway (light normalisation), else by drawing only that box of the bitmap to a small canvas.
 */
function eyePixels(source: ImageBitmap | ImageData, box: { x: number; y: number; width: number; height: number }): Uint8Array | null {
  if (source instanceof ImageData) return greyOf(source.data, source.width, box.x, box.y, box.width, box.height);
  if (!eyeContext) eyeContext = new OffscreenCanvas(box.width, box.height).getContext('2d', { willReadFrequently: true });
  if (!eyeContext) return null;
  const c = eyeContext.canvas;
  if (c.width < box.width || c.height < box.height) {
    c.width = Math.max(c.width, box.width);
    c.height = Math.max(c.height, box.height);
  }
  eyeContext.drawImage(source, box.x, box.y, box.width, box.height, 0, 0, box.width, box.height);
  return greyOf(eyeContext.getImageData(0, 0, box.width, box.height).data, box.width, 0, 0, box.width, box.height);
}

function track(frame: TrackerFrame): void {
  const started = performance.now();
  const { bitmap } = frame;
  const width = bitmap.width;
  const height = bitmap.height;
  const meanBefore = measureLight(bitmap);
  let input: ImageBitmap | ImageData = bitmap;
  let normalized = false;
  if (config && (config.lightNormalization === 'on' || (config.lightNormalization === 'auto' && dim))) {
    const image = pixels(bitmap);
    normalized = normalizeLight(image, { force: config.lightNormalization === 'on' }).applied;
    input = image;
  }
  frameCount++;
  const timestamp = Math.max(lastTimestamp + 1, Math.round(frame.timestamp));
  lastTimestamp = timestamp;
  const faces: TrackedFace[] = [];
  const handsOut: TrackedHand[] = [];
  if (frame.face && face) {
    const result = face.detectForVideo(input, timestamp);
    for (const lm of result.faceLandmarks) {
      const out = new Float32Array(lm.length * 3);
      lm.forEach((p, i) => { out[i * 3] = landmarkToPixel(p.x, width); out[i * 3 + 1] = landmarkToPixel(p.y, height); out[i * 3 + 2] = p.z * width; });
      const tracked: TrackedFace = { landmarks: out };
      // Landmarks are in pixels with pixel centres at integers (landmarkToPixel): pixel (i, j)'s centre is (i, j).
      if (frame.irisEdges !== false && lm.length >= 478) tracked.iris = fitFaceIrises(out, width, height, (box) => eyePixels(input, box), 0);
      faces.push(tracked);
    }
  }
  if (frame.hands && hands) {
    // While calibrating (hand crops on), a hand that was a left one last frame is tracked on the mirrored
    // frame, where it is a right hand (MediaPipe's landmarks of left hands carry a bias every view shares,
    // ../hand-mirror.ts); its landmarks are mirrored back.
    const mirror = !!frame.handCrops && shouldMirrorHand(lastHandLabel);
    if (mirror && !(input instanceof ImageData)) input = pixels(bitmap);
    const result = hands.detectForVideo(mirror ? mirrorImage(input as ImageData) : input, timestamp);
    // A mirrored frame without a hand keeps the mirroring for a few frames (MIRROR_PATIENCE_FRAMES).
    if (!result.landmarks.length && mirror && ++mirrorMisses <= MIRROR_PATIENCE_FRAMES) lastHandLabel = LEFT_HAND_LABEL;
    else lastHandLabel = null;
    if (result.landmarks.length) mirrorMisses = 0;
    result.landmarks.forEach((lm, h) => {
      const world = result.worldLandmarks[h] ?? [];
      const out = new Float32Array(63);
      const w = new Float32Array(63);
      lm.forEach((p, i) => { out[i * 3] = landmarkToPixel(p.x, width); out[i * 3 + 1] = landmarkToPixel(p.y, height); out[i * 3 + 2] = p.z * width; });
      world.forEach((p, i) => { w[i * 3] = p.x; w[i * 3 + 1] = p.y; w[i * 3 + 2] = p.z; });
      const category = result.handedness[h]?.[0];
      let label: 'Left' | 'Right' = category?.categoryName === 'Left' ? 'Left' : 'Right';
      if (mirror) {
        mirrorHandLandmarks(out, w, width);
        label = unmirrorLabel(label);
      }
      if (h === 0) lastHandLabel = label;
      const hand: TrackedHand = { landmarks: out, worldLandmarks: w, handedness: label, score: category?.score ?? 0 };
      if (frame.handCrops) {
        if (!(input instanceof ImageData)) input = pixels(bitmap);
        hand.crop = grayHandCrop(input, out);
      }
      handsOut.push(hand);
    });
  }
  bitmap.close();
  const transfer = [
    ...faces.map((f) => f.landmarks.buffer),
    ...handsOut.flatMap((h) => [h.landmarks.buffer, h.worldLandmarks.buffer, ...(h.crop ? [h.crop.data.buffer] : [])]),
  ];
  (scope.postMessage as (m: FromWorker, t: Transferable[]) => void)(
    { type: 'result', id: frame.id, timestamp: frame.timestamp, width, height, faces, hands: handsOut, meanLuma: meanBefore, lightNormalized: normalized, inferenceMs: performance.now() - started },
    transfer as Transferable[],
  );
}

scope.onmessage = (event) => {
  const message = event.data;
  if (message.type === 'init') {
    initialise(message).then(
      () => scope.postMessage({ type: 'ready' }),
      (error: unknown) =>
        scope.postMessage({
          type: 'error', id: -1, code: 'asset-load-failed',
          message: (error as Error).message,
          ...(error instanceof AssetError ? { url: error.url } : {}),
        }),
    );
  } else if (message.type === 'load') {
    const id = message.id;
    (config ? loadModels(message) : Promise.reject(new Error('the worker was not initialised'))).then(
      () => scope.postMessage({ type: 'loaded', id }),
      (error: unknown) =>
        scope.postMessage({
          type: 'error', id, code: 'asset-load-failed',
          message: (error as Error).message,
          ...(error instanceof AssetError ? { url: error.url } : {}),
        }),
    );
  } else if (message.type === 'frame') {
    try {
      track(message);
    } catch (error) {
      message.bitmap.close();
      scope.postMessage({ type: 'error', id: message.id, code: 'tracking-failed', message: (error as Error).message });
    }
  } else if (message.type === 'dispose') {
    face?.close();
    hands?.close();
    scope.close();
  }
};
