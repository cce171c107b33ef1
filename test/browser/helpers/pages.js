// Shared by the browser tests that drive a demo page or wait on the DOM: a page of the site in a same-origin
// iframe, and polling until a condition holds.

/**
 * Polls `fn` every `every` ms until it returns something truthy, and returns that; throws
 * `<what>: not within <ms> ms` when `ms` pass first.
 */
export async function until(what, fn, ms = 30000, every = 50) {
  const t0 = performance.now();
  for (;;) {
    const v = fn();
    if (v) return v;
    if (performance.now() - t0 > ms) throw new Error(`${what}: not within ${ms} ms`);
    await new Promise((r) => setTimeout(r, every));
  }
}

/** Loads `url` (a demo page) in a same-origin iframe of `width` x `height` px; resolves the iframe once it has loaded. */
export async function page(url, { width = 1100, height = 1000 } = {}) {
  const frame = document.createElement('iframe');
  frame.style.cssText = `width:${width}px;height:${height}px;border:0`;
  const loaded = new Promise((resolve, reject) => {
    frame.addEventListener('load', resolve, { once: true });
    frame.addEventListener('error', reject, { once: true });
  });
  frame.src = url;
  document.body.append(frame);
  await loaded;
  return frame;
}

const LEFT_IRIS = 468;
const RIGHT_IRIS = 473;

/**
 * The glasses a page's viewer draws, in the viewer's CSS pixels: how many canvas pixels are drawn (alpha
 * over 128) and what fraction of the canvas, the drawn width, their centroid, the eyes' midpoint and gap
 * (iris centres 468 and 473) and how far the centroid is from the eyes. `fit`: the viewer's object-fit
 * ('cover' or 'contain'); `mirrored`: the image shown mirrored (the canvas is not flipped by CSS, so its
 * pixels are screen pixels). `render`: draw the stage now and read it in the same task (a WebGL canvas's
 * buffer is not kept once composited); false reads the canvas as it is.
 */
export function drawnOverEyes(viewer, { render = true, fit = 'cover', mirrored = false } = {}) {
  if (render) viewer.stage.render();
  const canvas = viewer.shadowRoot.querySelector('canvas');
  const ctx = document.createElement('canvas').getContext('2d');
  ctx.canvas.width = canvas.width;
  ctx.canvas.height = canvas.height;
  ctx.drawImage(canvas, 0, 0);
  const { data } = ctx.getImageData(0, 0, canvas.width, canvas.height);
  let sx = 0, sy = 0, n = 0, minX = Infinity, maxX = -Infinity;
  for (let y = 0; y < canvas.height; y++) for (let x = 0; x < canvas.width; x++) {
    if (data[(y * canvas.width + x) * 4 + 3] > 128) { sx += x; sy += y; n++; minX = Math.min(minX, x); maxX = Math.max(maxX, x); }
  }
  const rect = viewer.getBoundingClientRect();
  const state = viewer.frameState;
  const { width: iw, height: ih } = state.imageSize;
  const s = (fit === 'contain' ? Math.min : Math.max)(rect.width / iw, rect.height / ih);
  const toScreen = (p) => {
    const x = (rect.width - iw * s) / 2 + p.x * s;
    return { x: mirrored ? rect.width - x : x, y: (rect.height - ih * s) / 2 + p.y * s };
  };
  const a = toScreen(state.face.landmarks[LEFT_IRIS]);
  const b = toScreen(state.face.landmarks[RIGHT_IRIS]);
  const eyes = { x: (a.x + b.x) / 2, y: (a.y + b.y) / 2 };
  const k = rect.width / canvas.width;
  const centroid = n ? { x: (sx / n) * k, y: (sy / n) * (rect.height / canvas.height) } : null;
  return {
    n, fraction: n / (canvas.width * canvas.height), width: n ? (maxX - minX + 1) * k : 0, centroid, eyes,
    eyeGap: Math.hypot(a.x - b.x, a.y - b.y), off: centroid ? Math.hypot(centroid.x - eyes.x, centroid.y - eyes.y) : Infinity,
  };
}
