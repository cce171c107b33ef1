/**
 * Which plugin handles which product `type`. Built-in types load lazily (their code downloads only when a
 * product of that type is mounted); third-party types register a loader the same way.
 */
import { TryOnError } from '../core/errors.js';
import { BUILTIN_ITEM_TYPES } from './builtins.js';
import type { ItemPlugin, ItemPluginLoader } from './contract.js';

const loaders = new Map<string, ItemPluginLoader>(Object.entries(BUILTIN_ITEM_TYPES));
const loaded = new Map<string, Promise<ItemPlugin>>();

/**
 * Registers an item type. `plugin` is the plugin itself or a loader returning it (preferred: keeps the
 * plugin out of the page's first download). Registering a built-in type's name replaces it.
 */
export function registerItemType(type: string, plugin: ItemPlugin | ItemPluginLoader): void {
  if (typeof type !== 'string' || !/^[a-z][a-z0-9-]*$/.test(type)) {
    throw new TryOnError('invalid-argument', `Item type "${String(type)}" must be lower-case letters, digits and dashes.`);
  }
  loaded.delete(type);
  loaders.set(type, typeof plugin === 'function' ? plugin : () => Promise.resolve(plugin));
}

export function registeredItemTypes(): string[] {
  return [...loaders.keys()];
}

/** Loads the plugin for a product type; rejects with `invalid-spec` (path `type`) for an unknown type. */
export function loadItemPlugin(type: unknown): Promise<ItemPlugin> {
  if (typeof type !== 'string' || !loaders.has(type)) {
    const known = registeredItemTypes().map((t) => `"${t}"`).join(', ');
    return Promise.reject(
      new TryOnError('invalid-spec', `Invalid product spec at type: unknown item type ${JSON.stringify(type)}; registered types are ${known}. Register a plugin with registerItemType().`, { path: 'type' }),
    );
  }
  let promise = loaded.get(type);
  if (!promise) {
    promise = loaders.get(type)!().catch((error: unknown) => {
      loaded.delete(type);
      throw new TryOnError('asset-load-failed', `The "${type}" item plugin failed to load.`, { cause: error });
    });
    loaded.set(type, promise);
  }
  return promise;
}
