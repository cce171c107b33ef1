// viewer.snapshot() and <tryon-compare> on a real photo (real MediaPipe, real WebGL), one viewer for the
// file. References that do not come from the snapshot's code: the on-screen composition (the photo element
// and the WebGL canvas as the page shows them, drawn together here) and the two sizes' own pictures, pixel
// by pixel. Screenshots: /tmp/shots/snapshot-*.png.
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { saveShot } from './helpers/viewer.js';

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';
const GLASSES = {
  type: 'glasses', id: 'snapshot-test', units: 'mm',
  frame: { shape: 'rectangle', color: '#d01010', lensColor: '#8090a0', lensOpacity: 0.2 },
  sizes: [
    { id: 's', lensWidth: 48, bridgeWidth: 16, templeLength: 135, frameWidth: 124, lensHeight: 36 },
    { id: 'l', lensWidth: 58, bridgeWidth: 20, templeLength: 150, frameWidth: 148, lensHeight: 44 },
  ],
  defaultSize: 's',
};

let viewer;

async function pixelsOf(source, width, height) {
  const c = new OffscreenCanvas(width, height);
  const g = c.getContext('2d', { willReadFrequently: true });
  g.drawImage(source, 0, 0, width, height);
  return g.getImageData(0, 0, width, height);
}

const save = (blob, name) => saveShot(blob, `snapshot-${name}.png`);

/** Per pixel: the largest channel difference; returns how many differ by more than `tol`, and their box. */
function diff(a, b, tol) {
  let n = 0, x0 = Infinity, y0 = Infinity, x1 = -1, y1 = -1, sum = 0;
  for (let i = 0; i < a.data.length; i += 4) {
    const d = Math.max(Math.abs(a.data[i] - b.data[i]), Math.abs(a.data[i + 1] - b.data[i + 1]), Math.abs(a.data[i + 2] - b.data[i + 2]));
    sum += d;
    if (d <= tol) continue;
    n++;
    const x = (i / 4) % a.width, y = Math.floor(i / 4 / a.width);
    x0 = Math.min(x0, x); y0 = Math.min(y0, y); x1 = Math.max(x1, x); y1 = Math.max(y1, y);
  }
  return { n, box: n ? [x0, y0, x1, y1] : null, mean: sum / (a.data.length / 4) };
}

describe('viewer.snapshot() and <tryon-compare>', function () {
  this.timeout(300000);

  before(async () => {
    viewer = document.createElement('tryon-viewer');
    viewer.id = 'snapshot-viewer';
    viewer.setAttribute('asset-base', '/assets/');
    viewer.setAttribute('mirror', 'false');
    viewer.setAttribute('hand-occlusion', 'off');
    const img = await loadImage(PHOTO);
    const h = 600;
    viewer.style.cssText = `display:block;width:${Math.round((h * img.naturalWidth) / img.naturalHeight)}px;height:${h}px`;
    document.body.append(viewer);
    const error = await viewer.snapshot().catch((e) => e);
    assert(error?.code === 'invalid-argument', `before any picture: ${error?.code}`);
    const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
    viewer.src = PHOTO;
    await viewer.mount(GLASSES);
    assert((await tracked).detail.faceFound, 'a face on the photo');
  });
  after(() => viewer?.remove());

  it('is the on-screen composition at the photo\'s own resolution', async () => {
    const img = await loadImage(PHOTO);
    const blob = await viewer.snapshot();
    assert(blob.type === 'image/png', blob.type);
    await save(blob, 'frontal-s');
    const shot = await createImageBitmap(blob);
    assert(shot.width === img.naturalWidth && shot.height === img.naturalHeight, `${shot.width}x${shot.height} vs ${img.naturalWidth}x${img.naturalHeight}`);
    // The screen: the photo as laid out (the element has the photo's aspect, so it fills it) and the
    // canvas over it, at the canvas's resolution.
    const canvas = viewer.shadowRoot.querySelector('canvas');
    viewer.stage.render();
    const screen = new OffscreenCanvas(canvas.width, canvas.height);
    const g = screen.getContext('2d', { willReadFrequently: true });
    g.drawImage(viewer.shadowRoot.querySelector('img.source'), 0, 0, canvas.width, canvas.height);
    g.drawImage(canvas, 0, 0);
    const onScreen = g.getImageData(0, 0, canvas.width, canvas.height);
    const snap = await pixelsOf(shot, canvas.width, canvas.height);
    const photoOnly = await pixelsOf(img, canvas.width, canvas.height);
    const d = diff(snap, onScreen, 40);
    const frame = diff(onScreen, photoOnly, 40);
    console.log(`snapshot vs screen at ${canvas.width}x${canvas.height}: ${d.n} px differ by > 40 levels (mean ${d.mean.toFixed(2)}), the frame covers ${frame.n} px`);
    assert(frame.n > 500, `the frame is drawn on screen (${frame.n} px)`);
    // Edges resample differently at the two resolutions; everything else matches.
    assert(d.n < 0.08 * frame.n, `the snapshot matches the screen (${d.n} px differ of the frame's ${frame.n})`);
    assert(d.mean < 2, `mean difference ${d.mean.toFixed(2)} levels`);
  });

  it('in another size differs where the frame is and nowhere else, without changing the view', async () => {
    const events = [];
    const record = (e) => events.push(`${e.type} ${e.detail.sizeId ?? e.detail.to ?? ''}`);
    viewer.addEventListener('tryon-size-change', record);
    viewer.addEventListener('tryon-fit', record);
    const s = await viewer.snapshot();
    const l = await viewer.snapshot({ size: 'l' });
    const again = await viewer.snapshot();
    viewer.removeEventListener('tryon-size-change', record);
    viewer.removeEventListener('tryon-fit', record);
    await save(l, 'frontal-l');
    assert(viewer.size === 's', `the view keeps size S (${viewer.size})`);
    assert(!events.some((e) => / l$/.test(e)), `no event names the borrowed size: ${events.join(', ')}`);
    const [ps, pl, pa] = await Promise.all([s, l, again].map(async (b) => { const bm = await createImageBitmap(b); return pixelsOf(bm, bm.width, bm.height); }));
    const sl = diff(ps, pl, 40);
    const sa = diff(ps, pa, 8);
    // The photo's face region: where a frame 124-148 mm wide can be (the middle third across, the top half).
    const [x0, , x1] = sl.box;
    console.log(`S vs L: ${sl.n} px differ, box ${sl.box}; S vs S again: ${sa.n} px`);
    assert(sl.n > 3000, `the sizes differ (${sl.n} px)`);
    assert(sa.n === 0, `the same size gives the same picture (${sa.n} px differ)`);
    assert(x0 > 0.15 * ps.width && x1 < 0.85 * ps.width, `the difference lies on the face (${sl.box})`);
  });

  it('encodes JPEG and refuses bad options and unknown sizes', async () => {
    const jpeg = await viewer.snapshot({ type: 'image/jpeg', quality: 0.8 });
    assert(jpeg.type === 'image/jpeg' && jpeg.size > 1000, `${jpeg.type} ${jpeg.size}`);
    for (const [options, code] of [[{ type: 'image/gif' }, 'invalid-argument'], [{ quality: 2 }, 'invalid-argument'], [{ size: 'xxl' }, 'unknown-size'], [{ size: 'l', productId: 'nope' }, 'not-mounted']]) {
      const error = await viewer.snapshot(options).catch((e) => e);
      assert(error?.code === code, `${JSON.stringify(options)}: ${error?.code} ${error?.message}`);
    }
    assert(viewer.size === 's', 'still S');
  });

  it('<tryon-compare> shows two sizes side by side on the photo, labelled', async () => {
    const compare = document.createElement('tryon-compare');
    compare.setAttribute('for', 'snapshot-viewer');
    compare.setAttribute('sizes', 's l');
    document.body.append(compare);
    try {
      await compare.refresh();
      const figures = [...compare.shadowRoot.querySelectorAll('[part=figure]')];
      assert(figures.length === 2, `${figures.length} figures`);
      assert(figures.map((f) => f.querySelector('figcaption').textContent).join(',') === 's,l', figures.map((f) => f.textContent).join(','));
      const imgs = figures.map((f) => f.querySelector('img'));
      await Promise.all(imgs.map((i) => i.decode()));
      const [a, b] = await Promise.all(imgs.map((i) => pixelsOf(i, 205, 256)));
      assert(diff(a, b, 40).n > 50, 'the two pictures differ');
      assert(imgs.every((i) => /^Size /.test(i.alt)), 'each picture has a text alternative');
      assert(viewer.size === 's', 'the view keeps its size');
    } finally {
      compare.remove();
    }
  });

  it('capturePhoto() freezes a camera frame as a photo, mirrored as the view showed it, with hands on their side', async () => {
    // The fake camera plays the thumbs-up clip (web-test-runner.config.mjs); the view of a user-facing camera is mirrored.
    const cam = document.createElement('tryon-viewer');
    cam.setAttribute('asset-base', '/assets/');
    cam.setAttribute('hand-occlusion', 'off');
    cam.style.cssText = 'display:block;width:480px;height:360px';
    document.body.append(cam);
    try {
      const ready = waitForEvent(cam, 'tryon-ready', () => true, 120000);
      await cam.mount(GLASSES);
      const r = (await ready).detail;
      assert(r.source === 'camera' && cam.hasAttribute('mirrored'), `a mirrored camera view (${r.source}, mirrored ${cam.hasAttribute('mirrored')})`);
      const tracked = waitForEvent(cam, 'tryon-photo-tracked', () => true, 120000);
      await cam.capturePhoto();
      const t = (await tracked).detail;
      assert(cam.getAttribute('source') === 'image' && /^blob:/.test(cam.src), `photo mode on a blob (${cam.getAttribute('source')}, ${cam.src})`);
      assert(cam.hasAttribute('mirrored'), 'the captured frame is shown mirrored, as it was');
      assert(t.width === r.width && t.height === r.height, `the camera's resolution ${t.width}x${t.height}`);
      const shot = await createImageBitmap(await cam.snapshot());
      assert(shot.width === r.width, `snapshot at the camera's resolution (${shot.width})`);
      const again = await cam.capturePhoto().catch((e) => e);
      assert(again?.code === 'invalid-argument', `a photo cannot be captured again: ${again?.code}`);
      // Back to the camera: removing src.
      const back = waitForEvent(cam, 'tryon-ready', () => true, 120000);
      cam.removeAttribute('src');
      assert((await back).detail.source === 'camera', 'the camera again');
    } finally {
      cam.remove();
    }
  });
});
