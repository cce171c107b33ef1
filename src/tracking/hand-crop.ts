/**
 * The grey hand crop the tracking worker sends while calibrating (calibration's landmark refinement needs
 * the image around the hand, not the whole frame) or when an item reads the hand's pixels (a ring's finger
 * breadth). Pure: runs in the worker and in tests.
 */
import type { HandCrop } from './protocol.js';

/** Largest side of calibration's hand crops, px. */
export const HAND_CROP_SIDE = 320;
/** Largest side of the hand images items ask for (`TrackerNeeds.handImages`), px. */
export const HAND_IMAGE_SIDE = 640;

/**
 * Grey crop around a hand's landmarks (their box plus 40 %), box-filtered down by a power of two until it is
 * at most `maxSide` px across (320: what calibration needs to follow the landmarks, at a bounded size; items
 * that measure edges ask for 640, which keeps a hand at arm's length in a 1280 px frame at full resolution).
 * `image`: RGBA pixels; `landmarks`: 21 x 3 numbers (x, y in pixels, z unused).
 */
export function grayHandCrop(image: { width: number; height: number; data: ArrayLike<number> }, landmarks: ArrayLike<number>, maxSide = HAND_CROP_SIDE): HandCrop {
  let minX = Infinity, minY = Infinity, maxX = -Infinity, maxY = -Infinity;
  for (let i = 0; i < 21; i++) {
    minX = Math.min(minX, landmarks[i * 3]!); maxX = Math.max(maxX, landmarks[i * 3]!);
    minY = Math.min(minY, landmarks[i * 3 + 1]!); maxY = Math.max(maxY, landmarks[i * 3 + 1]!);
  }
  const mx = 0.4 * (maxX - minX), my = 0.4 * (maxY - minY);
  let scale = 1;
  while (Math.max(maxX - minX + 2 * mx, maxY - minY + 2 * my) / scale > maxSide && scale < 8) scale *= 2;
  // Origin on a multiple of the scale, so the crop sits on the downsampled frame's pixel grid.
  const fx0 = Math.max(0, Math.floor((minX - mx) / scale) * scale);
  const fy0 = Math.max(0, Math.floor((minY - my) / scale) * scale);
  const width = Math.max(0, Math.floor((Math.min(image.width, Math.ceil(maxX + mx)) - fx0) / scale));
  const height = Math.max(0, Math.floor((Math.min(image.height, Math.ceil(maxY + my)) - fy0) / scale));
  const data = new Uint8Array(width * height);
  const src = image.data;
  const n = scale * scale;
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      let sum = 0;
      for (let dy = 0; dy < scale; dy++) {
        let o = ((fy0 + y * scale + dy) * image.width + fx0 + x * scale) * 4;
        for (let dx = 0; dx < scale; dx++, o += 4) sum += 0.299 * src[o]! + 0.587 * src[o + 1]! + 0.114 * src[o + 2]!;
      }
      data[y * width + x] = Math.round(sum / n);
    }
  return { width, height, x0: fx0 / scale, y0: fy0 / scale, scale, data };
}

