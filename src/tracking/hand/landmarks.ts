/** MediaPipe's 21 hand landmarks by name (the index in `HandState.landmarks`, `worldLandmarks`, `joints`). */
export const HAND = {
  wrist: 0,
  thumbCmc: 1, thumbMcp: 2, thumbIp: 3, thumbTip: 4,
  indexMcp: 5, indexPip: 6, indexDip: 7, indexTip: 8,
  middleMcp: 9, middlePip: 10, middleDip: 11, middleTip: 12,
  ringMcp: 13, ringPip: 14, ringDip: 15, ringTip: 16,
  pinkyMcp: 17, pinkyPip: 18, pinkyDip: 19, pinkyTip: 20,
} as const;

/** The bones as landmark pairs (parent, child), from the wrist out. */
export const HAND_BONES: readonly (readonly [number, number])[] = [
  [0, 1], [1, 2], [2, 3], [3, 4],
  [0, 5], [5, 6], [6, 7], [7, 8],
  [5, 9], [9, 10], [10, 11], [11, 12],
  [9, 13], [13, 14], [14, 15], [15, 16],
  [13, 17], [0, 17], [17, 18], [18, 19], [19, 20],
];

/**
 * The palm points (wrist, thumb CMC, the four MCPs) in order around the palm: the rigid part of the hand,
 * the most reliable landmarks, and the outline of the hand occluder's palm slab.
 */
export const HAND_PALM: readonly number[] = [HAND.wrist, HAND.thumbCmc, HAND.indexMcp, HAND.middleMcp, HAND.ringMcp, HAND.pinkyMcp];

/** The fingertips (thumb to little finger). */
export const HAND_TIPS: readonly number[] = [HAND.thumbTip, HAND.indexTip, HAND.middleTip, HAND.ringTip, HAND.pinkyTip];
