// The real-size acceptance test. A real face photo is rendered on a plane in a three.js scene with a
// known K, sized so its iris is 11.7 mm wide, at a known distance. The rendered frames are fed to
// <tryon-viewer> (photo mode) with that K; a 140 mm and a 130 mm frame are mounted and their rendered width
// is measured twice: by projecting the frame's outer edges with the viewer's own camera, and from the pixels
// the viewer drew. Prediction: the frame's lens plane sits 12 mm (vertex distance) in front of the iris
// plane, so a W mm frame spans fx * W / (d - 12) source pixels.
import * as THREE from 'three';
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';
const K = { fx: 1000, fy: 1000, cx: 652, cy: 355, width: 1280, height: 720 };
const IRIS_MM = 11.7;
const VERTEX_MM = 12;

function spec(frameWidth) {
  return {
    type: 'glasses', id: 'test-frame', units: 'mm',
    frame: { shape: 'rectangle', color: '#d01010', lensOpacity: 0 },
    sizes: [
      { id: '130', lensWidth: 50, bridgeWidth: 18, templeLength: 140, frameWidth: 130, lensHeight: 38 },
      { id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 },
    ],
    defaultSize: String(frameWidth),
    fit: { pantoscopicTilt: 0 },
  };
}

/** Iris diameter of the photo in its own pixels (both eyes, both axes), from real MediaPipe. */
async function photoIris(img) {
  const landmarker = await createFaceLandmarker();
  const result = landmarker.detect(img);
  landmarker.close();
  const lm = result.faceLandmarks[0];
  assert(lm, 'the photo has a face');
  const px = (i) => ({ x: lm[i].x * img.naturalWidth, y: lm[i].y * img.naturalHeight });
  const d = (a, b) => Math.hypot(px(a).x - px(b).x, px(a).y - px(b).y);
  const iris = (d(469, 471) + d(470, 472) + d(474, 476) + d(475, 477)) / 4;
  const mid = { x: (px(468).x + px(473).x) / 2, y: (px(468).y + px(473).y) / 2 };
  return { iris, mid };
}

/** Renders the photo on a plane at distance d (mm) through K, the eyes' midpoint on the optical axis. */
async function renderScene(img, photo, distanceMm) {
  const canvas = document.createElement('canvas');
  canvas.width = K.width;
  canvas.height = K.height;
  const renderer = new THREE.WebGLRenderer({ canvas, preserveDrawingBuffer: true });
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  const camera = new THREE.PerspectiveCamera();
  const n = 10, f = 5000;
  camera.projectionMatrix.set(
    (2 * K.fx) / K.width, 0, 1 - (2 * K.cx) / K.width, 0,
    0, (2 * K.fy) / K.height, (2 * K.cy) / K.height - 1, 0,
    0, 0, -(f + n) / (f - n), (-2 * f * n) / (f - n),
    0, 0, -1, 0,
  );
  camera.projectionMatrixInverse.copy(camera.projectionMatrix).invert();
  const mmPerPx = IRIS_MM / photo.iris;
  const texture = new THREE.Texture(img);
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.needsUpdate = true;
  const plane = new THREE.Mesh(
    new THREE.PlaneGeometry(img.naturalWidth * mmPerPx, img.naturalHeight * mmPerPx),
    new THREE.MeshBasicMaterial({ map: texture }),
  );
  // Put the eyes' midpoint at (0, 0, -d): shift the plane by the photo's midpoint offset from its centre.
  plane.position.set(
    -(photo.mid.x - img.naturalWidth / 2) * mmPerPx,
    (photo.mid.y - img.naturalHeight / 2) * mmPerPx,
    -distanceMm,
  );
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x404040);
  scene.add(plane);
  renderer.render(scene, camera);
  const blob = await new Promise((r) => canvas.toBlob(r, 'image/png'));
  renderer.dispose();
  return URL.createObjectURL(blob);
}


/** Waits until the still image's frames have been tracked (the scale median settles over them). */
async function settle(viewer, frames = 15) {
  const t0 = performance.now();
  let last = null;
  let stable = 0;
  while (performance.now() - t0 < 60000) {
    await new Promise((r) => setTimeout(r, 250));
    const s = viewer.frameState;
    if (s && s.face && s.time !== last) { last = s.time; stable = 0; } else if (s && s.face) stable++;
    if (stable >= 6) return;
  }
  throw new Error('tracking did not settle');
}

/** Width of the mounted frame in source pixels, from the viewer's own camera. */
function projectedWidth(viewer) {
  const stage = viewer.stage;
  const group = stage.root.children.find((c) => c.name.startsWith('tryon-glasses'));
  assert(group && group.visible, 'glasses are shown');
  const size = viewer.product.sizes.find((s) => s.id === viewer.size);
  const half = size.frameWidth / 2;
  const el = viewer.getBoundingClientRect();
  const toPx = (x) => {
    const v = new THREE.Vector3(x, 0, 0).applyMatrix4(group.matrixWorld).project(stage.camera);
    return ((v.x + 1) / 2) * el.width;
  };
  // Element px -> source px (object-fit cover, same aspect here).
  return Math.abs(toPx(half) - toPx(-half)) * (K.width / el.width);
}

/**
 * Width of the drawn frame front in source pixels, from the viewer's canvas (opaque pixels). The temples
 * splay out to the head's width behind the front, so a narrow frame's temple tips can reach beyond its
 * front in the image: they are hidden for this one render.
 */
function pixelWidth(viewer) {
  const stage = viewer.stage;
  const temples = [];
  stage.root.traverse((o) => { if (o.name.startsWith('temple-')) temples.push(o); });
  assert(temples.length === 2, 'the parametric frame has two temples');
  temples.forEach((t) => (t.visible = false));
  stage.render();
  temples.forEach((t) => (t.visible = true));
  const canvas = viewer.shadowRoot.querySelector('canvas');
  const ctx = document.createElement('canvas').getContext('2d');
  ctx.canvas.width = canvas.width;
  ctx.canvas.height = canvas.height;
  ctx.drawImage(canvas, 0, 0);
  const { data, width, height } = ctx.getImageData(0, 0, canvas.width, canvas.height);
  let min = Infinity, max = -Infinity;
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      if (data[(y * width + x) * 4 + 3] > 128) { if (x < min) min = x; if (x > max) max = x; }
    }
  }
  assert(max > min, 'the frame is drawn');
  return (max - min + 1) * (K.width / width);
}

describe('glasses at true size (real photo, real MediaPipe, real WebGL)', function () {
  this.timeout(300000);
  let img, photo;
  before(async () => {
    img = await loadImage(PHOTO);
    photo = await photoIris(img);
    console.log(`photo iris ${photo.iris.toFixed(2)} px`);
  });

  for (const distance of [350, 700]) {
    it(`matches the predicted width at ${distance / 10} cm, and 140 vs 130 mm scales 140/130`, async () => {
      const url = await renderScene(img, photo, distance);
      const viewer = document.createElement('tryon-viewer');
      viewer.setAttribute('asset-base', '/assets/');
      viewer.style.width = '640px';
      viewer.style.height = '360px';
      viewer.intrinsics = K;
      document.body.append(viewer);
      try {
        const ready = waitForEvent(viewer, 'tryon-ready');
        viewer.src = url;
        await viewer.mount(spec(140));
        await ready;
        await settle(viewer);
        const predicted140 = (K.fx * 140) / (distance - VERTEX_MM);
        const cam140 = projectedWidth(viewer);
        const pix140 = pixelWidth(viewer);
        const changed = waitForEvent(viewer, 'tryon-size-change');
        await viewer.setSize('130');
        const change = (await changed).detail;
        assert(change.from === '140' && change.to === '130', `size-change detail ${JSON.stringify(change)}`);
        await settle(viewer);
        const cam130 = projectedWidth(viewer);
        const pix130 = pixelWidth(viewer);
        const fit = viewer.fitReport;
        const err = (a) => ((a / predicted140 - 1) * 100).toFixed(2);
        console.log(
          `d=${distance} mm: predicted 140 mm frame ${predicted140.toFixed(1)} px; camera ${cam140.toFixed(1)} px (${err(cam140)} %), ` +
          `pixels ${pix140.toFixed(1)} px (${err(pix140)} %); ratio 140/130 camera ${(cam140 / cam130).toFixed(4)}, ` +
          `pixels ${(pix140 / pix130).toFixed(4)} (want ${(140 / 130).toFixed(4)}); fit ${JSON.stringify(fit)}`,
        );
        assert(Math.abs(cam140 / predicted140 - 1) < 0.03, `camera width off by ${err(cam140)} %`);
        assert(Math.abs(pix140 / predicted140 - 1) < 0.03, `pixel width off by ${err(pix140)} %`);
        assert(Math.abs(cam140 / cam130 / (140 / 130) - 1) < 0.01, 'camera ratio 140/130 within 1 %');
        assert(Math.abs(pix140 / pix130 / (140 / 130) - 1) < 0.01, 'pixel ratio 140/130 within 1 %');
        assert(fit && fit.frameWidth === 130 && fit.scaleSource === 'iris', 'fit report names size and scale source');
        assert(fit.pupillaryDistance > 50 && fit.pupillaryDistance < 75, `plausible PD ${fit.pupillaryDistance}`);
      } finally {
        viewer.remove();
        URL.revokeObjectURL(url);
      }
    });
  }
});
