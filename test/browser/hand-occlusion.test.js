// Occlusion by the shopper's own hand (real MediaPipe, real WebGL): in frame 44 of the thumbs-up clip
// (media/video/face_thumbsup_dim_640x480_30fps.mjpeg) the raised fist covers the subject's right eye and
// brow. With glasses mounted the viewer tracks one hand beside the face (hand-occlusion, on by default), and
// the depth-only hand must hide the frame where the fist covers it. The reference is independent of the
// occluder: the outline (convex hull) of MediaPipe's own 21 hand landmarks, against a render with the hand
// occluder hidden. (A hand photo pasted over a face was never found by the palm detector, at 5 scales.)
// Screenshot: /tmp/shots/hand-occlusion.png (canvas over the frame).
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { insidePolygon, saveShot, settle } from './helpers/viewer.js';
import { mjpegFrames } from './helpers/real-clips.js';

const CLIP = '/assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg';
const FRAME = 44;

const spec = {
  type: 'glasses', id: 'hand-occlusion-test', units: 'mm',
  frame: { shape: 'rectangle', color: '#d01010', lensColor: '#8090a0', lensOpacity: 0.3 },
  sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
};


function pixels(viewer, hideHand) {
  const stage = viewer.stage;
  const hand = stage.occluders.getObjectByName('tryon-hand-occluder');
  const was = hand.visible;
  if (hideHand) hand.visible = false;
  stage.render();
  hand.visible = was;
  const canvas = viewer.shadowRoot.querySelector('canvas');
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

/** The convex hull (monotone chain) of points. */
function hull(points) {
  const p = [...points].sort((a, b) => a.x - b.x || a.y - b.y);
  const cross = (o, a, b) => (a.x - o.x) * (b.y - o.y) - (a.y - o.y) * (b.x - o.x);
  const lower = [];
  for (const q of p) { while (lower.length >= 2 && cross(lower.at(-2), lower.at(-1), q) <= 0) lower.pop(); lower.push(q); }
  const upper = [];
  for (const q of p.reverse()) { while (upper.length >= 2 && cross(upper.at(-2), upper.at(-1), q) <= 0) upper.pop(); upper.push(q); }
  return lower.slice(0, -1).concat(upper.slice(0, -1));
}

/** Drawn pixels (alpha > 64) of an image, split by `inside(x, y)`. */
function split(image, isInside) {
  let inside = 0, outside = 0;
  for (let y = 0; y < image.height; y++) {
    for (let x = 0; x < image.width; x++) {
      if (image.data[(y * image.width + x) * 4 + 3] <= 64) continue;
      if (isInside(x, y)) inside++; else outside++;
    }
  }
  return { inside, outside };
}

describe('a hand in front of the face hides the glasses where it covers them', function () {
  this.timeout(180000);

  it('draws no frame over the fist, and the same frame elsewhere', async () => {
    const frames = await mjpegFrames(CLIP);
    const photo = await createImageBitmap(new Blob([frames[FRAME]], { type: 'image/jpeg' }));
    const W = photo.width, H = photo.height;
    const url = URL.createObjectURL(new Blob([frames[FRAME]], { type: 'image/jpeg' }));
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.setAttribute('mirror', 'false');
    viewer.style.cssText = `display:block;width:${W}px;height:${H}px`;
    document.body.append(viewer);
    const ready = waitForEvent(viewer, 'tryon-ready');
    viewer.src = url;
    await viewer.mount(spec);
    await ready;
    await settle(viewer, { ready: (s) => !!s.face && s.hands.length > 0 });
    const canvas = viewer.shadowRoot.querySelector('canvas');
    const s = canvas.width / W;
    // The hand region in canvas pixels: the outline of MediaPipe's hand landmarks.
    const outline = hull(viewer.frameState.hands[0].landmarks.map((p) => ({ x: (p.x + 0.5) * s, y: (p.y + 0.5) * s })));
    const onHand = (x, y) => insidePolygon(outline, { x: x + 0.5, y: y + 0.5 });
    const withHand = split(pixels(viewer, false), onHand);
    const without = split(pixels(viewer, true), onHand);
    console.log(`glasses pixels over the hand: ${without.inside} without the hand occluder, ${withHand.inside} with it; elsewhere ${without.outside} / ${withHand.outside}; hand at ${viewer.frameState.hands[0].joints?.[0]?.z.toFixed(0)} mm, face at ${viewer.frameState.face.pose.translation.z.toFixed(0)} mm`);
    // Screenshot for review.
    const shot = new OffscreenCanvas(canvas.width, canvas.height);
    const ctx = shot.getContext('2d');
    ctx.drawImage(photo, 0, 0, canvas.width, canvas.height);
    viewer.stage.render();
    ctx.drawImage(canvas, 0, 0);
    await saveShot(shot, 'hand-occlusion.png');
    // The frame passes under the thumb: without the hand occluder it is drawn there.
    assert(without.inside > 200, `the glasses cross the hand region (${without.inside} px)`);
    // With it, at most a sliver at the outline's edge is left.
    assert(withHand.inside < 0.15 * without.inside, `the hand hides the glasses it covers (${withHand.inside} of ${without.inside} px left)`);
    // Away from the hand nothing changes much (no hole in the frame beside the fingers).
    assert(Math.abs(withHand.outside - without.outside) < 0.1 * without.outside, `elsewhere the frame is intact (${withHand.outside} vs ${without.outside} px)`);
    // With hand occlusion off, the viewer stops tracking hands for glasses.
    viewer.setAttribute('hand-occlusion', 'off');
    const t0 = performance.now();
    while (viewer.frameState.hands.length && performance.now() - t0 < 20000) await new Promise((r) => setTimeout(r, 250));
    assert(viewer.frameState.hands.length === 0, 'hand-occlusion="off" drops the hand tracker');
    viewer.remove();
    URL.revokeObjectURL(url);
  });
});
