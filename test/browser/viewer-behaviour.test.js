// <tryon-viewer> in a real browser: the live (fake) camera, photo mode, and every bad input the issue lists.
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert, assertEqual } from './helpers/assert.js';
import { drawnOverEyes } from './helpers/pages.js';

const FACE = '/assets/media/faces/face_frontal_earrings_facepaint_cc0.png';
const NO_FACE = '/assets/media/hands/hand_thumb_up.jpg';

const GLASSES = {
  type: 'glasses', id: 'classic', units: 'mm',
  sizes: [
    { id: 'S', lensWidth: 50, bridgeWidth: 18, templeLength: 140, frameWidth: 130, lensHeight: 38 },
    { id: 'M', lensWidth: 52, bridgeWidth: 18, templeLength: 145, frameWidth: 135, lensHeight: 40 },
  ],
};

function makeViewer(attrs = {}) {
  const viewer = document.createElement('tryon-viewer');
  viewer.setAttribute('asset-base', '/assets/');
  for (const [k, v] of Object.entries(attrs)) viewer.setAttribute(k, v);
  viewer.style.width = '480px';
  viewer.style.height = '360px';
  document.body.append(viewer);
  return viewer;
}


async function rejection(promise) {
  try {
    await promise;
  } catch (error) {
    return error;
  }
  throw new Error('expected a rejection');
}

const glassesGroup = (viewer) => viewer.stage.root.children.find((c) => c.name.startsWith('tryon-glasses'));

describe('<tryon-viewer>', function () {
  this.timeout(180000);

  it('draws again when moved in the page (disconnected and connected: a modal, a React re-parent)', async () => {
    const viewer = makeViewer();
    const box = document.createElement('div');
    document.body.append(box);
    try {
      for (let k = 0; k < 2; k++) {
        assert(viewer.stage && !viewer.stage.renderer.getContext().isContextLost(), `a live WebGL context (move ${k})`);
        box.append(viewer); // disconnect from body, connect in the box
      }
      assert(viewer.stage && !viewer.stage.renderer.getContext().isContextLost(), 'a live WebGL context after the moves');
      assert(viewer.getAttribute('status') !== 'error', `status ${viewer.getAttribute('status')}`);
      assert(viewer.shadowRoot.querySelectorAll('canvas').length === 1, 'one canvas');
    } finally {
      viewer.remove();
      box.remove();
    }
  });

  it('tracks the live (fake) camera, mirrors the selfie view and stops the camera when removed', async () => {
    const viewer = makeViewer();
    try {
      const ready = waitForEvent(viewer, 'tryon-ready');
      const tracking = waitForEvent(viewer, 'tryon-tracking-change', (e) => e.detail.state === 'tracking');
      await viewer.mount(GLASSES);
      const detail = (await ready).detail;
      assertEqual(detail.source, 'camera');
      assertEqual(detail.intrinsicsSource, 'prior');
      await tracking;
      assertEqual(viewer.getAttribute('tracking'), 'tracking');
      assert(viewer.hasAttribute('mirrored'), 'the user-facing camera is mirrored');
      const fit = await waitForEvent(viewer, 'tryon-fit');
      assert(fit.detail.measures.pupillaryDistance > 45 && fit.detail.measures.pupillaryDistance < 80, `PD ${fit.detail.measures.pupillaryDistance}`);
      assert(glassesGroup(viewer).visible, 'glasses are shown on the tracked face');
    } finally {
      const stream = viewer.shadowRoot.querySelector('video').srcObject;
      viewer.remove();
      assert(stream, 'the camera stream was attached');
      for (const track of stream.getTracks()) assertEqual(track.readyState, 'ended', 'camera track stopped');
    }
    assertEqual(viewer.stage, null, 'GPU resources are released');
  });

  for (const mirror of ['false', 'true']) {
    it(`draws the glasses over the eyes on screen (mirror=${mirror})`, async () => {
      const viewer = makeViewer({ src: FACE, mirror, fit: 'contain' });
      try {
        await viewer.mount(GLASSES);
        await waitForEvent(viewer, 'tryon-fit');
        // The stage draws on the next animation frame.
        await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
        // Where the eyes are on screen (object-fit contain, mirrored or not) and where the frame is drawn.
        const { n, centroid: drawn, eyes, eyeGap, off } = drawnOverEyes(viewer, { render: false, fit: 'contain', mirrored: mirror === 'true' });
        assert(n > 100, 'the frame is drawn');
        console.log(`mirror=${mirror}: frame centroid ${drawn.x.toFixed(1)},${drawn.y.toFixed(1)} vs eyes ${eyes.x.toFixed(1)},${eyes.y.toFixed(1)} (eye gap ${eyeGap.toFixed(1)} px)`);
        assert(off < eyeGap * 0.35, `frame centred on the eyes: ${off.toFixed(1)} px off`);
      } finally {
        viewer.remove();
      }
    });
  }

  it('rejects an invalid spec with the JSON path and keeps the previous product', async () => {
    const viewer = makeViewer({ src: FACE });
    try {
      await viewer.mount(GLASSES);
      const cases = [
        [{ ...GLASSES, type: 'monocle' }, 'type'],
        [{ ...GLASSES, sizes: [GLASSES.sizes[0], { ...GLASSES.sizes[1], id: 'S' }] }, 'sizes[1].id'],
        [{ ...GLASSES, sizes: [GLASSES.sizes[0], { ...GLASSES.sizes[1], lensWidth: undefined }] }, 'sizes[1].lensWidth'],
        [{ ...GLASSES, sizes: [{ ...GLASSES.sizes[0], bridgeWidth: -2 }] }, 'sizes[0].bridgeWidth'],
        [{ ...GLASSES, units: 'cm' }, 'units'],
        [null, ''],
      ];
      for (const [spec, path] of cases) {
        const event = waitForEvent(viewer, 'tryon-error');
        const error = await rejection(viewer.mount(spec));
        assertEqual(error.code, 'invalid-spec', `code for ${path}`);
        assertEqual(error.path, path, 'JSON path');
        assert(error.message.includes(path || '(root)'), `message names the path: ${error.message}`);
        assertEqual((await event).detail.code, 'invalid-spec');
        assertEqual(viewer.product.id, 'classic', 'previous product stays');
      }
      const bad = await rejection(viewer.setSize('XL'));
      assertEqual(bad.code, 'unknown-size');
      await viewer.setSize('M');
      assertEqual(viewer.size, 'M');
    } finally {
      viewer.remove();
    }
  });

  it('names the URL of a model that fails to load', async () => {
    const viewer = makeViewer({ src: FACE, 'asset-base': '/no-such-assets/' });
    try {
      const error = await rejection(viewer.mount(GLASSES));
      assertEqual(error.code, 'asset-load-failed');
      assert(error.url && error.url.endsWith('/no-such-assets/models/face_landmarker.task'), `url ${error.url}`);
      assert(/asset-base|self-host/.test(error.message), `message says what to do: ${error.message}`);
      assertEqual(viewer.product, null);
    } finally {
      viewer.remove();
    }
  });

  it('shows the permission slot when the camera is denied, then works in photo mode', async () => {
    const original = navigator.mediaDevices.getUserMedia;
    navigator.mediaDevices.getUserMedia = () => Promise.reject(new DOMException('Permission denied', 'NotAllowedError'));
    const viewer = makeViewer();
    try {
      const denied = waitForEvent(viewer, 'tryon-error', (e) => e.detail.code === 'camera-denied');
      await viewer.mount(GLASSES);
      await denied;
      assertEqual(viewer.status, 'camera-denied');
      const overlay = viewer.shadowRoot.querySelector('[part="permission"]');
      assertEqual(getComputedStyle(overlay).display, 'flex', 'permission overlay visible');
      assert(overlay.querySelector('button'), 'offers photo mode');
      const text = overlay.querySelector('.permission-text').textContent;
      assertEqual(text.match(/photo/g)?.length, 1, `the permission text offers a photo once: "${text}"`);
      assert(/denied/.test(text), `the permission text says the camera was denied: "${text}"`);
      const tracking = waitForEvent(viewer, 'tryon-tracking-change', (e) => e.detail.state === 'tracking');
      viewer.src = FACE;
      await tracking;
      assertEqual(viewer.status, 'running');
      assertEqual(getComputedStyle(overlay).display, 'none');
    } finally {
      navigator.mediaDevices.getUserMedia = original;
      viewer.remove();
    }
  });

  it('says once that a photo can be used when the camera is unavailable, whatever the cause', async () => {
    const original = navigator.mediaDevices.getUserMedia;
    const viewer = makeViewer();
    try {
      for (const name of ['NotReadableError', 'NotFoundError']) {
        navigator.mediaDevices.getUserMedia = () => Promise.reject(new DOMException('Could not start video source', name));
        const unavailable = waitForEvent(viewer, 'tryon-error', (e) => e.detail.code === 'camera-unavailable', 10000);
        await viewer.start();
        const error = await unavailable;
        assertEqual(viewer.status, 'camera-unavailable');
        const text = viewer.shadowRoot.querySelector('[part="permission"] .permission-text').textContent;
        assertEqual(text.match(/photo/g)?.length, 1, `${name}: the permission text offers a photo once: "${text}"`);
        assert(!text.includes(name), `${name}: no browser error name in the shopper's text: "${text}"`);
        assert(error.detail.message.includes(name), 'the tryon-error message keeps the detail for developers');
        viewer.stop();
      }
    } finally {
      navigator.mediaDevices.getUserMedia = original;
      viewer.remove();
    }
  });

  it('emits tryon-photo-tracked once a still photo has been tracked on all its frames, and again after setSize', async () => {
    const viewer = makeViewer({ src: '/assets/media/faces/face_frontal_obama_pd.jpg' });
    const events = [];
    viewer.addEventListener('tryon-photo-tracked', (e) => events.push({ detail: e.detail, bubbles: e.bubbles, composed: e.composed, face: viewer.frameState?.face ?? null }));
    try {
      const first = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 90000);
      await viewer.mount(GLASSES);
      await first;
      const image = new Image();
      image.src = '/assets/media/faces/face_frontal_obama_pd.jpg';
      await image.decode();
      const { detail, bubbles, composed, face } = events[0];
      assert(bubbles && composed, 'bubbles and is composed');
      assertEqual(detail.src, '/assets/media/faces/face_frontal_obama_pd.jpg');
      assertEqual(detail.width, image.naturalWidth);
      assertEqual(detail.height, image.naturalHeight);
      assertEqual(detail.frames, 15);
      assert(detail.faceFound, 'the face was found');
      assertEqual(detail.tracking, 'tracking');
      assert(face, 'frameState holds the face when the event fires');
      // a photo comes from an unknown camera: no stored profile applies, the prior does
      assertEqual(detail.intrinsicsSource, 'prior');
      // the still is not tracked again on its own: no second event without a change
      await new Promise((r) => setTimeout(r, 1500));
      assertEqual(events.length, 1, 'one event per tracking of the photo');
      const again = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 60000);
      await viewer.setSize('S');
      await again;
      assertEqual(events.length, 2, 'tracked anew after setSize');
    } finally {
      viewer.remove();
    }
  });

  it('warns (console once, tryon-warning each mount) about a misspelt spec field without rejecting the spec', async () => {
    const viewer = makeViewer({ src: FACE });
    const warnings = [];
    viewer.addEventListener('tryon-warning', (e) => warnings.push({ detail: e.detail, bubbles: e.bubbles, composed: e.composed }));
    const originalWarn = console.warn;
    const logged = [];
    console.warn = (...args) => { logged.push(args.join(' ')); };
    try {
      const spec = { ...GLASSES, id: 'typo', frame: { lensOpactiy: 0.5 } };
      await viewer.mount(spec);
      assertEqual(viewer.product.id, 'typo', 'the spec was accepted');
      await viewer.mount(spec);
      assertEqual(warnings.length, 2, 'one tryon-warning per mount');
      const { detail, bubbles, composed } = warnings[0];
      assert(bubbles && composed, 'bubbles and is composed');
      assertEqual(detail.code, 'unknown-spec-field');
      assertEqual(detail.path, 'frame.lensOpactiy');
      assertEqual(detail.suggestion, 'lensOpacity');
      assertEqual(detail.productId, 'typo');
      const ours = logged.filter((l) => l.includes('frame.lensOpactiy'));
      assertEqual(ours.length, 1, `console.warn once per path: ${JSON.stringify(logged)}`);
      assert(ours[0].includes('lensOpacity'), 'the console names the nearest field');
    } finally {
      console.warn = originalWarn;
      viewer.remove();
    }
  });

  it('hides the item and reports tracking when there is no face', async () => {
    const viewer = makeViewer({ src: NO_FACE });
    try {
      const searching = waitForEvent(viewer, 'tryon-tracking-change', (e) => e.detail.state === 'searching');
      await viewer.mount(GLASSES);
      await searching;
      await new Promise((r) => setTimeout(r, 1500));
      assert(!glassesGroup(viewer).visible, 'no face: glasses hidden');
      const hint = viewer.shadowRoot.querySelector('[part="hint"]');
      assertEqual(getComputedStyle(hint).display, 'block', 'the hint asks the shopper to look at the camera');
    } finally {
      viewer.remove();
    }
  });

  it('ignores the false face the landmarker reports on a raised hand', async () => {
    const viewer = makeViewer({ src: '/assets/media/hands/hand_raised_inner_wrist_videoframe.jpg' });
    const states = [];
    viewer.addEventListener('tryon-tracking-change', (e) => states.push(e.detail.state));
    try {
      await viewer.mount(GLASSES);
      await new Promise((r) => setTimeout(r, 6000));
      assert(!states.includes('tracking'), `never tracking: ${states.join(', ')}`);
      assert(!glassesGroup(viewer).visible, 'no glasses on the hand');
    } finally {
      viewer.remove();
    }
  });

  it('reports a lost WebGL context and keeps tracking', async () => {
    const viewer = makeViewer({ src: FACE });
    try {
      await viewer.mount(GLASSES);
      const gl = viewer.stage.renderer.getContext();
      const ext = gl.getExtension('WEBGL_lose_context');
      const lost = waitForEvent(viewer, 'tryon-error', (e) => e.detail.code === 'webgl-unavailable');
      ext.loseContext();
      await lost;
      viewer.src = NO_FACE;
      await waitForEvent(viewer, 'tryon-tracking-change', (e) => e.detail.state !== 'tracking');
      ext.restoreContext();
      await new Promise((r) => setTimeout(r, 500));
      assert(!viewer.stage.isContextLost, 'context restored');
    } finally {
      viewer.remove();
    }
  });
});
