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

/** A point or direction as an xyz array (the calibration solvers' flat layout; `Vec3` elsewhere). */
export type V3 = [number, number, number];

/**
 * A grey (luma 0-255) image: a frame, or a crop of one, possibly downsampled. Pixel (i, j) of `data` (row
 * major) lies at (x0 + i, y0 + j) in the frame downsampled `scale` times (scale 1, 2, 4 ...: frame pixel u
 * is at (u + 0.5) / scale - 0.5 there). Defaults: x0 = y0 = 0, scale = 1.
 */
export interface GrayImage {
  width: number;
  height: number;
  data: ArrayLike<number>;
  x0?: number;
  y0?: number;
  scale?: number;
}

/**
 * Pinhole camera intrinsics in OpenCV's convention (x right, y down, z forward), in pixels of an image of
 * `width` x `height`. k1, k2 are radial distortion coefficients (zero when unknown).
 *
 * Pixel coordinates throughout the SDK follow OpenCV too: pixel centres at integers, so pixel (i, j) covers
 * [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5], the image spans -0.5 .. width - 0.5 and its centre is
 * ((width - 1) / 2, (height - 1) / 2). MediaPipe's normalised landmarks measure from the image's edge
 * instead: x * width = u + 0.5 (see `landmarkToPixel`).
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

/**
 * The four numbers of the camera matrix K (focal lengths and principal point, pixels) without the image
 * size and distortion: what solvers estimate and results report beside their own fields.
 */
export type CameraMatrix = Pick<Intrinsics, 'fx' | 'fy' | 'cx' | 'cy'>;

/** A rigid transform from object to camera coordinates (OpenCV camera frame, millimetres). */
export interface Pose {
  /** Row-major 3x3 rotation matrix. */
  rotation: number[];
  /** Translation in millimetres. */
  translation: Vec3;
}
