import { eyeCropBox, eyePixelsOf, fitFaceIrises, fitIrisEdges, type EyeImage, type IrisInput } from '../../src/tracking/iris-edges.js';

/**
 * A synthetic eye, drawn by area sampling (8 x 8 sub-samples a pixel): skin, an almond-shaped opening
 * between two lids (parabolas), bright sclera inside it, a dark iris disc of radius R centred at (cx, cy)
 * and a darker pupil. The image axis may be rolled by `roll` (radians) about the iris centre. Pixel (i, j)
 * has its centre at (i, j) (x0 = y0 = 0).
 */
interface EyeSpec {
  width?: number;
  height?: number;
  cx: number;
  cy: number;
  R: number;
  roll?: number;
  /** Lid opening: the upper lid's lowest point and the lower lid's highest point, as offsets from cy (px, y down). */
  upper?: number;
  lower?: number;
  skin?: number;
  sclera?: number;
  iris?: number;
  pupil?: number;
  /** Gaussian noise sigma (grey levels) and seed. */
  noise?: number;
  seed?: number;
  /** Box blur radius in px (0: none), for a soft, low-resolution limbus. */
  blur?: number;
  /** Gaussian blur sigma in px (0: none), applied after the box blur: optics, focus and resampling. */
  gaussian?: number;
  /**
   * A smile's upper rows: above `above` (offset from cy, px, y down) no sclera shows beside the iris, but
   * lashes (grey `lash`) out to `lashTo` px from the centre along the axis, and the lid's skin beyond.
   */
  lidRows?: { above: number; lashTo: number };
  lash?: number;
}

function drawEye(s: EyeSpec): EyeImage {
  const width = s.width ?? 80, height = s.height ?? 60;
  const roll = s.roll ?? 0;
  const cos = Math.cos(roll), sin = Math.sin(roll);
  const upper = s.upper ?? -0.75 * s.R, lower = s.lower ?? 0.8 * s.R;
  const halfOpening = 2.6 * s.R;
  const value = (x: number, y: number) => {
    // Into the eye's own frame (u along the axis, v across it).
    const dx = x - s.cx, dy = y - s.cy;
    const u = cos * dx + sin * dy, v = -sin * dx + cos * dy;
    const q = Math.max(0, 1 - (u / halfOpening) ** 2);
    const top = upper * q, bottom = lower * q;
    const insideOpening = Math.abs(u) < halfOpening && v > top && v < bottom;
    if (!insideOpening) return s.skin ?? 150;
    const r = Math.hypot(u, v);
    if (s.lidRows && v < s.lidRows.above && r >= s.R) return Math.abs(u) < s.lidRows.lashTo ? s.lash ?? 40 : s.skin ?? 150;
    if (r < 0.4 * s.R) return s.pupil ?? 15;
    if (r < s.R) return s.iris ?? 70;
    return s.sclera ?? 215;
  };
  const N = 8;
  let data = new Float64Array(width * height);
  for (let j = 0; j < height; j++)
    for (let i = 0; i < width; i++) {
      let sum = 0;
      for (let a = 0; a < N; a++) for (let b = 0; b < N; b++) sum += value(i - 0.5 + (a + 0.5) / N, j - 0.5 + (b + 0.5) / N);
      data[j * width + i] = sum / (N * N);
    }
  const blur = s.blur ?? 0;
  if (blur > 0) {
    const out = new Float64Array(width * height);
    for (let j = 0; j < height; j++)
      for (let i = 0; i < width; i++) {
        let sum = 0, n = 0;
        for (let dj = -blur; dj <= blur; dj++) for (let di = -blur; di <= blur; di++) {
          const x = Math.min(width - 1, Math.max(0, i + di)), y = Math.min(height - 1, Math.max(0, j + dj));
          sum += data[y * width + x]!; n++;
        }
        out[j * width + i] = sum / n;
      }
    data = out;
  }
  const sigma = s.gaussian ?? 0;
  if (sigma > 0) {
    // Separable, kernel to +/- 4 sigma, edges clamped.
    const rad = Math.ceil(4 * sigma);
    const k = Array.from({ length: 2 * rad + 1 }, (_, i) => Math.exp(-0.5 * ((i - rad) / sigma) ** 2));
    const ks = k.reduce((a, b) => a + b, 0);
    const pass = (src: Float64Array, dx: number, dy: number) => {
      const out = new Float64Array(width * height);
      for (let j = 0; j < height; j++)
        for (let i = 0; i < width; i++) {
          let sum = 0;
          for (let t = -rad; t <= rad; t++) {
            const x = Math.min(width - 1, Math.max(0, i + t * dx)), y = Math.min(height - 1, Math.max(0, j + t * dy));
            sum += k[t + rad]! * src[y * width + x]!;
          }
          out[j * width + i] = sum / ks;
        }
      return out;
    };
    data = pass(pass(data, 1, 0), 0, 1);
  }
  let seed = s.seed ?? 7;
  const rand = () => ((seed = (seed * 16807) % 2147483647) / 2147483647);
  const gauss = () => Math.sqrt(-2 * Math.log(rand() + 1e-12)) * Math.cos(2 * Math.PI * rand());
  const bytes = new Uint8Array(width * height);
  for (let k = 0; k < data.length; k++) bytes[k] = Math.max(0, Math.min(255, Math.round(data[k]! + (s.noise ?? 0) * gauss())));
  return { width, height, data: bytes, x0: 0, y0: 0 };
}

/** Tracker-like inputs: the landmark centre and horizontal edges off the truth by the given amounts. */
function input(s: EyeSpec, err: { dx?: number; dy?: number; scale?: number } = {}): IrisInput {
  const roll = s.roll ?? 0;
  const axis = { x: Math.cos(roll), y: Math.sin(roll) };
  const centre = { x: s.cx + (err.dx ?? 0), y: s.cy + (err.dy ?? 0) };
  const r = s.R * (err.scale ?? 1);
  return { centre, edgeA: { x: centre.x - r * axis.x, y: centre.y - r * axis.y }, edgeB: { x: centre.x + r * axis.x, y: centre.y + r * axis.y }, axis };
}

describe('fitIrisEdges: sub-pixel horizontal limbus edges', () => {
  it('finds the diameter within 0.1 px and the edges on the horizontal diameter, from landmarks 1 px and 10 % off', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 11.37 };
    const fit = fitIrisEdges(drawEye(eye), input(eye, { dx: 1.1, dy: -0.9, scale: 1.1 }));
    expect(fit.ok).toBe(true);
    expect(Math.abs(fit.diameter - 2 * eye.R)).toBeLessThan(0.1);
    expect(Math.abs(fit.a.x - (eye.cx - eye.R))).toBeLessThan(0.15);
    expect(Math.abs(fit.b.x - (eye.cx + eye.R))).toBeLessThan(0.15);
    // The fitted diameter runs through the true centre row, not the landmark's (0.9 px off).
    expect(Math.abs((fit.a.y + fit.b.y) / 2 - eye.cy)).toBeLessThan(0.35);
    expect(fit.landmarkDiameter).toBeCloseTo(2 * eye.R * 1.1, 6);
  });

  it('follows the iris when the landmark centre sits a quarter radius above it (circle fit, not the landmark row)', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 12.0 };
    const fit = fitIrisEdges(drawEye(eye), input(eye, { dy: -3, scale: 1.05 }));
    expect(fit.ok).toBe(true);
    expect(Math.abs(fit.diameter - 2 * eye.R)).toBeLessThan(0.15);
    expect(Math.abs((fit.a.y + fit.b.y) / 2 - eye.cy)).toBeLessThan(0.4);
  });

  it('keeps sub-pixel accuracy on a small, soft, noisy iris (640x480 webcam: 14 px)', () => {
    const errors: number[] = [];
    for (let seed = 1; seed <= 10; seed++) {
      const eye: EyeSpec = { width: 50, height: 40, cx: 24.2 + seed * 0.07, cy: 19.7, R: 7.05, blur: 1, noise: 4, seed };
      const fit = fitIrisEdges(drawEye(eye), input(eye, { dx: 0.6, dy: 0.5, scale: 1.08 }));
      expect(fit.ok).toBe(true);
      errors.push(fit.diameter - 2 * eye.R);
    }
    const mean = errors.reduce((a, b) => a + b, 0) / errors.length;
    // A 1 px box blur keeps the half-way point of a step in place: the fit is unbiased and within 0.35 px.
    expect(Math.abs(mean)).toBeLessThan(0.15);
    expect(Math.max(...errors.map(Math.abs))).toBeLessThan(0.35);
  });

  it('is unbiased within 1 % on small Gaussian-blurred irises (17-36 px, blur sigma 0.6-1.6 px, dark pupil)', () => {
    // Blurring a disc moves its half-way contour (and its gradient maximum) inwards by about sigma^2 / (2 R):
    // without the curvature correction the fit read a 17 px iris under sigma 1.5 px 1.7 % small, and 3.7 %
    // under sigma 2 (measured on this kind of synthetic eye, scratch script). The eye is drawn with 8 x 8 area sampling, so the blur the fit sees
    // is sqrt(sigma^2 + 1/12) plus its own bilinear sampling (about 1/6 px^2).
    const rows: string[] = [];
    for (const R of [8.5, 12, 18]) {
      for (const sigma of [0.6, 1.0, 1.6]) {
        if (R / sigma < 5) continue;
        const size = Math.ceil(4 * R + 16);
        const eye: EyeSpec = { width: size, height: Math.ceil(3 * R + 12), cx: size / 2 + 0.37, cy: Math.ceil(3 * R + 12) / 2 - 0.21, R, gaussian: sigma, pupil: 20, iris: 75 };
        const fit = fitIrisEdges(drawEye(eye), input(eye, { dx: 0.5, dy: -0.4, scale: 1.06 }));
        const err = fit.diameter / (2 * R) - 1;
        rows.push(`R ${R} sigma ${sigma}: ${(err * 100).toFixed(2)} %, blur ${fit.blur.toFixed(2)}`);
        expect(fit.ok).toBe(true);
        expect(Math.abs(err)).toBeLessThan(0.01);
        // The blur estimate: the total blur of the sampled profile, within 20 %.
        const total = Math.sqrt(sigma * sigma + 1 / 12 + 1 / 6);
        expect(Math.abs(fit.blur / total - 1)).toBeLessThan(0.2);
      }
    }
    expect(rows.length).toBe(9);
  });

  it('refuses an iris blurred past a pixel and a fifth of its radius (out of focus); the same blur on a larger iris passes, and sub-pixel blur on a small one', () => {
    const fitAt = (R: number, sigma: number) => {
      const size = Math.ceil(4 * R + 16);
      const eye: EyeSpec = { width: size, height: Math.ceil(3 * R + 12), cx: size / 2 + 0.37, cy: Math.ceil(3 * R + 12) / 2 - 0.21, R, gaussian: sigma, pupil: 20, iris: 75 };
      return fitIrisEdges(drawEye(eye), input(eye, { dx: 0.5, dy: -0.4, scale: 1.06 }));
    };
    // A 12 px iris under sigma 2 px (the blurred eye behind a thumb held to the camera, 0.25-0.36 R there).
    const small = fitAt(6, 2);
    expect(small.ok).toBe(false);
    expect(small.reason).toBe('blur');
    expect(small.blur / (small.diameter / 2)).toBeGreaterThan(0.22);
    const large = fitAt(12, 2);
    expect(large.ok).toBe(true);
    expect(Math.abs(large.diameter / 24 - 1)).toBeLessThan(0.015);
    // Sub-pixel blur is the pixels' own, not defocus: not held against a small radius (0.8 px on R 3.5 is 0.23 R).
    const tiny = fitAt(3.5, 0.7);
    expect(tiny.reason).not.toBe('blur');
    expect(tiny.blur).toBeLessThan(1);
    expect(tiny.blur / 3.5).toBeGreaterThan(0.22);
  });

  it('keeps the same iris size across resolutions (one eye at 1x, 2x, 3x: within 1 %)', () => {
    // The resolution test of issue 9 in miniature: one physical eye with a fixed optical blur in the
    // 1920-px frame's pixels (1.5 px), rendered at a third, two thirds and the full size; the resampling to
    // the smaller sizes adds about 0.5 px of blur in their own pixels.
    const diameters: number[] = [];
    for (const scale of [1 / 3, 2 / 3, 1]) {
      const R = 27 * scale;
      const sigma = Math.sqrt((1.5 * scale) ** 2 + 0.25);
      const size = Math.ceil(4 * R + 16);
      const eye: EyeSpec = { width: size, height: Math.ceil(3 * R + 12), cx: size / 2 + 0.29, cy: Math.ceil(3 * R + 12) / 2 + 0.13, R, gaussian: sigma, pupil: 20, iris: 75, noise: 2 };
      const fit = fitIrisEdges(drawEye(eye), input(eye, { dx: -0.3, dy: 0.4, scale: 1.05 }));
      expect(fit.ok).toBe(true);
      diameters.push(fit.diameter / scale);
    }
    const spread = (Math.max(...diameters) - Math.min(...diameters)) / Math.min(...diameters);
    expect(spread).toBeLessThan(0.01);
  });

  it('measures along a rolled axis (roll 20 degrees)', () => {
    const eye: EyeSpec = { cx: 40.4, cy: 30.2, R: 10.6, roll: (20 * Math.PI) / 180 };
    const fit = fitIrisEdges(drawEye(eye), input(eye, { dx: -0.8, scale: 0.95 }));
    expect(fit.ok).toBe(true);
    expect(Math.abs(fit.diameter - 2 * eye.R)).toBeLessThan(0.12);
  });

  it('ignores the rows a low upper lid covers (lid 0.1 R above the centre) without bias', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 11.0, upper: -0.12 * 11 };
    const fit = fitIrisEdges(drawEye(eye), input(eye, { dy: 0.5 }));
    expect(fit.ok).toBe(true);
    // Rows -0.5 .. -0.15 R are under the lid: at most 13 of the 21 rows have edges.
    expect(fit.rowsFound).toBeLessThanOrEqual(13);
    expect(Math.abs(fit.diameter - 2 * eye.R)).toBeLessThan(0.15);
  });

  it('refuses edge points from rows less than a pixel apart (one row read several times)', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 10.0 };
    // Five rows 0.2 px apart (0.02 R): 0.8 px in all, one pixel row read five times.
    const rows = [-0.04, -0.02, 0, 0.02, 0.04];
    const close = fitIrisEdges(drawEye(eye), input(eye), { rows });
    expect(close.ok).toBe(false);
    expect(close.reason).toBe('rows');
    expect(fitIrisEdges(drawEye(eye), input(eye), { rows, minSpanPx: 0 }).ok).toBe(true);
    // The same five rows 0.3 px apart (1.2 px in all) count.
    expect(fitIrisEdges(drawEye(eye), input(eye), { rows: rows.map((v) => 1.5 * v) }).ok).toBe(true);
  });

  it('fits a 14 px iris through a 2.4 px lid opening within 2 % (its chords, 0.36 px apart)', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 7.2, upper: -1.2, lower: 1.2, gaussian: 0.7 };
    const fit = fitIrisEdges(drawEye(eye), input(eye, { scale: 1.06 }));
    expect(fit.ok).toBe(true);
    expect(fit.rowsUsed).toBeGreaterThanOrEqual(5);
    expect(Math.abs(fit.diameter / (2 * eye.R) - 1)).toBeLessThan(0.02);
  });

  it('measures a narrow lid opening (a smile: +/- 0.25 R) by its chords, within 3 %', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 10.0, upper: -0.25 * 10, lower: 0.25 * 10 };
    const fit = fitIrisEdges(drawEye(eye), input(eye, { dy: 0.4, scale: 1.08 }));
    expect(fit.ok).toBe(true);
    expect(Math.abs(fit.diameter / (2 * eye.R) - 1)).toBeLessThan(0.03);
  });

  it('measures a narrow lid opening off the iris\'s middle by the curvature of its chords, within 2 % (0.6-1.3 % small; the median chord read it 2.4-3.1 % small)', () => {
    // A smile whose opening lies above the iris's middle (rows -0.55 .. -0.1 R) and one below it: no row
    // passes through the centre, so every chord is short of the diameter.
    for (const [upper, lower] of [[-0.55, -0.1], [0.1, 0.5]] as const) {
      for (const R of [7.5, 10]) {
        const eye: EyeSpec = { cx: 40.3, cy: 30.6, R, upper: upper * R, lower: lower * R, gaussian: 0.7 };
        const fit = fitIrisEdges(drawEye(eye), input(eye, { dy: (upper + lower) * 0.5 * R, scale: 1.05 }));
        expect(fit.ok).toBe(true);
        expect(Math.abs(fit.diameter / (2 * eye.R) - 1)).toBeLessThan(0.02);
        // With noise and the landmark centre on the iris's middle: 0.6-2.7 % small (the median: up to 3.6 %).
        const noisy = fitIrisEdges(drawEye({ ...eye, noise: 3 }), input(eye, { scale: 1.05 }));
        expect(noisy.ok).toBe(true);
        expect(Math.abs(noisy.diameter / (2 * eye.R) - 1)).toBeLessThan(0.03);
      }
    }
  });

  it('tells sclera from eyelid skin by colour: lashes wider than the iris on a smile\'s upper rows do not widen it', () => {
    // A smile: on the rows above 0.1 R over the centre no sclera shows, lashes reach 1.15 R out and the lid's
    // skin begins there; the bright side of those rows is skin, and their edges are the lashes'.
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 10, upper: -6, lower: 6, lidRows: { above: -1, lashTo: 11.5 }, lash: 45, gaussian: 0.8 };
    const grey = drawEye(eye);
    // The same geometry in saturation: skin and lashes as saturated as skin, sclera nearly white.
    const saturation = drawEye({ ...eye, skin: 110, lash: 100, sclera: 25, iris: 60, pupil: 60 }).data;
    const lm = input(eye, { dy: -1.5, scale: 1.08 });
    const plain = fitIrisEdges(grey, lm);
    const checked = fitIrisEdges({ ...grey, saturation }, lm);
    expect(checked.ok).toBe(true);
    expect(Math.abs(checked.diameter / (2 * eye.R) - 1)).toBeLessThan(0.03);
    // Without colour the lashes' edges widen it (or the fit is refused): the test above can fail.
    expect(plain.ok && plain.diameter / (2 * eye.R) - 1 > 0.1).toBe(true);
    // Where the skin is not saturated (a grey image), the test is off and the result is the grey fit's.
    const flat = fitIrisEdges({ ...grey, saturation: new Uint8Array(grey.data.length).fill(10) }, lm);
    expect(flat.diameter).toBe(plain.diameter);
    // None of these is the grey fallback of a failed colour-checked fit (the face weighs its eyes by it).
    expect(checked.greyFallback).toBe(false);
    expect(plain.greyFallback).toBe(false);
    expect(flat.greyFallback).toBe(false);
  });

  it('the fallback to grey alone, where the colour-checked fit fails, is marked as such', () => {
    // Sclera as saturated as the skin on every row: no edge passes the colour test, so the eye is fitted on grey.
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 10, gaussian: 0.8 };
    const grey = drawEye(eye);
    const saturation = new Uint8Array(grey.data.length).fill(120);
    const fit = fitIrisEdges({ ...grey, saturation }, input(eye));
    expect(fit.ok).toBe(true);
    expect(fit.greyFallback).toBe(true);
    expect(fit.colourNoiseBound).toBe(false);
    // On a dim frame's pixels the failed colour test is marked as noise-bound.
    const dim = fitIrisEdges({ ...grey, saturation, dim: true }, input(eye));
    expect(dim.greyFallback && dim.colourNoiseBound).toBe(true);
    expect(dim.diameter).toBe(fit.diameter);
    // A kept colour-checked fit is neither.
    const checked = fitIrisEdges({ ...grey, saturation: new Uint8Array(grey.data.length).fill(0).map((_, i) => (grey.data[i]! > 150 ? 5 : 120)), dim: true }, input(eye));
    expect(checked.ok).toBe(true);
    expect(checked.greyFallback || checked.colourNoiseBound).toBe(false);
  });

  it('refuses a squint whose lids cover the centre band (falls back to the landmarks)', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 11.0, upper: -0.02 * 11, lower: 0.05 * 11 };
    const fit = fitIrisEdges(drawEye(eye), input(eye));
    expect(fit.ok).toBe(false);
    expect(fit.reason).toBe('rows');
  });

  it('refuses an eye without contrast (sclera as dark as the iris: shadow)', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 11.0, sclera: 78, iris: 70, noise: 2 };
    const fit = fitIrisEdges(drawEye(eye), input(eye));
    expect(fit.ok).toBe(false);
  });

  it('refuses a fit that disagrees with the landmarks beyond the bounds', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 11.0 };
    // The landmarks claim an iris 1.6 times as wide: the window around their edges holds no limbus, or
    // the circle found is far narrower than theirs.
    const fit = fitIrisEdges(drawEye(eye), input(eye, { scale: 1.6 }));
    expect(fit.ok).toBe(false);
    // The same image with tight bounds refuses an otherwise good fit as 'landmarks'.
    const tight = fitIrisEdges(drawEye(eye), input(eye, { scale: 1.1 }), { landmarkBounds: [0.98, 1.02] });
    expect(tight.ok).toBe(false);
    expect(tight.reason).toBe('landmarks');
    expect(Math.abs(tight.diameter - 22)).toBeLessThan(0.15);
  });

  it('refuses an iris off the image', () => {
    const eye: EyeSpec = { cx: 40.3, cy: 30.6, R: 11.0 };
    const img = drawEye(eye);
    const fit = fitIrisEdges({ ...img, x0: 500, y0: 500 }, input(eye));
    expect(fit.ok).toBe(false);
    expect(fit.reason).toBe('outside');
  });
});

describe('fitFaceIrises: both eyes from packed landmarks and an RGBA frame', () => {
  it('crops, greys and fits both eyes in frame coordinates (MediaPipe x * width: centres at +0.5)', () => {
    const W = 200, H = 120;
    const right: EyeSpec = { width: W, height: H, cx: 60.4, cy: 60.2, R: 9.3 };
    const left: EyeSpec = { width: W, height: H, cx: 140.1, cy: 60.9, R: 9.3 };
    const a = drawEye(right), b = drawEye(left);
    // Both eyes in one frame (each drawn in its own half), as RGBA.
    const rgba = new Uint8ClampedArray(W * H * 4);
    for (let j = 0; j < H; j++)
      for (let i = 0; i < W; i++) {
        const v = i < 100 ? a.data[j * W + i]! : b.data[j * W + i]!;
        rgba.set([v, v, v, 255], (j * W + i) * 4);
      }
    // Packed landmarks in MediaPipe's convention: pixel centre (i, j) is at (i + 0.5, j + 0.5).
    const lm = new Float32Array(478 * 3);
    const put = (id: number, x: number, y: number) => { lm[id * 3] = x + 0.5; lm[id * 3 + 1] = y + 0.5; };
    const axis = { x: left.cx - right.cx, y: left.cy - right.cy };
    const n = Math.hypot(axis.x, axis.y);
    const ux = axis.x / n, uy = axis.y / n;
    put(468, right.cx + 0.7, right.cy); put(469, right.cx + 0.7 + 10.2 * ux, right.cy + 10.2 * uy); put(471, right.cx + 0.7 - 10.2 * ux, right.cy - 10.2 * uy);
    put(473, left.cx - 0.4, left.cy); put(474, left.cx - 0.4 + 10.2 * ux, left.cy + 10.2 * uy); put(476, left.cx - 0.4 - 10.2 * ux, left.cy - 10.2 * uy);
    let reads = 0;
    const fits = fitFaceIrises(lm, W, H, (box) => { reads++; return { grey: eyePixelsOf(rgba, W, box.x, box.y, box.width, box.height).grey }; });
    expect(reads).toBe(2);
    for (const [fit, eye] of [[fits.right, right], [fits.left, left]] as const) {
      expect(fit.ok).toBe(true);
      // Along the slightly tilted axis the chord is the diameter.
      expect(Math.abs(fit.diameter - 2 * eye.R)).toBeLessThan(0.12);
      expect(Math.abs((fit.a.x + fit.b.x) / 2 - (eye.cx + 0.5))).toBeLessThan(0.15);
    }
    expect(fits.ms).toBeGreaterThanOrEqual(0);
  });

  it('a light-normalised frame: the grey comes from the raw pixels times the gain, unclipped, and fits as the raw frame does', () => {
    // A dim eye (sclera 62, iris 17, skin 40) softened as a webcam frame is, and the normalisation's gain 4.6
    // (the frame's mean luma about 28): its sclera clips at 255 once normalised.
    const W = 100, H = 60, gain = 4.6;
    const eye: EyeSpec = { width: W, height: H, cx: 50.3, cy: 30.2, R: 8, skin: 40, sclera: 62, iris: 17, pupil: 6, gaussian: 0.9, upper: -6, lower: 6.4 };
    const img = drawEye(eye);
    const raw = new Uint8ClampedArray(W * H * 4);
    const clipped = new Uint8ClampedArray(W * H * 4);
    for (let i = 0; i < W * H; i++) {
      const v = img.data[i]!;
      raw.set([v, v, v, 255], i * 4);
      const c = Math.min(255, Math.round(v * gain));
      clipped.set([c, c, c, 255], i * 4);
    }
    const input: IrisInput = { centre: { x: 50.3, y: 30.2 }, edgeA: { x: 41.8, y: 30.2 }, edgeB: { x: 58.8, y: 30.2 }, axis: { x: 1, y: 0 } };
    const grey = (rgba: Uint8ClampedArray, g = 1) => ({ width: W, height: H, data: eyePixelsOf(rgba, W, 0, 0, W, H, g).grey, x0: 0, y0: 0 });
    const scaled = eyePixelsOf(raw, W, 0, 0, W, H, gain).grey;
    expect(scaled).toBeInstanceOf(Float32Array);
    expect(Math.max(...scaled)).toBeGreaterThan(255); // not clamped
    const fromRaw = fitIrisEdges(grey(raw), input);
    const fromGain = fitIrisEdges(grey(raw, gain), input);
    const fromClipped = fitIrisEdges(grey(clipped), input);
    expect(fromGain.ok).toBe(true);
    // The gain scales every grey level alike: the edges are where they are on the raw frame.
    expect(Math.abs(fromGain.diameter - fromRaw.diameter)).toBeLessThan(0.02);
    expect(Math.abs(fromGain.diameter - 2 * eye.R)).toBeLessThan(0.25);
    // The contrast is the normalised frame's (the thresholds stay in the trackers' grey levels).
    expect(fromGain.contrast).toBeGreaterThan(3 * fromRaw.contrast);
    // What the clipped pixels would have given instead, for the record (not the path the worker takes).
    expect(Math.abs(fromClipped.diameter - 2 * eye.R)).toBeGreaterThan(Math.abs(fromGain.diameter - 2 * eye.R));
  });

  it('crop boxes stay on the frame', () => {
    const box = eyeCropBox({ x: 3, y: 2 }, 10, 100, 80);
    expect(box.x).toBe(0);
    expect(box.y).toBe(0);
    expect(box.width).toBeLessThanOrEqual(100);
    const far = eyeCropBox({ x: 98, y: 79 }, 10, 100, 80);
    expect(far.x + far.width).toBeLessThanOrEqual(100);
    expect(far.y + far.height).toBeLessThanOrEqual(80);
  });
});
