// Waiting for a viewer's events in browser tests.

/** Resolves with the first `name` event on `target` that satisfies `predicate`; rejects after `timeout` ms. */
export function waitForEvent(target, name, predicate = () => true, timeout = 60000) {
  return new Promise((resolve, reject) => {
    const timer = setTimeout(() => reject(new Error(`no ${name} within ${timeout} ms`)), timeout);
    target.addEventListener(name, function handler(e) {
      if (!predicate(e)) return;
      clearTimeout(timer);
      target.removeEventListener(name, handler);
      resolve(e);
    });
  });
}
