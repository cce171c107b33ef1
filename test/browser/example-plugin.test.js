// The third-party example plugin (examples/plugins/headband/headband.js) on real photos, through the
// published entries only: the plugin imports 'truesize-tryon/plugin' and three, the test registers it with
// registerItemType from 'truesize-tryon' (the dev server resolves both through package.json's exports, to
// /dist/plugin.js and /dist/index.js, the same modules /dist/define.js uses). Real MediaPipe, real WebGL.
// Pixel checks against references that do not come from the plugin's matrices: MediaPipe's landmarks, the
// spec's circumference turned into a breadth here (numerically, not with the plugin's formula) and
// projected with the frame's intrinsics at the tracked forehead's depth. Screenshots (canvas over the
// photo) go to /tmp/shots/headband-<case>.png.
import '/dist/define.js';
import { registerItemType, registeredItemTypes } from 'truesize-tryon';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { canvasOf, drawn, makeViewer, renderPixels, screenshot as shot } from './helpers/viewer.js';

const FACES = '/assets/media/faces/';
const FRONTAL = `${FACES}face_frontal_obama_pd.jpg`;
const TURNED = `${FACES}face_threequarter_backlit_cc0.png`; // yaw about -32 deg (media MANIFEST)

registerItemType('headband', () => import('/examples/plugins/headband/headband.js').then((m) => m.default));

const BAND = { width: 40, thickness: 4, color: '#e0118f' };
const SIZES = [
  { id: 's', label: 'S', headCircumference: { min: 540, max: 550 } },
  { id: 'm', label: 'M', headCircumference: { min: 560, max: 570 } },
  { id: 'l', label: 'L', headCircumference: { min: 580, max: 590 } },
];
const spec = (extra = {}) => ({ type: 'headband', id: 'test-band', units: 'mm', band: BAND, sizes: SIZES, defaultSize: 'm', ...extra });

/** Perimeter of the ellipse with semi-axes a, b, by numeric integration (Simpson, 2000 intervals). */
function perimeter(a, b) {
  const n = 2000;
  const f = (t) => Math.hypot(a * Math.sin(t), b * Math.cos(t));
  let s = f(0) + f(Math.PI / 2);
  for (let i = 1; i < n; i++) s += (i % 2 ? 4 : 2) * f((i * Math.PI) / 2 / n);
  return 4 * (s * (Math.PI / 2 / n)) / 3;
}

/**
 * The band's inner half-breadth (mm) for a size: the README's geometry (worn at the middle of the size's
 * head circumferences, an ellipse of breadth / length 0.78), solved here by bisection on the perimeter.
 */
function halfBreadth(size, aspect = 0.78) {
  const c = (size.headCircumference.min + size.headCircumference.max) / 2;
  let lo = 10, hi = 200;
  for (let i = 0; i < 60; i++) {
    const b = (lo + hi) / 2;
    if (perimeter(aspect * b, b) < c) lo = b; else hi = b;
  }
  const b = (lo + hi) / 2;
  return { a: aspect * b, b };
}

async function tryOn(url, productSpec) {
  const img = await loadImage(url);
  const viewer = makeViewer(img, { handOcclusion: true });
  const tracked = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 120000);
  viewer.src = url;
  await viewer.mount(productSpec);
  const detail = (await tracked).detail;
  assert(detail.faceFound, `a face is found on ${url}`);
  return { viewer, img };
}

/** Renders the stage (optionally without any occluder: the host's and the band's own) and returns its pixels. */
function render(viewer, { occluders = true } = {}) {
  return renderPixels(viewer, { hide: occluders ? [] : [viewer.stage.occluders, viewer.stage.root.getObjectByName('headband-head')] });
}

function landmark(viewer, img, id) {
  const canvas = canvasOf(viewer);
  const p = viewer.frameState.face.landmarks[id];
  return { x: (p.x * canvas.width) / img.naturalWidth, y: (p.y * canvas.height) / img.naturalHeight };
}

/** Face references in canvas pixels: brow line, forehead top (10), nose tip, chin, ear-level silhouette. */
function faceRefs(viewer, img) {
  const lm = (id) => landmark(viewer, img, id);
  const brow = (lm(105).y + lm(334).y) / 2;
  const top = lm(10);
  const chin = lm(152);
  const right = lm(234), left = lm(454);
  return {
    brow, top, chin, nose: lm(1),
    // The top of the head lies above the hairline (10) by at most about 0.6 of the hairline-to-chin height.
    headTop: top.y - 0.6 * (chin.y - top.y),
    silhouette: { minX: Math.min(right.x, left.x), maxX: Math.max(right.x, left.x) },
  };
}

async function screenshot(viewer, img, name, options) {
  await shot(viewer, img, `headband-${name}.png`, () => render(viewer, options));
}

/** Horizontal extent (px) of the drawn band: the 2nd to 98th percentile of its columns (antialiasing, stray pixels). */
function drawnWidth(d) {
  const xs = d.pts.map((p) => p.x).sort((a, b) => a - b);
  return xs[Math.floor(xs.length * 0.98)] - xs[Math.floor(xs.length * 0.02)];
}

/** The outer breadth the size should show, in canvas px: fx x 2 (a + thickness) / depth of the band's centre. */
function expectedWidthPx(viewer, img, size) {
  const frame = viewer.frameState;
  const face = frame.face;
  const { a, b } = halfBreadth(size);
  // The band's centre lies b behind the forehead along the head's forward axis (camera frame, OpenCV).
  const r = face.pose.rotation;
  const forward = { x: r[2], y: r[5], z: r[8] };
  const foreheadZ = (face.points[151].z + face.points[10].z) / 2;
  const z = foreheadZ - b * forward.z;
  const scale = canvasOf(viewer).width / img.naturalWidth;
  return { px: (frame.intrinsics.fx * 2 * (a + BAND.thickness) * scale) / z, a, z };
}

describe('example plugin: a third-party headband registered with registerItemType (real MediaPipe, real WebGL)', function () {
  this.timeout(300000);

  it('is registered through the public entry', () => {
    assert(registeredItemTypes().includes('headband'), `registered: ${registeredItemTypes().join(', ')}`);
  });

  it('frontal photo: drawn on the forehead at the size\'s real breadth, the back hidden by the head, S < M < L', async () => {
    const { viewer, img } = await tryOn(FRONTAL, spec());
    try {
      // Each size on the face (setSize re-tracks the photo): S, L, then M, which the checks below use.
      const widths = {};
      for (const id of ['s', 'l', 'm']) {
        const done = waitForEvent(viewer, 'tryon-photo-tracked', () => true, 60000);
        await viewer.setSize(id);
        await done;
        // The size's breadth is read without the occluders: with them, the head model hides the band's sides
        // wherever it is wider than the band, which is a matter of this face's head, not of the size.
        widths[id] = { px: drawnWidth(drawn(render(viewer, { occluders: false }))), scale: viewer.frameState.face.modelScale };
        await screenshot(viewer, img, `frontal-${id}`);
      }
      await screenshot(viewer, img, 'frontal-m-no-occluders', { occluders: false });
      const ref = faceRefs(viewer, img);
      const shown = drawn(render(viewer));
      const bare = drawn(render(viewer, { occluders: false }));
      const expected = expectedWidthPx(viewer, img, SIZES[1]);
      const width = drawnWidth(shown);
      const margin = 0.15 * (ref.silhouette.maxX - ref.silhouette.minX);
      console.log(
        `frontal M: ${shown.count} px drawn (${bare.count} without occluders); centroid y ${shown.centroid.y.toFixed(0)} ` +
        `(brows ${ref.brow.toFixed(0)}, hairline ${ref.top.y.toFixed(0)}, head top >= ${ref.headTop.toFixed(0)}); lowest ${shown.box.maxY} (nose ${ref.nose.y.toFixed(0)}); ` +
        `x ${shown.box.minX}..${shown.box.maxX} (silhouette ${ref.silhouette.minX.toFixed(0)}..${ref.silhouette.maxX.toFixed(0)}); ` +
        `width ${width} px vs ${expected.px.toFixed(1)} px expected (a = ${expected.a.toFixed(1)} mm at z = ${expected.z.toFixed(0)} mm, fx ${viewer.frameState.intrinsics.fx.toFixed(0)}, ` +
        `modelScale ${viewer.frameState.face.modelScale.toFixed(3)}); fit ${JSON.stringify(viewer.fitReport?.measures ?? null)}`,
      );
      assert(shown.count > 1000, `the band draws ${shown.count} px`);
      assert(shown.centroid.y < ref.brow && shown.centroid.y > ref.headTop, `band centroid y ${shown.centroid.y.toFixed(0)} between the brows (${ref.brow.toFixed(0)}) and the top of the head (${ref.headTop.toFixed(0)})`);
      assert(shown.box.maxY < ref.nose.y, `no band pixel below the nose tip (lowest ${shown.box.maxY}, nose ${ref.nose.y.toFixed(0)})`);
      assert(Math.abs(width / expected.px - 1) < 0.15, `drawn breadth ${width} px within 15 % of ${expected.px.toFixed(1)} px`);
      // The back half exists and the head hides it: without occluders it shows (below the front, over the
      // forehead); with them everything drawn lies within the head's width.
      assert(bare.count > shown.count * 1.1, `occluders hide the back of the band (${bare.count} px without, ${shown.count} with)`);
      assert(bare.box.maxY > shown.box.maxY, 'without occluders the back half shows below the front band');
      assert(shown.box.minX > ref.silhouette.minX - margin && shown.box.maxX < ref.silhouette.maxX + margin, 'the band lies within the head\'s width');
      // Fit: the temples' breadth measured on the face (no verdict: a circumference cannot be measured) and the band's own.
      const fit = viewer.fitReport;
      assert(fit && fit.fit === undefined && fit.recommendedSize === undefined, 'no verdict, no recommended size');
      assert(fit.measures.templeBreadth > 100 && fit.measures.templeBreadth < 170, `temple breadth ${fit.measures.templeBreadth} mm`);
      assert(Math.abs(fit.measures.bandBreadth - 2 * expected.a) < 0.5, `band breadth ${fit.measures.bandBreadth} mm = 2a (${(2 * expected.a).toFixed(1)} mm)`);
      assert(fit.uncertainty.templeBreadth > 0, 'temple breadth has an uncertainty');

      // Real size: S and L against M, the ratio of their outer breadths (on the same face scale).
      const outer = (sz) => halfBreadth(sz).a + BAND.thickness;
      const ratioS = widths.s.px / widths.m.px, ratioL = widths.l.px / widths.m.px;
      const wantS = outer(SIZES[0]) / outer(SIZES[1]), wantL = outer(SIZES[2]) / outer(SIZES[1]);
      console.log(`sizes: S ${widths.s.px} px, M ${widths.m.px} px, L ${widths.l.px} px (model scales ${['s', 'm', 'l'].map((k) => widths[k].scale.toFixed(3)).join(', ')}); ` +
        `S/M ${ratioS.toFixed(3)} (want ${wantS.toFixed(3)}), L/M ${ratioL.toFixed(3)} (want ${wantL.toFixed(3)})`);
      assert(widths.s.px < widths.m.px && widths.m.px < widths.l.px, 'S < M < L on the face');
      assert(Math.abs(ratioS / wantS - 1) < 0.03 && Math.abs(ratioL / wantL - 1) < 0.03, 'the sizes differ by their breadths');
    } finally {
      viewer.remove();
    }
  });

  it('turned photo (yaw about 32 deg): drawn too, on the forehead, within the head, none below the nose', async () => {
    const { viewer, img } = await tryOn(TURNED, spec());
    try {
      await screenshot(viewer, img, 'threequarter-m');
      await screenshot(viewer, img, 'threequarter-m-no-occluders', { occluders: false });
      const ref = faceRefs(viewer, img);
      const shown = drawn(render(viewer));
      const bare = drawn(render(viewer, { occluders: false }));
      const faceWidth = ref.silhouette.maxX - ref.silhouette.minX;
      console.log(
        `turned M: ${shown.count} px drawn (${bare.count} without occluders); centroid y ${shown.centroid.y.toFixed(0)} (brows ${ref.brow.toFixed(0)}, head top >= ${ref.headTop.toFixed(0)}); ` +
        `lowest ${shown.box.maxY} (nose ${ref.nose.y.toFixed(0)}); x ${shown.box.minX}..${shown.box.maxX} (silhouette ${ref.silhouette.minX.toFixed(0)}..${ref.silhouette.maxX.toFixed(0)}); fit ${JSON.stringify(viewer.fitReport)}`,
      );
      assert(shown.count > 1000, `the band draws ${shown.count} px`);
      assert(shown.centroid.y < ref.brow && shown.centroid.y > ref.headTop, `band centroid y ${shown.centroid.y.toFixed(0)} between the brows and the top of the head`);
      assert(shown.box.maxY < ref.nose.y, 'no band pixel below the nose tip');
      assert(bare.count > shown.count * 1.1, `occluders hide the far side and the back (${bare.count} px without, ${shown.count} with)`);
      // On a turned head the band wraps round the near side beyond the face's contour (the skull behind it);
      // on the far side the head hides it at the contour (a margin of 10 % of the face's width).
      // The far side is the one the nose points to (the nose tip may even project beyond the far contour).
      const farLeft = ref.nose.x < (ref.silhouette.minX + ref.silhouette.maxX) / 2;
      const beyond = (box) => (farLeft ? ref.silhouette.minX - box.minX : box.maxX - ref.silhouette.maxX);
      const farBeyond = beyond(shown.box), bareBeyond = beyond(bare.box);
      console.log(`turned M: far side ${farLeft ? 'left' : 'right'}, ${farBeyond.toFixed(0)} px beyond the far contour (${bareBeyond.toFixed(0)} px without occluders), face ${faceWidth.toFixed(0)} px wide`);
      assert(farBeyond < 0.1 * faceWidth, `the band passes ${farBeyond.toFixed(0)} px beyond the far contour`);
      assert(shown.box.maxX - shown.box.minX < 1.5 * faceWidth, `band ${shown.box.maxX - shown.box.minX} px wide, face ${faceWidth.toFixed(0)} px`);
      // Turned over 20 degrees: the far temple is off the silhouette, so the plugin measures nothing.
      assert(viewer.fitReport === null, `no temple breadth on a face turned 32 degrees (${JSON.stringify(viewer.fitReport)})`);
    } finally {
      viewer.remove();
    }
  });

  it('rejects an invalid spec with invalid-spec and the JSON path; warns of a misspelt field', async () => {
    const img = await loadImage(FRONTAL);
    const viewer = document.createElement('tryon-viewer');
    viewer.setAttribute('asset-base', '/assets/');
    viewer.style.cssText = 'display:block;width:400px;height:300px';
    document.body.append(viewer);
    try {
      viewer.src = img.src;
      let error = null;
      try {
        await viewer.mount(spec({ sizes: [{ id: 'm', headCircumference: { min: 56, max: 57 } }] })); // cm, not mm
      } catch (e) {
        error = e;
      }
      assert(error, 'mount() rejects');
      assert(error.code === 'invalid-spec', `code ${error.code}`);
      assert(error.path === 'sizes[0].headCircumference.min', `path ${error.path}`);
      assert(/sizes\[0\]\.headCircumference\.min/.test(error.message), error.message);

      error = null;
      try {
        await viewer.mount(spec({ sizes: [{ id: 'm' }] }));
      } catch (e) {
        error = e;
      }
      assert(error?.code === 'invalid-spec' && error.path === 'sizes[0].headCircumference', `missing circumference: ${error?.path}`);

      // One number instead of a range (docs/plugins.md's example), and not both.
      const plugin = (await import('/examples/plugins/headband/headband.js')).default;
      const one = plugin.validate({ type: 'headband', id: 'band-1', sizes: [{ id: 'm', circumference: 570 }] });
      assert(one.sizes[0].headCircumference.min === 570 && one.sizes[0].headCircumference.max === 570, JSON.stringify(one.sizes[0]));
      assert(plugin.sizes(one)[0].description.startsWith('head 57 cm'), plugin.sizes(one)[0].description);
      error = null;
      try {
        plugin.validate({ type: 'headband', id: 'b', sizes: [{ id: 'm', circumference: 570, headCircumference: { min: 560, max: 570 } }] });
      } catch (e) {
        error = e;
      }
      assert(error?.code === 'invalid-spec' && error.path === 'sizes[0].circumference', `both: ${error?.path}`);

      const warned = waitForEvent(viewer, 'tryon-warning', (e) => e.detail.path === 'band.colour', 60000);
      await viewer.mount(spec({ band: { width: 40, thickness: 4, colour: '#00ff00' } }));
      const w = (await warned).detail;
      assert(w.code === 'unknown-spec-field' && w.suggestion === 'color', `warning ${JSON.stringify(w)}`);
    } finally {
      viewer.remove();
    }
  });
});
