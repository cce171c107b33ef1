// Several items at once (real MediaPipe, real WebGL): glasses and the example headband mounted together on
// one photo through mount(spec, { add: true }), each with its own sizes; a <tryon-size-picker product>
// bound to the headband switches only the headband; fit reports arrive per product; unmounting one keeps
// the other. References: which pixels each item draws alone (rendered with the other hidden), and the
// product ids the page gave.
import '/dist/define.js';
import { registerItemType } from 'truesize-tryon';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { drawnCount, settle } from './helpers/viewer.js';

registerItemType('headband', () => import('/examples/plugins/headband/headband.js').then((m) => m.default));

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';
const glasses = {
  type: 'glasses', id: 'frame-1', units: 'mm',
  frame: { shape: 'rectangle', color: '#d01010', lensOpacity: 0.2 },
  sizes: [
    { id: '52', lensWidth: 52, bridgeWidth: 18, templeLength: 140, frameWidth: 134, lensHeight: 38 },
    { id: '55', lensWidth: 55, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 },
  ],
};
const band = {
  type: 'headband', id: 'band-1', units: 'mm', band: { width: 40, thickness: 4, color: '#1060e0' },
  sizes: [{ id: 's', circumference: 545 }, { id: 'l', circumference: 585 }],
};


/** Drawn pixels (alpha > 64) of the stage with the named root children hidden. */
function drawn(viewer, hide = []) {
  return drawnCount(viewer, { threshold: 64, hide: viewer.stage.root.children.filter((o) => hide.some((h) => o.name.includes(h)) && o.visible) });
}

describe('several items at once', function () {
  this.timeout(240000);

  it('glasses and a headband, each with its own size, picker and fit report', async () => {
    const viewer = document.createElement('tryon-viewer');
    viewer.id = 'multi-viewer';
    viewer.setAttribute('asset-base', '/assets/');
    viewer.setAttribute('mirror', 'false');
    viewer.style.cssText = 'display:block;width:640px;height:800px';
    document.body.append(viewer);
    const fits = new Map();
    viewer.addEventListener('tryon-fit', (e) => fits.set(e.detail.productId, e.detail));
    const ready = waitForEvent(viewer, 'tryon-ready');
    viewer.src = PHOTO;
    await viewer.mount(glasses);
    await viewer.mount(band, { add: true });
    await ready;
    await settle(viewer);
    assert(viewer.products.map((p) => p.id).join() === 'frame-1,band-1', `both mounted: ${viewer.products.map((p) => p.id)}`);
    assert(viewer.product.id === 'frame-1', 'the first mounted is the default product');
    const both = drawn(viewer);
    const glassesOnly = drawn(viewer, ['headband', 'band-1']);
    const bandOnly = drawn(viewer, ['tryon-glasses']);
    console.log(`drawn pixels: both ${both}, glasses alone ${glassesOnly}, headband alone ${bandOnly}`);
    assert(glassesOnly > 1000 && bandOnly > 1000, 'each item draws on its own');
    assert(both > Math.max(glassesOnly, bandOnly) * 1.2, 'both are drawn together');

    // Sizes are per product: the picker bound to the headband lists and switches only the headband.
    const picker = document.createElement('tryon-size-picker');
    picker.setAttribute('for', 'multi-viewer');
    picker.setAttribute('product', 'band-1');
    document.body.append(picker);
    const buttons = [...picker.shadowRoot.querySelectorAll('button')];
    assert(buttons.map((b) => b.dataset.size).join() === 's,l', `headband sizes in the picker: ${buttons.map((b) => b.dataset.size)}`);
    const change = waitForEvent(viewer, 'tryon-size-change');
    buttons.find((b) => b.dataset.size === 'l').click();
    const detail = (await change).detail;
    assert(detail.productId === 'band-1' && detail.to === 'l', `size change ${JSON.stringify(detail)}`);
    assert(viewer.sizeOf('band-1') === 'l' && viewer.sizeOf('frame-1') === '52', `sizes ${viewer.sizeOf('band-1')} / ${viewer.sizeOf('frame-1')}`);
    // A picker without `product` follows the first product.
    const glassesPicker = document.createElement('tryon-size-picker');
    glassesPicker.target = viewer;
    document.body.append(glassesPicker);
    assert([...glassesPicker.shadowRoot.querySelectorAll('button')].map((b) => b.dataset.size).join() === '52,55', 'the default picker shows the glasses');
    await viewer.setSize('55', 'frame-1');
    assert(viewer.sizeOf('band-1') === 'l', 'switching the glasses keeps the headband size');

    // Fit reports per product.
    await settle(viewer);
    await new Promise((r) => setTimeout(r, 1500));
    assert(fits.get('frame-1')?.measures.frameWidth === 140, `glasses fit ${JSON.stringify(fits.get('frame-1')?.measures)}`);
    assert(viewer.fitReportOf('frame-1')?.sizeId === '55', 'fitReportOf(glasses)');
    if (fits.has('band-1')) assert(fits.get('band-1').sizeId === 'l', 'the headband reports its own size');

    // Unmounting one keeps the other drawn.
    viewer.unmount('band-1');
    assert(viewer.products.map((p) => p.id).join() === 'frame-1', 'the glasses stay');
    const afterUnmount = drawn(viewer);
    assert(Math.abs(afterUnmount - drawn(viewer, ['headband'])) === 0 && afterUnmount > 1000, 'only the glasses are drawn');
    // A failing mount beside them keeps them.
    let error = null;
    try { await viewer.mount({ type: 'headband', id: 'bad', sizes: [{ id: 'x', circumference: 5 }] }, { add: true }); } catch (e) { error = e; }
    assert(error?.code === 'invalid-spec', `invalid spec rejects: ${error?.code}`);
    assert(viewer.products.map((p) => p.id).join() === 'frame-1', 'a failed add keeps what was mounted');
    picker.remove();
    glassesPicker.remove();
    viewer.remove();
  });
});
