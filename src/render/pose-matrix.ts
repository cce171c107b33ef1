/** Converting metric poses (OpenCV camera frame) to three.js matrices in the stage's scene frame. */
import { Matrix4 } from 'three';
import type { Pose, Vec3 } from '../math/types.js';

/**
 * The scene matrix of an object whose local frame is the pose's model frame, offset by `local` (mm, in the
 * model frame): OpenCV to OpenGL flip, then [R | t], then the local translation. No scaling: items keep
 * their real size whatever the face's scale.
 */
export function poseToMatrix(pose: Pose, local: Vec3 = { x: 0, y: 0, z: 0 }, out = new Matrix4()): Matrix4 {
  const r = pose.rotation;
  const t = pose.translation;
  const px = r[0]! * local.x + r[1]! * local.y + r[2]! * local.z + t.x;
  const py = r[3]! * local.x + r[4]! * local.y + r[5]! * local.z + t.y;
  const pz = r[6]! * local.x + r[7]! * local.y + r[8]! * local.z + t.z;
  // Rows 2 and 3 negated: OpenCV (y down, z forward) to OpenGL (y up, -z forward).
  return out.set(
    r[0]!, r[1]!, r[2]!, px,
    -r[3]!, -r[4]!, -r[5]!, -py,
    -r[6]!, -r[7]!, -r[8]!, -pz,
    0, 0, 0, 1,
  );
}

/** A point of the OpenCV camera frame (mm) in the scene frame (OpenGL: y and z negated). */
export function pointToScene(p: Vec3): Vec3 {
  return { x: p.x, y: -p.y, z: -p.z };
}
