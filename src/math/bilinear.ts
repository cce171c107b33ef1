/**
 * Bilinear sample of a row-major single-channel image at continuous pixel coordinates (pixel (i, j) at
 * x = i, y = j). NaN outside the area where all four neighbours exist (x in [0, width - 1), likewise y), so
 * callers can tell "off the image" from a value.
 */
export function bilinear(data: ArrayLike<number>, width: number, height: number, x: number, y: number): number {
  const ix = Math.floor(x);
  const iy = Math.floor(y);
  if (!(ix >= 0 && iy >= 0 && ix + 1 < width && iy + 1 < height)) return NaN;
  const ax = x - ix;
  const ay = y - iy;
  const o = iy * width + ix;
  return (data[o]! * (1 - ax) + data[o + 1]! * ax) * (1 - ay) + (data[o + width]! * (1 - ax) + data[o + width + 1]! * ax) * ay;
}
