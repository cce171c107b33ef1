// Glasses geometry on real photos (real MediaPipe, real WebGL): temples that run back to the ears instead
// of pointing up, lenses level with the pupils, a far temple hidden by the head, glass lenses that let the
// eye through. Each photo is tried on with <tryon-viewer> in photo mode (prior intrinsics), rendered a few
// times with parts hidden (`viewer.stage.root.getObjectByName(part)`), and measured in pixels against
// references that do not come from the placement code: MediaPipe's own landmarks (pupils 468/473, the face
// contour at the ears 127/356) and the frame's own outline projected with the viewer's camera.
// Screenshots (canvas over the photo) go to /tmp/shots/<before|after>-<case>.png.
import * as THREE from 'three';
import { writeFile } from '@web/test-runner-commands';
import '/dist/define.js';
import { waitForEvent } from './helpers/events.js';
import { assert } from './helpers/assert.js';
import { loadImage } from './helpers/images.js';

const FACES = '/assets/media/faces/';
const FRONTAL = [`${FACES}face_frontal_obama_pd.jpg`, `${FACES}face_frontal_biden_pd.jpg`];
const TURNED = `${FACES}face_threequarter_backlit_cc0.png`; // yaw about -32 deg (media MANIFEST)
const TURNED_2 = '/assets/media/hands/hands_wristband_face_glasses_videoframe.jpg'; // yaw about 35 deg, real glasses on
const KHRONOS = '/assets/media/products/khronos_SunglassesKhronos.glb';

function parametric(lensOpacity = 0) {
  return {
    type: 'glasses', id: 'geometry-test', units: 'mm',
    frame: { shape: 'rectangle', color: '#d01010', lensColor: '#8090a0', lensOpacity },
    sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
    fit: { pantoscopicTilt: 8 },
  };
}
const khronos = {
  type: 'glasses', id: 'khronos', units: 'mm',
  model: { url: KHRONOS, units: 'm', referenceWidth: 0.15 },
  sizes: [{ id: '140', lensWidth: 54, bridgeWidth: 18, templeLength: 145, frameWidth: 140, lensHeight: 40 }],
};

/** Waits until the still image's frames have been tracked (the frame state stops changing). */
async function settle(viewer) {
  const t0 = performance.now();
  let last = null;
  let stable = 0;
  while (performance.now() - t0 < 60000) {
    await new Promise((r) => setTimeout(r, 250));
    const s = viewer.frameState;
    if (s && s.face && s.time !== last) { last = s.time; stable = 0; } else if (s && s.face) stable++;
    if (stable >= 6) return;
  }
  throw new Error('tracking did not settle');
}

/** A viewer showing `url` at the photo's aspect (so the photo maps onto the canvas by one scale). */
async function tryOn(url, spec) {
  const img = await loadImage(url);
  const viewer = document.createElement('tryon-viewer');
  viewer.setAttribute('asset-base', '/assets/');
  viewer.setAttribute('mirror', 'false');
  // Hand occlusion has its own test (hand-occlusion.test.js); off here, where the hand landmarker would
  // only add its time to every tracked frame.
  viewer.setAttribute('hand-occlusion', 'off');
  const h = 800;
  viewer.style.width = `${Math.round((h * img.naturalWidth) / img.naturalHeight)}px`;
  viewer.style.height = `${h}px`;
  viewer.style.display = 'block';
  document.body.append(viewer);
  const ready = waitForEvent(viewer, 'tryon-ready');
  viewer.src = url;
  await viewer.mount(spec);
  await ready;
  await settle(viewer);
  return { viewer, img };
}

function canvasOf(viewer) {
  return viewer.shadowRoot.querySelector('canvas');
}

/** Renders the stage with the named parts hidden and returns the canvas's RGBA pixels. */
function renderWithout(viewer, hidden = []) {
  const stage = viewer.stage;
  const objects = hidden.map((n) => stage.root.getObjectByName(n)).filter(Boolean);
  objects.forEach((o) => (o.visible = false));
  stage.root.updateMatrixWorld(true);
  stage.render();
  objects.forEach((o) => (o.visible = true));
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(canvas, 0, 0);
  return ctx.getImageData(0, 0, canvas.width, canvas.height);
}

/** Projects a point given in an object's local frame to canvas pixels. */
function toCanvas(viewer, object, local) {
  const canvas = canvasOf(viewer);
  const v = new THREE.Vector3(local.x, local.y, local.z).applyMatrix4(object.matrixWorld).project(viewer.stage.camera);
  return { x: ((v.x + 1) / 2) * canvas.width, y: ((1 - v.y) / 2) * canvas.height };
}

/** A source-image landmark in canvas pixels (same aspect, no mirror: one scale). */
function landmarkToCanvas(viewer, img, id) {
  const canvas = canvasOf(viewer);
  const p = viewer.frameState.face.landmarks[id];
  return { x: (p.x * canvas.width) / img.naturalWidth, y: (p.y * canvas.height) / img.naturalHeight };
}

/** Pixels drawn in `a` but not in `b` (alpha differs by more than 64). */
function drawnOnlyIn(a, b) {
  const out = [];
  for (let i = 3; i < a.data.length; i += 4) {
    if (a.data[i] - b.data[i] > 64) out.push({ x: ((i - 3) / 4) % a.width, y: Math.floor((i - 3) / 4 / a.width) });
  }
  return out;
}

function insidePolygon(poly, p) {
  let inside = false;
  for (let i = 0, j = poly.length - 1; i < poly.length; j = i++) {
    const a = poly[i], b = poly[j];
    if ((a.y > p.y) !== (b.y > p.y) && p.x < ((b.x - a.x) * (p.y - a.y)) / (b.y - a.y) + a.x) inside = !inside;
  }
  return inside;
}

/** A mesh's vertices in canvas pixels. */
function projectedVertices(viewer, mesh) {
  const pos = mesh.geometry.attributes.position;
  const out = [];
  for (let i = 0; i < pos.count; i++) out.push(toCanvas(viewer, mesh, { x: pos.getX(i), y: pos.getY(i), z: pos.getZ(i) }));
  return out;
}

/**
 * The top edge of the frame front in canvas pixels, per column: the highest projected vertex of the
 * front's meshes within half a pixel of the column's centre, widened by 1.5 pixels for antialiasing;
 * columns beyond the front take the edge at the front's nearest end.
 */
function frontTop(viewer, width) {
  const front = viewer.stage.root.getObjectByName('front');
  const pts = [];
  front.traverse((o) => { if (o.isMesh && o.visible && !o.name.startsWith('lens')) pts.push(...projectedVertices(viewer, o)); });
  const top = new Array(width).fill(Infinity);
  // Rasterise the outline's edges densely enough: the meshes' vertices are dense along the rims; the
  // boxes (bridge, end pieces) are interpolated between their corners.
  front.traverse((o) => {
    if (!o.isMesh || o.name.startsWith('lens')) return;
    const p = projectedVertices(viewer, o);
    const index = o.geometry.index;
    const tri = index ? Array.from(index.array) : p.map((_, i) => i);
    for (let t = 0; t < tri.length; t += 3) {
      for (const [i, j] of [[tri[t], tri[t + 1]], [tri[t + 1], tri[t + 2]], [tri[t + 2], tri[t]]]) {
        const a = p[i], b = p[j];
        const n = Math.ceil(Math.abs(b.x - a.x)) + 1;
        for (let k = 0; k <= n; k++) {
          const x = a.x + ((b.x - a.x) * k) / n;
          const y = a.y + ((b.y - a.y) * k) / n;
          const c = Math.round(x);
          if (c >= 0 && c < width && y < top[c]) top[c] = y;
        }
      }
    }
  });
  let first = top.findIndex(Number.isFinite);
  let last = width - 1 - [...top].reverse().findIndex(Number.isFinite);
  for (let c = 0; c < first; c++) top[c] = top[first];
  for (let c = last + 1; c < width; c++) top[c] = top[last];
  return top.map((y) => y - 1.5);
}

/** Drawn pixels above the front's top edge: count and the largest height above it (px). */
function aboveFront(pixels, top) {
  let count = 0, worst = 0;
  for (let y = 0; y < pixels.height; y++) {
    for (let x = 0; x < pixels.width; x++) {
      if (pixels.data[(y * pixels.width + x) * 4 + 3] > 64 && y < top[x]) { count++; worst = Math.max(worst, top[x] - y); }
    }
  }
  return { count, worst };
}

/** The photo with the viewer's canvas drawn over it, as the shopper sees it. */
function composite(viewer, img) {
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  viewer.stage.render();
  ctx.drawImage(canvas, 0, 0);
  return ctx;
}

async function screenshot(viewer, img, name) {
  const before = !viewer.stage.root.getObjectByName('front');
  const blob = await composite(viewer, img).canvas.convertToBlob({ type: 'image/png' });
  const bytes = new Uint8Array(await blob.arrayBuffer());
  let bin = '';
  for (let i = 0; i < bytes.length; i += 0x8000) bin += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  // Relative to this test file (web-test-runner's writeFile takes no absolute path): /tmp/shots/.
  await writeFile({ path: `../../../../tmp/shots/${before ? 'before' : 'after'}-${name}.png`, content: btoa(bin), encoding: 'base64' });
}

/** Mean absolute RGB difference between two 2D contexts over a square patch around p. */
function patchDiff(a, b, p, r) {
  const da = a.getImageData(Math.round(p.x - r), Math.round(p.y - r), 2 * r + 1, 2 * r + 1).data;
  const db = b.getImageData(Math.round(p.x - r), Math.round(p.y - r), 2 * r + 1, 2 * r + 1).data;
  let sum = 0, lumA = 0, lumB = 0;
  for (let i = 0; i < da.length; i += 4) {
    for (let c = 0; c < 3; c++) sum += Math.abs(da[i + c] - db[i + c]);
    lumA += da[i] + da[i + 1] + da[i + 2];
    lumB += db[i] + db[i + 1] + db[i + 2];
  }
  return { diff: sum / ((da.length / 4) * 3), ratio: lumA / lumB };
}

function photoOnly(viewer, img) {
  const canvas = canvasOf(viewer);
  const ctx = new OffscreenCanvas(canvas.width, canvas.height).getContext('2d', { willReadFrequently: true });
  ctx.drawImage(img, 0, 0, canvas.width, canvas.height);
  return ctx;
}

/** World position of a temple's earpiece start (the bend behind the ear) and end, in canvas pixels. */
function templeEnds(viewer, name) {
  const temple = viewer.stage.root.getObjectByName(name);
  let tip = null;
  temple.traverse((o) => { if (o.isMesh && o.name.startsWith('earpiece')) tip = o; });
  assert(tip, `${name} has an earpiece`);
  return { bend: toCanvas(viewer, tip, { x: 0, y: 0, z: 0 }), end: toCanvas(viewer, tip, { x: 0, y: 0, z: -1 }) };
}

describe('glasses geometry on real photos (real MediaPipe, real WebGL)', function () {
  this.timeout(300000);

  for (const url of FRONTAL) {
    const name = url.split('/').pop().replace(/\..*$/, '');
    it(`${name}: frontal, no temple above the rims, earpieces bend down, lenses level with the pupils`, async () => {
      const { viewer, img } = await tryOn(url, parametric(0));
      try {
        await screenshot(viewer, img, `${name}-parametric`);
        const stage = viewer.stage;
        assert(stage.root.getObjectByName('front'), 'the frame has a part named front');
        for (const part of ['temple-left', 'temple-right', 'lens-left', 'lens-right']) assert(stage.root.getObjectByName(part), `part ${part}`);
        const all = renderWithout(viewer);
        const top = frontTop(viewer, all.width);
        const above = aboveFront(all, top);
        const temples = drawnOnlyIn(all, renderWithout(viewer, ['temple-left', 'temple-right']));
        // Pupils against the optical centres (y = 0 in the front's frame), in mm at the lens plane.
        const front = stage.root.getObjectByName('front');
        const size = viewer.product.sizes[0];
        const lensX = size.bridgeWidth / 2 + size.lensWidth / 2;
        // Each optical centre moved back by the vertex distance along the head's forward axis lands in the
        // pupil's plane, on the wearer's straight-ahead line: compare it with the pupil there. (In the image
        // the lens plane alone shows parallax: 12 mm x the angle between the camera ray and the head's
        // axis, a few mm for eyes far from the image centre; logged as "image".)
        const r = viewer.frameState.face.pose.rotation;
        const zHead = new THREE.Vector3(r[2], -r[5], -r[8]).transformDirection(stage.root.matrixWorld);
        const vertex = viewer.product.fit.vertexDistance;
        const atPupilPlane = (x) => {
          const c = new THREE.Vector3(x, 0, 0).applyMatrix4(front.matrixWorld).addScaledVector(zHead, -vertex);
          const v = c.project(stage.camera);
          return { x: ((v.x + 1) / 2) * all.width, y: ((1 - v.y) / 2) * all.height };
        };
        const right = atPupilPlane(-lensX);
        const left = atPupilPlane(lensX);
        const pxPerMm = Math.hypot(left.x - right.x, left.y - right.y) / (2 * lensX);
        const pupilR = landmarkToCanvas(viewer, img, 468);
        const pupilL = landmarkToCanvas(viewer, img, 473);
        const dyR = (pupilR.y - right.y) / pxPerMm;
        const dyL = (pupilL.y - left.y) / pxPerMm;
        const imgR = toCanvas(viewer, front, { x: -lensX, y: 0, z: 0 });
        const imgDy = (pupilR.y - imgR.y) / pxPerMm;
        const ends = ['temple-right', 'temple-left'].map((n) => templeEnds(viewer, n));
        console.log(
          `${name}: ${above.count} px above the front's top edge (worst ${above.worst.toFixed(1)} px); temples draw ${temples.length} px; ` +
          `pupil below optical centre: right ${dyR.toFixed(2)} mm, left ${dyL.toFixed(2)} mm (image, lens plane: right ${imgDy.toFixed(2)} mm); earpiece drop ` +
          ends.map((e) => `${(e.end.y - e.bend.y).toFixed(1)} px`).join(', '),
        );
        assert(temples.length > 0, 'the temples are drawn (beside the front)');
        assert(above.count <= 3, `${above.count} frame pixels above the rims' top edge (worst ${above.worst.toFixed(1)} px)`);
        assert(Math.abs(dyR) < 2 && Math.abs(dyL) < 2, `pupils ${dyR.toFixed(2)} / ${dyL.toFixed(2)} mm from the optical centre height`);
        for (const e of ends) assert(e.end.y > e.bend.y, 'the earpiece bends down behind the ear');
      } finally {
        viewer.remove();
      }
    });
  }

  for (const [url, shot] of [[TURNED, 'threequarter-parametric'], [TURNED_2, 'wristband-threequarter-parametric']]) it(`${shot} (yaw about 32-35 deg): near temple ends at the ear, far temple hidden, nothing above the rims`, async () => {
    const { viewer, img } = await tryOn(url, parametric(0));
    try {
      await screenshot(viewer, img, shot);
      const stage = viewer.stage;
      const lm = (id) => landmarkToCanvas(viewer, img, id);
      const nose = lm(1);
      // The near side is the one whose ear-level contour lies farther from the nose tip in the image.
      const rightNear = Math.abs(lm(127).x - nose.x) > Math.abs(lm(356).x - nose.x);
      const [near, far] = rightNear ? ['right', 'left'] : ['left', 'right'];
      const contour = lm(rightNear ? 127 : 356);
      const all = renderWithout(viewer);
      const top = frontTop(viewer, all.width);
      const above = aboveFront(all, top);
      const farPixels = drawnOnlyIn(all, renderWithout(viewer, [`temple-${far}`]));
      const nearPixels = drawnOnlyIn(all, renderWithout(viewer, [`temple-${near}`]));
      const farLens = projectedVertices(viewer, stage.root.getObjectByName(`lens-${far}`));
      // The lens geometry is a fan of its outline: its vertices in order are the outline.
      const acrossLens = farPixels.filter((p) => insidePolygon(farLens, { x: p.x + 0.5, y: p.y + 0.5 })).length;
      const ends = templeEnds(viewer, `temple-${near}`);
      const front = stage.root.getObjectByName('front');
      const size = viewer.product.sizes[0];
      const a = toCanvas(viewer, front, { x: -size.frameWidth / 2, y: 0, z: 0 });
      const b = toCanvas(viewer, front, { x: size.frameWidth / 2, y: 0, z: 0 });
      // px per mm at the front: the front is turned, so use the projected height of the lens instead.
      const up = toCanvas(viewer, front, { x: 0, y: 20, z: 0 });
      const down = toCanvas(viewer, front, { x: 0, y: -20, z: 0 });
      const pxPerMm = Math.hypot(up.x - down.x, up.y - down.y) / 40;
      const outward = Math.sign(contour.x - nose.x);
      const earOut = ((ends.bend.x - contour.x) * outward) / pxPerMm;
      const earDy = (ends.bend.y - contour.y) / pxPerMm;
      console.log(
        `${shot}: near ${near}; ${above.count} px above the front (worst ${above.worst.toFixed(1)} px); far temple draws ` +
        `${farPixels.length} px, ${acrossLens} across the far lens; near temple ${nearPixels.length} px; near earpiece starts ` +
        `${earOut.toFixed(1)} mm outward of contour ${rightNear ? 127 : 356} and ${earDy.toFixed(1)} mm below it; drop ${(ends.end.y - ends.bend.y).toFixed(1)} px; front ${Math.abs(b.x - a.x).toFixed(0)} px wide`,
      );
      assert(above.count <= 3, `${above.count} frame pixels above the rims' top edge`);
      assert(acrossLens === 0, `the far temple draws ${acrossLens} px across the far lens`);
      assert(farPixels.length < nearPixels.length / 3, `the far temple is mostly hidden (${farPixels.length} vs ${nearPixels.length} px)`);
      // The ear lies behind the face's silhouette: on a turned head the near ear shows beyond the contour,
      // by up to about 30 mm x sin(yaw) (about 16 mm at 32 degrees), at the contour's height within 10 mm.
      assert(earOut > -3 && earOut < 30, `near temple ends ${earOut.toFixed(1)} mm outward of the ear-level contour`);
      assert(Math.abs(earDy) < 10, `near temple ends ${earDy.toFixed(1)} mm below the ear-level contour`);
      assert(ends.end.y > ends.bend.y, 'the near earpiece bends down behind the ear');
    } finally {
      viewer.remove();
    }
  });

  it('a clear lens lets the eye through; glTF (Khronos) lenses are glass, not black; glTF parts are named', async () => {
    const results = [];
    for (const [label, spec, url] of [
      ['clear', parametric(0.12), FRONTAL[0]],
      ['khronos', khronos, FRONTAL[0]],
      ['khronos-threequarter', khronos, TURNED],
    ]) {
      const { viewer, img } = await tryOn(url, spec);
      try {
        await screenshot(viewer, img, label === 'clear' ? 'obama-clear-lens' : label);
        if (label === 'khronos-threequarter') {
          for (const part of ['front', 'temple-left', 'temple-right']) assert(viewer.stage.root.getObjectByName(part), `glTF part ${part}`);
          continue;
        }
        const photo = photoOnly(viewer, img);
        const shown = composite(viewer, img);
        const canvas = canvasOf(viewer);
        const irisPx = (Math.hypot(
          viewer.frameState.face.landmarks[469].x - viewer.frameState.face.landmarks[471].x,
          viewer.frameState.face.landmarks[469].y - viewer.frameState.face.landmarks[471].y,
        ) * canvas.width) / img.naturalWidth;
        // The patch spans the iris and some of the white of the eye: a black lens would darken it.
        const r = Math.max(2, Math.round(irisPx * 0.8));
        for (const id of [468, 473]) {
          const d = patchDiff(shown, photo, landmarkToCanvas(viewer, img, id), r);
          results.push({ label, id, ...d });
        }
      } finally {
        viewer.remove();
      }
    }
    console.log(`pupil patches through the lens vs the photo: ${results.map((r) => `${r.label} ${r.id}: diff ${r.diff.toFixed(1)}/255, luma ratio ${r.ratio.toFixed(2)}`).join('; ')}`);
    for (const r of results.filter((x) => x.label === 'clear')) {
      assert(r.diff < 12 && r.ratio > 0.9 && r.ratio < 1.15, `clear lens changes the eye by ${r.diff.toFixed(1)} levels (luma x ${r.ratio.toFixed(2)})`);
    }
    for (const r of results.filter((x) => x.label === 'khronos')) assert(r.ratio > 0.3 && r.ratio < 1.2, `Khronos lens passes ${r.ratio.toFixed(2)} of the eye's light`);
  });
});
