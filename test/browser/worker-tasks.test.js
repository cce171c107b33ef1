// The tracking worker's tasks (src/tracking/worker/: face, hands, segmentation, pose) and `configure`, on
// the real worker (dist/tracking-worker.js, build with `npx rollup -c`), real MediaPipe and real photos.
// One worker for the whole file, started with the face only and reconfigured test by test, as a session
// does when items come and go. It is the counting wrapper (helpers/counting-tracking-worker.js), which
// reports every fetch and importScripts, so the tests can tell that nothing is downloaded twice.
import { assert, assertEqual } from './helpers/assert.js';
import { loadImageBitmap } from './helpers/images.js';
import { TrackerClient } from '/src/tracking/tracker-client.ts';

const abs = (path) => new URL(path, location.href).href;
const WASM_BASE = '/assets/mediapipe/wasm';
const MODELS = {
  face: abs('/assets/models/face_landmarker.task'),
  hand: abs('/assets/models/hand_landmarker.task'),
  segmentation: abs('/assets/models/selfie_segmentation.tflite'),
  pose: abs('/assets/models/pose_landmarker_lite.task'),
};
const PORTRAIT = '/assets/media/faces/business-person.png';
const TWO_HANDS = '/assets/media/hands/hands_dorsal_spread.jpg';
const WRIST_AND_FACE = '/assets/media/hands/hands_wristband_face_glasses_videoframe.jpg';

const FACE = { modelUrl: MODELS.face };
const SEGMENTATION = { modelUrl: MODELS.segmentation };
const POSE = { modelUrl: MODELS.pose };
const hands = (numHands) => ({ modelUrl: MODELS.hand, numHands });

describe('tracking worker tasks and configure', function () {
  this.timeout(180000);
  const channelName = `tryon-requests-${Math.random().toString(36).slice(2)}`;
  const requests = [];
  let channel;
  let client;
  let t = 0;
  const track = async (url, what) => client.track(await loadImageBitmap(url), (t += 33), { face: false, hands: false, ...what });
  /**
   * A photo as a few frames of a still video, the last result: in VIDEO mode a landmarker first follows
   * what it tracked on the previous frame (another photo), and detects afresh on the frame after it loses it.
   */
  /**
   * The still tracked `frames` times, or, with `until`, until a result satisfies it (at most 15 frames: a
   * pose task just created may take several frames of a still to find the body).
   */
  const trackStill = async (url, what, frames = 3, until = null) => {
    let r = null;
    for (let k = 0; k < (until ? 15 : frames); k++) {
      r = await track(url, what);
      if (until && k + 1 >= frames && until(r)) break;
    }
    return r;
  };
  const allFound = (r) => r.faces.length === 1 && r.poses.length === 1 && r.hands.length >= 1;
  const poseAndHands = (r) => r.poses.length === 1 && r.hands.length >= 1;
  /** How often each URL was requested (fetch or importScripts). */
  const count = (url) => requests.filter((r) => r.url === url && r.kind !== 'worker-start').length;
  const listing = () => {
    const counts = new Map();
    for (const r of requests) counts.set(`${r.kind} ${r.url}`, (counts.get(`${r.kind} ${r.url}`) ?? 0) + 1);
    return [...counts].map(([k, n]) => `${n} x ${k}`).join('\n');
  };
  /** Waits for the request reports that the worker's BroadcastChannel may still be delivering. */
  const settle = () => new Promise((r) => setTimeout(r, 200));
  const assertDownloadedOnce = async (what) => {
    await settle();
    const wasm = requests.filter((r) => /\/assets\/mediapipe\/wasm\/.*\.wasm$/.test(r.url));
    const loader = requests.filter((r) => /\/assets\/mediapipe\/wasm\/.*\.js$/.test(r.url));
    assertEqual(wasm.length, 1, `${what}: one wasm binary fetch:\n${listing()}`);
    assertEqual(loader.length, 1, `${what}: one wasm loader request:\n${listing()}`);
    for (const url of Object.values(MODELS)) assert(count(url) <= 1, `${what}: ${url} fetched ${count(url)} times:\n${listing()}`);
  };

  before(async () => {
    channel = new BroadcastChannel(channelName);
    channel.onmessage = (e) => requests.push(e.data);
    client = new TrackerClient({
      workerUrl: new URL(`./helpers/counting-tracking-worker.js?channel=${channelName}`, import.meta.url).href,
      wasmBase: WASM_BASE,
      faceModelUrl: MODELS.face,
      lightNormalization: 'off',
    });
    await client.start();
  });
  after(() => {
    client?.dispose();
    channel?.close();
  });

  it('adds segmentation to a running face worker without a second wasm or face model download; 255 = person', async () => {
    const before = await track(PORTRAIT, { face: true, segmentation: true });
    assertEqual(before.faces.length, 1, 'face before');
    assertEqual(before.segmentation, undefined, 'no mask before the segmentation task is added');
    assert(!client.has('segmentation'), 'has(segmentation) before');
    await client.configure({ face: FACE, segmentation: SEGMENTATION });
    assert(client.has('segmentation') && client.has('face') && !client.has('hand'), `has: ${JSON.stringify(client.tasks)}`);
    await assertDownloadedOnce('after adding segmentation');
    assertEqual(count(MODELS.face), 1, 'face model fetched once');
    assertEqual(count(MODELS.segmentation), 1, 'segmentation model fetched once');

    const r = await track(PORTRAIT, { face: true, segmentation: true });
    assertEqual(r.faces.length, 1, 'face');
    const mask = r.segmentation;
    assert(mask, 'a mask');
    assert(mask.data instanceof Uint8Array, 'bytes');
    assertEqual(mask.data.length, mask.width * mask.height, 'one byte a pixel');
    assertEqual(mask.data.buffer.byteLength, mask.data.length, 'a buffer of its own (transferred whole)');
    // 958 x 1358: the long side is brought to 512
    assertEqual(Math.max(mask.width, mask.height), 512, `mask ${mask.width}x${mask.height} for ${r.width}x${r.height}`);
    assert(Math.abs(mask.width / mask.height - r.width / r.height) < 0.01, 'aspect kept');
    // the face centre (mean of the landmarks) in mask pixels
    const lm = r.faces[0].landmarks;
    let x = 0, y = 0;
    for (let i = 0; i < lm.length; i += 3) { x += lm[i]; y += lm[i + 1]; }
    x /= lm.length / 3; y /= lm.length / 3;
    const mx = Math.round((x + 0.5) * mask.width / r.width - 0.5);
    const my = Math.round((y + 0.5) * mask.height / r.height - 0.5);
    const at = (i, j) => mask.data[j * mask.width + i];
    const corner = at(3, 3);
    console.log(`[worker-tasks] mask ${mask.width}x${mask.height}: face centre (${mx}, ${my}) ${at(mx, my)}, top-left corner ${corner}; ms ${JSON.stringify(r.taskMs)}`);
    assert(at(mx, my) > 200, `person confidence at the face centre ${at(mx, my)}`);
    assert(corner < 50, `person confidence in the background corner ${corner}`);
    assert(r.taskMs.segmentation > 0 && r.taskMs.face > 0, `taskMs ${JSON.stringify(r.taskMs)}`);
    assertEqual(r.taskMs.hands, undefined, 'no hand time when hands did not run');
  });

  it('tracks two hands with numHands 2, and one after setting numHands 1 (no new download)', async () => {
    await client.configure({ face: FACE, segmentation: SEGMENTATION, hands: hands(2) });
    const two = await trackStill(TWO_HANDS, { hands: true });
    assertEqual(two.hands.length, 2, 'hands with numHands 2');
    // two hands, not one found twice: their wrists lie far apart (the photo is 720 px wide)
    const apart = Math.hypot(two.hands[0].landmarks[0] - two.hands[1].landmarks[0], two.hands[0].landmarks[1] - two.hands[1].landmarks[1]);
    assert(apart > 150, `wrists ${apart.toFixed(0)} px apart`);
    await client.configure({ face: FACE, segmentation: SEGMENTATION, hands: hands(1) });
    const one = await trackStill(TWO_HANDS, { hands: true });
    assertEqual(one.hands.length, 1, 'hands with numHands 1');
    await client.configure({ face: FACE, segmentation: SEGMENTATION, hands: hands(2) });
    const again = await trackStill(TWO_HANDS, { hands: true });
    assertEqual(again.hands.length, 2, 'hands with numHands 2 again');
    await assertDownloadedOnce('after changing numHands');
    assertEqual(count(MODELS.hand), 1, 'hand model fetched once');
  });

  it('drops hands and adds them again without downloading the hand model again', async () => {
    await client.configure({ face: FACE, segmentation: SEGMENTATION });
    assert(!client.has('hands'), 'hands dropped');
    const without = await track(TWO_HANDS, { hands: true });
    assertEqual(without.hands.length, 0, 'no hands tracked once dropped');
    await client.configure({ face: FACE, segmentation: SEGMENTATION, hands: hands(2) });
    const back = await trackStill(TWO_HANDS, { hands: true });
    assertEqual(back.hands.length, 2, 'hands again');
    // load() (what the session calls) adds nothing that runs already
    await client.load({ faceModelUrl: MODELS.face, handModelUrl: MODELS.hand });
    await assertDownloadedOnce('after dropping and re-adding hands');
    assertEqual(count(MODELS.hand), 1, 'hand model fetched once');
  });

  it('finds the pose, its wrists within 40 px of the hand landmarker\'s', async () => {
    await client.configure({ face: FACE, hands: hands(2), pose: POSE });
    assert(client.has('pose') && !client.has('segmentation'), `tasks ${JSON.stringify(client.tasks)}`);
    const r = await trackStill(WRIST_AND_FACE, { face: true, hands: true, pose: true }, 3, poseAndHands);
    assertEqual(r.poses.length, 1, 'poses');
    const pose = r.poses[0];
    assertEqual(pose.landmarks.length, 99, '33 x 3 landmarks');
    assertEqual(pose.worldLandmarks.length, 99, '33 x 3 world landmarks');
    assertEqual(pose.visibility.length, 33, 'visibilities');
    assert(r.hands.length >= 1, 'a hand');
    assert(r.taskMs.pose > 0, `taskMs ${JSON.stringify(r.taskMs)}`);
    // every hand's wrist (hand landmark 0) near one of the pose's wrists (15, 16)
    const lines = [];
    for (const h of r.hands) {
      const d = Math.min(...[15, 16].map((k) => Math.hypot(pose.landmarks[k * 3] - h.landmarks[0], pose.landmarks[k * 3 + 1] - h.landmarks[1])));
      lines.push(`${h.handedness} wrist (${h.landmarks[0].toFixed(0)}, ${h.landmarks[1].toFixed(0)}) ${d.toFixed(1)} px from the nearest pose wrist`);
      assert(d < 40, lines.at(-1));
    }
    // the nose (0) near the face's nose tip (1), on the frontal portrait (the 35-degree face above is not
    // found on every run), the shoulders below it
    const p = await trackStill(PORTRAIT, { face: true, hands: true, pose: true }, 3, (x) => x.faces.length === 1 && x.poses.length === 1);
    const nose = Math.hypot(p.poses[0].landmarks[0] - p.faces[0].landmarks[3], p.poses[0].landmarks[1] - p.faces[0].landmarks[4]);
    console.log(`[worker-tasks] ${r.width}x${r.height}: ${lines.join('; ')}; pose nose ${nose.toFixed(1)} px from the face's; ms ${JSON.stringify(r.taskMs)}`);
    assert(nose < 40, `pose nose ${nose.toFixed(1)} px from the face's nose tip`);
    assert(pose.landmarks[11 * 3 + 1] > pose.landmarks[1] && pose.landmarks[12 * 3 + 1] > pose.landmarks[1], 'shoulders below the nose');
    // world landmarks in metres: shoulder width 0.2-0.6 m
    const w = pose.worldLandmarks;
    const shoulders = Math.hypot(w[33] - w[36], w[34] - w[37], w[35] - w[38]);
    assert(shoulders > 0.2 && shoulders < 0.6, `shoulder width ${shoulders.toFixed(3)} m`);
  });

  it('rejects a model that fails to load with asset-load-failed naming its URL; the worker keeps what it had', async () => {
    const bad = abs('/assets/models/no-such-selfie.tflite');
    let error = null;
    try {
      await client.configure({ face: FACE, hands: hands(2), pose: POSE, segmentation: { modelUrl: bad } });
    } catch (e) {
      error = e;
    }
    assert(error, 'configure rejected');
    assertEqual(error.code, 'asset-load-failed', `code: ${error.message}`);
    assertEqual(error.url, bad, 'url');
    assert(error.message.includes(bad), `message names the URL: ${error.message}`);
    assert(!client.has('segmentation') && client.has('pose') && client.has('hands'), `tasks after the failure ${JSON.stringify(client.tasks)}`);
    const r = await trackStill(PORTRAIT, { face: true, hands: true, pose: true, segmentation: true }, 3, allFound);
    assertEqual(r.faces.length, 1, 'the face keeps tracking');
    assertEqual(r.poses.length, 1, 'the pose keeps tracking');
    assert(r.hands.length >= 1, 'the hands keep tracking');
    assertEqual(r.segmentation, undefined, 'no segmentation');
    await assertDownloadedOnce('at the end');
  });
});
