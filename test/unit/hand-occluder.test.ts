/**
 * The depth-only hand (src/render/hand-occluder.ts): where its parts sit, what of the image it covers
 * (rays from the camera through the landmarks, in three.js), and the push in front of the face.
 */
import { readFileSync } from 'node:fs';
import { Matrix4, Ray, Raycaster, Vector3 } from 'three';
import type { HandState } from '../../src/core/frame-state.js';
import type { Intrinsics, Vec2, Vec3 } from '../../src/math/types.js';
import { HAND_JOINT_RADII_MM, HandOccluder, TIP_PULL_BACK, boneRadius, pushInFront } from '../../src/render/hand-occluder.js';
import { HAND_BONES, HAND_PALM, HAND_TIPS } from '../../src/tracking/hand/landmarks.js';
import { HandTracker } from '../../src/tracking/hand/hand-tracks.js';
import { priorIntrinsics } from '../../src/math/camera.js';
import { K_720, OPEN_HAND_MM, axisAngleMatrix, imageOf, placeHand, project, toMm, toPixels } from '../synthetic/hand-synthetic.js';

function handState(t: Vec3, factor = 1, w: [number, number, number] = [0.2, 0.3, 0.1], id = 1): HandState {
  const joints = placeHand(OPEN_HAND_MM, axisAngleMatrix(...w), t, factor);
  return {
    id, handedness: 'Right', score: 1,
    landmarks: imageOf(K_720, joints), worldLandmarks: OPEN_HAND_MM,
    pose: { rotation: axisAngleMatrix(...w), translation: t }, joints,
    scale: { source: 'prior', factor, expectedError: 0.07 },
  };
}

const toScene = (p: Vec3) => new Vector3(p.x, -p.y, -p.z);

/** Ray from the camera centre through pixel p, in the scene frame. */
function pixelRay(k: Intrinsics, p: Vec2): Raycaster {
  const r = new Raycaster();
  r.ray = new Ray(new Vector3(0, 0, 0), new Vector3((p.x - k.cx) / k.fx, -(p.y - k.cy) / k.fy, -1).normalize());
  r.far = 1e5;
  return r;
}

function hits(occ: HandOccluder, k: Intrinsics, p: Vec2): number {
  occ.group.updateMatrixWorld(true);
  occ.joints.computeBoundingSphere();
  occ.bones.computeBoundingSphere();
  return pixelRay(k, p).intersectObject(occ.group, true).filter((h) => h.object.visible).length;
}

describe('HandOccluder parts', () => {
  const hand = handState({ x: 30, y: -20, z: 500 });
  const occ = new HandOccluder();
  occ.fit([hand]);
  const m = new Matrix4();

  it('one slot shown, the other hidden; depth-only material drawn first', () => {
    expect(occ.group.visible).toBe(true);
    expect(occ.joints.count).toBe(21);
    expect(occ.bones.count).toBe(HAND_BONES.length);
    expect(occ.palms[0]!.visible).toBe(true);
    expect(occ.palms[1]!.visible).toBe(false);
    for (const mesh of [occ.joints, occ.bones, occ.palms[0]!]) {
      expect(mesh.renderOrder).toBe(-1);
      const mat = mesh.material as { colorWrite: boolean; depthWrite: boolean };
      expect(mat.colorWrite).toBe(false);
      expect(mat.depthWrite).toBe(true);
    }
  });

  it('each bone runs from its parent joint to its child joint; a tip bone with its sphere reaches the tip', () => {
    HAND_BONES.forEach(([a, b], k) => {
      occ.bones.getMatrixAt(k, m);
      const start = new Vector3(0, 0, 0).applyMatrix4(m);
      const end = new Vector3(0, 1, 0).applyMatrix4(m);
      const side = new Vector3(1, 0, 0).applyMatrix4(m).sub(start).length();
      expect(start.distanceTo(toScene(hand.joints![a]!))).toBeLessThan(1e-3);
      expect(side).toBeCloseTo(boneRadius(a, b), 3);
      if (HAND_TIPS.includes(b)) {
        const tipR = HAND_JOINT_RADII_MM[b]!;
        // The far end is the tip sphere's centre, half a radius short of the tip landmark, on the bone.
        expect(end.distanceTo(toScene(hand.joints![b]!))).toBeCloseTo(TIP_PULL_BACK * tipR, 3);
        occ.joints.getMatrixAt(b, m);
        expect(new Vector3(0, 0, 0).applyMatrix4(m).distanceTo(end)).toBeLessThan(1e-3);
      } else {
        expect(end.distanceTo(toScene(hand.joints![b]!))).toBeLessThan(1e-3);
      }
    });
  });

  it('joint spheres sit on the joints with the cited radii', () => {
    for (let i = 0; i < 21; i++) {
      if (HAND_TIPS.includes(i)) continue;
      occ.joints.getMatrixAt(i, m);
      const c = new Vector3(0, 0, 0).applyMatrix4(m);
      expect(c.distanceTo(toScene(hand.joints![i]!))).toBeLessThan(1e-3);
      expect(new Vector3(0, 0, 1).applyMatrix4(m).distanceTo(c)).toBeCloseTo(HAND_JOINT_RADII_MM[i]!, 3);
    }
  });

  it('the palm slab is as thick as the MCP spheres and contains the palm points', () => {
    const pos = occ.palms[0]!.geometry.getAttribute('position');
    for (let i = 0; i < HAND_PALM.length; i++) {
      const top = new Vector3().fromBufferAttribute(pos, i);
      const bottom = new Vector3().fromBufferAttribute(pos, HAND_PALM.length + 1 + i);
      expect(top.distanceTo(bottom)).toBeCloseTo(22, 3);
      expect(top.clone().add(bottom).multiplyScalar(0.5).distanceTo(toScene(hand.joints![HAND_PALM[i]!]!))).toBeLessThan(1e-3);
    }
  });
});

describe('HandOccluder covers the hand seen through K', () => {
  for (const [name, t, w] of [
    ['frontal at 50 cm', { x: 30, y: -20, z: 500 }, [0, 0, 0]],
    ['tilted at 35 cm', { x: -60, y: 40, z: 350 }, [0.5, -0.4, 0.3]],
    ['palm turned 60 deg at 70 cm', { x: 0, y: 0, z: 700 }, [0, 1.05, 0]],
  ] as const) {
    it(name, () => {
      const hand = handState(t, 1, [...w] as [number, number, number]);
      const occ = new HandOccluder();
      occ.fit([hand]);
      const lm = hand.landmarks;
      // Every landmark, and points along every bone in the image.
      lm.forEach((p, i) => expect([i, hits(occ, K_720, p) > 0]).toEqual([i, true]));
      for (const [a, b] of HAND_BONES) {
        for (const s of [0.25, 0.5, 0.75]) {
          expect(hits(occ, K_720, { x: lm[a]!.x + s * (lm[b]!.x - lm[a]!.x), y: lm[a]!.y + s * (lm[b]!.y - lm[a]!.y) })).toBeGreaterThan(0);
        }
      }
      // The middle of the palm.
      const c = HAND_PALM.reduce((s, i) => ({ x: s.x + lm[i]!.x / 6, y: s.y + lm[i]!.y / 6 }), { x: 0, y: 0 });
      expect(hits(occ, K_720, c)).toBeGreaterThan(0);
      // Nothing well beyond the middle fingertip (3 finger widths out along the finger).
      const dir = { x: lm[12]!.x - lm[11]!.x, y: lm[12]!.y - lm[11]!.y };
      const len = Math.hypot(dir.x, dir.y);
      const widthPx = (2 * 7 * K_720.fx) / hand.joints![12]!.z;
      const out = { x: lm[12]!.x + (dir.x / len) * 3 * widthPx, y: lm[12]!.y + (dir.y / len) * 3 * widthPx };
      expect(hits(occ, K_720, out)).toBe(0);
    });
  }

  it('the occluder lies at the hand\'s depth: a ray through a knuckle first hits it near that joint', () => {
    const hand = handState({ x: 0, y: 0, z: 450 }, 1, [0, 0, 0]);
    const occ = new HandOccluder();
    occ.fit([hand]);
    occ.group.updateMatrixWorld(true);
    occ.joints.computeBoundingSphere();
    occ.bones.computeBoundingSphere();
    const first = pixelRay(K_720, hand.landmarks[10]!).intersectObject(occ.group, true)[0]!;
    const z = -first.point.z;
    expect(z).toBeLessThan(hand.joints![10]!.z);
    expect(z).toBeGreaterThan(hand.joints![10]!.z - 12);
  });
});

describe('HandOccluder on MediaPipe hands from photos (HandTracker under the prior K)', () => {
  it('covers all 21 landmarks and the bones between them of every solved hand', () => {
    const photos = JSON.parse(readFileSync(new URL('../fixtures/hand-landmarks-photos.json', import.meta.url), 'utf8')).hands as
      { photo: string; width: number; height: number; handedness: 'Left' | 'Right'; score: number; landmarks: number[][]; worldLandmarks: number[][] }[];
    let solved = 0;
    for (const h of photos) {
      const K = priorIntrinsics(h.width, h.height);
      const [state] = new HandTracker().update([{ landmarks: toPixels(h.landmarks), worldLandmarks: toMm(h.worldLandmarks), handedness: h.handedness, score: h.score }], K, 0);
      if (!state!.joints) continue;
      solved++;
      const occ = new HandOccluder();
      occ.fit([state!]);
      const lm = state!.landmarks;
      lm.forEach((p, i) => expect([h.photo, i, hits(occ, K, p) > 0]).toEqual([h.photo, i, true]));
      for (const [a, b] of HAND_BONES) {
        const mid = { x: (lm[a]!.x + lm[b]!.x) / 2, y: (lm[a]!.y + lm[b]!.y) / 2 };
        expect([h.photo, a, b, hits(occ, K, mid) > 0]).toEqual([h.photo, a, b, true]);
      }
    }
    expect(solved).toBe(photos.length - 1);
  });
});

describe('HandOccluder slots', () => {
  it('two hands fill two slots; a second fit with one hand hides the second; no hand hides the group', () => {
    const occ = new HandOccluder();
    const a = handState({ x: -150, y: 0, z: 500 }, 1, [0, 0, 0], 1);
    const b = handState({ x: 150, y: 0, z: 500 }, 1, [0, 0, 0], 2);
    const geometries = [occ.joints.geometry, occ.bones.geometry, occ.palms[0]!.geometry, occ.palms[1]!.geometry];
    const arrays = [occ.joints.instanceMatrix.array, occ.bones.instanceMatrix.array];
    occ.fit([a, b]);
    expect(hits(occ, K_720, b.landmarks[9]!)).toBeGreaterThan(0);
    expect(occ.palms[1]!.visible).toBe(true);
    occ.fit([a]);
    expect(hits(occ, K_720, a.landmarks[9]!)).toBeGreaterThan(0);
    expect(hits(occ, K_720, b.landmarks[9]!)).toBe(0);
    expect(occ.palms[1]!.visible).toBe(false);
    // A hand without a solved pose takes no slot.
    occ.fit([{ ...b, pose: null, joints: null }, a]);
    expect(occ.joints.count).toBe(21);
    expect(hits(occ, K_720, a.landmarks[9]!)).toBeGreaterThan(0);
    occ.fit([]);
    expect(occ.group.visible).toBe(false);
    expect(occ.joints.count).toBe(0);
    // Reused, not rebuilt.
    expect([occ.joints.geometry, occ.bones.geometry, occ.palms[0]!.geometry, occ.palms[1]!.geometry]).toEqual(geometries);
    expect([occ.joints.instanceMatrix.array, occ.bones.instanceMatrix.array]).toEqual(arrays);
    expect(occ.joints.instanceMatrix.array).toBe(arrays[0]);
  });

  it('radii follow the hand\'s scale factor', () => {
    const occ = new HandOccluder();
    occ.fit([handState({ x: 0, y: 0, z: 500 }, 1.1)]);
    const m = new Matrix4();
    occ.joints.getMatrixAt(9, m);
    const c = new Vector3().applyMatrix4(m);
    expect(new Vector3(1, 0, 0).applyMatrix4(m).distanceTo(c)).toBeCloseTo(HAND_JOINT_RADII_MM[9]! * 1.1, 3);
  });
});

describe('frontOf: a hand over the face is put in front of it', () => {
  const hand = handState({ x: 20, y: 10, z: 520 }, 1, [0.3, 0.4, 0]);
  const far = Math.max(...hand.joints!.map((j) => j.z));

  it('pushInFront scales along the viewing rays: same pixels, no joint behind the limit', () => {
    const limit = far - 60;
    const { joints, factor } = pushInFront(hand.joints!, limit);
    expect(factor).toBeCloseTo(limit / far, 12);
    joints.forEach((j, i) => {
      expect(j.z).toBeLessThanOrEqual(limit + 1e-9);
      expect(j.z).toBeLessThan(hand.joints![i]!.z);
      const p = project(K_720, j), q = project(K_720, hand.joints![i]!);
      expect(Math.hypot(p.x - q.x, p.y - q.y)).toBeLessThan(0.01);
    });
    expect(Math.max(...joints.map((j) => j.z))).toBeCloseTo(limit, 9);
    // Already in front: unchanged.
    expect(pushInFront(hand.joints!, far + 1).factor).toBe(1);
    expect(pushInFront(hand.joints!, undefined).joints).toEqual(hand.joints);
  });

  it('fit with frontOf: the occluder moves in front, its silhouette stays', () => {
    const occ = new HandOccluder();
    const limit = far - 60;
    const placed = occ.fit([hand], { frontOf: limit });
    expect(Math.max(...placed[0]!.map((j) => j.z))).toBeCloseTo(limit, 6);
    const m = new Matrix4();
    for (let i = 0; i < 21; i++) {
      if (HAND_TIPS.includes(i)) continue;
      occ.joints.getMatrixAt(i, m);
      const c = new Vector3().applyMatrix4(m);
      const cam = { x: c.x, y: -c.y, z: -c.z };
      expect(cam.z).toBeLessThanOrEqual(limit + 1e-3);
      const p = project(K_720, cam);
      expect(Math.hypot(p.x - hand.landmarks[i]!.x, p.y - hand.landmarks[i]!.y)).toBeLessThan(0.01);
      // Radii shrink with the distance: the same width in the image.
      expect(new Vector3(1, 0, 0).applyMatrix4(m).distanceTo(c) / HAND_JOINT_RADII_MM[i]!).toBeCloseTo(limit / far, 4);
    }
    for (const p of hand.landmarks) expect(hits(occ, K_720, p)).toBeGreaterThan(0);
  });

  it('per hand: a function leaves the hand away from the face alone', () => {
    const occ = new HandOccluder();
    const other = handState({ x: -200, y: 0, z: 520 }, 1, [0, 0, 0], 2);
    const placed = occ.fit([hand, other], { frontOf: (h) => (h.id === 1 ? far - 60 : undefined) });
    expect(Math.max(...placed[0]!.map((j) => j.z))).toBeCloseTo(far - 60, 6);
    expect(placed[1]).toEqual(other.joints);
  });
});
