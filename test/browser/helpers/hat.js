// Shared by test/browser/hat.test.js and hat-turns.test.js: the viewer on a photo or a still, renders with
// and without occluders, drawn-pixel measures, projection of camera points (mm) to canvas pixels with the
// frame's intrinsics, screenshots to /tmp/shots/hat-<case>.png.
import { Plane, Vector3 } from 'three';
import '/dist/define.js';
import { waitForEvent } from './events.js';
import { assert } from './assert.js';
import { loadImage } from './images.js';
import { canvasOf, drawn, makeViewer as makeStillViewer, renderPixels, screenshot as shot } from './viewer.js';

export const FACES = '/assets/media/faces/';
export const FRONTAL = `${FACES}face_frontal_obama_pd.jpg`;
export const TURNED = `${FACES}face_threequarter_backlit_cc0.png`; // yaw about -32 deg (media MANIFEST)
export const GROUP = `${FACES}faces_group_threequarter_glasses_pexels.jpeg`; // the man on the right turns further
export const CLIP = '/assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg';

/** US fitted size to head circumference, mm, as the published tables define it: pi x size, in inches. */
export const usMm = (us) => Math.PI * us * 25.4;

export const FEDORA = {
  type: 'hat', id: 'test-fedora', sizeSystem: 'us', defaultSize: 'm',
  sizes: [{ id: 's', size: '6 7/8' }, { id: 'm', size: '7 1/8' }, { id: 'l', size: '7 5/8' }],
  hat: { shape: 'fedora', brimWidth: 290, crownHeight: 115, color: '#8a6a48', bandColor: '#222222' },
};
export const BEANIE = {
  type: 'hat', id: 'test-beanie', defaultSize: 'm',
  sizes: [{ id: 'm', system: 'letter', size: 'M' }, { id: 'l', system: 'letter', size: 'L' }],
  hat: { shape: 'beanie', color: '#c0392b', bandColor: '#a93226' },
};
export const CLOWN = {
  type: 'hat', id: 'test-clown', defaultSize: 'm',
  sizes: [{ id: 'm', system: 'letter', size: 'M' }],
  model: { url: '/assets/media/products/mindar_hat_clown.glb', units: 'unknown' },
};

export async function makeViewer(img) {
  return makeStillViewer(img);
}

export async function tryOn(url, spec) {
  const img = await loadImage(url);
  const viewer = await makeViewer(img);
  const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
  viewer.src = url;
  await viewer.mount(spec);
  const detail = (await tracked).detail;
  assert(detail.faceFound, `a face is found on ${url}`);
  return { viewer, img };
}

/** A still (blob URL) from part of an image, optionally mirrored. */
export async function still(source, { crop = null, mirror = false, width = null } = {}) {
  const img = typeof source === 'string' ? await loadImage(source) : source;
  const c = crop ?? { x: 0, y: 0, w: img.naturalWidth ?? img.width, h: img.naturalHeight ?? img.height };
  const scale = width ? width / c.w : 1;
  const canvas = new OffscreenCanvas(Math.round(c.w * scale), Math.round(c.h * scale));
  const ctx = canvas.getContext('2d');
  if (mirror) ctx.setTransform(-1, 0, 0, 1, canvas.width, 0);
  ctx.drawImage(img, c.x, c.y, c.w, c.h, 0, 0, canvas.width, canvas.height);
  return URL.createObjectURL(await canvas.convertToBlob({ type: 'image/png' }));
}

export { canvasOf, drawn };

/** Renders the stage (optionally without any occluder: the host's and the hat's own) and returns its pixels. */
export function render(viewer, { occluders = true } = {}) {
  return renderPixels(viewer, { hide: occluders ? [] : [viewer.stage.occluders] });
}

/** Canvas px per source px (the viewer is sized to the image's aspect). */
export const pxScale = (viewer, img) => canvasOf(viewer).width / (img.naturalWidth ?? img.width);

export function landmark(viewer, img, id) {
  const p = viewer.frameState.face.landmarks[id];
  const s = pxScale(viewer, img);
  return { x: p.x * s, y: p.y * s };
}

/** A camera point (OpenCV mm) in canvas pixels, with the frame's intrinsics. */
export function project(viewer, img, p) {
  const k = viewer.frameState.intrinsics;
  const s = pxScale(viewer, img);
  return { x: (k.fx * (p.x / p.z) + k.cx) * s, y: (k.fy * (p.y / p.z) + k.cy) * s };
}

/** The eyes in canvas px: the box of the eye corners (33, 133, 362, 263) and lids (159, 145, 386, 374). */
export function eyes(viewer, img) {
  const pts = [33, 133, 362, 263, 159, 145, 386, 374].map((id) => landmark(viewer, img, id));
  return { minX: Math.min(...pts.map((p) => p.x)), maxX: Math.max(...pts.map((p) => p.x)), minY: Math.min(...pts.map((p) => p.y)), maxY: Math.max(...pts.map((p) => p.y)) };
}

export function yawDeg(face) {
  const r = face.pose.rotation;
  return (Math.atan2(r[2], -r[8]) * 180) / Math.PI;
}

/** The photo under the canvas to /tmp/shots/hat-<name>.png; returns the pixels of the render (as render() does). */
export function screenshot(viewer, img, name, options) {
  return shot(viewer, img, `hat-${name}.png`, () => render(viewer, options));
}

export async function retrack(viewer, fn) {
  const done = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 60000);
  await fn();
  return (await done).detail;
}

/**
 * Keeps only the back of the hat (its own z below -0.3 of the sweatband's half-length, in the hat's frame)
 * with a clipping plane on every hat material; returns a function that restores them.
 */
export function onlyBack(viewer, productId) {
  const stage = viewer.stage;
  const group = stage.root.getObjectByName(`tryon-hat-${productId}`);
  group.updateMatrixWorld(true);
  const band = group.getObjectByName('sweatband');
  band.geometry.computeBoundingBox();
  const halfLength = (band.geometry.boundingBox.max.z - band.geometry.boundingBox.min.z) / 2;
  // Kept where -z - 0.3 halfLength >= 0 (three clips the negative side).
  const plane = new Plane(new Vector3(0, 0, -1), -0.3 * halfLength);
  const world = plane.clone().applyMatrix4(group.matrixWorld);
  const mats = [];
  group.traverse((o) => { if (o.isMesh) mats.push(o.material); });
  stage.renderer.localClippingEnabled = true;
  for (const m of mats) { m.clippingPlanes = [world]; m.needsUpdate = true; }
  return () => { for (const m of mats) { m.clippingPlanes = null; m.needsUpdate = true; } stage.renderer.localClippingEnabled = false; };
}

