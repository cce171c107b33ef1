import type { Group, Matrix4, Object3D } from 'three';
import type { FitReport, SizeOption } from '../core/fit.js';
import type { FrameState, TrackerNeeds } from '../core/frame-state.js';
import type { PhysicsWorld } from '../physics/world.js';
import type { SpecWarning } from './spec-validation.js';

/**
 * The item plugin contract. An accessory type (glasses, hat, ring...) is a plugin: the host loads it lazily
 * when a product of its type is mounted, asks it to validate the product spec and what it needs tracked,
 * creates an instance that builds its meshes into a group it owns, and each frame asks it where the item
 * is. Between frames the host steps the instance at a fixed rate (physics). The host applies the pose,
 * draws the occluders and emits events. Everything is in millimetres. docs/plugins.md says why each member
 * exists.
 */

export type { FitReport, FitVerdict, SizeOption } from '../core/fit.js';
export type { TrackerNeeds } from '../core/frame-state.js';

/** What a plugin returns each frame. */
export interface ItemUpdate {
  /**
   * Object-to-scene transform. The scene is the three.js camera frame in millimetres: camera at the
   * origin looking down -Z, y up (OpenGL convention). `null` hides the item.
   */
  matrix: Matrix4 | null;
  /**
   * Transforms of named parts (descendants of the group with that `name`) relative to their parent, set
   * by the host after `matrix`; `null` hides that part only (the far earring of a pair, say).
   */
  parts?: Readonly<Record<string, Matrix4 | null>>;
  /** Raw per-frame fit measurements; the host reports their medians (`tryon-fit`). */
  fit?: FitReport;
}

/**
 * Depth-only meshes drawn before the items, so that items pass behind the body. The host fits the head
 * and the hands to the tracked face and hands; a plugin adds its own (a finger cylinder under a ring).
 */
export interface OccluderHost {
  /** The shopper's head (face surface and back of the head), placed on the tracked face. On by default. */
  readonly head: { enabled: boolean };
  /** The shopper's tracked hands (joints as capsules, the palm as a slab). On by default. */
  readonly hands: { enabled: boolean };
  /**
   * Adds a plugin's own occluder: an object in the scene frame (mm) whose meshes use
   * `createOccluderMaterial()`. The plugin moves it (its `matrix`) in `update`; the host removes it when
   * the item is unmounted.
   */
  add(object: Object3D): void;
  remove(object: Object3D): void;
}

/** What the host gives a plugin instance. */
export interface ItemHost {
  /** Resolves a relative asset URL against the configured asset base. */
  resolveAsset(path: string): string;
  /** Loads a glTF file (the loader itself downloads only on first use) and returns its scene graph. */
  loadGltf(url: string): Promise<Group>;
  /** Aborted when the item is unmounted; long loads should stop. */
  readonly signal: AbortSignal;
  readonly occluders: OccluderHost;
  /**
   * The physics world, created on first call: the engine (ammo.js) downloads only then. One world per
   * item; it is disposed with the item. Rejects with `asset-load-failed` when the engine cannot load.
   */
  physics(): Promise<PhysicsWorld>;
  /** The fixed time step, in seconds, of `ItemInstance.step`. */
  readonly fixedStep: number;
}

/** A validated product spec as the plugin normalised it. */
export interface ProductBase {
  type: string;
  id: string;
  name?: string;
  sizes: readonly { id: string; label?: string }[];
  defaultSize?: string;
}

export interface ItemInstance {
  /** The group the plugin owns: its meshes go here; the host sets the group's matrix from `update`. */
  readonly group: Group;
  /** Builds (or rebuilds) the meshes for `sizeId`. Resolves once visible content is ready. */
  setSize(sizeId: string): Promise<void>;
  /** Called for every tracked frame. Pure with respect to `frame` (read-only). */
  update(frame: FrameState): ItemUpdate;
  /**
   * Advances the item's own simulation by `dt` seconds (always `host.fixedStep`), called by the host at
   * that fixed rate on the display's clock, between and independent of tracker results: a 30 or 60 Hz
   * display, or a dropped frame, gives the same motion. Only items with motion of their own implement it.
   */
  step?(dt: number): void;
  /** Frees geometries, materials, textures and engine objects. */
  dispose(): void;
}

export interface ItemPlugin<P extends ProductBase = ProductBase> {
  /** The `type` value in a product spec this plugin handles, for example `glasses`. */
  readonly type: string;
  /**
   * Validates and normalises a product spec, throwing `TryOnError('invalid-spec')` with the JSON path.
   * Fields it ignores (unknown or misspelt) go to `onWarning` (see `specValidation.withUnknownFieldWarnings`).
   */
  validate(spec: unknown, onWarning?: (warning: SpecWarning) => void): P;
  /** What the host must track while this product is mounted (the union over mounted items runs). */
  needs(product: P): TrackerNeeds;
  /** The sizes of a validated spec, in display order. */
  sizes(product: P): SizeOption[];
  /** Creates an instance for a validated spec (it may load its assets before resolving). */
  create(product: P, host: ItemHost): ItemInstance | Promise<ItemInstance>;
}

/** Lazily loads a plugin: `() => import('./my-plugin.js').then((m) => m.default)`. */
export type ItemPluginLoader = () => Promise<ItemPlugin<any>>;
