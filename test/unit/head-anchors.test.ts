/**
 * Head anchors (src/render/head-anchors.ts, exported from truesize-tryon/plugin): where they land on a
 * tracked face, checked against the canonical face's landmarks, against anthropometric ranges of adult
 * heads, and against the head model's own geometry (the mirrored .glb, read here: the anchors must lie on
 * its surface once it is moved by HEAD_MODEL_TRANSFORM, and that transform must put its face on the
 * canonical face).
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { canonicalFace, FACE } from '../../src/tracking/canonical-face.js';
import { rodrigues } from '../../src/math/rotation.js';
import { HEAD_ANCHOR_NAMES, hatLine, hatLineLocal, headAnchor, headAnchorLocal, headSize } from '../../src/plugin.js';
import { HEAD_MODEL_TRANSFORM } from '../../src/render/head-model-data.js';
import type { Pose, Vec3 } from '../../src/math/types.js';

/** A face looking straight at the camera 600 mm away: model x (subject's left) = camera +x, y up = -y, z out = -z. */
const FRONTAL: Pose = { rotation: [1, 0, 0, 0, -1, 0, 0, 0, -1], translation: { x: 0, y: 0, z: 600 } };

/** The test's own placement of a canonical point (mm) by a pose and scale (what FaceState.points is). */
function place(pose: Pose, s: number, p: Vec3): Vec3 {
  const m = pose.rotation;
  return {
    x: s * (m[0]! * p.x + m[1]! * p.y + m[2]! * p.z) + pose.translation.x,
    y: s * (m[3]! * p.x + m[4]! * p.y + m[5]! * p.z) + pose.translation.y,
    z: s * (m[6]! * p.x + m[7]! * p.y + m[8]! * p.z) + pose.translation.z,
  };
}
const dist = (a: Vec3, b: Vec3) => Math.hypot(a.x - b.x, a.y - b.y, a.z - b.z);
const sub = (a: Vec3, b: Vec3): Vec3 => ({ x: a.x - b.x, y: a.y - b.y, z: a.z - b.z });
const dot = (a: Vec3, b: Vec3) => a.x * b.x + a.y * b.y + a.z * b.z;
const cross = (a: Vec3, b: Vec3): Vec3 => ({ x: a.y * b.z - a.z * b.y, y: a.z * b.x - a.x * b.z, z: a.x * b.y - a.y * b.x });
/** Distance from p to triangle abc: to its plane when p projects inside, else to the nearest edge. */
function pointTriangle(p: Vec3, a: Vec3, b: Vec3, c: Vec3): number {
  const n = cross(sub(b, a), sub(c, a));
  const nn = dot(n, n);
  if (nn > 1e-12) {
    const inside = [[a, b], [b, c], [c, a]].every(([u, v]) => dot(cross(sub(v!, u!), sub(p, u!)), n) >= 0);
    if (inside) return Math.abs(dot(sub(p, a), n)) / Math.sqrt(nn);
  }
  const seg = (u: Vec3, v: Vec3) => {
    const d = sub(v, u), l = dot(d, d);
    const t = l > 0 ? Math.max(0, Math.min(1, dot(sub(p, u), d) / l)) : 0;
    return dist(p, { x: u.x + d.x * t, y: u.y + d.y * t, z: u.z + d.z * t });
  };
  return Math.min(seg(a, b), seg(b, c), seg(c, a));
}
const C = canonicalFace();

describe('head anchors on a frontal face', () => {
  const face = { pose: FRONTAL, modelScale: 1 };
  const lm = (i: number) => place(FRONTAL, 1, C[i]!);

  it('puts the ear lobes below and behind the face contour at ear level (landmarks 234 / 454), on their own side', () => {
    const left = headAnchor(face, 'earLobeLeft');
    const right = headAnchor(face, 'earLobeRight');
    const c454 = lm(FACE.leftCheekContour), c234 = lm(FACE.rightCheekContour);
    // camera y down, z away from the camera
    expect(left.y - c454.y).toBeGreaterThan(15);
    expect(left.y - c454.y).toBeLessThan(45);
    expect(left.z - c454.z).toBeGreaterThan(15);
    expect(left.z - c454.z).toBeLessThan(45);
    expect(right.y - c234.y).toBeGreaterThan(15);
    expect(right.z - c234.z).toBeGreaterThan(15);
    // the subject's left ear is on the image's right (camera +x) for a face looking at the camera
    expect(left.x).toBeGreaterThan(c454.x - 5);
    expect(right.x).toBeLessThan(c234.x + 5);
    // and the two sides mirror each other within a few millimetres
    expect(Math.abs(left.x + right.x)).toBeLessThan(4);
    expect(Math.abs(left.y - right.y)).toBeLessThan(4);
  });

  it('puts the ear tops above the eyes and about an ear length (55-70 mm, adults) above the lobes', () => {
    for (const side of ['Left', 'Right'] as const) {
      const top = headAnchor(face, `earTop${side}`);
      const lobe = headAnchor(face, `earLobe${side}`);
      const eye = lm(side === 'Left' ? FACE.leftEyeOuter : FACE.rightEyeOuter);
      expect(top.y).toBeLessThan(eye.y); // above (camera y down)
      expect(dist(top, lobe)).toBeGreaterThan(55);
      expect(dist(top, lobe)).toBeLessThan(72);
    }
  });

  it('puts the crown above the forehead landmark 10 by 50-80 mm, on the midline, behind the face', () => {
    const crown = headAnchor(face, 'crown');
    const top10 = lm(FACE.foreheadTop);
    expect(top10.y - crown.y).toBeGreaterThan(50);
    expect(top10.y - crown.y).toBeLessThan(80);
    expect(Math.abs(crown.x)).toBeLessThan(5);
    expect(crown.z).toBeGreaterThan(top10.z + 50);
    // top of the head to the chin (landmark 152): 210-250 mm in adults
    expect(dist(crown, lm(FACE.chin))).toBeGreaterThan(200);
    expect(lm(FACE.chin).y - crown.y).toBeLessThan(250);
  });

  it('puts the forehead above the nose bridge (landmark 168), below landmark 10, on the midline surface', () => {
    const f = headAnchor(face, 'forehead');
    expect(f.y).toBeLessThan(lm(FACE.noseBridge).y - 20);
    expect(f.y).toBeGreaterThan(lm(FACE.foreheadTop).y);
    expect(Math.abs(f.x)).toBeLessThan(1);
    expect(headAnchor(face, 'noseBridge')).toEqual(expect.objectContaining({ x: lm(FACE.noseBridge).x }));
    expect(dist(headAnchor(face, 'noseBridge'), lm(FACE.noseBridge))).toBeLessThan(0.2);
  });

  it('gives a hat line about 13 mm above the ear tops at the sides, lower at the back than at the front, closed around the head', () => {
    const h = hatLine(face);
    // plane normal points to the top of the head: camera -y, tilted front-up a few degrees
    expect(h.normal.y).toBeLessThan(-0.95);
    const earTop = headAnchor(face, 'earTopLeft');
    // the loop's side point (+axisX = subject's left) is 10-16 mm above the ear top
    const side = h.loop[0]!;
    expect(earTop.y - side.y).toBeGreaterThan(8);
    expect(earTop.y - side.y).toBeLessThan(20);
    const front = h.loop[6]!, back = h.loop[18]!;
    expect(front.z).toBeLessThan(back.z); // front is nearer the camera
    expect(back.y).toBeGreaterThan(front.y); // the back sits lower (camera y down)
    // every loop point on the plane, and the loop's length close to the stated perimeter (24-gon of a convex loop)
    let len = 0;
    for (let i = 0; i < h.loop.length; i++) {
      const p = h.loop[i]!, q = h.loop[(i + 1) % h.loop.length]!;
      len += dist(p, q);
      expect(Math.abs((p.x - h.centre.x) * h.normal.x + (p.y - h.centre.y) * h.normal.y + (p.z - h.centre.z) * h.normal.z)).toBeLessThan(0.5);
    }
    expect(len / h.perimeter).toBeGreaterThan(0.97);
    expect(len / h.perimeter).toBeLessThanOrEqual(1.001);
  });

  it('sizes an average adult head: circumference 540-600 mm, breadth 140-165 mm, length 180-215 mm', () => {
    const s = headSize();
    expect(s.circumference).toBeGreaterThan(540);
    expect(s.circumference).toBeLessThan(600);
    expect(s.breadth).toBeGreaterThan(140);
    expect(s.breadth).toBeLessThan(165);
    expect(s.length).toBeGreaterThan(180);
    expect(s.length).toBeLessThan(215);
    expect(s.breadth).toBeLessThan(s.length);
  });
});

describe('head anchors follow the pose and the scale', () => {
  it('moves every anchor rigidly with the head and scales it with modelScale', () => {
    const pose: Pose = { rotation: rodrigues({ x: 0.1, y: Math.PI * 0.75, z: 0.2 }), translation: { x: 30, y: -20, z: 550 } };
    const face = { pose, modelScale: 1.08 };
    for (const name of HEAD_ANCHOR_NAMES) {
      const got = headAnchor(face, name);
      const want = place(pose, 1.08, headAnchorLocal(name));
      expect(dist(got, want)).toBeLessThan(1e-9);
    }
    // the ear-lobe distance is a length: it scales with modelScale and is pose-invariant
    const d1 = dist(headAnchor(face, 'earLobeLeft'), headAnchor(face, 'earLobeRight'));
    const d0 = dist(headAnchorLocal('earLobeLeft'), headAnchorLocal('earLobeRight'));
    expect(d1 / d0).toBeCloseTo(1.08, 9);
    const h = hatLine(face), h0 = hatLineLocal();
    expect(h.perimeter / h0.perimeter).toBeCloseTo(1.08, 9);
    expect(Math.hypot(h.normal.x, h.normal.y, h.normal.z)).toBeCloseTo(1, 6);
  });

  it('sends the left ear lobe away from the camera when the nose turns to the subject\'s left (yaw about model y)', () => {
    const yaw = rodrigues({ x: 0, y: 0.6, z: 0 }); // model frame: the nose (+z) turns towards +x, the subject's left
    const m = FRONTAL.rotation;
    const r = [0, 1, 2].flatMap((i) => [0, 1, 2].map((j) => m[i * 3]! * yaw[j]! + m[i * 3 + 1]! * yaw[3 + j]! + m[i * 3 + 2]! * yaw[6 + j]!));
    const face = { pose: { rotation: r, translation: FRONTAL.translation }, modelScale: 1 };
    const nose = place(face.pose, 1, C[FACE.noseTip]!);
    const left = headAnchor(face, 'earLobeLeft'), right = headAnchor(face, 'earLobeRight');
    expect(nose.x).toBeGreaterThan(30); // image right: the subject's left
    expect(left.z - right.z).toBeGreaterThan(60); // the left lobe is now far behind the right one
    expect(headAnchor(face, 'earTopLeft').z).toBeGreaterThan(headAnchor(face, 'crown').z - 20);
  });

  it('rejects an unknown anchor name', () => {
    expect(() => headAnchorLocal('chinStrap' as never)).toThrow(RangeError);
  });
});

const GLB = join(process.cwd(), 'assets/media/occluder/jeeliz_head_occluder.glb');
(existsSync(GLB) ? describe : describe.skip)('head model geometry (assets/media/occluder/jeeliz_head_occluder.glb)', () => {
  // The .glb: one mesh, non-indexed POSITION (float32) in head-model units; read directly.
  const bytes = readFileSync(GLB);
  const jsonLen = bytes.readUInt32LE(12);
  const gltf = JSON.parse(bytes.subarray(20, 20 + jsonLen).toString('utf8'));
  const binStart = 20 + jsonLen + 8;
  const acc = gltf.accessors[gltf.meshes[0].primitives[0].attributes.POSITION];
  const view = gltf.bufferViews[acc.bufferView];
  const pos = new Float32Array(bytes.buffer.slice(bytes.byteOffset + binStart + (view.byteOffset ?? 0), bytes.byteOffset + binStart + (view.byteOffset ?? 0) + acc.count * 12));
  const { scale: s, rotation: R, translation: t } = HEAD_MODEL_TRANSFORM;
  const head: Vec3[] = [];
  for (let i = 0; i < acc.count; i++) {
    const x = pos[i * 3]!, y = pos[i * 3 + 1]!, z = pos[i * 3 + 2]!;
    head.push({
      x: s * (R[0][0] * x + R[0][1] * y + R[0][2] * z) + t[0],
      y: s * (R[1][0] * x + R[1][1] * y + R[1][2] * z) + t[1],
      z: s * (R[2][0] * x + R[2][1] * y + R[2][2] * z) + t[2],
    });
  }
  /** Distance from p to the head's surface (its triangles: every 3 positions of the non-indexed mesh). */
  const nearest = (p: Vec3) => {
    let best = Infinity;
    for (let i = 0; i + 2 < head.length; i += 3) best = Math.min(best, pointTriangle(p, head[i]!, head[i + 1]!, head[i + 2]!));
    return best;
  };

  it('is aligned: the canonical eye corners, nose, mouth corners, chin and face contour lie on its surface (within 3 mm)', () => {
    for (const id of [FACE.rightEyeOuter, FACE.leftEyeOuter, FACE.rightEyeInner, FACE.leftEyeInner, FACE.noseBridge, FACE.noseTip, 61, 291, FACE.chin, FACE.rightCheekContour, FACE.leftCheekContour]) {
      expect(nearest(C[id]!)).toBeLessThan(3);
    }
  });

  it('has every anchor on its surface, the crown at its top, the lobes at its ears lowest free points', () => {
    for (const name of HEAD_ANCHOR_NAMES) expect(nearest(headAnchorLocal(name))).toBeLessThan(1.5);
    const top = head.reduce((b, q) => Math.max(b, q.y), -Infinity);
    expect(headAnchorLocal('crown').y).toBeCloseTo(top, 0);
    // no head vertex of the ear's outer band hangs lower than the lobe: vertices further out than the lobe
    // (|x| beyond it) within its depth range are all above it
    for (const side of ['Left', 'Right'] as const) {
      const lobe = headAnchorLocal(`earLobe${side}`);
      const sign = side === 'Left' ? 1 : -1;
      const outer = head.filter((q) => sign * q.x > sign * lobe.x + 1 && Math.abs(q.z - lobe.z) < 20 && q.y > lobe.y - 40);
      expect(outer.length).toBeGreaterThan(10);
      for (const q of outer) expect(q.y).toBeGreaterThan(lobe.y - 2);
    }
  });

  it('has a hat line that goes round the head at its surface: loop points on it or just outside (a band bridges hollows: within 3 mm)', () => {
    for (const p of hatLineLocal().loop) expect(nearest(p)).toBeLessThan(3);
  });
});
