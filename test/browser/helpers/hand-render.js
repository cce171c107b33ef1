// Rendering helpers for the calibration end-to-end test (test/browser/calibration-e2e.test.js): a three.js
// camera whose projection is a known OpenCV K, a blurred room-like backdrop, soft lights, the rigged WebXR
// generic hand (../shared/media/hand3d) posed by forward kinematics, and a real hand photo as a textured
// plane. Everything renders through SwiftShader WebGL in headless Chromium and is read back as ImageData.
import * as THREE from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { handScaleFromCard } from '/src/calibration/hand-card-scale.ts';
import { HandTracker } from '/src/tracking/hand/hand-tracks.ts';

export const HAND_GLB = '/assets/media/hand3d/generic-hand_right.glb';

/**
 * A camera at the origin looking down -Z (+Y up) that projects exactly as OpenCV does with K:
 * u = fx X/(-Z) + cx, v = cy - fy Y/(-Z), with pixel centres at integers like the SDK and OpenCV (the pixel
 * with index (i, j) covers [i - 0.5, i + 0.5] x [j - 0.5, j + 0.5]; docs/viewer.md, "Pixel coordinates"),
 * so u lands on window coordinate u + 0.5.
 * P = [[2fx/W,0,1-2(cx+0.5)/W,0],[0,2fy/H,2(cy+0.5)/H-1,0],[0,0,-(f+n)/(f-n),-2fn/(f-n)],[0,0,-1,0]].
 */
export function cameraFromK(K, near = 0.01, far = 20) {
  const { fx, fy, width: W, height: H } = K;
  const cx = K.cx + 0.5;
  const cy = K.cy + 0.5;
  const cam = new THREE.PerspectiveCamera(50, W / H, near, far);
  const m = new THREE.Matrix4().set(
    (2 * fx) / W, 0, 1 - (2 * cx) / W, 0,
    0, (2 * fy) / H, (2 * cy) / H - 1, 0,
    0, 0, -(far + near) / (far - near), (-2 * far * near) / (far - near),
    0, 0, -1, 0,
  );
  cam.position.set(0, 0, 0);
  cam.quaternion.identity();
  cam.updateMatrixWorld(true);
  cam.projectionMatrix.copy(m);
  cam.projectionMatrixInverse.copy(m).invert();
  // Keep three from rebuilding the matrix from fov/aspect.
  cam.updateProjectionMatrix = () => {};
  return cam;
}

/** Pixel (continuous coordinates) of a camera-space point through three.js's own projection. */
export function projectThree(camera, K, p) {
  const v = new THREE.Vector3(p.x, p.y, p.z).project(camera);
  // Window coordinates minus 0.5: pixel centres at integers, as cameraFromK's K (since 062c780).
  return { x: ((v.x + 1) / 2) * K.width - 0.5, y: ((1 - v.y) / 2) * K.height - 0.5 };
}

/** A WebGLRenderer on its own canvas (SwiftShader here), W x H, pixel ratio 1, readable after render. */
export function createRenderer(width, height) {
  const canvas = document.createElement('canvas');
  canvas.width = width;
  canvas.height = height;
  const renderer = new THREE.WebGLRenderer({ canvas, antialias: true, preserveDrawingBuffer: true });
  renderer.setPixelRatio(1);
  renderer.setSize(width, height, false);
  renderer.outputColorSpace = THREE.SRGBColorSpace;
  renderer.toneMapping = THREE.NoToneMapping;
  const read = new OffscreenCanvas(width, height);
  const ctx = read.getContext('2d', { willReadFrequently: true });
  return {
    renderer,
    /** Renders and returns the frame as ImageData (rows top to bottom). */
    renderToImageData(scene, camera) {
      renderer.render(scene, camera);
      ctx.clearRect(0, 0, width, height);
      ctx.drawImage(renderer.domElement, 0, 0);
      return ctx.getImageData(0, 0, width, height);
    },
    dispose() {
      renderer.dispose();
      renderer.forceContextLoss();
    },
  };
}

/** A blurred room-like picture (wall gradient, window, door, shelf, lamp, sofa), as a canvas. */
export function roomBackdropCanvas(seed = 1, width = 1024, height = 640) {
  let s = seed >>> 0;
  const rand = () => ((s = (s * 1664525 + 1013904223) >>> 0) / 4294967296);
  const c = document.createElement('canvas');
  c.width = width;
  c.height = height;
  const g = c.getContext('2d');
  const wall = g.createLinearGradient(0, 0, width * 0.3, height);
  wall.addColorStop(0, '#c9bfae');
  wall.addColorStop(0.6, '#a89c88');
  wall.addColorStop(1, '#6f6556');
  g.fillStyle = wall;
  g.fillRect(0, 0, width, height);
  g.filter = 'blur(14px)';
  // floor
  g.fillStyle = '#5b4a3a';
  g.fillRect(0, height * 0.78, width, height * 0.22);
  // window with light
  const win = g.createLinearGradient(0, 0, 0, height * 0.5);
  win.addColorStop(0, '#eef3f8');
  win.addColorStop(1, '#b9c8d6');
  g.fillStyle = win;
  g.fillRect(width * (0.55 + 0.1 * rand()), height * 0.12, width * 0.25, height * 0.42);
  // door
  g.fillStyle = '#7a5b3f';
  g.fillRect(width * 0.08, height * 0.2, width * 0.14, height * 0.6);
  // shelf with books
  g.fillStyle = '#4a3b2d';
  g.fillRect(width * 0.3, height * 0.35, width * 0.2, height * 0.03);
  for (let i = 0; i < 9; i++) {
    g.fillStyle = `hsl(${Math.floor(360 * rand())}, 45%, ${30 + 30 * rand()}%)`;
    g.fillRect(width * (0.305 + 0.021 * i), height * (0.27 + 0.02 * rand()), width * 0.017, height * 0.08);
  }
  // sofa
  g.fillStyle = '#3f4f63';
  g.fillRect(width * 0.35, height * 0.6, width * 0.45, height * 0.2);
  // lamp glow
  const lamp = g.createRadialGradient(width * 0.88, height * 0.3, 5, width * 0.88, height * 0.3, width * 0.12);
  lamp.addColorStop(0, 'rgba(255,240,200,0.9)');
  lamp.addColorStop(1, 'rgba(255,240,200,0)');
  g.fillStyle = lamp;
  g.fillRect(0, 0, width, height);
  g.filter = 'none';
  return c;
}

/**
 * A scene with the room backdrop on a plane `distance` m behind the camera's view (covering it with a
 * 20 % margin), a hemisphere fill and two soft directional lights.
 */
export function createRoomScene(K, { distance = 3, seed = 1 } = {}) {
  const scene = new THREE.Scene();
  scene.background = new THREE.Color(0x807466);
  const tex = new THREE.CanvasTexture(roomBackdropCanvas(seed));
  tex.colorSpace = THREE.SRGBColorSpace;
  const w = ((K.width / K.fx) * distance * 1.3) + 0.5;
  const h = ((K.height / K.fy) * distance * 1.3) + 0.5;
  const back = new THREE.Mesh(new THREE.PlaneGeometry(Math.max(w, h * 1.6), Math.max(h, w / 1.6)), new THREE.MeshBasicMaterial({ map: tex }));
  back.position.set(0, 0, -distance);
  scene.add(back);
  scene.add(new THREE.HemisphereLight(0xfff3e6, 0x4a4038, 1.4));
  const key = new THREE.DirectionalLight(0xfff0e0, 1.6);
  key.position.set(-0.6, 0.8, 1);
  scene.add(key);
  const rim = new THREE.DirectionalLight(0xdde6ff, 0.5);
  rim.position.set(0.8, -0.2, 0.5);
  scene.add(rim);
  scene.add(new THREE.AmbientLight(0xffffff, 0.25));
  return scene;
}

const FINGERS = {
  thumb: ['thumb-metacarpal', 'thumb-phalanx-proximal', 'thumb-phalanx-distal', 'thumb-tip'],
  index: ['index-finger-metacarpal', 'index-finger-phalanx-proximal', 'index-finger-phalanx-intermediate', 'index-finger-phalanx-distal', 'index-finger-tip'],
  middle: ['middle-finger-metacarpal', 'middle-finger-phalanx-proximal', 'middle-finger-phalanx-intermediate', 'middle-finger-phalanx-distal', 'middle-finger-tip'],
  ring: ['ring-finger-metacarpal', 'ring-finger-phalanx-proximal', 'ring-finger-phalanx-intermediate', 'ring-finger-phalanx-distal', 'ring-finger-tip'],
  pinky: ['pinky-finger-metacarpal', 'pinky-finger-phalanx-proximal', 'pinky-finger-phalanx-intermediate', 'pinky-finger-phalanx-distal', 'pinky-finger-tip'],
};

/**
 * Loads the rigged WebXR generic right hand and returns
 * { object, setPose(pose), setArticulation(art), jointsCanonical(), canonicalExtent }.
 *
 * The GLB's 25 joints are flat children of `Armature`, each with its own armature-space rest transform, so
 * rotating one joint does not move the joints after it. setArticulation() therefore does the forward
 * kinematics itself: for each bend (flex about the axis bone x palm-normal, spread about the palm normal)
 * it rotates that joint's orientation and the positions and orientations of every joint further along the
 * chain about the joint's current position, then writes all 25 joints.
 *
 * `object` is a Group in the canonical frame: origin at the centroid of the rest joints, +Y from the wrist
 * to the middle MCP, +Z the palm normal (palm towards +Z), so a zero pose shows the palm to the camera.
 *
 * The GLB ends in a cut a few centimetres below the wrist; `forearm` (default true) continues it with a
 * 25 cm forearm, as a real waving hand has one leaving the frame (the landmarker's wrist point is defined
 * by where the forearm meets the hand). With `skin`, the forearm takes the photo's colour at its wrist.
 */
export async function loadRiggedHand(url = HAND_GLB, { color = 0xd8a082, skin = null, forearm = true } = {}) {
  const gltf = await new GLTFLoader().loadAsync(url);
  let mesh = null;
  gltf.scene.traverse((o) => {
    if (o.isSkinnedMesh) mesh = o;
  });
  if (!mesh) throw new Error(`loadRiggedHand: no skinned mesh in ${url}`);
  mesh.frustumCulled = false;
  mesh.material = new THREE.MeshStandardMaterial({ color, roughness: 0.62, metalness: 0 });
  const bones = new Map(mesh.skeleton.bones.map((b) => [b.name, b]));
  const rest = new Map([...bones].map(([name, b]) => [name, { p: b.position.clone(), q: b.quaternion.clone() }]));
  for (const [name, b] of bones) {
    if (b.parent?.name !== 'Armature') throw new Error(`loadRiggedHand: joint ${name} is not a child of Armature`);
  }
  const P = (name) => rest.get(name).p;

  // Canonical frame from the rest joints (armature space).
  const d = P('middle-finger-phalanx-proximal').clone().sub(P('wrist')).normalize();
  const tAcross = P('index-finger-phalanx-proximal').clone().sub(P('pinky-finger-phalanx-proximal')).normalize();
  // Right hand: palm normal = (towards the thumb side) x (towards the fingers).
  const n = new THREE.Vector3().crossVectors(tAcross, d).normalize();
  const x = new THREE.Vector3().crossVectors(d, n).normalize();
  const y = new THREE.Vector3().crossVectors(n, x).normalize();
  const basis = new THREE.Matrix4().makeBasis(x, y, n); // canonical -> armature
  const toCanonical = basis.clone().invert(); // armature -> canonical (rotation)
  const centroid = new THREE.Vector3();
  for (const r of rest.values()) centroid.add(r.p);
  centroid.multiplyScalar(1 / rest.size);

  const inner = new THREE.Group(); // armature -> canonical
  inner.quaternion.setFromRotationMatrix(toCanonical);
  inner.position.copy(centroid).applyMatrix4(toCanonical).negate();
  inner.add(gltf.scene);
  const object = new THREE.Group();
  object.add(inner);

  const palmNormalArm = n.clone();
  const state = new Map();
  const q = new THREE.Quaternion();
  const v = new THREE.Vector3();

  function rotateChain(chain, start, axis, angleDeg) {
    if (!angleDeg) return;
    q.setFromAxisAngle(axis, (angleDeg * Math.PI) / 180);
    const pivot = state.get(chain[start]).p.clone();
    for (let k = start; k < chain.length; k++) {
      const s = state.get(chain[k]);
      v.copy(s.p).sub(pivot).applyQuaternion(q).add(pivot);
      s.p.copy(v);
      s.q.premultiply(q);
    }
  }

  function setArticulation(art) {
    state.clear();
    for (const [name, r] of rest) state.set(name, { p: r.p.clone(), q: r.q.clone() });
    for (const [finger, chain] of Object.entries(FINGERS)) {
      const a = art?.[finger];
      if (!a) continue;
      // Bends: thumb at CMC (metacarpal), MCP, IP; fingers at MCP (proximal), PIP, DIP.
      const bendAt = finger === 'thumb' ? [0, 1, 2] : [1, 2, 3];
      // Spread first (about the palm normal at the MCP / thumb CMC), then flex from the base outwards.
      rotateChain(chain, bendAt[0], palmNormalArm, a.spread ?? 0);
      bendAt.forEach((j, i) => {
        const bone = state.get(chain[j + 1]).p.clone().sub(state.get(chain[j]).p).normalize();
        const axis = new THREE.Vector3().crossVectors(bone, palmNormalArm).normalize(); // + curls towards the palm
        rotateChain(chain, j, axis, a.flex?.[i] ?? 0);
      });
    }
    for (const [name, b] of bones) {
      const s = state.get(name);
      b.position.copy(s.p);
      b.quaternion.copy(s.q);
    }
    object.updateMatrixWorld(true);
  }

  function setPose(pose) {
    object.position.copy(pose.position);
    object.quaternion.copy(pose.quaternion);
    object.updateMatrixWorld(true);
  }

  /** Current joint positions in the canonical frame (Vector3 by joint name). */
  function jointsCanonical() {
    const out = new Map();
    const m = new THREE.Matrix4().compose(inner.position, inner.quaternion, new THREE.Vector3(1, 1, 1));
    for (const [name, s] of (state.size ? state : rest)) out.set(name, s.p.clone().applyMatrix4(m));
    return out;
  }

  setArticulation(null);
  if (skin) wearSkin(mesh, bones, skin);
  if (forearm) object.add(createForearm(mesh, skin ? meanColour(skin.image, skin.landmarks[0]) : color));
  // Extent for pose checks: the joints plus the finger tips pushed 1.5 cm outwards (skin around the bones).
  const joints = jointsCanonical();
  const canonicalExtent = [...joints.values()].map((p) => p.clone().multiplyScalar(1.12));
  return { object, mesh, bones, setPose, setArticulation, jointsCanonical, canonicalExtent };
}

/**
 * A forearm continuing the mesh's cut end down -Y: an open, slightly widening elliptic tube whose first
 * centimetre lies inside the hand mesh (no gap at the seam), sized from the mesh's vertices at the cut.
 * Called with the hand at rest and `object` at the origin (world coordinates = canonical frame).
 */
function createForearm(mesh, colour) {
  const pos = mesh.geometry.attributes.position;
  const v = new THREE.Vector3();
  const pts = [];
  for (let i = 0; i < pos.count; i++) pts.push(v.fromBufferAttribute(pos, i).applyMatrix4(mesh.matrixWorld).clone());
  const minY = Math.min(...pts.map((p) => p.y));
  const rim = pts.filter((p) => p.y < minY + 0.008);
  const range = (k) => [Math.min(...rim.map((p) => p[k])), Math.max(...rim.map((p) => p[k]))];
  const [x0, x1] = range('x');
  const [z0, z1] = range('z');
  const length = 0.25;
  const geometry = new THREE.CylinderGeometry(1, 1.2, length, 40, 10, true);
  geometry.scale((x1 - x0) / 2, 1, (z1 - z0) / 2);
  geometry.translate((x0 + x1) / 2, minY + 0.01 - length / 2, (z0 + z1) / 2);
  const material = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.62, metalness: 0, side: THREE.DoubleSide });
  const arm = new THREE.Mesh(geometry, material);
  arm.name = 'forearm';
  return arm;
}

/** Mean colour of `image` in a 24 px box around `at` ({x, y} px), as a THREE.Color (sRGB). */
function meanColour(image, at) {
  const c = document.createElement('canvas');
  c.width = 24;
  c.height = 24;
  const g = c.getContext('2d');
  g.drawImage(image, at.x - 12, at.y - 12, 24, 24, 0, 0, 24, 24);
  const d = g.getImageData(0, 0, 24, 24).data;
  const sum = [0, 0, 0];
  for (let i = 0; i < d.length; i += 4) for (let k = 0; k < 3; k++) sum[k] += d[i + k];
  const n = d.length / 4;
  return new THREE.Color().setRGB(sum[0] / n / 255, sum[1] / n / 255, sum[2] / n / 255, THREE.SRGBColorSpace);
}

/**
 * Dresses the rigged hand in a real hand photo: `skin` = { image, landmarks (21 MediaPipe points in the
 * photo, px), joints (the 21 joint names in MediaPipe's order) }. New UVs: a thin-plate spline, fitted from
 * the rest joints (palm plane, x y) to the photo's landmarks, maps every rest vertex into the photo, so the
 * palm's creases and skin lie where they belong and stay fixed to the surface as the hand moves (the back
 * of the hand shows the same picture). Lit like the plain material.
 */
function wearSkin(mesh, bones, { image, landmarks, joints }) {
  // Called with the hand at rest and `object` at the origin, so world coordinates are the canonical frame
  // (x, y in the palm plane, the photo's up along +y).
  const src = joints.map((name) => bones.get(name).getWorldPosition(new THREE.Vector3()));
  const tps = thinPlateSpline(src.map((p) => [p.x, p.y]), landmarks.map((p) => [p.x, p.y]));
  const pos = mesh.geometry.attributes.position;
  const uv = new Float32Array(pos.count * 2);
  const v = new THREE.Vector3();
  for (let i = 0; i < pos.count; i++) {
    v.fromBufferAttribute(pos, i).applyMatrix4(mesh.matrixWorld);
    const [px, py] = tps(v.x, v.y);
    uv[i * 2] = px / image.width;
    uv[i * 2 + 1] = 1 - py / image.height;
  }
  mesh.geometry.setAttribute('uv', new THREE.BufferAttribute(uv, 2));
  const tex = new THREE.Texture(image);
  tex.colorSpace = THREE.SRGBColorSpace;
  tex.anisotropy = 4;
  tex.needsUpdate = true;
  mesh.material = new THREE.MeshStandardMaterial({ map: tex, roughness: 0.62, metalness: 0 });
}

/** 2D thin-plate spline through control points a[i] -> b[i] (arrays of [x, y]); returns (x, y) -> [x', y']. */
function thinPlateSpline(a, b) {
  const n = a.length;
  const m = n + 3;
  const U = (r2) => (r2 > 0 ? r2 * Math.log(r2) * 0.5 : 0);
  const A = Array.from({ length: m }, () => new Array(m).fill(0));
  for (let i = 0; i < n; i++) {
    for (let j = 0; j < n; j++) A[i][j] = U((a[i][0] - a[j][0]) ** 2 + (a[i][1] - a[j][1]) ** 2);
    A[i][n] = A[n][i] = 1;
    A[i][n + 1] = A[n + 1][i] = a[i][0];
    A[i][n + 2] = A[n + 2][i] = a[i][1];
  }
  const solve = (rhs) => {
    const M = A.map((row, i) => [...row, rhs[i]]);
    for (let c = 0; c < m; c++) {
      let p = c;
      for (let r = c + 1; r < m; r++) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
      [M[c], M[p]] = [M[p], M[c]];
      for (let r = 0; r < m; r++) {
        if (r === c) continue;
        const f = M[r][c] / M[c][c];
        for (let k = c; k <= m; k++) M[r][k] -= f * M[c][k];
      }
    }
    return M.map((row, i) => row[m] / row[i]);
  };
  const wx = solve([...b.map((p) => p[0]), 0, 0, 0]);
  const wy = solve([...b.map((p) => p[1]), 0, 0, 0]);
  return (x, y) => {
    let u = wx[n] + wx[n + 1] * x + wx[n + 2] * y;
    let w = wy[n] + wy[n + 1] * x + wy[n + 2] * y;
    for (let i = 0; i < n; i++) {
      const k = U((x - a[i][0]) ** 2 + (y - a[i][1]) ** 2);
      u += wx[i] * k;
      w += wy[i] * k;
    }
    return [u, w];
  };
}

/**
 * A hand photo as a textured plane: crops `image` to `cropPx` ({x, y, w, h}) and makes a plane whose
 * scale is `metresPerPx` (so the hand in it has a real size), centred on the crop, facing +Z, the photo's
 * up along +Y. Returns { object, canonicalExtent (the four corners) }.
 */
export function createPhotoPlane(image, cropPx, metresPerPx) {
  const c = document.createElement('canvas');
  c.width = Math.round(cropPx.w);
  c.height = Math.round(cropPx.h);
  c.getContext('2d').drawImage(image, cropPx.x, cropPx.y, cropPx.w, cropPx.h, 0, 0, c.width, c.height);
  const tex = new THREE.CanvasTexture(c);
  tex.colorSpace = THREE.SRGBColorSpace;
  tex.anisotropy = 4;
  tex.minFilter = THREE.LinearMipmapLinearFilter;
  const w = c.width * metresPerPx;
  const h = c.height * metresPerPx;
  const plane = new THREE.Mesh(new THREE.PlaneGeometry(w, h), new THREE.MeshBasicMaterial({ map: tex, side: THREE.DoubleSide }));
  const object = new THREE.Group();
  object.add(plane);
  const canonicalExtent = [
    new THREE.Vector3(-w / 2, -h / 2, 0),
    new THREE.Vector3(w / 2, -h / 2, 0),
    new THREE.Vector3(w / 2, h / 2, 0),
    new THREE.Vector3(-w / 2, h / 2, 0),
  ];
  return {
    object,
    canonicalExtent,
    size: { w, h },
    setPose(pose) {
      object.position.copy(pose.position);
      object.quaternion.copy(pose.quaternion);
      object.updateMatrixWorld(true);
    },
  };
}

/** Scene metres (three.js, y up, z towards the viewer) to OpenCV camera millimetres (y down, z forward). */
export const toCv = (v) => ({ x: v.x * 1000, y: -v.y * 1000, z: -v.z * 1000 });

/**
 * The rendered finger's breadth across the view at a point of its phalanx, from the skinned mesh itself (the
 * truth for a finger measurement): the surface's section by the plane through `centre` (OpenCV mm)
 * perpendicular to the phalanx's unit `axis`, its extent along the direction across the finger and the line
 * of sight. The section is cut from the triangles with a vertex skinned mainly to `bone` (for example
 * 'ring-finger-phalanx-proximal'), as drawn (linear between vertices). Near the knuckle those triangles run on
 * into the interdigital webs; the finger's own section is the part within 1.25 times its half-breadth 5 mm
 * further along (where no web is cut) of the axis. Why not the vertices near the plane: this mesh's vertex
 * rings lie about 4 mm apart, and the widest within 3 mm of the plane is the web's flare (18.0-18.2 mm
 * where the section at the band is 16.7-16.9 mm on the ring finger). Returns { breadth, points, radiusMm }.
 */
export function fingerBreadthAt(hand, bone, centre, axis) {
  const surface = boneTriangles(hand, bone);
  const distal = sectionAcross(surface, { x: centre.x + 5 * axis.x, y: centre.y + 5 * axis.y, z: centre.z + 5 * axis.z }, axis, 15);
  const radiusMm = 1.25 * (distal.breadth / 2);
  const at = sectionAcross(surface, centre, axis, radiusMm);
  return { breadth: at.breadth, points: at.points, radiusMm };
}

/** The triangles of the skinned mesh with a vertex skinned mainly to `bone`, each as three OpenCV-mm points as drawn. */
function boneTriangles(hand, bone) {
  const mesh = hand.mesh;
  const bones = mesh.skeleton.bones;
  const g = mesh.geometry;
  const si = g.attributes.skinIndex, sw = g.attributes.skinWeight;
  const onBone = (i) => {
    let best = 0, bi = -1;
    for (let k = 0; k < 4; k++) if (sw.getComponent(i, k) > best) { best = sw.getComponent(i, k); bi = si.getComponent(i, k); }
    return bones[bi]?.name === bone;
  };
  const skinned = new Map();
  const v = new THREE.Vector3();
  const pos = (i) => {
    let q = skinned.get(i);
    if (!q) { mesh.getVertexPosition(i, v); q = toCv(v.applyMatrix4(mesh.matrixWorld)); skinned.set(i, q); }
    return q;
  };
  const index = g.index;
  const count = (index ? index.count : g.attributes.position.count) / 3;
  const triangles = [];
  for (let t = 0; t < count; t++) {
    const ids = [0, 1, 2].map((k) => (index ? index.getX(3 * t + k) : 3 * t + k));
    if (ids.some(onBone)) triangles.push(ids.map(pos));
  }
  return triangles;
}

/** The extent across the view of the triangles' section by the plane (centre, axis), within `radiusMm` of the centre. */
function sectionAcross(triangles, centre, axis, radiusMm) {
  const dot = (a, b) => a.x * b.x + a.y * b.y + a.z * b.z;
  const len = Math.hypot(centre.x, centre.y, centre.z);
  const view = { x: centre.x / len, y: centre.y / len, z: centre.z / len };
  const c = { x: axis.y * view.z - axis.z * view.y, y: axis.z * view.x - axis.x * view.z, z: axis.x * view.y - axis.y * view.x };
  const cl = Math.hypot(c.x, c.y, c.z);
  const across = { x: c.x / cl, y: c.y / cl, z: c.z / cl };
  let lo = Infinity, hi = -Infinity, points = 0;
  for (const ps of triangles) {
    const s = ps.map((q) => dot({ x: q.x - centre.x, y: q.y - centre.y, z: q.z - centre.z }, axis));
    for (let a = 0; a < 3; a++) {
      const b = (a + 1) % 3;
      if ((s[a] > 0) === (s[b] > 0)) continue;
      const f = s[a] / (s[a] - s[b]);
      const d = { x: ps[a].x + f * (ps[b].x - ps[a].x) - centre.x, y: ps[a].y + f * (ps[b].y - ps[a].y) - centre.y, z: ps[a].z + f * (ps[b].z - ps[a].z) - centre.z };
      if (Math.hypot(d.x, d.y, d.z) > radiusMm) continue;
      const w = dot(d, across);
      lo = Math.min(lo, w); hi = Math.max(hi, w); points++;
    }
  }
  return { breadth: hi - lo, points };
}

/**
 * The hand's scale factor that an ID-1 card held flat beside the fingers gives (the card flow's
 * `handScaleFromCard`), with the card's pose known exactly: a plane through the rig's four MCP joints,
 * parallel to the rendered palm. The card flow's rule: the factor that puts the tracked knuckles (as placed
 * by a first tracking under `factorInForce`) on the card's plane along their rays. This is the scale a
 * shopper's card gives; the rig's palm lengths over MediaPipe's world palm are not (MediaPipe's landmarks do
 * not sit on the rig's joints, so that ratio sets the depth off by up to 10 %). `trackedHand`: a HandState
 * tracked with `factorInForce`; `truthCv`: the rig's 21 joints in MediaPipe's order (OpenCV mm).
 */
export function cardPlaneFactor(hand, trackedHand, truthCv, K, factorInForce = 1) {
  const w = hand.object.matrixWorld;
  const o = toCv(new THREE.Vector3(0, 0, 0).applyMatrix4(w)), z = toCv(new THREE.Vector3(0, 0, 1).applyMatrix4(w));
  const nl = Math.hypot(z.x - o.x, z.y - o.y, z.z - o.z);
  const normal = { x: (z.x - o.x) / nl, y: (z.y - o.y) / nl, z: (z.z - o.z) / nl };
  const kn = [5, 9, 13, 17].map((i) => truthCv[i]);
  const center = { x: kn.reduce((s, p) => s + p.x, 0) / 4, y: kn.reduce((s, p) => s + p.y, 0) / 4, z: kn.reduce((s, p) => s + p.z, 0) / 4 };
  return handScaleFromCard({ center, normal, sigma: { mmPerPixelRel: 0.005 } }, { joints: trackedHand.joints, landmarks: trackedHand.landmarks, factorInForce }, K).factor;
}

/**
 * The SDK's hand tracker on one detection, as the card flow runs it: tracked under the average-hand prior,
 * then the card's factor (`cardPlaneFactor`), then tracked again under it (12 frames each, so the
 * smoothing has settled). `raw`: the tracker's RawHand list for the detection. Returns { hand, prior,
 * factor }; `hand` is null when no pose was found.
 */
export function trackUnderCard(hand, raw, truthCv, K) {
  const track = (scale) => {
    const tracker = new HandTracker();
    let out = [];
    for (let k = 0; k < 12; k++) out = tracker.update(raw, K, k * 33, scale);
    return out[0] ?? null;
  };
  const prior = track({ source: 'prior', factor: 1, expectedError: 0.07 });
  if (!prior?.joints) return { hand: null, prior, factor: NaN };
  const factor = cardPlaneFactor(hand, prior, truthCv, K);
  return { hand: track({ source: 'card', factor, expectedError: 0.015 }), prior, factor };
}

/**
 * Where a ring sits on the rendered hand's finger, by the definition the real photos' hand labels use
 * (test/fixtures/ring-labels.json): on the proximal phalanx just distal of the interdigital webs, the band's
 * proximal edge at the more distal of the finger's two webs (a ring slides down the finger until a web
 * stops it). The webs come from the rendered silhouette (the hand alone, drawn white on black): walking the
 * rig's MCP-PIP line in the image from the PIP towards the MCP, each side's half-width of the silhouette
 * across the line jumps where the skin between this finger and its neighbour begins. Returns the band's
 * centre on the rig's MCP-PIP axis (OpenCV mm), `bandWidthMm` / 2 distal of that web, its parameter along
 * the axis (0 MCP, 1 PIP) and each side's web parameter; null where a web is not found (a neighbour in front).
 * `truthCv`: the rig's 21 joints in MediaPipe's order; `mcp`, `pip`: their indices.
 */
export function ringPositionBelowWebs(renderer, hand, camera, K, truthCv, mcp = 13, pip = 14, bandWidthMm = 3) {
  const parent = hand.object.parent;
  const maskScene = new THREE.Scene();
  maskScene.background = new THREE.Color(0x000000);
  maskScene.overrideMaterial = new THREE.MeshBasicMaterial({ color: 0xffffff });
  maskScene.add(hand.object);
  maskScene.updateMatrixWorld(true);
  const img = renderer.renderToImageData(maskScene, camera);
  parent?.add(hand.object);
  parent?.updateMatrixWorld(true);
  const W = K.width, H = K.height;
  const inside = (x, y) => {
    const i = Math.round(x), j = Math.round(y);
    return i >= 0 && j >= 0 && i < W && j < H && img.data[(j * W + i) * 4] > 127;
  };
  const proj = (q) => ({ x: (K.fx * q.x) / q.z + K.cx, y: (K.fy * q.y) / q.z + K.cy });
  const a = proj(truthCv[mcp]), b = proj(truthCv[pip]);
  const L = Math.hypot(b.x - a.x, b.y - a.y);
  const u = { x: (b.x - a.x) / L, y: (b.y - a.y) / L }, n = { x: -u.y, y: u.x };
  const halfWidth = (t, sign) => {
    const c = { x: a.x + t * (b.x - a.x), y: a.y + t * (b.y - a.y) };
    if (!inside(c.x, c.y)) return null;
    for (let s = 0.5; s < L; s += 0.5) if (!inside(c.x + sign * s * n.x, c.y + sign * s * n.y) && !inside(c.x + sign * (s + 1) * n.x, c.y + sign * (s + 1) * n.y)) return s;
    return L;
  };
  const webs = [-1, 1].map((sign) => {
    const ref = [];
    for (let t = 0.6; t <= 0.9; t += 0.02) { const h = halfWidth(t, sign); if (h !== null) ref.push(h); }
    ref.sort((x, y) => x - y);
    const r = ref[ref.length >> 1];
    if (!r) return null;
    for (let t = 0.9; t >= 0; t -= 0.0025) {
      const h = halfWidth(t, sign);
      if (h !== null && h > 2 * r) return t;
    }
    return null;
  });
  if (webs.some((w) => w === null)) return null;
  const tImage = Math.max(...webs);
  // The image parameter back on the 3D axis (perspective makes them differ slightly): bisection.
  const at3 = (t) => ({ x: truthCv[mcp].x + t * (truthCv[pip].x - truthCv[mcp].x), y: truthCv[mcp].y + t * (truthCv[pip].y - truthCv[mcp].y), z: truthCv[mcp].z + t * (truthCv[pip].z - truthCv[mcp].z) });
  const imageT = (t) => { const p = proj(at3(t)); return ((p.x - a.x) * u.x + (p.y - a.y) * u.y) / L; };
  let lo = 0, hi = 1;
  for (let k = 0; k < 40; k++) { const m = (lo + hi) / 2; if (imageT(m) < tImage) lo = m; else hi = m; }
  const len3 = Math.hypot(truthCv[pip].x - truthCv[mcp].x, truthCv[pip].y - truthCv[mcp].y, truthCv[pip].z - truthCv[mcp].z);
  const t = lo + bandWidthMm / 2 / len3;
  return { centre: at3(t), t, webs, mask: img };
}
