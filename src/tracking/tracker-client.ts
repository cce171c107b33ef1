/**
 * The page side of the tracking worker: starts it, sets which tasks it runs (`configure`, without
 * restarting it), sends frames one at a time (a new frame is sent only when the previous result is back,
 * so a slow device drops frames instead of queueing them) and turns worker failures into TryOnErrors.
 */
import { TryOnError } from '../core/errors.js';
import type { FromWorker, LightNormalization, TaskConfig, TaskKind, TrackerConfigure, TrackerInit, TrackerResult } from './protocol.js';
import { startWorker } from '../core/worker.js';

/** The tasks of a worker (`configure`): a kind left out or null is not run. */
export type TrackerTasks = TaskConfig;

/** What a frame asks the worker to run. */
export interface TrackRequest {
  face: boolean;
  hands: boolean;
  segmentation?: boolean;
  pose?: boolean;
  /** A grey crop of each hand, with left hands tracked mirrored (calibration's landmark refinement). */
  handCrops?: boolean;
  /** A finer grey crop of each hand, tracked as it is (items that read the hand's pixels). */
  handImages?: boolean;
  /** Each face's ear lobes found on the frame (items that hang from them). */
  earLobes?: boolean;
  /** A frame of a still photo: tracked on the worker's fixed still clock, so a photo gives the same result every time. */
  still?: boolean;
}

function sameTasks(a: TaskConfig, b: TaskConfig): boolean {
  return a.face?.modelUrl === b.face?.modelUrl
    && a.hands?.modelUrl === b.hands?.modelUrl
    && (a.hands?.numHands ?? 1) === (b.hands?.numHands ?? 1)
    && a.segmentation?.modelUrl === b.segmentation?.modelUrl
    && a.pose?.modelUrl === b.pose?.modelUrl;
}

function checkTasks(tasks: TaskConfig): void {
  const n = tasks.hands?.numHands;
  if (n !== undefined && n !== 1 && n !== 2) throw new RangeError(`numHands must be 1 or 2, not ${n}`);
  for (const k of ['face', 'hands', 'segmentation', 'pose'] as const) {
    const t = tasks[k];
    if (t && (typeof t.modelUrl !== 'string' || !t.modelUrl)) throw new TypeError(`tasks.${k}.modelUrl must be a URL`);
  }
}

export interface TrackerClientOptions {
  workerUrl: string;
  wasmBase: string;
  faceModelUrl?: string;
  handModelUrl?: string;
  numHands?: number;
  /** The first tasks (besides faceModelUrl / handModelUrl): e.g. `{ segmentation: { modelUrl } }`. */
  tasks?: TaskConfig;
  lightNormalization?: LightNormalization;
  minFaceDetectionConfidence?: number;
  minFacePresenceConfidence?: number;
  minHandDetectionConfidence?: number;
}

export class TrackerClient {
  private worker: Worker | null = null;
  private nextId = 1;
  private pending = new Map<number, { resolve: (r: TrackerResult) => void; reject: (e: TryOnError) => void }>();
  /** `configure` requests in flight (kept apart from frames: they do not make the tracker `busy`). */
  private configures = new Map<number, { resolve: (kinds: TaskKind[]) => void; reject: (e: TryOnError) => void }>();
  /** The tasks the worker runs, as it last confirmed. */
  private committed: TaskConfig = {};
  /** The tasks it runs or is being configured to run (what `has` reports). */
  private desired: TaskConfig = {};
  /** Configure requests run one after another; each waits for the one before. */
  private chain: Promise<unknown> = Promise.resolve();
  private readyPromise: Promise<void> | null = null;
  private failure: TryOnError | null = null;

  constructor(private readonly options: TrackerClientOptions) {}

  /** Starts the worker and loads the models; rejects with `asset-load-failed` naming the URL. */
  start(): Promise<void> {
    if (this.readyPromise) return this.readyPromise;
    const tasks: TaskConfig = { ...this.options.tasks };
    if (this.options.faceModelUrl && !tasks.face) tasks.face = { modelUrl: this.options.faceModelUrl };
    if (this.options.handModelUrl && !tasks.hands) tasks.hands = { modelUrl: this.options.handModelUrl, numHands: this.options.numHands ?? 1 };
    this.readyPromise = new Promise<void>((resolve, reject) => {
      checkTasks(tasks);
      let worker: Worker;
      try {
        worker = startWorker(this.options.workerUrl, 'truesize-tracking');
      } catch (error) {
        reject(new TryOnError('asset-load-failed', `Could not start the tracking worker ${this.options.workerUrl}. Serve dist/tracking-worker.js beside the SDK or set the worker-url attribute.`, { cause: error, url: this.options.workerUrl }));
        return;
      }
      this.worker = worker;
      worker.onerror = (event) => {
        event.preventDefault();
        const error = new TryOnError('asset-load-failed', `The tracking worker ${this.options.workerUrl} failed to load or crashed (${event.message || 'no detail'}). Check that the file is served with a JavaScript MIME type.`, { url: this.options.workerUrl });
        this.fail(error);
        reject(error);
      };
      worker.onmessage = (event: MessageEvent<FromWorker>) => {
        const message = event.data;
        if (message.type === 'ready') {
          this.committed = this.desired;
          resolve();
        } else if (message.type === 'error') {
          const opts = message.url ? { url: message.url } : {};
          const hint = message.code === 'asset-load-failed'
            ? ' Check the asset-base attribute, or self-host the models and wasm (docs/self-hosting.md).'
            : '';
          const error = new TryOnError(message.code, `${message.message}.${hint}`, opts);
          if (message.id === -1) {
            this.fail(error);
            reject(error);
          } else if (this.configures.has(message.id)) {
            this.configures.get(message.id)!.reject(error);
            this.configures.delete(message.id);
          } else {
            this.pending.get(message.id)?.reject(error);
            this.pending.delete(message.id);
          }
        } else if (message.type === 'configured') {
          this.configures.get(message.id)?.resolve(message.tasks);
          this.configures.delete(message.id);
        } else if (message.type === 'result') {
          this.pending.get(message.id)?.resolve(message);
          this.pending.delete(message.id);
        }
      };
      const init: TrackerInit = {
        type: 'init',
        wasmBase: this.options.wasmBase,
        lightNormalization: this.options.lightNormalization ?? 'auto',
        minFaceDetectionConfidence: this.options.minFaceDetectionConfidence ?? 0.5,
        minFacePresenceConfidence: this.options.minFacePresenceConfidence ?? 0.6,
        minHandDetectionConfidence: this.options.minHandDetectionConfidence ?? 0.5,
        numHands: this.options.numHands ?? 1,
      };
      init.tasks = this.desired = tasks;
      worker.postMessage(init);
    });
    return this.readyPromise;
  }

  /** Whether the worker runs (or is being configured to run) this task; 'hand' is 'hands'. */
  has(kind: TaskKind | 'hand'): boolean {
    return !!this.desired[kind === 'hand' ? 'hands' : kind];
  }

  /** The tasks the worker runs or is being configured to run. */
  get tasks(): TaskConfig {
    return { ...this.desired };
  }

  /**
   * Sets the tasks the running worker runs: the complete set, a kind left out is dropped (and closed). No
   * restart; the wasm is reused, and no model is downloaded twice (a task dropped and added again is made
   * from the bytes the worker kept); a new `hands.numHands` (1 or 2) is set on the running hand task.
   * Tracking of what runs goes on meanwhile. Resolves once the worker runs them (`tasks` lists them); a
   * model that fails to load rejects with `asset-load-failed` naming its URL and leaves the tracker as it
   * was. Requests run in order.
   */
  async configure(tasks: TrackerTasks): Promise<void> {
    checkTasks(tasks);
    const wanted: TaskConfig = {};
    for (const k of ['face', 'hands', 'segmentation', 'pose'] as const) if (tasks[k]) (wanted as Record<string, unknown>)[k] = { ...tasks[k] };
    await this.enqueue(() => wanted);
  }

  /**
   * Adds face and hand landmarkers to the running worker (a thin wrapper of `configure` that never drops a
   * task): only models it does not run are loaded. A model that fails to load rejects with
   * `asset-load-failed` (naming the URL) and leaves the tracker as it was.
   */
  async load(urls: { faceModelUrl?: string; handModelUrl?: string }): Promise<void> {
    await this.enqueue((current) => {
      const next: TaskConfig = { ...current };
      if (urls.faceModelUrl && !next.face) next.face = { modelUrl: urls.faceModelUrl };
      if (urls.handModelUrl && !next.hands) next.hands = { modelUrl: urls.handModelUrl, numHands: this.options.numHands ?? 1 };
      return next;
    });
  }

  /** Runs one configure request after those before it; `next` gets the tasks that run when it is its turn. */
  private enqueue(next: (current: TaskConfig) => TaskConfig): Promise<TaskKind[]> {
    const run = async (): Promise<TaskKind[]> => {
      if (this.failure) throw this.failure;
      await this.start();
      const worker = this.worker;
      if (!worker) throw new TryOnError('tracking-failed', 'The tracker was disposed.');
      const wanted = next(this.committed);
      const kinds = (['face', 'hands', 'segmentation', 'pose'] as const).filter((k) => wanted[k]);
      if (sameTasks(wanted, this.committed)) return kinds;
      const message: TrackerConfigure = { type: 'configure', id: this.nextId++, tasks: wanted };
      this.desired = wanted;
      try {
        const ran = await new Promise<TaskKind[]>((resolve, reject) => {
          this.configures.set(message.id, { resolve, reject });
          worker.postMessage(message);
        });
        this.committed = wanted;
        return ran;
      } catch (error) {
        this.desired = this.committed;
        throw error;
      }
    };
    const result = this.chain.then(run, run);
    this.chain = result.catch(() => {});
    return result;
  }

  get busy(): boolean {
    return this.pending.size > 0;
  }

  /** Tracks one frame with the tasks asked for (those the worker runs). The bitmap is transferred (closed for the caller). */
  async track(bitmap: ImageBitmap, timestamp: number, what: TrackRequest): Promise<TrackerResult> {
    if (this.failure) throw this.failure;
    await this.start();
    const worker = this.worker;
    if (!worker) throw new TryOnError('tracking-failed', 'The tracker was disposed.');
    const id = this.nextId++;
    return new Promise<TrackerResult>((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      worker.postMessage({
        type: 'frame', id, timestamp, bitmap,
        face: what.face, hands: what.hands, segmentation: what.segmentation ?? false, pose: what.pose ?? false,
        handCrops: what.handCrops ?? false, handImages: what.handImages ?? false, earLobes: what.earLobes ?? false, still: what.still ?? false,
      }, [bitmap]);
    });
  }

  private fail(error: TryOnError): void {
    this.failure = error;
    for (const p of this.pending.values()) p.reject(error);
    this.pending.clear();
    for (const p of this.configures.values()) p.reject(error);
    this.configures.clear();
  }

  dispose(): void {
    if (this.worker) {
      this.worker.postMessage({ type: 'dispose' });
      this.worker.terminate();
      this.worker = null;
    }
    this.fail(new TryOnError('aborted', 'The tracker was disposed.'));
  }
}
