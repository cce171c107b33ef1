/**
 * The person mask as the page gets it (`SegmentationMask` in ../protocol.ts): MediaPipe's 0..1 float
 * confidence as bytes 0..255, downsampled so that the long side is at most MASK_MAX_SIDE. Pure functions
 * (no DOM, no MediaPipe), so they run in Node's unit tests too.
 */
/** The long side of the masks sent to the page, at most. */
export const MASK_MAX_SIDE = 512;

/** The mask size for a frame: the frame's own up to MASK_MAX_SIDE, else scaled so the long side is MASK_MAX_SIDE. */
export function maskSize(width: number, height: number): { width: number; height: number } {
  const long = Math.max(width, height);
  if (long <= MASK_MAX_SIDE) return { width, height };
  const s = MASK_MAX_SIDE / long;
  return { width: Math.max(1, Math.round(width * s)), height: Math.max(1, Math.round(height * s)) };
}

/**
 * A 0..1 float mask (w x h) as bytes 0..255 at out.width x out.height, bilinear: output pixel (i, j) samples
 * the mask at ((i + 0.5) * w / ow - 0.5, (j + 0.5) * h / oh - 0.5), clamped to the mask.
 */
export function maskToBytes(src: Float32Array, w: number, h: number, ow: number, oh: number): Uint8Array {
  const out = new Uint8Array(ow * oh);
  if (ow === w && oh === h) {
    for (let i = 0; i < out.length; i++) {
      const v = src[i]!;
      out[i] = v <= 0 ? 0 : v >= 1 ? 255 : Math.round(v * 255);
    }
    return out;
  }
  const sx = w / ow;
  const sy = h / oh;
  for (let j = 0, o = 0; j < oh; j++) {
    const y = Math.min(Math.max((j + 0.5) * sy - 0.5, 0), h - 1);
    const y0 = Math.floor(y);
    const y1 = Math.min(y0 + 1, h - 1);
    const fy = y - y0;
    const r0 = y0 * w;
    const r1 = y1 * w;
    for (let i = 0; i < ow; i++, o++) {
      const x = Math.min(Math.max((i + 0.5) * sx - 0.5, 0), w - 1);
      const x0 = Math.floor(x);
      const x1 = Math.min(x0 + 1, w - 1);
      const fx = x - x0;
      const top = src[r0 + x0]! + (src[r0 + x1]! - src[r0 + x0]!) * fx;
      const bottom = src[r1 + x0]! + (src[r1 + x1]! - src[r1 + x0]!) * fx;
      const v = top + (bottom - top) * fy;
      out[o] = v <= 0 ? 0 : v >= 1 ? 255 : Math.round(v * 255);
    }
  }
  return out;
}
