/**
 * Ring placement on synthetic hands whose geometry is written out here: a right hand in the camera frame
 * (OpenCV, mm), palm to the camera, fingers up, so its back faces +z (away from the camera); a left hand is
 * its mirror image (x negated), palm to the camera too. Rotations are the tests' own (hand-synthetic.ts),
 * so the truth (the back of the hand after the rotation, the phalanx direction) never comes from the code
 * under test.
 */
import { CURLED_FINGER_DEG, hiddenByCurl, placeRing, pickHand, PROXIMAL_PHALANX } from '../../src/items/ring/placement.js';
import type { Vec3 } from '../../src/math/types.js';
import { axisAngleMatrix, K_720, OPEN_HAND_MM, placeHand, project, rng } from '../synthetic/hand-synthetic.js';

// Right hand, palm to the camera, fingers up (-y), thumb on the image's right (+x), 40 cm away.
const RIGHT_PALM: Vec3[] = [
  [0, 60, 0], [25, 45, -5], [40, 25, -8], [50, 5, -10], [58, -12, -10],
  [25, -25, 0], [28, -65, 0], [30, -88, 0], [31, -108, 0],
  [7, -30, 0], [8, -75, 0], [9, -100, 0], [10, -122, 0],
  [-10, -27, 0], [-13, -68, 0], [-15, -92, 0], [-16, -110, 0],
  [-26, -18, 0], [-31, -50, 0], [-34, -68, 0], [-36, -84, 0],
].map(([x, y, z]) => ({ x: x!, y: y!, z: z! }));
const LEFT_PALM = RIGHT_PALM.map((p) => ({ x: -p.x, y: p.y, z: p.z }));
const BACK: Vec3 = { x: 0, y: 0, z: 1 };

const apply = (R: number[], p: Vec3): Vec3 => ({ x: R[0]! * p.x + R[1]! * p.y + R[2]! * p.z, y: R[3]! * p.x + R[4]! * p.y + R[5]! * p.z, z: R[6]! * p.x + R[7]! * p.y + R[8]! * p.z });
const angleDeg = (a: Vec3, b: Vec3) => (Math.acos(Math.max(-1, Math.min(1, (a.x * b.x + a.y * b.y + a.z * b.z) / Math.hypot(a.x, a.y, a.z) / Math.hypot(b.x, b.y, b.z)))) * 180) / Math.PI;
const col = (r: readonly number[], c: number): Vec3 => ({ x: r[c]!, y: r[3 + c]!, z: r[6 + c]! });
const at = (hand: Vec3[], R: number[], t: Vec3) => placeHand(hand, R, t);

describe('placeRing', () => {
  const t = { x: 20, y: -10, z: 400 };
  it('sits on the proximal phalanx at the MCP end, its axis along it, for every finger', () => {
    const joints = at(RIGHT_PALM, axisAngleMatrix(0, 0, 0), t);
    for (const finger of ['thumb', 'index', 'middle', 'ring', 'little'] as const) {
      const [a, b] = PROXIMAL_PHALANX[finger];
      const p = placeRing(joints, 'Right', finger, 0.3);
      const mcp = joints[a]!, pip = joints[b]!;
      const want = { x: mcp.x + 0.3 * (pip.x - mcp.x), y: mcp.y + 0.3 * (pip.y - mcp.y), z: mcp.z + 0.3 * (pip.z - mcp.z) };
      expect(Math.hypot(p.centre.x - want.x, p.centre.y - want.y, p.centre.z - want.z)).toBeLessThan(1e-9);
      expect(angleDeg(col(p.pose.rotation, 1), { x: pip.x - mcp.x, y: pip.y - mcp.y, z: pip.z - mcp.z })).toBeLessThan(1e-4);
    }
    // The ring finger's MCP and PIP are landmarks 13 and 14.
    expect(PROXIMAL_PHALANX.ring).toEqual([13, 14]);
  });

  const cases: { name: string; hand: Vec3[]; label: 'Left' | 'Right'; turn: number[]; facing: 'palm' | 'back' }[] = [
    { name: 'right hand, palm to the camera', hand: RIGHT_PALM, label: 'Right', turn: [0, 0, 0], facing: 'palm' },
    { name: 'right hand, back to the camera', hand: RIGHT_PALM, label: 'Right', turn: [0, Math.PI, 0], facing: 'back' },
    { name: 'left hand, palm to the camera', hand: LEFT_PALM, label: 'Left', turn: [0, 0, 0], facing: 'palm' },
    { name: 'left hand, back to the camera', hand: LEFT_PALM, label: 'Left', turn: [0, Math.PI, 0], facing: 'back' },
  ];
  for (const c of cases) {
    it(`${c.name}: the top of the band is on the back of the finger, over many rotations`, () => {
      const { uniform } = rng(14);
      for (let trial = 0; trial < 40; trial++) {
        // Tilts up to about 40 degrees and any roll in the image plane, after the turn.
        const tilt = axisAngleMatrix((uniform() - 0.5) * 1.4, (uniform() - 0.5) * 1.4, (uniform() - 0.5) * 2 * Math.PI);
        const turn = axisAngleMatrix(c.turn[0]!, c.turn[1]!, c.turn[2]!);
        const R = [0, 1, 2].flatMap((r) => [0, 1, 2].map((k) => tilt[r * 3]! * turn[k]! + tilt[r * 3 + 1]! * turn[3 + k]! + tilt[r * 3 + 2]! * turn[6 + k]!));
        const p = placeRing(at(c.hand, R, t), c.label, 'ring', 0.3);
        const back = apply(R, BACK);
        expect(angleDeg(p.dorsal, back)).toBeLessThan(1e-4);
        // The finger lies in the palm plane here: the top is the back of the hand itself.
        expect(angleDeg(col(p.pose.rotation, 2), back)).toBeLessThan(1e-4);
        expect(p.fingerToPalmDeg).toBeCloseTo(90, 3);
        if (Math.abs(back.z) > 0.3) expect(p.facing).toBe(back.z > 0 ? 'palm' : 'back');
      }
      const p0 = placeRing(at(c.hand, axisAngleMatrix(c.turn[0]!, c.turn[1]!, c.turn[2]!), t), c.label, 'ring', 0.3);
      expect(p0.facing).toBe(c.facing);
      // Face-on but off the optical axis: the viewing ray to the ring is 8-10 degrees from +z.
      expect(p0.faceOn).toBeGreaterThan(0.98);
    });
  }

  it('a flexed finger tilts the band with it: the angle to the palm is arccos of the phalanx and the normal', () => {
    for (const flex of [20, 45, 70]) {
      const hand = RIGHT_PALM.map((p) => ({ ...p }));
      const [a, b] = [13, 14];
      const L = Math.hypot(hand[b]!.x - hand[a]!.x, hand[b]!.y - hand[a]!.y);
      const dir = { x: (hand[b]!.x - hand[a]!.x) / L, y: (hand[b]!.y - hand[a]!.y) / L };
      const f = (flex * Math.PI) / 180;
      // Curl towards the palm: towards the camera (-z) for this palm-facing hand.
      hand[b] = { x: hand[a]!.x + dir.x * L * Math.cos(f), y: hand[a]!.y + dir.y * L * Math.cos(f), z: -L * Math.sin(f) };
      const p = placeRing(at(hand, axisAngleMatrix(0.2, -0.3, 0.1), t), 'Right', 'ring', 0.3);
      expect(p.fingerToPalmDeg).toBeCloseTo(90 + flex, 3);
      // The top stays perpendicular to the finger and on its back side.
      const back = apply(axisAngleMatrix(0.2, -0.3, 0.1), BACK);
      expect(angleDeg(col(p.pose.rotation, 2), back)).toBeCloseTo(flex, 3);
    }
  });

  it('a finger bent 90 degrees keeps a defined top (the metacarpal direction)', () => {
    const hand = RIGHT_PALM.map((p) => ({ ...p }));
    hand[14] = { x: hand[13]!.x, y: hand[13]!.y, z: -40 };
    const p = placeRing(at(hand, axisAngleMatrix(0, 0, 0), t), 'Right', 'ring', 0.3);
    const top = col(p.pose.rotation, 2);
    expect(Math.hypot(top.x, top.y, top.z)).toBeCloseTo(1, 9);
    // Wrist to MCP is up the image (-y); the finger's back then faces up.
    expect(top.y).toBeLessThan(-0.5);
  });

  it('on a MediaPipe world hand (recorded, right) projected through K, the ring lands between landmarks 13 and 14', () => {
    const joints = placeHand(OPEN_HAND_MM, axisAngleMatrix(0.1, 0.2, 0), { x: 0, y: 0, z: 450 });
    const p = placeRing(joints, 'Right', 'ring', 0.3);
    const c = project(K_720, p.centre), a = project(K_720, joints[13]!), b = project(K_720, joints[14]!);
    const ab = { x: b.x - a.x, y: b.y - a.y };
    const s = ((c.x - a.x) * ab.x + (c.y - a.y) * ab.y) / (ab.x ** 2 + ab.y ** 2);
    const off = Math.abs((c.x - a.x) * ab.y - (c.y - a.y) * ab.x) / Math.hypot(ab.x, ab.y);
    expect(off).toBeLessThan(1e-4);
    expect(s).toBeGreaterThan(0.25);
    expect(s).toBeLessThan(0.35);
  });
});

describe('pickHand', () => {
  const joints = RIGHT_PALM;
  const hands = [{ handedness: 'Right' as const, joints }, { handedness: 'Left' as const, joints: LEFT_PALM }, { handedness: 'Left' as const, joints: null }];
  it('takes the named hand, or the first with joints', () => {
    expect(pickHand(hands, 'left')).toBe(hands[1]);
    expect(pickHand(hands, 'right')).toBe(hands[0]);
    expect(pickHand(hands, 'any')).toBe(hands[0]);
    expect(pickHand([hands[2]!], 'any')).toBeNull();
    expect(pickHand([], 'any')).toBeNull();
  });
});

describe('a curled finger hides its ring when the palm faces the camera', () => {
  const t = { x: 20, y: -10, z: 400 };
  /** RIGHT_PALM with the ring finger bent `deg` at the PIP towards the palm (-z, the camera), its DIP and tip with it. */
  const curled = (deg: number): Vec3[] => {
    const hand = RIGHT_PALM.map((p) => ({ ...p }));
    const pip = hand[14]!;
    const f = (deg * Math.PI) / 180;
    for (const [i, len] of [[15, 24], [16, 42]] as const) hand[i] = { x: pip.x, y: pip.y - len * Math.cos(f), z: -len * Math.sin(f) };
    return hand;
  };
  it('measures the bend at the PIP: 0 for the straight finger, the bend given', () => {
    expect(placeRing(at(curled(0), axisAngleMatrix(0, 0, 0), t), 'Right', 'ring', 0.5).curlDeg).toBeLessThan(6);
    for (const deg of [30, 60, 100]) {
      const p = placeRing(at(curled(deg), axisAngleMatrix(0.2, -0.3, 0.1), t), 'Right', 'ring', 0.5);
      // The drawn phalanx (13 to 14) leans 4 degrees off the image's vertical: within that of the bend given.
      expect(Math.abs(p.curlDeg - deg)).toBeLessThan(6);
    }
  });
  it(`from ${CURLED_FINGER_DEG} degrees with the palm to the camera, not with the back (the base of the finger shows)`, () => {
    const palm = (deg: number) => placeRing(at(curled(deg), axisAngleMatrix(0, 0, 0), t), 'Right', 'ring', 0.5);
    const back = (deg: number) => placeRing(at(curled(deg), axisAngleMatrix(0, Math.PI, 0), t), 'Right', 'ring', 0.5);
    expect(palm(90).facing).toBe('palm');
    expect(hiddenByCurl(palm(90))).toBe(true);
    expect(hiddenByCurl(palm(70))).toBe(true);
    expect(hiddenByCurl(palm(30))).toBe(false);
    expect(back(90).facing).toBe('back');
    expect(hiddenByCurl(back(90))).toBe(false);
  });
});
