/**
 * From OpenCV intrinsics to what the screen shows. The camera image (W x H) is laid into an element
 * (viewport) with CSS object-fit `cover` or `contain`, optionally mirrored (selfie view). We fold that
 * layout into "view intrinsics": the pinhole camera whose image *is* the element, so a three.js camera
 * built from them draws over the video pixel-exactly.
 *
 * Mirroring is not put into the projection (a negative x scale there would flip triangle winding for
 * every material). Instead the renderer mirrors the scene root (x -> -x, which three.js handles by
 * flipping the front face) and the view's principal point is mirrored: see `mirrorPrincipalPoint`.
 */
import type { Intrinsics, Vec2 } from './types.js';

export type ObjectFit = 'cover' | 'contain' | 'fill';

export interface ViewLayout {
  /** Element size in CSS pixels. */
  width: number;
  height: number;
  fit: ObjectFit;
  mirror: boolean;
}

export interface ImageToView {
  scaleX: number;
  scaleY: number;
  offsetX: number;
  offsetY: number;
  mirror: boolean;
  width: number;
  height: number;
}

/** How image pixels map to element CSS pixels under object-fit (centred, like object-position: 50% 50%). */
export function imageToView(imageWidth: number, imageHeight: number, layout: ViewLayout): ImageToView {
  let sx: number;
  let sy: number;
  if (layout.fit === 'fill') {
    sx = layout.width / imageWidth;
    sy = layout.height / imageHeight;
  } else {
    const s =
      layout.fit === 'cover'
        ? Math.max(layout.width / imageWidth, layout.height / imageHeight)
        : Math.min(layout.width / imageWidth, layout.height / imageHeight);
    sx = s;
    sy = s;
  }
  return {
    scaleX: sx,
    scaleY: sy,
    offsetX: (layout.width - imageWidth * sx) / 2,
    offsetY: (layout.height - imageHeight * sy) / 2,
    mirror: layout.mirror,
    width: layout.width,
    height: layout.height,
  };
}

/** Element CSS pixel of an image pixel, mirror included. */
export function imagePointToView(map: ImageToView, p: Vec2): Vec2 {
  const x = map.offsetX + map.scaleX * p.x;
  return { x: map.mirror ? map.width - x : x, y: map.offsetY + map.scaleY * p.y };
}

/** Image pixel of an element CSS pixel (inverse of `imagePointToView`). */
export function viewPointToImage(map: ImageToView, p: Vec2): Vec2 {
  const x = map.mirror ? map.width - p.x : p.x;
  return { x: (x - map.offsetX) / map.scaleX, y: (p.y - map.offsetY) / map.scaleY };
}

/**
 * Intrinsics of the element seen as a camera image (unmirrored): fx, cx scale and shift with the layout.
 * Distortion coefficients are not carried: the view is drawn with a pinhole projection.
 */
export function viewIntrinsics(k: Intrinsics, layout: ViewLayout): Intrinsics {
  const map = imageToView(k.width, k.height, layout);
  return {
    fx: k.fx * map.scaleX,
    fy: k.fy * map.scaleY,
    cx: map.offsetX + k.cx * map.scaleX,
    cy: map.offsetY + k.cy * map.scaleY,
    width: layout.width,
    height: layout.height,
  };
}

/** The principal point for rendering a scene whose root is mirrored in x (see the module comment). */
export function mirrorPrincipalPoint(k: Intrinsics): Intrinsics {
  return { ...k, cx: k.width - k.cx };
}

/**
 * The OpenGL projection matrix (row-major 4x4) that projects camera-space points (y up, looking down -Z)
 * exactly as OpenCV's pinhole model with K projects the same point in OpenCV's frame (y down, z forward),
 * for an image of k.width x k.height: the seed paper's P_opengl.
 */
export function projectionFromIntrinsics(k: Intrinsics, near: number, far: number): number[] {
  const { fx, fy, cx, cy, width: w, height: h } = k;
  return [
    (2 * fx) / w, 0, 1 - (2 * cx) / w, 0,
    0, (2 * fy) / h, (2 * cy) / h - 1, 0,
    0, 0, -(far + near) / (far - near), (-2 * far * near) / (far - near),
    0, 0, -1, 0,
  ];
}

/** OpenCV camera frame (y down, z forward) to OpenGL camera frame (y up, -z forward): flip y and z. */
export const OPENCV_TO_OPENGL: readonly number[] = [1, 0, 0, 0, -1, 0, 0, 0, -1];
