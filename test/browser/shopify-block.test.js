// The Shopify theme app block (examples/shopify): blocks/tryon.liquid rendered with liquidjs against sample
// product data by test/shopify-site.mjs (Shopify's tags and filters stubbed), served with the extension's
// assets from another origin (the "CDN"), opened in an iframe. Without the try-on metafield the block renders
// nothing and the SDK is never downloaded; with it, a "Try on" button, and a tap loads the SDK (classic
// build), mounts the metafield's spec at the block's default size, and glasses are drawn over the eyes of the
// photo the block's settings name.
import { assert } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import { drawnOverEyes, until } from './helpers/pages.js';

const SDK = /truesize-tryon\.classic\.js|tracking-worker\.js/;

async function openPage(name) {
  const iframe = document.createElement('iframe');
  iframe.style.cssText = 'width: 520px; height: 800px; border: 0';
  iframe.allow = 'camera';
  const loaded = new Promise((resolve, reject) => {
    iframe.onload = resolve;
    iframe.onerror = reject;
  });
  iframe.src = `/shopify-site/${name}.html`;
  document.body.append(iframe);
  await loaded;
  const win = iframe.contentWindow;
  const errors = [];
  win.addEventListener('error', (e) => errors.push(e.message));
  const resources = () => win.performance.getEntriesByType('resource').map((e) => e.name);
  // The loader is a deferred script: it has run by `load`.
  await until('the loader script loaded', () => resources().some((u) => u.includes('tryon-loader.js')));
  return { iframe, win, doc: iframe.contentDocument, errors, resources };
}

async function gzipSize(text) {
  const stream = new Blob([text]).stream().pipeThrough(new CompressionStream('gzip'));
  return (await new Response(stream).arrayBuffer()).byteLength;
}

describe('Shopify theme app block (examples/shopify, rendered with liquidjs)', function () {
  this.timeout(180000);

  it('without the metafield: no button, no viewer, no SDK download; the loader is under 10 KB gzipped', async () => {
    const { iframe, win, doc, errors, resources } = await openPage('without-metafield');
    try {
      const loaderUrl = resources().find((u) => u.includes('tryon-loader.js'));
      const loader = await (await fetch(loaderUrl)).text();
      const gz = await gzipSize(loader);
      console.log(`shopify loader: ${loader.length} bytes, ${gz} bytes gzipped (budget 10240)`);
      assert(gz < 10 * 1024, `the loader is under 10 KB gzipped (${gz} bytes)`);
      assert(new URL(loaderUrl).origin !== win.location.origin, `the block's assets come from the "CDN" (${loaderUrl})`);
      await new Promise((r) => setTimeout(r, 500));
      assert(!doc.querySelector('[data-truesize-tryon], button, tryon-viewer, tryon-size-picker'), `the block rendered nothing: ${doc.querySelector('.shopify-app-block').innerHTML.trim()}`);
      assert(!win.customElements.get('tryon-viewer'), 'the SDK did not run');
      assert(!resources().some((u) => SDK.test(u)), `no SDK file was downloaded: ${resources().join(', ')}`);
      assert(errors.length === 0, `page errors: ${errors.join('; ')}`);
    } finally {
      iframe.remove();
    }
  });

  it('the French locale labels the button', async () => {
    const { iframe, doc } = await openPage('with-metafield-fr');
    try {
      const button = doc.querySelector('[data-truesize-tryon-open]');
      assert(button.textContent.trim() === 'Essayer', `button "${button.textContent}"`);
      assert(doc.querySelector('tryon-size-picker').getAttribute('aria-label') === 'Tailles', 'picker label from locales/fr.json');
    } finally {
      iframe.remove();
    }
  });

  it('with the metafield: tapping "Try on" loads the SDK, mounts the spec at the default size and draws glasses on the photo', async () => {
    const { iframe, win, doc, errors, resources } = await openPage('with-metafield');
    try {
      const button = doc.querySelector('[data-truesize-tryon-open]');
      const viewer = doc.querySelector('tryon-viewer');
      assert(button && button.textContent.trim() === 'Try on', `a "Try on" button (${button?.outerHTML})`);
      assert(viewer && viewer.hidden && win.getComputedStyle(viewer).display === 'none', 'the viewer is there, hidden until the tap');
      assert(win.getComputedStyle(button).backgroundColor === 'rgb(10, 92, 54)', `the accent colour setting colours the button (${win.getComputedStyle(button).backgroundColor})`);
      assert(viewer.getAttribute('asset-base') === '/assets/' && viewer.getAttribute('src') === '/assets/media/faces/face_frontal_obama_pd.jpg', 'settings mapped to attributes');
      assert(/^Aviator "Gold" <limited> on your camera image/.test(viewer.getAttribute('alt')) && viewer.getAttribute('aria-label') === viewer.getAttribute('alt'), `alt from the product title, escaped (${viewer.getAttribute('alt')})`);
      await new Promise((r) => setTimeout(r, 500));
      assert(!resources().some((u) => SDK.test(u)) && !win.customElements.get('tryon-viewer'), 'nothing of the SDK before the tap');

      const fit = waitForEvent(viewer, 'tryon-fit', () => true, 120000);
      const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
      const t0 = performance.now();
      button.click();
      const { detail } = await fit;
      const photo = (await tracked).detail;
      assert(photo.faceFound && photo.src.endsWith('/assets/media/faces/face_frontal_obama_pd.jpg'), `the photo of the block's setting was tracked (${JSON.stringify(photo)})`);
      const sdkUrl = resources().find((u) => u.includes('truesize-tryon.classic.js'));
      assert(sdkUrl && new URL(sdkUrl).origin !== win.location.origin, `the SDK came from the extension's assets on the CDN (${sdkUrl})`);
      assert(!viewer.hidden && win.getComputedStyle(viewer).display !== 'none' && button.getAttribute('aria-expanded') === 'true', 'the viewer is shown');
      assert(viewer.product?.id === 'aviator-gold' && viewer.size === '54' && detail.sizeId === '54', `the metafield's spec at the block's default size (product ${viewer.product?.id}, size ${viewer.size})`);
      assert(detail.measures.frameWidth === 140, `fit for the 54 size: frame ${detail.measures.frameWidth} mm`);
      const picker = doc.querySelector('tryon-size-picker');
      await until('the size picker lists the sizes', () => picker.shadowRoot?.querySelectorAll('button').length === 2);
      assert(!picker.hidden, 'the size picker is shown');
      const px = drawnOverEyes(viewer);
      console.log(`shopify block: tap to first fit ${((performance.now() - t0) / 1000).toFixed(1)} s; ${px.n} glasses pixels, centroid ${px.off.toFixed(1)} px from the eyes (gap ${px.eyeGap.toFixed(1)} px); face ${detail.measures.faceWidth.toFixed(0)} mm`);
      assert(px.n > 500, `glasses drawn (${px.n} pixels)`);
      assert(px.off < px.eyeGap * 0.5, `glasses over the eyes (${px.off.toFixed(1)} px off, eye gap ${px.eyeGap.toFixed(1)} px)`);
      assert(errors.length === 0, `page errors: ${errors.join('; ')}`);

      // A second tap closes it; a third shows the same product again without a second download.
      button.click();
      await until('closed', () => viewer.hidden && button.getAttribute('aria-expanded') === 'false');
      button.click();
      await until('reopened', () => !viewer.hidden && !button.disabled);
      assert(resources().filter((u) => u.includes('truesize-tryon.classic.js')).length === 1, 'the SDK was downloaded once');
    } finally {
      iframe.remove();
    }
  });
});
