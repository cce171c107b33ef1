#!/usr/bin/env node
// Records real MediaPipe FaceLandmarker output (tasks-vision 1.2.3, CPU delegate) as test fixtures, so the
// pure fit logic can be tested in Node on real landmarks (test/unit/glasses-*.test.ts) and benchmarked
// (scripts/bench.mjs). Writes derived numbers only, never the images:
//   test/fixtures/face-landmarks-photos.json    IMAGE mode on the repository's face photos:
//     [{ file, width, height, landmarks: [[x_px, y_px] x 478] }]
//   test/fixtures/face-landmarks-sequence.json  VIDEO mode on 120 consecutive frames of the fake camera
//     (assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg through getUserMedia):
//     { width, height, frames: [{ t_ms, landmarks | null }] }
// Pixel values are rounded to 0.01 px (photos) and 0.1 px (sequence: keeps the file under 1 MB; frame to
// frame tracker jitter is several times larger). Needs `npm run assets` and /usr/bin/chromium.
// Usage: node scripts/record-landmarks.mjs
import { mkdir, writeFile } from 'node:fs/promises';
import { join } from 'node:path';
import { REPO, openBenchPage } from './bench-browser.mjs';

const PHOTOS = [
  'face_frontal_obama_pd.jpg',
  'face_frontal_biden_pd.jpg',
  'face_frontal_earrings_facepaint_cc0.png',
  'face_threequarter_backlit_cc0.png',
  'business-person.png',
];
const FRAMES = 120;

const session = await openBenchPage();
try {
  const out = await session.page.evaluate(
    async ({ photos, frames }) => {
      const vision = await import('/node_modules/@mediapipe/tasks-vision/vision_bundle.mjs');
      const fileset = await vision.FilesetResolver.forVisionTasks('/assets/mediapipe/wasm');
      const create = (runningMode) =>
        vision.FaceLandmarker.createFromOptions(fileset, {
          baseOptions: { modelAssetPath: '/assets/models/face_landmarker.task', delegate: 'CPU' },
          runningMode,
          numFaces: 1,
        });
      const round = (v, step) => Math.round(v / step) * step;
      const toPx = (lm, w, h, step = 0.01) => lm.map((p) => [+round(p.x * w, step).toFixed(2), +round(p.y * h, step).toFixed(2)]);

      // (a) photos, IMAGE mode
      const still = await create('IMAGE');
      const photoResults = [];
      for (const file of photos) {
        const img = new Image();
        img.src = `/assets/media/faces/${file}`;
        await img.decode();
        const res = still.detect(img);
        const lm = res.faceLandmarks[0];
        if (!lm) throw new Error(`no face found in ${file}`);
        photoResults.push({ file, width: img.naturalWidth, height: img.naturalHeight, landmarks: toPx(lm, img.naturalWidth, img.naturalHeight) });
      }
      still.close();

      // (b) the fake camera, VIDEO mode: copy `frames` consecutive camera frames first (detection is slower
      // than 30 fps on the CPU), then track them in order with their capture timestamps.
      const stream = await navigator.mediaDevices.getUserMedia({ video: { width: 640, height: 480 } });
      const video = document.createElement('video');
      video.muted = true;
      video.playsInline = true;
      video.srcObject = stream;
      await video.play();
      const grabbed = [];
      let dropped = 0;
      await new Promise((resolve, reject) => {
        let lastPresented = -1;
        let t0 = null;
        const onFrame = async (now, meta) => {
          try {
            if (lastPresented >= 0 && meta.presentedFrames > lastPresented + 1) dropped += meta.presentedFrames - lastPresented - 1;
            lastPresented = meta.presentedFrames;
            const t = meta.captureTime ?? meta.expectedDisplayTime ?? now;
            t0 ??= t;
            const bitmapPromise = createImageBitmap(video);
            if (grabbed.length + 1 < frames) video.requestVideoFrameCallback(onFrame);
            grabbed.push({ t_ms: t - t0, bitmap: await bitmapPromise });
            if (grabbed.length === frames) resolve();
          } catch (e) {
            reject(e);
          }
        };
        video.requestVideoFrameCallback(onFrame);
      });
      stream.getTracks().forEach((t) => t.stop());
      const moving = await create('VIDEO');
      const seq = [];
      let width = 0;
      let height = 0;
      let found = 0;
      for (const [i, { t_ms, bitmap }] of grabbed.entries()) {
        width = bitmap.width;
        height = bitmap.height;
        // detectForVideo needs strictly increasing timestamps.
        const ts = Math.max(t_ms, i ? seq[i - 1].t_ms + 0.01 : 0);
        const res = moving.detectForVideo(bitmap, ts);
        bitmap.close();
        const lm = res.faceLandmarks[0];
        if (lm) found++;
        seq.push({ t_ms: Math.round(ts * 100) / 100, landmarks: lm ? toPx(lm, width, height, 0.1) : null });
      }
      moving.close();
      return { photos: photoResults, sequence: { width, height, frames: seq }, found, dropped };
    },
    { photos: PHOTOS, frames: FRAMES },
  );
  const dir = join(REPO, 'test/fixtures');
  await mkdir(dir, { recursive: true });
  await writeFile(join(dir, 'face-landmarks-photos.json'), JSON.stringify(out.photos) + '\n');
  await writeFile(join(dir, 'face-landmarks-sequence.json'), JSON.stringify(out.sequence) + '\n');
  for (const p of out.photos) console.log(`${p.file}: ${p.width}x${p.height}, ${p.landmarks.length} landmarks`);
  const f = out.sequence.frames;
  console.log(
    `sequence: ${f.length} frames ${out.sequence.width}x${out.sequence.height}, ${out.found} with a face, ` +
      `${out.dropped} camera frames dropped while copying, ${f[f.length - 1].t_ms.toFixed(0)} ms`,
  );
} finally {
  await session.close();
}
