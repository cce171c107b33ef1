/**
 * The tracking worker: MediaPipe inference off the main thread so rendering never waits for it. Built as
 * one classic script (dist/tracking-worker.js) with tasks-vision inside, because MediaPipe's wasm loader
 * needs `importScripts`. Frames arrive as transferred ImageBitmaps; results go back as plain arrays in
 * source pixels, their buffers transferred. Nothing leaves the device: the worker only fetches the model
 * and wasm files, and a network guard refuses every other request (tasks-vision's usage telemetry included).
 *
 * This file only dispatches: one file per task (face-task, hand-task, segmentation-task, pose-task), the
 * shared wasm runtime, model bytes and network guard in runtime.ts, the frame's pixels and the light
 * normalisation in frame-pixels.ts. `configure` sets which tasks run, one request at a time.
 */
import type { FromWorker, TaskConfig, TaskKind, ToWorker, TrackedFace, TrackedHand, TrackedPose, TrackerConfigure, TrackerFrame, TrackerInit, TrackerResult } from '../protocol.js';
import { FaceTask } from './face-task.js';
import { FramePixels, LightStep } from './frame-pixels.js';
import { HandTask, clampNumHands } from './hand-task.js';
import { PoseTask } from './pose-task.js';
import { AssetError, modelBytes, setWasmBase, wasmRuntime, type WasmRuntime } from './runtime.js';
import { SegmentationTask } from './segmentation-task.js';
import { TaskClock } from './task-clock.js';

interface WorkerScope {
  onmessage: ((event: MessageEvent<ToWorker>) => void) | null;
  postMessage(message: FromWorker, transfer?: Transferable[]): void;
  close(): void;
}
const scope = globalThis as unknown as WorkerScope;

const KINDS: readonly TaskKind[] = ['face', 'hands', 'segmentation', 'pose'];

interface Tasks {
  face: FaceTask | null;
  hands: HandTask | null;
  segmentation: SegmentationTask | null;
  pose: PoseTask | null;
}

let config: TrackerInit | null = null;
let light: LightStep | null = null;
const tasks: Tasks = { face: null, hands: null, segmentation: null, pose: null };
const clock = new TaskClock();

/** The init message's tasks: its `tasks`, plus the face and hand models named the older way. */
function initialTasks(init: TrackerInit): TaskConfig {
  const out: TaskConfig = { ...init.tasks };
  if (init.faceModelUrl && !out.face) out.face = { modelUrl: init.faceModelUrl };
  if (init.handModelUrl && !out.hands) out.hands = { modelUrl: init.handModelUrl, numHands: init.numHands ?? 1 };
  return out;
}

/** Configure requests run one after another (task creation uses the runtime's globals, one at a time). */
let queue: Promise<unknown> = Promise.resolve();
function enqueue<T>(job: () => Promise<T>): Promise<T> {
  const next = queue.then(job);
  queue = next.catch(() => {});
  return next;
}

function running(): TaskKind[] {
  return KINDS.filter((k) => tasks[k]);
}

/**
 * Makes the running tasks those of `wanted`: new ones (or one whose model URL changed) are created from
 * the cached model bytes or a download, a changed `numHands` is set on the running hand task, and tasks
 * left out are closed. All or nothing: if anything fails, the tasks created here are closed and the ones
 * that ran keep running; the error names the URL that failed (models first, in a fixed order, then wasm).
 */
async function configure(wanted: TaskConfig): Promise<TaskKind[]> {
  const init = config!;
  const create = KINDS.filter((k) => wanted[k] && (!tasks[k] || tasks[k]!.modelUrl !== wanted[k]!.modelUrl));
  const drop = KINDS.filter((k) => tasks[k] && !wanted[k]);
  const retune = !create.includes('hands') && tasks.hands && wanted.hands && clampNumHands(wanted.hands.numHands) !== tasks.hands.numHands;
  if (!create.length && !drop.length && !retune) return running();
  // Downloads run in parallel (each model once for the worker's life, runtime.ts); a failure is reported
  // in a fixed order: face, hand, segmentation, pose model, then the wasm.
  const settled = await Promise.allSettled([
    ...create.map((k) => modelBytes(wanted[k]!.modelUrl)),
    create.length ? wasmRuntime() : Promise.resolve(null),
  ]);
  for (const r of settled) if (r.status === 'rejected') throw r.reason;
  const bytes = settled.slice(0, create.length).map((r) => (r as PromiseFulfilledResult<Uint8Array>).value);
  const rt = (settled[create.length] as PromiseFulfilledResult<WasmRuntime | null>).value;
  const made: Partial<Tasks> = {};
  try {
    for (let i = 0; i < create.length; i++) {
      const kind = create[i]!;
      const url = wanted[kind]!.modelUrl;
      const model = bytes[i]!;
      if (kind === 'face') made.face = await FaceTask.create(rt!, url, model, init);
      else if (kind === 'hands') made.hands = await HandTask.create(rt!, url, model, { numHands: wanted.hands!.numHands ?? 1, minHandDetectionConfidence: init.minHandDetectionConfidence });
      else if (kind === 'segmentation') made.segmentation = await SegmentationTask.create(rt!, url, model);
      else made.pose = await PoseTask.create(rt!, url, model);
    }
    if (retune) {
      try {
        await tasks.hands!.setNumHands(wanted.hands!.numHands ?? 1);
      } catch (error) {
        throw new AssetError(tasks.hands!.modelUrl, `could not set numHands ${wanted.hands!.numHands} (${(error as Error).message})`);
      }
    }
  } catch (error) {
    for (const k of KINDS) made[k]?.close();
    throw error;
  }
  for (const k of drop) {
    tasks[k]!.close();
    tasks[k] = null;
  }
  for (const k of create) {
    tasks[k]?.close();
    (tasks as unknown as Record<TaskKind, unknown>)[k] = made[k]!;
  }
  return running();
}

async function initialise(init: TrackerInit): Promise<void> {
  config = init;
  light = new LightStep(init.lightNormalization);
  setWasmBase(init.wasmBase);
  await enqueue(() => configure(initialTasks(init)));
}

function track(frame: TrackerFrame): void {
  const started = performance.now();
  const pixels = new FramePixels(frame.bitmap);
  const { width, height } = pixels;
  const { meanLuma, normalized } = light ? light.apply(pixels) : { meanLuma: null, normalized: false };
  const timestamp = clock.next(frame);
  const taskMs: TrackerResult['taskMs'] = {};
  const timed = <T>(kind: TaskKind, run: () => T): T => {
    const t0 = performance.now();
    try {
      return run();
    } finally {
      taskMs[kind] = performance.now() - t0;
    }
  };
  let faces: TrackedFace[] = [];
  let hands: TrackedHand[] = [];
  let poses: TrackedPose[] = [];
  let segmentation: TrackerResult['segmentation'] | null = null;
  const { face, hands: hand, segmentation: segmenter, pose } = tasks;
  if (frame.face && face) faces = timed('face', () => face.run(pixels, timestamp, frame.irisEdges !== false, !!frame.earLobes));
  if (frame.hands && hand) hands = timed('hands', () => hand.run(pixels, timestamp, !!frame.handCrops, !!frame.handImages));
  if (frame.segmentation && segmenter) segmentation = timed('segmentation', () => segmenter.run(pixels, timestamp));
  if (frame.pose && pose) poses = timed('pose', () => pose.run(pixels, timestamp));
  frame.bitmap.close();
  const transfer: Transferable[] = [
    ...faces.map((f) => f.landmarks.buffer),
    ...hands.flatMap((h) => [h.landmarks.buffer, h.worldLandmarks.buffer, ...(h.crop ? [h.crop.data.buffer] : [])]),
    ...poses.flatMap((p) => [p.landmarks.buffer, p.worldLandmarks.buffer, p.visibility.buffer]),
    ...(segmentation ? [segmentation.data.buffer] : []),
  ] as Transferable[];
  const result: TrackerResult = {
    type: 'result', id: frame.id, timestamp: frame.timestamp, taskTimestamp: timestamp, width, height,
    faces, hands, poses, taskMs,
    meanLuma, lightNormalized: normalized, inferenceMs: performance.now() - started,
  };
  if (segmentation) result.segmentation = segmentation;
  scope.postMessage(result, transfer);
}

function failure(id: number, error: unknown): FromWorker {
  return {
    type: 'error', id, code: 'asset-load-failed',
    message: (error as Error).message,
    ...(error instanceof AssetError ? { url: error.url } : {}),
  };
}

scope.onmessage = (event) => {
  const message = event.data;
  if (message.type === 'init') {
    initialise(message).then(() => scope.postMessage({ type: 'ready' }), (error: unknown) => scope.postMessage(failure(-1, error)));
  } else if (message.type === 'configure') {
    const { id, tasks: wanted } = message as TrackerConfigure;
    (config ? enqueue(() => configure(wanted)) : Promise.reject(new Error('the worker was not initialised'))).then(
      (kinds) => scope.postMessage({ type: 'configured', id, tasks: kinds }),
      (error: unknown) => scope.postMessage(failure(id, error)),
    );
  } else if (message.type === 'frame') {
    try {
      track(message);
    } catch (error) {
      message.bitmap.close();
      scope.postMessage({ type: 'error', id: message.id, code: 'tracking-failed', message: (error as Error).message });
    }
  } else if (message.type === 'dispose') {
    for (const k of KINDS) tasks[k]?.close();
    scope.close();
  }
};
