// Models and wasm are downloaded once per viewer: starting calibration adds the hand landmarker to the
// running tracking worker (no restart, no second download), dropping it after calibration (a new mount)
// does not start another worker either, and taking it back for hand occlusion fetches nothing again. The viewer's worker is a thin wrapper around the real
// dist/tracking-worker.js that reports every fetch and importScripts (worker requests are not in the
// page's resource timeline); the camera is the runner's fake camera (a face and a hand).
import '/dist/define.js';
import { assert, assertEqual } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import { until } from './helpers/pages.js';

const GLASSES = {
  type: 'glasses', id: 'g', units: 'mm',
  sizes: [{ id: 'M', lensWidth: 52, bridgeWidth: 18, templeLength: 145, frameWidth: 135, lensHeight: 40 }],
};

describe('model and wasm downloads', function () {
  this.timeout(240000);

  it('fetches each model and wasm file once across start, calibrate-start and a remount', async () => {
    const channelName = `tryon-requests-${Math.random().toString(36).slice(2)}`;
    const channel = new BroadcastChannel(channelName);
    const requests = [];
    channel.onmessage = (e) => requests.push(e.data);
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.setAttribute('storage', 'memory');
    // Glasses alone need only the face (with hand occlusion on, the default, they also track one hand).
    viewer.setAttribute('hand-occlusion', 'off');
    viewer.setAttribute('worker-url', new URL(`./helpers/counting-tracking-worker.js?channel=${channelName}`, import.meta.url).href);
    viewer.style.width = '480px';
    viewer.style.height = '360px';
    document.body.append(viewer);
    const controller = new AbortController();
    try {
      // start: camera + face landmarker
      const tracked = waitForEvent(viewer, 'tryon-tracking-change', (e) => e.detail.state === 'tracking', 90000);
      await viewer.mount(GLASSES);
      await tracked;
      const face = new URL('/assets/models/face_landmarker.task', location.href).href;
      const hand = new URL('/assets/models/hand_landmarker.task', location.href).href;
      assert(requests.some((r) => r.url === face), `face model fetched at start: ${JSON.stringify(requests)}`);
      assert(!requests.some((r) => r.url === hand), 'no hand model before calibration');

      // calibrate-start: the hand landmarker joins the running worker
      const calibration = viewer.calibrate({ signal: controller.signal, store: false }).catch((e) => e);
      await until('the calibration panel', () => viewer.shadowRoot.querySelector('[part~="calibration-panel"]'), 90000);
      // calibrate() shows its panel only once the hand landmarker runs; let a few frames with hands go by
      await new Promise((r) => setTimeout(r, 1500));
      controller.abort();
      const outcome = await calibration;
      assertEqual(outcome?.code, 'aborted', 'calibration ends as aborted');
      assert(requests.some((r) => r.url === hand), 'hand model fetched for calibration');

      // dropping hands (a remount after calibration) keeps the same worker, and hand occlusion turned on
      // takes the hand landmarker back without a second download
      await viewer.mount({ ...GLASSES, id: 'g2' });
      await new Promise((r) => setTimeout(r, 1000));
      viewer.removeAttribute('hand-occlusion');
      await until('a hand tracked for hand occlusion', () => viewer.frameState && viewer.frameState.hands.length > 0, 60000);

      const network = requests.filter((r) => r.url.startsWith('http'));
      const counts = new Map();
      for (const r of network) counts.set(`${r.kind} ${r.url}`, (counts.get(`${r.kind} ${r.url}`) ?? 0) + 1);
      const listing = [...counts].map(([k, n]) => `${n} x ${k}`).join('\n');
      console.log(`worker requests:\n${listing}`);
      assertEqual(requests.filter((r) => r.kind === 'worker-start').length, 1, `one tracking worker started:\n${listing}`);
      for (const [key, n] of counts) assertEqual(n, 1, `${key} requested once:\n${listing}`);
      const wasm = network.filter((r) => /\/assets\/mediapipe\/wasm\/.*\.wasm$/.test(r.url));
      const loader = network.filter((r) => /\/assets\/mediapipe\/wasm\/.*\.js$/.test(r.url));
      assertEqual(wasm.length, 1, `one wasm binary fetch:\n${listing}`);
      assertEqual(loader.length, 1, `one wasm loader request:\n${listing}`);
    } finally {
      controller.abort();
      channel.close();
      viewer.remove();
    }
  });
});
