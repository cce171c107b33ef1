// Fit advice on real footage and photos, through the whole viewer (worker, MediaPipe, light normalisation,
// prior intrinsics, iris scale, fit report, size picker).
//
// 1. Resolution: frames of one clip (mediapipe-samples gesture_recognizer test_video.mp4, 1280x720; a
//    woman facing the camera, no hand in front of her face at the chosen times) are drawn at test time
//    onto canvases of 640x480 (centre crop 960x720, then scaled, as the fake-camera clip was made),
//    1280x720 and 1920x1080, and each is shown to a <tryon-viewer> as a still. Face width and PD must agree
//    within 2 % across the three. The 640x480 crop has a narrower field of view than the prior intrinsics
//    assume (the prior takes the same horizontal FOV for every image), so the viewer is told the clip's
//    camera for each version: the same K scaled and cropped as the pixels were (a shop's calibrated camera
//    does the same through the stored profile). The still is also shown with the prior (printed, not
//    asserted: the prior cannot know a crop's FOV). Besides the end-to-end 2 %, the test splits the chain:
//    MediaPipe's landmarks in source pixels, the iris scale (modelScale) and the width per unit of scale,
//    so a failure says which part moved with the resolution.
//    One viewer serves every image: a faceless frame between images makes MediaPipe's VIDEO-mode tracker
//    detect afresh, and each image gets a fresh mount (an empty fit window).
// 2. Every sample face photo gets plausible advice for a mid-size frame (137 mm): a verdict, a sentence
//    without a double-digit "narrower", and a recommended size within one step of the middle one.
// 3. <tryon-size-picker> marks the recommended size (attribute, part and text).
import '/dist/define.js';
import { measureFace } from '/dist/glasses.js';
import { assert } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import { loadImage } from './helpers/images.js';

const CLIP = '/assets/media/video/src/mediapipe-samples_gesture_recognizer_test_video.mp4';
const STILL = '/assets/media/faces/face_dim_darkbg_videoframe.jpg';
const CLIP_TIMES = [0.2, 1.1];
const PHOTOS = [
  'business-person.png', 'face_dim_darkbg_videoframe.jpg', 'face_frontal_biden_pd.jpg', 'face_frontal_earrings_facepaint_cc0.png',
  'face_frontal_obama_pd.jpg', 'face_glasses_beard_hat_pexels.jpeg', 'face_glasses_lowres115_cc0.png',
  'face_threequarter_backlit_cc0.png', 'faces_group_threequarter_glasses_pexels.jpeg',
];
// The clip's camera at 1280x720 is unknown; any fixed K is fine for a consistency test, as long as every
// version gets the same camera transformed like its pixels. 60 degrees horizontal FOV.
const K1280 = { fx: 1108.5, fy: 1108.5, cx: 640, cy: 360, width: 1280, height: 720 };
const VERSIONS = [
  { name: '640x480', width: 640, height: 480, crop: { x: 160, y: 0, w: 960, h: 720 } },
  { name: '1280x720', width: 1280, height: 720, crop: { x: 0, y: 0, w: 1280, h: 720 } },
  { name: '1920x1080', width: 1920, height: 1080, crop: { x: 0, y: 0, w: 1280, h: 720 } },
];

/** The K of a version: the 1280x720 camera cropped and scaled like the pixels (pixel centres at integers). */
function versionK(v) {
  const s = v.width / v.crop.w;
  const cx = (K1280.cx + 0.5 - v.crop.x) * s - 0.5;
  const cy = (K1280.cy + 0.5 - v.crop.y) * s - 0.5;
  return { fx: K1280.fx * s, fy: K1280.fy * s, cx, cy, width: v.width, height: v.height };
}

const SIZES = [
  { id: '129', label: 'S', lensWidth: 48, bridgeWidth: 18, templeLength: 140, frameWidth: 129, lensHeight: 38 },
  { id: '133', label: 'M-', lensWidth: 50, bridgeWidth: 18, templeLength: 140, frameWidth: 133, lensHeight: 39 },
  { id: '137', label: 'M', lensWidth: 52, bridgeWidth: 18, templeLength: 145, frameWidth: 137, lensHeight: 40 },
  { id: '141', label: 'M+', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 141, lensHeight: 41 },
  { id: '145', label: 'L', lensWidth: 56, bridgeWidth: 18, templeLength: 150, frameWidth: 145, lensHeight: 42 },
];
const spec = () => ({
  type: 'glasses', id: 'advice-test', units: 'mm',
  frame: { shape: 'rectangle', color: '#202020' },
  sizes: SIZES, defaultSize: '137',
});

async function seekFrames(url, times) {
  const video = document.createElement('video');
  video.muted = true;
  video.preload = 'auto';
  // A blob: URL is seekable (the test server answers without byte ranges, and the video stays at 0 s).
  const res = await fetch(url);
  if (!res.ok) throw new Error(`cannot fetch ${url}: HTTP ${res.status}`);
  video.src = URL.createObjectURL(await res.blob());
  await new Promise((resolve, reject) => {
    video.onloadeddata = resolve;
    video.onerror = () => reject(new Error(`cannot decode ${url}`));
  });
  const frames = [];
  for (const t of times) {
    // 'seeked' can fire before the new frame is presented: wait for the frame callback too.
    const presented = new Promise((resolve) => {
      if (video.requestVideoFrameCallback) video.requestVideoFrameCallback(() => resolve());
      setTimeout(resolve, 1500);
    });
    await new Promise((resolve) => { video.onseeked = resolve; video.currentTime = t; });
    await presented;
    const canvas = document.createElement('canvas');
    canvas.width = video.videoWidth;
    canvas.height = video.videoHeight;
    canvas.getContext('2d').drawImage(video, 0, 0);
    frames.push({ name: `clip ${t.toFixed(1)} s`, bitmap: await createImageBitmap(canvas) });
  }
  return frames;
}

async function draw(source, v) {
  const canvas = document.createElement('canvas');
  canvas.width = v.width;
  canvas.height = v.height;
  const ctx = canvas.getContext('2d');
  ctx.imageSmoothingQuality = 'high';
  ctx.drawImage(source, v.crop.x, v.crop.y, v.crop.w, v.crop.h, 0, 0, v.width, v.height);
  const blob = await new Promise((r) => canvas.toBlob(r, 'image/png'));
  return URL.createObjectURL(blob);
}

/**
 * Shows `url` in the shared viewer as a still with intrinsics `k` (null: the prior), mounts the product
 * afresh (a new item instance: its fit window starts empty) after faceless frames, waits until the still
 * has been tracked (`tryon-photo-tracked`) and
 * returns the fit report and the last frame state. One viewer (one tracking worker) serves every image.
 */
let blank = null;
async function measure(viewer, url, k, defaultSize = '137') {
  // A faceless frame first: MediaPipe's VIDEO-mode tracker follows the previous image's face region
  // otherwise, and the new image's first frames would start from it.
  if (!blank) {
    const c = document.createElement('canvas');
    c.width = 320;
    c.height = 240;
    c.getContext('2d').fillRect(0, 0, 320, 240);
    blank = URL.createObjectURL(await new Promise((r) => c.toBlob(r, 'image/png')));
  }
  if (viewer.src) {
    // Every frame of the blank tracked (faceless).
    const cleared = waitForEvent(viewer, 'tryon-photo-tracked', (e) => e.detail.src === blank, 30000);
    viewer.src = blank;
    await cleared;
  }
  viewer.intrinsics = k;
  viewer.src = url;
  await new Promise((r) => setTimeout(r, 300));
  await viewer.mount({ ...spec(), defaultSize });
  let fits = 0;
  const count = () => fits++;
  viewer.addEventListener('tryon-fit', count);
  try {
    // The mount tracks the still again: once all its frames are tracked, the frame state and the fit report are final.
    await waitForEvent(viewer, 'tryon-photo-tracked', (e) => e.detail.src === url, 60000);
  } finally {
    viewer.removeEventListener('tryon-fit', count);
  }
  return { fit: fits > 0 ? viewer.fitReport : null, frame: viewer.frameState, tracking: viewer.getAttribute('tracking') };
}

function createViewer(id) {
  const viewer = document.createElement('tryon-viewer');
  viewer.id = id;
  viewer.setAttribute('asset-base', '/assets/');
  // Hand occlusion has its own test (hand-occlusion.test.js); off here, where the hand landmarker would
  // only add its time to every tracked frame.
  viewer.setAttribute('hand-occlusion', 'off');
  viewer.style.width = '480px';
  viewer.style.height = '360px';
  document.body.append(viewer);
  return viewer;
}

const f1 = (x) => (typeof x === 'number' ? x.toFixed(1) : String(x));
const spread = (values) => Math.max(...values) / Math.min(...values) - 1;

/** Mean absolute difference of two bitmaps' pixels on a 64x36 thumbnail (0-255): tells frames apart. */
function difference(a, b) {
  const thumb = (bitmap) => {
    const c = new OffscreenCanvas(64, 36);
    const ctx = c.getContext('2d');
    ctx.drawImage(bitmap, 0, 0, 64, 36);
    return ctx.getImageData(0, 0, 64, 36).data;
  };
  const x = thumb(a), y = thumb(b);
  let sum = 0;
  for (let i = 0; i < x.length; i += 4) sum += Math.abs(x[i] - y[i]) + Math.abs(x[i + 1] - y[i + 1]) + Math.abs(x[i + 2] - y[i + 2]);
  return sum / (x.length / 4) / 3;
}

describe('fit advice (real footage and photos, real MediaPipe)', function () {
  this.timeout(600000);
  let frames, viewer;
  after(() => viewer?.remove());
  before(async () => {
    viewer = createViewer('advice-viewer');
    try {
      frames = await seekFrames(CLIP, CLIP_TIMES);
    } catch (e) {
      console.log(`${e.message}: using the clip's 0.8 s still only`);
      frames = [];
    }
    frames.push({ name: 'still 0.8 s', bitmap: await createImageBitmap(await loadImage(STILL)) });
    for (let i = 1; i < frames.length; i++) {
      console.log(`${frames[i - 1].name} vs ${frames[i].name}: mean pixel difference ${difference(frames[i - 1].bitmap, frames[i].bitmap).toFixed(2)}`);
    }
  });

  it('the same footage at 640x480, 1280x720 and 1920x1080: face width and PD within 2 %', async () => {
    const rows = [];
    for (const f of frames) {
      // Every frame with its camera's K; the still also with the prior (what a shop without calibration gets).
      const modes = f.name.startsWith('still') ? ['K', 'prior'] : ['K'];
      for (const v of VERSIONS) {
        const url = await draw(f.bitmap, v);
        for (const mode of modes) {
          const { fit, frame } = await measure(viewer, url, mode === 'K' ? versionK(v) : null);
          const lm = frame?.face?.landmarks;
          assert(fit && lm, `${f.name} ${v.name} ${mode}: a face and a fit report`);
          // Landmark positions in the 1280x720 source's pixels (pixel centres at integers).
          const s = v.crop.w / v.width;
          const src = (i) => ({ x: (lm[i].x + 0.5) * s - 0.5 + v.crop.x, y: (lm[i].y + 0.5) * s - 0.5 + v.crop.y });
          const d = (a, b) => Math.hypot(src(a).x - src(b).x, src(a).y - src(b).y);
          // The last frame measured again, split into the iris scale (modelScale) and the measure per unit of
          // it: what resolution does to each part.
          const last = measureFace(frame.face, frame.intrinsics);
          rows.push({
            frame: f.name, version: v.name, mode, fit, contourPx: d(234, 454), irisPx: (d(469, 471) + d(474, 476)) / 2,
            scale: frame.face.modelScale, widthPerScale: last.faceWidth / frame.face.modelScale, pdPerScale: last.pupillaryDistance / frame.face.modelScale,
          });
        }
        URL.revokeObjectURL(url);
      }
    }
    console.log('frame | version | K | face width mm | PD mm | 137 mm frame | 234-454 px | iris h px (both in 1280x720 source px) | modelScale | width / modelScale | PD / modelScale');
    for (const r of rows) {
      console.log(`${r.frame} | ${r.version} | ${r.mode} | ${f1(r.fit.measures.faceWidth)} ±${f1(r.fit.uncertainty.faceWidth)} | ${f1(r.fit.measures.pupillaryDistance)} | ${r.fit.fit}: ${r.fit.advice} | ${f1(r.contourPx)} | ${r.irisPx.toFixed(2)} | ${r.scale.toFixed(4)} | ${f1(r.widthPerScale)} | ${f1(r.pdPerScale)}`);
    }
    for (const f of frames) {
      for (const mode of ['K', 'prior']) {
        const set = rows.filter((r) => r.frame === f.name && r.mode === mode);
        if (set.length === 0) continue;
        const w = spread(set.map((r) => r.fit.measures.faceWidth));
        const pd = spread(set.map((r) => r.fit.measures.pupillaryDistance));
        console.log(`${f.name} (${mode}): face width spread ${(w * 100).toFixed(2)} %, PD spread ${(pd * 100).toFixed(2)} % across the three resolutions`);
        if (mode === 'K') {
          // The measure's inputs first: MediaPipe's landmarks in source pixels (contour, iris) agree.
          const px = spread(set.map((r) => r.contourPx));
          const ratio = spread(set.map((r) => r.contourPx / r.irisPx));
          const scale = spread(set.map((r) => r.scale));
          const perScale = spread(set.map((r) => r.widthPerScale));
          const pdPerScale = spread(set.map((r) => r.pdPerScale));
          const parts = `234-454 px spread ${(px * 100).toFixed(2)} %, (234-454)/iris landmark px ${(ratio * 100).toFixed(2)} %; iris scale (modelScale) ${(scale * 100).toFixed(2)} %, width per unit scale ${(perScale * 100).toFixed(2)} %, PD per unit scale ${(pdPerScale * 100).toFixed(2)} %`;
          console.log(`${f.name}: ${parts}`);
          // MediaPipe's own contour (234-454, in source pixels) moves 0.1-0.4 % with the resolution on the clip
          // frames and 1.08 % on the still 0.8 s frame (two runs alike): a diagnostic bound, not the 2 % budget.
          assert(px < 0.015, `${f.name}: the contour landmarks move by ${(px * 100).toFixed(2)} % with the resolution`);
          // MediaPipe's own iris landmarks are printed, not asserted: they are not the scale's input once the
          // limbus edges are fitted on the image (the edge median was in force on every version here), and on
          // clip 1.1 s at 640x480 they read 3.1 % narrower than at the higher resolutions (24.95 against
          // 25.74 px) while the fitted edges agreed within 1.5 %. The iris scale itself is asserted below.
          // The width measure itself, given the scale: its share of the 2 % budget (0.4-1.1 % measured: the
          // landmarks' own resampling noise and the PnP depth).
          assert(perScale < 0.015, `${f.name}: the width per unit of face scale differs by ${(perScale * 100).toFixed(2)} %`);
          // End to end (the issue's requirement). When this fails with the parts above within bounds, the
          // resolution dependence is in the iris scale.
          // Issue 9's target: 2 % for both. Measured 0.55-1.39 % since the iris edges are fitted on the frame
          // before light normalisation (this footage is dim: the normalisation's gain, 3.5 at the 640x480 crop
          // and 4.6 on the full frame, clipped the sclera and moved the fitted edges; the spreads were
          // 1.1-2.5 % before, docs/scale.md).
          const RESOLUTION_TARGET = 0.02;
          const verdict = (x) => (x < RESOLUTION_TARGET ? 'met' : 'NOT MET');
          console.log(`${f.name}: 2 % target: face width ${verdict(w)}, PD ${verdict(pd)}`);
          assert(w < RESOLUTION_TARGET, `${f.name}: face width differs by ${(w * 100).toFixed(2)} % across resolutions (${parts})`);
          assert(pd < RESOLUTION_TARGET, `${f.name}: PD differs by ${(pd * 100).toFixed(2)} % across resolutions (${parts})`);
          // The iris scale's share (its budget was 1.5 % beside the width per unit of scale; measured 1.1-1.9 %).
          assert(scale < 0.025, `${f.name}: the iris scale (modelScale) differs by ${(scale * 100).toFixed(2)} % across resolutions`);
        }
      }
    }
  });

  it('every sample photo: a 137 mm frame gets plausible advice', async () => {
    const rows = [];
    for (const file of PHOTOS) {
      const img = await loadImage(`/assets/media/faces/${file}`);
      const v = { width: img.naturalWidth, height: img.naturalHeight, crop: { x: 0, y: 0, w: img.naturalWidth, h: img.naturalHeight } };
      const url = await draw(img, v);
      const { fit, frame, tracking } = await measure(viewer, url, null);
      URL.revokeObjectURL(url);
      rows.push({ file, fit, tracking, yaw: fit && frame?.face ? yawOf(frame.face.pose.rotation) : NaN });
    }
    console.log('photo | face width mm | PD mm | yaw deg | 137 mm frame: verdict, recommended size, advice');
    for (const r of rows) console.log(`${r.file} | ${f1(r.fit?.measures.faceWidth)} ±${f1(r.fit?.uncertainty?.faceWidth)} | ${f1(r.fit?.measures.pupillaryDistance)} | ${f1(r.yaw)} | ${r.fit ? `${r.fit.fit}, ${r.fit.recommendedSize}, ${r.fit.advice}` : `no face tracked (${r.tracking})`}`);
    // The group photo's faces are turned 40-50 degrees and small: the viewer may track none of them (then
    // there is no advice to judge). Every other photo must get some.
    for (const r of rows) {
      if (!r.fit && r.file.startsWith('faces_group')) continue;
      assert(r.fit, `${r.file}: a fit report`);
      const { fit, advice, recommendedSize } = r.fit;
      const { faceWidth, frameMinusFace } = r.fit.measures;
      // ANSUR II adult means 133.8 / 142.6 mm; loose because a close-up portrait under the 62-degree prior
      // reads its contour wide (see test/unit/glasses-advice.test.ts).
      assert(faceWidth > 115 && faceWidth < 170, `${r.file}: face width ${faceWidth}`);
      assert(Math.abs(frameMinusFace) < 30, `${r.file}: frame - face ${frameMinusFace}`);
      assert(['narrow', 'good', 'wide'].includes(fit), `${r.file}: verdict ${fit}`);
      assert(SIZES.some((s) => s.id === recommendedSize), `${r.file}: recommended ${recommendedSize}`);
      assert(!/\b[3-9]\d mm/.test(advice), `${r.file}: advice "${advice}"`);
      // The sentence agrees with the verdict.
      assert(fit === 'good' ? /fits/i.test(advice) : /consider|may/.test(advice), `${r.file}: "${advice}" for ${fit}`);
    }
  });

  it('<tryon-size-picker> marks the recommended size', async () => {
    // A 145 mm frame on the woman of business-person.png (face width about 125-135 mm): surely too wide,
    // so the recommended size is not the selected one.
    const img = await loadImage('/assets/media/faces/business-person.png');
    const url = await draw(img, { width: img.naturalWidth, height: img.naturalHeight, crop: { x: 0, y: 0, w: img.naturalWidth, h: img.naturalHeight } });
    const picker = document.createElement('tryon-size-picker');
    picker.setAttribute('for', 'advice-viewer');
    document.body.append(picker);
    try {
      const { fit } = await measure(viewer, url, null, '145');
      assert(fit, 'a fit report');
      console.log(`picker: 145 mm frame: ${fit.fit}, recommended ${fit.recommendedSize}: ${fit.advice}`);
      assert(fit.sizeId === '145' && fit.fit === 'wide', `145 mm on this face reads ${fit.fit}`);
      assert(fit.recommendedSize !== '145', 'a different size is recommended');
      const marked = () => [...picker.shadowRoot.querySelectorAll('button[data-recommended]')];
      assert(marked().length === 1, `one button marked, got ${marked().length}`);
      const button = marked()[0];
      assert(button.dataset.size === fit.recommendedSize, `marked ${button.dataset.size}, recommended ${fit.recommendedSize}`);
      assert(button.part.contains('recommended') && button.part.contains('option'), 'part="option recommended"');
      assert(button.querySelector('[part~="recommended-label"]')?.textContent === 'Recommended for you', 'the label says so');
      assert(picker.recommended === fit.recommendedSize, 'the picker exposes it');
      const selected = picker.shadowRoot.querySelector('button[aria-checked="true"]');
      assert(selected.dataset.size === '145' && !selected.hasAttribute('data-recommended'), 'the selected size is not marked');
      // The shopper takes the advice: the new size fits, and stays the recommended one.
      const changed = waitForEvent(viewer, 'tryon-size-change');
      button.click();
      await changed;
      const next = await waitForEvent(viewer, 'tryon-fit', (e) => e.detail.sizeId === button.dataset.size);
      console.log(`picker: after the click: ${next.detail.sizeId}: ${next.detail.fit}, recommended ${next.detail.recommendedSize}: ${next.detail.advice}`);
      assert(next.detail.fit === 'good', `the recommended size fits (${next.detail.fit})`);
      assert(next.detail.recommendedSize === next.detail.sizeId, 'and stays recommended');
      await new Promise((r) => setTimeout(r, 300));
      assert(marked().length === 1 && marked()[0].getAttribute('aria-checked') === 'true', 'the selected size is now the marked one');
    } finally {
      picker.remove();
      URL.revokeObjectURL(url);
    }
  });
});

/** Head yaw in degrees from a camera-frame rotation (row-major 3x3): forward axis against the view ray. */
function yawOf(r) {
  const fwd = { x: r[2], z: r[8] };
  return (Math.atan2(fwd.x, -fwd.z) * 180) / Math.PI;
}
