// viewer.measureCardScale(): an ID-1 card on the forehead of a rendered face photo (known K) is found,
// shown with draggable corners, and turned into the shopper's iris diameter and pupillary distance, which
// then become the scale in force ('card').
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert, assertEqual } from './helpers/assert.js';
import { IRIS_MM, createCardScene, rotation } from './helpers/card-scene.js';
import { loadImage, toImageData } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';
const K = { fx: 600, fy: 600, cx: 319.5, cy: 239.5, width: 640, height: 480 };
const GLASSES = {
  type: 'glasses', id: 'g', units: 'mm',
  sizes: [{ id: 'M', lensWidth: 52, bridgeWidth: 18, templeLength: 145, frameWidth: 135, lensHeight: 40 }],
};

/** Renders the face photo with the card on its forehead at 450 mm, as a PNG object URL. */
async function cardOnFace() {
  const img = await loadImage(PHOTO);
  const face = await createFaceLandmarker();
  const lm = face.detect(toImageData(img)).faceLandmarks[0];
  face.close();
  const px = (i) => ({ x: lm[i].x * img.naturalWidth, y: lm[i].y * img.naturalHeight });
  const irisPx = (Math.hypot(px(469).x - px(471).x, px(469).y - px(471).y) + Math.hypot(px(474).x - px(476).x, px(474).y - px(476).y)) / 2;
  const irisMid = { x: (px(468).x + px(473).x) / 2, y: (px(468).y + px(473).y) / 2 };
  const cardScene = await createCardScene(img, irisPx, irisMid, K);
  cardScene.renderAt(rotation(0, 0, 0), { x: 0, y: -45, z: 450 });
  const blob = await new Promise((r) => cardScene.canvas.toBlob(r, 'image/png'));
  cardScene.dispose();
  return URL.createObjectURL(blob);
}


describe('viewer.measureCardScale()', function () {
  this.timeout(180000);
  let url;
  before(async () => {
    url = await cardOnFace();
  });

  it('measures the iris from the card, lets the shopper drag corners, and puts the card scale in force', async () => {
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.style.width = '640px';
    viewer.style.height = '480px';
    viewer.intrinsics = K;
    document.body.append(viewer);
    try {
      viewer.src = url;
      await viewer.mount(GLASSES);
      await waitForEvent(viewer, 'tryon-fit');
      // 1. Detected and confirmed automatically.
      const auto = await viewer.measureCardScale({ autoConfirm: true });
      console.log(`card: confidence ${auto.detectionConfidence.toFixed(2)}, card at ${auto.cardDistanceMm.toFixed(1)} mm (true 450), iris ${auto.irisDiameterMm.toFixed(2)} mm (photo sized to ${IRIS_MM}), PD ${auto.pupillaryDistanceMm.toFixed(1)} mm`);
      assert(auto.detectionConfidence > 0.5, 'the card was detected');
      assert(Math.abs(auto.cardDistanceMm / 450 - 1) < 0.03, `card distance ${auto.cardDistanceMm}`);
      assert(Math.abs(auto.irisDiameterMm / IRIS_MM - 1) < 0.1, `iris ${auto.irisDiameterMm} mm`);
      assertEqual(viewer.calibration.faceScale.source, 'card');
      const fit = await waitForEvent(viewer, 'tryon-fit', (e) => e.detail.scaleSource === 'card');
      assert(fit.detail.measures.pupillaryDistance > 50 && fit.detail.measures.pupillaryDistance < 75, 'fit uses the card scale');

      // 2. The corner editor: drag one corner 30 px, confirm; the result says it was adjusted.
      const running = viewer.measureCardScale();
      let editor = null;
      for (let i = 0; i < 100 && !editor; i++) {
        await new Promise((r) => setTimeout(r, 100));
        editor = viewer.shadowRoot.querySelector('[part="card-editor"]');
      }
      assert(editor, 'the corner editor is shown');
      const first = (await Promise.race([running.then(() => null), Promise.resolve('pending')]));
      assertEqual(first, 'pending', 'waits for the shopper');
      const rect = editor.getBoundingClientRect();
      const corner = auto.corners[0];
      const at = (x, y) => ({ clientX: rect.left + (x / K.width) * rect.width, clientY: rect.top + (y / K.height) * rect.height, pointerId: 1, bubbles: true });
      editor.dispatchEvent(new PointerEvent('pointerdown', at(corner.x, corner.y)));
      editor.dispatchEvent(new PointerEvent('pointermove', at(corner.x - 3, corner.y - 2)));
      editor.dispatchEvent(new PointerEvent('pointerup', at(corner.x - 3, corner.y - 2)));
      viewer.shadowRoot.querySelector('[part="card-confirm"]').click();
      const manual = await running;
      assert(manual.adjusted, 'the drag was applied');
      assert(Math.abs(manual.corners[0].x - (corner.x - 3)) < 1.5, `corner moved to ${manual.corners[0].x}`);
      assert(!viewer.shadowRoot.querySelector('[part="card-editor"]'), 'editor closed');
    } finally {
      viewer.remove();
    }
  });

  it('works after start() alone (no product mounted), and in doubt opens the corner editor even with autoConfirm', async () => {
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.style.width = '640px';
    viewer.style.height = '480px';
    viewer.intrinsics = K;
    document.body.append(viewer);
    try {
      viewer.src = url;
      await viewer.start();
      assert(!viewer.product, 'nothing is mounted');
      const r = await viewer.measureCardScale({ autoConfirm: true });
      console.log(`start() only: confidence ${r.detectionConfidence.toFixed(2)}, card at ${r.cardDistanceMm.toFixed(1)} mm, near PD ${r.nearPupillaryDistanceMm.toFixed(1)} +/- ${r.expectedError.nearPupillaryDistanceMm.toFixed(1)} mm, PD ${r.pupillaryDistanceMm.toFixed(1)} mm`);
      assert(Math.abs(r.cardDistanceMm / 450 - 1) < 0.03, `card distance ${r.cardDistanceMm}`);
      assert(r.pupillaryDistanceMm > r.nearPupillaryDistanceMm, 'the distance PD is corrected for convergence');
      assert(!r.adjusted, 'confirmed without the editor');
      assertEqual(viewer.calibration.faceScale.source, 'card');

      // Doubt (here: a confidence bar no detection reaches): the editor opens although autoConfirm is set.
      const running = viewer.measureCardScale({ autoConfirm: true, autoConfirmConfidence: 1.01 });
      let editor = null;
      for (let i = 0; i < 100 && !editor; i++) {
        await new Promise((res) => setTimeout(res, 100));
        editor = viewer.shadowRoot.querySelector('[part="card-editor"]');
      }
      assert(editor, 'the corner editor is shown in doubt');
      const prompt = viewer.shadowRoot.querySelector('[part="card-prompt"]').textContent;
      assert(/check the corners/i.test(prompt), `prompt: ${prompt}`);
      viewer.shadowRoot.querySelector('[part="card-confirm"]').click();
      const confirmed = await running;
      assert(Math.abs(confirmed.cardDistanceMm / 450 - 1) < 0.03, 'the confirmed corners are the detected ones');
    } finally {
      viewer.remove();
      URL.revokeObjectURL(url);
    }
  });
});
