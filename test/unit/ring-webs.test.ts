/**
 * The webs beside a finger, on images drawn here with known geometry: three fingers (bands of known breadth,
 * an erf edge of known blur, Gaussian noise) standing on a palm whose edge between the fingers (the webs) lies
 * at known heights on either side of the ring finger.
 */
import { findWebs } from '../../src/items/ring/webs.js';
import type { GrayImage, Vec2 } from '../../src/math/types.js';
import type { FrameState } from '../../src/core/frame-state.js';
import type { ItemHost } from '../../src/plugin.js';
import { rng } from '../synthetic/hand-synthetic.js';

function erf(x: number): number {
  // Abramowitz-Stegun 7.1.26 (|error| < 1.5e-7).
  const s = Math.sign(x), a = Math.abs(x), t = 1 / (1 + 0.3275911 * a);
  const y = 1 - ((((1.061405429 * t - 1.453152027) * t + 1.421413741) * t - 0.284496736) * t + 0.254829592) * t * Math.exp(-a * a);
  return s * y;
}

/** The ring finger's centre line: MCP landmark at y = 260, PIP at y = 160 (tip up), x = 200. */
const MCP: Vec2 = { x: 200, y: 260 };
const PIP: Vec2 = { x: 200, y: 160 };
const BREADTH = 30;
const PITCH = 36;

interface Scene {
  /** The palm's edge (y, px) left and right of the ring finger: skin below it. */
  webLeftY: number;
  webRightY: number | null;
  fg?: number;
  bg?: number;
  blur?: number;
  noise?: number;
  seed?: number;
}

/** Skin (fingers from y = 80 down, the palm below its edge) against the background (the erf edges stand in for area sampling). */
function draw(s: Scene): GrayImage {
  const width = 320, height = 340;
  const fg = s.fg ?? 185, bg = s.bg ?? 95, blur = s.blur ?? 1;
  const { gauss } = rng(s.seed ?? 3);
  const data = new Uint8Array(width * height);
  const inside = (x: number, y: number): number => {
    let v = 0;
    // Fingers: vertical bands from y = 80 down (the ring finger and a neighbour on each side).
    for (const cx of [MCP.x - PITCH, MCP.x, MCP.x + PITCH]) {
      if (y < 80) continue;
      v = Math.max(v, 0.5 * (1 + erf((BREADTH / 2 - Math.abs(x - cx)) / (blur * Math.SQRT2))));
    }
    // The palm: below the web line of that side (a side without a web: no palm there, background down to the bottom).
    const edge = x < MCP.x ? s.webLeftY : s.webRightY;
    if (edge !== null) v = Math.max(v, 0.5 * (1 + erf((y - edge) / (blur * Math.SQRT2))));
    return v;
  };
  for (let j = 0; j < height; j++) for (let i = 0; i < width; i++) {
    data[j * width + i] = Math.max(0, Math.min(255, Math.round(bg + (fg - bg) * inside(i, j) + (s.noise ?? 2) * gauss())));
  }
  return { width, height, data };
}

const options = { expectedHalfPx: BREADTH / 2, neighbours: [[{ x: MCP.x - PITCH, y: MCP.y }, { x: PIP.x - PITCH, y: PIP.y }], [{ x: MCP.x + PITCH, y: MCP.y }, { x: PIP.x + PITCH, y: PIP.y }]] as [Vec2, Vec2][] };
/** The fraction of MCP-PIP at image height y. */
const tAt = (y: number) => (MCP.y - y) / (MCP.y - PIP.y);

describe('findWebs', () => {
  it('finds each side\'s web where the gap between the fingers ends, within 2 px, and takes the more distal', () => {
    for (const seed of [1, 2]) {
      const webs = findWebs(draw({ webLeftY: 232, webRightY: 214, seed }), MCP, PIP, options)!;
      expect(webs).not.toBeNull();
      // The left side is x < 200 (the section's -across side points to -x for a finger pointing up: across is (-u.y, u.x) = (1, 0)).
      const [near, far] = [webs.left!, webs.right!].sort((a, b) => a - b);
      expect(Math.abs(near - tAt(232)) * 100).toBeLessThan(2);
      expect(Math.abs(far - tAt(214)) * 100).toBeLessThan(2);
      expect(webs.t).toBe(far);
      expect(webs.lengthPx).toBeCloseTo(100, 9);
    }
  });

  it('follows a side with no web down the walk (background beside the finger all the way) and uses the other', () => {
    const webs = findWebs(draw({ webLeftY: 225, webRightY: null }), MCP, PIP, options)!;
    expect([webs.left, webs.right].filter((t) => t === null)).toHaveLength(1);
    expect(Math.abs(webs.t - tAt(225)) * 100).toBeLessThan(2);
  });

  it('takes the clear side when the other side\'s edge is only a faint line (a touching finger)', () => {
    // Left: a neighbour of nearly the finger's own grey (a 4-level step, under CLEAR_EDGE) with its web high up;
    // right: a clear silhouette with its web lower down. The band goes by the clear side.
    const img = draw({ webLeftY: 232, webRightY: 214 });
    const faint = draw({ webLeftY: 150, webRightY: 214, fg: 185, bg: 181, noise: 0.5 });
    // Left half from the faint image (its palm edge at y 150), right half from the clear one.
    for (let j = 0; j < img.height; j++) for (let i = 0; i < MCP.x; i++) img.data[j * img.width + i] = faint.data[j * img.width + i]!;
    const webs = findWebs(img, MCP, PIP, options);
    expect(webs).not.toBeNull();
    expect(Math.abs(webs!.t - tAt(214)) * 100).toBeLessThan(2);
  });

  it('gives null for a finger off the image or without edges', () => {
    expect(findWebs(draw({ webLeftY: 232, webRightY: 214 }), { x: 200, y: 900 }, { x: 200, y: 800 }, options)).toBeNull();
    const flat: GrayImage = { width: 320, height: 340, data: new Uint8Array(320 * 340).fill(128) };
    expect(findWebs(flat, MCP, PIP, options)).toBeNull();
  });
});

describe('the ring item with fit.anchor', () => {
  // A flat hand facing the camera 400 mm away (fx 900: 2.25 px per mm), its landmarks on the drawn fingers:
  // middle, ring and little at x 164, 200, 236 (MCP y 260, PIP 160, DIP 120, tip 90), index and thumb
  // off to the left, the wrist below. The joints back-project the landmarks at 400 mm.
  const K = { fx: 900, fy: 900, cx: 160, cy: 170, width: 320, height: 340 };
  const finger = (x: number): Vec2[] => [260, 160, 120, 90].map((y) => ({ x, y }));
  const landmarks: Vec2[] = [{ x: 190, y: 335 }, ...[300, 280, 262, 246].map((y, i) => ({ x: 110 - 6 * i, y })), ...finger(128), ...finger(164), ...finger(200), ...finger(236)];
  const joints = landmarks.map((p) => ({ x: ((p.x - K.cx) * 400) / K.fx, y: ((p.y - K.cy) * 400) / K.fy, z: 400 }));
  const image = draw({ webLeftY: 232, webRightY: 230 });
  const hand = {
    id: 1, handedness: 'Right' as const, score: 0.95, landmarks, worldLandmarks: joints,
    pose: { rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1], translation: { x: 0, y: 0, z: 400 } },
    joints, scale: { source: 'card' as const, factor: 1, expectedError: 0.015 }, image,
  };
  const frame = (time: number) => ({
    time, intrinsics: K, intrinsicsSource: 'explicit', scale: { source: 'iris', expectedError: 0.043 }, imageSize: { width: K.width, height: K.height },
    face: null, hands: [hand], segmentation: null, body: null,
  }) as unknown as FrameState;
  const host = { signal: new AbortController().signal, resolveAsset: (u: string) => u, loadGltf: async () => { throw new Error('no glTF'); }, occluders: { head: { enabled: false }, hands: { enabled: false }, add() {}, remove() {} }, physics: async () => { throw new Error('no physics'); }, fixedStep: 1 / 60 } as unknown as ItemHost;
  const instanceFor = async (fit: object) => {
    const plugin = (await import('../../src/items/ring/index.js')).default;
    const inst = (await plugin.create(plugin.validate({ type: 'ring', id: 'r', sizes: [{ id: '7', size: 7 }], fit }), host)) as unknown as { setSize(id: string): Promise<void>; update(f: FrameState): { matrix: unknown }; ringPosition: { position: number; anchor: string } };
    await inst.setSize('7');
    return inst;
  };

  it('puts the band half its width (3 mm) distal of the more distal web, and the landmarks\' position with anchor landmarks', async () => {
    const byWebs = await instanceFor({});
    expect(byWebs.update(frame(0)).matrix).not.toBeNull();
    // The webs at y 232 and 230 (0.28 and 0.30 of MCP-PIP), the band's centre 1.5 mm = 3.4 px beyond the latter.
    expect(byWebs.ringPosition.anchor).toBe('webs');
    expect(Math.abs(byWebs.ringPosition.position - (tAt(230) + (1.5 * 2.25) / 100)) * 100).toBeLessThan(2);
    const byLandmarks = await instanceFor({ anchor: 'landmarks', position: 0.45 });
    byLandmarks.update(frame(0));
    expect(byLandmarks.ringPosition).toEqual({ position: 0.45, anchor: 'landmarks', webs: null });
  });
});
