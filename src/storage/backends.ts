/**
 * Raw storage backends behind one interface. They move opaque records; validation and migration live in
 * schema.ts. Globals (`indexedDB`, `localStorage`, `setTimeout`) are read only inside functions, through
 * `globalThis`, so importing this module during server-side rendering touches nothing.
 */
import type { StorageBackendName } from './types.js';

export interface RawBackend {
  readonly name: StorageBackendName;
  /** The raw stored value, or undefined when there is none. */
  read(key: string): Promise<unknown>;
  /**
   * Reads the current raw value, passes it to `check` (undefined when absent) and stores `record` unless
   * `check` throws, in which case nothing is written and the promise rejects with what `check` threw.
   * On any failure the previous value is kept.
   */
  write(key: string, record: object, check: (existing: unknown) => void): Promise<void>;
  remove(key: string): Promise<void>;
  /** Every [key, raw value] pair in the namespace. */
  entries(): Promise<Array<[string, unknown]>>;
  /** Removes every entry in the namespace. */
  clear(): Promise<void>;
}

/** Process-local storage; lasts as long as the store object. Keeps JSON text so callers share no objects. */
export function createMemoryBackend(): RawBackend {
  const map = new Map<string, string>();
  return {
    name: 'memory',
    read: async (key) => map.get(key),
    write: async (key, record, check) => {
      check(map.get(key));
      map.set(key, JSON.stringify(record));
    },
    remove: async (key) => {
      map.delete(key);
    },
    entries: async () => [...map.entries()],
    clear: async () => {
      map.clear();
    },
  };
}

/** The subset of the Web Storage API the backend uses (a test can pass a fake object). */
export interface WebStorageLike {
  readonly length: number;
  key(index: number): string | null;
  getItem(key: string): string | null;
  setItem(key: string, value: string): void;
  removeItem(key: string): void;
}

/**
 * Opens localStorage for `namespace`: keys `<namespace>:profile:<profile key>`, values JSON text. Rejects
 * when localStorage is missing, access throws (SecurityError when site storage is blocked) or a probe write
 * fails (a zero quota in some private modes).
 */
export async function openLocalStorageBackend(namespace: string): Promise<RawBackend> {
  const storage = (globalThis as { localStorage?: WebStorageLike | null }).localStorage;
  if (storage === undefined || storage === null) throw new Error('localStorage is not available here');
  const probeKey = `${namespace}:probe`;
  storage.setItem(probeKey, '1');
  storage.removeItem(probeKey);
  const prefix = `${namespace}:profile:`;
  const ownKeys = (): string[] => {
    const keys: string[] = [];
    for (let i = 0; i < storage.length; i++) {
      const k = storage.key(i);
      if (k !== null && k.startsWith(prefix)) keys.push(k);
    }
    return keys;
  };
  return {
    name: 'localstorage',
    read: async (key) => storage.getItem(prefix + key) ?? undefined,
    write: async (key, record, check) => {
      check(storage.getItem(prefix + key) ?? undefined);
      const text = JSON.stringify(record);
      // setItem either stores the whole value or throws (QuotaExceededError) leaving the old value in place.
      storage.setItem(prefix + key, text);
    },
    remove: async (key) => {
      storage.removeItem(prefix + key);
    },
    entries: async () =>
      ownKeys().flatMap((k): Array<[string, unknown]> => {
        const v = storage.getItem(k);
        return v === null ? [] : [[k.slice(prefix.length), v]];
      }),
    clear: async () => {
      for (const k of ownKeys()) storage.removeItem(k);
    },
  };
}

const OBJECT_STORE = 'profiles';
const OPEN_TIMEOUT_MS = 5000;

/**
 * Opens the IndexedDB database named `namespace` (object store `profiles`, out-of-line string keys, records
 * as structured-cloned objects). It opens the database at whatever version exists, so a newer SDK may add
 * stores without locking this one out, and closes on `versionchange` so it never blocks such an upgrade;
 * the next operation reopens. Rejects when IndexedDB is missing, blocked, or does not answer in 5 s.
 */
export async function openIndexedDbBackend(namespace: string): Promise<RawBackend> {
  let db: IDBDatabase | null = await openDatabase(namespace);
  db.onversionchange = () => closeDb();
  function closeDb(): void {
    db?.close();
    db = null;
  }
  async function connection(): Promise<IDBDatabase> {
    if (db === null) {
      db = await openDatabase(namespace);
      db.onversionchange = () => closeDb();
    }
    return db;
  }
  /** Starts a transaction, reopening once when the connection was closed under us. */
  async function transaction(mode: IDBTransactionMode): Promise<IDBTransaction> {
    try {
      return (await connection()).transaction(OBJECT_STORE, mode);
    } catch (error) {
      if ((error as { name?: unknown } | null)?.name !== 'InvalidStateError') throw error;
      db = null;
      return (await connection()).transaction(OBJECT_STORE, mode);
    }
  }
  /** Runs `body` in one transaction; `abort(reason)` rolls it back and rejects with `reason`. */
  function run<T>(
    mode: IDBTransactionMode,
    body: (store: IDBObjectStore, abort: (reason: unknown) => void) => () => T,
  ): Promise<T> {
    return transaction(mode).then(
      (tx) =>
        new Promise<T>((resolve, reject) => {
          let result: () => T = () => undefined as T;
          let reason: unknown;
          const abort = (r: unknown): void => {
            reason = r;
            try {
              tx.abort();
            } catch {
              // Already finished; onabort or oncomplete has settled the promise.
            }
          };
          tx.oncomplete = () => resolve(result());
          tx.onabort = () => reject(reason ?? tx.error ?? new Error('IndexedDB transaction aborted'));
          try {
            result = body(tx.objectStore(OBJECT_STORE), abort);
          } catch (error) {
            abort(error);
          }
        }),
    );
  }
  return {
    name: 'indexeddb',
    read: (key) =>
      run('readonly', (store) => {
        const req = store.get(key);
        return () => req.result as unknown;
      }),
    write: (key, record, check) =>
      run('readwrite', (store, abort) => {
        const req = store.get(key);
        req.onsuccess = () => {
          try {
            check(req.result);
            store.put(record, key);
          } catch (error) {
            // Aborting rolls the whole transaction back: the stored value stays as it was.
            abort(error);
          }
        };
        return () => undefined;
      }),
    remove: (key) =>
      run('readwrite', (store) => {
        store.delete(key);
        return () => undefined;
      }),
    entries: () =>
      run('readonly', (store) => {
        const out: Array<[string, unknown]> = [];
        const req = store.openCursor();
        req.onsuccess = () => {
          const cursor = req.result;
          if (cursor === null) return;
          if (typeof cursor.key === 'string') out.push([cursor.key, cursor.value]);
          cursor.continue();
        };
        return () => out;
      }),
    clear: () =>
      run('readwrite', (store) => {
        store.clear();
        return () => undefined;
      }),
  };
}

function openDatabase(name: string): Promise<IDBDatabase> {
  return new Promise<IDBDatabase>((resolve, reject) => {
    const factory = (globalThis as { indexedDB?: IDBFactory | null }).indexedDB;
    if (factory === undefined || factory === null) {
      reject(new Error('IndexedDB is not available here'));
      return;
    }
    const req = factory.open(name);
    let settled = false;
    const timers = globalThis as { setTimeout?: typeof setTimeout; clearTimeout?: typeof clearTimeout };
    const timer = timers.setTimeout?.(() => {
      if (settled) return;
      settled = true;
      reject(new Error(`IndexedDB did not open within ${OPEN_TIMEOUT_MS} ms`));
    }, OPEN_TIMEOUT_MS);
    const finish = (error: unknown, db?: IDBDatabase): void => {
      if (timer !== undefined) timers.clearTimeout?.(timer);
      if (settled) {
        db?.close();
        return;
      }
      settled = true;
      if (db !== undefined) resolve(db);
      else reject(error);
    };
    req.onupgradeneeded = () => {
      const db = req.result;
      if (!db.objectStoreNames.contains(OBJECT_STORE)) db.createObjectStore(OBJECT_STORE);
    };
    req.onsuccess = () => {
      const db = req.result;
      if (!db.objectStoreNames.contains(OBJECT_STORE)) {
        db.close();
        finish(new Error(`the IndexedDB database "${name}" exists but has no "${OBJECT_STORE}" store (not ours?)`));
        return;
      }
      finish(null, db);
    };
    req.onerror = () => finish(req.error ?? new Error('IndexedDB open failed'));
    req.onblocked = () => finish(new Error('IndexedDB open is blocked by another tab'));
  });
}
