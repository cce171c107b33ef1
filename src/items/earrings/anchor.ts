/**
 * Where an earring hangs: the piercing at each ear lobe of the generic head model (`headAnchor`, the lowest
 * point of each ear, placed by the tracked face's pose and scale) plus the spec's piercing offset, with the
 * head's orientation: the earring frame in the scene (mm, y up). Pure: tested in Node.
 */
import { Matrix4 } from 'three';
import { headAnchorLocal, headPointToCamera, type FaceState, type Vec3 } from '../../plugin.js';
import type { EarSide } from './spec.js';

type AnchorFace = Pick<FaceState, 'pose' | 'modelScale'>;

/** The piercing in the OpenCV camera frame (mm): x right, y down, z forward. */
export function piercingCamera(face: AnchorFace, side: EarSide, piercing: Vec3): Vec3 {
  // The offset is physical (mm on this shopper's ear), the lobe scales with the head.
  const lobe = headAnchorLocal(side === 'left' ? 'earLobeLeft' : 'earLobeRight');
  const s = face.modelScale;
  const sx = side === 'left' ? 1 : -1;
  const local = { x: lobe.x + (sx * piercing.x) / s, y: lobe.y + piercing.y / s, z: lobe.z + piercing.z / s };
  return headPointToCamera(face, local);
}

/**
 * The earring frame in the scene: origin at the piercing, axes the head's (x to the subject's left, y up,
 * z out of the face), OpenCV to OpenGL flip included. No scaling: earrings keep their real size.
 */
export function earringFrame(face: AnchorFace, side: EarSide, piercing: Vec3, out = new Matrix4()): Matrix4 {
  const p = piercingCamera(face, side, piercing);
  const r = face.pose.rotation;
  return out.set(
    r[0]!, r[1]!, r[2]!, p.x,
    -r[3]!, -r[4]!, -r[5]!, -p.y,
    -r[6]!, -r[7]!, -r[8]!, -p.z,
    0, 0, 0, 1,
  );
}
