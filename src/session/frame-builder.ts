/**
 * The frame builder: turns a tracker result into the read-only FrameState every item sees (the face gated,
 * posed and scaled; the hands with ids and metric poses; the mask and body pose when asked), and decides
 * the tracking state of the items' target. Pure apart from its filters' memory: no DOM, no worker.
 */
import type { TrackingState } from '../core/events.js';
import type { BodyState, FaceState, FrameState, HandScaleInfo, IntrinsicsSource, ScaleInfo, SegmentationMask, ShopperMeasurements } from '../core/frame-state.js';
import type { Intrinsics, Vec2, Vec3 } from '../math/types.js';
import type { EarLobeTrack } from '../tracking/ear-lobe-track.js';
import { FaceStateBuilder, PRIOR_FACE_SCALE_ERROR } from '../tracking/face-state.js';
import { gateFace, type FaceGateOptions } from '../tracking/face-gate.js';
import { HandTracker } from '../tracking/hand/hand-tracks.js';
import type { TrackerResult } from '../tracking/protocol.js';
import type { ResolvedNeeds } from './tracker-host.js';

/** The frame's scale when the face scale is an average adult's (`FaceStateBuilder.scaleFromPrior`). */
const FACE_PRIOR_SCALE_INFO: ScaleInfo = Object.freeze({ source: 'prior', expectedError: PRIOR_FACE_SCALE_ERROR });

/** Consecutive tracked frames before a newly found face is shown. */
export const FACE_CONFIRM_FRAMES = 3;

export interface FrameInputs {
  intrinsics: Intrinsics;
  intrinsicsSource: IntrinsicsSource;
  irisDiameterMm: number;
  scale: ScaleInfo;
  /** A measured hand scale (card, stored profile); the prior without one. */
  handScale?: HandScaleInfo;
  /** What the mounted items need: decides which part's presence the tracking state follows. */
  needs: ResolvedNeeds;
  /** The shopper's tape measurements, passed through to the items. */
  measurements?: ShopperMeasurements;
}

export interface BuiltFrame {
  frame: FrameState;
  tracking: TrackingState;
  /** Why a face detection was not used, when it was not. */
  reason?: string;
  /** The face was lost this frame (fit histories restart). */
  faceLost: boolean;
}

const toPoints = (a: Float32Array): Vec2[] => {
  const out: Vec2[] = [];
  for (let i = 0; i < a.length; i += 3) out.push({ x: a[i]!, y: a[i + 1]! });
  return out;
};

/** MediaPipe's world landmarks (metres) in millimetres. */
const toMillimetres = (a: Float32Array): Vec3[] => {
  const out: Vec3[] = [];
  for (let i = 0; i < a.length; i += 3) out.push({ x: a[i]! * 1000, y: a[i + 1]! * 1000, z: a[i + 2]! * 1000 });
  return out;
};

export class FrameBuilder {
  private readonly face = new FaceStateBuilder();
  private readonly hands = new HandTracker();
  /** Consecutive frames with a gated face: a face must persist before it is shown. */
  private faceStreak = 0;
  private state: TrackingState = 'idle';

  constructor(private readonly gate: FaceGateOptions = {}) {}

  get tracking(): TrackingState {
    return this.state;
  }

  /** Keep the shopper's ear lobes with `track` (`FaceStateBuilder.useEarLobes`). */
  useEarLobes(track: EarLobeTrack): void {
    this.face.useEarLobes(track);
  }

  /** Whether to ask the tracker for ear lobes on the frame numbered `frameNumber` (`FaceStateBuilder.wantsEarLobes`). */
  wantsEarLobes(frameNumber: number): boolean {
    return this.face.wantsEarLobes(frameNumber);
  }

  /** Forget the face's measured scale and filters (a new source, or a new scale reference). */
  reset(): void {
    this.face.reset();
    this.faceStreak = 0;
  }

  build(result: TrackerResult, inputs: FrameInputs): BuiltFrame {
    const { intrinsics } = inputs;
    const raw = result.hands.map((h) => ({
      landmarks: toPoints(h.landmarks),
      worldLandmarks: toMillimetres(h.worldLandmarks),
      handedness: h.handedness,
      score: h.score,
      ...(h.crop ? { image: h.crop } : {}),
    }));
    // The pose filters run on the tracker's task clock, not on wall-clock time: a still photo's frames are
    // tracked whenever the machine gets to them, and their pose must not depend on it (protocol.ts).
    const filterTime = result.taskTimestamp;
    const hands = this.hands.update(raw, intrinsics, filterTime, inputs.handScale);
    let face: FaceState | null = null;
    let reason: string | undefined;
    const rawFace = result.faces[0];
    if (rawFace) {
      const landmarks = toPoints(rawFace.landmarks);
      const verdict = gateFace(landmarks, result, raw.map((h) => h.landmarks), this.gate);
      if (verdict.ok) {
        try {
          face = this.face.build(landmarks, intrinsics, filterTime, inputs.irisDiameterMm, rawFace.iris, rawFace.earLobes);
        } catch {
          face = null;
        }
      } else {
        reason = verdict.reason;
      }
    }
    // A new face must be seen on FACE_CONFIRM_FRAMES consecutive frames before items use it. The false
    // "faces" the landmarker reports on a raised hand come and go from frame to frame; real faces persist.
    this.faceStreak = face ? this.faceStreak + 1 : 0;
    if (face && this.state !== 'tracking' && this.faceStreak < FACE_CONFIRM_FRAMES) {
      face = null;
      reason = 'unconfirmed';
    }
    const faceLost = !face && this.faceStreak === 0;
    if (faceLost) this.face.lost();
    const segmentation: SegmentationMask | null = result.segmentation
      ? { width: result.segmentation.width, height: result.segmentation.height, data: result.segmentation.data }
      : null;
    const rawBody = result.poses?.[0];
    const body: BodyState | null = rawBody
      ? { landmarks: toPoints(rawBody.landmarks), worldLandmarks: toMillimetres(rawBody.worldLandmarks), visibility: Array.from(rawBody.visibility) }
      : null;
    const frame: FrameState = {
      time: result.timestamp,
      intrinsics,
      intrinsicsSource: inputs.intrinsicsSource,
      // A face whose every frame was turned too far to measure its iris has an average adult's size.
      scale: face && this.face.scaleFromPrior ? FACE_PRIOR_SCALE_INFO : inputs.scale,
      imageSize: { width: result.width, height: result.height },
      face,
      hands,
      segmentation,
      body,
      ...(inputs.measurements ? { measurements: inputs.measurements } : {}),
    };
    // The state follows the face when an item needs one, else the hands; with no item it is idle.
    const found = inputs.needs.face ? face !== null : inputs.needs.hands > 0 ? hands.length > 0 : null;
    const next: TrackingState = found === null ? 'idle' : found ? 'tracking' : this.state === 'tracking' || this.state === 'lost' ? 'lost' : 'searching';
    this.state = next;
    return { frame, tracking: next, ...(reason ? { reason } : {}), faceLost };
  }
}
