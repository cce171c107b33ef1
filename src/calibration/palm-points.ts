/**
 * Palm points: surface points inside the palm, defined as fixed weighted means of the palm landmarks
 * (wrist, thumb CMC, the four MCPs), for the landmark refinement on the image. The landmarks themselves sit
 * at joints, where a patch takes in background between the fingers and changes as the fingers flex; points
 * in the palm's interior are surrounded by skin and move rigidly with the palm, so they can be followed
 * from view to view far more often. The solver treats them as extra points of the hand shape, with their
 * prior from the same weights applied to the tracker's 3D landmarks.
 */

/** Each palm point: landmark indices and weights (normalised when used). */
export const PALM_POINTS: readonly { ids: readonly number[]; w: readonly number[] }[] = [
  { ids: [0, 5, 9, 13, 17], w: [1, 1, 1, 1, 1] }, // palm centre
  // Half way from the centre to the wrist and to each MCP.
  ...[0, 5, 9, 13, 17].map((p) => ({ ids: [0, 5, 9, 13, 17, p], w: [1, 1, 1, 1, 1, 5] })),
  { ids: [0, 1, 5], w: [1, 1, 1] }, // thenar side, by the thumb's base
  { ids: [0, 9, 17], w: [2, 1, 1] }, // towards the wrist, pinky side
  { ids: [5, 9, 0], w: [2, 2, 1] }, // below the index and middle MCPs
  { ids: [13, 17, 0], w: [2, 2, 1] }, // below the ring and pinky MCPs
];

/** Landmarks per hand. */
const LANDMARKS = 21;

/**
 * Appends the palm points to per-point coordinates with `dim` numbers per point (2: image, 3: shape):
 * 21 points in, 21 + PALM_POINTS.length out. NaN in a used landmark makes that palm point NaN.
 */
export function withPalmPoints(a: ArrayLike<number>, dim: 2 | 3): Float64Array {
  const out = new Float64Array((LANDMARKS + PALM_POINTS.length) * dim);
  for (let k = 0; k < LANDMARKS * dim; k++) out[k] = a[k]!;
  PALM_POINTS.forEach(({ ids, w }, j) => {
    const sw = w.reduce((x, y) => x + y, 0);
    for (let c = 0; c < dim; c++) {
      let v = 0;
      ids.forEach((i, k) => (v += a[i * dim + c]! * w[k]!));
      out[(LANDMARKS + j) * dim + c] = v / sw;
    }
  });
  return out;
}
