/**
 * The session under a fake clock and a fake tracker: what mounted items see frame by frame. Real face
 * landmarks (test/fixtures/face-landmarks-sequence.json, recorded MediaPipe output of a 640x480 clip)
 * stand in for the worker; the clock is advanced by hand, so every step is reproducible.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Group, Matrix4, Mesh, BoxGeometry } from 'three';
import { Session, type FrameSource, type SessionHooks } from '../../src/session/session.js';
import type { FrameClock } from '../../src/session/clock.js';
import type { Tracker } from '../../src/session/tracker-host.js';
import type { TrackerTasks } from '../../src/tracking/tracker-client.js';
import type { TrackerResult } from '../../src/tracking/protocol.js';
import { registerItemType } from '../../src/items/registry.js';
import type { FrameState, ItemHost, ItemPlugin, ProductBase, TrackerNeeds } from '../../src/plugin.js';
import { TryOnError } from '../../src/core/errors.js';
import { priorIntrinsics } from '../../src/math/camera.js';
import { FIXED_STEP_SECONDS } from '../../src/session/item-host.js';
import { TaskClock } from '../../src/tracking/worker/task-clock.js';

const sequence = JSON.parse(readFileSync(join(process.cwd(), 'test/fixtures/face-landmarks-sequence.json'), 'utf8')) as {
  width: number; height: number; frames: { t_ms: number; landmarks: number[][] }[];
};

class FakeClock implements FrameClock {
  time = 0;
  private next = 1;
  private callbacks = new Map<number, () => void>();
  now(): number { return this.time; }
  request(cb: () => void): number { const h = this.next++; this.callbacks.set(h, cb); return h; }
  cancel(h: number): void { this.callbacks.delete(h); }
  /** One display frame of `ms`. */
  frame(ms: number): void {
    this.time += ms;
    const due = [...this.callbacks.values()];
    this.callbacks.clear();
    for (const cb of due) cb();
  }
}

const flush = () => new Promise<void>((r) => setImmediate(r));

/** Hand landmarks of a plausible open right hand (px) and world landmarks (m), for hand-only items. */
function fakeHand(cx: number, cy: number): { landmarks: Float32Array; worldLandmarks: Float32Array } {
  // A flat hand model: wrist at the origin, fingers up (-y), 9 cm long, in metres.
  const world: number[][] = [[0, 0, 0]];
  const fingers = [-0.035, -0.015, 0.0, 0.017, 0.033];
  fingers.forEach((x, f) => {
    for (let j = 1; j <= 4; j++) world.push([x * (1 + j * 0.1), -(f === 0 ? 0.02 : 0.045) - j * 0.012, 0]);
  });
  const landmarks = new Float32Array(63);
  const w = new Float32Array(63);
  world.forEach((p, i) => {
    w.set([p[0]!, p[1]!, p[2]!], i * 3);
    // Seen from 400 mm through a 600 px focal length.
    landmarks.set([cx + (p[0]! * 600) / 0.4, cy + (p[1]! * 600) / 0.4, 0], i * 3);
  });
  return { landmarks, worldLandmarks: w };
}

class FakeTracker implements Tracker {
  configured: TrackerTasks[] = [];
  tracked = 0;
  hands = 0;
  /** What each frame asked of the tracker. */
  asked: { handImages?: boolean; handCrops?: boolean; earLobes?: boolean; still?: boolean }[] = [];
  /** A model URL whose load fails (asset-load-failed naming it), as a missing file would. */
  failing: string | null = null;
  private frame = 0;
  /** The worker's clock for MediaPipe (and the pose filters and fit events): a still's frames 500 ms apart. */
  private readonly clock = new TaskClock();
  async start(): Promise<void> {}
  async configure(tasks: TrackerTasks): Promise<void> {
    const urls = [tasks.face?.modelUrl, tasks.hands?.modelUrl, tasks.segmentation?.modelUrl, tasks.pose?.modelUrl];
    if (this.failing && urls.includes(this.failing)) throw new TryOnError('asset-load-failed', `HTTP 404 for ${this.failing}`, { url: this.failing });
    this.configured.push(tasks);
  }
  async track(_bitmap: ImageBitmap, timestamp: number, what: { face: boolean; hands: boolean; handImages?: boolean; handCrops?: boolean; earLobes?: boolean; still?: boolean }): Promise<TrackerResult> {
    this.tracked++;
    this.asked.push({ handImages: what.handImages, handCrops: what.handCrops, earLobes: what.earLobes, still: what.still });
    const f = sequence.frames[this.frame++ % sequence.frames.length]!;
    const faces = what.face
      ? [{ landmarks: Float32Array.from(f.landmarks.flatMap((p) => [p[0]!, p[1]!, p[2] ?? 0])) }]
      : [];
    const hands = what.hands
      ? Array.from({ length: this.hands }, (_, i) => ({ ...fakeHand(150 + i * 300, 380), handedness: i ? 'Left' as const : 'Right' as const, score: 0.95 }))
      : [];
    const taskTimestamp = this.clock.next({ timestamp, still: what.still });
    return { type: 'result', id: this.tracked, timestamp, taskTimestamp, width: sequence.width, height: sequence.height, faces, hands, poses: [], taskMs: {}, meanLuma: null, lightNormalized: false, inferenceMs: 1 };
  }
  dispose(): void {}
}

interface ProbeProduct extends ProductBase { needs: TrackerNeeds }

/** A test plugin that records what it sees. */
function probePlugin(type: string, log: { frames: FrameState[]; steps: number[]; hosts: ItemHost[]; disposed: number }): ItemPlugin<ProbeProduct> {
  return {
    type,
    validate(spec) {
      const s = spec as { id?: unknown; needs?: TrackerNeeds; sizes?: { id: string }[] };
      if (typeof s.id !== 'string') throw Object.assign(new Error('id'), { code: 'invalid-spec' });
      return { type, id: s.id, sizes: s.sizes ?? [{ id: 'one' }, { id: 'two' }], needs: s.needs ?? { face: true } };
    },
    needs: (p) => p.needs,
    sizes: (p) => p.sizes.map((s) => ({ id: s.id, label: s.id })),
    async create(product, host) {
      log.hosts.push(host);
      const group = new Group();
      group.matrixAutoUpdate = false;
      const part = new Mesh(new BoxGeometry(1, 1, 1));
      part.name = 'far-part';
      group.add(part);
      let size = 'one';
      return {
        group,
        async setSize(id) { size = id; },
        update(frame) {
          log.frames.push(frame);
          const visible = product.needs.face ? frame.face !== null : frame.hands.length > 0;
          return {
            matrix: visible ? new Matrix4().makeTranslation(0, 0, -500) : null,
            parts: { 'far-part': frame.time % 2 ? null : new Matrix4() },
            fit: { measures: { width: size === 'one' ? 10 + (log.frames.length % 3) : 20 }, recommendedSize: 'one' },
          };
        },
        step(dt) { log.steps.push(dt); },
        dispose() { log.disposed++; },
      };
    },
  };
}

const renders = { count: 0 };
function makeSession(clock: FakeClock, tracker: FakeTracker, events: { tracking: string[]; fits: { productId: string; measures: Record<string, number> }[]; errors: unknown[] }, extraHooks: Partial<SessionHooks> = {}) {
  const scene = { root: new Group(), occluders: new Group(), render: () => { renders.count++; }, useEnvironment: async () => {} };
  const hooks: SessionHooks = {
    onTracking: (s) => events.tracking.push(s),
    onFit: (d) => events.fits.push({ productId: d.productId, measures: { ...d.measures } }),
    onError: (e) => events.errors.push(e),
    intrinsicsFor: (w, h) => ({ intrinsics: priorIntrinsics(w, h), source: 'prior' }),
    scale: () => ({ irisDiameterMm: 11.7, info: { source: 'iris', expectedError: 0.045 } }),
    createPhysicsWorld: () => Promise.reject(Object.assign(new Error('no engine in Node'), { code: 'asset-load-failed' })),
    ...extraHooks,
  };
  const session = new Session(scene, () => ({ workerUrl: 'w.js', wasmBase: '/wasm', faceModelUrl: 'face.task', handModelUrl: 'hand.task', segmentationModelUrl: 'selfie.tflite' }), hooks, {
    clock, trackerFactory: () => tracker,
  });
  const source: FrameSource = { kind: 'video', size: () => ({ width: 640, height: 480 }), grab: () => Promise.resolve({} as ImageBitmap) };
  return { session, scene, source };
}

const log = () => ({ frames: [] as FrameState[], steps: [] as number[], hosts: [] as ItemHost[], disposed: 0 });
const events = () => ({ tracking: [] as string[], fits: [] as { productId: string; measures: Record<string, number> }[], errors: [] as unknown[] });

async function run(clock: FakeClock, frames: number, ms: number): Promise<void> {
  for (let i = 0; i < frames; i++) {
    clock.frame(ms);
    await flush();
  }
}

describe('Session under a fake clock', () => {
  const faceLog = log();
  const handLog = log();
  beforeAll(() => {
    registerItemType('probe-face', probePlugin('probe-face', faceLog));
    registerItemType('probe-hand', probePlugin('probe-hand', handLog));
    // A probe without step(): nothing moves between tracked frames (glasses, hats, rings, watches).
    const still = probePlugin('probe-still', log());
    registerItemType('probe-still', { ...still, async create(product, host) { const i = await still.create(product, host); delete (i as { step?: unknown }).step; return i; } });
  });
  beforeEach(() => {
    for (const l of [faceLog, handLog]) { l.frames.length = 0; l.steps.length = 0; l.hosts.length = 0; l.disposed = 0; }
  });

  it('feeds each tracker result to the item once, confirms a face after three frames, and emits tracking changes', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    const { session, source } = makeSession(clock, tracker, ev);
    await session.mount({ type: 'probe-face', id: 'a' }, (p) => p);
    // A face item has one hand tracked for hand occlusion, unless the page turns it off.
    expect(tracker.configured.at(-1)).toEqual({ face: { modelUrl: 'face.task' }, hands: { modelUrl: 'hand.task', numHands: 1 }, segmentation: null, pose: null });
    session.setHandOcclusion(false);
    await flush();
    expect(tracker.configured.at(-1)).toEqual({ face: { modelUrl: 'face.task' }, hands: null, segmentation: null, pose: null });
    session.setSource(source);
    await run(clock, 10, 1000 / 60);
    expect(tracker.tracked).toBe(10);
    // A video's frames keep their own times (not the worker's still clock).
    expect(tracker.asked.every((a) => a.still === false)).toBe(true);
    expect(faceLog.frames.length).toBe(10);
    // Frames 1-2 are unconfirmed (no face shown), from frame 3 on the face is there.
    expect(faceLog.frames.slice(0, 2).every((f) => f.face === null)).toBe(true);
    expect(faceLog.frames.slice(2).every((f) => f.face !== null)).toBe(true);
    expect(ev.tracking).toEqual(['searching', 'tracking']);
    // Times come from the injected clock.
    expect(faceLog.frames[0]!.time).toBeCloseTo(1000 / 60, 6);
    // The frame state carries the new fields.
    const f = faceLog.frames.at(-1)!;
    expect(f.segmentation).toBeNull();
    expect(f.body).toBeNull();
    expect(f.hands).toEqual([]);
    session.dispose();
    expect(faceLog.disposed).toBe(1);
  });

  it('steps items at a fixed rate on the display clock: 30 and 60 Hz give the same steps', async () => {
    const counts: number[] = [];
    for (const hz of [30, 60]) {
      const clock = new FakeClock();
      const { session, source } = makeSession(clock, new FakeTracker(), events());
      await session.mount({ type: 'probe-face', id: 'a' }, (p) => p);
      session.setSource(source);
      faceLog.steps.length = 0;
      await run(clock, hz * 2, 1000 / hz);
      counts.push(faceLog.steps.length);
      expect(new Set(faceLog.steps)).toEqual(new Set([FIXED_STEP_SECONDS]));
      session.dispose();
    }
    // 2 s at 60 steps per second, whatever the display rate (the first frame has no elapsed time).
    expect(Math.abs(counts[0]! - counts[1]!)).toBeLessThanOrEqual(2);
    expect(counts[1]!).toBeGreaterThanOrEqual(117);
    expect(counts[1]!).toBeLessThanOrEqual(120);
  });

  it('a stall of 1 s steps at most 5 times instead of spiralling', async () => {
    const clock = new FakeClock();
    const { session, source } = makeSession(clock, new FakeTracker(), events());
    await session.mount({ type: 'probe-face', id: 'a' }, (p) => p);
    session.setSource(source);
    await run(clock, 2, 16);
    faceLog.steps.length = 0;
    await run(clock, 1, 1000);
    expect(faceLog.steps.length).toBe(5);
    session.dispose();
  });

  it('mounts several items with the union of their needs, tracks hands for a hand item and drops tasks on unmount', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    tracker.hands = 2;
    const ev = events();
    const { session, source } = makeSession(clock, tracker, ev);
    await session.mount({ type: 'probe-face', id: 'glasses-1' }, (p) => p);
    await session.mount({ type: 'probe-hand', id: 'ring-1', needs: { hands: 2, segmentation: true } }, (p) => p, { add: true });
    expect(session.mounted.map((m) => m.product.id)).toEqual(['glasses-1', 'ring-1']);
    expect(tracker.configured.at(-1)).toEqual({
      face: { modelUrl: 'face.task' }, hands: { modelUrl: 'hand.task', numHands: 2 }, segmentation: { modelUrl: 'selfie.tflite' }, pose: null,
    });
    session.setSource(source);
    await run(clock, 6, 1000 / 60);
    // Both items see the same frames, with two hands that keep their ids.
    expect(handLog.frames.length).toBe(6);
    expect(faceLog.frames.length).toBe(6);
    const ids = handLog.frames.map((f) => f.hands.map((h) => h.id).join(','));
    expect(new Set(ids.slice(1)).size).toBe(1);
    expect(handLog.frames.at(-1)!.hands.map((h) => h.handedness).sort()).toEqual(['Left', 'Right']);
    expect(handLog.frames.at(-1)!.hands.every((h) => h.pose !== null && h.joints?.length === 21)).toBe(true);
    // Sizes are per item; setSize addresses one by id.
    await session.setSize('two', 'ring-1');
    expect(session.item('ring-1')!.sizeId).toBe('two');
    expect(session.item('glasses-1')!.sizeId).toBe('one');
    await run(clock, 3, 1000 / 60);
    const ringFit = ev.fits.filter((f) => f.productId === 'ring-1').at(-1)!;
    expect(ringFit.measures.width).toBe(20);
    // Named parts: hidden or placed per frame.
    const part = session.item('glasses-1')!.instance.group.getObjectByName('far-part')!;
    expect(typeof part.visible).toBe('boolean');
    // Unmounting the hand item drops hands and segmentation from the worker.
    session.unmount('ring-1');
    await session.ensureTrackers();
    expect(tracker.configured.at(-1)).toEqual({ face: { modelUrl: 'face.task' }, hands: { modelUrl: 'hand.task', numHands: 1 }, segmentation: null, pose: null });
    expect(handLog.disposed).toBe(1);
    session.dispose();
  });

  it('an optional tracker whose model fails to load is left out with a warning; a required one fails the mount', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    tracker.failing = 'selfie.tflite';
    const ev = events();
    const unavailable: string[] = [];
    const { session } = makeSession(clock, tracker, ev, { onTrackerUnavailable: (kind, e) => unavailable.push(`${kind} ${e.url}`) });
    // The segmentation is required: the mount fails and nothing is mounted.
    const error = await session.mount({ type: 'probe-hand', id: 'needs-mask', needs: { hands: 1, segmentation: true } }, (p) => p).catch((e: unknown) => e);
    expect((error as TryOnError).code).toBe('asset-load-failed');
    expect(session.mounted.length).toBe(0);
    // Optional (a watch): mounted without it, told once; later reconfigurations do not ask for it again.
    await session.mount({ type: 'probe-hand', id: 'watch-1', needs: { hands: 1, segmentation: true, optional: ['segmentation'] } }, (p) => p);
    expect(session.mounted.map((m) => m.product.id)).toEqual(['watch-1']);
    expect(unavailable).toEqual(['segmentation selfie.tflite']);
    expect(tracker.configured.at(-1)).toEqual({ face: null, hands: { modelUrl: 'hand.task', numHands: 1 }, segmentation: null, pose: null });
    await session.ensureTrackers(['segmentation']);
    expect(tracker.configured.at(-1)!.segmentation).toBeNull();
    expect(unavailable.length).toBe(1);
    session.dispose();
  });

  it('hand images are asked of the tracker only while a mounted item needs them, and only with hands', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    const { session, source } = makeSession(clock, tracker, ev);
    session.setSource(source);
    await session.mount({ type: 'probe-hand', id: 'plain', needs: { hands: 1 } }, (p) => p);
    await run(clock, 4, 1000 / 60);
    expect(tracker.asked.length).toBeGreaterThan(0);
    expect(tracker.asked.every((a) => a.handImages === false && a.handCrops === false)).toBe(true);
    await session.mount({ type: 'probe-hand', id: 'ring', needs: { hands: 1, handImages: true } }, (p) => p, { add: true });
    const from = tracker.asked.length;
    await run(clock, 4, 1000 / 60);
    expect(tracker.asked.length).toBeGreaterThan(from);
    expect(tracker.asked.slice(from).every((a) => a.handImages === true && a.handCrops === false)).toBe(true);
    session.unmount('ring');
    const after = tracker.asked.length;
    await run(clock, 4, 1000 / 60);
    expect(tracker.asked.slice(after).every((a) => a.handImages === false)).toBe(true);
    session.dispose();
  });

  it('ear lobes are asked of the tracker only while a mounted item needs them, and only with the face', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    const { session, source } = makeSession(clock, tracker, ev);
    session.setSource(source);
    await session.mount({ type: 'probe-face', id: 'plain', needs: { face: true } }, (p) => p);
    await run(clock, 4, 1000 / 60);
    expect(tracker.asked.length).toBeGreaterThan(0);
    expect(tracker.asked.every((a) => a.earLobes === false)).toBe(true);
    await session.mount({ type: 'probe-face', id: 'earrings', needs: { face: true, earLobes: true } }, (p) => p, { add: true });
    const from = tracker.asked.length;
    await run(clock, 4, 1000 / 60);
    expect(tracker.asked.length).toBeGreaterThan(from);
    expect(tracker.asked.slice(from).every((a) => a.earLobes === true)).toBe(true);
    session.unmount('earrings');
    const after = tracker.asked.length;
    await run(clock, 4, 1000 / 60);
    expect(tracker.asked.slice(after).every((a) => a.earLobes === false)).toBe(true);
    session.dispose();
  });

  it('a frame in flight when the source changes is dropped: the new source starts from its own frames', async () => {
    const clock = new FakeClock();
    /** A tracker that answers each frame only when told to. */
    class HeldTracker extends FakeTracker {
      held: (() => void)[] = [];
      override track(bitmap: ImageBitmap, timestamp: number, what: { face: boolean; hands: boolean }): Promise<TrackerResult> {
        return new Promise((resolve) => { this.held.push(() => { void super.track(bitmap, timestamp, what).then(resolve); }); });
      }
    }
    const tracker = new HeldTracker();
    const ev = events();
    const { session, source: first } = makeSession(clock, tracker, ev);
    await session.mount({ type: 'probe-face', id: 'a' }, (p) => p);
    session.setHandOcclusion(false);
    await flush();
    session.setSource(first);
    await run(clock, 2, 1000 / 60);
    expect(tracker.held.length).toBe(1);
    // The page shows another photo while the first source's frame is being tracked.
    const second: FrameSource = { kind: 'image', size: () => ({ width: 640, height: 480 }), grab: () => Promise.resolve({} as ImageBitmap) };
    session.setSource(second);
    tracker.held.shift()!();
    await run(clock, 2, 1000 / 60);
    expect(faceLog.frames.length).toBe(0);
    expect(session.lastFrame).toBeNull();
    // The next frame is the second source's, and it is used.
    expect(tracker.held.length).toBe(1);
    tracker.held.shift()!();
    await run(clock, 2, 1000 / 60);
    expect(faceLog.frames.length).toBe(1);
    session.dispose();
  });

  it('reports the fit of each of a still photo\'s frames, so the last report is the final frame\'s; a video\'s at most 4 times a second', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    /** Which tracked frame each fit event came after. */
    const reportedAt: number[] = [];
    const { session, source: video } = makeSession(clock, tracker, ev, {
      onFit: (d) => { ev.fits.push({ productId: d.productId, measures: { ...d.measures } }); reportedAt.push(tracker.tracked); },
    });
    await session.mount({ type: 'probe-face', id: 'f' }, (p) => p);
    session.setHandOcclusion(false);
    let frames = 15;
    const photo: FrameSource = { kind: 'image', size: () => ({ width: 640, height: 480 }), grab: () => (frames-- > 0 ? Promise.resolve({} as ImageBitmap) : null) };
    session.setSource(photo);
    // The still's frames are tracked one per display frame, 16 ms apart on the wall clock.
    await run(clock, 30, 1000 / 60);
    expect(tracker.tracked).toBe(15);
    // Every frame reports (500 ms apart on the task clock), the last one included: on the wall clock the
    // 15 frames span 240 ms and only the first reported.
    expect(reportedAt).toEqual(Array.from({ length: 15 }, (_, i) => i + 1));
    // A video: 60 frames a second, fit events at most every 250 ms.
    const before = ev.fits.length;
    session.setSource(video);
    await run(clock, 60, 1000 / 60);
    expect(ev.fits.length - before).toBeGreaterThanOrEqual(3);
    expect(ev.fits.length - before).toBeLessThanOrEqual(5);
  });

  it('restarts a face item\'s fit medians when the face scale in force moves: a median across two rulers reads neither', async () => {
    // A probe whose one measure is a length through the face scale (100 mm of the canonical model).
    registerItemType('probe-ruler', {
      type: 'probe-ruler',
      validate: (spec) => ({ type: 'probe-ruler', id: (spec as { id: string }).id, sizes: [{ id: 'one' }] }),
      needs: () => ({ face: true }),
      sizes: () => [{ id: 'one', label: 'one' }],
      async create() {
        const group = new Group();
        return {
          group,
          async setSize() {},
          update: (frame) => ({ matrix: frame.face ? new Matrix4() : null, ...(frame.face ? { fit: { measures: { length: 100 * frame.face.modelScale } } } : {}) }),
          dispose() {},
        };
      },
    });
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    let iris = 11.7;
    const scales: number[] = [];
    const { session, source } = makeSession(clock, tracker, ev, {
      scale: () => ({ irisDiameterMm: iris, info: { source: 'iris', expectedError: 0.045 } }),
      onFrame: (frame) => { if (frame.face) scales.push(frame.face.modelScale); },
    });
    await session.mount({ type: 'probe-ruler', id: 'r' }, (p) => p);
    session.setHandOcclusion(false);
    session.setSource(source);
    await run(clock, 20, 1000 / 60);
    // The shopper's iris is measured larger (a card, say): the face scale's running median (45 frames)
    // moves to 12.6 / 11.7 of what it was once the new frames outnumber the old.
    iris = 12.6;
    await run(clock, 25, 1000 / 30);
    // The host's latest report (fit events are spaced 250 ms apart and may predate the last frame).
    const last = session.item('r')!.fit!.measures.length!;
    // The report follows the new ruler (a median over the frames since), not the 15-frame median of the old one.
    expect(last / (100 * scales.at(-1)!)).toBeCloseTo(1, 2);
    expect(last / (100 * scales[15]!)).toBeGreaterThan(1.03);
  });

  it('a still photo is drawn when its scene changes and twice a second, not every display frame; a video every frame', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    const { session, source: video } = makeSession(clock, tracker, ev);
    await session.mount({ type: 'probe-still', id: 's' }, (p) => p);
    let frames = 3;
    const photo: FrameSource = { kind: 'image', size: () => ({ width: 640, height: 480 }), grab: () => (frames-- > 0 ? Promise.resolve({} as ImageBitmap) : null) };
    session.setSource(photo);
    await run(clock, 20, 1000 / 60);
    expect(tracker.tracked).toBe(3);
    // A photo's frames go to the worker's fixed still clock (the same photo gives the same landmarks).
    expect(tracker.asked.map((a) => a.still)).toEqual([true, true, true]);
    // One second with nothing changing: drawn by the 500 ms heartbeat only (2, give or take a frame), not 60 times.
    let before = renders.count;
    await run(clock, 60, 1000 / 60);
    expect(renders.count - before).toBeGreaterThanOrEqual(1);
    expect(renders.count - before).toBeLessThanOrEqual(3);
    // A change is drawn on the next display frame: a page's requestRender, a size change, an unmount.
    for (const change of [() => session.requestRender(), () => session.setSize('two', 's'), () => session.unmount('s')]) {
      await run(clock, 10, 1000 / 60);
      before = renders.count;
      await change();
      await run(clock, 1, 1000 / 60);
      expect(renders.count).toBe(before + 1);
    }
    // A video (or the camera) is drawn every display frame.
    session.setSource(video);
    before = renders.count;
    await run(clock, 30, 1000 / 60);
    expect(renders.count - before).toBe(30);
    session.dispose();
  });

  it('withSize draws a borrowed size for a snapshot only: the selected size, the fit medians and a setSize issued meanwhile are kept', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    const { session, source } = makeSession(clock, tracker, ev);
    await session.mount({ type: 'probe-face', id: 'g' }, (p) => p);
    session.setSource(source);
    await run(clock, 8, 1000 / 60);
    const fitsBefore = ev.fits.length;
    const item = session.item('g')!;
    const sizes: string[] = [];
    const original = item.instance.setSize.bind(item.instance);
    item.instance.setSize = async (id: string) => { sizes.push(id); await original(id); };
    const rendersBefore = renders.count;
    // A borrow, and a size change asked for while it runs: the change waits its turn and stays.
    const seen = session.withSize('two', 'g', () => `${item.sizeId} drawn while the instance has ${sizes.at(-1)}`);
    const change = session.setSize('two', 'g');
    expect(await seen).toBe('one drawn while the instance has two');
    expect(renders.count).toBeGreaterThan(rendersBefore);
    // Reports until the borrow ended are the selected size's (the probe measures 10-12 in 'one', 20 in 'two').
    expect(ev.fits.slice(fitsBefore).map((f) => f.measures.width).filter((w) => w === 20)).toEqual([]);
    await change;
    expect(sizes).toEqual(['two', 'one', 'two']);
    expect(session.item('g')!.sizeId).toBe('two');
    await expect(session.withSize('nine', 'g', () => 0)).rejects.toMatchObject({ code: 'unknown-size' });
    await expect(session.withSize('one', 'nobody', () => 0)).rejects.toMatchObject({ code: 'not-mounted' });
    session.dispose();
  });

  it('a hand-only item follows the hands for the tracking state', async () => {
    const clock = new FakeClock();
    const tracker = new FakeTracker();
    const ev = events();
    const { session, source } = makeSession(clock, tracker, ev);
    await session.mount({ type: 'probe-hand', id: 'watch', needs: { hands: 1 } }, (p) => p);
    session.setSource(source);
    await run(clock, 2, 1000 / 60);
    expect(session.tracking).toBe('searching');
    tracker.hands = 1;
    await run(clock, 2, 1000 / 60);
    expect(session.tracking).toBe('tracking');
    tracker.hands = 0;
    await run(clock, 2, 1000 / 60);
    expect(ev.tracking).toEqual(['searching', 'tracking', 'lost']);
    session.dispose();
  });

  it('reports fit measures as medians and keeps the previous item when a mount fails', async () => {
    const clock = new FakeClock();
    const ev = events();
    const { session, source } = makeSession(clock, new FakeTracker(), ev);
    await session.mount({ type: 'probe-face', id: 'a' }, (p) => p);
    session.setSource(source);
    await run(clock, 40, 1000 / 60);
    // The raw measure cycles 10, 11, 12: its median is 11.
    expect(session.item('a')!.fit!.measures.width).toBe(11);
    await expect(session.mount({ type: 'probe-face' }, (p) => p)).rejects.toBeTruthy();
    await expect(session.mount({ type: 'no-such-type', id: 'x' }, (p) => p)).rejects.toMatchObject({ code: 'invalid-spec' });
    expect(session.mounted.map((m) => m.product.id)).toEqual(['a']);
    // The host gives each item occluder access and a fixed step.
    const host = faceLog.hosts.at(-1)!;
    expect(host.fixedStep).toBeCloseTo(1 / 60, 9);
    expect(host.occluders.head.enabled).toBe(true);
    host.occluders.head.enabled = false;
    expect(session.item('a')!.occlusion.head).toBe(false);
    await expect(host.physics()).rejects.toMatchObject({ code: 'asset-load-failed' });
    session.dispose();
  });
});
