/**
 * A right hand written out joint by joint (mm, MediaPipe's 21 landmarks in order), palm to the camera in its
 * own frame: x across the palm (thumb at +x), y towards the wrist (the fingers at negative y), z out of the
 * palm. Not an average hand: a plain one whose finger bases leave room for a drawn finger, shared by the
 * ring's measurement tests, the hand-card scale tests and the ring bench.
 */
export const WRITTEN_HAND_MM: readonly (readonly [number, number, number])[] = [
  [0, 60, 0], [25, 45, -5], [40, 25, -8], [50, 5, -10], [58, -12, -10],
  [27, -25, 0], [30, -65, 0], [32, -88, 0], [33, -108, 0],
  [8, -30, 0], [9, -75, 0], [10, -100, 0], [11, -122, 0],
  [-11, -27, 0], [-14, -68, 0], [-16, -92, 0], [-17, -110, 0],
  [-29, -18, 0], [-34, -50, 0], [-37, -68, 0], [-39, -84, 0],
];
