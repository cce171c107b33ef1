// The demo shop's watches (examples/): the index lists them with a Try on link each, and a watch's product
// page tries it on a sample wrist photo through the page's own buttons (real MediaPipe hands and person
// mask, real WebGL): the viewer shows a wrist photo, a `tryon-fit` arrives, the fit panel reads a wrist
// circumference and a suggested size, and the size picker switches the strap. One product page, one photo
// (the suite runs on 2 cores); its card step opens the viewer's hand-card editor. Screenshot (the page's photo under the canvas): /tmp/shots/watch-demo-photo.png.
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { page, until } from './helpers/pages.js';
import { drawnCount, saveShot } from './helpers/viewer.js';

/** The canvas's pixels drawn by the watch (the wrist occluder writes depth only). */
const drawnPixels = (viewer) => drawnCount(viewer);

/** The photo as the viewer shows it (fit="contain" on the product page: letterboxed) with the canvas over it. */
async function shot(viewer, name) {
  const canvas = viewer.shadowRoot.querySelector('canvas');
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
  ctx.fillStyle = '#222';
  ctx.fillRect(0, 0, canvas.width, canvas.height);
  const img = viewer.shadowRoot.querySelector('img.source');
  const iw = img.naturalWidth, ih = img.naturalHeight;
  const k = (viewer.getAttribute('fit') === 'contain' ? Math.min : Math.max)(canvas.width / iw, canvas.height / ih);
  ctx.drawImage(img, (canvas.width - iw * k) / 2, (canvas.height - ih * k) / 2, iw * k, ih * k);
  viewer.stage.render();
  ctx.drawImage(canvas, 0, 0);
  await saveShot(ctx.canvas, `watch-demo-${name}.png`);
}

describe('watch: the demo shop', function () {
  this.timeout(300000);

  it('lists the watches, each with a Try on link', async () => {
    const shop = await page('/examples/index.html');
    const doc = shop.contentDocument;
    const cards = await until('the watch cards', () => doc.querySelectorAll('#watch-grid .card').length, 20000);
    assert(cards === 2, `two watch cards in the shop (${cards})`);
    const links = [...doc.querySelectorAll('#watch-grid .card a.button')].map((a) => [a.textContent, new URL(a.href).search]);
    assert(links.length === 2 && links.every(([t]) => t === 'Try on'), `a Try on link on each card: ${JSON.stringify(links)}`);
    assert(links.some(([, q]) => q === '?id=field-40'), `the field watch's link opens its page: ${JSON.stringify(links)}`);
    assert(doc.querySelector('#watch-grid .card svg title')?.textContent.includes('40 mm case'), 'the card draws the watch (to scale, titled with its case)');
    assert(![...doc.querySelectorAll('#soon-grid .card h3')].some((h) => /watch/i.test(h.textContent)), 'watches are no longer "coming soon"');
    assert(doc.getElementById('watches') && doc.querySelector('.site-nav a[href="#watches"]'), 'a Watches section, in the navigation');
    shop.remove();
  });

  it('a watch page tries the watch on a sample wrist photo, and the size picker switches the strap', async () => {
    const product = await page('/examples/product.html?id=field-40');
    const doc = product.contentDocument;
    const rows = await until('the size table', () => doc.querySelectorAll('#size-table tbody tr').length, 20000);
    assert(rows === 3, `the size table lists S, M, L (${rows})`);
    const firstRow = doc.querySelector('#size-table tbody tr td').textContent;
    assert(firstRow === '135-165 mm', `S fits 135-165 mm wrists (${firstRow})`);
    assert(doc.getElementById('product-colour').textContent.startsWith('watch · '), doc.getElementById('product-colour').textContent);
    const samples = [...doc.querySelectorAll('#sample-list button')].map((b) => b.dataset.url);
    assert(samples.length >= 1 && samples.every((u) => u.startsWith('/assets/media/hands/')), `the samples are wrist photos: ${samples}`);
    const tape = doc.querySelector('#fit-hint + tryon-measurement');
    assert(tape?.getAttribute('measure') === 'wrist-circumference', 'a wrist tape-measure field after the fit hint');

    const viewer = doc.getElementById('viewer');
    const fits = [];
    viewer.addEventListener('tryon-fit', (e) => fits.push(e.detail));
    const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 180000);
    doc.getElementById('start-photo').click();
    await tracked;
    assert(String(viewer.src).endsWith(samples[0]), `the viewer shows the first wrist photo (${viewer.src})`);
    const fit = await until('a tryon-fit', () => fits.at(-1), 20000);
    const m = fit.measures;
    assert(fit.sizeId === 'm' && m.strapMin === 150 && m.strapMax === 190, `the report is of the default M strap: ${JSON.stringify(m)}`);
    assert(m.wristCircumference > 100 && m.wristCircumference < 260, `a wrist circumference (${m.wristCircumference})`);
    assert(['s', 'm', 'l'].includes(fit.recommendedSize), `a size is recommended (${fit.recommendedSize})`);
    const face = await until('the wrist in the fit panel', () => /\d+ mm/.test(doc.getElementById('fit-face').textContent) && doc.getElementById('fit-face').textContent, 5000);
    const suggested = doc.getElementById('fit-diff').textContent;
    const hint = doc.getElementById('fit-hint').textContent;
    const drawn = drawnPixels(viewer);
    console.log(`watch demo (${samples[0].split('/').pop()}): ${drawn} px drawn; wrist ${face}; strap ${doc.getElementById('fit-frame').textContent}; suggested ${suggested}; case ${doc.getElementById('fit-pd').textContent}; scale ${doc.getElementById('fit-scale').textContent}; "${hint}"`);
    await shot(viewer, 'photo');
    // The panel paints the latest report within 200 ms, and a still's reports settle over its first frames
    // (the hand's world-size median fills up): the panel's wrist is the latest report's once it has painted.
    await until('the panel shows the latest report\'s wrist', () => doc.getElementById('fit-face').textContent.includes(`${Math.round(fits.at(-1).measures.wristCircumference)} mm`), 5000);
    assert(/^[SML] \(\d+-\d+ mm\)$/.test(suggested), `the panel suggests a size (${suggested})`);
    // The panel paints the latest report within 200 ms (a readable rate), so the hint may trail the last event briefly.
    await until('the hint is the SDK\'s advice of the latest report', () => doc.getElementById('fit-hint').textContent === fits.at(-1).advice, 5000);
    assert(drawn > 500, `the watch is drawn on the photo (${drawn} px)`);

    // The picker (the SDK's <tryon-size-picker>) switches to L: the table, the facts and the report follow.
    const retracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 180000);
    const button = await until('the picker', () => doc.getElementById('picker').shadowRoot?.querySelector('button[data-size="l"]'), 20000);
    button.click();
    await retracked;
    await until('L marked in the size table', () => doc.querySelector('#size-table tr[aria-current="true"]')?.dataset.size === 'l', 5000);
    assert(viewer.sizeOf() === 'l', `the viewer wears L (${viewer.sizeOf()})`);
    const after = await until('a report of L', () => fits.at(-1)?.sizeId === 'l' && fits.at(-1), 20000);
    assert(after.measures.strapMin === 170 && after.measures.strapMax === 210, `the report is of L's strap: ${JSON.stringify(after.measures)}`);
    const strap = await until("the panel on L's strap", () => doc.getElementById('fit-frame').textContent === '170-210 mm' && /\bL strap\b/.test(doc.getElementById('fit-hint').textContent), 5000);
    assert(strap, 'the fit panel reads the L strap');

    // The card step measures the hand on a watch page: its text says beside the fingers, and its button opens
    // the viewer's corner editor (this photo has no card); cancelling keeps everything as it was.
    assert(doc.getElementById('crumb-category').textContent === 'Watches', `the breadcrumb names the category (${doc.getElementById('crumb-category').textContent})`);
    assert(/beside the fingers/.test(doc.getElementById('card-how').textContent), `the card step is the hand's: ${doc.getElementById('card-how').textContent}`);
    doc.getElementById('measure-card').click();
    const editor = await until("the viewer's corner editor", () => viewer.shadowRoot.querySelector('[part="card-editor"]'), 60000);
    assert(editor, 'the corner editor opens');
    viewer.shadowRoot.querySelector('[part="card-cancel"]').click();
    const result = await until('the card result', () => /cancelled/.test(doc.getElementById('card-result').textContent) && doc.getElementById('card-result').textContent, 10000);
    assert(result, 'the page says the card measurement was cancelled');
    assert(viewer.handScale === null, 'no hand scale after a cancel');
    product.remove();
  });
});
