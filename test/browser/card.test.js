// Acceptance test for the ID-1 card ruler: three.js renders a face photo with a card flat on the forehead
// at known poses and a known K (640x480, fx = fy = 600, SwiftShader WebGL); card-detect (opencv.js) finds
// the card, card-scale recovers its pose. Asserted: every corner within 2 px of its true projection and
// the recovered card depth (equivalently mm per pixel at the card) within 1 %.
//
// The photo plane is sized so that the iris is 11.7 mm wide: FaceLandmarker measures the iris on the
// original photo once (horizontal pair of points 469/471 and 474/476, both eyes averaged). The head is
// rigid: the photo plane lies parallel to the card, IRIS_OFFSET_MM (22 mm) behind it, with the iris
// midpoint 44 mm below the card centre (the canonical face model's layout, see card-scale.ts).
import * as THREE from 'three';
import { assert } from './helpers/assert.js';
import { loadImage, toImageData } from './helpers/images.js';
import { createFaceLandmarker } from './helpers/mediapipe.js';
import { detectCard } from '/src/calibration/card-detect.ts';
import {
  ID1_CARD_MM,
  IRIS_OFFSET_MM,
  cardPoseFromCorners,
  faceScaleFromCard,
  irisFromFaceLandmarks,
} from '/src/calibration/card-scale.ts';

const PHOTO = '/assets/media/faces/face_frontal_obama_pd.jpg';
const OPENCV_URL = '/assets/opencv/index.js';
const W = 640;
const H = 480;
const K = { fx: 600, fy: 600, cx: 319.5, cy: 239.5, width: W, height: H };
const IRIS_MM = 11.7;
// Set to true to log detector diagnostics and each rendered frame as a JPEG data URL.
const DEBUG = false;
const EYES_BELOW_CARD_MM = 44;

/** Row-major 3x3 rotation from pitch (about x), yaw (about y), roll (about z), degrees; R = Rz Ry Rx. */
function rotation(pitch, yaw, roll) {
  const e = new THREE.Euler((pitch * Math.PI) / 180, (yaw * Math.PI) / 180, (roll * Math.PI) / 180, 'XYZ');
  const m = new THREE.Matrix4().makeRotationFromEuler(e).elements; // column-major
  return [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]];
}
const apply = (R, t, [X, Y, Z]) => ({
  x: R[0] * X + R[1] * Y + R[2] * Z + t.x,
  y: R[3] * X + R[4] * Y + R[5] * Z + t.y,
  z: R[6] * X + R[7] * Y + R[8] * Z + t.z,
});
/** Pinhole projection, OpenCV convention (pixel centres at integer coordinates). */
const project = (P) => ({ x: K.fx * (P.x / P.z) + K.cx, y: K.fy * (P.y / P.z) + K.cy });

/** A three.js camera that projects exactly like K (OpenCV pixel u lands on window coordinate u + 0.5). */
function cameraFromK(near = 10, far = 5000) {
  const cam = new THREE.PerspectiveCamera();
  const m = new THREE.Matrix4().set(
    (2 * K.fx) / W, 0, 1 - (2 * (K.cx + 0.5)) / W, 0,
    0, (2 * K.fy) / H, (2 * (K.cy + 0.5)) / H - 1, 0,
    0, 0, -(far + near) / (far - near), (-2 * far * near) / (far - near),
    0, 0, -1, 0,
  );
  cam.projectionMatrix.copy(m);
  cam.projectionMatrixInverse.copy(m).invert();
  return cam;
}

/** An ID-1 card texture: light background, printed blocks and text, a chip. */
function cardTexture() {
  const c = document.createElement('canvas');
  c.width = 856;
  c.height = 540;
  const g = c.getContext('2d');
  const grad = g.createLinearGradient(0, 0, 856, 540);
  grad.addColorStop(0, '#eef3f8');
  grad.addColorStop(1, '#d9e4ee');
  g.fillStyle = grad;
  g.fillRect(0, 0, 856, 540);
  g.fillStyle = '#2b4f7a';
  g.fillRect(40, 36, 300, 56); // bank name band
  g.fillStyle = '#ffffff';
  g.font = 'bold 40px sans-serif';
  g.fillText('TRUESIZE BANK', 52, 78);
  g.fillStyle = '#c9a646'; // chip
  g.fillRect(90, 200, 110, 84);
  g.strokeStyle = '#8a6d1f';
  g.lineWidth = 3;
  g.strokeRect(90, 200, 110, 84);
  g.beginPath();
  g.moveTo(145, 200);
  g.lineTo(145, 284);
  g.moveTo(90, 242);
  g.lineTo(200, 242);
  g.stroke();
  g.fillStyle = '#34383c';
  g.font = '44px monospace';
  g.fillText('4000 1234 5678 9010', 70, 380);
  g.font = '28px sans-serif';
  g.fillText('VALID THRU 12/29', 420, 440);
  g.fillText('A N OTHER', 70, 480);
  g.fillStyle = 'rgba(220,60,50,0.8)';
  g.beginPath();
  g.arc(700, 440, 50, 0, 2 * Math.PI);
  g.fill();
  const tex = new THREE.CanvasTexture(c);
  tex.flipY = false;
  tex.colorSpace = THREE.SRGBColorSpace;
  return tex;
}

function cardMesh() {
  const w = ID1_CARD_MM.width;
  const h = ID1_CARD_MM.height;
  const r = 3.18; // ISO/IEC 7810 corner radius
  const s = new THREE.Shape();
  s.moveTo(-w / 2 + r, -h / 2);
  s.lineTo(w / 2 - r, -h / 2);
  s.quadraticCurveTo(w / 2, -h / 2, w / 2, -h / 2 + r);
  s.lineTo(w / 2, h / 2 - r);
  s.quadraticCurveTo(w / 2, h / 2, w / 2 - r, h / 2);
  s.lineTo(-w / 2 + r, h / 2);
  s.quadraticCurveTo(-w / 2, h / 2, -w / 2, h / 2 - r);
  s.lineTo(-w / 2, -h / 2 + r);
  s.quadraticCurveTo(-w / 2, -h / 2, -w / 2 + r, -h / 2);
  const geo = new THREE.ShapeGeometry(s, 12);
  const pos = geo.attributes.position;
  const uv = geo.attributes.uv;
  for (let i = 0; i < pos.count; i++) uv.setXY(i, (pos.getX(i) + w / 2) / w, (pos.getY(i) + h / 2) / h);
  return new THREE.Mesh(geo, new THREE.MeshBasicMaterial({ map: cardTexture(), side: THREE.DoubleSide }));
}

async function photoMesh(img, irisPx, irisMid) {
  const s = IRIS_MM / irisPx; // mm per photo pixel
  const tex = new THREE.Texture(img);
  tex.flipY = false;
  tex.colorSpace = THREE.SRGBColorSpace;
  tex.needsUpdate = true;
  const geo = new THREE.PlaneGeometry(img.naturalWidth * s, img.naturalHeight * s);
  const mesh = new THREE.Mesh(geo, new THREE.MeshBasicMaterial({ map: tex, side: THREE.DoubleSide }));
  // Head coordinates (OpenCV axes, card centre at the origin): iris midpoint at (0, 44, 22).
  mesh.position.set(
    (img.naturalWidth / 2 - irisMid.x) * s,
    EYES_BELOW_CARD_MM + (img.naturalHeight / 2 - irisMid.y) * s,
    IRIS_OFFSET_MM,
  );
  return mesh;
}

function render(renderer, camera, scene, head, R, t) {
  const m = new THREE.Matrix4().set(R[0], R[1], R[2], t.x, R[3], R[4], R[5], t.y, R[6], R[7], R[8], t.z, 0, 0, 0, 1);
  head.matrix.copy(m);
  head.matrixAutoUpdate = false;
  renderer.render(scene, camera);
  return toImageData(renderer.domElement, W, H);
}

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

    const canvas = document.createElement('canvas');
    const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
    renderer.setPixelRatio(1);
    renderer.setSize(W, H, false);
    const scene = new THREE.Scene();
    scene.background = new THREE.Color(0x303438);
    const camera = cameraFromK();
    const world = new THREE.Group(); // OpenCV camera axes (x right, y down, z forward) inside GL's
    world.scale.set(1, -1, -1);
    scene.add(world);
    const head = new THREE.Group();
    world.add(head);
    head.add(cardMesh());
    head.add(await photoMesh(img, irisPx, irisMid));

    const w = ID1_CARD_MM.width / 2;
    const h = ID1_CARD_MM.height / 2;
    let maxCorner = 0;
    let maxScale = 0;
    const lines = [];
    const failures = [];
    try {
      for (const p of POSES) {
        const R = rotation(p.pitch, p.yaw, p.roll);
        const frame = render(renderer, camera, scene, head, R, p.t);
        const truth = [[-w, -h, 0], [w, -h, 0], [w, h, 0], [-w, h, 0]].map((X) => project(apply(R, p.t, X)));
        const det = await detectCard(frame, { openCVUrl: OPENCV_URL, intrinsics: K, debug: DEBUG ? (m) => console.log(m) : undefined });
        if (DEBUG) console.log('FRAME ' + renderer.domElement.toDataURL('image/jpeg', 0.9));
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
      renderer.dispose();
    }
    assert(failures.length === 0, failures.join('\n'));
  });
});
