/**
 * Loads the physics engine (ammo.js: Bullet compiled to wasm, package ammojs-typed) only when a world is
 * asked for. The engine's JavaScript and the world implementation arrive by dynamic import (their own
 * chunks in dist/); the engine's .wasm comes from the asset base (`<assetBase>/ammo/ammo.wasm.wasm`,
 * installed there by `npm run assets` / `npx truesize-tryon assets <dir>`), or from jsDelivr's copy of the
 * pinned package when no asset base is set. One engine instance per wasm URL, shared by the worlds.
 */
import { TryOnError } from '../core/errors.js';
import type { AmmoApi, AmmoWorld, AmmoWorldOptions } from './ammo-world.js';

/** The pinned engine package and its wasm, as the asset tooling installs it (scripts/assets-manifest.json). */
export const AMMO_PACKAGE = 'ammojs-typed@1.1.0';
/** Where the wasm sits under an asset base. */
export const AMMO_WASM_PATH = 'ammo/ammo.wasm.wasm';
/** The wasm without an asset base: the pinned npm package on jsDelivr (production sites should self-host). */
export const OFFICIAL_AMMO_WASM_URL = `https://cdn.jsdelivr.net/npm/${AMMO_PACKAGE}/ammo/ammo.wasm.wasm`;

export interface AmmoLoadOptions {
  /** The asset base (the viewer's `asset-base`): the wasm is `<assetBase>/ammo/ammo.wasm.wasm`. */
  assetBase?: string | null;
  /** The wasm's own URL; overrides `assetBase`. */
  wasmUrl?: string;
  /** What relative URLs resolve against (default: the document's base URL, or the worker's location). */
  pageUrl?: string;
}

export interface CreateAmmoWorldOptions extends AmmoLoadOptions, AmmoWorldOptions {}

function defaultPageUrl(): string {
  const g = globalThis as { document?: { baseURI?: string }; location?: { href?: string } };
  return g.document?.baseURI ?? g.location?.href ?? 'http://localhost/';
}

function resolve(url: string, base: string): string {
  try {
    return new URL(url, base).href;
  } catch {
    return url;
  }
}

/** The wasm URL for these options (absolute). */
export function ammoWasmUrl(options: AmmoLoadOptions = {}): string {
  const page = options.pageUrl ?? defaultPageUrl();
  if (options.wasmUrl) return resolve(options.wasmUrl, page);
  if (options.assetBase) {
    const base = resolve(options.assetBase.endsWith('/') ? options.assetBase : `${options.assetBase}/`, page);
    return resolve(AMMO_WASM_PATH, base);
  }
  return OFFICIAL_AMMO_WASM_URL;
}

const engines = new Map<string, Promise<AmmoApi>>();

/**
 * The ammo.js API, instantiated with its wasm from `ammoWasmUrl(options)` (once per URL). Rejects with a
 * TryOnError `asset-load-failed` naming the URL when the engine's script or wasm cannot be loaded.
 */
export function loadAmmo(options: AmmoLoadOptions = {}): Promise<AmmoApi> {
  const url = ammoWasmUrl(options);
  let engine = engines.get(url);
  if (!engine) {
    engine = instantiate(url);
    engines.set(url, engine);
    // A failed load is not cached: the next world tries again (the network may be back).
    const failed = engine;
    failed.catch(() => {
      if (engines.get(url) === failed) engines.delete(url);
    });
  }
  return engine;
}

async function instantiate(url: string): Promise<AmmoApi> {
  let factory: (this: object, module: object) => Promise<AmmoApi>;
  try {
    factory = (await import('ammojs-typed/wasm')).default as unknown as typeof factory;
  } catch (cause) {
    throw new TryOnError('asset-load-failed', `The physics engine's script (ammo.js) could not be loaded (${String(cause)})`, { cause });
  }
  const log: string[] = [];
  try {
    // `this`: the factory stores the API on it (`this.Ammo = ...`), which throws in strict-mode code when
    // the factory is called plainly.
    const api = await factory.call({}, {
      locateFile: (file: string) => (file.endsWith('.wasm') ? url : file),
      print: () => {},
      printErr: (line: string) => void log.push(String(line)),
    });
    return api;
  } catch (cause) {
    const detail = log.length ? log.join('; ') : String(cause);
    throw new TryOnError('asset-load-failed', `The physics engine's wasm could not be loaded from ${url} (${detail}). ` +
      `Install it under the asset base (npx truesize-tryon assets <dir>) or pass its URL.`, { cause, url });
  }
}

/**
 * A physics world on ammo.js. The first call downloads the engine (script chunk + wasm); later calls reuse
 * it. Rejects with `asset-load-failed` (naming the URL) when the engine cannot be loaded.
 */
export async function createAmmoWorld(options: CreateAmmoWorldOptions = {}): Promise<AmmoWorld> {
  const [{ AmmoWorld: World }, ammo] = await Promise.all([import('./ammo-world.js'), loadAmmo(options)]);
  const worldOptions: AmmoWorldOptions = {};
  if (options.gravity) worldOptions.gravity = options.gravity;
  if (options.internalStepSeconds !== undefined) worldOptions.internalStepSeconds = options.internalStepSeconds;
  if (options.maxSubSteps !== undefined) worldOptions.maxSubSteps = options.maxSubSteps;
  if (options.solverIterations !== undefined) worldOptions.solverIterations = options.solverIterations;
  if (options.minInertiaRatio !== undefined) worldOptions.minInertiaRatio = options.minInertiaRatio;
  return new World(ammo, worldOptions);
}

export type { AmmoApi, AmmoWorld, AmmoWorldOptions, AmmoWorldStats } from './ammo-world.js';
