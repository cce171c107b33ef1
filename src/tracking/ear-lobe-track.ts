/**
 * This shopper's ear lobes in the head's own frame, from the lobes found on the image frame after frame
 * (`findFaceEarLobes`). A lobe is part of the head: once measured where it stands out (a frontal or a
 * near-side view), it follows the head at any pose, also where the image no longer shows it (a turned
 * head's far ear, a hand over it).
 *
 * Each found piercing is back-projected to the depth of the head model's lobe under the frame's pose (the
 * image gives where along the ray, the model how deep), taken into the head's frame (canonical-face mm, as
 * the head model's anchors) and kept per side; the estimate is the per-axis median of the last
 * `EAR_LOBE_WINDOW` of them. A lobe on an ear turned away from the camera is not taken (its outline is the
 * head's, not the ear's).
 */
import { backProject } from '../math/camera.js';
import { median } from '../math/median.js';
import { applyMat3, transpose3 } from '../math/rotation.js';
import { add3, scale3, sub3 } from '../math/vec.js';
import type { Intrinsics, Pose, Vec3 } from '../math/types.js';
import type { EarSideName, FaceEarLobes } from './ear-lobes.js';

/** How many found lobes a side's median is taken over. */
export const EAR_LOBE_WINDOW = 15;

/**
 * The search runs on every frame for this many searched frames after a reset, then on every
 * `EAR_LOBE_LATER_EVERY`-th: the lobes are part of the head, so once measured they change only when the
 * shopper does, and the search's 1-4 ms a frame is spent where it tells something.
 */
export const EAR_LOBE_FULL_RATE_FRAMES = 30;
export const EAR_LOBE_LATER_EVERY = 10;

/**
 * An ear counts as seen while its outward side normal is turned away from the camera's axis by at most
 * this much (sine of 8 degrees). Beyond, the far ear's outline is the cheek's: on a head rendered turned
 * 15 degrees (test/browser/turned-head.test.js) the far lobe is hidden and the search found an outline
 * 24 mm from it.
 */
const MIN_FACING = -Math.sin((8 * Math.PI) / 180);

/** The head model's lobes (canonical mm, x to the subject's left): the depth the image lobes are placed at. */
export interface EarLobeModel {
  readonly right: Vec3;
  readonly left: Vec3;
}

export interface EarLobesLocal {
  readonly right: Vec3 | null;
  readonly left: Vec3 | null;
}

export class EarLobeTrack {
  private readonly found: Record<EarSideName, Vec3[]> = { right: [], left: [] };
  private searchedFrames = 0;

  constructor(private readonly model: EarLobeModel) {}

  /** Adds the lobes found on one frame, placed with the frame's smoothed pose and face scale. */
  add(lobes: FaceEarLobes, pose: Pose, modelScale: number, k: Intrinsics): void {
    this.searchedFrames++;
    const R = pose.rotation, t = pose.translation;
    for (const side of ['right', 'left'] as const) {
      const seen = lobes[side];
      if (!seen) continue;
      const p = add3(applyMat3(R, scale3(this.model[side], modelScale)), t);
      if (!(p.z > 0)) continue;
      // The ear's outward normal (the head's +x for the left ear, -x for the right: a rotation column)
      // against the camera's viewing axis: the yaw towards or away from that ear. Along the axis, not towards
      // the camera's centre: a frontal face's outline shows both ears at any distance.
      const facing = -(side === 'left' ? 1 : -1) * R[6]!;
      if (facing < MIN_FACING) continue;
      // Into the head's frame: R transposed, then canonical units.
      const local = scale3(applyMat3(transpose3(R), sub3(backProject(k, seen.piercing, p.z), t)), 1 / modelScale);
      const list = this.found[side];
      list.push(local);
      if (list.length > EAR_LOBE_WINDOW) list.shift();
    }
  }

  /** Per side, the median lobe so far (canonical mm in the head's frame), or null before one was found. */
  current(): EarLobesLocal {
    return { right: medianPoint(this.found.right), left: medianPoint(this.found.left) };
  }

  get empty(): boolean {
    return this.found.right.length === 0 && this.found.left.length === 0;
  }

  /** Frames whose search results were added since the last reset (found or not). */
  get searched(): number {
    return this.searchedFrames;
  }

  /** Whether the frame numbered `frameNumber` (any running count) should be searched: every frame at first, then every `EAR_LOBE_LATER_EVERY`-th. */
  wants(frameNumber: number): boolean {
    return this.searchedFrames < EAR_LOBE_FULL_RATE_FRAMES || frameNumber % EAR_LOBE_LATER_EVERY === 0;
  }

  /** Forget the lobes (another shopper, another photo). */
  reset(): void {
    this.found.right = [];
    this.found.left = [];
    this.searchedFrames = 0;
  }
}

function medianPoint(points: readonly Vec3[]): Vec3 | null {
  if (points.length === 0) return null;
  return { x: median(points.map((p) => p.x)), y: median(points.map((p) => p.y)), z: median(points.map((p) => p.z)) };
}
