/**
 * Public types of the on-device calibration profile store. See docs/storage.md for the stored layout.
 * Nothing here is ever sent off the device.
 */
import type { Intrinsics } from '../math/types.js';

/** Which storage a store uses. `'auto'` (an option only) tries IndexedDB, then localStorage, then memory. */
export type StorageBackendName = 'indexeddb' | 'localstorage' | 'memory';

/** The `backend` option of {@link createProfileStore}. */
export type StorageBackendOption = 'auto' | StorageBackendName;

/** Where a face scale came from, best first: an ID-1 card, the iris, an anthropometric prior. */
export type FaceScaleSource = 'card' | 'iris' | 'prior';

/**
 * A camera calibration result as stored: the camera's {@link Intrinsics} (pixels of an image of `width` x
 * `height`, OpenCV convention: x right, y down, principal point measured from the top-left corner) as the
 * store validates them (fx, fy finite and > 0; cx in 0..width, cy in 0..height; width and height the
 * positive integer image size the calibration applies to), with OpenCV's whole `distortion` vector in place
 * of k1, k2, and the solve's diagnostics.
 */
export interface StoredIntrinsics extends Omit<Intrinsics, 'k1' | 'k2'> {
  /** OpenCV distortion coefficients in OpenCV's order (k1, k2, p1, p2, k3, ...); 0 to 14 finite numbers. */
  distortion: number[];
  /** Root-mean-square reprojection error of the solve, in pixels (>= 0). */
  rms: number;
  /** Standard deviation of `fx` in pixels, from the solver's Jacobian (>= 0). */
  fxStd: number;
  /** Solver that produced the result, for example `'bundle'` or `'planar'` (non-empty string). */
  method: string;
  /** When the calibration finished, as an ISO 8601 date-time string. */
  calibratedAt: string;
  /** Why the flow stopped (`CalibrationResult.status`); absent in records written before schema v2. */
  status?: StoredCalibrationStatus;
}

/** `CalibrationResult.status` as stored. */
export type StoredCalibrationStatus = 'converged' | 'plateau' | 'time-limit';

/**
 * The hand views of the last calibration (landmarks only, never images), so a later `calibrate()` on this
 * camera can start from them and refine the result. At most 120 views (about 0.8 KB each as JSON).
 */
export interface StoredHandViews {
  /** Image size the landmarks are in (positive integers). */
  width: number;
  height: number;
  /** Per view: the 21 image landmarks as x0, y0, x1, ... (pixels, 42 numbers) and the 21 world landmarks as x0, y0, z0, ... (metres, 63 numbers). */
  views: { landmarks: number[]; world: number[] }[];
}

/** The shopper's metric face scale. At least one of the two measurements is present. */
export interface StoredFaceScale {
  /** Horizontal visible iris diameter in millimetres (finite, > 0). */
  irisDiameterMm?: number;
  /** Pupillary distance in millimetres (finite, > 0). */
  pupillaryDistanceMm?: number;
  /** Which reference produced the measurement. */
  source: FaceScaleSource;
  /** When it was measured, as an ISO 8601 date-time string. */
  measuredAt: string;
}

/**
 * The shopper's own tape-measured body sizes, typed in on the device (never from the camera: those are
 * estimates, kept in fit reports). Stored under {@link SHOPPER_KEY}, not per camera: a head does not
 * change with the webcam. At least one measure is present.
 */
export interface StoredMeasurements {
  /** Head circumference at the hat line (just above the ears), mm, 450 to 700. */
  headCircumferenceMm?: number;
  /** Wrist circumference where a watch sits (just above the wrist bone), mm, 100 to 260. */
  wristCircumferenceMm?: number;
  /** When the shopper last changed them, as an ISO 8601 date-time string. */
  updatedAt: string;
}

/**
 * The shopper's hand size over MediaPipe's average hand, measured with an ID-1 card held flat beside the
 * fingers (`measureHandScale()`). Stored under {@link SHOPPER_KEY} with the tape measurements: a hand's size
 * does not change with the camera (the measurement does not depend on the focal length, see
 * src/calibration/hand-card-scale.ts).
 */
export interface StoredHandScale {
  /** The hand's size over MediaPipe's average adult hand, 0.6 to 1.45. */
  factor: number;
  /** Relative error of the factor, one sigma (0.02 = 2 %), 0 to 0.2. */
  expectedError: number;
  source: 'card';
  /** When it was measured, as an ISO 8601 date-time string. */
  measuredAt: string;
  /**
   * The average palm the factor is relative to, mm (the seven palm edges' sum the tracker brings
   * MediaPipe's world hand to: `WORLD_PALM_MM`, docs/hands.md). Absent on hand scales stored before the
   * world hand was brought to one size: those were relative to the world hand of the view they were
   * measured in, and are read with a wider error.
   */
  worldPalmMm?: number;
}

/**
 * What the store keeps per camera key. Each part is optional, so a face scale can be stored without
 * intrinsics and vice versa, but a profile holds at least one part.
 */
export interface CalibrationProfile {
  intrinsics?: StoredIntrinsics;
  faceScale?: StoredFaceScale;
  /** Hand views of the last calibration, for refinement (schema v2; dropped on read if they do not validate). */
  handViews?: StoredHandViews;
  /** The shopper's tape measurements (schema v3), in the profile under {@link SHOPPER_KEY} only. */
  measurements?: StoredMeasurements;
  /** The shopper's card-measured hand size (schema v4), in the profile under {@link SHOPPER_KEY} only. */
  handScale?: StoredHandScale;
}

/** The argument of {@link ProfileStore.setMeasurements}: mm per measure; null removes it. */
export interface MeasurementsChange {
  headCircumferenceMm?: number | null;
  wristCircumferenceMm?: number | null;
}

/** The key the shopper's measurements are stored under: not a camera key (those start `device:` or `label:`). */
export const SHOPPER_KEY = 'shopper';

/** One entry of {@link ProfileStore.list}. */
export interface ProfileEntry {
  key: string;
  profile: CalibrationProfile;
}

/** What identifies a camera for {@link cameraKey}: a `MediaDeviceInfo` plus the track's resolution. */
export interface CameraIdentity {
  /** `MediaDeviceInfo.deviceId` / `MediaTrackSettings.deviceId`; may be empty before permission. */
  deviceId?: string | null;
  /** `MediaDeviceInfo.label`; may be empty before permission. */
  label?: string | null;
  /** Frame width in pixels (positive integer, as in `MediaTrackSettings.width`). */
  width: number;
  /** Frame height in pixels (positive integer). */
  height: number;
  /**
   * Key by label even when a device id is present, for browsers that rotate device ids (for example in
   * private windows). Default false.
   */
  preferLabel?: boolean;
}

/** Why a store warned. Warnings never stop an operation; errors reject it. */
export type StorageWarningCode =
  /** An entry could not be parsed or failed validation; it was ignored (and left as it is by reads). */
  | 'corrupt-entry'
  /** An entry does not carry the TrueSize schema marker; it was ignored and is never overwritten. */
  | 'foreign-entry'
  /** An entry was written by a newer SDK (higher schema version); it was ignored and is never overwritten. */
  | 'newer-entry'
  /** A `put` replaced a corrupt entry. */
  | 'corrupt-replaced'
  /** The requested backend is unavailable; the store uses the next one (ultimately memory). */
  | 'backend-fallback';

export interface StorageWarning {
  code: StorageWarningCode;
  /** Human-readable explanation; also what the default handler passes to `console.warn`. */
  message: string;
  /** The profile key concerned, when there is one. */
  key?: string;
  /** The underlying error, when there is one. */
  cause?: unknown;
}

export interface ProfileStoreOptions {
  /** Default `'auto'`: IndexedDB, then localStorage, then memory. */
  backend?: StorageBackendOption;
  /**
   * Separates this SDK's data from the page's: the IndexedDB database name and the localStorage key prefix
   * (`<namespace>:profile:`). Letters, digits, `.`, `_`, `-`; 1 to 64 characters. Default `'truesize-tryon'`.
   */
  namespace?: string;
  /** Receives every warning. Default: `console.warn(warning.message)`. */
  onWarning?: (warning: StorageWarning) => void;
}

/**
 * Calibration profiles on this device, keyed by {@link cameraKey}. All methods are async and reject only
 * with a `TryOnError`: `'storage-failed'` when the storage itself fails or refuses (the previous profile
 * is kept), `'invalid-argument'` for a bad key or profile.
 */
export interface ProfileStore {
  /**
   * The backend in use. Before {@link ProfileStore.ready} settles it is the best guess (the first candidate
   * whose global exists); afterwards it is final.
   */
  readonly backend: StorageBackendName;
  /** Resolves with the backend in use once it has been opened (or fallen back to memory). Never rejects. */
  ready(): Promise<StorageBackendName>;
  /**
   * The profile stored under `key`, migrated to the current schema, or null when there is none or the entry
   * is corrupt, foreign or newer (each warns). Reads never write.
   */
  get(key: string): Promise<CalibrationProfile | null>;
  /**
   * Validates and stores `profile` under `key`, replacing the whole profile. Replaces an absent, valid or
   * corrupt entry; rejects with `'storage-failed'` without writing when the entry is newer or foreign.
   * When the write fails the previous profile is kept.
   */
  put(key: string, profile: CalibrationProfile): Promise<void>;
  /** Removes whatever is stored under `key` (whether valid or not). Resolves when there was nothing. */
  delete(key: string): Promise<void>;
  /**
   * Every valid camera profile in this namespace, sorted by key. Invalid entries are skipped with a warning;
   * the shopper's measurements (under {@link SHOPPER_KEY}) are not a camera's and are left out.
   */
  list(): Promise<ProfileEntry[]>;
  /** The shopper's stored tape measurements, or null when none (or the entry is unusable: it warns). */
  getMeasurements(): Promise<StoredMeasurements | null>;
  /**
   * Stores the shopper's tape measurements, merged into what is stored: a measure given as a number
   * replaces the stored one, `null` removes it, and one left out is kept. Rejects with `'invalid-argument'`
   * for a value out of its range (nothing is written) and `'storage-failed'` as `put` does. Resolves with
   * what is now stored (null when nothing is left).
   */
  setMeasurements(change: MeasurementsChange): Promise<StoredMeasurements | null>;
  /** The shopper's card-measured hand size, or null when none (or the entry is unusable: it warns). */
  getHandScale(): Promise<StoredHandScale | null>;
  /**
   * Stores the shopper's hand size (`null` removes it), beside the tape measurements, which are kept.
   * Rejects with `'invalid-argument'` for a factor outside 0.6-1.45 or an error outside 0-0.2 (nothing is
   * written) and `'storage-failed'` as `put` does. Resolves with what is now stored.
   */
  setHandScale(scale: Omit<StoredHandScale, 'source' | 'measuredAt'> & { measuredAt?: string } | null): Promise<StoredHandScale | null>;
  /** Removes every entry in this namespace (valid or not): the "forget my calibration" action. */
  clear(): Promise<void>;
}
