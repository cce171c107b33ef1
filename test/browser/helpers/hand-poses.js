// Seeded pose generators for the calibration end-to-end test (test/browser/calibration-e2e.test.js):
// hand (or hand-photo) poses in front of a camera of known K, spread across the view, at 25-50 cm, tilted
// by 20-45 degrees in directions that sweep the full circle, plus in-plane roll; and per-pose finger
// articulation for the rigged 3D hand (small random flex and spread around an open hand).
//
// Camera convention (three.js): camera at the origin looking down -Z, +Y up. A pose maps the object's
// canonical frame (centred, fingers +Y, palm normal +Z, i.e. facing the camera at zero tilt) into camera
// space. K is OpenCV-style: u = fx X / (-Z) + cx, v = cy - fy Y / (-Z) (pixel rows grow downwards).
import * as THREE from 'three';

/** mulberry32: a small seeded PRNG returning floats in [0, 1). */
export function mulberry32(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const DEG = Math.PI / 180;
const lerp = (a, b, t) => a + (b - a) * t;

/** OpenCV pinhole projection of a camera-space point (three.js axes) to pixels. */
export function projectK(K, p) {
  const z = -p.z;
  return { x: K.fx * (p.x / z) + K.cx, y: K.cy - K.fy * (p.y / z), depth: z };
}

/**
 * `n` poses, each { position: Vector3, quaternion: Quaternion, tiltDeg, tiltDirDeg, rollDeg, depth }.
 * extent: canonical-frame points (Vector3[]) that must all project inside the image with `marginPx`;
 * a pose that fails is drawn again (up to 500 tries).
 * Tilt directions are stratified over the circle (pose i gets direction 360 * (i + jitter) / n), so the hand
 * is seen pitched up, down, yawed left, right and in between; the tilt magnitude is uniform in tiltDeg.
 */
export function tiltedPoses({
  n,
  seed,
  K,
  extent,
  depthRange = [0.25, 0.5],
  tiltDeg = [20, 45],
  rollDeg = [-25, 25],
  marginPx = 24,
}) {
  const rand = mulberry32(seed);
  const poses = [];
  const tmp = new THREE.Vector3();
  for (let i = 0; i < n; i++) {
    let pose = null;
    for (let attempt = 0; attempt < 500 && !pose; attempt++) {
      const dir = (2 * Math.PI * (i + 0.8 * rand())) / n;
      const tilt = lerp(tiltDeg[0], tiltDeg[1], rand()) * DEG;
      const roll = lerp(rollDeg[0], rollDeg[1], rand()) * DEG;
      const depth = lerp(depthRange[0], depthRange[1], rand());
      // Centre of the object anywhere in the central 80 % of the image (the extent check then keeps it in).
      const u = lerp(0.1, 0.9, rand()) * K.width;
      const v = lerp(0.1, 0.9, rand()) * K.height;
      const position = new THREE.Vector3(((u - K.cx) * depth) / K.fx, (-(v - K.cy) * depth) / K.fy, -depth);
      const qRoll = new THREE.Quaternion().setFromAxisAngle(new THREE.Vector3(0, 0, 1), roll);
      // Tilt about an in-image-plane axis perpendicular to the tilt direction.
      const axis = new THREE.Vector3(-Math.sin(dir), Math.cos(dir), 0);
      const qTilt = new THREE.Quaternion().setFromAxisAngle(axis, tilt);
      const quaternion = qTilt.multiply(qRoll);
      let inside = true;
      for (const p of extent) {
        tmp.copy(p).applyQuaternion(quaternion).add(position);
        const px = projectK(K, tmp);
        if (!(px.depth > 0.05 && px.x >= marginPx && px.x <= K.width - marginPx && px.y >= marginPx && px.y <= K.height - marginPx)) {
          inside = false;
          break;
        }
      }
      if (inside) {
        pose = { position, quaternion, tiltDeg: tilt / DEG, tiltDirDeg: dir / DEG, rollDeg: roll / DEG, depth };
      }
    }
    if (!pose) throw new Error(`tiltedPoses: no pose ${i} fits the image (object too large for ${JSON.stringify(depthRange)} m?)`);
    poses.push(pose);
  }
  return poses;
}

/**
 * Per-pose articulation of an open hand for the rigged model, degrees: flex (curl towards the palm) at each
 * finger's MCP, PIP, DIP (thumb: CMC, MCP, IP) and abduction (spread) at the MCPs.
 * `spread` is a rotation about the palm normal, positive towards the pinky side (so the index takes a
 * negative base, ring and pinky positive ones: the fingers fan out). The model's rest pose is nearly
 * straight; this adds 0-10 deg of flex per joint and +/-4 deg of spread around a slight extra fan, the
 * small random flex of a real waved hand.
 */
export function openHandArticulation(rand) {
  const r = (lo, hi) => lerp(lo, hi, rand());
  const finger = (spreadBase) => ({ flex: [r(0, 10), r(0, 9), r(0, 7)], spread: spreadBase + r(-4, 4) });
  return {
    thumb: { flex: [r(-3, 5), r(0, 8), r(0, 8)], spread: r(-6, 3) },
    index: finger(-4),
    middle: finger(0),
    ring: finger(4),
    pinky: finger(8),
  };
}
