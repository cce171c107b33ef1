/**
 * The segmentation task: ImageSegmenter with the selfie model (selfie_segmentation.tflite), VIDEO mode,
 * confidence mask only (no category mask). The model has one class, "selfie": its confidence mask is the
 * person's confidence, 1 on the person and 0 on the background (its category mask would read the other
 * way round: 0 = person, 255 = background). The mask comes back as bytes with 255 = person, at the
 * frame's resolution when its long side is at most 512 px, else at the size that brings the long side to
 * 512 (a larger frame is scaled down before it is segmented; the `SegmentationMask` of ../protocol.ts),
 * in a fresh buffer the dispatcher transfers to the page.
 */
import { ImageSegmenter, type MPMask } from '@mediapipe/tasks-vision';
import type { SegmentationMask } from '../protocol.js';
import { maskSize, maskToBytes } from './mask-bytes.js';
import type { FramePixels } from './frame-pixels.js';
import { createTask, type WasmRuntime } from './runtime.js';

export class SegmentationTask {
  private constructor(private readonly segmenter: ImageSegmenter, readonly modelUrl: string, private readonly personIndex: number) {}

  static async create(rt: WasmRuntime, modelUrl: string, model: Uint8Array): Promise<SegmentationTask> {
    const segmenter = await createTask(rt, modelUrl, (files) => ImageSegmenter.createFromOptions(files, {
      baseOptions: { modelAssetBuffer: model, delegate: 'CPU' },
      runningMode: 'VIDEO',
      outputConfidenceMasks: true,
      outputCategoryMask: false,
    }));
    // The selfie model's one label is "selfie" (mask 0); a multi-class model that names "person" (e.g.
    // DeepLab's) gives that class's mask.
    const person = segmenter.getLabels().findIndex((l) => /^(person|selfie)$/i.test(l));
    return new SegmentationTask(segmenter, modelUrl, Math.max(0, person));
  }

  run(frame: FramePixels, timestamp: number): SegmentationMask | null {
    let mask: SegmentationMask | null = null;
    // A frame larger than the mask is segmented at the mask's size (the model sees 256 x 256 anyway):
    // MediaPipe then makes the mask at that size instead of at the frame's (1280x720: ~9 ms instead of ~25).
    const size = maskSize(frame.width, frame.height);
    const input = size.width === frame.width && size.height === frame.height ? frame.source : frame.scaled(size.width, size.height);
    // The masks live only during the callback; the bytes are made (and owned by us) inside it.
    this.segmenter.segmentForVideo(input, timestamp, (result) => {
      const m: MPMask | undefined = result.confidenceMasks?.[this.personIndex];
      if (!m) return;
      mask = { ...size, data: maskToBytes(m.getAsFloat32Array(), m.width, m.height, size.width, size.height) };
    });
    return mask;
  }

  close(): void {
    this.segmenter.close();
  }
}
