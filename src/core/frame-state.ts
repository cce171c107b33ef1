import type { GrayImage, Intrinsics, Pose, Vec2, Vec3 } from '../math/types.js';

/** Which trackers a plugin needs; the host starts only those. */
export type TrackerKind = 'face' | 'hand' | 'segmentation';

/** Where the metric scale in force comes from, best first. */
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
}

export interface HandState {
  /** 21 image landmarks in source-image pixels. */
  landmarks: readonly Vec2[];
  /** 21 world landmarks in millimetres (MediaPipe's hand-centred metric frame). */
  worldLandmarks: readonly Vec3[];
  handedness: 'Left' | 'Right';
  score: number;
  /** Grey crop of the frame around the hand; only while calibration asks for it (`TryOnSession.setHandCrops`). */
  image?: GrayImage;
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
  readonly hands: readonly Readonly<HandState>[];
}
