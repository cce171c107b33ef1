// What an item asks for is what its frames carry (real MediaPipe through <tryon-viewer>): a probe plugin
// needing hands, the person mask and the body pose, on a real photo of a person with both hands. The
// references are MediaPipe's own outputs (the face's landmarks for where the person is, the photo's corner
// for background), not the SDK's conversions of them.
import '/dist/define.js';
import { registerItemType } from 'truesize-tryon';
import { Group } from 'three';
import { assert } from './helpers/assert.js';

const PHOTO = '/assets/media/faces/business-person.png';
const seen = [];

registerItemType('needs-probe', {
  type: 'needs-probe',
  validate: (spec) => ({ type: 'needs-probe', id: spec.id, sizes: [{ id: 'one' }], needs: spec.needs }),
  needs: (product) => product.needs,
  sizes: () => [{ id: 'one', label: 'One' }],
  create: () => ({
    group: new Group(),
    async setSize() {},
    update(frame) {
      seen.push(frame);
      return { matrix: null };
    },
    dispose() {},
  }),
});

async function frames(viewer, n, until) {
  const t0 = performance.now();
  while (performance.now() - t0 < 60000) {
    await new Promise((r) => setTimeout(r, 250));
    if (seen.length >= n && until(seen.at(-1))) return seen.at(-1);
  }
  throw new Error(`no frame with what was asked (last: face ${!!seen.at(-1)?.face}, hands ${seen.at(-1)?.hands.length}, mask ${!!seen.at(-1)?.segmentation}, body ${!!seen.at(-1)?.body})`);
}

describe('item needs reach the frame state', function () {
  this.timeout(180000);

  it('hands, the person mask and the body pose when an item needs them; none when it does not', async () => {
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.style.cssText = 'display:block;width:480px;height:680px';
    document.body.append(viewer);
    viewer.src = PHOTO;
    await viewer.mount({ type: 'needs-probe', id: 'all', needs: { face: true, hands: 2, segmentation: true, pose: true } });
    const f = await frames(viewer, 3, (s) => s.face && s.segmentation && s.body && s.hands.length > 0);
    // The mask: 255 = person. The person's face (MediaPipe's nose tip) is person; the photo's top-left corner is background.
    const m = f.segmentation;
    const at = (p) => m.data[Math.floor((p.y * m.height) / f.imageSize.height) * m.width + Math.floor((p.x * m.width) / f.imageSize.width)];
    const nose = f.face.landmarks[1];
    console.log(`mask ${m.width}x${m.height}: nose ${at(nose)}, corner ${at({ x: 5, y: 5 })}; hands ${f.hands.length} (ids ${f.hands.map((h) => h.id)}), body landmarks ${f.body.landmarks.length}`);
    assert(Math.max(m.width, m.height) <= 512 && Math.abs(m.width / m.height - f.imageSize.width / f.imageSize.height) < 0.02, 'mask at the image aspect, long side <= 512');
    assert(at(nose) > 200 && at({ x: 5, y: 5 }) < 50, 'person vs background');
    // Hands: metric pose and joints that project onto the landmarks.
    for (const h of f.hands) {
      assert(h.pose && h.joints?.length === 21, `hand ${h.id} has a pose and joints`);
      const k = f.intrinsics;
      const j = h.joints[9];
      const u = (k.fx * j.x) / j.z + k.cx, v = (k.fy * j.y) / j.z + k.cy;
      assert(Math.hypot(u - h.landmarks[9].x, v - h.landmarks[9].y) < 1, `hand ${h.id}: joint 9 projects onto landmark 9`);
      assert(j.z > 150 && j.z < 3000, `hand ${h.id} at a plausible depth (${j.z.toFixed(0)} mm)`);
    }
    // The body: 33 landmarks; its nose near the face's.
    assert(f.body.landmarks.length === 33, 'body pose landmarks');
    const d = Math.hypot(f.body.landmarks[0].x - nose.x, f.body.landmarks[0].y - nose.y);
    assert(d < 0.1 * f.imageSize.width, `body nose near the face's (${d.toFixed(1)} px)`);

    // A product that needs only the face: no mask, no body (the worker drops those tasks).
    await viewer.mount({ type: 'needs-probe', id: 'face', needs: { face: true } });
    seen.length = 0;
    const g = await frames(viewer, 3, (s) => s.face);
    assert(g.segmentation === null && g.body === null, 'no mask or body for a face-only item');
    viewer.remove();
  });
});
