/**
 * The try-on session: the frame loop (on an injectable clock) that sends frames to the tracker host, builds
 * the FrameState from each result (frame builder), places the mounted items and the occluders (item
 * host), steps the items' physics at a fixed rate and renders. DOM-free apart from what the source and
 * the stage hand it; the viewer owns one session and the stage, and gives the session only its scene.
 */
import { Group } from 'three';
import { TryOnError, toTryOnError } from '../core/errors.js';
import type { TryOnFitDetail, TrackingState } from '../core/events.js';
import type { SizeOption } from '../core/fit.js';
import type { FrameState, HandScaleInfo, IntrinsicsSource, ScaleInfo, TrackerKind, TrackerNeeds, ShopperMeasurements, OptionalTracker } from '../core/frame-state.js';
import type { ProductBase } from '../items/contract.js';
import type { SpecWarning } from '../items/spec-validation.js';
import type { Intrinsics } from '../math/types.js';
import type { PhysicsWorld } from '../physics/world.js';
import { HandOccluder } from '../render/hand-occluder.js';
import { handOverlapsFace } from '../tracking/hand/hand-overlap.js';
import { createHeadOccluder } from '../render/occluder.js';
import type { FaceGateOptions } from '../tracking/face-gate.js';
import type { TrackerResult } from '../tracking/protocol.js';
import { animationFrameClock, type FrameClock } from './clock.js';
import { FrameBuilder } from './frame-builder.js';
import { FrameLoop } from './frame-loop.js';
import { ItemSlots, type MountedItem, type MountOptions } from './item-host.js';
import { TrackerHost, anyNeeds, unionNeeds, type ResolvedNeeds, type TrackerFactory, type TrackerHostOptions } from './tracker-host.js';

export { FACE_CONFIRM_FRAMES } from './frame-builder.js';
export type { MountOptions, MountedItem } from './item-host.js';

/** A source of camera frames (the viewer implements it over a <video> or <img>). */
export interface FrameSource {
  readonly kind: 'camera' | 'image' | 'video';
  /** Source size in pixels, or null before the first frame. */
  size(): { width: number; height: number } | null;
  /** A new frame since the last call, or null when there is none (a still image after its first frames). */
  grab(): Promise<ImageBitmap> | null;
}

/** What the session draws into: the stage's scene, owned (configured, resized) by the viewer. */
export interface SessionScene {
  /** Items go under it (camera frame, mm, OpenGL axes). */
  readonly root: Group;
  /** Depth-only occluders, drawn first. */
  readonly occluders: Group;
  render(): void;
  /** Loads the lighting environment (with the first item). */
  useEnvironment(): Promise<void>;
}

export interface SessionHooks {
  onTracking(state: TrackingState, reason?: string): void;
  onFit(detail: TryOnFitDetail): void;
  onError(error: TryOnError): void;
  /** The intrinsics and scale in force for the current source. */
  intrinsicsFor(width: number, height: number): { intrinsics: Intrinsics; source: IntrinsicsSource };
  scale(): { irisDiameterMm: number; info: ScaleInfo; hand?: HandScaleInfo };
  /** Called after every processed frame with the state the items saw. */
  onFrame?(frame: FrameState, result: TrackerResult): void;
  /** A product spec was accepted with fields it ignores (one call per field). */
  onWarning?(warning: SpecWarning, productId: string): void;
  /**
   * Creates a physics world for an item that asks for one (the viewer passes its asset base); by default
   * ammo.js with its wasm from the official location.
   */
  createPhysicsWorld?(): Promise<PhysicsWorld>;
  /** The head occluder's generic head model URL (the viewer's asset base); without it the head stays an ellipsoid. */
  headModelUrl?(): string | null;
  /**
   * An optional tracker of a mounted item (`TrackerNeeds.optional`) could not load its model; the item goes
   * on without it.
   */
  onTrackerUnavailable?(kind: OptionalTracker, error: TryOnError): void;
  /** The shopper's tape measurements in force (the viewer's `measurements`); none by default. */
  measurements?(): ShopperMeasurements;
}

export interface SessionOptions {
  gate?: FaceGateOptions;
  /** The clock of the frame loop (default: requestAnimationFrame); tests pass a fake one. */
  clock?: FrameClock;
  /** Creates the tracker (default: the tracking worker); tests pass a fake one. */
  trackerFactory?: TrackerFactory;
}

/**
 * Fit events at most this often per item, milliseconds of the tracker's task clock (TrackerResult.taskTimestamp):
 * a live video's own time, while a still photo's frames are 500 ms apart on it, so each of a still's frames
 * reports and its last report is the still's final one (on the wall clock its last frames, tracked in quick
 * succession, went unreported and `fitReport` kept an earlier frame's PD, 58 mm where the final was 71).
 */
const FIT_EVENT_INTERVAL_MS = 250;
/**
 * Longest a still photo's picture goes undrawn, ms: a shopper's device would otherwise draw the same still
 * 60 times a second; 2 a second is enough for what changes without telling the session.
 */
export const STILL_REDRAW_MS = 500;
/** How far in front of the face (mm) a hand that covers it in the image is put, at least. */
const HAND_IN_FRONT_MARGIN_MM = 25;
/** Image distance (px) within which a hand counts as covering the face. */
const HAND_OVERLAP_MARGIN_PX = 10;

export class Session {
  private readonly trackers: TrackerHost;
  private readonly builder: FrameBuilder;
  private readonly items: ItemSlots;
  private readonly loop: FrameLoop;
  private readonly clock: FrameClock;
  private source: FrameSource | null = null;
  /** Counts setSource calls; the frame in flight was grabbed under `sentGeneration` (one frame is in flight at a time). */
  private sourceGeneration = 0;
  private sentGeneration = -1;
  /** Frames sent to the tracker (the ear-lobe search's thinning counts them). */
  private sentFrames = 0;
  private readonly headOccluder = createHeadOccluder();
  private readonly handOccluder = new HandOccluder();
  private trackingState: TrackingState = 'idle';
  /** Trackers wanted outside items (the calibration flow asks for hands). */
  private extraNeeds: ResolvedNeeds = unionNeeds();
  private handCrops = false;
  /** The scene changed since it was last drawn (a frame placed, a product or size changed, `requestRender`). */
  private stale = true;
  /** When the scene was last drawn (clock ms): a still photo is drawn again at least every STILL_REDRAW_MS. */
  private drawnAt = -Infinity;
  private handOcclusion = true;
  private gltf: Promise<{ loadAsync(url: string): Promise<{ scene: Group }> }> | null = null;
  /** The ear-lobe track, loaded the first time an item asks for the lobes (only earrings do). */
  private earLobeTrack: Promise<void> | null = null;
  private readonly lastFitAt = new Map<string, number>();
  /** The task-clock time of the last tracker result (fit events are spaced on it). */
  private lastTaskTime = 0;
  /** While above 0 a snapshot has borrowed a size: no redraw, no placement from new frames. */
  private borrowing = 0;
  /** The queue of size changes and borrowed-size snapshots. */
  private turn: Promise<unknown> = Promise.resolve();
  lastFrame: FrameState | null = null;
  /** Milliseconds the SDK spent on the main thread per processed frame (pose, filter, scene update). */
  lastSdkMs = 0;

  constructor(
    private readonly scene: SessionScene,
    trackerOptions: () => TrackerHostOptions,
    private readonly hooks: SessionHooks,
    options: SessionOptions = {},
  ) {
    this.clock = options.clock ?? animationFrameClock;
    this.builder = new FrameBuilder(options.gate ?? {});
    // A frame grabbed from a source that has since been replaced is not the shown source's: its result would
    // enter the new source's scale median and pose history (and which frame was in flight depends on timing).
    this.trackers = new TrackerHost(trackerOptions, (r) => { if (this.sentGeneration === this.sourceGeneration) this.process(r); }, (e) => hooks.onError(e), options.trackerFactory);
    this.trackers.onUnavailable = (kind, error) => hooks.onTrackerUnavailable?.(kind, error);
    this.items = new ItemSlots({
      root: scene.root,
      occluders: scene.occluders,
      loadGltf: (url, signal) => this.loadGltf(url, signal),
      // The engine (ammo.js) downloads only here, when an item asks for physics.
      createPhysicsWorld: () => hooks.createPhysicsWorld?.() ?? import('../physics/load.js').then((m) => m.createAmmoWorld()),
      // Loaded with the first item only: the face-surface occluder's triangles and the lighting environment.
      prepare: () => Promise.all([this.headOccluder.loadFaceSurface(), scene.useEnvironment()]).then(() => {}),
      onWarning: (w, id) => hooks.onWarning?.(w, id),
      onError: (e) => hooks.onError(e),
    });
    this.loop = new FrameLoop(this.clock, (_now, elapsed) => this.tick(elapsed));
    // The head model downloads on the first fitted face (render/occluder.ts), so only for face items.
    this.headOccluder.modelUrl = () => hooks.headModelUrl?.() ?? null;
    this.headOccluder.onChange = () => { this.stale = true; };
    scene.occluders.add(this.headOccluder.group);
    scene.occluders.add(this.handOccluder.group);
  }

  /** The first mounted product (the one `setSize` and the size picker address by default). */
  get product(): ProductBase | null {
    return this.items.find()?.product ?? null;
  }

  get sizeId(): string | null {
    return this.items.find()?.sizeId ?? null;
  }

  get sizes(): SizeOption[] {
    const m = this.items.find();
    return m ? this.items.sizes(m) : [];
  }

  /** Every mounted item, in mounting order. */
  get mounted(): readonly MountedItem[] {
    return this.items.mounted;
  }

  item(productId?: string): MountedItem | null {
    return this.items.find(productId);
  }

  sizesOf(productId?: string): SizeOption[] {
    const m = this.items.find(productId);
    return m ? this.items.sizes(m) : [];
  }

  get tracking(): TrackingState {
    return this.trackingState;
  }

  /** Forget the face's measured scale (after the scale reference changed, for example a card measurement). */
  resetFace(): void {
    this.builder.reset();
  }

  setSource(source: FrameSource | null): void {
    this.source = source;
    this.sourceGeneration++;
    this.stale = true;
    this.builder.reset();
    if (source) this.start();
  }

  /**
   * Whether the shopper's hands hide the items they cover (the viewer's `hand-occlusion` attribute). With
   * it, a face item has one hand tracked too, so that a hand raised in front of the face hides the glasses
   * where it covers them; it costs the hand landmarker's time per frame (`npm run bench`).
   */
  setHandOcclusion(on: boolean): void {
    this.handOcclusion = on;
    this.stale = true;
    if (this.items.mounted.length) {
      this.trackers.ensure(this.needs()).catch((e: unknown) => this.hooks.onError(toTryOnError(e, 'asset-load-failed', 'Could not reconfigure the tracker')));
    }
  }

  /** What the worker must run: the items' needs, the hands their occlusion needs, and the extra trackers. */
  private needs(): ResolvedNeeds {
    return unionNeeds(this.items.needs(), this.occlusionNeeds(this.items.needs(), this.items.occlusion().hands), this.extraNeeds);
  }

  private occlusionNeeds(items: TrackerNeeds, handsOccluding: boolean): TrackerNeeds {
    return this.handOcclusion && handsOccluding && items.face ? { hands: 1 } : {};
  }

  /**
   * Makes the worker run what the items and the calibration flow need, plus `kinds`. A running worker with
   * the same options only adds (or drops) tasks: adding hands for calibration neither restarts it nor
   * downloads the wasm or a model again.
   */
  async ensureTrackers(kinds: Iterable<TrackerKind> = []): Promise<void> {
    const extra: TrackerNeeds = {};
    for (const k of kinds) {
      if (k === 'hand') extra.hands = 1;
      else if (k === 'face') extra.face = true;
      else if (k === 'segmentation') extra.segmentation = true;
      else if (k === 'pose') extra.pose = true;
    }
    await this.trackers.ensure(unionNeeds(this.needs(), extra));
  }

  /** Asks the tracker for a grey crop of every tracked hand (calibration's landmark refinement); off by default. */
  setHandCrops(on: boolean): void {
    this.handCrops = on;
  }

  /** Trackers wanted outside the items (the calibration flow). */
  requestTrackers(kind: TrackerKind, on: boolean): void {
    const n = { ...this.extraNeeds };
    if (kind === 'hand') n.hands = on ? 1 : 0;
    else if (kind === 'face') n.face = on;
    else if (kind === 'segmentation') n.segmentation = on;
    else n.pose = on;
    this.extraNeeds = n;
  }

  /**
   * Mounts a product: in place of the mounted ones, or beside them with `{ add: true }` (a product id
   * already mounted is replaced). Rejects (keeping what was mounted) on an invalid spec or a failed load.
   */
  async mount(spec: unknown, resolveAsset: (p: string) => string, options: MountOptions = {}): Promise<MountedItem> {
    const item = await this.items.mount(spec, resolveAsset, options, async (needs) => {
      const kept = options.add ? this.items.needs() : unionNeeds();
      const all = unionNeeds(kept, needs);
      await this.trackers.ensure(unionNeeds(all, this.occlusionNeeds(all, true), this.extraNeeds));
    });
    this.lastFitAt.delete(item.product.id);
    // Tasks no item needs any more (the replaced product's) are dropped.
    this.trackers.ensure(this.needs()).catch((e: unknown) => this.hooks.onError(toTryOnError(e, 'asset-load-failed', 'Could not reconfigure the tracker')));
    if (this.lastFrame) this.apply(this.lastFrame);
    this.start();
    return item;
  }

  setSize(sizeId: string, productId?: string): Promise<{ from: string; to: string; productId: string }> {
    return this.inTurn(() => this.changeSize(sizeId, productId));
  }

  private async changeSize(sizeId: string, productId?: string): Promise<{ from: string; to: string; productId: string }> {
    const m = this.items.find(productId);
    if (!m) {
      throw new TryOnError('not-mounted', productId === undefined
        ? 'setSize() needs a mounted product: call mount(productSpec) first.'
        : `No mounted product has the id "${productId}".`);
    }
    const change = await this.items.setSize(m, sizeId);
    this.lastFitAt.delete(m.product.id);
    if (this.lastFrame) this.apply(this.lastFrame);
    return change;
  }

  /**
   * Runs `use` (a snapshot's synchronous drawing) with a mounted product placed in another size, then puts
   * the selected size back. The borrowed size never reaches the view or the page: the on-screen canvas is
   * not redrawn meanwhile (it keeps its last picture), the item's selected size and fit medians are left
   * alone, tracker results only update the frame state, and size changes and other borrows wait their
   * turn. Afterwards the last frame is placed again and its fit reported.
   */
  withSize<T>(sizeId: string, productId: string | undefined, use: () => T): Promise<T> {
    return this.inTurn(async () => {
      const m = this.items.find(productId);
      if (!m) throw new TryOnError('not-mounted', productId === undefined ? 'A snapshot in another size needs a mounted product.' : `No mounted product has the id "${productId}".`);
      if (!m.product.sizes.some((s) => s.id === sizeId)) {
        throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${m.product.sizes.map((s) => `"${s.id}"`).join(', ')} for "${m.product.id}".`);
      }
      if (sizeId === m.sizeId) {
        const drawn = use();
        this.scene.render();
        return drawn;
      }
      this.borrowing++;
      try {
        await m.instance.setSize(sizeId);
        if (this.lastFrame) this.place(this.lastFrame, false);
        return use();
      } finally {
        await m.instance.setSize(m.sizeId).catch((e: unknown) => this.hooks.onError(toTryOnError(e, 'asset-load-failed', 'Could not restore the selected size')));
        this.borrowing--;
        this.lastFitAt.delete(m.product.id);
        if (this.lastFrame) this.apply(this.lastFrame);
        this.scene.render();
      }
    });
  }

  /** Runs size changes and borrowed-size snapshots one at a time, in call order. */
  private inTurn<T>(run: () => Promise<T>): Promise<T> {
    const next = this.turn.then(run, run);
    this.turn = next.catch(() => undefined);
    return next;
  }

  /** Unmounts one product, or all without an id. */
  unmount(productId?: string): void {
    this.items.unmount(productId);
    this.stale = true;
    if (productId === undefined) this.lastFitAt.clear();
    else this.lastFitAt.delete(productId);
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
    this.loop.start();
  }

  stop(): void {
    this.loop.stop();
  }

  /**
   * The ear-lobe track and the head model's lobes it places found lobes at, by dynamic import: a page that
   * never mounts earrings does not download them. The lobes found before it arrives (a frame or two) are not kept.
   */
  private async loadEarLobeTrack(): Promise<void> {
    try {
      const [{ EarLobeTrack }, { headAnchorLocal }] = await Promise.all([import('../tracking/ear-lobe-track.js'), import('../render/head-anchors.js')]);
      this.builder.useEarLobes(new EarLobeTrack({ right: headAnchorLocal('earLobeRight'), left: headAnchorLocal('earLobeLeft') }));
    } catch (e) {
      // Reported once (not retried every frame); the earrings still hang, from the head model's lobes.
      this.hooks.onError(toTryOnError(e, 'asset-load-failed', 'Could not load the ear-lobe measurement; earrings hang from the average head\'s lobes.'));
    }
  }

  /** One display frame: send a frame to the tracker if it is free, step the items, render. */
  private tick(elapsedSeconds: number): void {
    const needs = this.needs();
    if (needs.earLobes && !this.earLobeTrack) this.earLobeTrack = this.loadEarLobeTrack();
    if (this.source && anyNeeds(needs)) {
      const source = this.source;
      const sent = this.trackers.send(() => source.grab(), {
        face: needs.face, hands: needs.hands > 0, segmentation: needs.segmentation, pose: needs.pose, handCrops: this.handCrops, handImages: needs.handImages && needs.hands > 0,
        earLobes: needs.earLobes && needs.face && this.builder.wantsEarLobes(this.sentFrames), still: source.kind === 'image',
      }, () => this.clock.now());
      if (sent) {
        this.sentGeneration = this.sourceGeneration;
        this.sentFrames++;
      }
    }
    const stepped = this.items.step(elapsedSeconds) > 0;
    if (stepped) this.scene.root.updateMatrixWorld(true);
    if (this.borrowing) return;
    // A still photo's picture changes only when its scene does: drawn then (and while items step, an earring
    // swinging), else at most every STILL_REDRAW_MS, which picks up what finishes loading in the background
    // (the head model, a texture) and objects a page changed under the stage without requestRender(). A
    // camera or video is drawn every display frame.
    const now = this.clock.now();
    if (this.source?.kind !== 'image' || stepped || this.stale || now - this.drawnAt >= STILL_REDRAW_MS) {
      this.scene.render();
      this.stale = false;
      this.drawnAt = now;
    }
  }

  /** Draws the scene on the next display frame (after a page changed objects under the stage of a still photo). */
  requestRender(): void {
    this.stale = true;
  }

  /** Builds the frame state from a tracker result and updates the scene (public for tests and benchmarks). */
  process(result: TrackerResult): FrameState {
    const started = performance.now();
    const { intrinsics, source } = this.hooks.intrinsicsFor(result.width, result.height);
    const scale = this.hooks.scale();
    const built = this.builder.build(result, {
      intrinsics, intrinsicsSource: source, irisDiameterMm: scale.irisDiameterMm, scale: scale.info,
      ...(scale.hand ? { handScale: scale.hand } : {}),
      needs: this.items.needs(),
      ...(this.hooks.measurements ? { measurements: this.hooks.measurements() } : {}),
    });
    if (built.faceLost) this.items.resetFit();
    const frame = built.frame;
    this.lastFrame = frame;
    if (built.tracking !== this.trackingState) {
      this.trackingState = built.tracking;
      this.hooks.onTracking(built.tracking, built.reason);
    }
    this.lastTaskTime = result.taskTimestamp;
    this.apply(frame);
    this.lastSdkMs = performance.now() - started;
    this.hooks.onFrame?.(frame, result);
    return frame;
  }

  /** Places the occluders and the items for a frame, and reports fits. */
  private apply(frame: FrameState): void {
    if (this.borrowing) return; // placed again when the borrowed size is given back
    const reported = this.place(frame, true);
    for (const m of reported) {
      const last = this.lastFitAt.get(m.product.id) ?? -Infinity;
      // A clock that stepped back (a new tracker worker) reports at once.
      const since = this.lastTaskTime - last;
      if (!m.fit || (since >= 0 && since <= FIT_EVENT_INTERVAL_MS)) continue;
      this.lastFitAt.set(m.product.id, this.lastTaskTime);
      this.hooks.onFit({ ...m.fit, productId: m.product.id, sizeId: m.sizeId, scaleSource: frame.scale.source });
    }
  }

  /** Places the occluders and the items for a frame; `fits` adds the frame's measures to the medians. */
  private place(frame: FrameState, fits: boolean): MountedItem[] {
    const occlusion = this.items.occlusion();
    this.headOccluder.fit(occlusion.head ? frame.face : null);
    const limit = handDepthLimit(frame);
    const face = frame.face;
    this.handOccluder.fit(occlusion.hands ? frame.hands : [], {
      frontOf: (hand) => (limit !== undefined && face && handOverlapsFace(hand.landmarks, face.landmarks, HAND_OVERLAP_MARGIN_PX) ? limit : undefined),
    });
    const reported = this.items.update(frame, fits);
    this.scene.root.updateMatrixWorld(true);
    this.stale = true;
    return reported;
  }

  dispose(): void {
    this.stop();
    this.unmount();
    this.trackers.dispose();
    this.source = null;
  }
}

/**
 * The depth a hand seen over the face must be in front of: it is nearer than the face (it would be hidden
 * otherwise), while its prior-scaled depth can be off by 10 %; so the hand occluder keeps every joint of
 * such a hand at least HAND_IN_FRONT_MARGIN_MM in front of the face's nearest point. Hands beside the face
 * keep their own depth.
 */
function handDepthLimit(frame: FrameState): number | undefined {
  const face = frame.face;
  if (!face) return undefined;
  let nearest = Infinity;
  for (const p of face.points) if (p.z < nearest) nearest = p.z;
  return Number.isFinite(nearest) ? nearest - HAND_IN_FRONT_MARGIN_MM : undefined;
}
