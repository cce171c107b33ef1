/** `createProfileStore`: backend choice and fallback, the read/write rules, warnings and errors. */
import { TryOnError } from '../core/errors.js';
import {
  createMemoryBackend,
  openIndexedDbBackend,
  openLocalStorageBackend,
  type RawBackend,
} from './backends.js';
import { keyResolution } from './camera.js';
import { decodeEntry, describeError, encodeRecord, HAND_SCALE_RANGE, MEASUREMENT_RANGES, SCHEMA_VERSION, validateProfile, WORLD_PALM_RANGE_MM, type DecodedEntry } from './schema.js';
import { SHOPPER_KEY } from './types.js';
import type {
  MeasurementsChange,
  ProfileEntry,
  ProfileStore,
  ProfileStoreOptions,
  StorageBackendName,
  StorageBackendOption,
  StorageWarning,
  StoredHandScale,
  StoredMeasurements,
} from './types.js';

export const DEFAULT_NAMESPACE = 'truesize-tryon';

const BACKEND_OPTIONS: readonly StorageBackendOption[] = ['auto', 'indexeddb', 'localstorage', 'memory'];
const NAMESPACE_PATTERN = /^[A-Za-z0-9._-]{1,64}$/;
const MAX_KEY_LENGTH = 1024;

const LABELS: Record<StorageBackendName, string> = {
  indexeddb: 'IndexedDB',
  localstorage: 'localStorage',
  memory: 'memory',
};

/**
 * Creates a calibration profile store. Touches no storage until the first call (or `ready()`), so it is safe
 * during server-side rendering, where it ends up in memory. Throws `TryOnError('invalid-argument')` for a bad
 * option.
 */
export function createProfileStore(options: ProfileStoreOptions = {}): ProfileStore {
  const requested = options.backend ?? 'auto';
  if (!BACKEND_OPTIONS.includes(requested)) {
    throw new TryOnError(
      'invalid-argument',
      `Unknown storage backend ${JSON.stringify(requested)}; use one of ${BACKEND_OPTIONS.map((b) => `'${b}'`).join(', ')}.`,
    );
  }
  const namespace = options.namespace ?? DEFAULT_NAMESPACE;
  if (typeof namespace !== 'string' || !NAMESPACE_PATTERN.test(namespace)) {
    throw new TryOnError(
      'invalid-argument',
      `Storage namespace ${JSON.stringify(namespace)} is invalid; use 1 to 64 letters, digits, '.', '_' or '-'.`,
    );
  }
  const onWarning = options.onWarning;
  if (onWarning !== undefined && typeof onWarning !== 'function') {
    throw new TryOnError('invalid-argument', 'onWarning must be a function (or left out to use console.warn).');
  }

  const candidates: StorageBackendName[] =
    requested === 'auto' ? ['indexeddb', 'localstorage', 'memory'] : requested === 'memory' ? ['memory'] : [requested, 'memory'];

  const warn = (warning: StorageWarning): void => {
    try {
      if (onWarning !== undefined) onWarning(warning);
      else (globalThis as { console?: { warn?: (...a: unknown[]) => void } }).console?.warn?.(`[truesize-tryon] ${warning.message}`);
    } catch {
      // A throwing warning handler must not break storage.
    }
  };

  let chosen: RawBackend | null = null;
  let opening: Promise<RawBackend> | null = null;

  const open = (): Promise<RawBackend> => {
    opening ??= (async () => {
      const failures: Array<{ name: StorageBackendName; error: unknown }> = [];
      let picked: RawBackend | null = null;
      for (const name of candidates) {
        if (name === 'memory') break;
        // In 'auto' a global that simply does not exist (Node, server-side rendering, a worker without
        // localStorage) is skipped quietly; one that exists but fails is worth a warning.
        if (requested === 'auto' && globalState(name) === 'absent') continue;
        try {
          picked = name === 'indexeddb' ? await openIndexedDbBackend(namespace) : await openLocalStorageBackend(namespace);
          break;
        } catch (error) {
          failures.push({ name, error });
        }
      }
      picked ??= createMemoryBackend();
      for (const { name, error } of failures) {
        warn({
          code: 'backend-fallback',
          message:
            `${LABELS[name]} is unavailable (${describeError(error)}); calibration profiles are kept in ${LABELS[picked.name]}` +
            (picked.name === 'memory'
              ? ' only and are lost when the page closes. Site storage may be blocked or the window private; allow site data to keep calibrations.'
              : ' instead.'),
          cause: error,
        });
      }
      chosen = picked;
      return picked;
    })();
    return opening;
  };

  const where = (b: RawBackend): string => `${LABELS[b.name]} (namespace "${namespace}")`;

  const warnUnusable = (key: string, decoded: Exclude<DecodedEntry, { kind: 'ok' }>, b: RawBackend): void => {
    switch (decoded.kind) {
      case 'corrupt':
        warn({
          code: 'corrupt-entry',
          key,
          message:
            `Ignored the calibration profile "${key}" in ${where(b)}: it is corrupt (${decoded.reason}). ` +
            'It is left as it is; calibrating again replaces it, or delete() removes it.',
        });
        return;
      case 'foreign':
        warn({
          code: 'foreign-entry',
          key,
          message:
            `Ignored the entry "${key}" in ${where(b)}: it lacks the TrueSize schema marker, so something else wrote ` +
            'it; it is left as it is. Give the store another namespace to keep the two apart.',
        });
        return;
      case 'newer':
        warn({
          code: 'newer-entry',
          key,
          message:
            `Ignored the calibration profile "${key}" in ${where(b)}: a newer TrueSize SDK wrote it (schema version ` +
            `${decoded.version}; this one reads up to ${SCHEMA_VERSION}). It is left as it is; update the SDK to use it.`,
        });
        return;
    }
  };

  const failure = (action: string, key: string | null, b: RawBackend, error: unknown): TryOnError => {
    if (error instanceof TryOnError) return error;
    const what = key === null ? 'calibration profiles' : `the calibration profile "${key}"`;
    const name = errorName(error);
    const quota = name === 'QuotaExceededError' || name === 'NS_ERROR_DOM_QUOTA_REACHED';
    const writing = action !== 'read' && action !== 'list';
    const advice = quota
      ? 'Site storage is full: free space for this site (or clear() old profiles); the previous profile is kept.'
      : writing
        ? 'Site storage may be blocked or failing; the previous profile is kept, and the page can go on without ' +
          "storage (calibrate again, or use backend 'memory')."
        : "Site storage may be blocked or failing; go on without the stored profile (calibrate again, or use backend 'memory').";
    return new TryOnError('storage-failed', `Could not ${action} ${what} in ${where(b)} (${describeError(error)}). ${advice}`, {
      cause: error,
    });
  };

  const store: ProfileStore = {
    get backend(): StorageBackendName {
      if (chosen !== null) return chosen.name;
      return candidates.find((name) => globalState(name) === 'present') ?? 'memory';
    },

    ready: async () => (await open()).name,

    async get(key) {
      checkKey(key);
      const b = await open();
      let raw: unknown;
      try {
        raw = await b.read(key);
      } catch (error) {
        throw failure('read', key, b, error);
      }
      if (raw === undefined) return null;
      const decoded = decodeEntry(raw);
      if (decoded.kind === 'ok') return decoded.profile;
      warnUnusable(key, decoded, b);
      return null;
    },

    async put(key, profile) {
      checkKey(key);
      const checked = validateProfile(profile);
      if (!checked.ok) {
        throw new TryOnError('invalid-argument', `Cannot store the calibration profile "${key}": ${checked.error}.`);
      }
      const shopper = key === SHOPPER_KEY;
      const p = checked.profile;
      const shoppers = p.measurements !== undefined || p.handScale !== undefined;
      if (shopper !== shoppers || (shopper && (p.intrinsics || p.faceScale || p.handViews))) {
        throw new TryOnError(
          'invalid-argument',
          shopper
            ? `The profile "${SHOPPER_KEY}" holds the shopper's measurements and hand size only: store camera calibrations under a cameraKey().`
            : `Cannot store measurements or a hand size under "${key}": they are the shopper's, not a camera's; use setMeasurements() or setHandScale().`,
        );
      }
      const size = keyResolution(key);
      const intr = checked.profile.intrinsics;
      if (size !== null && intr !== undefined && (intr.width !== size.width || intr.height !== size.height)) {
        throw new TryOnError(
          'invalid-argument',
          `Cannot store intrinsics for ${intr.width}x${intr.height} under "${key}", a key for ${size.width}x${size.height}: ` +
            'build the key with cameraKey() from the resolution that was calibrated.',
        );
      }
      const b = await open();
      let replacedCorrupt: string | null = null;
      const check = (existing: unknown): void => {
        if (existing === undefined) return;
        const decoded = decodeEntry(existing);
        if (decoded.kind === 'newer') {
          throw new TryOnError(
            'storage-failed',
            `Did not save the calibration profile "${key}": the stored one was written by a newer TrueSize SDK ` +
              `(schema version ${decoded.version}; this SDK writes ${SCHEMA_VERSION}) and an older SDK never overwrites it. ` +
              'Update the SDK, or delete() the entry first to replace it.',
          );
        }
        if (decoded.kind === 'foreign') {
          throw new TryOnError(
            'storage-failed',
            `Did not save the calibration profile "${key}": ${where(b)} holds an entry there that TrueSize did not write, ` +
              'and it is never overwritten. Give the store another namespace, or delete() the entry first.',
          );
        }
        if (decoded.kind === 'corrupt') replacedCorrupt = decoded.reason;
      };
      try {
        await b.write(key, encodeRecord(checked.profile), check);
      } catch (error) {
        throw failure('save', key, b, error);
      }
      if (replacedCorrupt !== null) {
        warn({
          code: 'corrupt-replaced',
          key,
          message: `Replaced the corrupt calibration profile "${key}" in ${where(b)} (${replacedCorrupt as string}).`,
        });
      }
    },

    async delete(key) {
      checkKey(key);
      const b = await open();
      try {
        await b.remove(key);
      } catch (error) {
        throw failure('delete', key, b, error);
      }
    },

    async list() {
      const b = await open();
      let raw: Array<[string, unknown]>;
      try {
        raw = await b.entries();
      } catch (error) {
        throw failure('list', null, b, error);
      }
      const out: ProfileEntry[] = [];
      for (const [key, value] of raw) {
        const decoded = decodeEntry(value);
        if (key === SHOPPER_KEY) continue;
        if (decoded.kind === 'ok') out.push({ key, profile: decoded.profile });
        else warnUnusable(key, decoded, b);
      }
      return out.sort((a, c) => (a.key < c.key ? -1 : a.key > c.key ? 1 : 0));
    },

    async getMeasurements() {
      return (await store.get(SHOPPER_KEY))?.measurements ?? null;
    },

    async setMeasurements(change: MeasurementsChange) {
      if (typeof change !== 'object' || change === null) {
        throw new TryOnError('invalid-argument', 'setMeasurements() takes an object such as { headCircumferenceMm: 572 }.');
      }
      const current = await store.get(SHOPPER_KEY);
      const next: Partial<StoredMeasurements> = { ...(current?.measurements ?? {}) };
      for (const name of ['headCircumferenceMm', 'wristCircumferenceMm'] as const) {
        const v = change[name];
        if (v === undefined) continue;
        if (v === null) {
          delete next[name];
          continue;
        }
        const [lo, hi] = MEASUREMENT_RANGES[name];
        if (typeof v !== 'number' || !Number.isFinite(v) || v < lo || v > hi) {
          throw new TryOnError(
            'invalid-argument',
            `${name} must be a number of millimetres in ${lo}..${hi} (got ${JSON.stringify(v)}); ` +
              `${name.startsWith('head') ? 'measure round the head just above the ears' : 'measure round the wrist just above the wrist bone'}.`,
          );
        }
        next[name] = v;
      }
      const handScale = current?.handScale;
      if (next.headCircumferenceMm === undefined && next.wristCircumferenceMm === undefined) {
        if (handScale) await store.put(SHOPPER_KEY, { handScale });
        else await store.delete(SHOPPER_KEY);
        return null;
      }
      const measurements: StoredMeasurements = { ...next, updatedAt: new Date().toISOString() };
      await store.put(SHOPPER_KEY, { measurements, ...(handScale ? { handScale } : {}) });
      return measurements;
    },

    async getHandScale() {
      return (await store.get(SHOPPER_KEY))?.handScale ?? null;
    },

    async setHandScale(scale) {
      const current = await store.get(SHOPPER_KEY);
      const measurements = current?.measurements;
      if (scale === null) {
        if (measurements) await store.put(SHOPPER_KEY, { measurements });
        else if (current) await store.delete(SHOPPER_KEY);
        return null;
      }
      const [lo, hi] = HAND_SCALE_RANGE;
      if (typeof scale !== 'object' || !(typeof scale.factor === 'number' && scale.factor >= lo && scale.factor <= hi)) {
        throw new TryOnError('invalid-argument', `setHandScale() takes { factor, expectedError } with a factor in ${lo}..${hi} (the hand's size over an average adult hand; got ${JSON.stringify(scale?.factor)}).`);
      }
      if (!(typeof scale.expectedError === 'number' && scale.expectedError >= 0 && scale.expectedError <= 0.2)) {
        throw new TryOnError('invalid-argument', `setHandScale(): expectedError must be a relative error in 0..0.2 (got ${JSON.stringify(scale.expectedError)}).`);
      }
      const [plo, phi] = WORLD_PALM_RANGE_MM;
      if (scale.worldPalmMm !== undefined && !(typeof scale.worldPalmMm === 'number' && scale.worldPalmMm >= plo && scale.worldPalmMm <= phi)) {
        throw new TryOnError('invalid-argument', `setHandScale(): worldPalmMm, when given, is the average palm the factor is relative to, ${plo}..${phi} mm (got ${JSON.stringify(scale.worldPalmMm)}).`);
      }
      const handScale: StoredHandScale = {
        factor: scale.factor, expectedError: scale.expectedError, source: 'card', measuredAt: scale.measuredAt ?? new Date().toISOString(),
        ...(scale.worldPalmMm !== undefined ? { worldPalmMm: scale.worldPalmMm } : {}),
      };
      await store.put(SHOPPER_KEY, { ...(measurements ? { measurements } : {}), handScale });
      return handScale;
    },

    async clear() {
      const b = await open();
      try {
        await b.clear();
      } catch (error) {
        throw failure('clear', null, b, error);
      }
    },
  };
  return store;
}

function checkKey(key: unknown): asserts key is string {
  if (typeof key !== 'string' || key.length === 0 || key.length > MAX_KEY_LENGTH) {
    throw new TryOnError(
      'invalid-argument',
      `A profile key must be a non-empty string of at most ${MAX_KEY_LENGTH} characters; build it with cameraKey().`,
    );
  }
}

/** Whether a backend's global is there, without throwing (reading `localStorage` can throw SecurityError). */
function globalState(name: StorageBackendName): 'present' | 'absent' | 'throws' {
  if (name === 'memory') return 'present';
  try {
    const g = globalThis as { indexedDB?: unknown; localStorage?: unknown };
    const value = name === 'indexeddb' ? g.indexedDB : g.localStorage;
    return value === undefined || value === null ? 'absent' : 'present';
  } catch {
    return 'throws';
  }
}

/** An error's `name`, also for a DOMException from another realm (not always `instanceof Error`). */
function errorName(error: unknown): string {
  const name = typeof error === 'object' && error !== null ? (error as { name?: unknown }).name : undefined;
  return typeof name === 'string' ? name : '';
}
