/**
 * The person mask's bytes (src/tracking/worker/mask-bytes.ts): MediaPipe's 0..1 float confidence as
 * 0..255 (255 = person), at the frame's size up to 512 px on the long side, bilinearly downsampled beyond.
 */
import { describe, expect, it } from '@jest/globals';
import { MASK_MAX_SIDE, maskSize, maskToBytes } from '../../src/tracking/worker/mask-bytes.js';

describe('mask size', () => {
  it('keeps frames up to 512 px on the long side', () => {
    expect(maskSize(512, 384)).toEqual({ width: 512, height: 384 });
    expect(maskSize(320, 240)).toEqual({ width: 320, height: 240 });
  });
  it('brings the long side to 512, keeping the aspect', () => {
    expect(MASK_MAX_SIDE).toBe(512);
    expect(maskSize(640, 480)).toEqual({ width: 512, height: 384 });
    expect(maskSize(1280, 720)).toEqual({ width: 512, height: 288 });
    expect(maskSize(958, 1358)).toEqual({ width: 361, height: 512 });
  });
});

describe('mask bytes', () => {
  it('maps 0..1 to 0..255 at the same size, clamping out-of-range confidences', () => {
    const src = new Float32Array([0, 0.5, 1, -0.2, 1.3, 0.2]);
    expect([...maskToBytes(src, 3, 2, 3, 2)]).toEqual([0, 128, 255, 0, 255, 51]);
  });

  it('samples the mask bilinearly at the output pixel centres', () => {
    // 4 x 2 -> 2 x 1: output pixel i samples x = (i + 0.5) * 2 - 0.5 = 0.5, 2.5; y = 0.5
    const src = new Float32Array([
      0, 1, 0, 0,
      0, 1, 1, 1,
    ]);
    const out = maskToBytes(src, 4, 2, 2, 1);
    // x 0.5 between columns 0 and 1 (0, 1 / 0, 1): 0.5; x 2.5 between 2 and 3 (0, 0 / 1, 1): 0.5
    expect([...out]).toEqual([128, 128]);
  });

  it('keeps a person region where it is when downsampling (640x480 -> 512x384)', () => {
    const w = 640, h = 480;
    const src = new Float32Array(w * h);
    // the person: x 200..439, y 100..479
    for (let y = 100; y < h; y++) for (let x = 200; x < 440; x++) src[y * w + x] = 1;
    const out = maskToBytes(src, w, h, 512, 384);
    const at = (fx: number, fy: number) => out[Math.round((fy + 0.5) * 384 / h - 0.5) * 512 + Math.round((fx + 0.5) * 512 / w - 0.5)];
    expect(at(320, 300)).toBe(255);
    expect(at(10, 10)).toBe(0);
    expect(at(600, 300)).toBe(0);
    expect(at(320, 50)).toBe(0);
    expect(out.length).toBe(512 * 384);
  });
});
