/**
 * EarLobeTrack: lobes found on the image become this shopper's lobes in the head's frame, and follow the
 * head. Truth: a lobe of known head-frame position, projected through a known camera at known poses; the
 * earrings' anchor then takes the measured lobe where it is plausible (anchor.ts).
 */
import { EAR_LOBE_FULL_RATE_FRAMES, EAR_LOBE_LATER_EVERY, EAR_LOBE_WINDOW, EarLobeTrack } from '../../src/tracking/ear-lobe-track.js';
import { lobeLocal, MAX_LOBE_OFFSET_MM, piercingCamera } from '../../src/items/earrings/anchor.js';
import { headAnchorLocal } from '../../src/render/head-anchors.js';
import type { Intrinsics, Pose, Vec3 } from '../../src/math/types.js';

const K: Intrinsics = { fx: 800, fy: 800, cx: 320, cy: 240, width: 640, height: 480 };
const MODEL = { right: headAnchorLocal('earLobeRight'), left: headAnchorLocal('earLobeLeft') };
const SCALE = 1.05;

/** Head pose turned by yawDeg about the camera's y axis, at 500 mm; model y up and z out of the face map to camera y down, z towards the camera. */
function pose(yawDeg: number): Pose {
  const a = (yawDeg * Math.PI) / 180, c = Math.cos(a), s = Math.sin(a);
  // Camera-from-model: first flip (y, z), then yaw about the camera's y.
  const flip = [1, 0, 0, 0, -1, 0, 0, 0, -1];
  const yaw = [c, 0, s, 0, 1, 0, -s, 0, c];
  const R = Array.from({ length: 9 }, (_, i) => {
    const r = Math.floor(i / 3), k = i % 3;
    return yaw[r * 3]! * flip[k]! + yaw[r * 3 + 1]! * flip[3 + k]! + yaw[r * 3 + 2]! * flip[6 + k]!;
  });
  return { rotation: R, translation: { x: 10, y: -20, z: 500 } };
}

function toCamera(p: Pose, local: Vec3): Vec3 {
  const R = p.rotation, t = p.translation;
  const x = local.x * SCALE, y = local.y * SCALE, z = local.z * SCALE;
  return { x: R[0]! * x + R[1]! * y + R[2]! * z + t.x, y: R[3]! * x + R[4]! * y + R[5]! * z + t.y, z: R[6]! * x + R[7]! * y + R[8]! * z + t.z };
}
const project = (c: Vec3) => ({ x: (K.fx * c.x) / c.z + K.cx, y: (K.fy * c.y) / c.z + K.cy });

/** This shopper's lobes: 8 mm lower, 6 mm further out and 3 mm further back than the head model's. */
const TRUE = {
  right: { x: MODEL.right.x - 6, y: MODEL.right.y - 8, z: MODEL.right.z - 3 },
  left: { x: MODEL.left.x + 6, y: MODEL.left.y - 8, z: MODEL.left.z - 3 },
};

function seen(p: Pose, sides: ('left' | 'right')[] = ['right', 'left'], jitter = { x: 0, y: 0 }) {
  const at = (side: 'left' | 'right') => {
    const q = project(toCamera(p, TRUE[side]));
    return { piercing: { x: q.x + jitter.x, y: q.y + jitter.y }, bottom: q };
  };
  return { right: sides.includes('right') ? at('right') : null, left: sides.includes('left') ? at('left') : null, ms: 0 };
}

describe('EarLobeTrack', () => {
  it('places a frontal view\'s lobes in the head frame: within 0.6 mm across, the depth the model\'s (3 mm off, as drawn)', () => {
    const track = new EarLobeTrack(MODEL);
    track.add(seen(pose(0)), pose(0), SCALE, K);
    const got = track.current();
    for (const side of ['right', 'left'] as const) {
      expect(Math.abs(got[side]!.x - TRUE[side].x)).toBeLessThan(0.6);
      expect(Math.abs(got[side]!.y - TRUE[side].y)).toBeLessThan(0.6);
      // Along the ray the image says nothing: the depth is the model's.
      expect(Math.abs(got[side]!.z - MODEL[side].z)).toBeLessThan(0.5);
    }
  });

  it('a lobe measured frontally follows the head turned 40 degrees: its projection within 3.5 px of the true lobe', () => {
    const track = new EarLobeTrack(MODEL);
    track.add(seen(pose(0)), pose(0), SCALE, K);
    const turned = pose(40);
    const face = { pose: { rotation: turned.rotation, translation: turned.translation }, modelScale: SCALE, earLobes: track.current() };
    for (const side of ['right', 'left'] as const) {
      const drawn = project(piercingCamera(face, side, { x: 0, y: 0, z: 0 }));
      const truth = project(toCamera(turned, TRUE[side]));
      // The depth taken from the model is 3 mm off: 3 mm x sin 40 deg x 1.6 px/mm = 3.1 px at most.
      expect(Math.hypot(drawn.x - truth.x, drawn.y - truth.y)).toBeLessThan(3.5);
      // The head model's lobe alone is further off.
      const model = project(piercingCamera({ ...face, earLobes: undefined }, side, { x: 0, y: 0, z: 0 }));
      expect(Math.hypot(model.x - truth.x, model.y - truth.y)).toBeGreaterThan(10);
    }
  });

  it('takes no lobe from an ear turned away from the camera (the far ear past 8 degrees of yaw)', () => {
    const track = new EarLobeTrack(MODEL);
    // Turned 20 degrees one way, then the other: each time one ear faces away.
    track.add(seen(pose(20)), pose(20), SCALE, K);
    const a = track.current();
    track.reset();
    track.add(seen(pose(-20)), pose(-20), SCALE, K);
    const b = track.current();
    expect([a.right === null, a.left === null].filter(Boolean).length).toBe(1);
    expect([b.right === null, b.left === null].filter(Boolean).length).toBe(1);
    expect(a.right === null).not.toBe(b.right === null);
    // Within 8 degrees both count.
    track.reset();
    track.add(seen(pose(6)), pose(6), SCALE, K);
    expect(track.current().right).not.toBeNull();
    expect(track.current().left).not.toBeNull();
  });

  it('is the median of the last EAR_LOBE_WINDOW finds: a minority of wrong outlines does not move it; reset forgets', () => {
    const track = new EarLobeTrack(MODEL);
    for (let i = 0; i < EAR_LOBE_WINDOW; i++) track.add(seen(pose(0), ['right'], i % 3 === 0 ? { x: 40, y: -30 } : { x: 0, y: 0 }), pose(0), SCALE, K);
    const got = track.current().right!;
    expect(Math.hypot(got.x - TRUE.right.x, got.y - TRUE.right.y)).toBeLessThan(0.6);
    expect(track.current().left).toBeNull();
    // The window slides: a new shopper's lobe takes over after the window.
    for (let i = 0; i < EAR_LOBE_WINDOW; i++) track.add(seen(pose(0), ['right'], { x: 8, y: 0 }), pose(0), SCALE, K);
    expect(Math.abs(track.current().right!.x - got.x)).toBeGreaterThan(3);
    track.reset();
    expect(track.empty).toBe(true);
    expect(track.current()).toEqual({ right: null, left: null });
  });

  it('asks for every frame at first, then for every EAR_LOBE_LATER_EVERY-th; a reset asks for every frame again', () => {
    const track = new EarLobeTrack(MODEL);
    const asked = (from: number) => Array.from({ length: 20 }, (_, i) => from + i).filter((n) => track.wants(n)).length;
    expect(asked(0)).toBe(20);
    for (let i = 0; i < EAR_LOBE_FULL_RATE_FRAMES; i++) track.add({ right: null, left: null, ms: 0 }, pose(0), SCALE, K);
    expect(track.searched).toBe(EAR_LOBE_FULL_RATE_FRAMES);
    expect(asked(100)).toBe(20 / EAR_LOBE_LATER_EVERY);
    track.reset();
    expect(asked(100)).toBe(20);
  });
});

describe('earrings anchor: the measured lobe where plausible', () => {
  it('uses a measured lobe within MAX_LOBE_OFFSET_MM of the head model, the model otherwise or without one', () => {
    const near = { x: MODEL.left.x + 5, y: MODEL.left.y - 10, z: MODEL.left.z };
    expect(lobeLocal({ earLobes: { left: near, right: null } }, 'left')).toEqual({ point: near, measured: true });
    expect(lobeLocal({ earLobes: { left: near, right: null } }, 'right')).toEqual({ point: MODEL.right, measured: false });
    const far = { x: MODEL.left.x, y: MODEL.left.y - MAX_LOBE_OFFSET_MM - 1, z: MODEL.left.z };
    expect(lobeLocal({ earLobes: { left: far, right: null } }, 'left')).toEqual({ point: MODEL.left, measured: false });
    expect(lobeLocal({}, 'left')).toEqual({ point: MODEL.left, measured: false });
  });
});
