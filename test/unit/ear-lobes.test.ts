/**
 * The image ear-lobe search (src/tracking/ear-lobes.ts) on drawn scenes of known geometry: a face region
 * bounded by its contour landmarks, an elliptical ear standing out beside it, a background. The truth is
 * the drawn ellipse (its lowest point, and the row 0.075 u above it), not the search's own output. The
 * real photos are in test/browser/earrings-photos.test.js.
 */
import { earSearchBox, findEarLobe, findFaceEarLobes, type EarSideName, type RgbaBlock } from '../../src/tracking/ear-lobes.js';

type RGB = readonly [number, number, number];
const SKIN: RGB = [200, 150, 120];
const BACKGROUND: RGB = [60, 90, 140];
const W = 640, H = 480;

/** The face frame: iris centres 100 px apart (u), rolled by `rollDeg`, right iris at (270, 200). */
function frame(rollDeg = 0) {
  const r = (rollDeg * Math.PI) / 180;
  const X = { x: Math.cos(r), y: Math.sin(r) }, Y = { x: -Math.sin(r), y: Math.cos(r) };
  const origin = { x: 270, y: 200 };
  const toImage = (a: number, b: number) => ({ x: origin.x + X.x * a + Y.x * b, y: origin.y + X.y * a + Y.y * b });
  const toFace = (x: number, y: number) => ({ a: (x - origin.x) * X.x + (y - origin.y) * X.y, b: (x - origin.x) * Y.x + (y - origin.y) * Y.y });
  return { toImage, toFace };
}

/** Contour (a, b) of the right side from the ear's height to the jaw (landmarks 234, 93, 132, 58, 172); the left mirrors it about a = 50. */
const RIGHT_CONTOUR: [number, number][] = [[-55, 35], [-55, 55], [-52, 75], [-45, 95], [-35, 112]];
const RIGHT_IDS = [234, 93, 132, 58, 172];
const LEFT_IDS = [454, 323, 361, 288, 397];

function landmarks(rollDeg = 0): Float32Array {
  const f = frame(rollDeg);
  const out = new Float32Array(478 * 3);
  const set = (id: number, a: number, b: number) => { const p = f.toImage(a, b); out[id * 3] = p.x; out[id * 3 + 1] = p.y; };
  set(468, 0, 0);
  set(473, 100, 0);
  RIGHT_CONTOUR.forEach(([a, b], i) => { set(RIGHT_IDS[i]!, a, b); set(LEFT_IDS[i]!, 100 - a, b); });
  return out;
}

function contourA(b: number): number {
  const c = RIGHT_CONTOUR;
  if (b <= c[0]![1]) return c[0]![0];
  for (let i = 1; i < c.length; i++) if (b <= c[i]![1]) return c[i - 1]![0] + ((b - c[i - 1]![1]) / (c[i]![1] - c[i - 1]![1])) * (c[i]![0] - c[i - 1]![0]);
  return c[c.length - 1]![0];
}

/** An ear on the right: an ellipse centred (a, b) with half-axes ra, rb, in face units (u = 100 px). */
interface Ear { a: number; b: number; ra: number; rb: number; colour?: RGB }
const EAR: Ear = { a: -62, b: 50, ra: 13, rb: 30 };

interface Scene { rollDeg?: number; ears?: EarSideName[]; ear?: Ear; background?: RGB; earColour?: RGB; neck?: boolean }

function draw(scene: Scene = {}): RgbaBlock {
  const f = frame(scene.rollDeg ?? 0);
  const ear = scene.ear ?? EAR;
  const ears = scene.ears ?? ['right', 'left'];
  const bg = scene.background ?? BACKGROUND;
  const data = new Uint8ClampedArray(W * H * 4);
  for (let y = 0; y < H; y++) {
    for (let x = 0; x < W; x++) {
      const { a, b } = f.toFace(x, y);
      // Mirror the left half onto the right: the scene is symmetric about a = 50.
      const side: EarSideName = a < 50 ? 'right' : 'left';
      const am = side === 'right' ? a : 100 - a;
      let c: RGB = bg;
      const inFace = b > -80 && b < 140 && am >= contourA(b) - 0.0001 && (b < 112 || am > -35 + (b - 112));
      if (inFace) c = SKIN;
      if (scene.neck && b > 112 && am > -38) c = SKIN;
      if (ears.includes(side) && ((am - ear.a) / ear.ra) ** 2 + ((b - ear.b) / ear.rb) ** 2 <= 1) c = scene.earColour ?? SKIN;
      const o = (y * W + x) * 4;
      data[o] = c[0]; data[o + 1] = c[1]; data[o + 2] = c[2]; data[o + 3] = 255;
    }
  }
  return { width: W, height: H, data, x0: 0, y0: 0 };
}

function readerOf(img: RgbaBlock) {
  return (b: { x: number; y: number; width: number; height: number }) => {
    const out = new Uint8ClampedArray(b.width * b.height * 4);
    for (let y = 0; y < b.height; y++) out.set((img.data as Uint8ClampedArray).subarray(((b.y + y) * W + b.x) * 4, ((b.y + y) * W + b.x + b.width) * 4), y * b.width * 4);
    return out;
  };
}

/** The drawn truth of one side: the ellipse's lowest point, and the piercing row 0.075 u above it (x at the ear run's middle is not asserted to better than 3 px). */
function truth(side: EarSideName, rollDeg = 0, ear: Ear = EAR) {
  const f = frame(rollDeg);
  const a = side === 'right' ? ear.a : 100 - ear.a;
  return { bottom: f.toImage(a, ear.b + ear.rb), piercingB: ear.b + ear.rb - 7.5, f };
}

describe('findEarLobe on drawn ears', () => {
  it('finds both lobes: the bottom within 1.5 px of the drawn ellipse, the piercing 7.5 px (0.075 u) above it', () => {
    const lm = landmarks();
    const lobes = findFaceEarLobes(lm, W, H, readerOf(draw()));
    for (const side of ['right', 'left'] as const) {
      const got = lobes[side];
      expect(got).not.toBeNull();
      const t = truth(side);
      expect(Math.hypot(got!.bottom.x - t.bottom.x, got!.bottom.y - t.bottom.y)).toBeLessThan(3);
      expect(Math.abs(got!.bottom.y - t.bottom.y)).toBeLessThan(1.5);
      expect(Math.abs(got!.piercing.y - (t.bottom.y - 7.5))).toBeLessThan(1.5);
      // The piercing lies in the lobe: inside the drawn ellipse.
      const { a, b } = { a: side === 'right' ? got!.piercing.x - 270 : 100 - (got!.piercing.x - 270), b: got!.piercing.y - 200 };
      expect(((a - EAR.a) / EAR.ra) ** 2 + ((b - EAR.b) / EAR.rb) ** 2).toBeLessThan(1);
    }
    expect(lobes.ms).toBeGreaterThanOrEqual(0);
  });

  it('follows a rolled head (20 degrees) and a lobe that joins the neck', () => {
    for (const scene of [{ rollDeg: 20 }, { neck: true }] as Scene[]) {
      const roll = scene.rollDeg ?? 0;
      const lobes = findFaceEarLobes(landmarks(roll), W, H, readerOf(draw(scene)));
      for (const side of ['right', 'left'] as const) {
        const t = truth(side, roll);
        expect(lobes[side]).not.toBeNull();
        expect(Math.hypot(lobes[side]!.bottom.x - t.bottom.x, lobes[side]!.bottom.y - t.bottom.y)).toBeLessThan(3);
      }
    }
  });

  it('finds nothing where no ear stands out: no ear, an ear under hair of the background colour, a skin-coloured background', () => {
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ ears: [] })))).toMatchObject({ right: null, left: null });
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ earColour: BACKGROUND })))).toMatchObject({ right: null, left: null });
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ background: [198, 151, 121] })))).toMatchObject({ right: null, left: null });
  });

  it('finds nothing for an "ear" that runs on past the jaw (a collar or hair down the side), one hugging the cheek or one too short to be an ear', () => {
    const none = { right: null, left: null };
    // Down past the jaw.
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ ear: { a: -62, b: 90, ra: 13, rb: 80 } })))).toMatchObject(none);
    // Standing out 0.08 u: the cheek's own outline, not an ear (ears stand out 0.14-0.49 u on the labelled photos).
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ ear: { a: -58, b: 50, ra: 5, rb: 30 } })))).toMatchObject(none);
    // 0.18 u tall.
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ ear: { a: -65, b: 57, ra: 12, rb: 9 } })))).toMatchObject(none);
    // The control: the same ear made 0.4 u tall is found.
    expect(findFaceEarLobes(landmarks(), W, H, readerOf(draw({ ear: { a: -65, b: 57, ra: 12, rb: 20 } }))).right).not.toBeNull();
  });

  it('reads only inside its search box, which stays within the frame; a face off the frame gives null, not a throw', () => {
    const lm = landmarks();
    const box = earSearchBox(lm, 'right', W, H)!;
    expect(box.x).toBeGreaterThanOrEqual(0);
    expect(box.x + box.width).toBeLessThanOrEqual(W);
    const img = draw();
    const read = readerOf(img);
    const lobe = findEarLobe({ width: box.width, height: box.height, data: read(box), x0: box.x, y0: box.y }, lm, 'right');
    expect(lobe).not.toBeNull();
    const shifted = Float32Array.from(lm, (v, i) => (i % 3 === 0 ? v - 400 : v));
    expect(() => findFaceEarLobes(shifted, W, H, read)).not.toThrow();
    expect(findFaceEarLobes(shifted, W, H, read).right).toBeNull();
    expect(findFaceEarLobes(new Float32Array(478 * 3), W, H, read)).toMatchObject({ right: null, left: null });
  });
});
