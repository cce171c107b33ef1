// The React examples (examples/react), bundled with esbuild by test/react-site.mjs: the typed wrapper
// truesize-tryon/react under React 18.3.1 and under React 19, and <tryon-viewer> straight in React 19's JSX.
// Each page renders into its own iframe and tries the glasses on a photo: the events reach the app's
// callbacks (size, fit, tracking, shown in its DOM), glasses are drawn over the eyes, and choosing the other
// size in the app (the size prop, or setSize through the ref in the JSX example) switches the drawn size.
import { assert } from './helpers/assert.js';
import { drawnOverEyes, until } from './helpers/pages.js';

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';

/**
 * The drawn glasses with their temples (parts named temple-*) hidden: on a face wider than the frame the
 * temples splay out to the sides of the head, and the widest drawn point is theirs, the same for either size.
 */
function frontOverEyes(viewer) {
  const temples = [];
  viewer.stage.root.traverse((o) => { if (o.name.startsWith('temple-') && o.visible) temples.push(o); });
  temples.forEach((t) => (t.visible = false));
  try {
    return drawnOverEyes(viewer);
  } finally {
    temples.forEach((t) => (t.visible = true));
    viewer.stage.render();
  }
}

async function tryOnPage(variant, major) {
  const iframe = document.createElement('iframe');
  iframe.style.cssText = 'width: 520px; height: 900px; border: 0';
  const loaded = new Promise((resolve, reject) => {
    iframe.onload = resolve;
    iframe.onerror = reject;
  });
  iframe.src = `/react-site/${variant}.html?photo=${encodeURIComponent(PHOTO)}&assets=/assets/`;
  document.body.append(iframe);
  await loaded;
  const win = iframe.contentWindow;
  const doc = iframe.contentDocument;
  try {
    const text = (sel) => doc.querySelector(sel)?.textContent ?? '';
    await until(`${variant}: rendered`, () => text('[data-react-version]'), 30000).catch(async (e) => {
      const js = await fetch(`/react-site/${variant}.js`);
      throw new Error(`${e.message} (bundle: ${js.status} ${js.ok ? '' : await js.text()})`);
    });
    assert(text('[data-react-version]').startsWith(`React ${major}.`), `${variant}: rendered by ${text('[data-react-version]')}`);
    const viewer = doc.querySelector('tryon-viewer');
    assert(win.customElements.get('tryon-viewer') && viewer.shadowRoot, `${variant}: <tryon-viewer> is defined and upgraded`);
    assert(viewer.getAttribute('asset-base') === '/assets/' && viewer.getAttribute('src') === PHOTO, `${variant}: props reached the element (asset-base ${viewer.getAttribute('asset-base')}, src ${viewer.getAttribute('src')})`);

    // First size: the spec's first (no size chosen yet): the fit and tracking callbacks fill the app's DOM.
    await until(`${variant}: onFit for size 50`, () => /^size 50: frame 132 mm, face \d+ mm\./.test(text('[data-fit]')), 90000);
    assert(text('[data-tracking]') === 'tracking', `${variant}: onTrackingChange (${text('[data-tracking]')})`);
    const buttons = [...doc.querySelectorAll('[data-size]')];
    assert(buttons.map((b) => b.dataset.size).join() === '50,54' && buttons.map((b) => b.textContent).join() === '50-20,54-20', `${variant}: size buttons ${buttons.map((b) => b.textContent)}`);
    await until(`${variant}: onSizeChange marks 50`, () => buttons[0].getAttribute('aria-checked') === 'true', 90000);
    assert(viewer.size === '50' && viewer.product?.id === 'round-tortoise', `${variant}: mounted at 50 (${viewer.product?.id} ${viewer.size})`);
    await new Promise((r) => setTimeout(r, 1500)); // the photo's 15 tracked frames
    const small = frontOverEyes(viewer);
    assert(small.n > 500 && small.off < small.eyeGap * 0.5, `${variant}: glasses over the eyes (${small.n} pixels, ${small.off.toFixed(1)} px off, eye gap ${small.eyeGap.toFixed(1)} px)`);

    // The app's other size: state -> size prop (wrapper) or setSize() on the ref (JSX) -> tryon-size-change.
    buttons[1].click();
    await until(`${variant}: onFit for size 54`, () => /^size 54: frame 140 mm/.test(text('[data-fit]')), 90000);
    assert(viewer.size === '54' && buttons[1].getAttribute('aria-checked') === 'true' && buttons[0].getAttribute('aria-checked') === 'false', `${variant}: size 54 selected (viewer ${viewer.size})`);
    await new Promise((r) => setTimeout(r, 1500));
    const large = frontOverEyes(viewer);
    const ratio = large.width / small.width;
    console.log(`${variant} (${text('[data-react-version]')}): 50 -> ${small.width.toFixed(1)} px wide (${small.n} px), 54 -> ${large.width.toFixed(1)} px wide; ratio ${ratio.toFixed(3)} (frames 140 / 132 = ${(140 / 132).toFixed(3)}); ${text('[data-fit]')}`);
    assert(ratio > 1.02 && ratio < 1.1, `${variant}: the 54 frame is drawn wider than the 50 (${ratio.toFixed(3)})`);
    assert(!doc.querySelector('[data-error]'), `${variant}: no onError: ${text('[data-error]')}`);
    return { iframe, win, doc, viewer };
  } catch (error) {
    iframe.remove();
    throw error;
  }
}

describe('React examples (bundled with esbuild)', function () {
  this.timeout(180000);

  it('truesize-tryon/react under React 18: props, callbacks, ref and the size prop', async () => {
    const { iframe } = await tryOnPage('react18-wrapper', 18);
    iframe.remove();
  });

  it('truesize-tryon/react under React 19', async () => {
    const { iframe } = await tryOnPage('react19-wrapper', 19);
    iframe.remove();
  });

  it('React 19 with <tryon-viewer> in JSX (typed by tryon-jsx.d.ts): ontryon-* listeners and properties', async () => {
    const { iframe, viewer } = await tryOnPage('react19-jsx', 19);
    try {
      // React 19 set src as the property (it is one), asset-base as an attribute (no such property).
      assert(viewer.src === '/assets/media/faces/face_frontal_obama_pd.jpg' || viewer.src.endsWith(PHOTO), `src property ${viewer.src}`);
    } finally {
      iframe.remove();
    }
  });
});
