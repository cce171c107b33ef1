/** Keys per camera and the bridge from a stored calibration to the math layer's intrinsics. Pure. */
import { TryOnError } from '../core/errors.js';
import type { Intrinsics } from '../math/types.js';
import type { CameraIdentity, StoredIntrinsics } from './types.js';

/**
 * Device ids that name a role rather than a camera (Chrome's aliases follow whichever device is the
 * default), so they do not identify the camera a calibration belongs to.
 */
const UNSTABLE_DEVICE_IDS = new Set(['', 'default', 'communications']);

/**
 * The store key for one camera at one resolution: `device:<id>@<width>x<height>`, or
 * `label:<label>@<width>x<height>` when the device id is empty or an alias (`default`, `communications`)
 * or `preferLabel` is set. Id and label are URI-encoded; the label is trimmed with runs of white space
 * collapsed. Portrait and landscape are different keys (their intrinsics differ).
 *
 * Throws `TryOnError('invalid-argument')` when the resolution is not a pair of positive integers, or when
 * neither a usable device id nor a label is given (browsers expose both only after camera permission).
 */
export function cameraKey(camera: CameraIdentity): string {
  if (typeof camera !== 'object' || camera === null) {
    throw new TryOnError('invalid-argument', 'cameraKey() needs an object { deviceId, label, width, height }.');
  }
  const { width, height } = camera;
  if (!isPositiveInteger(width) || !isPositiveInteger(height)) {
    throw new TryOnError(
      'invalid-argument',
      `cameraKey() needs the frame size as positive integers (got ${String(width)} x ${String(height)}); ` +
        "pass the video track's getSettings().width and height.",
    );
  }
  const id = typeof camera.deviceId === 'string' ? camera.deviceId.trim() : '';
  const label = typeof camera.label === 'string' ? camera.label.trim().replace(/\s+/g, ' ') : '';
  const size = `@${width}x${height}`;
  const idUsable = !UNSTABLE_DEVICE_IDS.has(id);
  if (idUsable && !(camera.preferLabel === true && label !== '')) {
    return `device:${encodeURIComponent(id)}${size}`;
  }
  if (label !== '') return `label:${encodeURIComponent(label)}${size}`;
  throw new TryOnError(
    'invalid-argument',
    'cameraKey() needs a device id or a label to tell cameras apart; both are empty until the shopper grants ' +
      "camera access: call it with the track's getSettings().deviceId and the MediaDeviceInfo label after getUserMedia().",
  );
}

const KEY_PATTERN = /^(device|label):([^@]*)@(\d+)x(\d+)$/;

/** The resolution a {@link cameraKey} key encodes, or null for a key in another format. */
export function keyResolution(key: string): { width: number; height: number } | null {
  const m = KEY_PATTERN.exec(key);
  if (m === null) return null;
  return { width: Number(m[3]), height: Number(m[4]) };
}

/** The math layer's intrinsics for a stored calibration (k1, k2 from the distortion array, 0 when absent). */
export function toIntrinsics(stored: StoredIntrinsics): Intrinsics {
  return {
    fx: stored.fx,
    fy: stored.fy,
    cx: stored.cx,
    cy: stored.cy,
    width: stored.width,
    height: stored.height,
    k1: stored.distortion[0] ?? 0,
    k2: stored.distortion[1] ?? 0,
  };
}

function isPositiveInteger(v: unknown): v is number {
  return typeof v === 'number' && Number.isInteger(v) && v > 0;
}
