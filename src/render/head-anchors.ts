/**
 * Head anchors for item plugins: where a hat's sweatband sits, where an earring hangs, the top of the head.
 * Pure data and arithmetic (src/render/head-model-data.ts, made offline by scripts/head-model-fit.mjs from
 * the generic head model aligned to MediaPipe's canonical face): usable without loading the head mesh.
 *
 * Local points are canonical-face millimetres (x to the subject's left, y up, z out of the face), for the
 * canonical (average adult) head; a shopper's head is that times `face.modelScale`, placed by `face.pose`
 * into the OpenCV camera frame (mm, y down, z forward). docs/head-model.md defines each anchor.
 */
import type { Pose, Vec3 } from '../math/types.js';
import { HAT_LINE, HEAD_ANCHORS, HEAD_BREADTH, HEAD_LENGTH, type HeadAnchorName } from './head-model-data.js';

export type { HeadAnchorName };

/** What the anchors need of a tracked face (a `FaceState` has both). */
export interface HeadPlacement {
  readonly pose: Pose;
  readonly modelScale: number;
}

/** The anchor names, in a stable order. */
export const HEAD_ANCHOR_NAMES: readonly HeadAnchorName[] = Object.freeze(Object.keys(HEAD_ANCHORS) as HeadAnchorName[]);

function anchorData(name: HeadAnchorName): Readonly<Vec3> {
  const p = (HEAD_ANCHORS as Record<string, Readonly<Vec3> | undefined>)[name];
  if (!p) throw new RangeError(`unknown head anchor "${String(name)}" (one of ${HEAD_ANCHOR_NAMES.join(', ')})`);
  return p;
}

/** An anchor of the canonical head, canonical-face mm (multiply by `face.modelScale` for a shopper's head). */
export function headAnchorLocal(name: HeadAnchorName): Vec3 {
  const p = anchorData(name);
  return { x: p.x, y: p.y, z: p.z };
}

/** A canonical-face point (mm) scaled by `modelScale` and placed by `pose`: OpenCV camera frame, mm. */
export function headPointToCamera(face: HeadPlacement, local: Readonly<Vec3>): Vec3 {
  const m = face.pose.rotation;
  const t = face.pose.translation;
  const s = face.modelScale;
  const x = local.x * s, y = local.y * s, z = local.z * s;
  return {
    x: m[0]! * x + m[1]! * y + m[2]! * z + t.x,
    y: m[3]! * x + m[4]! * y + m[5]! * z + t.y,
    z: m[6]! * x + m[7]! * y + m[8]! * z + t.z,
  };
}

function rotate(face: HeadPlacement, d: Readonly<Vec3>): Vec3 {
  const m = face.pose.rotation;
  return { x: m[0]! * d.x + m[1]! * d.y + m[2]! * d.z, y: m[3]! * d.x + m[4]! * d.y + m[5]! * d.z, z: m[6]! * d.x + m[7]! * d.y + m[8]! * d.z };
}

/** An anchor of this shopper's head in the OpenCV camera frame (mm). */
export function headAnchor(face: HeadPlacement, name: HeadAnchorName): Vec3 {
  return headPointToCamera(face, anchorData(name));
}

/** The hat line (where a hat's sweatband sits) in some frame, mm. */
export interface HatLine {
  /** Centre of the hat-line ellipse. */
  centre: Vec3;
  /** Unit axes of the ellipse: `axisX` along the breadth (to the subject's left), `axisZ` along the length (to the front). */
  axisX: Vec3;
  axisZ: Vec3;
  /** Unit normal of the hat line's plane, pointing to the top of the head. */
  normal: Vec3;
  /** Semi-axes of the ellipse, mm: half the head's breadth and half its length at the hat line. */
  semiAxes: { breadth: number; length: number };
  /** Length of the hat line (its outer loop): the head circumference a hat size is, mm. */
  perimeter: number;
  /** The hat line's outer loop, 24 points by angle around the centre (from +axisX towards +axisZ). */
  loop: Vec3[];
}

/** The canonical head's hat line, canonical-face mm (multiply lengths by `face.modelScale`). */
export function hatLineLocal(): HatLine {
  const v = (p: Readonly<Vec3>): Vec3 => ({ x: p.x, y: p.y, z: p.z });
  return {
    centre: v(HAT_LINE.centre), axisX: v(HAT_LINE.axisX), axisZ: v(HAT_LINE.axisZ), normal: v(HAT_LINE.normal),
    semiAxes: { ...HAT_LINE.semiAxes }, perimeter: HAT_LINE.perimeter, loop: HAT_LINE.loop.map(v),
  };
}

/** This shopper's hat line in the OpenCV camera frame (mm): scaled by `modelScale`, placed by `pose`. */
export function hatLine(face: HeadPlacement): HatLine {
  const s = face.modelScale;
  return {
    centre: headPointToCamera(face, HAT_LINE.centre),
    axisX: rotate(face, HAT_LINE.axisX),
    axisZ: rotate(face, HAT_LINE.axisZ),
    normal: rotate(face, HAT_LINE.normal),
    semiAxes: { breadth: HAT_LINE.semiAxes.breadth * s, length: HAT_LINE.semiAxes.length * s },
    perimeter: HAT_LINE.perimeter * s,
    loop: HAT_LINE.loop.map((p) => headPointToCamera(face, p)),
  };
}

/**
 * The head's breadth, length (mm, at the hat line) and circumference (the hat line's length) for a
 * `modelScale` (1: the canonical average adult head). An estimate from the face's size: heads of one face
 * size vary by a few centimetres of circumference.
 */
export function headSize(modelScale = 1): { breadth: number; length: number; circumference: number } {
  return { breadth: HEAD_BREADTH * modelScale, length: HEAD_LENGTH * modelScale, circumference: HAT_LINE.perimeter * modelScale };
}
