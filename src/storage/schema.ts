/**
 * The versioned on-device record: validation, migration from older versions and encoding. Pure: touches no
 * global. See docs/storage.md for the layouts.
 */
import type { CalibrationProfile, FaceScaleSource, StoredCalibrationStatus, StoredFaceScale, StoredHandScale, StoredHandViews, StoredIntrinsics, StoredMeasurements } from './types.js';

/** Marks a record as ours. A record without it is foreign and is never read as a profile nor overwritten. */
export const SCHEMA_MARKER = 'truesize-tryon/calibration-profile';

/** The schema version this SDK writes. Bump it together with a new entry in {@link MIGRATIONS}. */
export const SCHEMA_VERSION = 4;

/** The stored envelope at {@link SCHEMA_VERSION}. */
export interface ProfileRecordV4 {
  schema: typeof SCHEMA_MARKER;
  version: 4;
  profile: CalibrationProfile;
}

/** Most hand views stored per camera (the capture keeps up to 120; about 0.8 KB each as JSON). */
export const MAX_STORED_HAND_VIEWS = 120;

type JsonObject = Record<string, unknown>;

/**
 * `MIGRATIONS[n]` turns a record of version n into one of version n + 1. It may assume nothing about its
 * input beyond the marker (stored data is untrusted): what it returns is validated at the end of the chain,
 * and a migration that throws makes the entry corrupt. To add v2: set SCHEMA_VERSION = 2, add
 * `MIGRATIONS[1]` (v1 -> v2) and update `validateProfile` for the v2 layout.
 */
export const MIGRATIONS: Readonly<Record<number, (record: JsonObject) => JsonObject>> = {
  /**
   * v0 is the pre-release prototype layout: one flat object, no `version` field, `k1`/`k2` instead of a
   * distortion array, times as epoch milliseconds, face scale fields inline with `scaleSource`.
   */
  0: (r) => {
    const profile: JsonObject = {};
    if (r['fx'] !== undefined || r['fy'] !== undefined) {
      const distortion: unknown[] = [];
      if (r['k1'] !== undefined || r['k2'] !== undefined) distortion.push(r['k1'] ?? 0, r['k2'] ?? 0);
      profile['intrinsics'] = {
        fx: r['fx'],
        fy: r['fy'],
        cx: r['cx'],
        cy: r['cy'],
        width: r['width'],
        height: r['height'],
        distortion,
        rms: r['rms'],
        fxStd: r['fxStd'],
        method: r['method'],
        calibratedAt: epochToIso(r['calibratedAt']),
      };
    }
    if (r['irisDiameterMm'] !== undefined || r['pupillaryDistanceMm'] !== undefined) {
      const faceScale: JsonObject = { source: r['scaleSource'], measuredAt: epochToIso(r['measuredAt']) };
      if (r['irisDiameterMm'] !== undefined) faceScale['irisDiameterMm'] = r['irisDiameterMm'];
      if (r['pupillaryDistanceMm'] !== undefined) faceScale['pupillaryDistanceMm'] = r['pupillaryDistanceMm'];
      profile['faceScale'] = faceScale;
    }
    return { schema: SCHEMA_MARKER, version: 1, profile };
  },
  /**
   * v2 adds optional parts only (`intrinsics.status`, `handViews`): a v1 record is a valid v2 record.
   */
  1: (r) => ({ ...r, version: 2 }),
  /**
   * v3 adds the shopper's `measurements` part, which may be a profile's only part. A v2 reader would drop
   * it and call such a profile corrupt, so the version goes up: v2 SDKs leave v3 entries alone.
   */
  2: (r) => ({ ...r, version: 3 }),
  /**
   * v4 adds the shopper's card-measured `handScale` part, which may be the shopper profile's only part. A
   * v3 reader would drop it and call such a profile corrupt, and its setMeasurements would write the
   * shopper record without it: the version goes up, so v3 SDKs leave v4 entries alone.
   */
  3: (r) => ({ ...r, version: 4 }),
};

/** The range a stored hand scale factor must lie in (a child's hand to a large adult's, over MediaPipe's average). */
export const HAND_SCALE_RANGE: readonly [number, number] = [0.6, 1.45];

/** The range a stored hand scale's `worldPalmMm` (the average palm its factor is relative to) must lie in, mm. */
export const WORLD_PALM_RANGE_MM: readonly [number, number] = [200, 800];

/** The range each stored measure must lie in, mm (adult and child heads; wrists). */
export const MEASUREMENT_RANGES: Readonly<Record<'headCircumferenceMm' | 'wristCircumferenceMm', readonly [number, number]>> = {
  headCircumferenceMm: [450, 700],
  wristCircumferenceMm: [100, 260],
};

function epochToIso(value: unknown): unknown {
  if (typeof value !== 'number' || !Number.isFinite(value)) return value;
  const d = new Date(value);
  return Number.isNaN(d.getTime()) ? value : d.toISOString();
}

/** The outcome of reading one stored value. */
export type DecodedEntry =
  | { kind: 'ok'; profile: CalibrationProfile; version: number }
  | { kind: 'corrupt'; reason: string }
  | { kind: 'foreign' }
  | { kind: 'newer'; version: number };

/**
 * Decodes a raw stored value (a JSON string from localStorage or memory, or a structured-cloned object from
 * IndexedDB). Never throws.
 */
export function decodeEntry(raw: unknown): DecodedEntry {
  let value: unknown = raw;
  if (typeof raw === 'string') {
    try {
      value = JSON.parse(raw);
    } catch {
      return { kind: 'corrupt', reason: 'not valid JSON' };
    }
  }
  if (!isObject(value)) {
    // A JSON scalar or array cannot carry our marker.
    return { kind: 'foreign' };
  }
  if (value['schema'] !== SCHEMA_MARKER) return { kind: 'foreign' };
  // The v0 prototype wrote no version field.
  const version = value['version'] === undefined ? 0 : value['version'];
  if (typeof version !== 'number' || !Number.isInteger(version) || version < 0) {
    return { kind: 'corrupt', reason: `schema version ${JSON.stringify(version)} is not a non-negative integer` };
  }
  if (version > SCHEMA_VERSION) return { kind: 'newer', version };
  let record: JsonObject = value;
  try {
    for (let v = version; v < SCHEMA_VERSION; v++) {
      const migrate = MIGRATIONS[v];
      if (migrate === undefined) return { kind: 'corrupt', reason: `no migration from schema version ${v}` };
      record = migrate(record);
    }
  } catch (error) {
    return { kind: 'corrupt', reason: `migration from version ${version} failed (${describeError(error)})` };
  }
  const checked = validateProfile(record['profile']);
  if (!checked.ok) return { kind: 'corrupt', reason: checked.error };
  return { kind: 'ok', profile: checked.profile, version };
}

/** Builds the record to store. The profile must have passed {@link validateProfile}. */
export function encodeRecord(profile: CalibrationProfile): ProfileRecordV4 {
  return { schema: SCHEMA_MARKER, version: SCHEMA_VERSION, profile };
}

export type Validated = { ok: true; profile: CalibrationProfile } | { ok: false; error: string };

/**
 * Checks a profile against the current schema and returns a fresh copy holding only the known fields, so a
 * caller's later mutation cannot reach the store and unknown fields are not persisted.
 */
export function validateProfile(value: unknown): Validated {
  if (!isObject(value)) return fail('profile', 'must be an object');
  const out: CalibrationProfile = {};
  if (value['intrinsics'] !== undefined) {
    const r = validateIntrinsics(value['intrinsics']);
    if (typeof r === 'string') return { ok: false, error: r };
    out.intrinsics = r;
  }
  if (value['faceScale'] !== undefined) {
    const r = validateFaceScale(value['faceScale']);
    if (typeof r === 'string') return { ok: false, error: r };
    out.faceScale = r;
  }
  if (value['measurements'] !== undefined) {
    const r = validateMeasurements(value['measurements']);
    if (typeof r === 'string') return { ok: false, error: r };
    out.measurements = r;
  }
  if (value['handScale'] !== undefined) {
    const r = validateHandScale(value['handScale']);
    if (typeof r === 'string') return { ok: false, error: r };
    out.handScale = r;
  }
  if (out.intrinsics === undefined && out.faceScale === undefined && out.measurements === undefined && out.handScale === undefined) {
    return fail('profile', 'holds none of intrinsics, faceScale, measurements, handScale');
  }
  // The stored views only seed a later refinement: views that do not validate are dropped, the rest of the
  // profile is kept.
  if (value['handViews'] !== undefined) {
    const views = validateHandViews(value['handViews']);
    if (views) out.handViews = views;
  }
  return { ok: true, profile: out };
}

function validateIntrinsics(v: unknown): StoredIntrinsics | string {
  const p = 'profile.intrinsics';
  if (!isObject(v)) return msg(p, 'must be an object');
  const width = v['width'];
  const height = v['height'];
  if (!isPositiveInteger(width)) return msg(`${p}.width`, 'must be a positive integer');
  if (!isPositiveInteger(height)) return msg(`${p}.height`, 'must be a positive integer');
  for (const name of ['fx', 'fy'] as const) {
    if (!isFinitePositive(v[name])) return msg(`${p}.${name}`, 'must be a finite number > 0');
  }
  const cx = v['cx'];
  const cy = v['cy'];
  if (!isFiniteNumber(cx) || cx < 0 || cx > width) return msg(`${p}.cx`, `must be a number in 0..${width}`);
  if (!isFiniteNumber(cy) || cy < 0 || cy > height) return msg(`${p}.cy`, `must be a number in 0..${height}`);
  const distortion = v['distortion'];
  if (!Array.isArray(distortion) || distortion.length > 14 || !distortion.every(isFiniteNumber)) {
    return msg(`${p}.distortion`, 'must be an array of at most 14 finite numbers');
  }
  for (const name of ['rms', 'fxStd'] as const) {
    const x = v[name];
    if (!isFiniteNumber(x) || x < 0) return msg(`${p}.${name}`, 'must be a finite number >= 0');
  }
  const method = v['method'];
  if (typeof method !== 'string' || method.length === 0) return msg(`${p}.method`, 'must be a non-empty string');
  const calibratedAt = v['calibratedAt'];
  if (!isIsoDateTime(calibratedAt)) return msg(`${p}.calibratedAt`, 'must be an ISO 8601 date-time string');
  const status = v['status'];
  const known: readonly StoredCalibrationStatus[] = ['converged', 'plateau', 'time-limit'];
  return {
    ...(typeof status === 'string' && (known as readonly string[]).includes(status) ? { status: status as StoredCalibrationStatus } : {}),
    fx: v['fx'] as number,
    fy: v['fy'] as number,
    cx,
    cy,
    width,
    height,
    distortion: [...(distortion as number[])],
    rms: v['rms'] as number,
    fxStd: v['fxStd'] as number,
    method,
    calibratedAt,
  };
}

/** The stored hand views, or null when they do not validate (then they are dropped). */
function validateHandViews(v: unknown): StoredHandViews | null {
  if (!isObject(v)) return null;
  const { width, height, views } = v;
  if (!isPositiveInteger(width) || !isPositiveInteger(height)) return null;
  if (!Array.isArray(views) || views.length === 0 || views.length > MAX_STORED_HAND_VIEWS) return null;
  const out: StoredHandViews['views'] = [];
  for (const view of views) {
    if (!isObject(view)) return null;
    const { landmarks, world } = view;
    if (!Array.isArray(landmarks) || landmarks.length !== 42 || !landmarks.every(isFiniteNumber)) return null;
    if (!Array.isArray(world) || world.length !== 63 || !world.every(isFiniteNumber)) return null;
    out.push({ landmarks: [...(landmarks as number[])], world: [...(world as number[])] });
  }
  return { width, height, views: out };
}

const SOURCES: readonly FaceScaleSource[] = ['card', 'iris', 'prior'];

function validateFaceScale(v: unknown): StoredFaceScale | string {
  const p = 'profile.faceScale';
  if (!isObject(v)) return msg(p, 'must be an object');
  const source = v['source'];
  if (typeof source !== 'string' || !(SOURCES as readonly string[]).includes(source)) {
    return msg(`${p}.source`, `must be one of ${SOURCES.map((s) => `'${s}'`).join(', ')}`);
  }
  const measuredAt = v['measuredAt'];
  if (!isIsoDateTime(measuredAt)) return msg(`${p}.measuredAt`, 'must be an ISO 8601 date-time string');
  const out: Partial<StoredFaceScale> = {};
  for (const name of ['irisDiameterMm', 'pupillaryDistanceMm'] as const) {
    const x = v[name];
    if (x === undefined) continue;
    if (!isFinitePositive(x)) return msg(`${p}.${name}`, 'must be a finite number > 0 (millimetres)');
    out[name] = x;
  }
  if (out.irisDiameterMm === undefined && out.pupillaryDistanceMm === undefined) {
    return msg(p, 'needs irisDiameterMm or pupillaryDistanceMm');
  }
  return { ...out, source: source as FaceScaleSource, measuredAt };
}

function validateMeasurements(v: unknown): StoredMeasurements | string {
  const p = 'profile.measurements';
  if (!isObject(v)) return msg(p, 'must be an object');
  const updatedAt = v['updatedAt'];
  if (!isIsoDateTime(updatedAt)) return msg(`${p}.updatedAt`, 'must be an ISO 8601 date-time string');
  const out: StoredMeasurements = { updatedAt };
  for (const name of ['headCircumferenceMm', 'wristCircumferenceMm'] as const) {
    const x = v[name];
    if (x === undefined) continue;
    const [lo, hi] = MEASUREMENT_RANGES[name];
    if (!isFiniteNumber(x) || x < lo || x > hi) return msg(`${p}.${name}`, `must be a number of millimetres in ${lo}..${hi}`);
    out[name] = x;
  }
  if (out.headCircumferenceMm === undefined && out.wristCircumferenceMm === undefined) {
    return msg(p, 'needs headCircumferenceMm or wristCircumferenceMm');
  }
  return out;
}

function validateHandScale(v: unknown): StoredHandScale | string {
  const p = 'profile.handScale';
  if (!isObject(v)) return msg(p, 'must be an object');
  const { factor, expectedError, source, measuredAt } = v;
  const [lo, hi] = HAND_SCALE_RANGE;
  if (!isFiniteNumber(factor) || factor < lo || factor > hi) return msg(`${p}.factor`, `must be a number in ${lo}..${hi}`);
  if (!isFiniteNumber(expectedError) || expectedError < 0 || expectedError > 0.2) return msg(`${p}.expectedError`, 'must be a number in 0..0.2');
  if (source !== 'card') return msg(`${p}.source`, "must be 'card'");
  if (!isIsoDateTime(measuredAt)) return msg(`${p}.measuredAt`, 'must be an ISO 8601 date-time string');
  const { worldPalmMm } = v;
  const [plo, phi] = WORLD_PALM_RANGE_MM;
  if (worldPalmMm !== undefined && !(isFiniteNumber(worldPalmMm) && worldPalmMm >= plo && worldPalmMm <= phi)) return msg(`${p}.worldPalmMm`, `must be a number of mm in ${plo}..${phi} when present`);
  return { factor, expectedError, source, measuredAt, ...(worldPalmMm !== undefined ? { worldPalmMm } : {}) };
}

function fail(path: string, what: string): Validated {
  return { ok: false, error: msg(path, what) };
}

function msg(path: string, what: string): string {
  return `${path} ${what}`;
}

function isObject(v: unknown): v is JsonObject {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function isFiniteNumber(v: unknown): v is number {
  return typeof v === 'number' && Number.isFinite(v);
}

function isFinitePositive(v: unknown): v is number {
  return isFiniteNumber(v) && v > 0;
}

function isPositiveInteger(v: unknown): v is number {
  return isFiniteNumber(v) && Number.isInteger(v) && v > 0;
}

const ISO_DATE_TIME = /^\d{4}-\d{2}-\d{2}T\d{2}:\d{2}(:\d{2}(\.\d+)?)?(Z|[+-]\d{2}:\d{2})$/;

function isIsoDateTime(v: unknown): v is string {
  return typeof v === 'string' && ISO_DATE_TIME.test(v) && Number.isFinite(Date.parse(v));
}

export function describeError(error: unknown): string {
  if (typeof error === 'object' && error !== null && typeof (error as { message?: unknown }).message === 'string') {
    const { name, message } = error as { name?: unknown; message: string };
    return typeof name === 'string' && name !== '' && name !== 'Error' ? `${name}: ${message}` : message;
  }
  return String(error);
}
