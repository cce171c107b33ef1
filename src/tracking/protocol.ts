/** Messages between the page and the tracking worker. Plain data only (structured-clone safe). */
import type { TryOnErrorCode } from '../core/errors.js';
import type { FaceEarLobes } from './ear-lobes.js';
import type { FaceIrisEdges } from './iris-edges.js';

export type LightNormalization = 'auto' | 'on' | 'off';

/** The tasks the worker can run. */
export type TaskKind = 'face' | 'hands' | 'segmentation' | 'pose';

/**
 * The tasks a worker runs, each with its model (an absolute or page-relative URL). A kind left out (or
 * null) is not run. `hands.numHands` is 1 or 2 (default 1).
 */
export interface TaskConfig {
  face?: { modelUrl: string } | null;
  hands?: { modelUrl: string; numHands?: number } | null;
  /** ImageSegmenter with the selfie model (selfie_segmentation.tflite), confidence mask only. */
  segmentation?: { modelUrl: string } | null;
  /** PoseLandmarker (pose_landmarker_lite.task by default), one pose, no segmentation masks. */
  pose?: { modelUrl: string } | null;
}

export interface TrackerInit {
  type: 'init';
  /** Folder with vision_wasm_internal.js / .wasm. */
  wasmBase: string;
  /** The first tasks; `faceModelUrl` / `handModelUrl` / `numHands` add face and hands as before. */
  tasks?: TaskConfig;
  faceModelUrl?: string;
  handModelUrl?: string;
  numHands?: number;
  lightNormalization: LightNormalization;
  /** Tracking thresholds (0..1). */
  minFaceDetectionConfidence: number;
  minFacePresenceConfidence: number;
  minHandDetectionConfidence: number;
}

export interface TrackerFrame {
  type: 'frame';
  id: number;
  /** Monotonic milliseconds; must increase for the worker's whole life (MediaPipe VIDEO mode). */
  timestamp: number;
  bitmap: ImageBitmap;
  /** Which tasks run on this frame (a task the worker does not run is skipped). */
  face: boolean;
  hands: boolean;
  segmentation?: boolean;
  pose?: boolean;
  /** Return a grey crop of each hand, at most 320 px, and track left hands mirrored (calibration's landmark refinement). */
  handCrops?: boolean;
  /** Return a grey crop of each hand at most 640 px, unmirrored tracking (items that read the hand's pixels). */
  handImages?: boolean;
  /** Fit each face's horizontal iris edges on the image (the iris scale's ruler); on unless false. */
  irisEdges?: boolean;
  /** Find each face's ear lobes on the image (`findFaceEarLobes`): when an item asks for them. */
  earLobes?: boolean;
  /**
   * A frame of a still photo. MediaPipe's VIDEO mode smooths landmarks over time, so the wall-clock times
   * at which a photo's frames happen to be tracked would change its landmarks (a machine under load gave
   * the same render's frame width 17 % off in one run and 7 % off in the next): still frames are given
   * STILL_FRAME_MS apart instead, and a photo gives the same landmarks every time.
   */
  still?: boolean;
}

/**
 * The worker's clock step between the tracked frames of a still photo, ms: long enough for MediaPipe's
 * smoothing to settle within the still's frames (at 33 ms apart its lag kept one portrait's landmarks
 * short of where they settle: the face read 150 mm wide instead of 137).
 */
export const STILL_FRAME_MS = 500;

export interface TrackedFace {
  /** x, y in source pixels, z in MediaPipe's relative units; 478 x 3 values. */
  landmarks: Float32Array;
  /** Sub-pixel horizontal limbus edges of both irises fitted on the frame (`fitIrisEdges`), with the time it took. */
  iris?: FaceIrisEdges;
  /** The ear lobes found on the frame (source pixels), when asked for. */
  earLobes?: FaceEarLobes;
}

export interface TrackedHand {
  /** 21 x 3: x, y in source pixels, z relative. */
  landmarks: Float32Array;
  /** 21 x 3 in metres, MediaPipe's hand-centred world frame. */
  worldLandmarks: Float32Array;
  handedness: 'Left' | 'Right';
  score: number;
  /** Grey crop around the hand (box + 40 %), downsampled to at most ~320 px (`handCrops`) or ~640 px (`handImages`): only when asked. */
  crop?: HandCrop;
}

/** A grey crop of a frame (a `GrayImage` with every field set): luma 0-255, (x0, y0) in the frame downsampled `scale` times. */
export interface HandCrop {
  width: number;
  height: number;
  x0: number;
  y0: number;
  scale: number;
  data: Uint8Array;
}

/**
 * The person mask of a frame: confidence 0-255, 255 = person (the selfie model's confidence of the
 * person class), row-major, one byte a pixel. At the frame's resolution when its long side is at most
 * 512 px, else downsampled so that the long side is 512: mask pixel (i, j) is the confidence at
 * frame pixel ((i + 0.5) * frameWidth / width - 0.5, (j + 0.5) * frameHeight / height - 0.5). A 640x480
 * camera frame gives 512x384 (197 KB, transferred, not copied).
 */
export interface SegmentationMask {
  width: number;
  height: number;
  data: Uint8Array;
}

export interface TrackedPose {
  /** 33 x 3: x, y in source pixels (pixel centres at integers, like hands), z relative (x scale). */
  landmarks: Float32Array;
  /** 33 x 3 in metres, MediaPipe's hip-centred world frame. */
  worldLandmarks: Float32Array;
  /** 33 values 0..1: how likely each landmark is visible in the frame. */
  visibility: Float32Array;
}

export interface TrackerResult {
  type: 'result';
  id: number;
  /** The frame's own timestamp (TrackerFrame.timestamp). */
  timestamp: number;
  /**
   * The timestamp the worker gave MediaPipe's tasks for this frame (task-clock.ts): a still photo's frames
   * STILL_FRAME_MS apart, live frames at their own spacing. The pose filters run on it too, so a photo's
   * pose, like its landmarks, does not depend on when its frames happened to be tracked.
   */
  taskTimestamp: number;
  width: number;
  height: number;
  faces: TrackedFace[];
  hands: TrackedHand[];
  /** Poses (at most one), when `pose` ran; else empty. */
  poses: TrackedPose[];
  /** The person mask, when `segmentation` ran. */
  segmentation?: SegmentationMask;
  /** Milliseconds each task took on this frame (only the tasks that ran; landmark conversion included). */
  taskMs: Partial<Record<TaskKind, number>>;
  /** Mean luma (0-255) of the frame before normalisation, when measured. */
  meanLuma: number | null;
  lightNormalized: boolean;
  inferenceMs: number;
}

export interface TrackerReady {
  type: 'ready';
}

export interface TrackerFailure {
  type: 'error';
  /** The frame (or `configure`) id the failure belongs to, or -1 for initialisation. */
  id: number;
  code: TryOnErrorCode;
  message: string;
  url?: string;
}

/**
 * Sets the tasks of a running worker (the complete set: a kind left out is dropped and closed) without
 * restarting it. The worker reuses the wasm it holds and the model bytes it has fetched (a task dropped and
 * added again is not downloaded twice); a new `numHands` is applied to the running hand task with
 * `setOptions`. Answered by `configured` with the same id, or by an `error` with that id, in which case the
 * worker keeps running what it had (nothing is dropped, nothing half-added).
 */
export interface TrackerConfigure {
  type: 'configure';
  id: number;
  tasks: TaskConfig;
}

export interface TrackerConfigured {
  type: 'configured';
  id: number;
  /** The tasks that run now. */
  tasks: TaskKind[];
}

export type ToWorker = TrackerInit | TrackerConfigure | TrackerFrame | { type: 'dispose' };
export type FromWorker = TrackerReady | TrackerConfigured | TrackerResult | TrackerFailure;
