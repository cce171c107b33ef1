/**
 * The tracker host: the one tracking worker of a session, running the union of what the mounted items
 * and the calibration flow need. A change of needs reconfigures the running worker (tasks are added or
 * dropped; the wasm and models already fetched are not fetched again); only new worker options (asset
 * base, worker URL, light normalisation) start a fresh worker. Frames go one at a time: a new one is sent
 * when the previous result is back, so a slow device drops frames instead of queueing them.
 */
import { toTryOnError, type TryOnError } from '../core/errors.js';
import type { OptionalTracker, TrackerNeeds } from '../core/frame-state.js';
import type { TrackerResult } from '../tracking/protocol.js';
import { TrackerClient, type TrackerClientOptions, type TrackerTasks, type TrackRequest } from '../tracking/tracker-client.js';

/** The worker options and model URLs the viewer resolves from its attributes. */
export type TrackerHostOptions = Omit<TrackerClientOptions, 'faceModelUrl' | 'handModelUrl'> & {
  faceModelUrl: string;
  handModelUrl: string;
  segmentationModelUrl?: string;
  poseModelUrl?: string;
};

export type ResolvedNeeds = Required<TrackerNeeds>;

export const NO_NEEDS: ResolvedNeeds = Object.freeze({ face: false, hands: 0, segmentation: false, pose: false, handImages: false, earLobes: false, optional: [] });

/** The union of needs; a tracker stays optional only if every need that asks for it says it is. */
export function unionNeeds(...all: readonly TrackerNeeds[]): ResolvedNeeds {
  const out = { ...NO_NEEDS };
  const required = new Set<OptionalTracker>();
  const optional = new Set<OptionalTracker>();
  for (const n of all) {
    out.face ||= !!n.face;
    out.hands = Math.max(out.hands, Math.min(2, Math.max(0, Math.floor(n.hands ?? 0))));
    out.segmentation ||= !!n.segmentation;
    out.pose ||= !!n.pose;
    out.handImages ||= !!n.handImages;
    out.earLobes ||= !!n.earLobes;
    for (const k of ['segmentation', 'pose'] as const) {
      if (n[k]) (n.optional?.includes(k) ? optional : required).add(k);
    }
  }
  out.optional = [...optional].filter((k) => !required.has(k));
  return out;
}

export const anyNeeds = (n: ResolvedNeeds): boolean => n.face || n.hands > 0 || n.segmentation || n.pose;

/** What the session asks of the tracker, so tests can drive a session with a fake one. */
export interface Tracker {
  configure(tasks: TrackerTasks): Promise<void>;
  track(bitmap: ImageBitmap, timestamp: number, what: TrackRequest): Promise<TrackerResult>;
  dispose(): void;
}

export type TrackerFactory = (options: TrackerClientOptions) => Tracker & { start(): Promise<void> };

const defaultFactory: TrackerFactory = (options) => new TrackerClient(options);

export class TrackerHost {
  private tracker: (Tracker & { start(): Promise<void> }) | null = null;
  private key = '';
  private inFlight = false;
  private configured: Promise<void> = Promise.resolve();
  /** Optional trackers whose model failed to load with the current options: not asked for again. */
  private readonly unavailable = new Set<OptionalTracker>();
  /** Told once per tracker that failed and was left out (the viewer warns `tracker-unavailable`). */
  onUnavailable: ((kind: OptionalTracker, error: TryOnError) => void) | null = null;

  constructor(
    private readonly options: () => TrackerHostOptions,
    private readonly onResult: (result: TrackerResult) => void,
    private readonly onError: (error: TryOnError) => void,
    private readonly factory: TrackerFactory = defaultFactory,
  ) {}

  get running(): boolean {
    return this.tracker !== null;
  }

  /** The worker tasks for a set of needs (hands tracked with at most their count; none dropped their model). */
  private tasks(needs: ResolvedNeeds, o: TrackerHostOptions): TrackerTasks {
    return {
      face: needs.face ? { modelUrl: o.faceModelUrl } : null,
      hands: needs.hands > 0 ? { modelUrl: o.handModelUrl, numHands: needs.hands } : null,
      segmentation: needs.segmentation && o.segmentationModelUrl && !this.unavailable.has('segmentation') ? { modelUrl: o.segmentationModelUrl } : null,
      pose: needs.pose && o.poseModelUrl && !this.unavailable.has('pose') ? { modelUrl: o.poseModelUrl } : null,
    };
  }

  /**
   * Makes the worker run `needs` (adding tasks; tasks not needed any more are dropped). Resolves once the
   * models are loaded; rejects with `asset-load-failed` naming a model that failed (the worker keeps
   * running what it had), unless that model is an optional tracker of `needs`: then it goes on without
   * it and tells `onUnavailable`.
   */
  async ensure(needs: ResolvedNeeds): Promise<void> {
    const { faceModelUrl, handModelUrl, segmentationModelUrl, poseModelUrl, ...rest } = this.options();
    const o = { ...rest, faceModelUrl, handModelUrl, ...(segmentationModelUrl ? { segmentationModelUrl } : {}), ...(poseModelUrl ? { poseModelUrl } : {}) };
    const key = JSON.stringify(rest);
    if (!this.tracker || this.key !== key) {
      const next = this.factory(rest);
      await next.start().catch((error: unknown) => {
        next.dispose();
        throw error;
      });
      this.tracker?.dispose();
      this.tracker = next;
      this.key = key;
      this.inFlight = false;
      this.unavailable.clear();
    }
    const tracker = this.tracker;
    const run = this.configured.then(() => tracker.configure(this.tasks(needs, o)));
    this.configured = run.catch(() => {});
    try {
      await run;
    } catch (error) {
      const e = toTryOnError(error, 'asset-load-failed', 'A model failed to load');
      const kind = e.code !== 'asset-load-failed' || !e.url ? null
        : e.url === o.segmentationModelUrl ? 'segmentation' : e.url === o.poseModelUrl ? 'pose' : null;
      if (!kind || !needs.optional.includes(kind) || this.unavailable.has(kind)) throw error;
      this.unavailable.add(kind);
      this.onUnavailable?.(kind, e);
      await this.ensure(needs);
    }
  }

  /**
   * Sends a frame when none is in flight: `grab` is called only then (a still image's source hands out its
   * bitmap again). Returns whether a frame was sent.
   */
  send(grab: () => Promise<ImageBitmap> | null, what: TrackRequest, now: () => number): boolean {
    const tracker = this.tracker;
    if (!tracker || this.inFlight) return false;
    const grabbed = grab();
    if (!grabbed) return false;
    this.inFlight = true;
    grabbed
      .then((bitmap) => tracker.track(bitmap, now(), what))
      .then((result) => {
        if (tracker === this.tracker) this.onResult(result);
      })
      .catch((error: unknown) => {
        const e = toTryOnError(error, 'tracking-failed', 'Tracking failed');
        if (e.code !== 'aborted') this.onError(e);
      })
      .finally(() => {
        if (tracker === this.tracker) this.inFlight = false;
      });
    return true;
  }

  dispose(): void {
    this.tracker?.dispose();
    this.tracker = null;
    this.inFlight = false;
  }
}
