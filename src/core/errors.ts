/**
 * Every failure the SDK reports is a `TryOnError` with a stable `code`. Codes are part of the public API:
 * pages branch on them, so never rename one. The message says what to do; `cause` keeps the original error.
 */
export type TryOnErrorCode =
  /** A product spec failed validation; `path` names the offending JSON path. */
  | 'invalid-spec'
  /** The shopper or the browser refused camera access. */
  | 'camera-denied'
  /** No camera exists, or it is in use by another application. */
  | 'camera-unavailable'
  /** A model, wasm file, mesh or script could not be loaded; `url` names it. */
  | 'asset-load-failed'
  /** WebGL is unavailable or the context was lost and could not be restored. */
  | 'webgl-unavailable'
  /** A size id that the mounted product does not list. */
  | 'unknown-size'
  /** `setSize()` or a similar call needs a mounted product. */
  | 'not-mounted'
  /** The operation was superseded or cancelled (a newer `mount()`, `unmount()`, a cancelled calibration). */
  | 'aborted'
  /** Calibration data cannot determine the intrinsics (too few views, too little tilt). */
  | 'calibration-degenerate'
  /** Calibration ran out of time before the focal length's uncertainty fell below the target. */
  | 'calibration-timeout'
  /** Stored calibration could not be read or written; the previous profile is kept. */
  | 'storage-failed'
  /** The scale reference (a card) could not be measured. */
  | 'scale-failed'
  /** Tracking failed at run time (the worker crashed). */
  | 'tracking-failed'
  /** Any other input that is invalid for the call that received it. */
  | 'invalid-argument';

export interface TryOnErrorOptions {
  cause?: unknown;
  /** JSON path of the invalid value, for `invalid-spec` (for example `sizes[1].lensWidth`). */
  path?: string;
  /** The URL that failed, for `asset-load-failed`. */
  url?: string;
}

export class TryOnError extends Error {
  readonly code: TryOnErrorCode;
  readonly path: string | undefined;
  readonly url: string | undefined;

  constructor(code: TryOnErrorCode, message: string, options: TryOnErrorOptions = {}) {
    super(message, options.cause === undefined ? undefined : { cause: options.cause });
    this.name = 'TryOnError';
    this.code = code;
    this.path = options.path;
    this.url = options.url;
  }

  /** Plain data for an event detail or a log line. */
  toJSON(): { code: TryOnErrorCode; message: string; path?: string; url?: string } {
    const out: { code: TryOnErrorCode; message: string; path?: string; url?: string } = {
      code: this.code,
      message: this.message,
    };
    if (this.path !== undefined) out.path = this.path;
    if (this.url !== undefined) out.url = this.url;
    return out;
  }
}

export function isTryOnError(value: unknown): value is TryOnError {
  return value instanceof TryOnError;
}

/** Wraps anything thrown into a TryOnError, keeping a TryOnError as it is. */
export function toTryOnError(value: unknown, fallback: TryOnErrorCode, message: string): TryOnError {
  if (value instanceof TryOnError) return value;
  if (value instanceof DOMException && value.name === 'AbortError') {
    return new TryOnError('aborted', message, { cause: value });
  }
  const detail = value instanceof Error ? value.message : String(value);
  return new TryOnError(fallback, `${message} (${detail})`, { cause: value });
}
