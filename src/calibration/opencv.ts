/**
 * Lazy opencv.js loader (13 MB: loaded only by the 'planar' method, never by the default 'bundle' path).
 *
 * - Node (no `window`/`document`): `await import('@opencvjs/web')`, then its `loadOpenCV()`.
 * - Browser: dynamically imports `url`, an ES module exporting `loadOpenCV` (a copy of
 *   node_modules/@opencvjs/web/lib/index.js served with opencv_js.js beside it).
 * The promise is cached per URL (and once for Node); a failed load is not cached, so a retry can succeed.
 */
import { TryOnError } from '../core/errors.js';

// eslint-disable-next-line @typescript-eslint/no-explicit-any
type OpenCV = any;

const cache = new Map<string, Promise<OpenCV>>();

function isBrowser(): boolean {
  const g = globalThis as { window?: unknown; document?: unknown };
  return typeof g.window !== 'undefined' || typeof g.document !== 'undefined';
}

export function loadOpenCV(url?: string): Promise<OpenCV> {
  const browser = isBrowser();
  const key = browser ? `url:${url ?? ''}` : 'node';
  const hit = cache.get(key);
  if (hit) return hit;
  const p = (async () => {
    let mod: { loadOpenCV?: () => Promise<OpenCV> };
    if (browser) {
      if (!url) {
        throw new TryOnError(
          'asset-load-failed',
          "opencv.js is needed for method 'planar': pass options.openCVUrl (an ES module exporting loadOpenCV, e.g. a served copy of @opencvjs/web/lib/index.js) or options.loadOpenCV.",
        );
      }
      const spec = url;
      mod = (await import(/* @vite-ignore */ spec)) as typeof mod;
    } else {
      const spec = '@opencvjs/web';
      mod = (await import(/* @vite-ignore */ spec)) as typeof mod;
    }
    if (typeof mod.loadOpenCV !== 'function') throw new Error('module does not export loadOpenCV');
    return await mod.loadOpenCV();
  })().catch((err: unknown) => {
    cache.delete(key);
    if (err instanceof TryOnError) throw err;
    const detail = err instanceof Error ? err.message : String(err);
    throw new TryOnError('asset-load-failed', `Could not load opencv.js (${detail}).`, {
      cause: err,
      ...(url ? { url } : {}),
    });
  });
  cache.set(key, p);
  return p;
}
