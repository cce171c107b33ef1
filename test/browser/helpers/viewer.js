// Viewer helpers shared by the browser tests that try products on photos: a viewer sized to a photo, waiting
// until a still is tracked, renders with parts hidden and drawn-pixel measures, screenshots to /tmp/shots/.
import { writeFile } from '@web/test-runner-commands';

/**
 * Waits until a still photo's frames have been tracked: `ready(frameState)` holds and the frame state has
 * stopped changing for six polls (1.5 s). Rejects after `timeoutMs` with what was missing.
 */
export async function settle(viewer, { ready = (s) => !!s.face, timeoutMs = 60000 } = {}) {
  const t0 = performance.now();
  let last = null;
  let stable = 0;
  while (performance.now() - t0 < timeoutMs) {
    await new Promise((r) => setTimeout(r, 250));
    const s = viewer.frameState;
    if (s && ready(s) && s.time !== last) { last = s.time; stable = 0; } else if (s && ready(s)) stable++;
    if (stable >= 6) return s;
  }
  const s = viewer.frameState;
  throw new Error(`tracking did not settle (face ${!!s?.face}, hands ${s?.hands.length ?? 0})`);
}

/**
 * A <tryon-viewer> for a photo, in the page: assets from /assets/, not mirrored, hand occlusion off unless
 * asked for (hand-occlusion.test.js tests it; elsewhere the hand landmarker would only add its time to every
 * tracked frame), sized `height` px tall at the image's aspect, so the image maps onto the canvas by one scale.
 */
export function makeViewer(img, { height = 800, handOcclusion = false } = {}) {
  const viewer = document.createElement('tryon-viewer');
  viewer.setAttribute('asset-base', '/assets/');
  viewer.setAttribute('mirror', 'false');
  if (!handOcclusion) viewer.setAttribute('hand-occlusion', 'off');
  fitTo(viewer, img, height);
  viewer.style.display = 'block';
  document.body.append(viewer);
  return viewer;
}

/** Sizes the viewer `height` px tall at the image's aspect. */
export function fitTo(viewer, img, height = 800) {
  const w = img.naturalWidth ?? img.width, h = img.naturalHeight ?? img.height;
  viewer.style.width = `${Math.round((height * w) / h)}px`;
  viewer.style.height = `${height}px`;
}

export const canvasOf = (viewer) => viewer.shadowRoot.querySelector('canvas');

/** Renders the stage now, with the objects in `hide` hidden for this render only, and returns the canvas's RGBA pixels. */
export function renderPixels(viewer, { hide = [] } = {}) {
  const stage = viewer.stage;
  const hidden = hide.filter(Boolean);
  const was = hidden.map((o) => o.visible);
  hidden.forEach((o) => (o.visible = false));
  stage.root.updateMatrixWorld(true);
  stage.render();
  hidden.forEach((o, i) => (o.visible = was[i]));
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

/**
 * Drawn pixels (alpha over 64): count, centroid, bounding box, a column's lowest drawn row, the count in a
 * box, and (`pts`, made when asked for) the list of them.
 */
export function drawn(pixels) {
  const { width, height, data } = pixels;
  let count = 0, sx = 0, sy = 0;
  const box = { minX: Infinity, maxX: -Infinity, minY: Infinity, maxY: -Infinity };
  for (let y = 0; y < height; y++) {
    for (let x = 0; x < width; x++) {
      if (data[(y * width + x) * 4 + 3] <= 64) continue;
      count++;
      sx += x; sy += y;
      box.minX = Math.min(box.minX, x); box.maxX = Math.max(box.maxX, x);
      box.minY = Math.min(box.minY, y); box.maxY = Math.max(box.maxY, y);
    }
  }
  const lowestIn = (x) => {
    for (let y = height - 1; y >= 0; y--) if (data[(y * width + Math.round(x)) * 4 + 3] > 64) return y;
    return null;
  };
  const countIn = (r) => {
    let n = 0;
    for (let y = Math.max(0, Math.floor(r.minY)); y <= Math.min(height - 1, r.maxY); y++) {
      for (let x = Math.max(0, Math.floor(r.minX)); x <= Math.min(width - 1, r.maxX); x++) if (data[(y * width + x) * 4 + 3] > 64) n++;
    }
    return n;
  };
  return {
    count, box, lowestIn, countIn,
    centroid: { x: sx / count, y: sy / count },
    get pts() {
      const pts = [];
      for (let i = 3; i < data.length; i += 4) if (data[i] > 64) pts.push({ x: ((i - 3) / 4) % width, y: Math.floor((i - 3) / 4 / width) });
      return pts;
    },
  };
}

/** How many pixels a fresh render draws (alpha over `threshold`), with the objects in `hide` hidden. */
export function drawnCount(viewer, { threshold = 128, hide = [] } = {}) {
  const { data } = renderPixels(viewer, { hide });
  let n = 0;
  for (let i = 3; i < data.length; i += 4) if (data[i] > threshold) n++;
  return n;
}

/** A source-image landmark of the tracked face in canvas pixels (the viewer at the image's aspect, not mirrored: one scale). */
export function landmarkToCanvas(viewer, img, id) {
  const canvas = canvasOf(viewer);
  const p = viewer.frameState.face.landmarks[id];
  return { x: (p.x * canvas.width) / img.naturalWidth, y: (p.y * canvas.height) / img.naturalHeight };
}

/** Pixels drawn in `a` but not in `b` (alpha differs by more than 64), as { x, y }. */
export function drawnOnlyIn(a, b) {
  const out = [];
  for (let i = 3; i < a.data.length; i += 4) {
    if (a.data[i] - b.data[i] > 64) out.push({ x: ((i - 3) / 4) % a.width, y: Math.floor((i - 3) / 4 / a.width) });
  }
  return out;
}

/** Whether point `p` lies inside the polygon `poly` (even-odd rule). */
export function insidePolygon(poly, p) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const a = poly[i], b = poly[j];
    if ((a.y > p.y) !== (b.y > p.y) && p.x < ((b.x - a.x) * (p.y - a.y)) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

/** Writes a Blob (of any window: an iframe's too), or an OffscreenCanvas as a PNG, to /tmp/shots/<file>. */
export async function saveShot(source, file) {
  const blob = typeof source.convertToBlob === 'function' ? await source.convertToBlob({ type: 'image/png' }) : source;
  const bytes = new Uint8Array(await blob.arrayBuffer());
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  // web-test-runner's writeFile takes a path relative to the test file, none absolute.
  await writeFile({ path: `../../../../tmp/shots/${file}`, content: btoa(bin), encoding: 'base64' });
}

/**
 * The image under the canvas, as the shopper sees it (the viewer at the image's aspect), saved to
 * /tmp/shots/<file>: `draw()` renders the stage first (default: a plain render, whose pixels are returned,
 * so a test that measures the frame it shows renders it once).
 */
export async function screenshot(viewer, img, file, draw = () => renderPixels(viewer)) {
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  const drawnNow = draw();
  ctx.drawImage(canvas, 0, 0);
  await saveShot(ctx.canvas, file);
  return drawnNow;
}
