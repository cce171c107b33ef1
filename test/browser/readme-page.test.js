// The README's integration pages, exactly as written, on the package as `npm pack` ships it: the module page
// (import map + `import 'truesize-tryon/define'`) and the classic <script src> page. test/readme-site.mjs builds
// them once per run from the README and the tarball, with an asset folder filled by
// `npx truesize-tryon assets`, and serves them untransformed under /readme-site/ (no access to src/).
// Each page loads in an iframe, mounts glasses on the fake camera by itself; the test then switches the
// viewer to a photo (the fake camera's face is small) and reads the viewer's canvas back: glasses drawn over
// the eyes.
import { assert } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import { drawnOverEyes, until } from './helpers/pages.js';

const PHOTO = '/assets/media/faces/face_frontal_earrings_facepaint_cc0.png';

async function openPage(path, srcdoc = null) {
  const iframe = document.createElement('iframe');
  iframe.style.cssText = 'width: 660px; height: 560px; border: 0';
  iframe.allow = 'camera';
  const loaded = new Promise((resolve, reject) => {
    iframe.onload = resolve;
    iframe.onerror = reject;
  });
  if (srcdoc) iframe.srcdoc = srcdoc;
  else iframe.src = path;
  document.body.append(iframe);
  await loaded;
  const win = iframe.contentWindow;
  const errors = [];
  win.addEventListener('error', (e) => errors.push(e.message));
  const viewer = await until(`${path}: <tryon-viewer> defined`, () => {
    const v = win.document.querySelector('tryon-viewer');
    return win.customElements.get('tryon-viewer') && v?.shadowRoot ? v : null;
  }, 30000).catch(async (error) => {
    // Why: an import the import map does not resolve, or a script URL that is not there.
    const map = win.document.querySelector('script[type="importmap"]');
    const imports = map ? JSON.parse(map.textContent).imports : {};
    const bare = [...win.document.querySelectorAll('script[type="module"]')].flatMap((s) => [...s.textContent.matchAll(/import\s+(?:[^'"]*from\s+)?['"]([^'"./][^'"]*)['"]/g)].map((m) => m[1]));
    const unmapped = bare.filter((spec) => !(spec in imports) && !Object.keys(imports).some((k) => k.endsWith('/') && spec.startsWith(k)));
    const urls = [...Object.values(imports).filter((u) => !u.endsWith('/')), ...[...win.document.scripts].map((s) => s.getAttribute('src')).filter(Boolean)];
    const missing = [];
    for (const u of urls) if (!(await fetch(new URL(u, win.location.href))).ok) missing.push(u);
    throw new Error(`${error.message}: bare imports the import map does not resolve: [${unmapped.join(', ')}]; URLs not served: [${missing.join(', ')}]`);
  });
  // The page's own mount() resolves (a product is shown) or fails (mount-failed, the viewer says why).
  await until(`${path}: the page's mount() settled`, () => viewer.product || viewer.hasAttribute('mount-failed'), 90000);
  assert(!viewer.hasAttribute('mount-failed'), `${path}: mount failed: ${viewer.shadowRoot.querySelector('.error-text')?.textContent}`);
  assert(errors.length === 0, `${path}: page errors: ${errors.join('; ')}`);
  return { iframe, win, viewer };
}

async function triesOnAPhoto(path, srcdoc = null) {
  const { iframe, viewer } = await openPage(path, srcdoc);
  try {
    assert(viewer.getAttribute('source') === 'camera', `${path}: the page starts the camera (source=${viewer.getAttribute('source')})`);
    const fit = waitForEvent(viewer, 'tryon-fit', () => viewer.getAttribute('source') === 'image', 90000);
    viewer.src = PHOTO;
    const { detail } = await fit;
    await new Promise((r) => iframe.contentWindow.requestAnimationFrame(() => iframe.contentWindow.requestAnimationFrame(r)));
    const px = drawnOverEyes(viewer, { render: false });
    console.log(`${path}: ${px.n} glasses pixels (${(px.fraction * 100).toFixed(1)} % of the canvas), centroid ${px.off.toFixed(1)} px from the eyes (gap ${px.eyeGap.toFixed(1)} px); fit frame ${detail.measures.frameWidth} mm, face ${detail.measures.faceWidth.toFixed(0)} mm`);
    assert(px.n > 500, `${path}: glasses drawn (${px.n} pixels)`);
    assert(px.off < px.eyeGap * 0.5, `${path}: glasses over the eyes (${px.off.toFixed(1)} px off, eye gap ${px.eyeGap.toFixed(1)} px)`);
    return { iframe, viewer };
  } catch (error) {
    iframe.remove();
    throw error;
  }
}

describe('README integration pages (npm pack tarball, as written)', function () {
  this.timeout(180000);

  it('the module page (import map) draws glasses; a failed mount says why on the viewer', async () => {
    const { iframe, viewer } = await triesOnAPhoto('/readme-site/index.html');
    try {
      // With nothing mounted, a mount() that rejects leaves a message on the viewer, not a bare image.
      viewer.unmount();
      let code = null;
      await viewer.mount({ type: 'glasses', id: 'broken', sizes: [] }).catch((e) => (code = e.code));
      assert(code === 'invalid-spec', `rejected with invalid-spec (got ${code})`);
      const overlay = viewer.shadowRoot.querySelector('[part="error"]');
      const text = overlay.textContent.trim();
      assert(viewer.hasAttribute('mount-failed') && iframe.contentWindow.getComputedStyle(overlay).display !== 'none', 'the error overlay is shown');
      assert(/could not start/i.test(text) && text.length > 30, `the overlay says why: "${text}"`);
      await viewer.mount({ type: 'glasses', id: 'ok', sizes: [{ id: '52', lensWidth: 52, bridgeWidth: 18, templeLength: 140, frameWidth: 135, lensHeight: 40 }] });
      assert(!viewer.hasAttribute('mount-failed') && iframe.contentWindow.getComputedStyle(overlay).display === 'none', 'a later mount clears it');
    } finally {
      iframe.remove();
    }
  });

  it('the classic <script src> page draws glasses (IIFE, workers beside the script, TrueSizeTryOn global)', async () => {
    const { iframe } = await triesOnAPhoto('/readme-site/classic.html');
    try {
      const g = iframe.contentWindow.TrueSizeTryOn;
      assert(g && typeof g.TryOnError === 'function' && typeof g.TryOnViewer === 'function', 'the API is on window.TrueSizeTryOn');
      const scripts = [...iframe.contentDocument.scripts];
      assert(scripts.every((s) => s.type !== 'module'), 'no module script on the page');
    } finally {
      iframe.remove();
    }
  });

  it('the classic page with the SDK on another origin (a CDN) starts its workers', async () => {
    // The same page, but the script tag points at the SDK on another origin (as a Shopify theme's assets on
    // the CDN): browsers start workers only from the page's origin, so the SDK wraps them in a blob.
    const other = location.hostname === '127.0.0.1' ? 'localhost' : '127.0.0.1';
    const cdn = `${location.protocol}//${other}:${location.port}/readme-site/`;
    const page = await (await fetch('/readme-site/classic.html')).text();
    const script = 'src="node_modules/truesize-tryon/dist/truesize-tryon.classic.js"';
    assert(page.includes(script), `the README's classic page loads ${script}`);
    const srcdoc = page.replace('<meta charset="utf-8">', '<meta charset="utf-8"><base href="/readme-site/">').replace(script, `src="${cdn}node_modules/truesize-tryon/dist/truesize-tryon.classic.js"`);
    const { iframe } = await triesOnAPhoto('classic page, SDK from another origin', srcdoc);
    try {
      const src = [...iframe.contentDocument.scripts].map((s) => s.src).find((s) => s.includes('truesize-tryon.classic.js'));
      assert(new URL(src).origin !== iframe.contentWindow.origin, `the SDK came from another origin (${src}, page ${iframe.contentWindow.origin})`);
    } finally {
      iframe.remove();
    }
  });
});
