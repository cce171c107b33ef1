// Tiny assertion helpers for browser tests (no chai dependency). Each throws an Error with a clear message.

export class AssertionError extends Error {
  constructor(message) {
    super(message);
    this.name = 'AssertionError';
  }
}

const show = (v) => {
  try {
    return typeof v === 'string' ? JSON.stringify(v) : JSON.stringify(v) ?? String(v);
  } catch {
    return String(v);
  }
};

/** Throws unless `cond` is truthy. */
export function assert(cond, message = 'assertion failed') {
  if (!cond) throw new AssertionError(message);
}

/** Strict equality (Object.is). */
export function assertEqual(actual, expected, message = '') {
  if (!Object.is(actual, expected)) {
    throw new AssertionError(`${message ? message + ': ' : ''}expected ${show(expected)}, got ${show(actual)}`);
  }
}

/** Structural equality through JSON (plain data only). */
export function assertDeepEqual(actual, expected, message = '') {
  if (show(actual) !== show(expected)) {
    throw new AssertionError(`${message ? message + ': ' : ''}expected ${show(expected)}, got ${show(actual)}`);
  }
}

/** |actual - expected| <= tol. */
export function assertClose(actual, expected, tol, message = '') {
  if (!(Math.abs(actual - expected) <= tol)) {
    throw new AssertionError(`${message ? message + ': ' : ''}expected ${expected} +/- ${tol}, got ${actual}`);
  }
}

/** lo <= actual <= hi. */
export function assertBetween(actual, lo, hi, message = '') {
  if (!(actual >= lo && actual <= hi)) {
    throw new AssertionError(`${message ? message + ': ' : ''}expected within [${lo}, ${hi}], got ${actual}`);
  }
}

/** Awaits `fn()` and checks that it rejects; returns the error. `match` tests its message or `code`. */
export async function assertRejects(fn, match, message = '') {
  let err;
  try {
    await fn();
  } catch (e) {
    err = e;
  }
  if (!err) throw new AssertionError(`${message ? message + ': ' : ''}expected a rejection`);
  if (match instanceof RegExp && !match.test(String(err?.message)) && !match.test(String(err?.code))) {
    throw new AssertionError(`${message ? message + ': ' : ''}rejected with ${String(err?.message)}, expected ${match}`);
  }
  return err;
}
