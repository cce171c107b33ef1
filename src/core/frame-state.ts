import type { GrayImage, Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';

/** The trackers the host can run; it starts only those a mounted item or the calibration flow needs. */
export type TrackerKind = 'face' | 'hand' | 'segmentation' | 'pose';

/**
 * What one item needs tracked (`ItemPlugin.needs(product)`). Several mounted items are served by one
 * worker: the host runs the union (the largest hand count).
 */
export interface TrackerNeeds {
  face?: boolean;
  /** How many hands to track (0 to 2). */
  hands?: number;
  /** The person segmentation mask (selfie segmentation), in `FrameState.segmentation`. */
  segmentation?: boolean;
  /** MediaPipe's body pose landmarks (wrist, elbow, shoulders...), in `FrameState.body`. */
  pose?: boolean;
  /**
   * A grey image of each tracked hand (`HandState.image`: the hand's box plus 40 %, full resolution up to
   * 640 px across, coarser beyond), for items that read the hand's pixels (a ring's finger breadth). Costs
   * a read-back of the frame and a grey conversion of the crop in the worker (about 2 ms for a hand filling
   * half a 1280 x 720 frame, `node scripts/bench-ring.mjs`); only with `hands`.
   */
  handImages?: boolean;
  /**
   * This shopper's ear lobes, found on the image (`FaceState.earLobes`), for items that hang from them
   * (earrings). Costs a read-back of two boxes beside the jaw and a colour search in the worker (0.2-4 ms
   * a frame, growing with the face's size: docs/items/earrings.md), on every frame for the first 30 after
   * a new source and then on every 10th; only with `face`.
   */
  earLobes?: boolean;
  /**
   * Of `segmentation` and `pose`, those the item can do without: when that model fails to load, the
   * mount goes on without it (its frame field stays null) and the viewer warns `tracker-unavailable`,
   * instead of rejecting the mount with `asset-load-failed`.
   */
  optional?: readonly OptionalTracker[];
}

/** The trackers an item may mark optional in its needs. */
export type OptionalTracker = 'segmentation' | 'pose';

/**
 * Where the metric scale in force comes from, best first. `'prior'`: an average adult's face, while no frame has
 * measured the iris (every frame turned past 35 degrees of yaw, as a lone still of a head in profile).
 */
export type ScaleSource = 'card' | 'iris' | 'profile' | 'prior';

/** Where the intrinsics in force come from. */
export type IntrinsicsSource = 'calibrated' | 'explicit' | 'prior';

export interface ScaleInfo {
  source: ScaleSource;
  /** Expected relative error of metric lengths (0.05 = 5 %), one standard deviation. */
  expectedError: number;
}

/** A tracked face in metric camera space. All 3D data in millimetres, OpenCV camera frame (y down, z forward). */
export interface FaceState {
  /** 478 image landmarks in source-image pixels (468 mesh + 10 iris). */
  landmarks: readonly Vec2[];
  /** Head pose: the canonical face model (scaled to this user, mm, x right, y up, z out of the face) to camera. */
  pose: Pose;
  /** Uniform scale from MediaPipe's canonical face model (cm, average adult) to this user's face in mm. */
  modelScale: number;
  /** 3D positions (mm, camera frame) of the canonical model's vertices under `pose`, for all 468 points. */
  points: readonly Vec3[];
  /** Iris centres (mm, camera frame): subject's right and left eye. */
  irisRight: Vec3;
  irisLeft: Vec3;
  /** Tracker confidence 0..1. */
  score: number;
  /**
   * This shopper's ear-lobe piercing points measured on the image, when an item's needs ask for `earLobes`:
   * canonical-face millimetres in the head's frame, like the head model's anchors (multiply by
   * `modelScale` and place with `pose`, as `headPointToCamera` does). Each side is the median of the last
   * 15 frames whose image showed that ear standing out against the background; null for a side not found
   * yet (hair over the ear, a background as skin-coloured as the face, an ear turned away). They persist
   * while the same face is tracked, so a lobe measured frontally follows the head when it turns.
   */
  earLobes?: { readonly right: Vec3 | null; readonly left: Vec3 | null };
}

/** Where a hand's metric scale comes from: MediaPipe's average hand, a card measurement, a stored profile. */
export type HandScaleSource = 'prior' | 'card' | 'profile';

export interface HandScaleInfo {
  source: HandScaleSource;
  /** This hand's size over MediaPipe's average hand (world landmarks are multiplied by it). */
  factor: number;
  /** Expected relative error of the hand's metric lengths (one sigma). */
  expectedError: number;
  /**
   * On a tracked hand (`HandState.scale`): the factor MediaPipe's world landmarks took to bring their palm
   * to the average hand's before `factor` applied (their size changes with the view; docs/hands.md, "The
   * world hand's size"); `expectedError` there includes the 4 % that the view's shape still leaves.
   */
  worldSizeCorrection?: number;
}

export interface HandState {
  /** Stable while the hand stays tracked; a hand found again after it was lost gets a new id. */
  id: number;
  /** The subject's own hand (MediaPipe's label on the unmirrored camera image). */
  handedness: 'Left' | 'Right';
  score: number;
  /** 21 image landmarks in source-image pixels. */
  landmarks: readonly Vec2[];
  /** 21 world landmarks in millimetres (MediaPipe's hand-centred metric frame, average hand). */
  worldLandmarks: readonly Vec3[];
  /**
   * Smoothed metric pose of the hand model (the world landmarks times `scale.factor`, and times
   * `scale.worldSizeCorrection` where set, mm) in the camera frame (OpenCV: y down, z forward), or null
   * when it could not be solved.
   */
  pose: Pose | null;
  /**
   * The 21 joints in the camera frame (mm), or null with `pose`: each landmark back-projected to the depth
   * of its model joint under `pose`, so they project exactly onto `landmarks` (the rigid average-hand
   * model alone misses MediaPipe's landmarks by 9-33 % of the palm's image size).
   */
  joints: readonly Vec3[] | null;
  scale: Readonly<HandScaleInfo>;
  /** Grey crop of the frame around the hand: while calibration asks for it (`TryOnSession.setHandCrops`), or when an item's needs ask for `handImages`. */
  image?: GrayImage;
}

/**
 * The person segmentation mask of a frame: per-pixel confidence that the pixel shows the person, 0-255,
 * row major, covering the whole source image at `width` x `height` (source pixel (u, v) is mask pixel
 * (u, v) x width / imageWidth).
 */
export interface SegmentationMask {
  readonly width: number;
  readonly height: number;
  readonly data: Uint8Array;
}

/** MediaPipe's 33 body pose landmarks (BlazePose topology). */
export interface BodyState {
  /** Image landmarks in source-image pixels. */
  landmarks: readonly Vec2[];
  /** Per-landmark visibility 0..1. */
  visibility: readonly number[];
  /** World landmarks in millimetres (MediaPipe's hip-centred metric frame). */
  worldLandmarks: readonly Vec3[];
}

/**
 * The shopper's own tape measurements, mm, as typed in (`viewer.measurements`, stored on the device). Each
 * is absent until the shopper gives it; items prefer them to what the camera estimates.
 */
export interface ShopperMeasurements {
  /** Head circumference at the hat line, just above the ears. */
  readonly headCircumference?: number;
  /** Wrist circumference where a watch sits, just above the wrist bone. */
  readonly wristCircumference?: number;
}

/** What an item plugin receives each frame. Read-only: plugins never mutate it. */
export interface FrameState {
  /** Milliseconds, monotonic. */
  readonly time: number;
  readonly intrinsics: Readonly<Intrinsics>;
  readonly intrinsicsSource: IntrinsicsSource;
  readonly scale: Readonly<ScaleInfo>;
  /** Source image size in pixels (the camera frame, before any crop or mirroring). */
  readonly imageSize: { readonly width: number; readonly height: number };
  readonly face: Readonly<FaceState> | null;
  /** The tracked hands (as many as the mounted items asked for). */
  readonly hands: readonly Readonly<HandState>[];
  /** The person mask, when an item asked for segmentation; else null. */
  readonly segmentation: SegmentationMask | null;
  /** The body pose, when an item asked for it; else null. */
  readonly body: Readonly<BodyState> | null;
  /** The shopper's tape measurements (absent or empty when none were given). */
  readonly measurements?: ShopperMeasurements;
}
