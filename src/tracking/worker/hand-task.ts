/**
 * The hand task: HandLandmarker, VIDEO mode, 1 or 2 hands (changed on the running task with `setOptions`);
 * landmarks in source pixels, world landmarks in metres, handedness. While calibrating (hand crops asked
 * for), a hand that was a left one last frame is tracked on the mirrored frame, where it is a right hand
 * (MediaPipe's landmarks of left hands carry a bias every view shares, ../hand-mirror.ts), and its
 * landmarks are mirrored back; each hand gets a grey crop of the frame around it. Items that read the
 * hand's pixels (`handImages`) get a finer crop and no mirroring.
 */
import { HandLandmarker } from '@mediapipe/tasks-vision';
import { landmarkToPixel } from '../../math/camera.js';
import { HAND_CROP_SIDE, HAND_IMAGE_SIDE, grayHandCrop } from '../hand-crop.js';
import { LEFT_HAND_LABEL, MIRROR_PATIENCE_FRAMES, mirrorHandLandmarks, shouldMirrorHand, unmirrorLabel } from '../hand-mirror.js';
import type { TrackedHand } from '../protocol.js';
import type { FramePixels } from './frame-pixels.js';
import { createTask, type WasmRuntime } from './runtime.js';

export interface HandTaskOptions {
  numHands: number;
  minHandDetectionConfidence: number;
}

/** 1 or 2 (MediaPipe takes more, the SDK's items need at most two). */
export function clampNumHands(n: number | undefined): number {
  return n === 2 ? 2 : 1;
}

export class HandTask {
  /** Handedness (unmirrored terms) of the first hand of the last frame, for the mirrored tracking of left hands. */
  private lastLabel: 'Left' | 'Right' | null = null;
  private mirrorMisses = 0;

  private constructor(private readonly landmarker: HandLandmarker, readonly modelUrl: string, private hands: number) {}

  static async create(rt: WasmRuntime, modelUrl: string, model: Uint8Array, options: HandTaskOptions): Promise<HandTask> {
    const numHands = clampNumHands(options.numHands);
    const landmarker = await createTask(rt, modelUrl, (files) => HandLandmarker.createFromOptions(files, {
      baseOptions: { modelAssetBuffer: model, delegate: 'CPU' },
      runningMode: 'VIDEO',
      numHands,
      minHandDetectionConfidence: options.minHandDetectionConfidence,
      minHandPresenceConfidence: options.minHandDetectionConfidence,
      minTrackingConfidence: options.minHandDetectionConfidence,
    }));
    return new HandTask(landmarker, modelUrl, numHands);
  }

  get numHands(): number {
    return this.hands;
  }

  /** Changes how many hands are tracked, on the running task (no new download, no new task). */
  async setNumHands(n: number): Promise<void> {
    const numHands = clampNumHands(n);
    if (numHands === this.hands) return;
    await this.landmarker.setOptions({ numHands });
    this.hands = numHands;
  }

  run(frame: FramePixels, timestamp: number, handCrops: boolean, handImages = false): TrackedHand[] {
    const { width } = frame;
    const mirror = handCrops && shouldMirrorHand(this.lastLabel);
    const result = this.landmarker.detectForVideo(mirror ? frame.mirrored() : frame.source, timestamp);
    // A mirrored frame without a hand keeps the mirroring for a few frames (MIRROR_PATIENCE_FRAMES).
    if (!result.landmarks.length && mirror && ++this.mirrorMisses <= MIRROR_PATIENCE_FRAMES) this.lastLabel = LEFT_HAND_LABEL;
    else this.lastLabel = null;
    if (result.landmarks.length) this.mirrorMisses = 0;
    const out: TrackedHand[] = [];
    result.landmarks.forEach((lm, h) => {
      const world = result.worldLandmarks[h] ?? [];
      const px = new Float32Array(63);
      const w = new Float32Array(63);
      lm.forEach((p, i) => { px[i * 3] = landmarkToPixel(p.x, width); px[i * 3 + 1] = landmarkToPixel(p.y, frame.height); px[i * 3 + 2] = p.z * width; });
      world.forEach((p, i) => { w[i * 3] = p.x; w[i * 3 + 1] = p.y; w[i * 3 + 2] = p.z; });
      const category = result.handedness[h]?.[0];
      let label: 'Left' | 'Right' = category?.categoryName === 'Left' ? 'Left' : 'Right';
      if (mirror) {
        mirrorHandLandmarks(px, w, width);
        label = unmirrorLabel(label);
      }
      if (h === 0) this.lastLabel = label;
      const hand: TrackedHand = { landmarks: px, worldLandmarks: w, handedness: label, score: category?.score ?? 0 };
      // The crop comes from the frame itself (unmirrored).
      if (handCrops || handImages) hand.crop = grayHandCrop(frame.imageData(), px, handImages ? HAND_IMAGE_SIDE : HAND_CROP_SIDE);
      out.push(hand);
    });
    return out;
  }

  close(): void {
    this.landmarker.close();
  }
}
