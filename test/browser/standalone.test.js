// The self-contained build for a plain <script type="module"> tag (three inside, elements registered):
// it mounts glasses on a photo and reports a fit, with the worker found beside it.
import '/dist/truesize-tryon.standalone.js';
import { assert } from './helpers/assert.js';

describe('dist/truesize-tryon.standalone.js', function () {
  this.timeout(120000);
  it('registers the elements and tries glasses on a photo', async () => {
    assert(customElements.get('tryon-viewer'), 'tryon-viewer is defined');
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.style.width = '400px';
    viewer.style.height = '300px';
    viewer.src = '/assets/media/faces/face_glasses_beard_hat_pexels.jpeg';
    document.body.append(viewer);
    try {
      const fit = new Promise((resolve) => viewer.addEventListener('tryon-fit', (e) => resolve(e.detail), { once: true }));
      await viewer.mount({ type: 'glasses', id: 'g', sizes: [{ id: 'M', lensWidth: 52, bridgeWidth: 18, templeLength: 145, frameWidth: 135, lensHeight: 40 }] });
      const detail = await fit;
      assert(detail.measures.frameWidth === 135 && detail.measures.pupillaryDistance > 45, `fit ${JSON.stringify(detail)}`);
    } finally {
      viewer.remove();
    }
  });
});
