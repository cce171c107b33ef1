/** Plain data types shared by every layer. Units: pixels for image points, millimetres for metric points. */

export interface Vec2 {
  x: number;
  y: number;
}

export interface Vec3 {
  x: number;
  y: number;
  z: number;
}

/**
 * Pinhole camera intrinsics in OpenCV's convention (x right, y down, z forward), in pixels of an image of
 * `width` x `height`. k1, k2 are radial distortion coefficients (zero when unknown).
 */
export interface Intrinsics {
  fx: number;
  fy: number;
  cx: number;
  cy: number;
  width: number;
  height: number;
  k1?: number;
  k2?: number;
}

/** A rigid transform from object to camera coordinates (OpenCV camera frame, millimetres). */
export interface Pose {
  /** Row-major 3x3 rotation matrix. */
  rotation: number[];
  /** Translation in millimetres. */
  translation: Vec3;
}
