import { DoubleSide, MeshBasicMaterial } from 'three';

/**
 * The material of every occluder: writes depth, no colour, both sides. A mesh with it (and a negative
 * `renderOrder`, drawn first) hides whatever of an item lies behind it while the camera image shows through.
 */
export function createOccluderMaterial(): MeshBasicMaterial {
  const material = new MeshBasicMaterial({ colorWrite: false, side: DoubleSide });
  material.depthWrite = true;
  return material;
}
