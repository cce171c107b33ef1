/**
 * Which frames of a waving hand become calibration views. Each observed frame is accepted or rejected
 * with a stable reason, and the accepted set is steered towards tilt in several directions, because a
 * hand held parallel to the screen leaves the focal length unobservable. Pure: no DOM, tested in Node.
 */
import type { GrayImage, Vec2, Vec3 } from '../math/types.js';
import { DEFAULT_OPENNESS_THRESHOLD, DEFAULT_PLANARITY_THRESHOLD, fitPlane, openness, planarity } from './hand-geometry.js';
import type { HandView } from './solve-intrinsics.js';

export type FrameVerdictReason =
  | 'no-hand'
  | 'low-confidence'
  | 'not-open'
  | 'not-flat'
  | 'motion-blur'
  | 'too-similar';

/** Tilt directions the flow asks for: the hand plane's normal turned that way from facing the camera. */
export type TiltDirection = 'left' | 'right' | 'up' | 'down';
export const TILT_DIRECTIONS: readonly TiltDirection[] = ['left', 'right', 'up', 'down'];

export interface CaptureOptions {
  /** Lowest handedness score accepted (default 0.7). */
  minScore?: number;
  /** Planarity limit of the world landmarks (default: the solver's, 0.2). */
  planarityThreshold?: number;
  /** Openness limit (default: the solver's, 0.78). */
  opennessThreshold?: number;
  /** Fastest landmark motion accepted, in hand lengths per second (default 1.2). */
  maxSpeed?: number;
  /** A new view must differ from every accepted one by this tilt (deg) or this image shift (in hand lengths). Defaults 6 and 0.35. */
  minTiltChangeDeg?: number;
  minShift?: number;
  /** Tilt (deg) from the views' mean orientation that counts as covering a direction (default 12). */
  coverageTiltDeg?: number;
  /**
   * Most views kept (default 120). With 1-3 px landmark noise the focal length's uncertainty falls to about
   * 1 % only after some 90-120 distinct views (docs/calibration-solver.md).
   */
  maxViews?: number;
}

export interface HandObservation {
  /** 21 image landmarks, pixels. */
  landmarks: readonly Vec2[];
  /** 21 world landmarks, metres (MediaPipe). */
  worldLandmarks: readonly Vec3[];
  score: number;
  /** ms */
  time: number;
  /** Grey crop of the frame around the hand, kept with the view for the solver's landmark refinement. */
  image?: GrayImage;
}

export interface FrameVerdict {
  accepted: boolean;
  reason?: FrameVerdictReason;
  /** Tilt of the palm plane from the views' mean orientation, degrees, and the direction it leans. */
  tiltDeg?: number;
  direction?: TiltDirection | 'centre';
}

interface Accepted {
  view: HandView;
  normal: Vec3;
  centre: Vec2;
}

const handLength = (p: readonly Vec2[]) => Math.hypot(p[0]!.x - p[12]!.x, p[0]!.y - p[12]!.y);

function centroid(points: readonly Vec2[]): Vec2 {
  let x = 0, y = 0;
  for (const p of points) { x += p.x; y += p.y; }
  return { x: x / points.length, y: y / points.length };
}

/** Knuckles and wrist: the rigid palm, without the thumb (which sits below the palm plane) and the fingers. */
const PALM = [0, 5, 9, 13, 17];

/** Palm-plane normal in the camera frame, pointing towards the camera (MediaPipe world landmarks follow the camera's axes). */
function planeNormal(world: readonly Vec3[]): Vec3 {
  const [x, y, z] = fitPlane(PALM.map((i) => world[i]!)).normal;
  return z > 0 ? { x: -x, y: -y, z: -z } : { x, y, z };
}

export class CalibrationCapture {
  private readonly accepted: Accepted[] = [];
  private last: { landmarks: readonly Vec2[]; time: number } | null = null;
  private readonly counts = new Map<FrameVerdictReason, number>();
  private readonly o: Required<CaptureOptions>;

  constructor(options: CaptureOptions = {}) {
    this.o = {
      minScore: 0.7,
      planarityThreshold: DEFAULT_PLANARITY_THRESHOLD,
      opennessThreshold: DEFAULT_OPENNESS_THRESHOLD,
      maxSpeed: 1.2,
      minTiltChangeDeg: 6,
      minShift: 0.35,
      coverageTiltDeg: 12,
      maxViews: 120,
      ...options,
    };
  }

  /** Judges one frame; `hand` is null when the tracker found none. */
  observe(hand: HandObservation | null): FrameVerdict {
    const verdict = this.judge(hand);
    if (!verdict.accepted && verdict.reason) this.counts.set(verdict.reason, (this.counts.get(verdict.reason) ?? 0) + 1);
    return verdict;
  }

  private judge(hand: HandObservation | null): FrameVerdict {
    if (!hand || hand.landmarks.length < 21 || hand.worldLandmarks.length < 21) {
      this.last = null;
      return { accepted: false, reason: 'no-hand' };
    }
    const previous = this.last;
    this.last = { landmarks: hand.landmarks, time: hand.time };
    if (hand.score < this.o.minScore) return { accepted: false, reason: 'low-confidence' };
    const normal = planeNormal(hand.worldLandmarks);
    const { tiltDeg, direction } = this.lean(normal, this.reference());
    const base = { tiltDeg, direction };
    if (openness(hand.worldLandmarks) < this.o.opennessThreshold) return { ...base, accepted: false, reason: 'not-open' };
    if (planarity(hand.worldLandmarks) > this.o.planarityThreshold) return { ...base, accepted: false, reason: 'not-flat' };
    const length = handLength(hand.landmarks);
    if (previous && hand.time > previous.time) {
      let moved = 0;
      for (let i = 0; i < 21; i++) moved += Math.hypot(hand.landmarks[i]!.x - previous.landmarks[i]!.x, hand.landmarks[i]!.y - previous.landmarks[i]!.y);
      const speed = moved / 21 / length / ((hand.time - previous.time) / 1000);
      if (speed > this.o.maxSpeed) return { ...base, accepted: false, reason: 'motion-blur' };
    }
    const centre = centroid(hand.landmarks);
    const minCos = Math.cos((this.o.minTiltChangeDeg * Math.PI) / 180);
    const similar = this.accepted.some((a) => {
      const cos = a.normal.x * normal.x + a.normal.y * normal.y + a.normal.z * normal.z;
      const shift = Math.hypot(a.centre.x - centre.x, a.centre.y - centre.y) / length;
      return cos > minCos && shift < this.o.minShift;
    });
    if (similar || this.accepted.length >= this.o.maxViews) return { ...base, accepted: false, reason: 'too-similar' };
    this.accepted.push({
      view: {
        landmarks: hand.landmarks.map((p) => ({ x: p.x, y: p.y })),
        worldLandmarks: hand.worldLandmarks.map((p) => ({ ...p })),
        ...(hand.image ? { image: hand.image } : {}),
      },
      normal,
      centre,
    });
    return { ...base, accepted: true };
  }

  /**
   * The reference orientation tilts are measured from: the mean palm normal of the views taken so far
   * (facing the camera until there are three). Relative tilt is what makes the focal length observable,
   * and it is robust to the tracker's bias in absolute orientation (MediaPipe reports too little tilt).
   */
  private reference(): Vec3 {
    if (this.accepted.length < 3) return { x: 0, y: 0, z: -1 };
    let x = 0, y = 0, z = 0;
    for (const a of this.accepted) { x += a.normal.x; y += a.normal.y; z += a.normal.z; }
    const n = Math.hypot(x, y, z) || 1;
    return { x: x / n, y: y / n, z: z / n };
  }

  /** How far and which way `normal` leans from `ref`. */
  private lean(normal: Vec3, ref: Vec3): { tiltDeg: number; direction: TiltDirection | 'centre' } {
    const cos = normal.x * ref.x + normal.y * ref.y + normal.z * ref.z;
    const tiltDeg = (Math.acos(Math.max(-1, Math.min(1, cos))) * 180) / Math.PI;
    if (tiltDeg < this.o.coverageTiltDeg) return { tiltDeg, direction: 'centre' };
    // Camera frame: x right, y down. A normal leaning towards +x means the hand is turned to the right.
    const dx = normal.x - ref.x * cos;
    const dy = normal.y - ref.y * cos;
    if (Math.abs(dx) >= Math.abs(dy)) return { tiltDeg, direction: dx > 0 ? 'right' : 'left' };
    return { tiltDeg, direction: dy > 0 ? 'down' : 'up' };
  }

  /** Accepted views, oldest first, ready for `solveIntrinsics`. */
  get views(): HandView[] {
    return this.accepted.map((a) => a.view);
  }

  /** How many accepted views lean each way by at least `coverageTiltDeg`. */
  coverage(): Record<TiltDirection, number> {
    const out: Record<TiltDirection, number> = { left: 0, right: 0, up: 0, down: 0 };
    const ref = this.reference();
    for (const a of this.accepted) {
      const { direction } = this.lean(a.normal, ref);
      if (direction !== 'centre') out[direction]++;
    }
    return out;
  }

  /** The direction the shopper should tilt next: the least covered one. */
  nextDirection(): TiltDirection {
    const c = this.coverage();
    return TILT_DIRECTIONS.reduce((best, d) => (c[d] < c[best] ? d : best), TILT_DIRECTIONS[0]!);
  }

  /** Rejection counts by reason, for the "could not converge because..." message. */
  rejections(): Partial<Record<FrameVerdictReason, number>> {
    return Object.fromEntries(this.counts) as Partial<Record<FrameVerdictReason, number>>;
  }
}
