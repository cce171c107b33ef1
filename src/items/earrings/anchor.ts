/**
 * Where an earring hangs: the piercing at each ear lobe plus the spec's piercing offset, with the head's
 * orientation: the earring frame in the scene (mm, y up). The lobe is this shopper's, measured on the image
 * (`FaceState.earLobes`), where it has been found; else the generic head model's (`headAnchor`, the lowest
 * point of each ear), which misses real lobes by 7-18 mm. Both are placed by the tracked face's pose and
 * scale. Pure: tested in Node.
 */
import { Matrix4 } from 'three';
import { headAnchorLocal, headPointToCamera, type FaceState, type Vec3 } from '../../plugin.js';
import type { EarSide } from './spec.js';

type AnchorFace = Pick<FaceState, 'pose' | 'modelScale' | 'earLobes'>;

/**
 * How far (canonical mm) a measured lobe may lie from the head model's and still be taken for a lobe: the
 * labelled lobes lie 7-18 mm from it; further is a mistaken outline (a collar, hair, a hand).
 */
export const MAX_LOBE_OFFSET_MM = 30;

/** The lobe an earring hangs from (canonical mm, the head's frame): the measured one when there is a plausible one. */
export function lobeLocal(face: Pick<FaceState, 'earLobes'>, side: EarSide): { point: Vec3; measured: boolean } {
  const model = headAnchorLocal(side === 'left' ? 'earLobeLeft' : 'earLobeRight');
  const seen = face.earLobes?.[side];
  if (seen && Math.hypot(seen.x - model.x, seen.y - model.y, seen.z - model.z) <= MAX_LOBE_OFFSET_MM) return { point: seen, measured: true };
  return { point: model, measured: false };
}

/** The piercing in the OpenCV camera frame (mm): x right, y down, z forward. */
export function piercingCamera(face: AnchorFace, side: EarSide, piercing: Vec3): Vec3 {
  // The offset is physical (mm on this shopper's ear), the lobe scales with the head.
  const lobe = lobeLocal(face, side).point;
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
