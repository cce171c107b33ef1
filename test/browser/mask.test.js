// The face mask on real photos (real MediaPipe, real WebGL through <tryon-viewer> in photo mode): it covers
// the nose and the mouth and leaves the eyes free on every sample face photo, its lower edge follows the chin
// when the jaw drops, and a texture in the canonical UV layout lands where the layout says. The references
// are MediaPipe's own landmarks of each image (not the mask's geometry) and, for the texture, the canonical
// model's UV numbers copied here from canonical_face_model.obj. Screenshots go to /tmp/shots/mask-*.png.
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { mjpegFrames } from './helpers/real-clips.js';
import { page, until } from './helpers/pages.js';
import { drawnCount, saveShot as savePng, screenshot } from './helpers/viewer.js';

const FACES = '/assets/media/faces/';
// Obama's photo last: the jaw test starts from it (tryOn does not track the photo on show again).
const PHOTOS = [
  'business-person.png', 'face_dim_darkbg_videoframe.jpg', 'face_frontal_biden_pd.jpg', 'face_frontal_earrings_facepaint_cc0.png',
  'face_glasses_beard_hat_pexels.jpeg', 'face_glasses_lowres115_cc0.png', 'face_threequarter_backlit_cc0.png',
  'faces_group_threequarter_glasses_pexels.jpeg', 'face_frontal_obama_pd.jpg',
];
const CLIP = '/assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg';

const maskSpec = (material = {}, sizes = [{ id: 'M' }]) => ({ type: 'mask', id: 'mask-test', units: 'mm', sizes, material: { color: '#3b7dd8', ...material } });
/** The M mask most tests wear (one object: the shared viewer mounts it once). */
const MASK_M = maskSpec();

/**
 * One viewer for the whole file (one tracking worker, one model load): each call shows `url` at the image's
 * aspect, 800 px tall (the image maps onto the canvas by one scale), mounts `spec` when given, and waits
 * until the photo is tracked (`tryon-photo-tracked`). Each image goes in as a fresh object URL; a photo's
 * URL that is on show already with `spec` is not tracked again. `trackedOn` keeps the last frame state of
 * each photo URL (and the spec it was tracked with).
 */
let shared = null;
const trackedOn = new Map();
async function tryOn(url, spec, width, height) {
  if (shared?.__shown === url && shared.__maskSpec === spec && spec) return { viewer: shared, tracked: !!shared.frameState?.face };
  if (!shared) {
    shared = document.createElement('tryon-viewer');
    shared.setAttribute('asset-base', '/assets/');
    shared.setAttribute('mirror', 'false');
    // Hand occlusion has its own test (hand-occlusion.test.js); off here, where the hand landmarker would
    // only add its time to every tracked frame.
    shared.setAttribute('hand-occlusion', 'off');
    document.body.append(shared);
  }
  const viewer = shared;
  const h = 800;
  viewer.style.cssText = `display:block;width:${Math.round((h * width) / height)}px;height:${h}px`;
  const blobUrl = url.startsWith('blob:') ? url : URL.createObjectURL(await (await fetch(url)).blob());
  viewer.src = blobUrl;
  if (spec && viewer.__maskSpec !== spec) {
    await viewer.mount(spec);
    viewer.__maskSpec = spec;
  }
  // Registered after the mount, which tracks the still again: the event is that of every frame with `spec` on.
  const detail = (await waitForEvent(viewer, 'tryon-photo-tracked', (e) => e.detail.src === blobUrl, 120000)).detail;
  viewer.__shown = url;
  // The layout follows the new size on the next animation frames.
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  const ok = detail.faceFound && !!viewer.frameState?.face;
  if (ok) trackedOn.set(url, { spec: viewer.__maskSpec, frame: viewer.frameState });
  return { viewer, tracked: ok };
}

const canvasOf = (viewer) => viewer.shadowRoot.querySelector('canvas');

/** The canvas's RGBA after a fresh render (the stage draws only the mask: the occluders write depth only). */
function render(viewer) {
  viewer.stage.render();
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

/** MediaPipe landmark `id` in canvas pixels (continuous coordinates: pixel i spans [i, i + 1)). */
function landmark(viewer, imageWidth, id) {
  const s = canvasOf(viewer).width / imageWidth;
  const p = viewer.frameState.face.landmarks[id];
  return { x: (p.x + 0.5) * s, y: (p.y + 0.5) * s };
}

const drawn = (img, x, y) => x >= 0 && y >= 0 && x < img.width && y < img.height && img.data[(y * img.width + x) * 4 + 3] > 128;

/** Fraction of the disc (centre, radius r, canvas px) drawn by the mask. */
function coverage(img, c, r) {
  let n = 0, hit = 0;
  for (let y = Math.floor(c.y - r); y <= c.y + r; y++) {
    for (let x = Math.floor(c.x - r); x <= c.x + r; x++) {
      if ((x + 0.5 - c.x) ** 2 + (y + 0.5 - c.y) ** 2 > r * r) continue;
      n++;
      if (drawn(img, x, y)) hit++;
    }
  }
  return hit / n;
}

/** The mask's lowest drawn pixel below the mouth in the chin's column (+/- 2 px), canvas px; NaN if none. */
function lowerEdge(img, chin, mouth) {
  let edge = NaN;
  for (let dx = -2; dx <= 2; dx++) {
    const x = Math.round(chin.x) + dx;
    let y = Math.round(mouth.y);
    if (!drawn(img, x, y)) continue;
    while (drawn(img, x, y + 1)) y++;
    edge = Number.isNaN(edge) ? y + 1 : Math.max(edge, y + 1);
  }
  return edge;
}

/** The photo under the canvas to /tmp/shots/mask-<name>.png. */
const saveShot = (viewer, image, name) => screenshot(viewer, image, `mask-${name}.png`, () => viewer.stage.render());

const NOSE_AND_MOUTH = { 'nose tip': 1, 'upper lip': 0, 'lips (upper inner)': 13, 'lips (lower inner)': 14, 'lower lip': 17, 'mouth corner right': 61, 'mouth corner left': 291 };
const EYES = { 'right eye outer': 33, 'right eye inner': 133, 'left eye outer': 263, 'left eye inner': 362, 'right lower lid': 145, 'left lower lid': 374 };

describe('mask: covers nose and mouth, leaves the eyes', function () {
  this.timeout(600000);

  it('on every sample face photo where a face is tracked', async () => {
    const rows = [];
    let tracked = 0;
    for (const file of PHOTOS) {
      const img = await loadImage(FACES + file);
      const { viewer, tracked: ok } = await tryOn(FACES + file, MASK_M, img.naturalWidth, img.naturalHeight);
      if (!ok) { rows.push(`${file}: no face tracked`); continue; }
      tracked++;
      const pixels = render(viewer);
      const lm = (id) => landmark(viewer, img.naturalWidth, id);
      const faceHeight = Math.hypot(lm(10).x - lm(152).x, lm(10).y - lm(152).y);
      // Discs of 2.5 % of the face height (about 4.5 mm): the point and its immediate surroundings.
      const r = Math.max(2, 0.025 * faceHeight);
      const cover = Object.entries(NOSE_AND_MOUTH).map(([name, id]) => [name, coverage(pixels, lm(id), r)]);
      const eyes = Object.entries(EYES).map(([name, id]) => [name, coverage(pixels, lm(id), r)]);
      rows.push(`${file}: face ${faceHeight.toFixed(0)} px, r ${r.toFixed(1)} px; covered ${cover.map(([n, c]) => `${n} ${(c * 100).toFixed(0)}%`).join(', ')}; eyes ${eyes.map(([n, c]) => `${(c * 100).toFixed(0)}%`).join(' ')}`);
      await saveShot(viewer, img, file.replace(/\.[a-z]+$/, ''));
      for (const [name, c] of cover) assert(c >= 0.95, `${file}: the mask covers the ${name} (${(c * 100).toFixed(1)} % of the disc)`);
      for (const [name, c] of eyes) assert(c === 0, `${file}: the mask leaves the ${name} free (${(c * 100).toFixed(1)} % of the disc drawn)`);
    }
    console.log(`mask coverage:\n  ${rows.join('\n  ')}`);
    assert(tracked >= 7, `a face is tracked on most sample photos (${tracked} of ${PHOTOS.length})`);
  });
});

/**
 * A copy of the photo with the jaw dropped by `drop` px: below the lip line, across the jaw (a smooth bump
 * in x that is 0 at the face outline), pixels move down, and the opening between the lips is painted as a
 * dark mouth. Only the warp's parameters come from a first MediaPipe run; what is measured afterwards is
 * MediaPipe's own landmarks on the warped image.
 */
async function openMouth(img, lm, drop) {
  const W = img.naturalWidth, H = img.naturalHeight;
  const src = new OffscreenCanvas(W, H).getContext('2d', { willReadFrequently: true });
  src.drawImage(img, 0, 0);
  const a = src.getImageData(0, 0, W, H);
  const out = new ImageData(W, H);
  const lip = (lm[13].y + lm[14].y) / 2, mid = (lm[61].x + lm[291].x) / 2, halfMouth = (lm[291].x - lm[61].x) / 2;
  const left = lm[234].x, right = lm[454].x, halfJaw = (right - left) / 2, jawMid = (left + right) / 2;
  const chin = lm[152].y, neckEnd = chin + 2.5 * drop;
  for (let y = 0; y < H; y++) {
    for (let x = 0; x < W; x++) {
      const u = Math.min(1, Math.abs(x - jawMid) / halfJaw);
      const hx = u < 0.55 ? 1 : Math.max(0, Math.cos(((u - 0.55) / 0.45) * (Math.PI / 2))) ** 2;
      // Full drop from the lip line to the chin, back to none at the neck's end.
      const sy = y < lip ? 0 : y < lip + drop ? (y - lip) / drop : y < chin + drop ? 1 : Math.max(0, 1 - (y - chin - drop) / (neckEnd - chin - drop));
      const d = drop * hx * sy;
      const ys = Math.min(H - 1, Math.max(0, Math.round(y - d)));
      const o = (y * W + x) * 4, s = (ys * W + x) * 4;
      // The opening: between the lips, inside the mouth's width (an ellipse).
      const ex = (x - mid) / (halfMouth * 0.85), ey = (y - (lip + d / 2)) / Math.max(1, d / 2);
      if (y >= lip && ex * ex + ey * ey < 1 && d > 2) {
        out.data[o] = 45; out.data[o + 1] = 12; out.data[o + 2] = 14; out.data[o + 3] = 255;
      } else {
        out.data[o] = a.data[s]; out.data[o + 1] = a.data[s + 1]; out.data[o + 2] = a.data[s + 2]; out.data[o + 3] = 255;
      }
    }
  }
  const c = new OffscreenCanvas(W, H);
  c.getContext('2d').putImageData(out, 0, 0);
  return URL.createObjectURL(await c.convertToBlob({ type: 'image/png' }));
}

describe('mask: deforms with the face', function () {
  this.timeout(600000);

  it('its lower edge follows the chin (landmark 152) when the jaw drops', async () => {
    // No sample clip opens its mouth (the lip gap 13-14 stays under 1.5 px of a 213 px face through
    // face_thumbsup_dim, and the squats clip's face is 75 px), so the open mouth is made from a photo.
    const url = `${FACES}face_frontal_obama_pd.jpg`;
    const img = await loadImage(url);
    const closed = await tryOn(url, MASK_M, img.naturalWidth, img.naturalHeight);
    assert(closed.tracked, 'face tracked on the closed-mouth photo');
    const imgLm = closed.viewer.frameState.face.landmarks.map((p) => ({ x: p.x + 0.5, y: p.y + 0.5 }));
    const faceHeight = Math.hypot(imgLm[10].x - imgLm[152].x, imgLm[10].y - imgLm[152].y);
    const measure = (v, image) => {
      const pixels = render(v.viewer);
      const chin = landmark(v.viewer, image.naturalWidth, 152), mouth = landmark(v.viewer, image.naturalWidth, 14);
      const lips = Math.hypot(landmark(v.viewer, image.naturalWidth, 13).x - mouth.x, landmark(v.viewer, image.naturalWidth, 13).y - mouth.y);
      // The rigid canonical model's chin (FaceState.points[152]) projected: what a mask that did not deform would follow.
      const k = v.viewer.frameState.intrinsics, p = v.viewer.frameState.face.points[152];
      const s = canvasOf(v.viewer).width / image.naturalWidth;
      const rigidChin = ((k.fy * p.y) / p.z + k.cy + 0.5) * s;
      return { edge: lowerEdge(pixels, chin, mouth), chin: chin.y, lips, rigidChin, mouthCover: coverage(pixels, mouth, 0.025 * faceHeight * s) };
    };
    const before = measure(closed, img);
    await saveShot(closed.viewer, img, 'jaw-closed');
    const openUrl = await openMouth(img, imgLm, Math.round(0.12 * faceHeight));
    const openImg = await loadImage(openUrl);
    const open = await tryOn(openUrl, MASK_M, openImg.naturalWidth, openImg.naturalHeight);
    assert(open.tracked, 'face tracked on the open-mouth photo');
    const after = measure(open, openImg);
    await saveShot(open.viewer, openImg, 'jaw-open');
    URL.revokeObjectURL(openUrl);
    const chinMove = after.chin - before.chin, edgeMove = after.edge - before.edge, rigidMove = after.rigidChin - before.rigidChin;
    console.log(`jaw: lips apart ${before.lips.toFixed(1)} -> ${after.lips.toFixed(1)} px; chin 152 moved ${chinMove.toFixed(1)} px, the mask's lower edge ${edgeMove.toFixed(1)} px (edge - chin ${(before.edge - before.chin).toFixed(1)} -> ${(after.edge - after.chin).toFixed(1)} px), the rigid model's chin ${rigidMove.toFixed(1)} px; mouth covered ${(after.mouthCover * 100).toFixed(0)} %`);
    assert(after.lips > before.lips + 10, `MediaPipe sees the mouth open (${before.lips.toFixed(1)} -> ${after.lips.toFixed(1)} px)`);
    assert(chinMove > 15, `the chin drops (${chinMove.toFixed(1)} px)`);
    assert(Math.abs(edgeMove - chinMove) <= 3, `the mask's lower edge follows the chin: ${edgeMove.toFixed(1)} px vs ${chinMove.toFixed(1)} px`);
    assert(after.mouthCover >= 0.95, 'the open mouth stays covered');
  });

  it('on a real clip, its lower edge keeps its place under the chin as the head moves', async () => {
    const frames = await mjpegFrames(CLIP);
    const rows = [];
    const offsets = [];
    for (const k of [0, 60, 120, 180, 228]) {
      const blob = new Blob([frames[k]], { type: 'image/jpeg' });
      const url = URL.createObjectURL(blob);
      const bmp = await createImageBitmap(blob);
      const v = await tryOn(url, MASK_M, bmp.width, bmp.height);
      assert(v.tracked, `face tracked in frame ${k}`);
      const pixels = render(v.viewer);
      const chin = landmark(v.viewer, bmp.width, 152), mouth = landmark(v.viewer, bmp.width, 14);
      const edge = lowerEdge(pixels, chin, mouth);
      const faceHeight = Math.hypot(landmark(v.viewer, bmp.width, 10).x - chin.x, landmark(v.viewer, bmp.width, 10).y - chin.y);
      // The wrap under the chin is a fixed length in mm: its image height scales with the face.
      offsets.push((edge - chin.y) / faceHeight);
      rows.push(`frame ${k}: chin ${chin.x.toFixed(0)},${chin.y.toFixed(0)} px, edge ${edge} px, face ${faceHeight.toFixed(0)} px, ${v.viewer.frameState.hands.length} hand(s) tracked`);
      if (k === 120) await saveShot(v.viewer, bmp, 'clip-frame-120');
      URL.revokeObjectURL(url);
    }
    const spread = Math.max(...offsets) - Math.min(...offsets);
    console.log(`clip ${CLIP}:\n  ${rows.join('\n  ')}\n  (edge - chin) / face height: ${offsets.map((o) => o.toFixed(3)).join(' ')}`);
    // 0.015 of a 380 px face: under 6 px at this 800 px tall canvas (1.6 x the clip's 480 px).
    assert(spread < 0.015, `the lower edge stays at the same place under the chin (spread ${(spread * 100).toFixed(2)} % of the face height)`);
  });
});

describe('mask: a texture in the canonical UV layout', function () {
  this.timeout(300000);

  it('puts the layout\'s mouth on the mouth', async () => {
    // A white texture with a red disc at the canonical UV of the lips (landmarks 13 and 14: u 0.500, v 0.3077
    // and 0.3047 in canonical_face_model.obj; v up), 0.02 in radius.
    const n = 512;
    const c = new OffscreenCanvas(n, n);
    const ctx = c.getContext('2d');
    ctx.fillStyle = '#ffffff';
    ctx.fillRect(0, 0, n, n);
    ctx.fillStyle = '#ff0000';
    ctx.beginPath();
    ctx.arc(0.5 * n, (1 - 0.3062) * n, 0.02 * n, 0, 2 * Math.PI);
    ctx.fill();
    const url = URL.createObjectURL(await c.convertToBlob({ type: 'image/png' }));
    const photo = `${FACES}face_frontal_biden_pd.jpg`;
    const img = await loadImage(photo);
    const v = await tryOn(photo, maskSpec({ texture: url, color: '#ffffff' }), img.naturalWidth, img.naturalHeight);
    assert(v.tracked, 'face tracked');
    const pixels = render(v.viewer);
    let sx = 0, sy = 0, count = 0;
    for (let i = 0; i < pixels.data.length; i += 4) {
      const [r, g, b, a] = [pixels.data[i], pixels.data[i + 1], pixels.data[i + 2], pixels.data[i + 3]];
      if (a > 128 && r > 90 && r > 2.2 * g && r > 2.2 * b) { sx += (i / 4) % pixels.width + 0.5; sy += Math.floor(i / 4 / pixels.width) + 0.5; count++; }
    }
    const lips = { x: (landmark(v.viewer, img.naturalWidth, 13).x + landmark(v.viewer, img.naturalWidth, 14).x) / 2, y: (landmark(v.viewer, img.naturalWidth, 13).y + landmark(v.viewer, img.naturalWidth, 14).y) / 2 };
    const faceHeight = Math.hypot(landmark(v.viewer, img.naturalWidth, 10).x - landmark(v.viewer, img.naturalWidth, 152).x, landmark(v.viewer, img.naturalWidth, 10).y - landmark(v.viewer, img.naturalWidth, 152).y);
    await saveShot(v.viewer, img, 'texture-uv');
    URL.revokeObjectURL(url);
    assert(count > 30, `the red disc is drawn (${count} px)`);
    const off = Math.hypot(sx / count - lips.x, sy / count - lips.y);
    console.log(`texture: red disc ${count} px, centroid ${(sx / count).toFixed(1)},${(sy / count).toFixed(1)} vs lips ${lips.x.toFixed(1)},${lips.y.toFixed(1)}: ${off.toFixed(1)} px (face ${faceHeight.toFixed(0)} px)`);
    assert(off < 0.03 * faceHeight, `the layout's lips land on the lips (${off.toFixed(1)} px off, face ${faceHeight.toFixed(0)} px)`);
  });
});

describe('mask: per-frame cost', function () {
  this.timeout(300000);

  it('updates (lift, blend, normals, smoothing, fit) in well under the 2 ms frame budget', async () => {
    const photo = `${FACES}face_frontal_obama_pd.jpg`;
    // The photo's frame state with the M mask: as tracked earlier in the file, or tracked now.
    let frame = trackedOn.get(photo)?.spec === MASK_M ? trackedOn.get(photo).frame : null;
    if (!frame) {
      const img = await loadImage(photo);
      const v = await tryOn(photo, MASK_M, img.naturalWidth, img.naturalHeight);
      assert(v.tracked, 'face tracked');
      frame = v.viewer.frameState;
    }
    // The built entry (dist/mask.js), driven directly with the tracked frame state.
    const plugin = (await import('/dist/mask.js')).default;
    const product = plugin.validate(maskSpec());
    const instance = await plugin.create(product, { resolveAsset: (p) => p, signal: new AbortController().signal });
    await instance.setSize('M');
    for (let i = 0; i < 50; i++) instance.update(frame);
    // Batches of 25 frames (the page's clock is coarse): per-frame time of each of 40 batches.
    const times = [];
    for (let b = 0; b < 40; b++) {
      const t0 = performance.now();
      for (let i = 0; i < 25; i++) instance.update(frame);
      times.push((performance.now() - t0) / 25);
    }
    times.sort((a, b) => a - b);
    const median = times[20], p95 = times[38];
    const mesh = instance.group.getObjectByName('mask');
    console.log(`mask update: median ${(median * 1000).toFixed(0)} us, p95 ${(p95 * 1000).toFixed(0)} us per frame (${mesh.geometry.attributes.position.count} vertices, ${mesh.geometry.index.count / 3} triangles)`);
    instance.dispose();
    assert(p95 < 2, `p95 ${p95.toFixed(3)} ms per frame`);
  });
});

describe('mask: sizes are physical', function () {
  this.timeout(300000);

  it('a child mask on an adult face covers less of the cheeks than M, and L more', async () => {
    const photo = `${FACES}face_frontal_biden_pd.jpg`;
    const img = await loadImage(photo);
    const spec = maskSpec({}, [{ id: 'child' }, { id: 'M' }, { id: 'L' }]);
    const v = await tryOn(photo, spec, img.naturalWidth, img.naturalHeight);
    assert(v.tracked, 'face tracked');
    const fits = [];
    v.viewer.addEventListener('tryon-fit', (e) => fits.push(e.detail));
    const widths = {};
    for (const id of ['child', 'M', 'L']) {
      if (v.viewer.size === id) {
        // The size on show (the spec's first): the photo is tracked with it already, its fit report is final.
        fits.length = 0;
        fits.push(v.viewer.fitReport);
      } else {
        // setSize tracks the photo again: its fit events come with it.
        const done = waitForEvent(v.viewer, 'tryon-photo-tracked', () => true, 60000);
        fits.length = 0;
        await v.viewer.setSize(id);
        await done;
      }
      const pixels = render(v.viewer);
      // The drawn width across the row of the upper lip (landmark 0): mask pixels in that row.
      const row = Math.round(landmark(v.viewer, img.naturalWidth, 0).y);
      let n = 0;
      for (let x = 0; x < pixels.width; x++) if (drawn(pixels, x, row)) n++;
      const f = fits[fits.length - 1];
      widths[id] = { px: n, fit: f?.fit, recommended: f?.recommendedSize, face: f?.measures?.faceWidth, takes: f?.measures?.fittingWidth };
      await saveShot(v.viewer, img, `size-${id}`);
    }
    v.viewer.remove();
    console.log(`sizes on ${photo}: ${Object.entries(widths).map(([id, w]) => `${id} ${w.px} px wide (${w.fit}, recommends ${w.recommended}; face ${w.face?.toFixed(1)} mm takes ${w.takes?.toFixed(1)} mm)`).join('; ')}`);
    assert(widths.child.px < widths.M.px - 4, `child (${widths.child.px} px) narrower than M (${widths.M.px} px)`);
    assert(widths.M.px < widths.L.px, `M (${widths.M.px} px) narrower than L (${widths.L.px} px)`);
    assert(widths.child.fit === 'small', `the child mask is small on an adult face (${widths.child.fit})`);
    assert(widths.M.recommended === widths.L.recommended && widths.M.recommended === widths.child.recommended, 'one recommended size whatever the size shown');
  });
});

describe('mask: the demo shop', function () {
  this.timeout(300000);
  // The page has its own viewer: the file's one goes (a live viewer renders on every display frame).
  before(() => {
    shared?.remove();
    shared = null;
  });

  /** Pixels the viewer's canvas draws (the mask: the occluders write depth only). */
  const drawnPixels = (viewer) => drawnCount(viewer);

  it('lists the masks, and a mask page tries one on a sample photo and on the camera', async () => {
    const shop = await page('/examples/index.html');
    const cards = await until('the mask cards', () => shop.contentDocument.querySelectorAll('#mask-grid .card').length, 20000);
    assert(cards === 2, `two mask cards in the shop (${cards})`);
    shop.remove();

    const product = await page('/examples/product.html?id=dots-mask');
    const doc = product.contentDocument;
    const rows = await until('the size table', () => doc.querySelectorAll('#size-table tbody tr').length, 20000);
    assert(rows === 3, `the size table lists S, M, L (${rows})`);
    assert(doc.querySelector('#size-table tbody tr td').textContent === '160 mm', `S is 160 mm wide (${doc.querySelector('#size-table tbody tr td').textContent})`);
    doc.getElementById('start-photo').click();
    const viewer = doc.getElementById('viewer');
    await until('a face on the sample photo', () => viewer.frameState?.face, 60000);
    await new Promise((r) => setTimeout(r, 2500));
    const onPhoto = drawnPixels(viewer);
    const hint = await until('the fit advice', () => doc.getElementById('fit-hint').textContent, 20000);
    console.log(`demo (sample photo): ${onPhoto} mask pixels; fit: "${hint}", face breadth ${doc.getElementById('fit-face').textContent}, mask ${doc.getElementById('fit-frame').textContent}, takes ${doc.getElementById('fit-diff').textContent}`);
    assert(onPhoto > 2000, `the printed mask is drawn on the sample photo (${onPhoto} px)`);
    // The page's photo under the canvas, for the screenshot.
    const shot = async (name) => {
      const canvas = viewer.shadowRoot.querySelector('canvas');
      const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
      // The source as the viewer shows it (object-fit cover, mirrored by CSS when the host is [mirrored]).
      const camera = doc.getElementById('st-source').textContent.startsWith('camera');
      const media = viewer.shadowRoot.querySelector(camera ? 'video' : 'img.source');
      const iw = media.videoWidth || media.naturalWidth, ih = media.videoHeight || media.naturalHeight;
      const k = Math.max(canvas.width / iw, canvas.height / ih);
      ctx.save();
      if (viewer.hasAttribute('mirrored')) { ctx.translate(canvas.width, 0); ctx.scale(-1, 1); }
      ctx.drawImage(media, (canvas.width - iw * k) / 2, (canvas.height - ih * k) / 2, iw * k, ih * k);
      ctx.restore();
      viewer.stage.render();
      ctx.drawImage(canvas, 0, 0);
      await savePng(ctx.canvas, `mask-${name}.png`);
    };
    await shot('demo-polka-photo');
    // The fake camera (web-test-runner.config.mjs: face_thumbsup_dim) through the page's camera button.
    doc.getElementById('use-camera').hidden ? doc.getElementById('start-camera').click() : doc.getElementById('use-camera').click();
    await until('a face on the camera', () => viewer.frameState?.face && doc.getElementById('st-source').textContent.startsWith('camera'), 60000);
    await new Promise((r) => setTimeout(r, 2500));
    const onCamera = drawnPixels(viewer);
    console.log(`demo (camera): ${onCamera} mask pixels; source ${doc.getElementById('st-source').textContent}`);
    await shot('demo-polka-camera');
    assert(onCamera > 2000, `the mask is drawn on the camera image (${onCamera} px)`);
    product.remove();
  });
});
