/**
 * One frame as the tasks see it: the transferred ImageBitmap, and its pixels read once when a step needs
 * them (light normalisation, the mirrored frame for left hands, hand crops, the iris fit's eye boxes, the
 * ear-lobe search's boxes).
 * Canvases are reused from frame to frame.
 */
import { LIGHT_DEFAULTS, meanLuma, normalizeLight } from '../light.js';
import { eyePixelsOf, type EyePixels } from '../iris-edges.js';
import type { LightNormalization } from '../protocol.js';

let canvas: OffscreenCanvas | null = null;
let context: OffscreenCanvasRenderingContext2D | null = null;
let boxContext: OffscreenCanvasRenderingContext2D | null = null;
let mirrorBuffer: ImageData | null = null;
let smallContext: OffscreenCanvasRenderingContext2D | null = null;

export class FramePixels {
  /** What the tasks run on: the bitmap, or its pixels once read (and light-normalised when that applied). */
  source: ImageBitmap | ImageData;
  readonly width: number;
  readonly height: number;
  /** The light normalisation's gain when it was applied to `source` (1 otherwise). */
  lightGain = 1;

  constructor(readonly bitmap: ImageBitmap) {
    this.source = bitmap;
    this.width = bitmap.width;
    this.height = bitmap.height;
  }

  /** The frame's RGBA pixels (read from the bitmap the first time). */
  imageData(): ImageData {
    if (this.source instanceof ImageData) return this.source;
    if (!canvas || canvas.width !== this.width || canvas.height !== this.height) {
      canvas = new OffscreenCanvas(this.width, this.height);
      context = canvas.getContext('2d', { willReadFrequently: true });
    }
    context!.drawImage(this.bitmap, 0, 0);
    this.source = context!.getImageData(0, 0, this.width, this.height);
    return this.source;
  }

  /** The frame mirrored left to right (into a reused buffer). */
  mirrored(): ImageData {
    const image = this.imageData();
    const { width, height } = image;
    if (!mirrorBuffer || mirrorBuffer.width !== width || mirrorBuffer.height !== height) mirrorBuffer = new ImageData(width, height);
    const src = new Uint32Array(image.data.buffer, image.data.byteOffset, width * height);
    const dst = new Uint32Array(mirrorBuffer.data.buffer, mirrorBuffer.data.byteOffset, width * height);
    for (let y = 0, row = 0; y < height; y++, row += width) for (let x = 0; x < width; x++) dst[row + x] = src[row + width - 1 - x]!;
    return mirrorBuffer;
  }

  /**
   * The frame (as the tasks see it: light-normalised when that applied) scaled to width x height, with
   * pixel centres mapped onto pixel centres (drawImage's resampling), into a reused canvas.
   */
  scaled(width: number, height: number): ImageData {
    if (!smallContext) smallContext = new OffscreenCanvas(width, height).getContext('2d', { willReadFrequently: true });
    const c = smallContext!.canvas;
    if (c.width !== width || c.height !== height) {
      c.width = width;
      c.height = height;
    }
    let from: ImageBitmap | OffscreenCanvas = this.bitmap;
    if (this.source instanceof ImageData) {
      // The pixels were read (and maybe normalised): put them back on the frame canvas to draw from.
      context!.putImageData(this.source, 0, 0);
      from = canvas!;
    }
    smallContext!.imageSmoothingQuality = 'medium';
    smallContext!.drawImage(from, 0, 0, width, height);
    return smallContext!.getImageData(0, 0, width, height);
  }

  /**
   * Grey and saturation pixels of a frame box for the iris edge fit: from the frame's pixels when they have been read
   * anyway, else by drawing only that box of the bitmap to a small canvas. A light-normalised frame is read
   * from the bitmap as it came, its grey scaled by the gain without clipping (`eyePixelsOf`).
   */
  eyePixels(box: { x: number; y: number; width: number; height: number }): EyePixels | null {
    const source = this.source;
    if (source instanceof ImageData && this.lightGain === 1) return eyePixelsOf(source.data, source.width, box.x, box.y, box.width, box.height);
    const data = drawnBox(this.bitmap, box);
    return data && eyePixelsOf(data, box.width, 0, 0, box.width, box.height, this.lightGain);
  }

  /** RGBA pixels of a frame box (row-major, box.width wide), as the tasks see the frame; null without a 2D context. */
  boxPixels(box: { x: number; y: number; width: number; height: number }): Uint8ClampedArray | null {
    const source = this.source;
    if (source instanceof ImageData) {
      const out = new Uint8ClampedArray(box.width * box.height * 4);
      for (let y = 0; y < box.height; y++) {
        const from = ((box.y + y) * source.width + box.x) * 4;
        out.set(source.data.subarray(from, from + box.width * 4), y * box.width * 4);
      }
      return out;
    }
    return drawnBox(source, box);
  }
}

/** A box of the bitmap drawn alone into a small reused canvas (grown as needed): its RGBA pixels, or null without a 2D context. */
function drawnBox(bitmap: ImageBitmap, box: { x: number; y: number; width: number; height: number }): Uint8ClampedArray | null {
  if (!boxContext) boxContext = new OffscreenCanvas(box.width, box.height).getContext('2d', { willReadFrequently: true });
  if (!boxContext) return null;
  const c = boxContext.canvas;
  if (c.width < box.width || c.height < box.height) {
    c.width = Math.max(c.width, box.width);
    c.height = Math.max(c.height, box.height);
  }
  boxContext.drawImage(bitmap, box.x, box.y, box.width, box.height, 0, 0, box.width, box.height);
  return boxContext.getImageData(0, 0, box.width, box.height).data;
}

/**
 * Light normalisation of the frames (src/tracking/light.ts): 'on' always, 'off' never, 'auto' when the
 * frame is dim, measured on a 64x48 thumbnail every 10th frame (light changes slowly).
 */
export class LightStep {
  private probe: OffscreenCanvasRenderingContext2D | null = null;
  private dim = false;
  private frameCount = 0;

  constructor(private readonly mode: LightNormalization) {}

  /** Normalises `frame` in place when it applies; returns the mean luma measured before (null when not measured). */
  apply(frame: FramePixels): { meanLuma: number | null; normalized: boolean } {
    const mean = this.measure(frame.bitmap);
    this.frameCount++;
    let normalized = false;
    if (this.mode === 'on' || (this.mode === 'auto' && this.dim)) {
      const result = normalizeLight(frame.imageData(), { force: this.mode === 'on' });
      normalized = result.applied;
      if (result.applied) frame.lightGain = result.gain;
    }
    return { meanLuma: mean, normalized };
  }

  private measure(bitmap: ImageBitmap): number | null {
    if (this.mode !== 'auto') return null;
    if (this.frameCount % 10 !== 0) return null;
    if (!this.probe) this.probe = new OffscreenCanvas(64, 48).getContext('2d', { willReadFrequently: true });
    if (!this.probe) return null;
    this.probe.drawImage(bitmap, 0, 0, 64, 48);
    const mean = meanLuma(this.probe.getImageData(0, 0, 64, 48));
    this.dim = mean < LIGHT_DEFAULTS.dimThreshold;
    return mean;
  }
}
