// The demo shop's photo tools on a glasses product page (examples/product.html): "Save picture" downloads
// viewer.snapshot() as a JPEG through an <a download>, "Take a photo" is offered only for the camera, and
// "Compare sizes" (<tryon-compare>) shows two sizes on the tracked photo. Real MediaPipe and WebGL, one page
// load and one sample photo (the suite runs on 2 cores). The saved picture is written to
// /tmp/shots/product-photo-tools-saved.jpg.
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { page, until } from './helpers/pages.js';
import { saveShot } from './helpers/viewer.js';

describe('the demo product page: save picture, take a photo, compare sizes', function () {
  this.timeout(300000);

  it('saves the composed picture as a JPEG and compares two sizes on a sample photo', async () => {
    const product = await page('/examples/product.html?id=metro-rectangle');
    const doc = product.contentDocument;
    const win = product.contentWindow;
    await until('the sample photos', () => doc.querySelectorAll('#sample-list button').length, 20000);
    const saveButton = doc.getElementById('save-picture');
    const takeButton = doc.getElementById('take-photo');
    const section = doc.getElementById('compare-section');
    assert(saveButton.disabled && saveButton.textContent === 'Save picture', 'a "Save picture" button, disabled before anything is shown');
    assert(takeButton.hidden && takeButton.textContent === 'Take a photo', '"Take a photo" is hidden before the camera runs');
    assert(section.hidden, 'no size comparison before a photo');

    // The downloads: the blobs the page makes object URLs of, and the <a download> it clicks (not followed).
    const blobs = new Map();
    const create = win.URL.createObjectURL;
    win.URL.createObjectURL = (obj) => {
      const url = create.call(win.URL, obj);
      blobs.set(url, obj);
      return url;
    };
    const downloads = [];
    doc.addEventListener('click', (e) => {
      const a = e.target.closest?.('a[download]');
      if (!a) return;
      e.preventDefault();
      downloads.push({ name: a.download, href: a.href });
    }, true);

    const viewer = doc.getElementById('viewer');
    const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 180000);
    doc.getElementById('start-photo').click();
    const { detail } = await tracked;
    assert(viewer.getAttribute('source') === 'image', `a photo is shown (${viewer.getAttribute('source')})`);
    assert(detail.faceFound, 'the face is found on the sample photo');
    assert(takeButton.hidden, '"Take a photo" stays hidden for a photo');
    await until('"Save picture" enabled', () => !saveButton.disabled, 10000);

    // Compare sizes: the selected size and the recommended one (or the next), each an image with its label.
    await until('the compare section', () => !section.hidden, 60000);
    const compare = doc.getElementById('compare');
    const figures = await until('two pictures in the compare', () => {
      const f = [...compare.shadowRoot.querySelectorAll('figure')];
      return f.length === 2 && f.every((x) => x.querySelector('img').complete && x.querySelector('img').naturalWidth > 0) && f;
    }, 60000);
    const captions = figures.map((f) => f.querySelector('figcaption').textContent);
    const labels = ['S', 'M', 'L'];
    assert(captions.includes('M') && captions.every((c) => labels.includes(c)) && captions[0] !== captions[1], `two sizes, the selected M among them: ${captions}`);
    const img = figures[0].querySelector('img');
    assert(img.naturalWidth === detail.width && img.alt.startsWith('Size '), `each picture is the whole photo with a text alternative (${img.naturalWidth}, "${img.alt}")`);
    assert(section.querySelector('h2').textContent === 'Compare sizes' && /made on this device/.test(section.textContent), 'the section says what it is');

    saveButton.click();
    const download = await until('the download', () => downloads[0], 30000);
    assert(download.name === 'tryon-metro-rectangle-m.jpg', `the file is named after the product and size (${download.name})`);
    const blob = blobs.get(download.href);
    assert(blob instanceof win.Blob && blob.type === 'image/jpeg', `a JPEG Blob (${blob?.type})`);
    const bitmap = await createImageBitmap(blob);
    assert(bitmap.width === detail.width && bitmap.height === detail.height, `at the photo's resolution (${bitmap.width}x${bitmap.height}, photo ${detail.width}x${detail.height})`);
    await saveShot(blob, 'product-photo-tools-saved.jpg');
    await until('"Save picture" enabled again', () => !saveButton.disabled, 5000);
    console.log(`photo tools: saved ${download.name} (${blob.size} bytes, ${bitmap.width}x${bitmap.height}); compare ${captions.join(' / ')}; recommended ${viewer.fitReport?.recommendedSize}`);
    product.remove();
  });
});
