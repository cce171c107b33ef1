/**
 * A three.js camera that projects exactly like the real camera as laid out on screen. The camera sits at
 * the origin of the OpenGL camera frame (y up, looking down -Z); scene content is placed in that frame in
 * millimetres. For a mirrored (selfie) view the scene root is mirrored in x and the principal point with
 * it, so winding and lighting stay correct (see math/projection.ts).
 */
import type { Object3D, PerspectiveCamera } from 'three';
import { mirrorPrincipalPoint, projectionFromIntrinsics, viewIntrinsics, type ViewLayout } from '../math/projection.js';
import type { Intrinsics } from '../math/types.js';

/** Near and far planes in millimetres: 5 cm to 10 m covers every try-on. */
export const NEAR_MM = 50;
export const FAR_MM = 10000;

/** Sets the camera's projection from K and the element layout; returns the view intrinsics used. */
export function applyIntrinsicsToCamera(camera: PerspectiveCamera, k: Intrinsics, layout: ViewLayout): Intrinsics {
  let view = viewIntrinsics(k, layout);
  if (layout.mirror) view = mirrorPrincipalPoint(view);
  const m = projectionFromIntrinsics(view, NEAR_MM, FAR_MM);
  camera.projectionMatrix.set(...(m as [number, number, number, number, number, number, number, number, number, number, number, number, number, number, number, number]));
  camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
  // Keep three's own fields roughly consistent for code that reads them (helpers, raycasting ignores them).
  camera.near = NEAR_MM;
  camera.far = FAR_MM;
  camera.aspect = layout.width / layout.height;
  camera.fov = (2 * Math.atan(layout.height / 2 / view.fy) * 180) / Math.PI;
  camera.position.set(0, 0, 0);
  camera.quaternion.identity();
  camera.updateMatrixWorld(true);
  return view;
}

/** The scene root's transform for the view: identity, or a mirror in x for the selfie view. */
export function applyMirrorToRoot(root: Object3D, mirror: boolean): void {
  root.scale.set(mirror ? -1 : 1, 1, 1);
  root.updateMatrixWorld(true);
}
