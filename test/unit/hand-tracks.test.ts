/**
 * HandTracker (src/tracking/hand/hand-tracks.ts): stable ids, handedness, gaps, smoothing and the scale.
 * Hands are synthetic: a MediaPipe world-landmark hand at known poses through a known K.
 */
import { HAND_SCALE_PRIOR, HandTracker, assign, type RawHand } from '../../src/tracking/hand/hand-tracks.js';
import { solveHandPose } from '../../src/tracking/hand/hand-pose.js';
import { WORLD_PALM_MM, WORLD_VIEW_ERROR, worldPalmMm } from '../../src/tracking/hand/world-size.js';
import type { Vec3 } from '../../src/math/types.js';
import { K_720, OPEN_HAND_MM, axisAngleMatrix, imageOf, placeHand, project, rng } from '../synthetic/hand-synthetic.js';

// The average hand: the synthetic open hand brought to the average palm the tracker brings MediaPipe's
// world hand to (world-size.ts), so that a hand of factor 1 is an average hand.
const AVERAGE_SHAPE: Vec3[] = (() => {
  const s = WORLD_PALM_MM / worldPalmMm(OPEN_HAND_MM);
  return OPEN_HAND_MM.map((p) => ({ x: p.x * s, y: p.y * s, z: p.z * s }));
})();
const LEFT_SHAPE: Vec3[] = AVERAGE_SHAPE.map((p) => ({ x: -p.x, y: p.y, z: p.z }));

/**
 * A hand `factor` times the average at `t`; its world landmarks (what MediaPipe would give) are the average
 * shape times `worldSize` (MediaPipe's world hand changes size with the view).
 */
function hand(handedness: 'Left' | 'Right', t: Vec3, noise = 0, gauss?: () => number, factor = 1, worldSize = 1): RawHand {
  const shape = handedness === 'Right' ? AVERAGE_SHAPE : LEFT_SHAPE;
  const joints = placeHand(shape, axisAngleMatrix(0.1, 0.15, 0), t, factor);
  return { landmarks: imageOf(K_720, joints, noise, gauss), worldLandmarks: shape.map((p) => ({ x: p.x * worldSize, y: p.y * worldSize, z: p.z * worldSize })), handedness, score: 0.95 };
}

const std = (v: number[]) => {
  const m = v.reduce((a, b) => a + b, 0) / v.length;
  return Math.sqrt(v.reduce((a, b) => a + (b - m) ** 2, 0) / v.length);
};
const std3 = (ts: Vec3[]) => Math.hypot(std(ts.map((t) => t.x)), std(ts.map((t) => t.y)), std(ts.map((t) => t.z)));

describe('assign', () => {
  it('finds the least total cost, not the greedy one, and respects the gate', () => {
    // Greedy takes (0,0)=1 then (1,1)=10: 11; the optimum is (0,1)+(1,0) = 2 + 3 = 5.
    expect(assign([[1, 2], [3, 10]], 20)).toEqual([1, 0]);
    expect(assign([[1, 2], [3, 10]], 2.5)).toEqual([0, null]);
    expect(assign([[5]], 4)).toEqual([null]);
    expect(assign([[0.5, 0.2]], 4)).toEqual([1]);
    expect(assign([], 4)).toEqual([]);
  });
});

describe('HandTracker ids', () => {
  it('keeps ids on two hands crossing paths; the handedness follows the hand', () => {
    const tracker = new HandTracker();
    const ids = new Map<string, Set<number>>([['Left', new Set()], ['Right', new Set()]]);
    const frames = 40;
    for (let f = 0; f < frames; f++) {
      const s = f / (frames - 1);
      // The subject's right hand moves left to right, the left hand right to left; they pass at s = 0.5, the
      // right hand 40 mm nearer the camera.
      const right = hand('Right', { x: -200 + 400 * s, y: 10, z: 480 });
      const left = hand('Left', { x: 200 - 400 * s, y: -10, z: 520 });
      const order = f % 2 ? [left, right] : [right, left];
      const states = tracker.update(order, K_720, f * 33);
      expect(states).toHaveLength(2);
      states.forEach((st, i) => {
        expect(st.handedness).toBe(order[i]!.handedness);
        ids.get(st.handedness)!.add(st.id);
        expect(st.pose).not.toBeNull();
      });
    }
    expect(ids.get('Left')!.size).toBe(1);
    expect(ids.get('Right')!.size).toBe(1);
    expect([...ids.get('Left')!][0]).not.toBe([...ids.get('Right')!][0]);
  });

  it('keeps an id through a one-frame handedness flip and reports the settled handedness', () => {
    const tracker = new HandTracker();
    const first = tracker.update([hand('Right', { x: 0, y: 0, z: 500 })], K_720, 0)[0]!;
    for (let f = 1; f < 10; f++) tracker.update([hand('Right', { x: 2 * f, y: 0, z: 500 })], K_720, f * 33);
    const flipped = { ...hand('Right', { x: 20, y: 0, z: 500 }), handedness: 'Left' as const };
    const st = tracker.update([flipped], K_720, 10 * 33)[0]!;
    expect(st.id).toBe(first.id);
    expect(st.handedness).toBe('Right');
  });

  it('swaps correctly when the handedness says so: two hands at the same place get the matching tracks', () => {
    const tracker = new HandTracker();
    const a = tracker.update([hand('Right', { x: -30, y: 0, z: 500 }), hand('Left', { x: 30, y: 0, z: 500 })], K_720, 0);
    // Next frame both sit at the midpoint (pure distance cannot tell them apart); the labels can.
    const b = tracker.update([hand('Left', { x: 0, y: 0, z: 500 }), hand('Right', { x: 0, y: 0, z: 500 })], K_720, 33);
    expect(b[0]!.id).toBe(a[1]!.id);
    expect(b[1]!.id).toBe(a[0]!.id);
  });

  it('continues an id over a short gap; a hand after a longer gap gets a new id', () => {
    const tracker = new HandTracker({ maxMissedFrames: 5 });
    const at = (f: number) => hand('Right', { x: 0, y: 0, z: 500 + f });
    const id0 = tracker.update([at(0)], K_720, 0)[0]!.id;
    for (let f = 1; f <= 3; f++) expect(tracker.update([], K_720, f * 33)).toEqual([]);
    expect(tracker.update([at(4)], K_720, 4 * 33)[0]!.id).toBe(id0);
    for (let f = 5; f <= 10; f++) tracker.update([], K_720, f * 33);
    expect(tracker.liveIds).toEqual([]);
    const id1 = tracker.update([at(11)], K_720, 11 * 33)[0]!.id;
    expect(id1).not.toBe(id0);
  });

  it('keeps the id of a moving hand when the clock steps back (a new tracker worker)', () => {
    const tracker = new HandTracker();
    const at = (f: number) => hand('Right', { x: -200 + 30 * f, y: 0, z: 500 });
    const id0 = tracker.update([at(0)], K_720, 10000)[0]!.id;
    for (let f = 1; f <= 5; f++) tracker.update([at(f)], K_720, 10000 + f * 33);
    // The new worker's clock starts behind: the hand has not moved backwards.
    expect(tracker.update([at(6)], K_720, 500)[0]!.id).toBe(id0);
  });

  it('a hand far from every track (beyond the gate) is a new hand', () => {
    const tracker = new HandTracker();
    const id0 = tracker.update([hand('Right', { x: -250, y: 0, z: 500 })], K_720, 0)[0]!.id;
    const id1 = tracker.update([hand('Right', { x: 250, y: 0, z: 500 })], K_720, 33)[0]!.id;
    expect(id1).not.toBe(id0);
    expect(tracker.liveIds).toHaveLength(2);
  });
});

describe('HandTracker smoothing', () => {
  const truth = { x: 40, y: -30, z: 500 };
  it('One Euro cuts the jitter of a still hand at least 3 times (60 frames, 1 px noise)', () => {
    const tracker = new HandTracker();
    const { gauss } = rng(5);
    const raw: Vec3[] = [];
    const smooth: Vec3[] = [];
    for (let f = 0; f < 90; f++) {
      const h = hand('Right', truth, 1, gauss);
      const st = tracker.update([h], K_720, f * 33.3)[0]!;
      if (f < 30) continue; // settle
      raw.push(solveHandPose(h.landmarks, h.worldLandmarks, K_720)!.pose.translation);
      smooth.push(st.pose!.translation);
    }
    const ratio = std3(raw) / std3(smooth);
    const mean = smooth.reduce((a, t) => ({ x: a.x + t.x / smooth.length, y: a.y + t.y / smooth.length, z: a.z + t.z / smooth.length }), { x: 0, y: 0, z: 0 });
    console.log(`still hand: translation std raw ${std3(raw).toFixed(2)} mm, smoothed ${std3(smooth).toFixed(2)} mm (x${ratio.toFixed(1)}); mean error ${Math.hypot(mean.x - truth.x, mean.y - truth.y, mean.z - truth.z).toFixed(2)} mm`);
    expect(ratio).toBeGreaterThan(3);
    expect(Math.hypot(mean.x - truth.x, mean.y - truth.y, mean.z - truth.z)).toBeLessThan(5);
  });

  for (const [axis, step] of [['sideways', { x: 100, y: 0, z: 0 }], ['in depth', { x: 0, y: 0, z: 100 }]] as const) {
    it(`follows a moving hand: after a 100 mm step ${axis} it is within 5 mm in a third of a second`, () => {
      const tracker = new HandTracker();
      let f = 0;
      for (; f < 20; f++) tracker.update([hand('Right', truth)], K_720, f * 33.3);
      const moved = { x: truth.x + step.x, y: truth.y + step.y, z: truth.z + step.z };
      let st;
      for (let g = 0; g < 10; g++, f++) st = tracker.update([hand('Right', moved)], K_720, f * 33.3)[0]!;
      const t = st!.pose!.translation;
      expect(Math.hypot(t.x - moved.x, t.y - moved.y, t.z - moved.z)).toBeLessThan(5);
    });
  }

  it('the joints project onto the landmarks whatever the smoothing', () => {
    const tracker = new HandTracker();
    const { gauss } = rng(9);
    for (let f = 0; f < 10; f++) {
      const h = hand('Right', { x: 5 * f, y: 0, z: 500 }, 1, gauss);
      const st = tracker.update([h], K_720, f * 33)[0]!;
      st.joints!.forEach((j, i) => {
        const p = project(K_720, j);
        expect(Math.hypot(p.x - h.landmarks[i]!.x, p.y - h.landmarks[i]!.y)).toBeLessThan(1e-6);
      });
    }
  });

  it('a new id starts its filters fresh (no pull from the previous hand)', () => {
    const tracker = new HandTracker({ maxMissedFrames: 1 });
    for (let f = 0; f < 10; f++) tracker.update([hand('Right', { x: 0, y: 0, z: 400 })], K_720, f * 33);
    for (let f = 10; f < 13; f++) tracker.update([], K_720, f * 33);
    const st = tracker.update([hand('Right', { x: 0, y: 0, z: 700 })], K_720, 13 * 33)[0]!;
    expect(st.pose!.translation.z).toBeCloseTo(700, 0);
  });
});

describe('HandTracker scale', () => {
  it('the prior by default: factor 1, 7 % (ANSUR II hand length), with the view\'s 4 %', () => {
    const st = new HandTracker().update([hand('Right', { x: 0, y: 0, z: 500 })], K_720, 0)[0]!;
    expect(st.scale.source).toBe('prior');
    expect(st.scale.factor).toBe(1);
    expect(st.scale.expectedError).toBeCloseTo(Math.hypot(0.07, WORLD_VIEW_ERROR), 12);
    expect(st.scale.worldSizeCorrection).toBeCloseTo(1, 12);
    expect(HAND_SCALE_PRIOR.expectedError).toBe(0.07);
    expect(st.pose!.translation.z).toBeCloseTo(500, 0);
  });
  it('a world hand MediaPipe gives 25 % small (the back of a hand) or 10 % large is brought to the average palm: the true depth', () => {
    for (const worldSize of [0.75, 1.1]) {
      const tracker = new HandTracker();
      let st;
      for (let f = 0; f < 3; f++) st = tracker.update([hand('Right', { x: 0, y: 0, z: 500 }, 0, undefined, 1, worldSize)], K_720, f * 33)[0]!;
      expect(st!.scale.worldSizeCorrection).toBeCloseTo(1 / worldSize, 9);
      expect(st!.pose!.translation.z).toBeCloseTo(500, 0);
    }
  });
  it('the world palm is the median of the track\'s recent frames: one frame\'s odd size does not change the correction', () => {
    const tracker = new HandTracker();
    let st;
    for (let f = 0; f < 10; f++) st = tracker.update([hand('Right', { x: 0, y: 0, z: 500 }, 0, undefined, 1, f === 9 ? 0.6 : 1)], K_720, f * 33)[0]!;
    expect(st!.scale.worldSizeCorrection).toBeCloseTo(1, 9);
  });
  it('a measured scale puts a large hand at its true depth, and a change takes effect at once', () => {
    const tracker = new HandTracker();
    const big = (f: number) => hand('Right', { x: 0, y: 0, z: 600 }, 0, undefined, 1.12);
    const prior = tracker.update([big(0)], K_720, 0)[0]!;
    // Under the prior the 12 % larger hand reads 12 % nearer.
    expect(prior.pose!.translation.z / 600).toBeCloseTo(1 / 1.12, 2);
    const measured = { source: 'card' as const, factor: 1.12, expectedError: 0.015 };
    const st = tracker.update([big(1)], K_720, 33, measured)[0]!;
    expect(st.scale).toEqual({ ...measured, expectedError: Math.hypot(0.015, WORLD_VIEW_ERROR), worldSizeCorrection: st.scale.worldSizeCorrection });
    expect(st.scale.worldSizeCorrection).toBeCloseTo(1, 12);
    expect(st.pose!.translation.z).toBeCloseTo(600, 0);
    expect(st.id).toBe(prior.id);
    const joint = st.joints![0]!;
    const truth = placeHand(AVERAGE_SHAPE, axisAngleMatrix(0.1, 0.15, 0), { x: 0, y: 0, z: 600 }, 1.12)[0]!;
    expect(Math.hypot(joint.x - truth.x, joint.y - truth.y, joint.z - truth.z)).toBeLessThan(1);
  });
});
