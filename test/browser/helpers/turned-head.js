// Semi-synthetic turned heads from a real frontal photo (a photo-textured head, as in the face-profiling
// augmentation of 3DDFA): the photo is tracked once with MediaPipe's FaceLandmarker (tasks-vision, straight,
// not through the SDK); a closed head surface is built in millimetres and textured with the photo's own
// pixels, then rendered with three.js at a known K, distance and yaw into an image (blob URL) that the
// viewer tracks like any photo.
//
// What the head is made of (nothing of it comes from the SDK: not its head occluder model, its canonical
// face, its anchors or its pose):
// - the scale: the photo's mean horizontal iris diameter (MediaPipe's iris landmarks 469/471, 474/476) is
//   taken as 11.7 mm (the population mean; the SDK assumes the same figure, so its depth should match the
//   render's distance);
// - the face: MediaPipe's 468 landmarks of the frontal photo (x, y in pixels, z in the same scale),
//   triangulated with MediaPipe's canonical face mesh topology (canonical_face_model.obj, its faces only),
//   rasterised into a depth map over the photo;
// - the rest of the head: an ellipsoid (an egg: one vertical semi-axis above the ear level, another below)
//   whose frontal outline is fitted to the person mask of the photo (MediaPipe's selfie segmenter) at the
//   ear level (the ears inside it) and at the top of the head, and whose depth is a fixed anthropometric
//   figure (head length about 200 mm); the face sits on it where it stands out of it (the surface is the
//   nearer of the two);
// - the texture: the front half of that surface carries the photo's pixels by orthographic projection
//   (the texture coordinate of a surface point is the photo pixel in front of it: at yaw 0 the render is the
//   photo); texels outside the person mask are cut out and show the back half behind them, which is a
//   plain colour (the hair's, sampled above the forehead). A short neck (a cylinder, textured the same way)
//   keeps the head from floating.
// Ground truth from this file only: the rendered yaw and distance, K, and any photo pixel (a texture
// coordinate) taken to the surface point carrying it, turned and projected with K, with its visibility (a
// ray from the camera to it, against the head's own meshes).
import * as THREE from 'three';
import { createFaceLandmarker, loadVision, MODELS } from './mediapipe.js';
import { loadImage } from './images.js';

export const IRIS_MM = 11.7;
/** Half the head's length (glabella to the back of the head, about 195-200 mm), mm. */
const HEAD_HALF_DEPTH_MM = 100;
/** The egg's front semi-axis (the forehead's and the sides' curve), mm. */
const HEAD_FRONT_MM = 95;
/** The nose tip in front of the ears' plane (tragion to pronasale, about 110-120 mm in adults), mm. */
const NOSE_TIP_MM = 112;
/** How far outside the face oval the face's step to the egg fades out, mm. */
const BLEND_MM = 25;
/** The skull's half-width over the face contour's at the ears (234/454), mm, and the ears' slope backwards. */
const SKULL_MARGIN_MM = 10;
const EAR_SLOPE = 1.5;
// MediaPipe's face oval (FACEMESH_FACE_OVAL), in order round the face.
const FACE_OVAL = [10, 338, 297, 332, 284, 251, 389, 356, 454, 323, 361, 288, 397, 365, 379, 378, 400, 377, 152, 148, 176, 149, 150, 136, 172, 58, 132, 93, 234, 127, 162, 21, 54, 103, 67, 109];

let faceTopology;
async function canonicalTriangles() {
  faceTopology ??= (async () => {
    const text = await (await fetch('/assets/media/face_geometry/canonical_face_model.obj')).text();
    const tris = [];
    for (const line of text.split('\n')) {
      if (!line.startsWith('f ')) continue;
      tris.push(line.trim().split(/\s+/).slice(1).map((t) => parseInt(t, 10) - 1));
    }
    return tris;
  })();
  return faceTopology;
}

/** The person mask (0-1 per photo pixel, Float32Array) from MediaPipe's selfie segmenter, on a crop round the head. */
async function personMask(img, box) {
  const { vision, fileset } = await loadVision();
  const segmenter = await vision.ImageSegmenter.createFromOptions(fileset, {
    baseOptions: { modelAssetPath: MODELS.selfie, delegate: 'CPU' }, runningMode: 'IMAGE', outputConfidenceMasks: true, outputCategoryMask: false,
  });
  const W = img.naturalWidth, H = img.naturalHeight;
  const crop = new OffscreenCanvas(box.w, box.h);
  crop.getContext('2d').drawImage(img, box.x, box.y, box.w, box.h, 0, 0, box.w, box.h);
  const mask = new Float32Array(W * H);
  const result = segmenter.segment(crop);
  const m = result.confidenceMasks[0];
  const data = m.getAsFloat32Array();
  for (let y = 0; y < box.h; y++) {
    for (let x = 0; x < box.w; x++) {
      const mx = Math.min(m.width - 1, Math.floor((x * m.width) / box.w)), my = Math.min(m.height - 1, Math.floor((y * m.height) / box.h));
      const px = box.x + x, py = box.y + y;
      if (px >= 0 && py >= 0 && px < W && py < H) mask[py * W + px] = data[my * m.width + mx];
    }
  }
  result.close?.();
  segmenter.close();
  return mask;
}

/**
 * Tracks the frontal photo and builds the head. Returns { img, landmarks (photo px), mmPerPx, group (the
 * head, in mm: x right, y up, z towards the camera, origin at the ellipsoid's centre), surfacePoint(u, v),
 * dims, photoYaw (MediaPipe's own reading of the photo's yaw, deg) }.
 */
export async function buildHead(url) {
  const img = await loadImage(url);
  const W = img.naturalWidth, H = img.naturalHeight;
  const landmarker = await createFaceLandmarker({ outputFacialTransformationMatrixes: true });
  const res = landmarker.detect(img);
  landmarker.close();
  if (!res.faceLandmarks.length) throw new Error(`buildHead: no face on ${url}`);
  const lm = res.faceLandmarks[0].map((p) => ({ u: p.x * W, v: p.y * H, z: p.z * W }));
  const m = res.facialTransformationMatrixes?.[0]?.data; // column-major 4x4
  const photoYaw = m ? (Math.atan2(m[8], m[10]) * 180) / Math.PI : NaN;
  const irisPx = (Math.hypot(lm[469].u - lm[471].u, lm[469].v - lm[471].v) + Math.hypot(lm[474].u - lm[476].u, lm[474].v - lm[476].v)) / 2;
  const s = IRIS_MM / irisPx; // mm per photo px

  // Ear level and the face's midline: the face contour at the ears (234 right, 454 left).
  const u0 = (lm[234].u + lm[454].u) / 2;
  const v0 = (lm[234].v + lm[454].v) / 2;
  const faceHalfPx = Math.abs(lm[454].u - lm[234].u) / 2;
  const chinV = lm[152].v;
  const box = { x: Math.round(u0 - 3 * faceHalfPx), y: Math.round(v0 - 3.2 * faceHalfPx), w: Math.round(6 * faceHalfPx), h: Math.round(5.6 * faceHalfPx) };
  const mask = await personMask(img, box);
  const at = (u, v) => mask[Math.min(H - 1, Math.max(0, Math.round(v))) * W + Math.min(W - 1, Math.max(0, Math.round(u)))];
  // The outline's half-width at ear level (the ears included): the person mask's run round u0 on rows
  // between the eyes and the mouth (the widest of them), capped at 1.5 face half-widths (shoulders).
  let halfW = faceHalfPx;
  for (let v = Math.round(lm[159].v); v <= Math.round(lm[13].v); v += 2) {
    let l = u0, r = u0;
    while (l > u0 - 1.5 * faceHalfPx && at(l - 1, v) > 0.5) l--;
    while (r < u0 + 1.5 * faceHalfPx && at(r + 1, v) > 0.5) r++;
    halfW = Math.max(halfW, Math.min(u0 - l, r - u0));
  }
  // The top of the head: the mask's topmost row on the midline.
  let topV = lm[10].v;
  while (topV > 0 && at(u0, topV - 1) > 0.5) topV--;
  const a = halfW * s * 0.97; // a hair inside the outline
  const bUp = (v0 - topV) * s * 0.99;
  const bDown = (chinV - v0) * s * 1.02;
  const cBack = HEAD_HALF_DEPTH_MM;
  const X = (u) => (u - u0) * s;
  const Y = (v) => -(v - v0) * s;
  const U = (x) => x / s + u0;
  const V = (y) => v0 - y / s;
  const q = (x, y) => Math.max(0, 1 - (x / a) ** 2 - (y / (y >= 0 ? bUp : bDown)) ** 2);

  // The face's depth (mm, towards the camera): MediaPipe's z as it is (a rigid face), placed so that the nose
  // tip stands NOSE_TIP_MM in front of the ears' plane (the egg's outline plane, z = 0).
  const tris = await canonicalTriangles();
  const faceZraw = lm.slice(0, 468).map((p) => -p.z * s);
  const zoff = NOSE_TIP_MM - faceZraw[1];
  const faceZ = faceZraw.map((z) => z + zoff);
  const c = HEAD_FRONT_MM;
  // The skull: the egg narrowed to the face's width at the ears plus SKULL_MARGIN_MM (the outline at the ears
  // is the ears' own); beyond it (the ears, hair over them) the surface turns back (EAR_SLOPE mm behind the
  // ears' plane per mm outwards), like an ear standing out from the head.
  const aSkull = Math.min(a, faceHalfPx * s + SKULL_MARGIN_MM);
  const ellZ = (x, y) => {
    const b = y >= 0 ? bUp : bDown;
    const r = Math.max(0, 1 - (y / b) ** 2);
    const qs = r - (x / aSkull) ** 2;
    if (qs >= 0) return c * Math.sqrt(qs);
    return -EAR_SLOPE * (Math.abs(x) - aSkull * Math.sqrt(r));
  };
  const oval = FACE_OVAL.map((i) => ({ x: X(lm[i].u), y: Y(lm[i].v), dz: faceZ[i] - ellZ(X(lm[i].u), Y(lm[i].v)) }));
  /** Outside the face oval: the egg, raised or lowered by the oval's step to it, fading over BLEND_MM. */
  const blendZ = (x, y) => {
    let best = Infinity, dz = 0, inside = false;
    for (let k = 0, j = oval.length - 1; k < oval.length; j = k++) {
      const A = oval[j], B = oval[k];
      if ((A.y > y) !== (B.y > y) && x < ((B.x - A.x) * (y - A.y)) / (B.y - A.y) + A.x) inside = !inside;
      const ex = B.x - A.x, ey = B.y - A.y;
      const t = Math.min(1, Math.max(0, ((x - A.x) * ex + (y - A.y) * ey) / (ex * ex + ey * ey)));
      const d = Math.hypot(A.x + t * ex - x, A.y + t * ey - y);
      if (d < best) { best = d; dz = A.dz + t * (B.dz - A.dz); }
    }
    const w = Math.max(0, 1 - best / BLEND_MM);
    return { inside, z: ellZ(x, y) + dz * w * w * (3 - 2 * w) };
  };
  const step = 1; // photo px
  const gx0 = Math.floor(u0 - 1.6 * faceHalfPx), gy0 = Math.floor(v0 - 2.2 * faceHalfPx);
  const gw = Math.ceil(3.2 * faceHalfPx), gh = Math.ceil(4 * faceHalfPx);
  const depth = new Float32Array(gw * gh).fill(-Infinity);
  for (const [i, j, k] of tris) {
    const A = lm[i], B = lm[j], C = lm[k];
    const minX = Math.floor(Math.min(A.u, B.u, C.u)), maxX = Math.ceil(Math.max(A.u, B.u, C.u));
    const minY = Math.floor(Math.min(A.v, B.v, C.v)), maxY = Math.ceil(Math.max(A.v, B.v, C.v));
    const d = (B.v - C.v) * (A.u - C.u) + (C.u - B.u) * (A.v - C.v);
    if (Math.abs(d) < 1e-9) continue;
    for (let y = minY; y <= maxY; y++) {
      for (let x = minX; x <= maxX; x++) {
        const w1 = ((B.v - C.v) * (x - C.u) + (C.u - B.u) * (y - C.v)) / d;
        const w2 = ((C.v - A.v) * (x - C.u) + (A.u - C.u) * (y - C.v)) / d;
        const w3 = 1 - w1 - w2;
        if (w1 < -1e-6 || w2 < -1e-6 || w3 < -1e-6) continue;
        const gx = x - gx0, gy = y - gy0;
        if (gx < 0 || gy < 0 || gx >= gw || gy >= gh) continue;
        const z = w1 * faceZ[i] + w2 * faceZ[j] + w3 * faceZ[k];
        if (z > depth[gy * gw + gx]) depth[gy * gw + gx] = z;
      }
    }
  }
  const faceDepth = (u, v) => {
    // bilinear over the grid, -Infinity outside the face
    const x = u - gx0, y = v - gy0;
    const x0 = Math.floor(x), y0 = Math.floor(y);
    if (x0 < 0 || y0 < 0 || x0 + 1 >= gw || y0 + 1 >= gh) return -Infinity;
    const fx = x - x0, fy = y - y0;
    const d00 = depth[y0 * gw + x0], d10 = depth[y0 * gw + x0 + 1], d01 = depth[(y0 + 1) * gw + x0], d11 = depth[(y0 + 1) * gw + x0 + 1];
    if (![d00, d10, d01, d11].every(Number.isFinite)) return Math.max(d00, d10, d01, d11);
    return (d00 * (1 - fx) + d10 * fx) * (1 - fy) + (d01 * (1 - fx) + d11 * fx) * fy;
  };
  /** The front surface's depth at a photo pixel (mm). */
  const surfaceZ = (u, v) => {
    const f = faceDepth(u, v);
    const bz = blendZ(X(u), Y(v));
    return bz.inside && Number.isFinite(f) ? f : bz.z;
  };

  // The texture: the photo with alpha = the person mask.
  const tex = new OffscreenCanvas(W, H);
  const tctx = tex.getContext('2d', { willReadFrequently: true });
  tctx.drawImage(img, 0, 0);
  const pix = tctx.getImageData(0, 0, W, H);
  for (let i = 0; i < W * H; i++) pix.data[i * 4 + 3] = Math.round(255 * Math.min(1, Math.max(0, (mask[i] - 0.3) / 0.4)));
  tctx.putImageData(pix, 0, 0);
  // The hair colour: the median of the pixels just above the forehead (between the face's top and the head's).
  const hair = [[], [], []];
  for (let v = Math.round(topV + 0.2 * (lm[10].v - topV)); v < Math.round(topV + 0.6 * (lm[10].v - topV)); v++) {
    for (let u = Math.round(u0 - 0.4 * faceHalfPx); u < u0 + 0.4 * faceHalfPx; u++) {
      const i = (v * W + u) * 4;
      if (pix.data[i + 3] > 200) for (let k = 0; k < 3; k++) hair[k].push(pix.data[i + k]);
    }
  }
  const med = (arr) => (arr.sort((p, q) => p - q), arr[Math.floor(arr.length / 2)] ?? 60);
  const hairColor = new THREE.Color().setRGB(med(hair[0]) / 255, med(hair[1]) / 255, med(hair[2]) / 255, THREE.SRGBColorSpace);
  const texture = new THREE.CanvasTexture(tex);
  texture.colorSpace = THREE.SRGBColorSpace;
  texture.flipY = false;
  texture.anisotropy = 4;

  const group = new THREE.Group();
  // The front half: longitude -90..90 deg about the vertical axis, latitude -90..90.
  const NL = 220, NT = 220;
  const pos = [], uv = [], idx = [];
  for (let j = 0; j <= NT; j++) {
    const th = -Math.PI / 2 + (Math.PI * j) / NT;
    for (let i = 0; i <= NL; i++) {
      const ph = -Math.PI / 2 + (Math.PI * i) / NL;
      const x = a * Math.cos(th) * Math.sin(ph);
      const y = (th >= 0 ? bUp : bDown) * Math.sin(th);
      const u = U(x), v = V(y);
      const z = surfaceZ(u, v);
      pos.push(x, y, z);
      uv.push(u / W, v / H);
    }
  }
  for (let j = 0; j < NT; j++) for (let i = 0; i < NL; i++) {
    const p = j * (NL + 1) + i;
    idx.push(p, p + 1, p + NL + 2, p, p + NL + 2, p + NL + 1);
  }
  const front = new THREE.BufferGeometry();
  front.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  front.setAttribute('uv', new THREE.Float32BufferAttribute(uv, 2));
  front.setIndex(idx);
  const frontMesh = new THREE.Mesh(front, new THREE.MeshBasicMaterial({ map: texture, alphaTest: 0.5, side: THREE.DoubleSide }));
  frontMesh.name = 'turned-head-front';
  group.add(frontMesh);
  // The back: the egg's rear half, a little smaller, in the hair colour (seen from inside where the front's
  // texels are cut out).
  const back = new THREE.SphereGeometry(1, 96, 64, Math.PI, Math.PI); // the rear half (z <= 0)
  const bp = back.attributes.position;
  for (let i = 0; i < bp.count; i++) {
    const y = bp.getY(i);
    const z = bp.getZ(i);
    bp.setXYZ(i, bp.getX(i) * aSkull * 0.985, y * (y >= 0 ? bUp : bDown) * 0.985, z * (z >= 0 ? c : cBack) * 0.985);
  }
  back.computeBoundingSphere();
  const backMesh = new THREE.Mesh(back, new THREE.MeshBasicMaterial({ color: hairColor, side: THREE.DoubleSide }));
  backMesh.name = 'turned-head-back';
  group.add(backMesh);
  // The neck: a cylinder under the head (radius 0.55 a, centred 0.35 c behind the ear level's centre... at
  // the centre), its front half textured by the same projection.
  const neckR = 0.65 * aSkull, neckTop = -0.55 * bDown, neckBottom = -bDown - 60;
  const neck = new THREE.CylinderGeometry(neckR, neckR * 1.1, neckTop - neckBottom, 64, 8, true);
  neck.translate(0, (neckTop + neckBottom) / 2, -0.15 * cBack);
  const np = neck.attributes.position;
  const nuv = neck.attributes.uv;
  for (let i = 0; i < np.count; i++) nuv.setXY(i, U(np.getX(i)) / W, V(np.getY(i)) / H);
  const neckMesh = new THREE.Mesh(neck, new THREE.MeshBasicMaterial({ map: texture, alphaTest: 0.5, side: THREE.DoubleSide }));
  neckMesh.name = 'turned-head-neck';
  group.add(neckMesh);

  /** The surface point (head frame, mm) carrying photo pixel (u, v) as its texture coordinate (front half). */
  const surfacePoint = (u, v) => new THREE.Vector3(X(u), Y(v), surfaceZ(u, v));
  /** The photo pixel (texture coordinate) whose surface point a render shows at canvas pixel `px` (iterated). */
  const photoPixelAt = (render, px) => {
    let u = u0, v = v0;
    for (let k = 0; k < 30; k++) {
      const p = render.project(surfacePoint(u, v));
      const g = p.z / render.K.fx / s;
      u += (px.x - p.x) * g; v += (px.y - p.y) * g;
    }
    return { u, v };
  };
  return {
    photoPixelAt, img, url, landmarks: lm, mmPerPx: s, photoYaw, group, surfacePoint, hairColor,
    dims: { a, aSkull, bUp, bDown, c, cBack, irisPx, zoff, noseTipMm: faceZ[1], ovalStepMm: [Math.min(...oval.map((o) => o.dz)), Math.max(...oval.map((o) => o.dz))], sideDepthMm: [234, 454].map((i) => faceZ[i]), topV, faceTopV: lm[10].v, earLevelPx: { u0, v0 } },
  };
}

/** A camera intrinsics object (OpenCV, pixel centres at integers: the centred principal point is W/2 - 0.5). */
export function makeK(width, height, f) {
  return { fx: f, fy: f, cx: width / 2 - 0.5, cy: height / 2 - 0.5, width, height };
}

let renderer = null;
function rendererFor(w, h) {
  if (!renderer) {
    const canvas = new OffscreenCanvas(w, h);
    renderer = new THREE.WebGLRenderer({ canvas, antialias: false, preserveDrawingBuffer: true });
    renderer.outputColorSpace = THREE.SRGBColorSpace;
  }
  renderer.setSize(w, h, false);
  return renderer;
}

/**
 * Renders the head turned by `yaw` degrees (about its vertical axis through the ellipsoid's centre: positive
 * turns the subject's left ear towards the camera... see `nearSide`), its centre `distance` mm straight in
 * front of the camera (plus `offsetY` mm up), with intrinsics K. Returns { url (PNG blob URL), pose (the
 * head's rotation and translation in the OpenCV camera frame), project(p) (head-frame mm -> pixel),
 * toCamera(p) (OpenCV mm), visible(p) (ray test), nearSide ('left' | 'right', the subject's), yaw, distance }.
 */
export async function renderTurned(head, { yaw, K, distance = 500, offsetY = -15, background = 0x9aa3ab }) {
  const r = rendererFor(K.width, K.height);
  // One scene per head (three compiles its programs once).
  head.stage ??= (() => {
    const scene = new THREE.Scene();
    const holder = new THREE.Group();
    holder.add(head.group);
    scene.add(holder);
    return { scene, holder, camera: new THREE.PerspectiveCamera(50, 1, 1, 5000) };
  })();
  const { scene, holder, camera } = head.stage;
  scene.background = new THREE.Color(background);
  camera.fov = (2 * Math.atan(K.height / 2 / K.fy) * 180) / Math.PI;
  camera.aspect = (K.width * K.fy) / (K.height * K.fx);
  camera.updateProjectionMatrix();
  holder.position.set(0, offsetY, -distance);
  holder.rotation.set(0, (yaw * Math.PI) / 180, 0);
  holder.updateMatrixWorld(true);
  const matrixWorld = holder.matrixWorld.clone();
  r.render(scene, camera);
  const blob = await r.domElement.convertToBlob({ type: 'image/png' });
  const url = URL.createObjectURL(blob);
  const world = (p) => p.clone().applyMatrix4(matrixWorld);
  const toCamera = (p) => { const w = world(p); return { x: w.x, y: -w.y, z: -w.z }; };
  const project = (p) => { const q = toCamera(p); return { x: (K.fx * q.x) / q.z + K.cx, y: (K.fy * q.y) / q.z + K.cy, z: q.z }; };
  const raycaster = new THREE.Raycaster();
  const visible = (p) => visibility(p).visible;
  const visibility = (p) => {
    holder.position.set(0, offsetY, -distance);
    holder.rotation.set(0, (yaw * Math.PI) / 180, 0);
    holder.updateMatrixWorld(true);
    const w = world(p);
    const dist = w.length();
    raycaster.set(new THREE.Vector3(0, 0, 0), w.clone().normalize());
    raycaster.far = dist + 50;
    const hits = raycaster.intersectObjects([head.group], true);
    // the first hit at the point itself (within 6 mm: the mesh samples the surface) means nothing is in front of it
    return { visible: hits.length > 0 && hits[0].distance > dist - 6, dist, hit: hits[0] ? `${hits[0].object.name} at ${hits[0].distance.toFixed(1)} mm` : 'none' };
  };
  // The subject's left ear is at +x in the head frame (image right on the unmirrored frontal photo).
  const left = toCamera(new THREE.Vector3(head.dims.a, 0, 0)), right = toCamera(new THREE.Vector3(-head.dims.a, 0, 0));
  const nearSide = left.z < right.z ? 'left' : 'right';
  // OpenCV rotation of the head (head frame x right, y up, z forward) in the camera frame, row-major.
  const m = new THREE.Matrix4().extractRotation(matrixWorld).elements; // column-major three world
  // camera(OpenCV) = F * R3 * head, F = diag(1, -1, -1)
  const R = [m[0], m[4], m[8], -m[1], -m[5], -m[9], -m[2], -m[6], -m[10]];
  return { url, blob, K, yaw, distance, project, toCamera, visible, visibility, nearSide, R, t: toCamera(new THREE.Vector3()) };
}
