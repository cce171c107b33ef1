/**
 * The item host: the mounted items (several at once, each with its own size), what each needs tracked,
 * the host services each plugin gets (assets, glTF, occluders, physics), the per-frame update that places
 * items and their parts, the fixed-rate step between frames, and the fit reports (medians over the last
 * frames). DOM-free: it only touches the three.js scene it is given.
 */
import { Group, type Object3D } from 'three';
import { TryOnError, toTryOnError } from '../core/errors.js';
import type { FitReport, SizeOption } from '../core/fit.js';
import type { FrameState, TrackerNeeds } from '../core/frame-state.js';
import type { ItemHost, ItemInstance, ItemPlugin, ItemUpdate, OccluderHost, ProductBase } from '../items/contract.js';
import { loadItemPlugin } from '../items/registry.js';
import { object, type SpecWarning } from '../items/spec-validation.js';
import { FixedStepper } from '../physics/fixed-step.js';
import type { PhysicsWorld } from '../physics/world.js';
import { unionNeeds, type ResolvedNeeds } from './tracker-host.js';
import { median } from '../math/median.js';

/** Frames over which fit measurements are medians (landmarks jitter by a pixel or two from frame to frame). */
export const FIT_WINDOW = 15;
/**
 * A face item's fit medians restart when the face scale in force moves by more than this from the one they
 * were measured under: the measures are in mm through that scale, and a median across the change mixes two
 * rulers. On a still the iris median settles within its 15 frames (the frontal or image-fitted median taking
 * over), and the report kept the first frames' PD: 58 mm where the settled scale read 71.
 */
export const FIT_RULER_CHANGE = 0.02;
/** The fixed physics step, seconds (`ItemInstance.step`). */
export const FIXED_STEP_SECONDS = 1 / 60;
/** Most fixed steps per display frame: after a long stall the simulation skips ahead instead of spiralling. */
export const MAX_STEPS_PER_FRAME = 5;

/** One mounted product. */
export interface MountedItem {
  readonly plugin: ItemPlugin;
  readonly product: ProductBase;
  readonly instance: ItemInstance;
  readonly needs: Readonly<TrackerNeeds>;
  sizeId: string;
  /** The plugin's own occluders (`host.occluders.add`). */
  readonly occluderGroup: Group;
  /** Whether the head and hand occluders are on for this item. */
  readonly occlusion: { head: boolean; hands: boolean };
  /** The last fit report (medians), or null. */
  fit: FitReport | null;
  readonly abort: AbortController;
  readonly fitHistory: Map<string, number[]>;
  /** The face scale (FaceState.modelScale) the fit history was measured under; null before the first. */
  fitRuler: number | null;
  /** The item's physics world once it asked for one (`host.physics()`). */
  readonly physics: { world: Promise<PhysicsWorld> | null };
}

export interface ItemHostServices {
  /** The scene root items go under (camera frame, mm, OpenGL axes). */
  readonly root: Group;
  /** The occluder layer plugin occluders go under. */
  readonly occluders: Group;
  loadGltf(url: string, signal: AbortSignal): Promise<Group>;
  /** Creates a physics world (the engine loads on first use). */
  createPhysicsWorld(): Promise<PhysicsWorld>;
  /** Loaded with the first item: shared resources (face-surface occluder, lighting environment). */
  prepare(): Promise<void>;
  onWarning?(warning: SpecWarning, productId: string): void;
  onError(error: TryOnError): void;
}

export interface MountOptions {
  /** Keep the items mounted now and add this one beside them (default: replace them all). */
  add?: boolean;
}


function disposeWorld(world: Promise<PhysicsWorld> | null): void {
  world?.then((w) => w.dispose(), () => {});
}

export class ItemSlots {
  private readonly items: MountedItem[] = [];
  private mountToken = 0;
  private readonly stepper = new FixedStepper(FIXED_STEP_SECONDS, MAX_STEPS_PER_FRAME);

  constructor(private readonly services: ItemHostServices) {}

  /** The mounted items in mounting order. */
  get mounted(): readonly MountedItem[] {
    return this.items;
  }

  /** The item for `productId`, or the first mounted one. */
  find(productId?: string): MountedItem | null {
    if (productId === undefined) return this.items[0] ?? null;
    return this.items.find((m) => m.product.id === productId) ?? null;
  }

  sizes(item: MountedItem): SizeOption[] {
    return item.plugin.sizes(item.product);
  }

  /** The union of the mounted items' needs (the largest hand count). */
  needs(): ResolvedNeeds {
    return unionNeeds(...this.items.map((m) => m.needs));
  }

  /** Whether any item wants the head / hand occluders. */
  occlusion(): { head: boolean; hands: boolean } {
    return { head: this.items.some((m) => m.occlusion.head), hands: this.items.some((m) => m.occlusion.hands) };
  }

  /**
   * Validates and builds a product, then mounts it: beside the others with `add`, else in place of them.
   * `beforeMount` runs once the item is built and before it is shown (the session starts its trackers
   * there); a failure anywhere leaves the items mounted before untouched. A product id already mounted is
   * replaced.
   */
  async mount(
    spec: unknown,
    resolveAsset: (path: string) => string,
    options: MountOptions,
    beforeMount: (needs: TrackerNeeds) => Promise<void>,
  ): Promise<MountedItem> {
    const token = ++this.mountToken;
    const plugin = await loadItemPlugin(object(spec, '').type);
    const warnings: SpecWarning[] = [];
    const product = plugin.validate(spec, (w) => warnings.push(w));
    for (const w of warnings) this.services.onWarning?.(w, product.id);
    const needs = plugin.needs(product);
    const abort = new AbortController();
    const occluderGroup = new Group();
    occluderGroup.name = `tryon-occluders-${product.id}`;
    const occlusion = { head: true, hands: true };
    const physics: { world: Promise<PhysicsWorld> | null } = { world: null };
    const occluders: OccluderHost = {
      head: {
        get enabled() { return occlusion.head; },
        set enabled(on: boolean) { occlusion.head = !!on; },
      },
      hands: {
        get enabled() { return occlusion.hands; },
        set enabled(on: boolean) { occlusion.hands = !!on; },
      },
      add: (o: Object3D) => { occluderGroup.add(o); },
      remove: (o: Object3D) => { occluderGroup.remove(o); },
    };
    const host: ItemHost = {
      resolveAsset,
      loadGltf: (url) => this.services.loadGltf(url, abort.signal),
      signal: abort.signal,
      occluders,
      physics: () => {
        if (abort.signal.aborted) return Promise.reject(new TryOnError('aborted', `"${product.id}" was unmounted.`));
        physics.world ??= this.services.createPhysicsWorld();
        return physics.world;
      },
      fixedStep: FIXED_STEP_SECONDS,
    };
    let instance: ItemInstance | null = null;
    const sizeId = product.defaultSize ?? product.sizes[0]!.id;
    try {
      instance = await plugin.create(product, host);
      await Promise.all([this.services.prepare(), instance.setSize(sizeId)]);
      await beforeMount(needs);
    } catch (error) {
      abort.abort();
      instance?.dispose();
      disposeWorld(physics.world);
      throw toTryOnError(error, 'asset-load-failed', `Could not load product "${product.id}"`);
    }
    if (token !== this.mountToken) {
      abort.abort();
      instance.dispose();
      disposeWorld(physics.world);
      throw new TryOnError('aborted', `Mounting "${product.id}" was superseded by a newer mount() or unmount().`);
    }
    if (options.add) this.unmount(product.id);
    else this.unmountAll();
    instance.group.visible = false;
    this.services.root.add(instance.group);
    this.services.occluders.add(occluderGroup);
    const item: MountedItem = {
      plugin, product, instance, needs, sizeId, occluderGroup, occlusion, fit: null, abort, fitHistory: new Map(), fitRuler: null, physics,
    };
    this.items.push(item);
    return item;
  }

  async setSize(item: MountedItem, sizeId: string): Promise<{ from: string; to: string; productId: string }> {
    if (!item.product.sizes.some((s) => s.id === sizeId)) {
      throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${item.product.sizes.map((s) => `"${s.id}"`).join(', ')} for "${item.product.id}".`);
    }
    const from = item.sizeId;
    await item.instance.setSize(sizeId);
    item.sizeId = sizeId;
    item.fitHistory.clear();
    item.fit = null;
    return { from, to: sizeId, productId: item.product.id };
  }

  /** Unmounts one product (by id) or, without an id, every product; a pending mount is superseded. */
  unmount(productId?: string): void {
    if (productId === undefined) {
      this.mountToken++;
      this.unmountAll();
      return;
    }
    const index = this.items.findIndex((m) => m.product.id === productId);
    if (index < 0) return;
    const [m] = this.items.splice(index, 1);
    this.release(m!);
  }

  private unmountAll(): void {
    for (const m of this.items.splice(0)) this.release(m);
  }

  private release(m: MountedItem): void {
    m.abort.abort();
    this.services.root.remove(m.instance.group);
    this.services.occluders.remove(m.occluderGroup);
    try {
      m.instance.dispose();
    } catch (error) {
      this.services.onError(toTryOnError(error, 'tracking-failed', `The "${m.product.type}" item failed to dispose`));
    }
    disposeWorld(m.physics.world);
  }

  /**
   * Asks every item where it is for this frame and places its group and parts. Returns the items whose fit
   * report changed; with `fits` false (a borrowed size) their reports are not taken into the medians.
   */
  update(frame: FrameState, fits = true): MountedItem[] {
    const reported: MountedItem[] = [];
    for (const m of this.items) {
      let update: ItemUpdate;
      try {
        update = m.instance.update(frame);
      } catch (error) {
        this.services.onError(toTryOnError(error, 'tracking-failed', `The "${m.product.type}" item failed to update`));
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
      if (update.parts) {
        for (const [name, matrix] of Object.entries(update.parts)) {
          const part = group.getObjectByName(name);
          if (!part) continue;
          part.matrixAutoUpdate = false;
          if (matrix) {
            part.matrix.copy(matrix);
            part.matrixWorldNeedsUpdate = true;
          }
          part.visible = !!matrix;
        }
      }
      if (update.fit && fits) {
        const ruler = m.needs.face ? frame.face?.modelScale : undefined;
        if (ruler !== undefined) {
          if (m.fitRuler !== null && Math.abs(ruler / m.fitRuler - 1) > FIT_RULER_CHANGE) m.fitHistory.clear();
          if (m.fitHistory.size === 0) m.fitRuler = ruler;
        }
        m.fit = this.smooth(m, update.fit);
        reported.push(m);
      }
    }
    return reported;
  }

  /** Forgets the items' fit histories (the face was lost, or the scale reference changed). */
  resetFit(): void {
    for (const m of this.items) {
      m.fitHistory.clear();
      m.fit = null;
    }
  }

  /**
   * Advances the items' simulations by `elapsedSeconds` of display time in fixed steps (`step(dt)` with
   * dt = FIXED_STEP_SECONDS), so a 30 or 60 Hz display, or a dropped frame, gives the same motion.
   */
  step(elapsedSeconds: number): number {
    const stepping = this.items.filter((m) => typeof m.instance.step === 'function');
    if (!stepping.length) return 0;
    return this.stepper.advance(elapsedSeconds, (dt) => {
      for (const m of stepping) {
        try {
          m.instance.step!(dt);
        } catch (error) {
          this.services.onError(toTryOnError(error, 'tracking-failed', `The "${m.product.type}" item failed to step`));
        }
      }
    });
  }

  /** The report with each measure replaced by its median over the last FIT_WINDOW frames. */
  private smooth(m: MountedItem, fit: FitReport): FitReport {
    const measures: Record<string, number> = {};
    for (const [key, value] of Object.entries(fit.measures)) {
      if (typeof value !== 'number' || !Number.isFinite(value)) continue;
      const history = m.fitHistory.get(key) ?? [];
      history.push(value);
      if (history.length > FIT_WINDOW) history.shift();
      m.fitHistory.set(key, history);
      measures[key] = median(history);
    }
    const out: FitReport = { ...fit, measures };
    return out;
  }

  dispose(): void {
    this.unmount();
  }
}
