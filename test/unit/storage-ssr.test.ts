import { afterAll, describe, expect, it } from '@jest/globals';

/**
 * The storage module is imported during server-side rendering: neither importing it nor creating a store may
 * read `window`, `localStorage` or `indexedDB`. Traps on those globals count every read.
 */
const reads: string[] = [];
const names = ['window', 'localStorage', 'indexedDB'] as const;
for (const name of names) {
  Object.defineProperty(globalThis, name, {
    configurable: true,
    get: () => {
      reads.push(name);
      return undefined;
    },
  });
}

afterAll(() => {
  for (const name of names) delete (globalThis as Record<string, unknown>)[name];
});

describe('storage in server-side rendering', () => {
  it('touches no browser global at import or construction', async () => {
    const mod = await import('../../src/storage/index.js');
    expect(typeof mod.createProfileStore).toBe('function');
    mod.createProfileStore();
    mod.createProfileStore({ backend: 'indexeddb' });
    mod.cameraKey({ deviceId: 'x', width: 1, height: 1 });
    expect(reads).toEqual([]);
  });

  it('works in memory once used, and never reads window', async () => {
    const { createProfileStore } = await import('../../src/storage/index.js');
    const store = createProfileStore({ onWarning: () => undefined });
    expect(await store.ready()).toBe('memory');
    expect(reads).not.toContain('window');
  });
});
