/**
 * The page side of the tracking worker: starts it, sends frames one at a time (a new frame is sent only
 * when the previous result is back, so a slow device drops frames instead of queueing them) and turns
 * worker failures into TryOnErrors.
 */
import { TryOnError } from '../core/errors.js';
import type { FromWorker, LightNormalization, TrackerInit, TrackerResult } from './protocol.js';

export interface TrackerClientOptions {
  workerUrl: string;
  wasmBase: string;
  faceModelUrl?: string;
  handModelUrl?: string;
  numHands?: number;
  lightNormalization?: LightNormalization;
  minFaceDetectionConfidence?: number;
  minFacePresenceConfidence?: number;
  minHandDetectionConfidence?: number;
}

export class TrackerClient {
  private worker: Worker | null = null;
  private nextId = 1;
  private pending = new Map<number, { resolve: (r: TrackerResult) => void; reject: (e: TryOnError) => void }>();
  private readyPromise: Promise<void> | null = null;
  private failure: TryOnError | null = null;

  constructor(private readonly options: TrackerClientOptions) {}

  /** Starts the worker and loads the models; rejects with `asset-load-failed` naming the URL. */
  start(): Promise<void> {
    if (this.readyPromise) return this.readyPromise;
    this.readyPromise = new Promise<void>((resolve, reject) => {
      let worker: Worker;
      try {
        worker = new Worker(this.options.workerUrl, { name: 'truesize-tracking' });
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
          } else {
            this.pending.get(message.id)?.reject(error);
            this.pending.delete(message.id);
          }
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
      if (this.options.faceModelUrl) init.faceModelUrl = this.options.faceModelUrl;
      if (this.options.handModelUrl) init.handModelUrl = this.options.handModelUrl;
      worker.postMessage(init);
    });
    return this.readyPromise;
  }

  get busy(): boolean {
    return this.pending.size > 0;
  }

  /** Tracks one frame. The bitmap is transferred (closed for the caller). */
  async track(bitmap: ImageBitmap, timestamp: number, what: { face: boolean; hands: boolean; handCrops?: boolean }): Promise<TrackerResult> {
    if (this.failure) throw this.failure;
    await this.start();
    const worker = this.worker;
    if (!worker) throw new TryOnError('tracking-failed', 'The tracker was disposed.');
    const id = this.nextId++;
    return new Promise<TrackerResult>((resolve, reject) => {
      this.pending.set(id, { resolve, reject });
      worker.postMessage({ type: 'frame', id, timestamp, bitmap, face: what.face, hands: what.hands, handCrops: what.handCrops ?? false }, [bitmap]);
    });
  }

  private fail(error: TryOnError): void {
    this.failure = error;
    for (const p of this.pending.values()) p.reject(error);
    this.pending.clear();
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
