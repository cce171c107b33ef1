/**
 * Light normalisation (from the seed paper): the grayscale mean intensity (Rec. 601 luma) of a frame
 * estimates the scene light; when the frame is dim, every RGB channel is multiplied by
 * `gain = target / mean` and clamped to 0..255, so the trackers and the calibration see a frame of a
 * standard brightness. Applied before tracking and calibration, only when the frame is dim.
 *
 * Pure functions on ImageData-like objects (`{ data, width, height }`, RGBA, 8 bits per channel): no DOM,
 * safe in Node, in a Worker and on the main thread. One pass through a 256-entry lookup table per channel
 * value; a 640x480 frame takes about 2-5 ms (see docs/scale.md and scripts/bench-light.mjs).
 *
 * Defaults and why:
 * - `target` 128: mid-grey, the mean the gain maps the frame to (before clamping).
 * - `dimThreshold` 40: frames whose mean luma is below 40/255 are normalised. scripts/bench-light.mjs
 *   (docs/scale.md) found raw MediaPipe detection intact down to a mean of about 30-50 and failing below
 *   (faces from about 29, hands from about 30), while normalising moderately dim frames (mean 45-80)
 *   occasionally cost a detection (a small turned face in the group photo); 40 keeps the gain where it
 *   helps and leaves ordinary frames bit-exact.
 * - `maxGain` 8: caps noise amplification on an almost black frame (a mean of 16 reaches 128; darker
 *   frames are brightened only 8x).
 */

/** An RGBA 8-bit image; `ImageData` satisfies it. */
export interface ImageLike {
  data: Uint8ClampedArray;
  width: number;
  height: number;
}

export interface LightOptions {
  /** Mean luma the frame is scaled to (0-255). Default 128. */
  target?: number;
  /** Frames with a mean luma below this are normalised (0-255). Default 40. */
  dimThreshold?: number;
  /** Largest gain applied. Default 8. */
  maxGain?: number;
  /** Normalise even when the frame is not dim (gain may then be below 1). Default false. */
  force?: boolean;
  /**
   * Sample every `step`-th pixel (in both directions) when measuring the mean. Default 1 (every pixel);
   * 2 or 4 make the measurement 4x / 16x cheaper with a negligible change of the mean.
   */
  step?: number;
}

export interface LightResult {
  /** Whether the pixels were changed. */
  applied: boolean;
  /** The gain applied (1 when not applied). */
  gain: number;
  /** Mean Rec. 601 luma before normalisation (0-255). */
  meanBefore: number;
}

export const LIGHT_DEFAULTS = { target: 128, dimThreshold: 40, maxGain: 8 } as const;

function checkImage(image: ImageLike): void {
  if (
    !image ||
    !(image.data instanceof Uint8ClampedArray) ||
    !Number.isInteger(image.width) ||
    !Number.isInteger(image.height) ||
    image.data.length < image.width * image.height * 4
  ) {
    throw new TypeError('light: expected an RGBA ImageData-like { data: Uint8ClampedArray, width, height }');
  }
}

/**
 * Mean Rec. 601 luma (0.299 R + 0.587 G + 0.114 B) over the image, 0-255. Alpha is ignored.
 * `step` samples every step-th pixel in x and y.
 */
export function meanLuma(image: ImageLike, step = 1): number {
  checkImage(image);
  const { width, height } = image;
  // Plain Uint8Array views read and write faster than Uint8ClampedArray in V8.
  const data = new Uint8Array(image.data.buffer, image.data.byteOffset, width * height * 4);
  const s = Math.max(1, Math.floor(step));
  if (width === 0 || height === 0) return 0;
  // Integer weights 306/601/117 (sum 1024) accumulate exactly in doubles; per row sums stay < 2^53.
  let sum = 0;
  let count = 0;
  for (let y = 0; y < height; y += s) {
    let row = 0;
    let i = y * width * 4;
    const end = i + width * 4;
    const di = 4 * s;
    for (; i < end; i += di) {
      row += 306 * data[i]! + 601 * data[i + 1]! + 117 * data[i + 2]!;
      count++;
    }
    sum += row;
  }
  return sum / (1024 * count);
}

/** Whether the frame's mean luma is below `threshold` (default 40). */
export function isDim(image: ImageLike, threshold: number = LIGHT_DEFAULTS.dimThreshold, step = 1): boolean {
  return meanLuma(image, step) < threshold;
}

/** The gain normalisation would apply to a frame of mean luma `mean`. */
export function lightGain(mean: number, options: LightOptions = {}): number {
  const target = options.target ?? LIGHT_DEFAULTS.target;
  const maxGain = options.maxGain ?? LIGHT_DEFAULTS.maxGain;
  if (!(mean > 0)) return maxGain;
  return Math.min(maxGain, target / mean);
}

const LITTLE_ENDIAN = new Uint8Array(new Uint32Array([1]).buffer)[0] === 1;

const lutCache = { gain: NaN, lut: new Uint8Array(256) };

function lutFor(gain: number): Uint8Array {
  if (lutCache.gain !== gain) {
    const lut = lutCache.lut;
    for (let v = 0; v < 256; v++) lut[v] = Math.min(255, Math.round(v * gain));
    lutCache.gain = gain;
  }
  return lutCache.lut;
}

/** Multiplies R, G and B of `src` by `gain` (clamped to 0..255, rounded) into `dst`; alpha is copied. */
export function applyGain(src: ImageLike, gain: number, dst: ImageLike = src): void {
  checkImage(src);
  if (dst !== src) checkImage(dst);
  if (dst.width !== src.width || dst.height !== src.height) {
    throw new RangeError('light: destination size differs from the source');
  }
  if (!(gain >= 0) || !Number.isFinite(gain)) throw new RangeError(`light: invalid gain ${gain}`);
  const lut = lutFor(gain);
  const n = src.width * src.height * 4;
  const so = src.data.byteOffset;
  const dOff = dst.data.byteOffset;
  if (LITTLE_ENDIAN && so % 4 === 0 && dOff % 4 === 0) {
    // One 32-bit word per pixel: three table look-ups, alpha kept by a mask.
    const s32 = new Uint32Array(src.data.buffer, so, n >> 2);
    const d32 = new Uint32Array(dst.data.buffer, dOff, n >> 2);
    const m = n >> 2;
    for (let i = 0; i < m; i++) {
      const w = s32[i]!;
      d32[i] = (w & 0xff000000) | (lut[(w >>> 16) & 255]! << 16) | (lut[(w >>> 8) & 255]! << 8) | lut[w & 255]!;
    }
    return;
  }
  const s = new Uint8Array(src.data.buffer, so, n);
  const d = new Uint8Array(dst.data.buffer, dOff, n);
  for (let i = 0; i < n; i += 4) {
    d[i] = lut[s[i]!]!;
    d[i + 1] = lut[s[i + 1]!]!;
    d[i + 2] = lut[s[i + 2]!]!;
    d[i + 3] = s[i + 3]!;
  }
}

/**
 * Normalises the frame's light in place when it is dim (or always with `force`), and says what it did.
 * A frame that is not dim is left bit-exact.
 */
export function normalizeLight(image: ImageLike, options: LightOptions = {}): LightResult {
  const meanBefore = meanLuma(image, options.step ?? 1);
  const threshold = options.dimThreshold ?? LIGHT_DEFAULTS.dimThreshold;
  if (!options.force && !(meanBefore < threshold)) return { applied: false, gain: 1, meanBefore };
  const gain = lightGain(meanBefore, options);
  if (gain === 1) return { applied: false, gain: 1, meanBefore };
  applyGain(image, gain);
  return { applied: true, gain, meanBefore };
}

/**
 * Copying variant: returns a new image (the input is untouched). When nothing needs doing the returned
 * image is a copy of the input as well, so callers may always own the result.
 */
export function normalizedLightCopy(
  image: ImageLike,
  options: LightOptions = {},
): LightResult & { image: ImageLike } {
  const meanBefore = meanLuma(image, options.step ?? 1);
  const threshold = options.dimThreshold ?? LIGHT_DEFAULTS.dimThreshold;
  const out: ImageLike = {
    data: new Uint8ClampedArray(image.width * image.height * 4),
    width: image.width,
    height: image.height,
  };
  if (!options.force && !(meanBefore < threshold)) {
    out.data.set(image.data.subarray(0, out.data.length));
    return { applied: false, gain: 1, meanBefore, image: out };
  }
  const gain = lightGain(meanBefore, options);
  applyGain(image, gain, out);
  return { applied: gain !== 1, gain, meanBefore, image: out };
}
