/**
 * Keeps the tracking worker on the device: only its own model and wasm files may be fetched. tasks-vision
 * 1.2.3 also POSTs usage statistics (task, running mode, OS, inference times) to a Google logging host
 * every minute and on close, with no option to turn that off; no image or landmark is in it, but the SDK
 * promises that nothing leaves the device except asset downloads. Every other request is refused locally,
 * as a network failure, which tasks-vision's logger answers by stopping for good.
 */

/** Decides per URL; `allow` gets an absolute URL. */
export interface NetworkGuardOptions {
  allow(url: string): boolean;
  /** Told about each refused request (method and URL), e.g. to count them. */
  onBlocked?(method: string, url: string): void;
}

interface GuardedScope {
  fetch?: typeof fetch;
  XMLHttpRequest?: { prototype: { open(method: string, url: string | URL, ...rest: unknown[]): void } };
  location?: { href: string };
}

const GUARDED = Symbol.for('truesize-tryon.network-guard');

/** An allow-list for `urls` (exact files) and `prefixes` (folders), resolved against `base`. */
export function assetAllowList(urls: readonly (string | undefined)[], prefixes: readonly string[], base: string): (url: string) => boolean {
  const abs = (u: string) => new URL(u, base).href;
  const files = new Set(urls.filter((u): u is string => !!u).map(abs));
  const folders = prefixes.map((p) => abs(p.endsWith('/') ? p : `${p}/`));
  return (url) => url.startsWith('blob:') || url.startsWith('data:') || files.has(url) || folders.some((f) => url.startsWith(f));
}

/**
 * Wraps `scope.fetch` (and XMLHttpRequest's open, for libraries that use it) so that a request whose URL
 * `allow` refuses fails before anything is sent. Returns a function that removes the guard. Installing
 * twice replaces the first guard's rule.
 */
export function installNetworkGuard(options: NetworkGuardOptions, scope: GuardedScope = globalThis as unknown as GuardedScope): () => void {
  const state = (scope as Record<symbol, unknown>)[GUARDED] as { options: NetworkGuardOptions; remove: () => void } | undefined;
  if (state) {
    state.options = options;
    return state.remove;
  }
  const base = scope.location?.href ?? 'http://localhost/';
  const current = { options, remove: () => {} };
  const refuse = (method: string, url: string): boolean => {
    if (current.options.allow(url)) return false;
    current.options.onBlocked?.(method, url);
    return true;
  };
  const originalFetch = scope.fetch;
  if (originalFetch) {
    scope.fetch = function guardedFetch(input: RequestInfo | URL, init?: RequestInit): Promise<Response> {
      const url = typeof input === 'string' || input instanceof URL ? new URL(String(input), base).href : input.url;
      const method = (init?.method ?? (typeof input === 'object' && 'method' in input ? input.method : 'GET')).toUpperCase();
      if (refuse(method, url)) return Promise.reject(new TypeError(`TrueSize Try-On: ${method} ${url} refused (only the try-on's own assets are fetched)`));
      return originalFetch.call(scope, input, init);
    } as typeof fetch;
  }
  const proto = scope.XMLHttpRequest?.prototype;
  const originalOpen = proto?.open;
  if (proto && originalOpen) {
    proto.open = function guardedOpen(this: unknown, method: string, url: string | URL, ...rest: unknown[]) {
      const href = new URL(String(url), base).href;
      if (refuse(String(method).toUpperCase(), href)) throw new TypeError(`TrueSize Try-On: ${method} ${href} refused (only the try-on's own assets are fetched)`);
      return originalOpen.call(this, method, url, ...rest);
    };
  }
  current.remove = () => {
    if (originalFetch) scope.fetch = originalFetch;
    if (proto && originalOpen) proto.open = originalOpen;
    delete (scope as Record<symbol, unknown>)[GUARDED];
  };
  (scope as Record<symbol, unknown>)[GUARDED] = current;
  return current.remove;
}
