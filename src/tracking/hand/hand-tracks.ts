/**
 * Turns the tracking worker's raw hands into the HandState items receive: stable ids from frame to frame,
 * a steady handedness, the metric pose from PnP of the world landmarks scaled by the hand's scale
 * (`solveHandPose`), smoothed with One Euro filters, and the joints on the landmarks' rays.
 *
 * Ids: each frame's hands are matched to the live tracks by the distance of their palm centre from the
 * track's predicted palm centre (constant velocity), in units of the track's palm size in the image, plus a
 * penalty when the handedness disagrees, under a gate; the matching of least total cost wins (exhaustive for
 * the few hands a frame has). An unmatched hand starts a new track with a new id; a track not seen for
 * more than `maxMissedFrames` frames is forgotten, so a hand that comes back later gets a new id.
 *
 * Smoothing: the image position of the hand's centre (px), its depth (mm, per unit scale) and its rotation
 * (a quaternion, sign kept continuous) have their own One Euro filters: the image position is well
 * measured and must not lag the hand seen in the video; the depth, from the hand's apparent size, is the
 * noisiest (1 px of landmark noise moves it by several mm at arm's length) and is smoothed most. A new
 * track starts its filters fresh.
 */
import type { HandScaleInfo, HandState } from '../../core/frame-state.js';
import { backProject, projectPoint } from '../../math/camera.js';
import { OneEuroFilter, type OneEuroOptions } from '../../math/one-euro.js';
import { mat3FromQuaternion, quaternionFromMat3 } from '../../math/rotation.js';
import type { GrayImage, Intrinsics, Pose, Vec2, Vec3 } from '../../math/types.js';
import { handJoints, jointsOnRays, palmSizePx, solveHandPose, type HandPoseOptions } from './hand-pose.js';
import { HAND_PALM } from './landmarks.js';
import { median } from '../../math/median.js';
import { WORLD_VIEW_ERROR, worldPalmMm, worldSizeCorrection } from './world-size.js';

/**
 * The scale prior: MediaPipe's world landmarks are an average hand (factor 1). Adult hand length (ANSUR
 * II, Gordon et al. 2014, "2012 Anthropometric Survey of U.S. Army Personnel", NATICK/TR-15/007): men
 * 193.6 +/- 9.8 mm, women 180.1 +/- 9.4 mm. Over adults of both sexes (an even mix) that is 186.9 mm with
 * a standard deviation of sqrt((9.8^2 + 9.4^2) / 2 + 6.75^2) = 11.7 mm, 6.3 %; rounded up to 7 % for
 * MediaPipe's average hand not being exactly that mean. Lengths and depths under the prior carry this
 * error (one sigma).
 */
export const HAND_SCALE_PRIOR: Readonly<HandScaleInfo> = Object.freeze({ source: 'prior', factor: 1, expectedError: 0.07 });

/** One hand as the session receives it from the worker (world landmarks already converted to mm). */
export interface RawHand {
  /** 21 image landmarks, source pixels. */
  landmarks: readonly Vec2[];
  /** 21 world landmarks, millimetres (the worker's metres times 1000). */
  worldLandmarks: readonly Vec3[];
  handedness: 'Left' | 'Right';
  score: number;
  image?: GrayImage;
}

export interface HandSmoothingOptions {
  /** The hand centre's image position, px (default minCutoff 1.5 Hz, beta 0.01). */
  image?: OneEuroOptions;
  /** The hand centre's depth, mm at unit scale (default minCutoff 0.5 Hz, beta 0.004). */
  depth?: OneEuroOptions;
  /** The rotation quaternion (default minCutoff 1 Hz, beta 0.3). */
  rotation?: OneEuroOptions;
}

export interface HandTrackerOptions {
  /** A track unseen for more than this many frames is forgotten (default 5). */
  maxMissedFrames?: number;
  /** Largest palm-centre distance from the prediction that continues a track, in palm sizes (default 3). */
  gate?: number;
  /** Cost added when the handedness disagrees with the track's, in palm sizes (default 1). */
  handednessPenalty?: number;
  smoothing?: HandSmoothingOptions;
  /** Passed to `solveHandPose` (the previous pose is the tracker's own). */
  pose?: Omit<HandPoseOptions, 'previous'>;
}

interface Track {
  id: number;
  /** > 0: 'Right', < 0: 'Left'; clamped to +/- HANDEDNESS_VOTES. */
  vote: number;
  centre: Vec2;
  /** px per ms */
  velocity: Vec2;
  size: number;
  time: number;
  missed: number;
  imageFilter: OneEuroFilter;
  depthFilter: OneEuroFilter;
  rotationFilter: OneEuroFilter;
  lastQuaternion: [number, number, number, number] | null;
  /** The last unsmoothed pose at unit scale (translation divided by the factor the world landmarks took). */
  rawUnit: Pose | null;
  /** The world palm's size (worldPalmMm) of the last frames, for the world-size correction. */
  worldPalms: number[];
}

/** Frames whose world palm sizes the correction takes the median of (half a second at 30 fps). */
const WORLD_PALM_FRAMES = 15;

/** How many frames of the other label it takes to flip a track's handedness from a settled one. */
const HANDEDNESS_VOTES = 6;

/** The palm centre (mean of the six palm points) in the image. */
export function palmCentre(landmarks: readonly Vec2[]): Vec2 {
  let x = 0, y = 0;
  for (const i of HAND_PALM) { x += landmarks[i]!.x; y += landmarks[i]!.y; }
  return { x: x / HAND_PALM.length, y: y / HAND_PALM.length };
}

/**
 * The assignment of rows (observations) to columns (tracks) of least total cost, each row matched to at
 * most one column and a row left unmatched at the cost `unmatched`; pairs at or above the gate are never
 * matched. Exhaustive (a frame has a handful of hands); greedy beyond 6 rows.
 */
export function assign(cost: readonly (readonly number[])[], gate: number): (number | null)[] {
  const rows = cost.length;
  const cols = rows ? cost[0]!.length : 0;
  const result: (number | null)[] = new Array(rows).fill(null);
  if (rows > 6 || cols > 8) {
    const pairs: [number, number, number][] = [];
    for (let r = 0; r < rows; r++) for (let c = 0; c < cols; c++) if (cost[r]![c]! < gate) pairs.push([cost[r]![c]!, r, c]);
    pairs.sort((a, b) => a[0] - b[0]);
    const usedC = new Set<number>();
    for (const [, r, c] of pairs) if (result[r] === null && !usedC.has(c)) { result[r] = c; usedC.add(c); }
    return result;
  }
  let best = Infinity;
  const current: (number | null)[] = new Array(rows).fill(null);
  const used = new Array<boolean>(cols).fill(false);
  const search = (r: number, total: number) => {
    if (total >= best) return;
    if (r === rows) { best = total; result.splice(0, rows, ...current); return; }
    for (let c = 0; c < cols; c++) {
      const v = cost[r]![c]!;
      if (used[c] || !(v < gate)) continue;
      used[c] = true; current[r] = c;
      search(r + 1, total + v);
      used[c] = false; current[r] = null;
    }
    search(r + 1, total + gate);
  };
  search(0, 0);
  return result;
}

export class HandTracker {
  private tracks: Track[] = [];
  private nextId = 1;
  private readonly maxMissed: number;
  private readonly gate: number;
  private readonly penalty: number;
  private readonly smoothing: Required<HandSmoothingOptions>;
  private readonly poseOptions: Omit<HandPoseOptions, 'previous'>;

  constructor(options: HandTrackerOptions = {}) {
    this.maxMissed = options.maxMissedFrames ?? 5;
    this.gate = options.gate ?? 3;
    this.penalty = options.handednessPenalty ?? 1;
    const s = options.smoothing ?? {};
    this.smoothing = {
      image: { minCutoff: 1.5, beta: 0.01, ...s.image },
      depth: { minCutoff: 0.5, beta: 0.004, ...s.depth },
      rotation: { minCutoff: 1, beta: 0.3, ...s.rotation },
    };
    this.poseOptions = options.pose ?? {};
  }

  /** Forgets every track (the next hands get new ids and fresh filters). */
  reset(): void {
    this.tracks = [];
  }

  /** The ids of the live tracks (seen within the last `maxMissedFrames` frames). */
  get liveIds(): number[] {
    return this.tracks.map((t) => t.id);
  }

  /**
   * One frame's hands in, their states out (in the input's order).
   *
   * @param rawHands the frame's hands, world landmarks in mm
   * @param k the intrinsics in force for this frame's resolution
   * @param timestampMs the frame's time, ms (monotonic)
   * @param scale the hands' scale in force: a measured one ('card', 'profile'), or the prior by default
   */
  update(rawHands: readonly RawHand[], k: Intrinsics, timestampMs: number, scale: Readonly<HandScaleInfo> = HAND_SCALE_PRIOR): HandState[] {
    const hands = rawHands.filter((h) => h.landmarks.length >= 21 && h.worldLandmarks.length >= 21);
    const centres = hands.map((h) => palmCentre(h.landmarks));
    const sizes = hands.map((h) => Math.max(palmSizePx(h.landmarks), 1));
    const cost = hands.map((h, r) => this.tracks.map((t) => {
      // Time can step back once when a new tracker worker's clock starts (its still clock behind the old one's):
      // predict no motion then rather than motion backwards.
      const dt = Math.max(0, timestampMs - t.time);
      const px = t.centre.x + t.velocity.x * dt;
      const py = t.centre.y + t.velocity.y * dt;
      const d = Math.hypot(centres[r]!.x - px, centres[r]!.y - py) / Math.max(t.size, sizes[r]!);
      const agrees = (h.handedness === 'Right') === (t.vote > 0);
      return d + (agrees ? 0 : this.penalty);
    }));
    const match = assign(cost, this.gate);
    const seen = new Set<Track>();
    const states: HandState[] = hands.map((h, r) => {
      const c = match[r];
      let track = c === null || c === undefined ? undefined : this.tracks[c];
      if (!track) {
        track = this.newTrack(h, centres[r]!, sizes[r]!, timestampMs);
        this.tracks.push(track);
      } else {
        const dt = timestampMs - track.time;
        if (dt > 0) {
          const vx = (centres[r]!.x - track.centre.x) / dt;
          const vy = (centres[r]!.y - track.centre.y) / dt;
          // Light smoothing of the velocity: it only predicts where to look.
          track.velocity = { x: 0.5 * track.velocity.x + 0.5 * vx, y: 0.5 * track.velocity.y + 0.5 * vy };
        }
        track.centre = centres[r]!;
        track.size = sizes[r]!;
        track.time = timestampMs;
        track.vote = Math.max(-HANDEDNESS_VOTES, Math.min(HANDEDNESS_VOTES, track.vote + (h.handedness === 'Right' ? 1 : -1)));
        if (track.vote === 0) track.vote = h.handedness === 'Right' ? 1 : -1;
      }
      track.missed = 0;
      seen.add(track);
      return this.state(track, h, k, timestampMs, scale);
    });
    for (const t of this.tracks) {
      if (seen.has(t)) continue;
      t.missed++;
      t.velocity = { x: t.velocity.x * 0.5, y: t.velocity.y * 0.5 };
    }
    this.tracks = this.tracks.filter((t) => t.missed <= this.maxMissed);
    return states;
  }

  private newTrack(h: RawHand, centre: Vec2, size: number, time: number): Track {
    return {
      id: this.nextId++,
      vote: h.handedness === 'Right' ? HANDEDNESS_VOTES / 2 : -HANDEDNESS_VOTES / 2,
      centre,
      velocity: { x: 0, y: 0 },
      size,
      time,
      missed: 0,
      imageFilter: new OneEuroFilter(this.smoothing.image),
      depthFilter: new OneEuroFilter(this.smoothing.depth),
      rotationFilter: new OneEuroFilter(this.smoothing.rotation),
      lastQuaternion: null,
      rawUnit: null,
      worldPalms: [],
    };
  }

  private state(track: Track, h: RawHand, k: Intrinsics, time: number, scale: Readonly<HandScaleInfo>): HandState {
    // The world landmarks are brought to the average hand's palm (MediaPipe's world hand changes size with
    // the view: world-size.ts), by the median of the track's recent frames, then take the hand's factor.
    const palm = worldPalmMm(h.worldLandmarks);
    if (Number.isFinite(palm)) {
      track.worldPalms.push(palm);
      if (track.worldPalms.length > WORLD_PALM_FRAMES) track.worldPalms.shift();
    }
    const correction = track.worldPalms.length ? worldSizeCorrection(median(track.worldPalms)) : 1;
    const factor = scale.factor * correction;
    const previous = track.rawUnit
      ? { rotation: track.rawUnit.rotation, translation: { x: track.rawUnit.translation.x * factor, y: track.rawUnit.translation.y * factor, z: track.rawUnit.translation.z * factor } }
      : null;
    const solved = solveHandPose(h.landmarks, h.worldLandmarks, k, factor, { ...this.poseOptions, previous });
    let pose: Pose | null = null;
    let joints: Vec3[] | null = null;
    if (solved) {
      const t = solved.pose.translation;
      track.rawUnit = { rotation: solved.pose.rotation, translation: { x: t.x / factor, y: t.y / factor, z: t.z / factor } };
      const uv = projectPoint({ ...k, k1: 0, k2: 0 }, t);
      const fuv = track.imageFilter.filter([uv.x, uv.y], time);
      const fz = track.depthFilter.filter([t.z / factor], time)[0]! * factor;
      let q = quaternionFromMat3(solved.pose.rotation);
      const lq = track.lastQuaternion;
      // q and -q are one rotation: keep the sign continuous so the filter does not swing through 180 degrees.
      if (lq && lq[0] * q[0] + lq[1] * q[1] + lq[2] * q[2] + lq[3] * q[3] < 0) q = [-q[0], -q[1], -q[2], -q[3]];
      track.lastQuaternion = q;
      const fq = track.rotationFilter.filter(q, time);
      const n = Math.hypot(fq[0]!, fq[1]!, fq[2]!, fq[3]!) || 1;
      pose = {
        rotation: mat3FromQuaternion([fq[0]! / n, fq[1]! / n, fq[2]! / n, fq[3]! / n]),
        translation: backProject(k, { x: fuv[0]!, y: fuv[1]! }, fz),
      };
      joints = jointsOnRays(h.landmarks, handJoints(pose, h.worldLandmarks, factor), k);
    }
    const state: HandState = {
      id: track.id,
      handedness: track.vote > 0 ? 'Right' : 'Left',
      score: h.score,
      landmarks: h.landmarks,
      worldLandmarks: h.worldLandmarks,
      pose,
      joints,
      scale: {
        source: scale.source,
        factor: scale.factor,
        expectedError: Math.hypot(scale.expectedError, WORLD_VIEW_ERROR),
        worldSizeCorrection: correction,
      },
    };
    if (h.image) state.image = h.image;
    return state;
  }
}
