/**
 * Metric hand pose (src/tracking/hand/hand-pose.ts): a MediaPipe world-landmark hand placed at known poses
 * through a known K with 1 px noise, and MediaPipe's own recorded landmarks of a rendered hand.
 */
import { readFileSync } from 'node:fs';
import { priorIntrinsics } from '../../src/math/camera.js';
import { HAND_POSE_WEIGHTS, solveHandPose } from '../../src/tracking/hand/hand-pose.js';
import { HAND_PALM } from '../../src/tracking/hand/landmarks.js';
import type { Vec3 } from '../../src/math/types.js';
import {
  K_720, MEDIAPIPE_VIEWS, OPEN_HAND_MM, axisAngleMatrix, imageOf, placeHand, project, rng, rotationAngleDeg, toMm, toPixels,
} from '../synthetic/hand-synthetic.js';

const dist = (a: Vec3, b: Vec3) => Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z);

describe('solveHandPose on a synthetic hand with 1 px noise', () => {
  const cases: [string, number[], Vec3, number][] = [
    ['frontal at 45 cm, average hand', [0, 0, 0], { x: 30, y: -20, z: 450 }, 1],
    ['tilted 35 deg at 70 cm, hand 8 % large', [0.45, -0.4, 0.2], { x: -120, y: 60, z: 700 }, 1.08],
    ['rolled and yawed at 30 cm, hand 7 % small', [0.2, 0.55, -0.9], { x: 60, y: 40, z: 300 }, 0.93],
    ['palm turned 60 deg at 55 cm', [0, 1.05, 0], { x: 0, y: 0, z: 550 }, 1],
  ];
  for (const [name, w, t, factor] of cases) {
    it(name, () => {
      const R = axisAngleMatrix(w[0]!, w[1]!, w[2]!);
      const truth = placeHand(OPEN_HAND_MM, R, t, factor);
      const { gauss } = rng(7);
      const errors = { t: [] as number[], r: [] as number[] };
      for (let trial = 0; trial < 20; trial++) {
        const image = imageOf(K_720, truth, 1, gauss);
        const solved = solveHandPose(image, OPEN_HAND_MM, K_720, factor);
        expect(solved).not.toBeNull();
        errors.t.push(dist(solved!.pose.translation, t) / Math.hypot(t.x, t.y, t.z));
        errors.r.push(rotationAngleDeg(solved!.pose.rotation, R));
        // 1 px noise: the weighted RMS is about 1.4 px (two axes).
        expect(solved!.rms).toBeLessThan(2.5);
        // The joints lie on the landmarks' rays.
        solved!.joints.forEach((j, i) => {
          const p = project(K_720, j);
          expect(Math.hypot(p.x - image[i]!.x, p.y - image[i]!.y)).toBeLessThan(1e-6);
        });
      }
      const worstT = Math.max(...errors.t), worstR = Math.max(...errors.r);
      console.log(`${name}: translation error median ${(100 * errors.t.sort()[10]!).toFixed(2)} % worst ${(100 * worstT).toFixed(2)} %, rotation median ${errors.r.sort()[10]!.toFixed(2)} deg worst ${worstR.toFixed(2)} deg`);
      expect(worstT).toBeLessThan(0.03);
      expect(worstR).toBeLessThan(3);
    });
  }

  it('joints in the camera frame within a few mm of the truth (palm) at arm\'s length', () => {
    const R = axisAngleMatrix(0.3, -0.3, 0.1);
    const t = { x: 50, y: 30, z: 500 };
    const truth = placeHand(OPEN_HAND_MM, R, t);
    const solved = solveHandPose(imageOf(K_720, truth, 1, rng(3).gauss), OPEN_HAND_MM, K_720)!;
    for (const i of HAND_PALM) {
      expect(dist(solved.joints[i]!, truth[i]!)).toBeLessThan(10);
      expect(dist(solved.modelJoints[i]!, truth[i]!)).toBeLessThan(10);
    }
  });

  it('the depth comes from the scale: a hand assumed 10 % larger is 10 % farther, same image', () => {
    const truth = placeHand(OPEN_HAND_MM, axisAngleMatrix(0.2, 0.3, 0), { x: 0, y: 0, z: 400 });
    const image = imageOf(K_720, truth);
    const a = solveHandPose(image, OPEN_HAND_MM, K_720, 1)!;
    const b = solveHandPose(image, OPEN_HAND_MM, K_720, 1.1)!;
    expect(a.pose.translation.z).toBeCloseTo(400, 3);
    expect(b.pose.translation.z / a.pose.translation.z).toBeCloseTo(1.1, 4);
    expect(rotationAngleDeg(a.pose.rotation, b.pose.rotation)).toBeLessThan(1e-3);
  });

  it('finds a hand upside down or turned away without a previous pose (the camera-aligned start alone does not)', () => {
    for (const w of [[0, 0, Math.PI], [0.5, 0, Math.PI], [0, 2.8, 0.3]]) {
      const R = axisAngleMatrix(w[0]!, w[1]!, w[2]!);
      const image = imageOf(K_720, placeHand(OPEN_HAND_MM, R, { x: 20, y: 0, z: 450 }), 1, rng(2).gauss);
      const solved = solveHandPose(image, OPEN_HAND_MM, K_720)!;
      expect(solved).not.toBeNull();
      expect(rotationAngleDeg(solved.pose.rotation, R)).toBeLessThan(3);
      expect(solved.rms).toBeLessThan(2.5);
    }
  });

  it('down-weights one grossly wrong fingertip (robust)', () => {
    const R = axisAngleMatrix(0.1, 0.2, 0);
    const t = { x: 0, y: 0, z: 500 };
    const image = imageOf(K_720, placeHand(OPEN_HAND_MM, R, t), 0.5, rng(11).gauss);
    image[8] = { x: image[8]!.x + 60, y: image[8]!.y - 40 };
    const solved = solveHandPose(image, OPEN_HAND_MM, K_720)!;
    expect(dist(solved.pose.translation, t) / 500).toBeLessThan(0.02);
    expect(rotationAngleDeg(solved.pose.rotation, R)).toBeLessThan(2);
  });
});

describe('solveHandPose refuses implausible solutions', () => {
  const truth = placeHand(OPEN_HAND_MM, axisAngleMatrix(0.1, 0.2, 0), { x: 0, y: 0, z: 450 });
  const image = imageOf(K_720, truth);
  it('landmarks that do not belong to the model (shuffled) give null', () => {
    const shuffled = image.map((_, i) => image[(i * 5) % 21]!);
    expect(solveHandPose(shuffled, OPEN_HAND_MM, K_720)).toBeNull();
  });
  it('a hand nearer than the minimum depth or farther than the maximum gives null', () => {
    expect(solveHandPose(image, OPEN_HAND_MM, K_720)).not.toBeNull();
    expect(solveHandPose(image, OPEN_HAND_MM, K_720, 1, { minDepthMm: 480 })).toBeNull();
    expect(solveHandPose(image, OPEN_HAND_MM, K_720, 1, { maxDepthMm: 400 })).toBeNull();
    // The same image with a hand 0.1 times the size: at 45 mm, joints within 50 mm of the lens.
    expect(solveHandPose(image, OPEN_HAND_MM, K_720, 0.1)).toBeNull();
  });
  it('degenerate input gives null', () => {
    const collapsed = image.map(() => ({ x: 600, y: 300 }));
    expect(solveHandPose(collapsed, OPEN_HAND_MM, K_720)).toBeNull();
    expect(solveHandPose(image.slice(0, 20), OPEN_HAND_MM, K_720)).toBeNull();
    expect(solveHandPose(image, OPEN_HAND_MM.map(() => ({ x: 0, y: 0, z: 0 })), K_720)).toBeNull();
    expect(solveHandPose(image.map((p, i) => (i === 3 ? { x: NaN, y: p.y } : p)), OPEN_HAND_MM, K_720)).toBeNull();
  });
});

describe('solveHandPose on MediaPipe\'s recorded landmarks (96 views of a rendered hand, known K)', () => {
  it('solves every view, reprojecting within the gate, at a plausible depth', () => {
    const rel: number[] = [];
    for (const set of MEDIAPIPE_VIEWS) {
      for (const v of set.views) {
        const image = toPixels(v.landmarks);
        const solved = solveHandPose(image, toMm(v.worldLandmarks), set.K);
        expect(solved).not.toBeNull();
        rel.push(solved!.rms / solved!.sizePx);
        // The renders place the hand 25-50 cm from the camera (calibration-e2e.test.js, depthRange 0.25-0.5 m);
        // the bounds leave room for the rendered hand's size against MediaPipe's average one.
        expect(solved!.pose.translation.z).toBeGreaterThan(200);
        expect(solved!.pose.translation.z).toBeLessThan(700);
      }
    }
    rel.sort((a, b) => a - b);
    console.log(`recorded views: RMS / palm size median ${rel[rel.length >> 1]!.toFixed(3)}, max ${rel[rel.length - 1]!.toFixed(3)} (gate 0.5)`);
    expect(rel.length).toBe(96);
  });
  it('on photos (test/fixtures/hand-landmarks-photos.json, prior K): reprojects at 9-18 % of the palm size, at 15-60 cm; one frame refused', () => {
    const photos = JSON.parse(readFileSync(new URL('../fixtures/hand-landmarks-photos.json', import.meta.url), 'utf8')).hands as
      { photo: string; frame: number; width: number; height: number; landmarks: number[][]; worldLandmarks: number[][] }[];
    const refused: string[] = [];
    for (const h of photos) {
      const solved = solveHandPose(toPixels(h.landmarks), toMm(h.worldLandmarks), priorIntrinsics(h.width, h.height));
      if (!solved) { refused.push(`${h.photo}#${h.frame}`); continue; }
      expect(solved.rms / solved.sizePx).toBeLessThan(0.2);
      expect(solved.pose.translation.z).toBeGreaterThan(150);
      expect(solved.pose.translation.z).toBeLessThan(600);
    }
    // The first frame of the close-up of a hand pointing down: MediaPipe's world and image landmarks disagree
    // by 54 % of the palm size (40 px); the next frames of the same photo by 18 % and are kept.
    expect(refused).toEqual(['hands_dorsal_spread.jpg#1']);
  });

  it('weights: palm points count most, tips least', () => {
    for (const i of HAND_PALM) expect(HAND_POSE_WEIGHTS[i]).toBe(1);
    expect(Math.max(...[4, 8, 12, 16, 20].map((i) => HAND_POSE_WEIGHTS[i]!))).toBeLessThan(Math.min(...[6, 10, 14, 18].map((i) => HAND_POSE_WEIGHTS[i]!)));
  });
});
