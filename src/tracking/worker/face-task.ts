/**
 * The face task: FaceLandmarker (478 landmarks with the iris points), VIDEO mode, one face; landmarks in
 * source pixels, each face's horizontal iris edges fitted on the frame (the iris scale's ruler), and its
 * ear lobes found on the frame when an item asks.
 */
import { FaceLandmarker } from '@mediapipe/tasks-vision';
import { landmarkToPixel } from '../../math/camera.js';
import { findFaceEarLobes } from '../ear-lobes.js';
import { fitFaceIrises } from '../iris-edges.js';
import type { TrackedFace } from '../protocol.js';
import type { FramePixels } from './frame-pixels.js';
import { createTask, type WasmRuntime } from './runtime.js';

export interface FaceTaskOptions {
  minFaceDetectionConfidence: number;
  minFacePresenceConfidence: number;
}

export class FaceTask {
  private constructor(private readonly landmarker: FaceLandmarker, readonly modelUrl: string) {}

  static async create(rt: WasmRuntime, modelUrl: string, model: Uint8Array, options: FaceTaskOptions): Promise<FaceTask> {
    const landmarker = await createTask(rt, modelUrl, (files) => FaceLandmarker.createFromOptions(files, {
      baseOptions: { modelAssetBuffer: model, delegate: 'CPU' },
      runningMode: 'VIDEO',
      numFaces: 1,
      minFaceDetectionConfidence: options.minFaceDetectionConfidence,
      minFacePresenceConfidence: options.minFacePresenceConfidence,
      minTrackingConfidence: options.minFacePresenceConfidence,
    }));
    return new FaceTask(landmarker, modelUrl);
  }

  run(frame: FramePixels, timestamp: number, irisEdges: boolean, earLobes = false): TrackedFace[] {
    const { width, height } = frame;
    const result = this.landmarker.detectForVideo(frame.source, timestamp);
    const faces: TrackedFace[] = [];
    for (const lm of result.faceLandmarks) {
      const out = new Float32Array(lm.length * 3);
      lm.forEach((p, i) => { out[i * 3] = landmarkToPixel(p.x, width); out[i * 3 + 1] = landmarkToPixel(p.y, height); out[i * 3 + 2] = p.z * width; });
      const tracked: TrackedFace = { landmarks: out };
      // Landmarks are in pixels with pixel centres at integers (landmarkToPixel): pixel (i, j)'s centre is (i, j).
      if (irisEdges && lm.length >= 478) tracked.iris = fitFaceIrises(out, width, height, (box) => frame.eyePixels(box), 0);
      if (earLobes && lm.length >= 478) tracked.earLobes = findFaceEarLobes(out, width, height, (box) => frame.boxPixels(box));
      faces.push(tracked);
    }
    return faces;
  }

  close(): void {
    this.landmarker.close();
  }
}
