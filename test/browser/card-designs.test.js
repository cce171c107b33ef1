// The card ruler on printed cards that are not the project's own: six ID-1 designs (bank card, ID with a
// printed frame and a photo box, loyalty card with a barcode band, transit card with a large inner panel,
// plain white, near-black) flat on the forehead of four face photos (dark hair on light skin, dark hair on
// dark skin, white hair on light skin, short dark hair), through three cameras (58, 65 and 72 degrees
// horizontal, 640x480), 350-600 mm, head tilts up to 15 degrees. Each frame is rendered once (three.js,
// SwiftShader) and goes through what measureCardScale() runs on a frozen frame (`measureCardOnFrame`, with
// the face the tracker builds from FaceLandmarker's points on the render and the iris edges fitted on it,
// as the tracking worker does).
//
// Ground truth comes from the renderer's known geometry, not from the code under test. Each photo is sized
// from the hand labels in test/fixtures/iris-labels.json where it has any (the labelled horizontal iris
// diameter is 11.7 mm; the true PD is the distance between the labelled iris centres) and, for the photo
// without labels (Biden) and the one with one labelled eye (the face-paint photo: its scale from that eye),
// from FaceLandmarker's iris points on the full-resolution original (the true PD is then the distance
// between those iris centres, so there it measures the render-to-original consistency plus the card scale).
// The photo plane lies parallel to the card, IRIS_OFFSET_MM behind it, so the near PD (no convergence: a
// photo's eyes do not converge) is compared with the truth.
//
// Asserted (regression guards at what the detector reaches now; the issue's targets are printed beside them
// and are NOT all met, see docs/scale.md): of the frames where FaceLandmarker finds the face (the flow needs
// it), the card is measured (a confident card consistent with the face, auto-confirmable) on at least 83 %
// (target 90 %: 36 of 43 frames, 84 %, since the iris rows lie 0.05 radii apart, which moved the face the card
// is checked against: the loyalty card on the business photo at 65 degrees and the transit card on the Obama
// portrait at 58 degrees are measured now, corners 1.16 and 0.12 px off; 34 of 43 before; 36 of 43 before the Obama
// portrait was re-labelled on 2026-12-18, which renders it 5.4 % smaller: two of its frames find a wrong
// outline, 9 and 12 px off, and go to the corner editor, as they should); no measured frame has a corner more
// than 2 px off (wrong outlines go to the corner editor);
// PD error median at most 1 %; the stated PD error (one sigma) covers the observed one at 2.5 sigma on at
// least 90 % of measured frames. The worst PD error is printed (target 2.5 %). A table per design is printed.
import { assert } from './helpers/assert.js';
import { loadImage, toImageData } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';
import { CARD_DESIGNS, apply, createCardScene, project as projectK, rotation } from './helpers/card-scene.js';
import { ID1_CARD_MM, irisFromFaceLandmarks } from '/src/calibration/card-scale.ts';
import { FaceStateBuilder } from '/src/tracking/face-state.ts';
import { eyePixelsOf, fitFaceIrises } from '/src/tracking/iris-edges.ts';
import { measureCardOnFrame } from '/src/elements/card-flow.ts';

const OPENCV_URL = '/assets/opencv/index.js';
const LABELS = '/test/fixtures/iris-labels.json';
const PHOTOS = [
  'business-person.png',
  'face_frontal_earrings_facepaint_cc0.png',
  'face_frontal_biden_pd.jpg',
  'face_frontal_obama_pd.jpg',
];
// Frame numbers whose detector diagnostics and image (a JPEG data URL) are logged, for debugging.
const DEBUG_FRAMES = [];
/** Frames per photo and design (each at its own camera, distance and tilt). */
const FRAMES_PER_PAIR = 2;
const W = 640;
const H = 480;
const fxFor = (deg) => W / 2 / Math.tan((deg * Math.PI) / 360);
const CAMERAS = [58, 65, 72].map((deg) => ({ deg, K: { fx: fxFor(deg), fy: fxFor(deg), cx: 319.5, cy: 239.5, width: W, height: H } }));

/** Deterministic poses: distance, tilt (pitch, yaw, roll within 15 degrees together) and camera per frame. */
function poseFor(i) {
  let s = 1234567 + i * 7919;
  const rnd = () => {
    s = (Math.imul(s, 1664525) + 1013904223) >>> 0;
    return s / 4294967296;
  };
  const z = 350 + 250 * rnd();
  let pitch = -12 + 24 * rnd();
  let yaw = -12 + 24 * rnd();
  let roll = -8 + 16 * rnd();
  const tilt = Math.hypot(pitch, yaw);
  if (tilt > 15) {
    pitch *= 15 / tilt;
    yaw *= 15 / tilt;
  }
  return { z, pitch, yaw, roll, cam: CAMERAS[(i + Math.floor(i / 12)) % 3], t: { x: -30 + 60 * rnd(), y: -40 - 20 * rnd(), z } };
}

async function photoTruth(file, labels, face) {
  const img = await loadImage(`/assets/media/faces/${file}`);
  const entry = labels.photos.find((p) => p.file === file);
  const eyes = entry ? Object.values(entry.eyes) : [];
  if (eyes.length === 2) {
    const hvid = (eyes[0].right - eyes[0].left + eyes[1].right - eyes[1].left) / 2;
    const c = eyes.map((e) => ({ x: (e.left + e.right) / 2, y: e.y }));
    const mm = labels.hvidMm / hvid;
    return { img, irisPx: hvid, irisMid: { x: (c[0].x + c[1].x) / 2, y: (c[0].y + c[1].y) / 2 }, pdMm: Math.hypot(c[1].x - c[0].x, c[1].y - c[0].y) * mm, truth: 'labels' };
  }
  const lms = face.detect(toImageData(img)).faceLandmarks[0];
  assert(lms, `no face on ${file}`);
  const [r, l] = irisFromFaceLandmarks(lms, img.naturalWidth, img.naturalHeight);
  const mpIris = (Math.hypot(r[1].x - r[3].x, r[1].y - r[3].y) + Math.hypot(l[1].x - l[3].x, l[1].y - l[3].y)) / 2;
  const irisPx = eyes.length === 1 ? eyes[0].right - eyes[0].left : mpIris;
  const mm = 11.7 / irisPx;
  return {
    img, irisPx, irisMid: { x: (r[0].x + l[0].x) / 2, y: (r[0].y + l[0].y) / 2 },
    pdMm: Math.hypot(l[0].x - r[0].x, l[0].y - r[0].y) * mm, truth: eyes.length === 1 ? 'one labelled eye + landmarks' : 'landmarks on the original',
  };
}

const median = (a) => {
  const s = a.slice().sort((x, y) => x - y);
  return s.length ? (s.length % 2 ? s[s.length >> 1] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2) : NaN;
};

describe('ID-1 card ruler on printed card designs (renders with known geometry)', function () {
  this.timeout(300000);
  it('measures the card on most frames with a face, never auto-confirms a wrong outline, PD within 1 % median, stated errors cover the observed ones', async () => {
    const labels = await (await fetch(LABELS)).json();
    const face = await createFaceLandmarker();
    const rows = [];
    try {
      let frameNo = 0;
      for (const file of PHOTOS) {
        const truth = await photoTruth(file, labels, face);
        const scene = await createCardScene(truth.img, truth.irisPx, truth.irisMid, CAMERAS[0].K);
        try {
          for (const design of CARD_DESIGNS.flatMap((d) => Array(FRAMES_PER_PAIR).fill(d))) {
            const p = poseFor(frameNo++);
            scene.setDesign(design);
            scene.setIntrinsics(p.cam.K);
            const R = rotation(p.pitch, p.yaw, p.roll);
            const frame = scene.renderAt(R, p.t);
            const row = { design, file, deg: p.cam.deg, z: p.z, tilt: Math.hypot(p.pitch, p.yaw, p.roll), status: 'no face' };
            rows.push(row);
            const lms = face.detect(frame).faceLandmarks[0];
            if (!lms) continue;
            const px = lms.map((q) => ({ x: q.x * W - 0.5, y: q.y * H - 0.5 }));
            // As the tracking worker does: the irises' limbus edges fitted on the frame (the iris centres and
            // the face's scale then come from them where the fit is trusted).
            const packed = new Float32Array(px.length * 3);
            px.forEach((q, i) => {
              packed[i * 3] = q.x;
              packed[i * 3 + 1] = q.y;
            });
            const iris = fitFaceIrises(packed, W, H, (box) => eyePixelsOf(frame.data, W, box.x, box.y, box.width, box.height), 0);
            const tracked = new FaceStateBuilder().build(px, p.cam.K, 0, 11.7, iris);
            const dbg = DEBUG_FRAMES.includes(frameNo - 1);
            if (dbg) {
              const w = ID1_CARD_MM.width / 2;
              const h = ID1_CARD_MM.height / 2;
              console.log(`  [${frameNo - 1}] true corners ${JSON.stringify([[-w, -h, 0], [w, -h, 0], [w, h, 0], [-w, h, 0]].map((X) => projectK(p.cam.K, apply(R, p.t, X))).map((c) => [+c.x.toFixed(1), +c.y.toFixed(1)]))}`);
            }
            if (dbg) console.log(`FRAME ${frameNo - 1} ${scene.canvas.toDataURL('image/jpeg', 0.92)}`);
            const out = await measureCardOnFrame(frame, tracked, p.cam.K, { openCVUrl: OPENCV_URL, debug: dbg ? (m) => console.log(`  [${frameNo - 1}] ${m}`) : undefined });
            row.status = out.status;
            row.reason = out.reason;
            row.confidence = out.detection.confidence;
            row.diag = out.detection.corners ? `sup ${out.detection.edgeSupport.toFixed(2)} res ${out.detection.edgeResidualPx.toFixed(2)} asp ${out.detection.aspect.toFixed(3)} dr ${out.detection.depthRatio?.toFixed(2)} tilt ${out.detection.tiltFromFaceDeg?.toFixed(0)}` : "";
            if (!out.scale) continue;
            const w = ID1_CARD_MM.width / 2;
            const h = ID1_CARD_MM.height / 2;
            const truthCorners = [[-w, -h, 0], [w, -h, 0], [w, h, 0], [-w, h, 0]].map((X) => projectK(p.cam.K, apply(R, p.t, X)));
            row.cornerPx = Math.max(...out.corners.map((c, i) => Math.hypot(c.x - truthCorners[i].x, c.y - truthCorners[i].y)));
            row.pdErr = out.scale.nearPupillaryDistanceMm / truth.pdMm - 1;
            row.pdSigma = out.scale.expectedError.nearPupillaryDistanceMm / truth.pdMm;
            row.pdErrPx = (out.scale.nearPupillaryDistanceMm - truth.pdMm) / out.scale.mmPerPixelAtIris;
            row.irisPx = out.scale.irisDiameterMm / out.scale.mmPerPixelAtIris;
          }
        } finally {
          scene.dispose();
        }
      }
    } finally {
      face.close();
    }
    const lines = [];
    for (const design of CARD_DESIGNS) {
      lines.push(`design ${design}:`);
      for (const r of rows.filter((x) => x.design === design)) {
        lines.push(
          `  ${r.file.padEnd(40)} ${r.deg} deg z ${r.z.toFixed(0)} tilt ${r.tilt.toFixed(1)}: ${r.status}${r.reason ? ` (${r.reason})` : ''}` +
            (r.confidence !== undefined ? ` conf ${r.confidence.toFixed(2)} [${r.diag}]` : '') +
            (r.pdErr !== undefined ? ` corners ${r.cornerPx.toFixed(2)} px, PD ${(100 * r.pdErr).toFixed(2)} % (stated ${(100 * r.pdSigma).toFixed(2)} %)` : ''),
        );
      }
    }
    const withFace = rows.filter((r) => r.status !== 'no face');
    const measured = rows.filter((r) => r.pdErr !== undefined && r.status === 'measured');
    const errs = measured.map((r) => Math.abs(r.pdErr));
    const covered = measured.filter((r) => Math.abs(r.pdErr) <= 2.5 * r.pdSigma).length;
    const worstCorner = Math.max(...measured.map((r) => r.cornerPx));
    // The corner editor opens pre-filled with the doubtful frames' outlines: how near the card they are.
    const doubtful = withFace.filter((r) => r.status === 'doubtful' && r.cornerPx !== undefined);
    const prefilledNear = doubtful.filter((r) => r.cornerPx <= 2).length;
    lines.push(
      `face found on ${withFace.length}/${rows.length} frames; card measured on ${measured.length}/${withFace.length} of them (target 90 %), ` +
        `${withFace.filter((r) => r.status === 'doubtful').length} doubtful (corner editor), ${withFace.filter((r) => r.status === 'not-found').length} not found; ` +
        `PD error median ${(100 * median(errs)).toFixed(2)} % (target 1 %), worst ${(100 * Math.max(...errs)).toFixed(2)} % (target 2.5 %); ` +
        `worst measured corner ${worstCorner.toFixed(2)} px; |error| <= 2.5 stated sigma on ${covered}/${measured.length}; ` +
        `doubtful outlines within 2 px (editor pre-filled near the card): ${prefilledNear}/${doubtful.length}`,
    );
    for (const design of CARD_DESIGNS) {
      const d = withFace.filter((r) => r.design === design);
      const m = d.filter((r) => r.status === 'measured' && r.pdErr !== undefined);
      const e = m.map((r) => Math.abs(r.pdErr));
      lines.push(`  ${design.padEnd(8)} measured ${m.length}/${d.length}` + (m.length ? `, PD error median ${(100 * median(e)).toFixed(2)} %, worst ${(100 * Math.max(...e)).toFixed(2)} %` : ''));
    }
    // The iris-centre error seen on these renders (frames whose corners are right): PD error in pixels over
    // the iris diameter in pixels (IRIS_CENTRE_SIGMA_REL in card-scale.ts comes from this line).
    const good = rows.filter((r) => r.cornerPx !== undefined && r.cornerPx < 1);
    const rel = good.map((r) => r.pdErrPx / Math.SQRT2 / r.irisPx);
    lines.push(`iris-centre error on ${good.length} frames with corners within 1 px: rms ${(Math.sqrt(rel.reduce((a, v) => a + v * v, 0) / rel.length) * 100).toFixed(2)} % of the iris diameter per eye (PD error px / sqrt 2 / iris px; median iris ${median(good.map((r) => r.irisPx)).toFixed(1)} px)`);
    console.log(lines.join('\n'));
    assert(measured.length >= 0.83 * withFace.length, `card measured on ${measured.length} of ${withFace.length} frames with a face`);
    assert(worstCorner <= 2, `a measured (auto-confirmable) card is ${worstCorner.toFixed(2)} px off`);
    assert(median(errs) <= 0.01, `PD median error ${(100 * median(errs)).toFixed(2)} %`);
    assert(covered >= 0.9 * measured.length, `stated PD error covers the observed one on ${covered} of ${measured.length} frames`);
    // An outline on a printed frame or band just inside the card's edge (the card's colour goes on past a
    // side) is searched further out: 3 of the 7 doubtful frames are pre-filled within 2 px (1 before).
    assert(prefilledNear >= 3, `only ${prefilledNear} of ${doubtful.length} doubtful outlines within 2 px of the card`);
  });
});
