// Image loading helpers for browser tests. URLs are served by web-test-runner from the repo root,
// e.g. '/assets/media/faces/face_frontal_obama_pd.jpg' (run `npm run assets` first).

/** Loads and decodes an <img>. Rejects with the URL in the message if it fails. */
export async function loadImage(url) {
  const img = new Image();
  img.decoding = 'async';
  img.src = url;
  try {
    await img.decode();
  } catch (err) {
    throw new Error(`loadImage: could not load ${url} (${err?.message ?? err}); did \`npm run assets\` run?`);
  }
  return img;
}

/** Loads an image as ImageBitmap (transferable to workers). */
export async function loadImageBitmap(url) {
  const res = await fetch(url);
  if (!res.ok) throw new Error(`loadImageBitmap: ${url} answered HTTP ${res.status}; did \`npm run assets\` run?`);
  return createImageBitmap(await res.blob());
}

/** Draws any CanvasImageSource to a canvas and returns its ImageData (width/height default to the source's). */
export function toImageData(source, width, height) {
  const w = width ?? source.videoWidth ?? source.naturalWidth ?? source.width;
  const h = height ?? source.videoHeight ?? source.naturalHeight ?? source.height;
  const canvas = new OffscreenCanvas(w, h);
  const ctx = canvas.getContext('2d', { willReadFrequently: true });
  ctx.drawImage(source, 0, 0, w, h);
  return ctx.getImageData(0, 0, w, h);
}

/** Loads an image URL as ImageData. */
export async function loadImageData(url) {
  return toImageData(await loadImage(url));
}

/** Mean and standard deviation of luma (Rec. 601) over an ImageData: a cheap "is this a real picture" check. */
export function lumaStats(imageData) {
  const d = imageData.data;
  let sum = 0;
  let sum2 = 0;
  const n = d.length / 4;
  for (let i = 0; i < d.length; i += 4) {
    const y = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
    sum += y;
    sum2 += y * y;
  }
  const mean = sum / n;
  return { mean, std: Math.sqrt(Math.max(0, sum2 / n - mean * mean)) };
}
