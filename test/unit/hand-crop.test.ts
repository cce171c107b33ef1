import { describe, expect, it } from '@jest/globals';
import { grayHandCrop } from '../../src/tracking/hand-crop.js';

/** An RGBA frame whose red, green and blue encode the pixel position (luma known at every pixel). */
function frame(width: number, height: number) {
  const data = new Uint8ClampedArray(width * height * 4);
  for (let y = 0; y < height; y++)
    for (let x = 0; x < width; x++) {
      const o = (y * width + x) * 4;
      data[o] = (x * 7) % 256;
      data[o + 1] = (y * 5) % 256;
      data[o + 2] = ((x + y) * 3) % 256;
      data[o + 3] = 255;
    }
  return { width, height, data };
}
const luma = (f: ReturnType<typeof frame>, x: number, y: number) => {
  const o = (y * f.width + x) * 4;
  return 0.299 * f.data[o]! + 0.587 * f.data[o + 1]! + 0.114 * f.data[o + 2]!;
};
/** 21 landmarks (x, y, z) spread over a box. */
const hand = (x0: number, y0: number, w: number, h: number) => Array.from({ length: 21 }, (_, i) => [x0 + (w * (i % 5)) / 4, y0 + (h * Math.floor(i / 5)) / 4, 0]).flat();

describe('grayHandCrop', () => {
  it('keeps full resolution for a small hand: the landmark box plus 40 %, clipped to the frame', () => {
    const f = frame(640, 480);
    const c = grayHandCrop(f, hand(200, 150, 100, 120));
    expect(c.scale).toBe(1);
    expect([c.x0, c.y0]).toEqual([160, 102]);
    expect([c.width, c.height]).toEqual([180, 216]);
    expect(c.data[10 * c.width + 20]).toBe(Math.round(luma(f, 180, 112)));
  });

  it('keeps the same large hand at full resolution up to 640 px when an item asks for hand images', () => {
    const f = frame(1280, 720);
    const c = grayHandCrop(f, hand(500, 200, 300, 300), 640);
    expect(c.scale).toBe(1);
    expect([c.width, c.height]).toEqual([540, 540]);
    expect(c.data[5 * c.width + 9]).toBe(Math.round(luma(f, c.x0 + 9, c.y0 + 5)));
  });

  it('halves a large hand until it is at most ~320 px, on the downsampled grid', () => {
    const f = frame(1280, 720);
    const c = grayHandCrop(f, hand(500, 200, 300, 300));
    expect(c.scale).toBe(2);
    expect(Math.max(c.width, c.height)).toBeLessThanOrEqual(320);
    // Pixel (i, j) is the mean of frame pixels ((x0 + i) * 2 + 0..1, (y0 + j) * 2 + 0..1).
    const i = 37, j = 51;
    const fx = (c.x0 + i) * 2, fy = (c.y0 + j) * 2;
    const mean = (luma(f, fx, fy) + luma(f, fx + 1, fy) + luma(f, fx, fy + 1) + luma(f, fx + 1, fy + 1)) / 4;
    expect(c.data[j * c.width + i]).toBe(Math.round(mean));
  });

  it('clips at the frame edge', () => {
    const f = frame(320, 240);
    const c = grayHandCrop(f, hand(-20, 180, 120, 100));
    expect(c.x0).toBe(0);
    expect(c.y0 + c.height).toBeLessThanOrEqual(240);
    expect(c.data.length).toBe(c.width * c.height);
  });
});
