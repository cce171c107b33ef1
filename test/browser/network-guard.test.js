// The tracking worker's network guard (src/tracking/worker/network-guard.ts) against the real tasks-vision
// 1.2.3: its usage-telemetry POST (sent every minute and when a task closes) is refused before it leaves,
// while the model and wasm files load as usual.
import { assert } from './helpers/assert.js';
import { loadImage, toImageData } from './helpers/images.js';
import { loadVision, MODELS, WASM_BASE } from './helpers/mediapipe.js';
import { assetAllowList, installNetworkGuard } from '/src/tracking/worker/network-guard.ts';

describe('network guard with the real tasks-vision', () => {
  it('refuses the telemetry POST on close; the model and wasm still load and the hand is found', async () => {
    const refused = [];
    const remove = installNetworkGuard({
      allow: assetAllowList([MODELS.hand], [WASM_BASE], location.href),
      onBlocked: (method, url) => refused.push(`${method} ${new URL(url).origin}`),
    });
    try {
      const { vision, fileset } = await loadVision();
      const landmarker = await vision.HandLandmarker.createFromOptions(fileset, {
        baseOptions: { modelAssetPath: MODELS.hand, delegate: 'CPU' },
        runningMode: 'IMAGE',
        numHands: 1,
      });
      const hands = landmarker.detect(toImageData(await loadImage('/assets/media/hands/hand_palm_open_wrist_videoframe.jpg')));
      assert(hands.landmarks.length === 1, 'the landmarker, loaded through the guard, found the hand');
      landmarker.close(); // flushes tasks-vision's usage log
      for (let i = 0; i < 50 && !refused.length; i++) await new Promise((r) => setTimeout(r, 100));
      console.log(`refused: ${JSON.stringify(refused)}`);
      assert(refused.some((r) => /^POST https:\/\/[^/]*googleapis\.com$/.test(r)), `expected the telemetry POST to be refused, saw ${JSON.stringify(refused)}`);
      assert(refused.every((r) => !r.includes(location.origin)), 'no same-origin asset was refused');
    } finally {
      remove();
    }
  });
});
