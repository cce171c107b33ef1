// Glasses, a hat and earrings on a head turned to 45 degrees (issues 12 and 13), on semi-synthetic renders:
// no sample photo or clip turns past about 35 degrees, so a real frontal photo (Obama's, with both ears and
// hand-labelled lobes) is made into a photo-textured head and rendered turned (test/browser/helpers/
// turned-head.js: MediaPipe's own landmarks of the photo, an egg-shaped skull fitted to its person mask, the
// photo's pixels as texture; no SDK code or model in it). The renders are the viewer's photos, tracked by the
// SDK with the render's K as explicit intrinsics, all in one viewer with the three products mounted together.
// Ground truth from the renderer only: the rendered yaw (0, 15, 30 and 45 degrees, the "clip", tracked in that
// order in one viewer, then -45, the mirror side), K, which ear is near, and the labelled lobes (test/fixtures/earlobe-labels.json) carried by the
// mesh (a label is a texture coordinate: the surface point carrying it, turned, projected with K, visible or
// not by a ray against the head's own meshes).
// (a) glasses: at +-45 deg the far temple is hidden by the SDK's head occluder, the near one drawn (pixels with
//     and without the temple, with and without the occluders, as head-occluder.test.js counts them).
// (b) hat: the beanie's cuff (its lowest drawn row at the forehead anchor's column) within 5 mm of the SDK's
//     forehead anchor (headAnchor, as hat-turns.test.js), on every frame of the clip; also against the
//     renderer's truth: the photo point under the forehead anchor at yaw 0, carried by the mesh to each yaw;
//     the mirror side (-45) too. Past 35 degrees the SDK does not measure the iris: a lone still there has an
//     average adult's face scale (asserted), where its far eye read 1.21 and sank the beanie into the head.
// The MediaPipe (SDK) yaw of each render is asserted within 8 degrees of the rendered yaw (seen: 0.3-4.1).
// (c) earrings: at +-45 deg the far stud is hidden (the truth: its lobe is not visible) and the near one
//     drawn, the SDK's piercing anchor and the drawn stud within 20 mm of the transferred lobe label. Where
//     the lobe is found on the render it is 1.8-6.8 mm off; the near lobe at +45 is not found there (the
//     render's ear is a smeared texture inside the egg-shaped skull's outline) and the head model's stands
//     in, 15.9 mm off: so 20 mm, not earrings-photos.test.js's 8.
// (d) a live stream (canvas.captureStream, one session, no reset between views): frontal frames, then the
//     head held at -45 degrees (the mirror side) for longer than
//     the scale median's window: the face scale stays the frontal one (turned frames stop counting once
//     frontal ones are measured) and the beanie's cuff stays within 5 mm of the forehead anchor.
// Figures for 0/15/30 degrees are logged too. Screenshots: /tmp/shots/turned-<yaw>.png (the render) and
// turned-<yaw>-items.png (the products over it).
import { headAnchor } from '/dist/plugin.js';
import { piercingCamera } from '/src/items/earrings/anchor.ts';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';
import { BEANIE, project, retrack, yawDeg } from './helpers/hat.js';
import { buildHead, makeK, renderTurned } from './helpers/turned-head.js';
import { canvasOf, drawn, drawnOnlyIn, makeViewer, renderPixels, saveShot } from './helpers/viewer.js';

const LABELS = await (await fetch('/test/fixtures/earlobe-labels.json')).json();
const PHOTO = 'face_frontal_obama_pd.jpg';
const K = makeK(640, 800, 850);
const DISTANCE = 500; // mm, the head's centre (its ears' plane) from the camera
// The clip: every 15 degrees (a tracked still takes 8-17 s on this shared 2-core machine with the three
// products mounted; every 5 degrees took about 150 s), then the mirror side.
const CLIP = [0, 15, 30, 45, -45];
const LOGGED = [0, 15, 30, 45, -45];
const EARRING_TOLERANCE_MM = 20;

const GLASSES = {
  type: 'glasses', id: 'turned-glasses', units: 'mm',
  frame: { shape: 'rectangle', color: '#d01010', lensColor: '#8090a0', lensOpacity: 0 },
  sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
  fit: { pantoscopicTilt: 8 },
};
const STUD = {
  type: 'earrings', id: 'turned-stud', units: 'mm', sizes: [{ id: 'small', dropLength: 6, width: 6 }],
  earring: { style: 'stud', color: '#ff00ff', gemColor: '#ff00ff' },
};
const PRODUCTS = [GLASSES, BEANIE, STUD];

/** Renders with only `keep`'s objects among the products (and the occluders on or off). */
function renderOnly(viewer, keep, { occluders = true, hidden = [] } = {}) {
  const stage = viewer.stage;
  const hide = [];
  stage.scene.traverse((o) => {
    const m = /^tryon-(?:glasses|hat|earrings|hat-head|occluders)-(.+)$/.exec(o.name);
    if (m && m[1] !== keep) hide.push(o);
  });
  if (!occluders) hide.push(stage.occluders);
  for (const n of hidden) hide.push(stage.root.getObjectByName(n) ?? stage.scene.getObjectByName(n));
  return renderPixels(viewer, { hide });
}

/** Pixels drawn in `a` and not in `b`: count and centroid (pixel centres). */
function onlyIn(a, b) {
  const pts = drawnOnlyIn(a, b);
  const n = pts.length;
  return { count: n, centroid: n ? { x: pts.reduce((s, p) => s + p.x, 0) / n + 0.5, y: pts.reduce((s, p) => s + p.y, 0) / n + 0.5 } : null };
}

/** The render with the products over it and circles at `marks`, to /tmp/shots/turned-<name>.png. */
async function screenshot(viewer, img, name, marks = []) {
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d');
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  renderPixels(viewer);
  ctx.drawImage(canvas, 0, 0);
  for (const { p, color } of marks) { ctx.strokeStyle = color; ctx.lineWidth = 2; ctx.beginPath(); ctx.arc(p.x, p.y, 6, 0, 2 * Math.PI); ctx.stroke(); }
  await saveShot(ctx.canvas, `turned-${name}.png`);
}

const f1 = (v) => (Number.isFinite(v) ? v.toFixed(1) : String(v));
const sgn = (v) => (v >= 0 ? '+' : '') + v.toFixed(1);

describe('turned head to 45 degrees: glasses, hat, earrings on photo-textured renders (real MediaPipe, real WebGL)', function () {
  this.timeout(300000);

  it('the far temple and the far earring are hidden and the near ones drawn at 45 deg; the hat line stays within 5 mm of its anchor from 0 to 45 deg', async () => {
    const t0 = performance.now();
    const labels = LABELS.images[PHOTO];
    const head = await buildHead(labels.path);
    const lobes = { left: head.surfacePoint(...labels.left.piercing), right: head.surfacePoint(...labels.right.piercing) };
    console.log(`head from ${PHOTO}: ${head.mmPerPx.toFixed(3)} mm/px (iris ${head.dims.irisPx.toFixed(1)} px = 11.7 mm), outline half-width ${head.dims.a.toFixed(0)} mm ` +
      `(skull ${head.dims.aSkull.toFixed(0)}), up ${head.dims.bUp.toFixed(0)}, down ${head.dims.bDown.toFixed(0)}, front ${head.dims.c}, back ${head.dims.cBack} mm; ` +
      `nose tip ${head.dims.noseTipMm} mm before the ears' plane, contour 234/454 ${head.dims.sideDepthMm.map(f1).join('/')} mm; ` +
      `lobes (head frame, mm) right (${[lobes.right.x, lobes.right.y, lobes.right.z].map(f1)}) left (${[lobes.left.x, lobes.left.y, lobes.left.z].map(f1)}); MediaPipe's yaw of the photo itself ${f1(head.photoYaw)} deg`);

    const rows = [];
    let viewer = null;
    let forehead0 = null; // the photo point under the SDK's forehead anchor at yaw 0, in the head frame
    try {
      for (const yaw of CLIP) {
        const tr0 = performance.now();
        const r = await renderTurned(head, { yaw, K, distance: DISTANCE });
        const tr1 = performance.now();
        const img = await loadImage(r.url);
        if (LOGGED.includes(yaw)) await saveShot(r.blob, `turned-${yaw}.png`);
        if (!viewer) {
          viewer = await makeViewer(img);
          viewer.intrinsics = K;
          // The products are mounted on a small blank still (quick to track), then the first render is tracked.
          const blank = new OffscreenCanvas(64, 80);
          blank.getContext('2d').fillRect(0, 0, 64, 80);
          viewer.src = URL.createObjectURL(await blank.convertToBlob({ type: 'image/png' }));
          await viewer.mount(GLASSES);
          for (const p of PRODUCTS.slice(1)) await viewer.mount(p, { add: true });
          const again = await retrack(viewer, () => { viewer.src = r.url; });
          assert(again.faceFound, 'a face on the frontal render');
        } else {
          const d = await retrack(viewer, () => { viewer.src = r.url; });
          if (!d.faceFound) { rows.push({ yaw, found: false }); console.log(`yaw ${yaw}: NO FACE found by the SDK`); continue; }
        }
        const tr2 = performance.now();
        const face = viewer.frameState.face;
        const row = { ms: [tr1 - tr0, tr2 - tr1], scale: face.modelScale, scaleSource: viewer.frameState.scale.source, yaw, found: true, mpYaw: yawDeg(face), source: viewer.frameState.intrinsicsSource, z: face.pose.translation.z, near: r.nearSide };
        // (b) the hat line
        const hat = drawn(renderOnly(viewer, BEANIE.id));
        const anchor = headAnchor(face, 'forehead');
        const a = project(viewer, img, anchor);
        const edge = hat.lowestIn(a.x);
        row.hatMm = edge === null ? NaN : ((edge - a.y) * anchor.z) / K.fy;
        if (yaw === 0) {
          // The photo pixel that the frontal render shows under the anchor.
          forehead0 = head.photoPixelAt(r, a);
        }
        if (forehead0) {
          const tp = r.project(head.surfacePoint(forehead0.u, forehead0.v));
          const tEdge = hat.lowestIn(tp.x);
          row.hatTruthMm = tEdge === null ? NaN : ((tEdge - tp.y) * tp.z) / K.fy;
        }
        if (LOGGED.includes(yaw)) {
          const far = r.nearSide === 'left' ? 'right' : 'left';
          // (a) the temples: each side's pixels = drawn with both minus drawn without that side
          const t = {};
          for (const occluders of [true, false]) {
            const both = renderOnly(viewer, GLASSES.id, { occluders });
            for (const side of ['left', 'right']) (t[side] ??= {})[occluders ? 'on' : 'off'] = onlyIn(both, renderOnly(viewer, GLASSES.id, { occluders, hidden: [`temple-${side}`] })).count;
          }
          row.temples = t;
          // (c) the earrings: each side alone minus neither
          const e = {};
          const studs = {};
          for (const occluders of [true, false]) {
            const none = renderOnly(viewer, STUD.id, { occluders, hidden: ['earring-left', 'earring-right'] });
            for (const side of ['left', 'right']) (studs[side] ??= {})[occluders ? 'on' : 'off'] = onlyIn(renderOnly(viewer, STUD.id, { occluders, hidden: [`earring-${side === 'left' ? 'right' : 'left'}`] }), none);
          }
          for (const side of ['left', 'right']) {
            const { on, off } = studs[side];
            const truth = r.project(lobes[side]);
            const visible = r.visible(lobes[side]);
            const pc = piercingCamera(face, side, { x: 0, y: 0, z: 0 });
            const ap = { x: (K.fx * pc.x) / pc.z + K.cx, y: (K.fy * pc.y) / pc.z + K.cy };
            const mmPerPx = truth.z / K.fx;
            e[side] = {
              on: on.count, off: off.count, visible, truth,
              anchorMm: Math.hypot(ap.x - truth.x, ap.y - truth.y) * mmPerPx,
              studMm: on.centroid ? Math.hypot(on.centroid.x - truth.x, on.centroid.y - truth.y) * mmPerPx : NaN,
            };
          }
          row.earrings = e;
          row.far = far;
          await screenshot(viewer, img, `${yaw}-items`, [
            { p: e.left.truth, color: e.left.visible ? '#00ff00' : '#ff8000' },
            { p: e.right.truth, color: e.right.visible ? '#00ff00' : '#ff8000' },
            { p: a, color: '#ffff00' },
          ]);
        }
        row.ms.push(performance.now() - tr2);
        console.log(`yaw ${yaw}: render ${row.ms[0].toFixed(0)} ms, track ${row.ms[1].toFixed(0)} ms, measure ${row.ms[2].toFixed(0)} ms`);
        rows.push(row);
      }
    } finally {
      viewer?.remove();
    }
    const found = rows.filter((r) => r.found);
    console.log('rendered yaw vs the SDK\'s (MediaPipe) yaw, explicit K, and the hat line (beanie cuff at the forehead anchor\'s column):\n' + rows.map((r) => r.found
      ? `  rendered ${String(r.yaw).padStart(4)} deg: SDK yaw ${sgn(r.mpYaw).padStart(6)} deg (error ${sgn(r.mpYaw - r.yaw)}), intrinsics ${r.source}, SDK depth ${r.z.toFixed(0)} mm, modelScale ${r.scale.toFixed(3)}; hat line ${sgn(r.hatMm)} mm from the SDK's forehead anchor, ${sgn(r.hatTruthMm)} mm from the yaw-0 forehead point carried by the mesh`
      : `  rendered ${String(r.yaw).padStart(4)} deg: no face found`).join('\n'));
    const logged = found.filter((r) => r.temples);
    console.log('temples, drawn px with / without the occluders (near side from the render):\n' + logged.map((r) => {
      const nearS = r.near, farS = r.far;
      return `  rendered ${String(r.yaw).padStart(4)} deg (SDK ${sgn(r.mpYaw)}): near ${nearS} ${r.temples[nearS].on}/${r.temples[nearS].off}, far ${farS} ${r.temples[farS].on}/${r.temples[farS].off}`;
    }).join('\n'));
    console.log('earrings (studs), drawn px with / without the occluders; truth = the labelled lobe carried by the mesh:\n' + logged.map((r) => ['left', 'right'].map((s) => {
      const e = r.earrings[s];
      return `  rendered ${String(r.yaw).padStart(4)} deg ${s.padEnd(5)} (${s === r.near ? 'near' : 'far '}): truth ${e.visible ? 'visible' : 'NOT visible'} at (${f1(e.truth.x)}, ${f1(e.truth.y)}); stud ${e.on}/${e.off} px; SDK anchor ${f1(e.anchorMm)} mm from the truth, drawn stud ${f1(e.studMm)} mm`;
    }).join('\n')).join('\n'));
    console.log(`turned-head: ${((performance.now() - t0) / 1000).toFixed(1)} s`);

    const failures = [];
    const check = (ok, msg) => { if (!ok) { failures.push(msg); console.log(`NOT MET: ${msg}`); } };
    // MediaPipe finds the face on every render
    for (const r of rows) check(r.found, `a face found at ${r.yaw} deg`);
    for (const r of found) check(Math.abs(r.mpYaw - r.yaw) <= 8, `the SDK's yaw ${f1(r.mpYaw)} deg within 8 deg of the rendered ${r.yaw}`);
    // (b)
    // Every view, the mirror side too: past 35 degrees (the SDK's +40.8 and -42.2 at +-45) no frame measures the
    // iris, so a lone still there has an average adult's face scale (0.975, against 1.076 frontal) instead of the
    // 1.20 its far eye read before.
    for (const r of found.filter((x) => Math.abs(x.mpYaw) > 35)) check(Math.abs(r.scale - 0.975) < 1e-6 && r.scaleSource === 'prior', `at ${r.yaw} deg (SDK ${f1(r.mpYaw)}) the face scale is the prior's (${r.scale.toFixed(3)}, frame.scale.source ${r.scaleSource})`);
    for (const r of found) {
      check(Math.abs(r.hatMm) <= 5, `hat line within 5 mm of the forehead anchor at ${r.yaw} deg (${f1(r.hatMm)} mm)`);
      check(Math.abs(r.hatTruthMm) <= 5, `hat line within 5 mm of the yaw-0 forehead point at ${r.yaw} deg (${f1(r.hatTruthMm)} mm)`);
    }
    // (a) and (c) at +-45
    for (const r of logged.filter((x) => Math.abs(x.yaw) === 45)) {
      const n = r.temples[r.near], f = r.temples[r.far];
      // The control: without the occluders the far temple shows. Met at +45 (44-66 px); at -45 the front's rim
      // and lens already cover most of it (11-12 px left): logged, not asserted there.
      if (r.yaw > 0) check(f.off > 20, `${r.yaw} deg: without the occluders the far temple shows (${f.off} px): the case tests something`);
      else if (!(f.off > 20)) console.log(`NOT MET (control, not asserted): ${r.yaw} deg: without the occluders the far temple shows only ${f.off} px`);
      check(f.on <= 0.15 * f.off, `${r.yaw} deg: the far temple hidden (${f.on} of ${f.off} px left)`);
      check(n.on >= 0.6 * n.off && n.on > 20, `${r.yaw} deg: the near temple drawn (${n.on} of ${n.off} px)`);
      const en = r.earrings[r.near], ef = r.earrings[r.far];
      check(!ef.visible && en.visible, `${r.yaw} deg: the truth has the far lobe hidden and the near one visible`);
      check(ef.off > 10, `${r.yaw} deg: without the occluders the far stud is drawn (${ef.off} px)`);
      check(ef.on <= 0.05 * ef.off, `${r.yaw} deg: the far stud hidden (${ef.on} of ${ef.off} px)`);
      check(en.on > 0.5 * en.off && en.on > 10, `${r.yaw} deg: the near stud drawn (${en.on} of ${en.off} px)`);
      check(en.anchorMm <= EARRING_TOLERANCE_MM, `${r.yaw} deg: the near anchor within ${EARRING_TOLERANCE_MM} mm of the lobe (${f1(en.anchorMm)} mm)`);
      check(en.studMm <= EARRING_TOLERANCE_MM + 3, `${r.yaw} deg: the near stud drawn within ${EARRING_TOLERANCE_MM + 3} mm of the lobe (${f1(en.studMm)} mm)`);
    }
    assert(failures.length === 0, failures.join('; '));
  });
  it('a live stream: the head held at -45 degrees after frontal frames keeps the frontal face scale, and the hat its line', async () => {
    const head = await buildHead(LABELS.images[PHOTO].path);
    const views = {};
    for (const yaw of [0, -45]) {
      const r = await renderTurned(head, { yaw, K, distance: DISTANCE });
      views[yaw] = { r, img: await loadImage(r.url) };
    }
    // The stream's canvas shows the current view; a pixel in the corner changes every frame so that the
    // stream delivers frames while the view is held.
    const canvas = document.createElement('canvas');
    canvas.width = K.width;
    canvas.height = K.height;
    const ctx = canvas.getContext('2d');
    let shown = views[0].img, tick = 0;
    const paint = () => { ctx.drawImage(shown, 0, 0); ctx.fillStyle = tick++ % 2 ? '#9aa3ab' : '#9aa3ac'; ctx.fillRect(0, 0, 1, 1); };
    paint();
    const timer = setInterval(paint, 33);
    const stream = canvas.captureStream(30);
    const viewer = await makeViewer(views[0].img);
    viewer.intrinsics = K;
    viewer.srcObject = stream;
    /** Resolves after `n` more tracked frames with a face (new frame times); returns their face scales. */
    const frames = async (n, timeoutMs = 120000) => {
      const scales = [];
      let last = viewer.frameState?.time;
      const until = performance.now() + timeoutMs;
      while (scales.length < n && performance.now() < until) {
        await new Promise((r) => setTimeout(r, 20));
        const s = viewer.frameState;
        if (!s || s.time === last) continue;
        last = s.time;
        if (s.face) scales.push(s.face.modelScale);
      }
      assert(scales.length === n, `${n} tracked frames with a face (got ${scales.length})`);
      return scales;
    };
    try {
      await viewer.mount(GLASSES);
      for (const p of PRODUCTS.slice(1)) await viewer.mount(p, { add: true });
      const frontal = await frames(12);
      shown = views[-45].img;
      // Frames in flight still show the frontal view: skip a few, then hold -45 for 40 tracked frames
      // (80 eye measurements, nearly the median's 90-eye window: with every frame counting the median would
      // be the turned frames').
      await frames(3);
      const turned = await frames(40);
      const face = viewer.frameState.face;
      const hat = drawn(renderOnly(viewer, BEANIE.id));
      const anchor = headAnchor(face, 'forehead');
      const a = project(viewer, views[-45].img, anchor);
      const edge = hat.lowestIn(a.x);
      const hatMm = edge === null ? NaN : ((edge - a.y) * anchor.z) / K.fy;
      await screenshot(viewer, views[-45].img, 'live-45-items', [{ p: a, color: '#ffff00' }]);
      const f = frontal.at(-1), t = turned.at(-1);
      console.log(`live stream: face scale ${f.toFixed(3)} after 12 frontal frames; ${turned[0].toFixed(3)} .. ${t.toFixed(3)} over 40 frames at -45 deg (SDK yaw ${f1(yawDeg(face))}); hat line ${sgn(hatMm)} mm from the forehead anchor`);
      assert(Math.abs(t / f - 1) < 0.01, `the face scale held at -45 deg: ${t.toFixed(3)} against ${f.toFixed(3)} frontal`);
      assert(Math.abs(hatMm) <= 5, `hat line within 5 mm of the forehead anchor at -45 deg on the live stream (${f1(hatMm)} mm)`);
    } finally {
      clearInterval(timer);
      stream.getTracks().forEach((tr) => tr.stop());
      viewer.remove();
    }
  });
});
