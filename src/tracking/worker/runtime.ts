/**
 * What every task of the tracking worker shares: MediaPipe's wasm runtime (fetched and compiled once for
 * the worker's life), `createTask` (a tasks-vision task on that runtime), the model bytes (fetched once per
 * URL and kept, so a task dropped and added again is created from the bytes already here) and the network
 * guard (only the model and wasm files may be fetched).
 */
import { FilesetResolver } from '@mediapipe/tasks-vision';
import { assetAllowList, installNetworkGuard } from './network-guard.js';

/** A file that could not be fetched or used; `url` names it (the page's `asset-load-failed`). */
export class AssetError extends Error {
  constructor(readonly url: string, message: string) {
    super(message);
  }
}

async function fetchBytes(url: string): Promise<Uint8Array> {
  let response: Response;
  try {
    response = await fetch(url);
  } catch (error) {
    throw new AssetError(url, `could not fetch ${url} (${(error as Error).message})`);
  }
  if (!response.ok) throw new AssetError(url, `${url} answered HTTP ${response.status}`);
  return new Uint8Array(await response.arrayBuffer());
}

/**
 * Model bytes by URL, kept for the worker's life (a few MB each: face 3.8, hand 7.8, pose lite 5.8,
 * selfie 0.25). tasks-vision copies the buffer into the task's wasm heap, so one copy serves every task
 * created from it. A failed download is not kept: the next request tries again.
 */
const models = new Map<string, Promise<Uint8Array>>();
export function modelBytes(url: string): Promise<Uint8Array> {
  let bytes = models.get(url);
  if (!bytes) {
    allowModel(url);
    bytes = fetchBytes(url);
    models.set(url, bytes);
    bytes.catch(() => { if (models.get(url) === bytes) models.delete(url); });
  }
  return bytes;
}

// ---- network guard ---------------------------------------------------------------------------------

let wasmBase = '';
/** Model URLs the guard lets through: every one a task was ever asked to load. */
const allowedModels = new Set<string>();
let toldBlocked = false;

/** Installs (or widens) the guard before tasks-vision starts: its telemetry POSTs are refused from the first one on. */
function guard(): void {
  installNetworkGuard({
    allow: assetAllowList([...allowedModels], wasmBase ? [wasmBase] : [], (globalThis as { location?: { href: string } }).location?.href ?? 'http://localhost/'),
    onBlocked: (method, url) => {
      if (toldBlocked) return;
      toldBlocked = true;
      console.info(`TrueSize Try-On: refused ${method} ${new URL(url).origin} from the tracking worker; it only fetches its own model and wasm files (docs/self-hosting.md).`);
    },
  });
}

/** Sets the wasm folder (init) and installs the guard. */
export function setWasmBase(base: string): void {
  wasmBase = base.replace(/\/$/, '');
  guard();
}

function allowModel(url: string): void {
  if (allowedModels.has(url)) return;
  allowedModels.add(url);
  guard();
}

// ---- wasm runtime ----------------------------------------------------------------------------------

/** What tasks-vision's emscripten loader leaves on the worker's global scope. */
interface EmscriptenScope {
  ModuleFactory?: unknown;
  Module?: Record<string, unknown>;
  importScripts(...urls: string[]): void;
}

export interface WasmRuntime {
  /** The loader script's module factory (emscripten MODULARIZE: one call per instance). */
  factory: unknown;
  /** The wasm, compiled once. */
  module: WebAssembly.Module;
  wasmBinaryPath: string;
}

let runtime: Promise<WasmRuntime> | null = null;

/**
 * MediaPipe's wasm, fetched and compiled once for the worker's life. tasks-vision runs the loader script
 * and fetches and compiles the 14 MB binary again for every task it creates, so the worker loads both
 * itself and hands each task the same factory and compiled module (through emscripten's
 * `instantiateWasm` hook). Same requests as tasks-vision's own (no blob: URLs), so the CSP stays as
 * documented in docs/self-hosting.md.
 */
export function wasmRuntime(): Promise<WasmRuntime> {
  runtime ??= (async () => {
    const resolved = await FilesetResolver.forVisionTasks(wasmBase);
    const bytes = await fetchBytes(resolved.wasmBinaryPath);
    let module: WebAssembly.Module;
    try {
      module = await WebAssembly.compile(bytes as BufferSource);
    } catch (error) {
      throw new AssetError(resolved.wasmBinaryPath, `could not compile MediaPipe wasm (${(error as Error).message})`);
    }
    const em = globalThis as unknown as EmscriptenScope;
    try {
      em.importScripts(resolved.wasmLoaderPath);
    } catch (error) {
      throw new AssetError(resolved.wasmLoaderPath, `could not load ${resolved.wasmLoaderPath} (${(error as Error).message})`);
    }
    const factory = em.ModuleFactory;
    if (typeof factory !== 'function') throw new AssetError(resolved.wasmLoaderPath, `${resolved.wasmLoaderPath} defined no ModuleFactory`);
    return { factory, module, wasmBinaryPath: resolved.wasmBinaryPath };
  })();
  runtime.catch(() => { runtime = null; });
  return runtime;
}

/** The fileset tasks-vision's `createFromOptions` takes. */
export interface Fileset { wasmLoaderPath: string; wasmBinaryPath: string }

/**
 * Creates one tasks-vision task on the shared runtime: the factory and an `instantiateWasm` that
 * instantiates the compiled module are put where tasks-vision's loader looks (`self.ModuleFactory`,
 * `self.Module`; it clears both after use), and an empty loader path tells it not to run the script again.
 * Creations must run one at a time (the dispatcher's `configure` queue), so the globals belong to this one.
 * A failure names `modelUrl` (the runtime itself compiled, so the model is what the task refused).
 */
export async function createTask<T>(rt: WasmRuntime, modelUrl: string, create: (fileset: Fileset) => Promise<T>): Promise<T> {
  const em = globalThis as unknown as EmscriptenScope;
  let failed: (error: unknown) => void = () => {};
  const failure = new Promise<never>((_, reject) => { failed = reject; });
  em.ModuleFactory = rt.factory;
  em.Module = {
    instantiateWasm: (imports: WebAssembly.Imports, done: (instance: WebAssembly.Instance) => void) => {
      WebAssembly.instantiate(rt.module, imports).then(done, failed);
      return {};
    },
  };
  try {
    return await Promise.race([create({ wasmLoaderPath: '', wasmBinaryPath: rt.wasmBinaryPath }), failure]);
  } catch (error) {
    throw new AssetError(modelUrl, `could not start MediaPipe with ${modelUrl} (${(error as Error).message})`);
  } finally {
    em.ModuleFactory = undefined;
    em.Module = undefined;
  }
}
