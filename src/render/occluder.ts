/**
 * A depth-only head: invisible, but it hides whatever lies behind the head (the far temple of a pair of
 * glasses, the back of a hat brim). An ellipsoid fitted to the tracked face: its sides follow the measured
 * face width at ear level, its front stays behind the eyes so lenses and bridge are never cut.
 */
import { Mesh, MeshBasicMaterial, SphereGeometry } from 'three';

/** Ellipsoid in canonical-face millimetres (x to the subject's left, y up, z out of the face). */
export const HEAD_ELLIPSOID = {
  centre: { x: 0, y: 15, z: -47 },
  /** Semi-axes: half the head's breadth, half its height, half its length. */
  radii: { x: 76, y: 110, z: 93 },
} as const;

export function createOccluderMaterial(): MeshBasicMaterial {
  const material = new MeshBasicMaterial({ colorWrite: false });
  material.depthWrite = true;
  return material;
}

/** A unit-sphere mesh; `fitHeadOccluder` scales and places it. Render it before the items (renderOrder). */
export function createHeadOccluder(): Mesh {
  const mesh = new Mesh(new SphereGeometry(1, 32, 24), createOccluderMaterial());
  mesh.name = 'tryon-head-occluder';
  mesh.renderOrder = -1;
  mesh.matrixAutoUpdate = false;
  return mesh;
}
