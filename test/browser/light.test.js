// Real-browser check of light normalisation with the real FaceLandmarker (CPU delegate, IMAGE mode):
// on a strongly darkened face photo (sRGB values x 0.08, mean luma about 9) the raw frame is missed and
// the normalised frame is detected, with landmarks close to those found on the original photo.
// (scripts/bench-light.mjs measures this over all photos and levels.)
import { assert, assertBetween } from './helpers/assert.js';
import { loadImageData } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';
import { isDim, meanLuma, normalizeLight, normalizedLightCopy } from '/src/tracking/light.ts';

const PHOTO = '/assets/media/faces/faces_group_threequarter_glasses_pexels.jpeg';

function darken(img, g) {
  const out = new ImageData(img.width, img.height);
  for (let i = 0; i < img.data.length; i += 4) {
    out.data[i] = Math.round(img.data[i] * g);
    out.data[i + 1] = Math.round(img.data[i + 1] * g);
    out.data[i + 2] = Math.round(img.data[i + 2] * g);
    out.data[i + 3] = 255;
  }
  return out;
}

describe('light normalisation with MediaPipe', () => {
  it('makes a strongly darkened face detectable again', async () => {
    const face = await createFaceLandmarker({ numFaces: 5 });
    try {
      const original = await loadImageData(PHOTO);
      const ref = face.detect(original).faceLandmarks;
      assert(ref.length >= 1, 'no face on the original photo');
      const dark = darken(original, 0.08);
      assert(isDim(dark), 'darkened frame should be dim');
      const raw = face.detect(dark).faceLandmarks;
      const copy = normalizedLightCopy(dark);
      const t0 = performance.now();
      const res = normalizeLight(dark);
      const ms = performance.now() - t0;
      assert(res.applied, 'normalisation should apply on a dim frame');
      assertBetween(meanLuma(dark), 60, 140, 'mean luma after normalisation');
      assert(copy.image.data.every((v, i) => v === dark.data[i]), 'copying variant gives the same pixels');
      const norm = face.detect(dark).faceLandmarks;
      console.log(
        `mean luma ${res.meanBefore.toFixed(1)} -> gain ${res.gain.toFixed(2)} (${ms.toFixed(1)} ms at ${dark.width}x${dark.height}); ` +
          `faces: original ${ref.length}, raw ${raw.length}, normalised ${norm.length}`,
      );
      assert(norm.length > raw.length, `normalised frame should show more faces than the raw one (${norm.length} vs ${raw.length})`);
      // The faces found after normalisation lie where the original ones are (inter-ocular normalised error).
      for (const f of norm) {
        let best = Infinity;
        for (const r of ref) {
          const iod = Math.hypot((r[33].x - r[263].x) * dark.width, (r[33].y - r[263].y) * dark.height);
          let e = 0;
          for (let i = 0; i < r.length; i++) e += Math.hypot((f[i].x - r[i].x) * dark.width, (f[i].y - r[i].y) * dark.height);
          best = Math.min(best, e / r.length / iod);
        }
        assert(best < 0.05, `normalised face landmarks off by ${(100 * best).toFixed(1)} % of the eye distance`);
      }
    } finally {
      face.close();
    }
  });
});
