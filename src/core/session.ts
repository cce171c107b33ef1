// TEMPORARY bridge while src/session/ lands
/**
 * The try-on session: one frame loop that pulls frames from a source, has the worker track them, turns
 * landmarks into a metric FrameState, asks the mounted item where it is, places the head occluder and
 * renders. DOM-free apart from what the source and stage hand it; the viewer element owns one session.
 */
import { Group } from 'three';
import { TryOnError, toTryOnError } from './errors.js';
import type { TryOnFitDetail, TrackingState } from './events.js';
import type { FaceState, FrameState, HandState, IntrinsicsSource, ScaleInfo, TrackerKind } from './frame-state.js';
import type { Intrinsics, Vec2 } from '../math/types.js';
import type { ItemInstance, ItemPlugin, ProductBase, SizeOption } from '../items/contract.js';
type FitReport = Record<string, any>;
import { loadItemPlugin } from '../items/registry.js';
import { object, type SpecWarning } from '../items/spec-validation.js';
import { createHeadOccluder } from '../render/occluder.js';
import type { Stage } from '../render/stage.js';
import { FaceStateBuilder } from '../tracking/face-state.js';
import { gateFace, type FaceGateOptions } from '../tracking/face-gate.js';
import type { TrackerResult } from '../tracking/protocol.js';
import { TrackerClient, type TrackerClientOptions } from '../tracking/tracker-client.js';

/** A source of camera frames (the viewer implements it over a <video> or <img>). */
export interface FrameSource {
  readonly kind: 'camera' | 'image' | 'video';
  /** Source size in pixels, or null before the first frame. */
  size(): { width: number; height: number } | null;
  /** A new frame since the last call, or null when there is none (a still image after its first frames). */
  grab(): Promise<ImageBitmap> | null;
}

export interface SessionHooks {
  onTracking(state: TrackingState, reason?: string): void;
  onFit(detail: TryOnFitDetail): void;
  onError(error: TryOnError): void;
  /** The intrinsics and scale in force for the current source. */
  intrinsicsFor(width: number, height: number): { intrinsics: Intrinsics; source: IntrinsicsSource };
  scale(): { irisDiameterMm: number; info: ScaleInfo };
  /** Called after every processed frame with the state the items saw. */
  onFrame?(frame: FrameState, result: TrackerResult): void;
  /** A product spec was accepted with fields it ignores (one call per field). */
  onWarning?(warning: SpecWarning, productId: string): void;
}

interface Mounted {
  plugin: ItemPlugin;
  product: ProductBase;
  instance: ItemInstance;
  sizeId: string;
  abort: AbortController;
}

/** Frames over which fit measurements are medians. */
const FIT_WINDOW = 15;

/** Consecutive tracked frames before a newly found face is shown. */
export const FACE_CONFIRM_FRAMES = 3;

const toPoints = (a: Float32Array): Vec2[] => {
  const out: Vec2[] = [];
  for (let i = 0; i < a.length; i += 3) out.push({ x: a[i]!, y: a[i + 1]! });
  return out;
};

export class Session {
  private tracker: TrackerClient | null = null;
  private trackerKey = '';
  private source: FrameSource | null = null;
  private mounted: Mounted | null = null;
  private mountToken = 0;
  private readonly face = new FaceStateBuilder();
  private readonly occluder = createHeadOccluder();
  private trackingState: TrackingState = 'idle';
  /** Consecutive frames with a gated face: a face must persist before it is shown (see process()). */
  private faceStreak = 0;
  private running = false;
  private frameHandle = 0;
  private inFlight = false;
  private lastFitAt = 0;
  /** Extra trackers wanted outside items (the calibration flow asks for hands). */
  private extraTrackers = new Set<TrackerKind>();
  private handCrops = false;
  private gltf: Promise<{ loadAsync(url: string): Promise<{ scene: Group }> }> | null = null;
  lastFrame: FrameState | null = null;
  /** Milliseconds the SDK spent on the main thread per processed frame (pose, filter, scene update). */
  lastSdkMs = 0;

  constructor(
    private readonly stage: Stage,
    private readonly trackerOptions: () => Omit<TrackerClientOptions, 'faceModelUrl' | 'handModelUrl'> & { faceModelUrl: string; handModelUrl: string },
    private readonly hooks: SessionHooks,
    private readonly gate: FaceGateOptions = {},
  ) {
    stage.occluders.add(this.occluder.group);
  }

  get product(): ProductBase | null {
    return this.mounted?.product ?? null;
  }

  get sizeId(): string | null {
    return this.mounted?.sizeId ?? null;
  }

  get sizes(): SizeOption[] {
    return this.mounted ? this.mounted.plugin.sizes(this.mounted.product) : [];
  }

  get tracking(): TrackingState {
    return this.trackingState;
  }

  /** Forget the face's measured scale (after the scale reference changed, for example a card measurement). */
  resetFace(): void {
    this.face.reset();
  }

  setSource(source: FrameSource | null): void {
    this.source = source;
    this.face.reset();
    if (source) this.start();
  }

  /** Trackers the current item and the calibration flow need. */
  private wantedTrackers(): Set<TrackerKind> {
    const kinds = new Set<TrackerKind>(this.extraTrackers);
    const needs = this.mounted ? this.mounted.plugin.needs(this.mounted.product) : {};
    if (needs.face) kinds.add('face');
    if (needs.hands) kinds.add('hand');
    return kinds;
  }

  /**
   * Starts the worker so that it runs `kinds` (and what the item and the calibration flow want). A running
   * worker with the same options only loads the landmarkers it lacks: adding hands for calibration (or
   * dropping them after) neither restarts it nor downloads the wasm or a model again. Only new options
   * (asset-base, worker-url, light-normalization) start a fresh worker.
   */
  async ensureTrackers(kinds: Iterable<TrackerKind>): Promise<TrackerClient> {
    const wanted = new Set<TrackerKind>([...this.wantedTrackers(), ...kinds]);
    const { faceModelUrl, handModelUrl, ...rest } = this.trackerOptions();
    const key = JSON.stringify([rest, faceModelUrl, handModelUrl]);
    const models: { faceModelUrl?: string; handModelUrl?: string } = {};
    if (wanted.has('face')) models.faceModelUrl = faceModelUrl;
    if (wanted.has('hand')) models.handModelUrl = handModelUrl;
    if (this.tracker && this.trackerKey === key) {
      await this.tracker.load(models);
      return this.tracker;
    }
    const next = new TrackerClient({ ...rest, ...models });
    await next.start().catch((error: unknown) => {
      next.dispose();
      throw error;
    });
    this.tracker?.dispose();
    this.tracker = next;
    this.trackerKey = key;
    this.inFlight = false;
    return next;
  }

  /** Asks the tracker for a grey crop of every tracked hand (calibration's landmark refinement); off by default. */
  setHandCrops(on: boolean): void {
    this.handCrops = on;
  }

  requestTrackers(kind: TrackerKind, on: boolean): void {
    if (on) this.extraTrackers.add(kind);
    else this.extraTrackers.delete(kind);
  }

  async mount(spec: unknown, resolveAsset: (p: string) => string): Promise<void> {
    const token = ++this.mountToken;
    const plugin = await loadItemPlugin(object(spec, '').type);
    const warnings: SpecWarning[] = [];
    const product = plugin.validate(spec, (w) => warnings.push(w));
    for (const w of warnings) this.hooks.onWarning?.(w, product.id);
    const abort = new AbortController();
    const instance = await plugin.create(product, {
      resolveAsset,
      loadGltf: (url) => this.loadGltf(url, abort.signal),
      signal: abort.signal,
    } as never);
    const sizeId = product.defaultSize ?? product.sizes[0]!.id;
    try {
      // Loaded with the first item only: the face-surface occluder's triangles and the lighting environment.
      await Promise.all([this.occluder.loadFaceSurface(), this.stage.useEnvironment()]);
      await instance.setSize(sizeId);
      await this.ensureTrackers(plugin.needs(product).face ? ['face'] : []);
    } catch (error) {
      instance.dispose();
      throw toTryOnError(error, 'asset-load-failed', `Could not load product "${product.id}"`);
    }
    if (token !== this.mountToken) {
      instance.dispose();
      throw new TryOnError('aborted', `Mounting "${product.id}" was superseded by a newer mount() or unmount().`);
    }
    this.unmountCurrent();
    instance.group.visible = false;
    this.stage.root.add(instance.group);
    this.mounted = { plugin, product, instance, sizeId, abort };
    this.fitHistory.clear();
    if (this.lastFrame) this.applyItem(this.lastFrame);
    this.start();
  }

  async setSize(sizeId: string): Promise<{ from: string; to: string; productId: string }> {
    const m = this.mounted;
    if (!m) throw new TryOnError('not-mounted', 'setSize() needs a mounted product: call mount(productSpec) first.');
    if (!m.product.sizes.some((s) => s.id === sizeId)) {
      throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${m.product.sizes.map((s) => `"${s.id}"`).join(', ')} for "${m.product.id}".`);
    }
    const from = m.sizeId;
    await m.instance.setSize(sizeId);
    m.sizeId = sizeId;
    this.lastFitAt = 0;
    this.fitHistory.clear();
    if (this.lastFrame) this.applyItem(this.lastFrame);
    return { from, to: sizeId, productId: m.product.id };
  }

  unmount(): void {
    this.mountToken++;
    this.unmountCurrent();
  }

  private unmountCurrent(): void {
    const m = this.mounted;
    if (!m) return;
    m.abort.abort();
    this.stage.root.remove(m.instance.group);
    m.instance.dispose();
    this.mounted = null;
  }

  private async loadGltf(url: string, signal: AbortSignal): Promise<Group> {
    // The glTF loader downloads only when a product with a model is mounted.
    this.gltf ??= import('three/examples/jsm/loaders/GLTFLoader.js').then((m) => new m.GLTFLoader());
    try {
      const gltf = await (await this.gltf).loadAsync(url);
      if (signal.aborted) throw new TryOnError('aborted', 'The product was unmounted while its model loaded.');
      const group = new Group();
      group.add(gltf.scene);
      return group;
    } catch (error) {
      throw toTryOnError(error, 'asset-load-failed', `Could not load the glTF model ${url}`);
    }
  }

  start(): void {
    if (this.running) return;
    this.running = true;
    const loop = () => {
      if (!this.running) return;
      this.frameHandle = requestAnimationFrame(loop);
      this.tick();
    };
    this.frameHandle = requestAnimationFrame(loop);
  }

  stop(): void {
    this.running = false;
    cancelAnimationFrame(this.frameHandle);
  }

  private tick(): void {
    const tracker = this.tracker;
    if (this.source && tracker && !this.inFlight && this.wantedTrackers().size > 0) {
      const grabbed = this.source.grab();
      if (grabbed) {
        this.inFlight = true;
        const wanted = this.wantedTrackers();
        grabbed
          .then((bitmap) => tracker.track(bitmap, performance.now(), { face: wanted.has('face'), hands: wanted.has('hand'), handCrops: this.handCrops }))
          .then((result) => {
            if (tracker === this.tracker) this.process(result);
          })
          .catch((error: unknown) => {
            const e = toTryOnError(error, 'tracking-failed', 'Tracking failed');
            if (e.code !== 'aborted') this.hooks.onError(e);
          })
          .finally(() => {
            if (tracker === this.tracker) this.inFlight = false;
          });
      }
    }
    this.stage.render();
  }

  /** Builds the frame state from a tracker result and updates the scene (public for tests and benchmarks). */
  process(result: TrackerResult): FrameState {
    const started = performance.now();
    const { intrinsics, source } = this.hooks.intrinsicsFor(result.width, result.height);
    const { irisDiameterMm, info } = this.hooks.scale();
    const hands: HandState[] = result.hands.map((h) => {
      const world = [];
      for (let i = 0; i < h.worldLandmarks.length; i += 3) {
        world.push({ x: h.worldLandmarks[i]! * 1000, y: h.worldLandmarks[i + 1]! * 1000, z: h.worldLandmarks[i + 2]! * 1000 });
      }
      const hand: HandState = { landmarks: toPoints(h.landmarks), worldLandmarks: world, handedness: h.handedness, score: h.score };
      if (h.crop) hand.image = h.crop;
      return hand;
    });
    let face: FaceState | null = null;
    let reason: string | undefined;
    const raw = result.faces[0];
    if (raw) {
      const landmarks = toPoints(raw.landmarks);
      const verdict = gateFace(landmarks, result, hands.map((h) => h.landmarks), this.gate);
      if (verdict.ok) {
        try {
          face = this.face.build(landmarks, intrinsics, result.timestamp, irisDiameterMm, raw.iris);
        } catch {
          face = null;
        }
      } else {
        reason = verdict.reason;
      }
    }
    // A new face must be seen on FACE_CONFIRM_FRAMES consecutive frames before items use it. The false
    // "faces" the landmarker reports on a raised hand come and go from frame to frame; real faces persist.
    this.faceStreak = face ? this.faceStreak + 1 : 0;
    if (face && this.trackingState !== 'tracking' && this.faceStreak < FACE_CONFIRM_FRAMES) {
      face = null;
      reason = 'unconfirmed';
    }
    if (!face && this.faceStreak === 0) {
      this.face.lost();
      this.fitHistory.clear();
    }
    const frame: FrameState = {
      time: result.timestamp,
      intrinsics,
      intrinsicsSource: source,
      scale: info,
      imageSize: { width: result.width, height: result.height },
      face,
      hands,
    };
    this.lastFrame = frame;
    const wantsFace = this.wantedTrackers().has('face');
    const state: TrackingState = face ? 'tracking' : !wantsFace ? 'idle' : this.trackingState === 'tracking' ? 'lost' : this.trackingState === 'lost' ? 'lost' : 'searching';
    if (state !== this.trackingState) {
      this.trackingState = state;
      this.hooks.onTracking(state, reason);
    }
    this.applyItem(frame);
    this.lastSdkMs = performance.now() - started;
    this.hooks.onFrame?.(frame, result);
    return frame;
  }

  /** Recent values of each numeric fit measure: landmarks jitter by a pixel or two from frame to frame. */
  private readonly fitHistory = new Map<string, number[]>();

  /** The fit report with every numeric measure replaced by its median over the last FIT_WINDOW frames. */
  private smoothFit(fit: FitReport): FitReport {
    const out: FitReport = { ...fit };
    for (const [key, value] of Object.entries(fit)) {
      if (typeof value !== 'number' || !Number.isFinite(value)) continue;
      const history = this.fitHistory.get(key) ?? [];
      history.push(value);
      if (history.length > FIT_WINDOW) history.shift();
      this.fitHistory.set(key, history);
      const sorted = [...history].sort((a, b) => a - b);
      const mid = sorted.length >> 1;
      out[key] = sorted.length % 2 ? sorted[mid]! : (sorted[mid - 1]! + sorted[mid]!) / 2;
    }
    return out;
  }

  private applyItem(frame: FrameState): void {
    const face = frame.face;
    this.occluder.fit(face);
    const m = this.mounted;
    if (!m) return;
    let update;
    try {
      update = m.instance.update(frame);
    } catch (error) {
      this.hooks.onError(toTryOnError(error, 'tracking-failed', `The "${m.product.type}" item failed to update`));
      update = { matrix: null };
    }
    const group = m.instance.group;
    if (update.matrix) {
      group.matrix.copy(update.matrix);
      group.matrixWorldNeedsUpdate = true;
      group.visible = true;
    } else {
      group.visible = false;
    }
    this.stage.root.updateMatrixWorld(true);
    if (update.fit) {
      const fit = this.smoothFit(update.fit);
      if (frame.time - this.lastFitAt > 250) {
        this.lastFitAt = frame.time;
        this.hooks.onFit({ ...fit, productId: m.product.id, sizeId: m.sizeId, scaleSource: frame.scale.source });
      }
    }
  }

  dispose(): void {
    this.stop();
    this.unmount();
    this.tracker?.dispose();
    this.tracker = null;
    this.source = null;
  }
}
