/**
 * On-device calibration profile storage: IndexedDB, localStorage or memory behind one interface, with a
 * versioned schema. No side effects at import; nothing is ever sent off the device. See docs/storage.md.
 */
export { createProfileStore, DEFAULT_NAMESPACE } from './store.js';
export { cameraKey, toIntrinsics } from './camera.js';
export { SCHEMA_MARKER, SCHEMA_VERSION, MEASUREMENT_RANGES, HAND_SCALE_RANGE } from './schema.js';
export { SHOPPER_KEY } from './types.js';
export type {
  CalibrationProfile,
  CameraIdentity,
  FaceScaleSource,
  ProfileEntry,
  ProfileStore,
  ProfileStoreOptions,
  StorageBackendName,
  StorageBackendOption,
  StorageWarning,
  StorageWarningCode,
  StoredCalibrationStatus,
  StoredFaceScale,
  StoredHandScale,
  StoredHandViews,
  StoredIntrinsics,
  StoredMeasurements,
  MeasurementsChange,
} from './types.js';
