// Acceptance test for the ID-1 card ruler: three.js renders a face photo with a card flat on the forehead
// at known poses and a known K (640x480, fx = fy = 600, SwiftShader WebGL); card-detect (opencv.js) finds
// the card, card-scale recovers its pose. Asserted: every corner within 2 px of its true projection and
// the recovered card depth (equivalently mm per pixel at the card) within 1 %.
//
// The photo plane is sized so that the iris is 11.7 mm wide: FaceLandmarker measures the iris on the
// original photo once (horizontal pair of points 469/471 and 474/476, both eyes averaged). The head is
// rigid: the photo plane lies parallel to the card, IRIS_OFFSET_MM (22 mm) behind it, with the iris
// midpoint 44 mm below the card centre (the canonical face model's layout, see card-scale.ts).
import { assert } from './helpers/assert.js';
import { loadImage, toImageData } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';
import { IRIS_MM, apply, createCardScene, project as projectK, rotation } from './helpers/card-scene.js';
import { detectCard } from '/src/calibration/card-detect.ts';
import {
  ID1_CARD_MM,
  cardPoseFromCorners,
  faceScaleFromCard,
  irisFromFaceLandmarks,
} from '/src/calibration/card-scale.ts';

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';
const OPENCV_URL = '/assets/opencv/index.js';
const W = 640;
const H = 480;
const K = { fx: 600, fy: 600, cx: 319.5, cy: 239.5, width: W, height: H };
// Set to true to log detector diagnostics and each rendered frame as a JPEG data URL.
const DEBUG = false;

const POSES = [
  { pitch: 0, yaw: 0, roll: 0, t: { x: 0, y: -45, z: 450 } },
  { pitch: 20, yaw: 0, roll: 0, t: { x: 10, y: -40, z: 350 } },
  { pitch: -10, yaw: 25, roll: 0, t: { x: -20, y: -50, z: 550 } },
  { pitch: 5, yaw: -30, roll: 8, t: { x: 20, y: -30, z: 600 } },
  { pitch: 25, yaw: 15, roll: -5, t: { x: 0, y: -35, z: 400 } },
];

describe('ID-1 card ruler on a rendered face (three.js, SwiftShader)', () => {
  it('finds every corner within 2 px and the card depth within 1 %', async () => {
    const img = await loadImage(PHOTO);
    const face = await createFaceLandmarker();
    const photoLms = face.detect(toImageData(img)).faceLandmarks[0];
    assert(photoLms, 'FaceLandmarker found no face on the original photo');
    const [rEye, lEye] = irisFromFaceLandmarks(photoLms, img.naturalWidth, img.naturalHeight);
    const irisPx = (Math.hypot(rEye[1].x - rEye[3].x, rEye[1].y - rEye[3].y) + Math.hypot(lEye[1].x - lEye[3].x, lEye[1].y - lEye[3].y)) / 2;
    const irisMid = { x: (rEye[0].x + lEye[0].x) / 2, y: (rEye[0].y + lEye[0].y) / 2 };
    console.log(`photo ${img.naturalWidth}x${img.naturalHeight}: iris ${irisPx.toFixed(2)} px wide -> ${(IRIS_MM / irisPx).toFixed(4)} mm per photo pixel`);

    const cardScene = await createCardScene(img, irisPx, irisMid, K);

    const w = ID1_CARD_MM.width / 2;
    const h = ID1_CARD_MM.height / 2;
    let maxCorner = 0;
    let maxScale = 0;
    const lines = [];
    const failures = [];
    try {
      for (const p of POSES) {
        const R = rotation(p.pitch, p.yaw, p.roll);
        const frame = cardScene.renderAt(R, p.t);
        const truth = [[-w, -h, 0], [w, -h, 0], [w, h, 0], [-w, h, 0]].map((X) => projectK(K, apply(R, p.t, X)));
        const det = await detectCard(frame, { openCVUrl: OPENCV_URL, intrinsics: K, debug: DEBUG ? (m) => console.log(m) : undefined });
        if (DEBUG) console.log('FRAME ' + cardScene.canvas.toDataURL('image/jpeg', 0.9));
        assert(det.corners, `pose ${JSON.stringify(p)}: no card found (${det.reason})`);
        const errs = det.corners.map((c, i) => Math.hypot(c.x - truth[i].x, c.y - truth[i].y));
        const pose = cardPoseFromCorners(det.corners, K);
        const scaleErr = pose.depthMm / p.t.z - 1;
        const mmpxErr = pose.mmPerPixel / (p.t.z / 600) - 1;
        maxCorner = Math.max(maxCorner, ...errs);
        maxScale = Math.max(maxScale, Math.abs(scaleErr), Math.abs(mmpxErr));

        lines.push(
          `pitch ${p.pitch} yaw ${p.yaw} roll ${p.roll} z ${p.t.z}: corners max ${Math.max(...errs).toFixed(3)} px ` +
            `(${errs.map((e) => e.toFixed(2)).join(', ')}), depth ${pose.depthMm.toFixed(2)} mm (${(100 * scaleErr).toFixed(3)} %), ` +
            `confidence ${det.confidence.toFixed(2)}, tilt ${pose.tiltDeg.toFixed(1)} deg` +
            (Math.max(...errs) > 2 ? ` found ${JSON.stringify(det.corners.map((c) => [+c.x.toFixed(1), +c.y.toFixed(1)]))} truth ${JSON.stringify(truth.map((c) => [+c.x.toFixed(1), +c.y.toFixed(1)]))}` : ''),
        );
        for (let i = 0; i < 4; i++) if (!(errs[i] <= 2)) failures.push(`pose ${JSON.stringify(p)}: corner ${i} off by ${errs[i].toFixed(2)} px`);
        if (!(Math.abs(scaleErr) <= 0.01)) failures.push(`pose ${JSON.stringify(p)}: depth off by ${(100 * scaleErr).toFixed(2)} %`);
        if (failures.length) continue;
        // Full chain where the face is still found with the card on the forehead (logged, loosely checked).
        let irisNote = 'face not found on the render';
        const lms = face.detect(frame).faceLandmarks[0];
        if (lms) {
          const fs = faceScaleFromCard(pose, K, irisFromFaceLandmarks(lms, W, H));
          irisNote = `iris ${fs.irisDiameterMm.toFixed(2)} mm (+/- ${fs.expectedError.irisDiameterMm.toFixed(2)}), near PD ${fs.nearPupillaryDistanceMm.toFixed(1)} mm`;
          lines[lines.length - 1] += `; ${irisNote}`;
          const ok = fs.irisDiameterMm >= IRIS_MM * 0.9 && fs.irisDiameterMm <= IRIS_MM * 1.1;
          if (!ok) failures.push(`pose ${JSON.stringify(p)}: iris diameter from the card ${fs.irisDiameterMm.toFixed(2)} mm`);
        } else {
          lines[lines.length - 1] += `; ${irisNote}`;
        }
      }
    } finally {
      console.log(lines.join('\n'));
      console.log(`card ruler: max corner error ${maxCorner.toFixed(3)} px, max scale error ${(100 * maxScale).toFixed(3)} %`);
      face.close();
      cardScene.dispose();
    }
    assert(failures.length === 0, failures.join('\n'));
  });
});
