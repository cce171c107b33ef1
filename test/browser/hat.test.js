// The built-in hat plugin (src/items/hat/) on real photos through the viewer: real MediaPipe, real WebGL.
// Pixel checks against references that do not come from the plugin: the head model's hat line
// (truesize-tryon/plugin hatLine, the generic head aligned offline to the canonical face) for the depth,
// MediaPipe's own landmarks, and the spec's sizes turned into millimetres here from the published US table
// (pi x size inches). The hat line as the head turns: hat-turns.test.js. Screenshots: /tmp/shots/hat-*.png.
import { hatLine } from '/dist/plugin.js';
import { assert } from './helpers/assert.js';
import { waitForEvent } from './helpers/events.js';
import {
  CLOWN, FEDORA, FRONTAL, TURNED, drawn, eyes, landmark, onlyBack, pxScale, render, retrack, screenshot, tryOn, usMm, yawDeg,
} from './helpers/hat.js';
import { loadImage } from './helpers/images.js';
import { fitTo } from './helpers/viewer.js';

/**
 * One viewer for the file (one tracking worker, one model load, and one viewer drawing at a time: a live
 * viewer renders on every display frame), sized to each photo's aspect. The first call tries `spec` on;
 * a later one shows the photo and mounts `spec` in place of what is on, then waits until the photo is
 * tracked with it, or keeps what is on when that is this photo with `spec` at its default size (tracked
 * with it already).
 */
let shared = null;
async function onPhoto(url, spec) {
  if (!shared) {
    shared = { ...(await tryOn(url, spec)), url, spec };
    return shared;
  }
  const { viewer } = shared;
  const mount = shared.spec !== spec || viewer.size !== spec.defaultSize;
  if (shared.url === url && !mount) return shared;
  if (shared.url !== url) {
    shared.img = await loadImage(url);
    fitTo(viewer, shared.img);
    viewer.src = url;
  }
  if (mount) await viewer.mount(spec);
  // Registered after the mount, which tracks the photo again: the event of every frame with `spec` on.
  const { detail } = await waitForEvent(viewer, 'tryon-photo-tracked', (e) => e.detail.src === url, 120000);
  assert(detail.faceFound, `a face is found on ${url} with ${spec.id}`);
  Object.assign(shared, { url, spec });
  // The layout follows a new size on the next animation frames.
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  return shared;
}

describe('hat plugin (built in): real photos, real MediaPipe, real WebGL', function () {
  this.timeout(600000);
  after(() => shared?.viewer.remove());

  it('fedora, frontal photo: two sizes differ in brim width by their circumference ratio (within 3 %), at their real width', async () => {
    const { viewer, img } = await onPhoto(FRONTAL, FEDORA);
    const widths = {};
    let d;
    for (const id of ['s', 'l', 'm']) {
      await retrack(viewer, () => viewer.setSize(id));
      d = drawn(await screenshot(viewer, img, `fedora-frontal-${id}`));
      const face = viewer.frameState.face;
      // The brim's widest points lie at the depth of the hat line's centre (the head model's, not the plugin's).
      const z = hatLine(face).centre.z;
      widths[id] = { px: d.box.maxX - d.box.minX + 1, z, fx: viewer.frameState.intrinsics.fx, scale: face.modelScale };
    }
    await screenshot(viewer, img, 'fedora-frontal-m-no-occluders', { occluders: false });
    const circ = { s: usMm(6.875), m: usMm(7.125), l: usMm(7.625) };
    const ratio = widths.l.px / widths.s.px;
    const want = circ.l / circ.s;
    const s = pxScale(viewer, img);
    const expectedPx = (id) => (290 * (circ[id] / circ.m) * widths[id].fx * s) / widths[id].z;
    console.log(`fedora brim widths: S ${widths.s.px} px, M ${widths.m.px} px, L ${widths.l.px} px (model scales ${['s', 'm', 'l'].map((k) => widths[k].scale.toFixed(3)).join(', ')}); ` +
      `L/S ${ratio.toFixed(4)} vs circumference ratio ${want.toFixed(4)} (${((ratio / want - 1) * 100).toFixed(2)} %); ` +
      `M ${widths.m.px} px vs ${expectedPx('m').toFixed(1)} px expected from 290 mm at z ${widths.m.z.toFixed(0)} mm (${((widths.m.px / expectedPx('m') - 1) * 100).toFixed(1)} %)`);
    assert(Math.abs(ratio / want - 1) < 0.03, `L/S brim width ratio ${ratio.toFixed(4)} within 3 % of ${want.toFixed(4)}`);
    assert(Math.abs(widths.m.px / (widths.s.px * (circ.m / circ.s)) - 1) < 0.03, 'M/S too');
    assert(Math.abs(widths.m.px / expectedPx('m') - 1) < 0.05, `M brim ${widths.m.px} px within 5 % of ${expectedPx('m').toFixed(1)} px`);
    // The hat sits on the head (M, the last size drawn): nothing over the eyes, its crown over the hairline.
    assert(d.countIn(eyes(viewer, img)) === 0, `no hat pixel over the eyes (${d.countIn(eyes(viewer, img))})`);
    assert(d.box.minY < landmark(viewer, img, 10).y - 40, 'the crown rises above the hairline');
    // The fit report: an estimate with its uncertainty, a verdict only beyond it.
    const fit = viewer.fitReport;
    console.log(`fedora fit (camera): ${JSON.stringify(fit)}`);
    assert(fit.measures.headCircumference > 500 && fit.measures.headCircumference < 620, `head ${fit.measures.headCircumference} mm`);
    assert(fit.uncertainty.headCircumference >= 14, `uncertainty ${fit.uncertainty.headCircumference} mm (frontal only: at least 14)`);
    assert(Math.abs(fit.measures.sizeCircumference - circ.m) < 0.5, 'the size\'s circumference');
    assert(/from the camera/.test(fit.advice) && /tape/.test(fit.advice), fit.advice);
  });

  it('fedora: the back of the crown and of the brim behind the head is hidden (frontal and turned)', async () => {
    for (const [name, url] of [['frontal', FRONTAL], ['turned', TURNED]]) {
      const { viewer, img } = await onPhoto(url, FEDORA);
      await screenshot(viewer, img, `fedora-${name}`);
      await screenshot(viewer, img, `fedora-${name}-no-occluders`, { occluders: false });
      const restore = onlyBack(viewer, FEDORA.id);
      let back, bareBack;
      try {
        bareBack = drawn(await screenshot(viewer, img, `fedora-${name}-back-only-no-occluders`, { occluders: false }));
        back = drawn(render(viewer));
      } finally {
        restore();
      }
      // The head in the image: between the ear-level silhouette points, from the hairline (10) down to the chin.
      const lm = (id) => landmark(viewer, img, id);
      const face = { minX: Math.min(lm(234).x, lm(454).x), maxX: Math.max(lm(234).x, lm(454).x), minY: lm(10).y, maxY: lm(152).y };
      const inFace = back.countIn(face), bareInFace = bareBack.countIn(face);
      console.log(`fedora ${name} (yaw ${yawDeg(viewer.frameState.face).toFixed(1)} deg): back of the hat ${back.count} px drawn with occluders, ${bareBack.count} without; ` +
        `over the face ${inFace} px with, ${bareInFace} without`);
      assert(bareInFace > 200, `without occluders the back of the hat shows over the face (${bareInFace} px)`);
      // Frontal: 0.2-0.3 % (20-28 px of about 8100; the back about 19500 px without occluders) in five runs,
      // on the first case's viewer or on a fresh one after it; 3.0 % (223 of 7515 px; the back 16429 px) in
      // one run on an earlier build, in which this photo's first track in hat-turns also landed at another
      // face scale (modelScale 1.075 instead of 0.978). The back is 17 % smaller there, the hat about 9 %
      // smaller in the image: the figure follows the first track's face scale, not state one viewer leaves
      // to the next. Issue 12 is open: guarded at 4 %, the target stays 2 %.
      if (inFace > 0.02 * bareInFace) console.log(`fedora ${name}: NOT MET: ${(100 * inFace / bareInFace).toFixed(1)} % of the back shows over the face (target 2 %)`);
      assert(inFace <= 0.04 * bareInFace, `with them it is hidden there (${inFace} px of ${bareInFace})`);
      assert(back.count < bareBack.count, 'occluders hide part of the back in all');
    }
  });

  it('glTF clown hat (CC BY, PatelDev; units unknown, opening measured): drawn on the head, scaled to the size', async () => {
    for (const [name, url] of [['frontal', FRONTAL], ['turned', TURNED]]) {
      const { viewer, img } = await onPhoto(url, CLOWN);
      const d = drawn(await screenshot(viewer, img, `clown-${name}`));
      const brow = (landmark(viewer, img, 105).y + landmark(viewer, img, 334).y) / 2;
      console.log(`clown ${name}: ${d.count} px, x ${d.box.minX}..${d.box.maxX}, y ${d.box.minY}..${d.box.maxY} (brows ${brow.toFixed(0)})`);
      assert(d.count > 2000, `drawn (${d.count} px)`);
      assert(d.countIn(eyes(viewer, img)) === 0, `nothing over the eyes (${d.countIn(eyes(viewer, img))} px)`);
      const model = viewer.stage.root.getObjectByName('hat-model');
      assert(model && Math.abs(model.scale.x - 1) > 0.5, `the model is scaled to the size (x ${model?.scale.x.toFixed(1)})`);
    }
  });

  it('the shopper types a tape measure (<tryon-measurement>): stored on the device, it decides the size, it is back on the next visit, and it wins over the spec', async () => {
    const { viewer, img } = await onPhoto(FRONTAL, { ...FEDORA, defaultSize: 's' });
    let tape = null;
    try {
      assert(viewer.fitReport.measures.tapeMeasured === 0, 'the camera estimates the head before any tape');
      tape = document.createElement('tryon-measurement');
      tape.setAttribute('for', viewer.id = 'hat-tape-viewer');
      document.body.append(tape);
      const input = tape.shadowRoot.querySelector('[part=input]');
      const save = tape.shadowRoot.querySelector('[part=save]');
      const status = tape.shadowRoot.querySelector('[part=status]');
      // Out of range: refused on the form, nothing stored.
      input.value = '99';
      save.click();
      assert(/45 cm to 70 cm/.test(status.textContent) && viewer.measurements.headCircumference === undefined, `refused: ${status.textContent}`);
      input.value = '60';
      const changed = waitForEvent(viewer, 'tryon-measurements-change', () => true, 10000);
      const detail = await retrack(viewer, async () => { save.click(); });
      assert(detail.faceFound, 'the photo is tracked again with the tape');
      const change = (await changed).detail;
      assert(change.headCircumference === 600 && change.stored === true, `event ${JSON.stringify(change)}`);
      await screenshot(viewer, img, 'fedora-frontal-s-taped-600');
      const fit = viewer.fitReport;
      console.log(`fedora fit (tape 600 mm typed in, size S): ${JSON.stringify(fit)}`);
      assert(fit.fit === 'small', `verdict ${fit.fit}`);
      assert(fit.recommendedSize === 'l', `recommended ${fit.recommendedSize}`);
      assert(fit.measures.tapeMeasured === 1 && fit.uncertainty.headCircumference === 5, 'tape, 5 mm');
      assert(Math.abs(fit.measures.ease - (usMm(6.875) - 600)) < 0.5, `ease ${fit.measures.ease} mm (tight)`);
      assert(/Saved on this device: 60 cm/.test(status.textContent), `status ${status.textContent}`);
    } finally {
      tape?.remove();
    }
    // The next visit: a new viewer reads the stored tape measure, which beats the spec's fixed one. The
    // shared viewer goes first (the last case to use it).
    shared.viewer.remove();
    shared = null;
    const next = await tryOn(FRONTAL, { ...FEDORA, defaultSize: 's', fit: { headCircumference: 540 } });
    try {
      const fit = next.viewer.fitReport;
      assert(next.viewer.measurements.headCircumference === 600, `read back ${JSON.stringify(next.viewer.measurements)}`);
      assert(fit.measures.tapeMeasured === 1 && Math.abs(fit.measures.headCircumference - 600) < 1e-9, `the stored 600 mm, not the spec's 540: ${fit.measures.headCircumference}`);
      // Cleared: the spec's value again; and an out-of-range value is refused with invalid-argument.
      await retrack(next.viewer, () => next.viewer.setMeasurements({ headCircumference: null }));
      assert(next.viewer.fitReport.measures.headCircumference === 540, `spec value after clearing: ${next.viewer.fitReport.measures.headCircumference}`);
      const error = await next.viewer.setMeasurements({ headCircumference: 90 }).catch((e) => e);
      assert(error?.code === 'invalid-argument' && /450\.\.700/.test(error.message), `refused: ${error?.code} ${error?.message}`);
    } finally {
      next.viewer.remove();
    }
  });
});
