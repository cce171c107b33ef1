import { afterEach, describe, expect, it, jest } from '@jest/globals';
import { readdirSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { TryOnError } from '../../src/core/errors.js';
import {
  cameraKey,
  createProfileStore,
  SCHEMA_MARKER,
  SCHEMA_VERSION,
  toIntrinsics,
  type CalibrationProfile,
  type StorageWarning,
  SHOPPER_KEY,
} from '../../src/storage/index.js';
import { decodeEntry, MIGRATIONS, validateProfile } from '../../src/storage/schema.js';

// ---------------------------------------------------------------------------------------------------------
// Fixtures

const KEY = cameraKey({ deviceId: 'cam-1', label: 'FaceTime HD Camera', width: 1280, height: 720 });
const LS_KEY = `truesize-tryon:profile:${KEY}`;

function intrinsics(fx = 1000): NonNullable<CalibrationProfile['intrinsics']> {
  return {
    fx,
    fy: fx,
    cx: 640,
    cy: 360,
    width: 1280,
    height: 720,
    distortion: [0.05, -0.1],
    rms: 0.42,
    fxStd: 3.1,
    method: 'bundle',
    calibratedAt: '2026-01-02T03:04:05.000Z',
  };
}

const FACE: NonNullable<CalibrationProfile['faceScale']> = {
  irisDiameterMm: 11.8,
  pupillaryDistanceMm: 63.5,
  source: 'card',
  measuredAt: '2026-01-02T03:05:00.000Z',
};

/** A hand-written Web Storage stand-in: a Map, with switches for the failures browsers produce. */
class FakeLocalStorage {
  readonly map = new Map<string, string>();
  /** When set, setItem throws what it returns (QuotaExceededError in a full or zero-quota storage). */
  failSetItem: (() => Error) | null = null;
  get length(): number {
    return this.map.size;
  }
  key(i: number): string | null {
    return [...this.map.keys()][i] ?? null;
  }
  getItem(k: string): string | null {
    return this.map.get(k) ?? null;
  }
  setItem(k: string, v: string): void {
    if (this.failSetItem !== null) throw this.failSetItem();
    this.map.set(k, String(v));
  }
  removeItem(k: string): void {
    this.map.delete(k);
  }
}

const quotaError = (): Error => new DOMException('The quota has been exceeded.', 'QuotaExceededError');

function installLocalStorage(storage: FakeLocalStorage): FakeLocalStorage {
  Object.defineProperty(globalThis, 'localStorage', { configurable: true, get: () => storage });
  return storage;
}

/** Like Chrome with site data blocked: merely reading `window.localStorage` throws. */
function installThrowingLocalStorage(): void {
  Object.defineProperty(globalThis, 'localStorage', {
    configurable: true,
    get: () => {
      throw new DOMException("Failed to read the 'localStorage' property from 'Window': Access is denied.", 'SecurityError');
    },
  });
}

function installIndexedDb(factory: unknown): void {
  Object.defineProperty(globalThis, 'indexedDB', { configurable: true, value: factory, writable: true });
}

function collector(): { warnings: StorageWarning[]; onWarning: (w: StorageWarning) => void } {
  const warnings: StorageWarning[] = [];
  return { warnings, onWarning: (w) => warnings.push(w) };
}

async function rejection(p: Promise<unknown>): Promise<TryOnError> {
  try {
    await p;
  } catch (error) {
    expect(error).toBeInstanceOf(TryOnError);
    return error as TryOnError;
  }
  throw new Error('expected a rejection');
}

afterEach(() => {
  delete (globalThis as { localStorage?: unknown }).localStorage;
  delete (globalThis as { indexedDB?: unknown }).indexedDB;
  jest.restoreAllMocks();
});

// ---------------------------------------------------------------------------------------------------------

describe('cameraKey', () => {
  it('keys by device id and resolution', () => {
    expect(cameraKey({ deviceId: 'abc123', label: 'Cam', width: 1280, height: 720 })).toBe('device:abc123@1280x720');
  });

  it('falls back to the label when the id is empty or an alias', () => {
    for (const deviceId of ['', 'default', 'communications', null, undefined, '  ']) {
      expect(cameraKey({ deviceId, label: '  Integrated   Camera (04f2:b6d9) ', width: 640, height: 480 })).toBe(
        `label:${encodeURIComponent('Integrated Camera (04f2:b6d9)')}@640x480`,
      );
    }
  });

  it('uses the label with preferLabel, and the id when preferLabel has no label to use', () => {
    expect(cameraKey({ deviceId: 'abc', label: 'Cam', width: 640, height: 480, preferLabel: true })).toBe('label:Cam@640x480');
    expect(cameraKey({ deviceId: 'abc', label: '', width: 640, height: 480, preferLabel: true })).toBe('device:abc@640x480');
  });

  it('separates resolutions and orientations, and encodes separators', () => {
    const a = cameraKey({ deviceId: 'x', width: 1280, height: 720 });
    const b = cameraKey({ deviceId: 'x', width: 720, height: 1280 });
    const c = cameraKey({ deviceId: 'x', width: 640, height: 480 });
    expect(new Set([a, b, c]).size).toBe(3);
    expect(cameraKey({ deviceId: 'a@b:c', width: 1, height: 2 })).toBe('device:a%40b%3Ac@1x2');
  });

  it('rejects an anonymous camera or a bad resolution with invalid-argument', () => {
    expect(() => cameraKey({ deviceId: '', label: '', width: 640, height: 480 })).toThrow(
      expect.objectContaining({ code: 'invalid-argument' }),
    );
    for (const [width, height] of [
      [0, 480],
      [640.5, 480],
      [Number.NaN, 480],
      [640, -1],
    ] as const) {
      expect(() => cameraKey({ deviceId: 'x', width, height })).toThrow(expect.objectContaining({ code: 'invalid-argument' }));
    }
  });
});

describe('toIntrinsics', () => {
  it('maps a stored calibration onto the math layer intrinsics', () => {
    expect(toIntrinsics(intrinsics(900))).toEqual({ fx: 900, fy: 900, cx: 640, cy: 360, width: 1280, height: 720, k1: 0.05, k2: -0.1 });
    expect(toIntrinsics({ ...intrinsics(), distortion: [] })).toMatchObject({ k1: 0, k2: 0 });
  });
});

describe('memory backend', () => {
  it('round-trips, lists, deletes and clears', async () => {
    const store = createProfileStore({ backend: 'memory' });
    expect(store.backend).toBe('memory');
    expect(await store.ready()).toBe('memory');
    expect(await store.get(KEY)).toBeNull();
    await store.put(KEY, { intrinsics: intrinsics(), faceScale: FACE });
    expect(await store.get(KEY)).toEqual({ intrinsics: intrinsics(), faceScale: FACE });

    const other = cameraKey({ deviceId: 'a-cam', width: 640, height: 480 });
    await store.put(other, { faceScale: { pupillaryDistanceMm: 61, source: 'iris', measuredAt: '2026-01-01T00:00:00Z' } });
    expect((await store.list()).map((e) => e.key)).toEqual([other, KEY].sort());

    await store.delete(KEY);
    expect(await store.get(KEY)).toBeNull();
    await store.delete(KEY); // absent: still resolves
    await store.clear();
    expect(await store.list()).toEqual([]);
  });

  it('stores either part alone', async () => {
    const store = createProfileStore({ backend: 'memory' });
    await store.put(KEY, { intrinsics: intrinsics() });
    expect(await store.get(KEY)).toEqual({ intrinsics: intrinsics() });
    await store.put(KEY, { faceScale: FACE });
    expect(await store.get(KEY)).toEqual({ faceScale: FACE });
  });

  it('shares no objects with the caller and drops unknown fields', async () => {
    const store = createProfileStore({ backend: 'memory' });
    const profile = { intrinsics: intrinsics(), extra: 'x' } as CalibrationProfile;
    await store.put(KEY, profile);
    profile.intrinsics!.fx = 1;
    profile.intrinsics!.distortion.push(9);
    const read = (await store.get(KEY))!;
    expect(read).toEqual({ intrinsics: intrinsics() });
    read.intrinsics!.fx = 2;
    expect((await store.get(KEY))!.intrinsics!.fx).toBe(1000);
  });

  it("is what 'auto' gives in Node, quietly", async () => {
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ onWarning });
    expect(store.backend).toBe('memory');
    expect(await store.ready()).toBe('memory');
    expect(warnings).toEqual([]);
  });
});

describe('put validation', () => {
  const bad: Array<[string, unknown]> = [
    ['an empty profile', {}],
    ['a non-object', 'nope'],
    ['a negative focal length', { intrinsics: intrinsics(-5) }],
    ['a NaN focal length', { intrinsics: intrinsics(Number.NaN) }],
    ['an infinite focal length', { intrinsics: intrinsics(Number.POSITIVE_INFINITY) }],
    ['a principal point outside the image', { intrinsics: { ...intrinsics(), cx: 2000 } }],
    ['a non-integer width', { intrinsics: { ...intrinsics(), width: 1280.5 } }],
    ['a distortion with NaN', { intrinsics: { ...intrinsics(), distortion: [Number.NaN] } }],
    ['a negative rms', { intrinsics: { ...intrinsics(), rms: -1 } }],
    ['an empty method', { intrinsics: { ...intrinsics(), method: '' } }],
    ['a non-ISO time', { intrinsics: { ...intrinsics(), calibratedAt: 'yesterday' } }],
    ['an unknown scale source', { faceScale: { ...FACE, source: 'ruler' } }],
    ['a scale with no measurement', { faceScale: { source: 'iris', measuredAt: FACE.measuredAt } }],
    ['a zero iris', { faceScale: { ...FACE, irisDiameterMm: 0 } }],
  ];
  it.each(bad)('rejects %s with invalid-argument and writes nothing', async (_name, profile) => {
    const store = createProfileStore({ backend: 'memory' });
    await store.put(KEY, { faceScale: FACE });
    const error = await rejection(store.put(KEY, profile as CalibrationProfile));
    expect(error.code).toBe('invalid-argument');
    expect(await store.get(KEY)).toEqual({ faceScale: FACE });
  });

  it('rejects intrinsics of another resolution than the key names', async () => {
    const store = createProfileStore({ backend: 'memory' });
    const key = cameraKey({ deviceId: 'cam-1', width: 640, height: 480 });
    const error = await rejection(store.put(key, { intrinsics: intrinsics() }));
    expect(error.code).toBe('invalid-argument');
    expect(error.message).toMatch(/1280x720.*640x480/);
  });

  it('rejects bad keys and bad options', async () => {
    const store = createProfileStore({ backend: 'memory' });
    expect((await rejection(store.get(''))).code).toBe('invalid-argument');
    expect((await rejection(store.put(42 as unknown as string, { faceScale: FACE }))).code).toBe('invalid-argument');
    expect(() => createProfileStore({ backend: 'cookies' as 'memory' })).toThrow(expect.objectContaining({ code: 'invalid-argument' }));
    expect(() => createProfileStore({ namespace: 'a:b' })).toThrow(expect.objectContaining({ code: 'invalid-argument' }));
    expect(() => createProfileStore({ namespace: '' })).toThrow(expect.objectContaining({ code: 'invalid-argument' }));
  });
});

describe('localStorage backend (fake)', () => {
  it("is chosen explicitly and by 'auto', under the namespaced key, as a v1 record", async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set('page-own-key', 'keep me');
    const store = createProfileStore();
    expect(store.backend).toBe('localstorage');
    expect(await store.ready()).toBe('localstorage');
    await store.put(KEY, { intrinsics: intrinsics(), faceScale: FACE });
    expect(JSON.parse(ls.map.get(LS_KEY)!)).toEqual({
      schema: SCHEMA_MARKER,
      version: SCHEMA_VERSION,
      profile: { intrinsics: intrinsics(), faceScale: FACE },
    });
    expect(ls.map.has('truesize-tryon:probe')).toBe(false);

    const again = createProfileStore({ backend: 'localstorage' });
    expect(await again.get(KEY)).toEqual({ intrinsics: intrinsics(), faceScale: FACE });
    expect(await again.list()).toEqual([{ key: KEY, profile: { intrinsics: intrinsics(), faceScale: FACE } }]);

    await again.clear();
    expect([...ls.map.entries()]).toEqual([['page-own-key', 'keep me']]);
  });

  it('keeps namespaces apart', async () => {
    installLocalStorage(new FakeLocalStorage());
    const a = createProfileStore({ backend: 'localstorage', namespace: 'shop-a' });
    const b = createProfileStore({ backend: 'localstorage', namespace: 'shop-b' });
    await a.put(KEY, { faceScale: FACE });
    expect(await b.get(KEY)).toBeNull();
    expect(await b.list()).toEqual([]);
  });

  it('falls back to memory with a warning when reading localStorage throws SecurityError', async () => {
    installThrowingLocalStorage();
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ onWarning });
    expect(store.backend).toBe('memory');
    await store.put(KEY, { faceScale: FACE });
    expect(await store.get(KEY)).toEqual({ faceScale: FACE });
    expect(store.backend).toBe('memory');
    expect(warnings.map((w) => w.code)).toEqual(['backend-fallback']);
    expect(warnings[0]!.message).toMatch(/localStorage is unavailable.*SecurityError.*memory/);
  });

  it('falls back to memory when even a probe write hits the quota (zero-quota private mode)', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.failSetItem = quotaError;
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    expect(await store.ready()).toBe('memory');
    expect(warnings[0]!.code).toBe('backend-fallback');
    await store.put(KEY, { faceScale: FACE });
    expect(await store.get(KEY)).toEqual({ faceScale: FACE });
  });

  it('an explicitly requested but absent localStorage warns and uses memory', async () => {
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    expect(await store.ready()).toBe('memory');
    expect(warnings.map((w) => w.code)).toEqual(['backend-fallback']);
  });

  it('a failed write (quota) rejects with storage-failed and keeps the previous profile', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    await store.put(KEY, { intrinsics: intrinsics(1000) });
    const before = ls.map.get(LS_KEY);
    ls.failSetItem = quotaError;
    const error = await rejection(store.put(KEY, { intrinsics: intrinsics(1200) }));
    expect(error.code).toBe('storage-failed');
    expect(error.message).toMatch(/storage is full/i);
    expect(error.message).toMatch(/previous profile is kept/);
    expect(error.cause).toBeInstanceOf(DOMException);
    expect(ls.map.get(LS_KEY)).toBe(before);
    ls.failSetItem = null;
    expect((await store.get(KEY))!.intrinsics!.fx).toBe(1000);
  });

  it('a read that throws rejects with storage-failed', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    await store.ready();
    ls.getItem = () => {
      throw new DOMException('denied', 'SecurityError');
    };
    const error = await rejection(store.get(KEY));
    expect(error.code).toBe('storage-failed');
    expect(error.message).toMatch(/Could not read/);
  });
});

describe("'auto' chain", () => {
  it('falls from a failing IndexedDB to localStorage with a warning', async () => {
    installLocalStorage(new FakeLocalStorage());
    installIndexedDb({
      open() {
        throw new DOMException('The operation is insecure.', 'SecurityError');
      },
    });
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ onWarning });
    expect(store.backend).toBe('indexeddb'); // best guess before opening
    expect(await store.ready()).toBe('localstorage');
    expect(store.backend).toBe('localstorage');
    expect(warnings).toHaveLength(1);
    expect(warnings[0]!.message).toMatch(/IndexedDB is unavailable.*kept in localStorage instead/);
  });

  it('falls from an IndexedDB whose open fails asynchronously to memory', async () => {
    installIndexedDb({
      open() {
        const req: { onerror?: () => void; error: DOMException } = { error: new DOMException('gone', 'InvalidStateError') };
        setTimeout(() => req.onerror?.(), 0);
        return req;
      },
    });
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ onWarning });
    expect(await store.ready()).toBe('memory');
    expect(warnings.map((w) => w.code)).toEqual(['backend-fallback']);
    expect(warnings[0]!.message).toMatch(/lost when the page closes/);
  });
});

describe('entries that are not ours to read', () => {
  const corrupt: Array<[string, string]> = [
    ['bad JSON', '{"schema":"truesize-tryon/calibration-profile","version":1,'],
    ['NaN written as text', '{"schema":"truesize-tryon/calibration-profile","version":1,"profile":{"intrinsics":NaN}}'],
    ['a null focal length', record({ intrinsics: { ...intrinsics(), fx: null } })],
    ['a negative focal length', record({ intrinsics: intrinsics(-800) })],
    ['a string focal length', record({ intrinsics: { ...intrinsics(), fx: '1000' } })],
    ['a non-object profile', record('hello')],
    ['an empty profile', record({})],
    ['a fractional version', JSON.stringify({ schema: SCHEMA_MARKER, version: 1.5, profile: { faceScale: FACE } })],
  ];

  function record(profile: unknown): string {
    return JSON.stringify({ schema: SCHEMA_MARKER, version: 1, profile });
  }

  it.each(corrupt)('ignores a corrupt entry (%s) with a warning, and a read leaves it alone', async (_name, raw) => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set(LS_KEY, raw);
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    expect(await store.get(KEY)).toBeNull();
    expect(await store.list()).toEqual([]);
    expect(warnings.map((w) => w.code)).toEqual(['corrupt-entry', 'corrupt-entry']);
    expect(warnings[0]!.key).toBe(KEY);
    expect(ls.map.get(LS_KEY)).toBe(raw);
  });

  it('lets a new profile replace a corrupt entry, with a warning', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set(LS_KEY, '{not json');
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    await store.put(KEY, { faceScale: FACE });
    expect(await store.get(KEY)).toEqual({ faceScale: FACE });
    expect(warnings.map((w) => w.code)).toEqual(['corrupt-replaced']);
  });

  it.each([
    ['an object without our marker', JSON.stringify({ fx: 1000, fy: 1000 })],
    ['another schema marker', JSON.stringify({ schema: 'someone-else', version: 1, profile: { faceScale: FACE } })],
    ['a JSON array', '[1,2,3]'],
    ['a JSON string', '"hello"'],
  ])('ignores a foreign entry (%s) and never overwrites it', async (_name, raw) => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set(LS_KEY, raw);
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    expect(await store.get(KEY)).toBeNull();
    expect(warnings.map((w) => w.code)).toEqual(['foreign-entry']);
    const error = await rejection(store.put(KEY, { faceScale: FACE }));
    expect(error.code).toBe('storage-failed');
    expect(error.message).toMatch(/did not write/);
    expect(ls.map.get(LS_KEY)).toBe(raw);
    await store.delete(KEY); // an explicit delete removes it
    expect(ls.map.has(LS_KEY)).toBe(false);
  });

  it('ignores a newer-version entry, refuses to overwrite it, and lets delete() remove it', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const raw = JSON.stringify({ schema: SCHEMA_MARKER, version: SCHEMA_VERSION + 1, profile: { lens: { f: 1 } } });
    ls.map.set(LS_KEY, raw);
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    expect(await store.get(KEY)).toBeNull();
    expect(warnings.map((w) => w.code)).toEqual(['newer-entry']);
    expect(warnings[0]!.message).toMatch(new RegExp(`newer TrueSize SDK.*version ${SCHEMA_VERSION + 1}`));

    const error = await rejection(store.put(KEY, { intrinsics: intrinsics() }));
    expect(error.code).toBe('storage-failed');
    expect(error.message).toMatch(/newer TrueSize SDK/);
    expect(error.message).toMatch(/Update the SDK/);
    expect(ls.map.get(LS_KEY)).toBe(raw);

    await store.delete(KEY);
    await store.put(KEY, { intrinsics: intrinsics() });
    expect(await store.get(KEY)).toEqual({ intrinsics: intrinsics() });
  });

  it('lists only valid profiles, warning about the rest', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const good = cameraKey({ deviceId: 'good', width: 1280, height: 720 });
    ls.map.set(`truesize-tryon:profile:${good}`, JSON.stringify({ schema: SCHEMA_MARKER, version: 1, profile: { faceScale: FACE } }));
    ls.map.set('truesize-tryon:profile:bad', 'garbage');
    ls.map.set('truesize-tryon:profile:newer', JSON.stringify({ schema: SCHEMA_MARKER, version: 99 }));
    const { warnings, onWarning } = collector();
    const store = createProfileStore({ backend: 'localstorage', onWarning });
    expect(await store.list()).toEqual([{ key: good, profile: { faceScale: FACE } }]);
    expect(warnings.map((w) => w.code).sort()).toEqual(['corrupt-entry', 'newer-entry']);
  });

  it('warns through console.warn by default, and survives a throwing onWarning', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set(LS_KEY, 'garbage');
    const warn = jest.spyOn(console, 'warn').mockImplementation(() => undefined);
    expect(await createProfileStore({ backend: 'localstorage' }).get(KEY)).toBeNull();
    expect(warn).toHaveBeenCalledTimes(1);
    expect(String(warn.mock.calls[0]![0])).toMatch(/^\[truesize-tryon\] Ignored the calibration profile/);

    const throwing = createProfileStore({
      backend: 'localstorage',
      onWarning: () => {
        throw new Error('handler bug');
      },
    });
    expect(await throwing.get(KEY)).toBeNull();
  });
});

describe('schema versions and migration', () => {
  /** The pre-release prototype's flat layout (v0): no version field, k1/k2, epoch-millisecond times. */
  const legacyV0 = {
    schema: 'truesize-tryon/calibration-profile',
    fx: 1012.5,
    fy: 1010,
    cx: 641,
    cy: 359.5,
    width: 1280,
    height: 720,
    k1: 0.04,
    k2: -0.02,
    rms: 0.61,
    fxStd: 4.2,
    method: 'planar',
    calibratedAt: Date.UTC(2025, 10, 3, 9, 30, 0),
    irisDiameterMm: 11.7,
    scaleSource: 'iris',
    measuredAt: Date.UTC(2025, 10, 3, 9, 31, 0),
  };

  const migrated: CalibrationProfile = {
    intrinsics: {
      fx: 1012.5,
      fy: 1010,
      cx: 641,
      cy: 359.5,
      width: 1280,
      height: 720,
      distortion: [0.04, -0.02],
      rms: 0.61,
      fxStd: 4.2,
      method: 'planar',
      calibratedAt: '2025-11-03T09:30:00.000Z',
    },
    faceScale: { irisDiameterMm: 11.7, source: 'iris', measuredAt: '2025-11-03T09:31:00.000Z' },
  };

  it('has a migration from every older version up to the current one', () => {
    for (let v = 0; v < SCHEMA_VERSION; v++) expect(typeof MIGRATIONS[v]).toBe('function');
    expect(MIGRATIONS[SCHEMA_VERSION]).toBeUndefined();
  });

  it('migrates a hand-written v0 entry (also with an explicit version 0)', () => {
    expect(decodeEntry(JSON.stringify(legacyV0))).toEqual({ kind: 'ok', profile: migrated, version: 0 });
    expect(decodeEntry({ ...legacyV0, version: 0 })).toEqual({ kind: 'ok', profile: migrated, version: 0 });
    const scaleOnly = { schema: SCHEMA_MARKER, pupillaryDistanceMm: 62, scaleSource: 'card', measuredAt: 0 };
    expect(decodeEntry(scaleOnly)).toEqual({
      kind: 'ok',
      version: 0,
      profile: { faceScale: { pupillaryDistanceMm: 62, source: 'card', measuredAt: '1970-01-01T00:00:00.000Z' } },
    });
  });

  // Schema v2: hand views for refinement and the flow's stop status, optional.
  const handViews = {
    width: 1280,
    height: 720,
    views: [0, 1].map((k) => ({
      landmarks: Array.from({ length: 42 }, (_, i) => 100 + i + k),
      world: Array.from({ length: 63 }, (_, i) => (i - 30) / 1000),
    })),
  };

  it('reads a v1 record as the current version (the new parts are optional)', () => {
    const v1 = { schema: SCHEMA_MARKER, version: 1, profile: { intrinsics: intrinsics(), faceScale: FACE } };
    expect(SCHEMA_VERSION).toBe(4);
    expect(decodeEntry(JSON.stringify(v1))).toEqual({ kind: 'ok', version: 1, profile: { intrinsics: intrinsics(), faceScale: FACE } });
  });

  it('keeps valid hand views and the stop status through a round trip', async () => {
    installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    const profile: CalibrationProfile = { intrinsics: { ...intrinsics(), status: 'plateau' }, handViews };
    await store.put(KEY, profile);
    expect(await store.get(KEY)).toEqual(profile);
  });

  it('drops corrupt hand views (and an unknown status) but keeps the rest of the profile', () => {
    const bad = [
      { ...handViews, width: 0 },
      { ...handViews, views: [] },
      { ...handViews, views: [{ landmarks: [1, 2], world: handViews.views[0]!.world }] },
      { ...handViews, views: [{ ...handViews.views[0]!, world: [...handViews.views[0]!.world.slice(1), Number.NaN] }] },
      { ...handViews, views: Array.from({ length: 121 }, () => handViews.views[0]) },
      'views',
    ];
    for (const hv of bad) {
      const r = decodeEntry({ schema: SCHEMA_MARKER, version: 2, profile: { intrinsics: { ...intrinsics(), status: 'maybe' }, faceScale: FACE, handViews: hv } });
      expect(r).toEqual({ kind: 'ok', version: 2, profile: { intrinsics: intrinsics(), faceScale: FACE } });
    }
  });

  it('treats a v0 entry that migrates to invalid data as corrupt', () => {
    expect(decodeEntry({ ...legacyV0, fx: -3 }).kind).toBe('corrupt');
    expect(decodeEntry({ ...legacyV0, calibratedAt: 'soon' }).kind).toBe('corrupt');
    expect(decodeEntry({ schema: SCHEMA_MARKER }).kind).toBe('corrupt');
  });

  it('reads a v0 entry through the store without rewriting it; the next put writes v1', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const raw = JSON.stringify(legacyV0);
    ls.map.set(LS_KEY, raw);
    const store = createProfileStore({ backend: 'localstorage' });
    expect(await store.get(KEY)).toEqual(migrated);
    expect(ls.map.get(LS_KEY)).toBe(raw);
    const updated = { ...migrated, faceScale: FACE };
    await store.put(KEY, updated);
    expect(JSON.parse(ls.map.get(LS_KEY)!)).toEqual({ schema: SCHEMA_MARKER, version: SCHEMA_VERSION, profile: updated });
  });

  it('classifies newer, foreign and malformed versions', () => {
    expect(decodeEntry({ schema: SCHEMA_MARKER, version: SCHEMA_VERSION + 1 })).toEqual({ kind: 'newer', version: SCHEMA_VERSION + 1 });
    expect(decodeEntry({ version: 1, profile: {} })).toEqual({ kind: 'foreign' });
    expect(decodeEntry({ schema: SCHEMA_MARKER, version: -1 }).kind).toBe('corrupt');
    expect(decodeEntry({ schema: SCHEMA_MARKER, version: '1' }).kind).toBe('corrupt');
    expect(decodeEntry({ schema: SCHEMA_MARKER, version: 1, profile: { faceScale: FACE } })).toEqual({
      kind: 'ok',
      version: 1,
      profile: { faceScale: FACE },
    });
  });

  it('validateProfile returns a path in its error', () => {
    expect(validateProfile({ intrinsics: { ...intrinsics(), fy: 0 } })).toEqual({
      ok: false,
      error: 'profile.intrinsics.fy must be a finite number > 0',
    });
  });
});

describe('privacy', () => {
  it('the storage sources contain no network code', () => {
    const dir = join(dirname(fileURLToPath(import.meta.url)), '../../src/storage');
    for (const file of readdirSync(dir).filter((f) => f.endsWith('.ts'))) {
      const text = readFileSync(join(dir, file), 'utf8');
      expect({ file, hit: /\b(fetch|XMLHttpRequest|sendBeacon|WebSocket|EventSource|RTCPeerConnection)\b/.exec(text)?.[0] ?? null }).toEqual({
        file,
        hit: null,
      });
    }
  });
});

// ---------------------------------------------------------------------------------------------------------
// Schema v3: the shopper's tape measurements, under their own key

describe('shopper measurements', () => {
  afterEach(() => {
    delete (globalThis as { localStorage?: unknown }).localStorage;
  });

  it('merges a change into what is stored, removes a measure given as null, and survives a new store', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    expect(await store.getMeasurements()).toBeNull();
    const first = await store.setMeasurements({ headCircumferenceMm: 572 });
    expect(first).toMatchObject({ headCircumferenceMm: 572 });
    expect(Number.isFinite(Date.parse(first!.updatedAt))).toBe(true);
    await store.setMeasurements({ wristCircumferenceMm: 168.5 });
    const reread = await createProfileStore({ backend: 'localstorage' }).getMeasurements();
    expect(reread).toMatchObject({ headCircumferenceMm: 572, wristCircumferenceMm: 168.5 });
    const raw = JSON.parse(ls.map.get(`truesize-tryon:profile:${SHOPPER_KEY}`)!);
    expect(raw).toMatchObject({ schema: SCHEMA_MARKER, version: 4, profile: { measurements: { headCircumferenceMm: 572, wristCircumferenceMm: 168.5 } } });
    expect(await store.setMeasurements({ headCircumferenceMm: null })).toMatchObject({ wristCircumferenceMm: 168.5 });
    expect((await store.getMeasurements())!.headCircumferenceMm).toBeUndefined();
    expect(await store.setMeasurements({ wristCircumferenceMm: null })).toBeNull();
    expect(ls.map.has(`truesize-tryon:profile:${SHOPPER_KEY}`)).toBe(false);
  });

  it('rejects out-of-range values with invalid-argument and writes nothing', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    await store.setMeasurements({ headCircumferenceMm: 560 });
    const before = ls.map.get(`truesize-tryon:profile:${SHOPPER_KEY}`);
    for (const bad of [{ headCircumferenceMm: 44.9 * 10 }, { headCircumferenceMm: 701 }, { wristCircumferenceMm: 99 }, { wristCircumferenceMm: Number.NaN }, { headCircumferenceMm: '57' as unknown as number }]) {
      const err = await store.setMeasurements(bad).catch((e: unknown) => e);
      expect(err).toBeInstanceOf(TryOnError);
      expect((err as TryOnError).code).toBe('invalid-argument');
      expect((err as TryOnError).message).toMatch(/millimetres in \d+\.\.\d+/);
    }
    expect(ls.map.get(`truesize-tryon:profile:${SHOPPER_KEY}`)).toBe(before);
  });

  it('keeps measurements apart from camera profiles: list() leaves them out, put() refuses to mix them', async () => {
    installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    await store.put(KEY, { intrinsics: intrinsics() });
    await store.setMeasurements({ headCircumferenceMm: 580 });
    expect((await store.list()).map((e) => e.key)).toEqual([KEY]);
    await expect(store.put(KEY, { intrinsics: intrinsics(), measurements: { headCircumferenceMm: 580, updatedAt: '2026-01-01T00:00:00Z' } })).rejects.toMatchObject({ code: 'invalid-argument' });
    await expect(store.put(SHOPPER_KEY, { intrinsics: intrinsics() })).rejects.toMatchObject({ code: 'invalid-argument' });
    await store.clear();
    expect(await store.getMeasurements()).toBeNull();
  });

  it('treats a stored measurement out of range as corrupt (warned, ignored) and lets a new value replace it', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set(`truesize-tryon:profile:${SHOPPER_KEY}`, JSON.stringify({ schema: SCHEMA_MARKER, version: 3, profile: { measurements: { headCircumferenceMm: 9000, updatedAt: '2026-01-01T00:00:00Z' } } }));
    const warnings: StorageWarning[] = [];
    const store = createProfileStore({ backend: 'localstorage', onWarning: (w) => warnings.push(w) });
    expect(await store.getMeasurements()).toBeNull();
    expect(warnings.map((w) => w.code)).toEqual(['corrupt-entry']);
    expect(await store.setMeasurements({ headCircumferenceMm: 575 })).toMatchObject({ headCircumferenceMm: 575 });
    expect(warnings.map((w) => w.code)).toEqual(['corrupt-entry', 'corrupt-entry', 'corrupt-replaced']);
  });

  it('an older (v2) record is read as before, and a v2 SDK would see a v3 record as newer', () => {
    const v2 = { schema: SCHEMA_MARKER, version: 2, profile: { faceScale: FACE } };
    expect(decodeEntry(v2)).toEqual({ kind: 'ok', version: 2, profile: { faceScale: FACE } });
    expect(validateProfile({ measurements: { updatedAt: '2026-01-01T00:00:00Z' } })).toEqual({ ok: false, error: 'profile.measurements needs headCircumferenceMm or wristCircumferenceMm' });
  });
});

// ---------------------------------------------------------------------------------------------------------
// Schema v4: the shopper's card-measured hand size, beside the tape measurements

describe('shopper hand scale', () => {
  afterEach(() => {
    delete (globalThis as { localStorage?: unknown }).localStorage;
  });
  const SHOPPER_LS = `truesize-tryon:profile:${SHOPPER_KEY}`;

  it('stores, reads back from a new store, and removes the hand scale, keeping the tape measurements either way', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    expect(await store.getHandScale()).toBeNull();
    await store.setMeasurements({ wristCircumferenceMm: 165 });
    const set = await store.setHandScale({ factor: 1.07, expectedError: 0.021 });
    expect(set).toMatchObject({ factor: 1.07, expectedError: 0.021, source: 'card' });
    expect(Number.isFinite(Date.parse(set!.measuredAt))).toBe(true);
    const again = createProfileStore({ backend: 'localstorage' });
    expect(await again.getHandScale()).toEqual(set);
    expect(await again.getMeasurements()).toMatchObject({ wristCircumferenceMm: 165 });
    expect(JSON.parse(ls.map.get(SHOPPER_LS)!)).toMatchObject({ version: 4, profile: { handScale: { factor: 1.07 }, measurements: { wristCircumferenceMm: 165 } } });
    // Changing the measurements keeps the hand scale, and clearing them leaves it alone.
    await store.setMeasurements({ headCircumferenceMm: 570 });
    expect((await store.getHandScale())!.factor).toBe(1.07);
    await store.setMeasurements({ headCircumferenceMm: null, wristCircumferenceMm: null });
    expect(await store.getMeasurements()).toBeNull();
    expect((await store.getHandScale())!.factor).toBe(1.07);
    expect((await store.list()).length).toBe(0);
    expect(await store.setHandScale(null)).toBeNull();
    expect(ls.map.has(SHOPPER_LS)).toBe(false);
  });

  it('rejects a factor or an error out of range with invalid-argument and writes nothing', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    await store.setHandScale({ factor: 0.95, expectedError: 0.02 });
    const before = ls.map.get(SHOPPER_LS);
    for (const bad of [{ factor: 0.5, expectedError: 0.02 }, { factor: 1.6, expectedError: 0.02 }, { factor: Number.NaN, expectedError: 0.02 }, { factor: 1, expectedError: 0.5 }, { factor: 1, expectedError: -0.1 }]) {
      await expect(store.setHandScale(bad)).rejects.toMatchObject({ code: 'invalid-argument' });
    }
    expect(ls.map.get(SHOPPER_LS)).toBe(before);
    await expect(store.put(KEY, { intrinsics: intrinsics(), handScale: { factor: 1, expectedError: 0.02, source: 'card', measuredAt: '2026-01-01T00:00:00Z' } })).rejects.toMatchObject({ code: 'invalid-argument' });
  });

  it('keeps the average palm a hand scale is relative to (worldPalmMm), and rejects one out of range', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    const store = createProfileStore({ backend: 'localstorage' });
    const set = await store.setHandScale({ factor: 0.97, expectedError: 0.02, worldPalmMm: 430 });
    expect(set).toMatchObject({ factor: 0.97, worldPalmMm: 430 });
    expect(await createProfileStore({ backend: 'localstorage' }).getHandScale()).toEqual(set);
    const before = ls.map.get(SHOPPER_LS);
    for (const worldPalmMm of [0, 100, 900, Number.NaN]) {
      await expect(store.setHandScale({ factor: 1, expectedError: 0.02, worldPalmMm })).rejects.toMatchObject({ code: 'invalid-argument' });
    }
    expect(ls.map.get(SHOPPER_LS)).toBe(before);
    // A stored one out of range is corrupt, with its path; one without it (stored before) is valid.
    expect(validateProfile({ handScale: { factor: 1, expectedError: 0.02, source: 'card', measuredAt: '2026-01-01T00:00:00Z', worldPalmMm: 50 } })).toEqual({ ok: false, error: 'profile.handScale.worldPalmMm must be a number of mm in 200..800 when present' });
    expect(validateProfile({ handScale: { factor: 1, expectedError: 0.02, source: 'card', measuredAt: '2026-01-01T00:00:00Z' } })).toMatchObject({ ok: true });
  });

  it('a corrupt stored hand scale makes the shopper record unusable (warned), and a new value replaces it', async () => {
    const ls = installLocalStorage(new FakeLocalStorage());
    ls.map.set(SHOPPER_LS, JSON.stringify({ schema: SCHEMA_MARKER, version: 4, profile: { handScale: { factor: 7, expectedError: 0.02, source: 'card', measuredAt: '2026-01-01T00:00:00Z' } } }));
    const warnings: StorageWarning[] = [];
    const store = createProfileStore({ backend: 'localstorage', onWarning: (w) => warnings.push(w) });
    expect(await store.getHandScale()).toBeNull();
    expect(warnings.map((w) => w.code)).toEqual(['corrupt-entry']);
    expect(validateProfile({ handScale: { factor: 7, expectedError: 0.02, source: 'card', measuredAt: '2026-01-01T00:00:00Z' } })).toEqual({ ok: false, error: 'profile.handScale.factor must be a number in 0.6..1.45' });
    expect(await store.setHandScale({ factor: 1.02, expectedError: 0.02 })).toMatchObject({ factor: 1.02 });
  });

  it('a v3 shopper record reads as before; a v3 SDK sees a v4 record as newer', () => {
    const v3 = { schema: SCHEMA_MARKER, version: 3, profile: { measurements: { headCircumferenceMm: 570, updatedAt: '2026-01-01T00:00:00Z' } } };
    expect(decodeEntry(v3)).toEqual({ kind: 'ok', version: 3, profile: v3.profile });
    expect(MIGRATIONS[3]!({ ...v3 })).toMatchObject({ version: 4 });
  });
});
