/**
 * The pose task: PoseLandmarker (pose_landmarker_lite.task by default), VIDEO mode, one pose, never with
 * segmentation masks (`outputSegmentationMasks` aborts the wasm module on frames whose width is not a
 * multiple of 4, see the models' MANIFEST; the person mask is the segmentation task's). 33 landmarks in
 * source pixels (pixel centres at integers, like hands), 33 world landmarks in metres, and visibilities.
 */
import { PoseLandmarker } from '@mediapipe/tasks-vision';
import { landmarkToPixel } from '../../math/camera.js';
import type { TrackedPose } from '../protocol.js';
import type { FramePixels } from './frame-pixels.js';
import { createTask, type WasmRuntime } from './runtime.js';

export const POSE_LANDMARKS = 33;

export class PoseTask {
  private constructor(private readonly landmarker: PoseLandmarker, readonly modelUrl: string) {}

  static async create(rt: WasmRuntime, modelUrl: string, model: Uint8Array): Promise<PoseTask> {
    const landmarker = await createTask(rt, modelUrl, (files) => PoseLandmarker.createFromOptions(files, {
      baseOptions: { modelAssetBuffer: model, delegate: 'CPU' },
      runningMode: 'VIDEO',
      numPoses: 1,
      outputSegmentationMasks: false,
    }));
    return new PoseTask(landmarker, modelUrl);
  }

  run(frame: FramePixels, timestamp: number): TrackedPose[] {
    const { width, height } = frame;
    const result = this.landmarker.detectForVideo(frame.source, timestamp);
    return result.landmarks.map((lm, k) => {
      const world = result.worldLandmarks[k] ?? [];
      const px = new Float32Array(POSE_LANDMARKS * 3);
      const w = new Float32Array(POSE_LANDMARKS * 3);
      const visibility = new Float32Array(POSE_LANDMARKS);
      lm.forEach((p, i) => {
        if (i >= POSE_LANDMARKS) return;
        px[i * 3] = landmarkToPixel(p.x, width); px[i * 3 + 1] = landmarkToPixel(p.y, height); px[i * 3 + 2] = p.z * width;
        visibility[i] = p.visibility ?? 0;
      });
      world.forEach((p, i) => { if (i < POSE_LANDMARKS) { w[i * 3] = p.x; w[i * 3 + 1] = p.y; w[i * 3 + 2] = p.z; } });
      return { landmarks: px, worldLandmarks: w, visibility };
    });
  }

  close(): void {
    this.landmarker.close();
  }
}
