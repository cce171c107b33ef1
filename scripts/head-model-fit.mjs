// Offline alignment of the generic head model (jeeliz_head_occluder.obj: a bald head with ears and neck,
// Apache-2.0, jeeliz/jeelizFaceFilter@171048f0 demos/threejs/glassesVTO/dev/face.obj) to MediaPipe's
// canonical face (canonical_face_model.obj, cm; the SDK's canonical-face frame is the same in mm: x to
// the subject's left, y up, z out of the face), and the head anchors measured on the aligned head.
// Writes src/render/head-model-data.ts (small data, not the mesh) and, with --png <dir>, renders of the
// aligned head with the canonical face and the anchors as dots (front, side, top, back) to look at.
//
//   node scripts/head-model-fit.mjs [--head assets/models/jeeliz_head_occluder.obj]
//        [--face assets/media/face_geometry/canonical_face_model.obj] [--png /tmp/shots]
//
// Alignment: a similarity transform (scale, rotation, translation) from head-model units to canonical mm,
// by trimmed ICP of the 468 canonical face vertices to the closest points of the head's triangles (every
// canonical vertex lies on the face, and the head covers the whole face, so this direction needs no
// face-region cut of the head), started from the nose tips; closed-form (Horn's quaternion) similarity
// at each step. Residuals are printed: RMS over the kept points and at named landmarks.
import { readFileSync, writeFileSync, mkdirSync } from 'node:fs';
import { deflateSync } from 'node:zlib';
import { join } from 'node:path';

const args = process.argv.slice(2);
const opt = (name, def) => { const i = args.indexOf(name); return i >= 0 ? args[i + 1] : def; };
const HEAD = opt('--head', existsOr(['assets/models/jeeliz_head_occluder.obj', 'assets/media/occluder/jeeliz_head_occluder.obj', '../shared/media/occluder/jeeliz_head_occluder.obj']));
const FACE_OBJ = opt('--face', existsOr(['assets/media/face_geometry/canonical_face_model.obj', '../shared/media/face_geometry/canonical_face_model.obj']));
const PNG = opt('--png', null);
const OUT = opt('--out', 'src/render/head-model-data.ts');

function existsOr(paths) {
  for (const p of paths) { try { readFileSync(p, { flag: 'r' }); return p; } catch { /* next */ } }
  return paths[0];
}

function parseObj(text) {
  const v = [], t = [];
  for (const line of text.split('\n')) {
    if (line.startsWith('v ')) v.push(line.trim().split(/\s+/).slice(1, 4).map(Number));
    else if (line.startsWith('f ')) {
      const ids = line.trim().split(/\s+/).slice(1).map((s) => Number(s.split('/')[0]) - 1);
      for (let k = 1; k + 1 < ids.length; k++) t.push([ids[0], ids[k], ids[k + 1]]);
    }
  }
  return { v, t };
}

// ---- small linear algebra ----
const sub = (a, b) => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a, b) => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const mul = (a, s) => [a[0] * s, a[1] * s, a[2] * s];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a, b) => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a) => Math.hypot(a[0], a[1], a[2]);
const unit = (a) => mul(a, 1 / norm(a));
const matVec = (R, p) => [dot(R[0], p), dot(R[1], p), dot(R[2], p)];
const matMul = (A, B) => A.map((r) => [0, 1, 2].map((j) => r[0] * B[0][j] + r[1] * B[1][j] + r[2] * B[2][j]));

/** Largest eigenvector of a symmetric 4x4 matrix (Jacobi). */
function eigSym4Max(M) {
  const a = M.map((r) => r.slice());
  const V = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
  for (let sweep = 0; sweep < 60; sweep++) {
    let off = 0;
    for (let p = 0; p < 4; p++) for (let q = p + 1; q < 4; q++) off += a[p][q] ** 2;
    if (off < 1e-22) break;
    for (let p = 0; p < 4; p++) for (let q = p + 1; q < 4; q++) {
      if (Math.abs(a[p][q]) < 1e-30) continue;
      const theta = (a[q][q] - a[p][p]) / (2 * a[p][q]);
      const tt = Math.sign(theta || 1) / (Math.abs(theta) + Math.sqrt(theta * theta + 1));
      const c = 1 / Math.sqrt(tt * tt + 1), s = tt * c;
      for (let k = 0; k < 4; k++) {
        const akp = a[k][p], akq = a[k][q];
        a[k][p] = c * akp - s * akq; a[k][q] = s * akp + c * akq;
      }
      for (let k = 0; k < 4; k++) {
        const apk = a[p][k], aqk = a[q][k];
        a[p][k] = c * apk - s * aqk; a[q][k] = s * apk + c * aqk;
      }
      for (let k = 0; k < 4; k++) {
        const vkp = V[k][p], vkq = V[k][q];
        V[k][p] = c * vkp - s * vkq; V[k][q] = s * vkp + c * vkq;
      }
    }
  }
  let best = 0;
  for (let i = 1; i < 4; i++) if (a[i][i] > a[best][best]) best = i;
  return [V[0][best], V[1][best], V[2][best], V[3][best]];
}

/** Similarity (s, R, t) minimising sum |s R src + t - dst|^2 (Horn 1987, quaternion). */
function similarity(src, dst) {
  const n = src.length;
  let cs = [0, 0, 0], cd = [0, 0, 0];
  for (let i = 0; i < n; i++) { cs = add(cs, src[i]); cd = add(cd, dst[i]); }
  cs = mul(cs, 1 / n); cd = mul(cd, 1 / n);
  const S = [[0, 0, 0], [0, 0, 0], [0, 0, 0]];
  let ss = 0, sd = 0;
  for (let i = 0; i < n; i++) {
    const a = sub(src[i], cs), b = sub(dst[i], cd);
    ss += dot(a, a); sd += dot(b, b);
    for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) S[r][c] += a[r] * b[c];
  }
  const [[Sxx, Sxy, Sxz], [Syx, Syy, Syz], [Szx, Szy, Szz]] = S;
  const N = [
    [Sxx + Syy + Szz, Syz - Szy, Szx - Sxz, Sxy - Syx],
    [Syz - Szy, Sxx - Syy - Szz, Sxy + Syx, Szx + Sxz],
    [Szx - Sxz, Sxy + Syx, -Sxx + Syy - Szz, Syz + Szy],
    [Sxy - Syx, Szx + Sxz, Syz + Szy, -Sxx - Syy + Szz],
  ];
  const [w, x, y, z] = eigSym4Max(N);
  const R = [
    [w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y)],
    [2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x)],
    [2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z],
  ];
  let num = 0;
  for (let i = 0; i < n; i++) num += dot(sub(dst[i], cd), matVec(R, sub(src[i], cs)));
  const s = num / ss;
  const t = sub(cd, mul(matVec(R, cs), s));
  return { s, R, t };
}

/** Closest point on triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5). */
function closestOnTriangle(p, a, b, c) {
  const ab = sub(b, a), ac = sub(c, a), ap = sub(p, a);
  const d1 = dot(ab, ap), d2 = dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const bp = sub(p, b), d3 = dot(ab, bp), d4 = dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return add(a, mul(ab, d1 / (d1 - d3)));
  const cp = sub(p, c), d5 = dot(ab, cp), d6 = dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return add(a, mul(ac, d2 / (d2 - d6)));
  const va = d3 * d6 - d5 * d4;
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return add(b, mul(sub(c, b), (d4 - d3) / ((d4 - d3) + (d5 - d6))));
  const denom = 1 / (va + vb + vc);
  return add(a, add(mul(ab, vb * denom), mul(ac, vc * denom)));
}

function closestOnMesh(p, V, T, cand) {
  let best = null, bd = Infinity;
  for (const k of cand) {
    const [i, j, l] = T[k];
    // cheap reject by the triangle's first vertex distance
    const q = closestOnTriangle(p, V[i], V[j], V[l]);
    const d = (q[0] - p[0]) ** 2 + (q[1] - p[1]) ** 2 + (q[2] - p[2]) ** 2;
    if (d < bd) { bd = d; best = q; }
  }
  return { q: best, d: Math.sqrt(bd) };
}

// ---- load ----
const head = parseObj(readFileSync(HEAD, 'utf8'));
const face = parseObj(readFileSync(FACE_OBJ, 'utf8'));
const C = face.v.map((p) => mul(p, 10)); // canonical mm (the SDK stores the same vertices to 0.1 mm)
if (C.length !== 468) throw new Error(`expected 468 canonical vertices, got ${C.length}`);
console.log(`head: ${head.v.length} vertices, ${head.t.length} triangles; canonical face: ${C.length} vertices`);

const LM = { noseTip: 1, noseBridge: 168, chin: 152, foreheadTop: 10, midForehead: 151, rightEyeOuter: 33, leftEyeOuter: 263, rightEyeInner: 133, leftEyeInner: 362, mouthRight: 61, mouthLeft: 291, rightCheek: 234, leftCheek: 454, rightJaw: 172, leftJaw: 397 };

// Start: the head's nose tip (its frontmost vertex above the middle of its height: below, the chin
// stands out nearly as far) on the canonical nose tip (landmark 1), head units taken as mm; ICP from
// three start scales, the lowest RMS kept.
const hv = head.v;
const midY = (Math.min(...hv.map((p) => p[1])) + Math.max(...hv.map((p) => p[1]))) / 2;
let noseIdx = -1;
for (let i = 0; i < hv.length; i++) if (hv[i][1] > midY && (noseIdx < 0 || hv[i][2] > hv[noseIdx][2])) noseIdx = i;
const apply = (X, p) => add(mul(matVec(X.R, p), X.s), X.t);
const compose = (A, B) => ({ s: A.s * B.s, R: matMul(A.R, B.R), t: add(mul(matVec(A.R, B.t), A.s), A.t) }); // A after B

// Only triangles on the front half can be the closest points of face vertices: prefilter in head units.
const frontTris = head.t.map((_, k) => k).filter((k) => head.t[k].some((i) => hv[i][2] > hv[noseIdx][2] - 140));

const KEEP = 0.9; // trimmed ICP: the worst 10 % (lip line, eye slits, the mesh border) do not pull
function icp(s0) {
  let X = { s: s0, R: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], t: sub(C[LM.noseTip], mul(hv[noseIdx], s0)) };
  let err = Infinity;
  for (let it = 0; it < 40; it++) {
    const Vt = hv.map((p) => apply(X, p));
    const pairs = C.map((c, i) => ({ i, ...closestOnMesh(c, Vt, head.t, frontTris) }));
    const kept = pairs.slice().sort((a, b) => a.d - b.d).slice(0, Math.floor(KEEP * pairs.length));
    const e = Math.sqrt(kept.reduce((s, p) => s + p.d * p.d, 0) / kept.length);
    // Points on the head (current placement) go to their canonical partners: delta similarity.
    X = compose(similarity(kept.map((p) => p.q), kept.map((p) => C[p.i])), X);
    if (Math.abs(err - e) < 1e-4) { err = e; break; }
    err = e;
  }
  console.log(`  ICP from scale ${s0}: scale ${X.s.toFixed(4)}, RMS ${err.toFixed(2)} mm`);
  return { X, err };
}
let best = null;
for (const s0 of [0.8, 0.9, 1.0]) { const r = icp(s0); if (!best || r.err < best.err) best = r; }
const T = best.X;
const rms = best.err;
const V = hv.map((p) => apply(T, p));
const final = C.map((c, i) => ({ i, ...closestOnMesh(c, V, head.t, frontTris) }));
const dists = final.map((p) => p.d).sort((a, b) => a - b);
const pct = (q) => dists[Math.floor(q * (dists.length - 1))];
console.log(`ICP: scale ${T.s.toFixed(4)} canonical mm per head unit, RMS ${rms.toFixed(2)} mm over the best ${KEEP * 100} %, median ${pct(0.5).toFixed(2)}, p90 ${pct(0.9).toFixed(2)}, max ${pct(1).toFixed(2)} mm`);
const residualAt = {};
for (const [name, id] of Object.entries(LM)) residualAt[name] = +final[id].d.toFixed(1);
console.log('residual at landmarks (mm):', JSON.stringify(residualAt));
const rotDeg = (Math.acos(Math.min(1, (T.R[0][0] + T.R[1][1] + T.R[2][2] - 1) / 2)) * 180) / Math.PI;
console.log(`rotation ${rotDeg.toFixed(2)} deg, translation ${T.t.map((x) => x.toFixed(1)).join(' ')} mm`);

// ---- anchors on the aligned head (canonical mm) ----
// Ears: an ear vertex stands free of the skull: looking along x from outside, another vertex of the same
// side lies behind it (within 4 mm in y and z) at least 6 mm further in. Skull and cheek vertices have
// nothing behind them on their own side (the ray meets the other half of the head). Searched in the ear
// region: the side of the head (|x| > 50 mm), between the chin and 70 mm up, behind the face contour
// (z from -110 to -10 mm; landmarks 234/454 lie at z = -24). The ear's top and lobe are its highest and
// lowest such vertices.
function earAnchors(sign) {
  const side = V.filter((p) => sign * p[0] > 20);
  const cand = V.filter((p) => sign * p[0] > 50 && p[1] > C[LM.chin][1] && p[1] < 70 && p[2] > -110 && p[2] < -10);
  const ear = cand.filter((p) => side.some((q) => Math.abs(q[1] - p[1]) < 4 && Math.abs(q[2] - p[2]) < 4 && sign * q[0] < sign * p[0] - 6));
  let top = ear[0], lobe = ear[0];
  for (const p of ear) { if (p[1] > top[1]) top = p; if (p[1] < lobe[1]) lobe = p; }
  return { top, lobe, count: ear.length, ear };
}
const earL = earAnchors(1); // x to the subject's left
const earR = earAnchors(-1);
console.log(`ears: ${earL.count} / ${earR.count} vertices beyond the skull line`);

let crown = V[0];
for (const p of V) if (p[1] > crown[1]) crown = p;

// Hat line: where a sweatband sits. The plane through the points 13 mm above both ear tops and the front
// of the head on the midline at the height of the canonical forehead top (landmark 10) minus 15 mm (below
// the hairline, above the brow ridge), which tilts it front-up like a worn hat (lower at the back).
const sideL = add(earL.top, [0, 13, 0]);
const sideR = add(earR.top, [0, 13, 0]);
const frontY = C[LM.foreheadTop][1] - 15;
// midline front surface point at frontY: the largest z of vertices near x = 0, y = frontY
let frontPt = null;
for (const p of V) if (Math.abs(p[0]) < 4 && Math.abs(p[1] - frontY) < 4 && (!frontPt || p[2] > frontPt[2])) frontPt = p;
frontPt = [0, frontY, frontPt[2]];
// plane through sideL, sideR, frontPt
let normal = unit(cross(sub(sideR, frontPt), sub(sideL, frontPt)));
if (normal[1] < 0) normal = mul(normal, -1);
const planePt = mul(add(add(sideL, sideR), frontPt), 1 / 3);
// Intersection of the head mesh with the plane: a polyline of triangle-edge crossings, then its outer
// loop (the convex hull in the plane: a tape or a sweatband bridges hollows).
// In-plane axes: ePlaneZ is +z (the front) projected on the plane, ePlaneX completes (x, normal, z).
const ePlaneZ = unit(sub([0, 0, 1], mul(normal, normal[2])));
const ePlaneX = unit(cross(normal, ePlaneZ)); // completes a right-handed (x, normal, z) frame
const cuts = [];
for (const [i, j, l] of head.t) {
  const tri = [V[i], V[j], V[l]];
  const sd = tri.map((p) => dot(sub(p, planePt), normal));
  for (let a = 0; a < 3; a++) {
    const b = (a + 1) % 3;
    if ((sd[a] > 0) !== (sd[b] > 0)) {
      const f = sd[a] / (sd[a] - sd[b]);
      cuts.push(add(tri[a], mul(sub(tri[b], tri[a]), f)));
    }
  }
}
const cuts2 = cuts.map((p) => { const d = sub(p, planePt); return [dot(d, ePlaneX), dot(d, ePlaneZ)]; });
function hull(pts) {
  const P = pts.slice().sort((a, b) => a[0] - b[0] || a[1] - b[1]);
  const cr = (o, a, b) => (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0]);
  const lo = [], up = [];
  for (const p of P) { while (lo.length >= 2 && cr(lo[lo.length - 2], lo[lo.length - 1], p) <= 0) lo.pop(); lo.push(p); }
  for (const p of P.reverse()) { while (up.length >= 2 && cr(up[up.length - 2], up[up.length - 1], p) <= 0) up.pop(); up.push(p); }
  return lo.slice(0, -1).concat(up.slice(0, -1));
}
const loop2 = hull(cuts2);
let perimeter = 0;
for (let k = 0; k < loop2.length; k++) { const a = loop2[k], b = loop2[(k + 1) % loop2.length]; perimeter += Math.hypot(a[0] - b[0], a[1] - b[1]); }
// Ellipse with the loop's extents: breadth along ePlaneX, length along ePlaneZ, centre at the middle.
const xs = loop2.map((p) => p[0]), zs = loop2.map((p) => p[1]);
const minX = Math.min(...xs), maxX = Math.max(...xs), minZ = Math.min(...zs), maxZ = Math.max(...zs);
const breadth = maxX - minX, length = maxZ - minZ;
const centre = add(planePt, add(mul(ePlaneX, (minX + maxX) / 2), mul(ePlaneZ, (minZ + maxZ) / 2)));
const a = breadth / 2, b = length / 2, hh = ((a - b) / (a + b)) ** 2;
const ellipsePerimeter = Math.PI * (a + b) * (1 + (3 * hh) / (10 + Math.sqrt(4 - 3 * hh)));
console.log(`hat line: breadth ${breadth.toFixed(1)} mm, length ${length.toFixed(1)} mm, hull perimeter ${perimeter.toFixed(1)} mm, ellipse perimeter ${ellipsePerimeter.toFixed(1)} mm, tilt ${(Math.acos(normal[1]) * 180 / Math.PI).toFixed(1)} deg`);
// 24 loop points resampled on the hull by angle around the centre (for plugins that want a polyline).
const c2 = [(minX + maxX) / 2, (minZ + maxZ) / 2];
const loopPts = [];
for (let k = 0; k < 24; k++) {
  const ang = (2 * Math.PI * k) / 24;
  const dir = [Math.cos(ang), Math.sin(ang)];
  // ray from c2 along dir against hull edges
  let best = null;
  for (let m = 0; m < loop2.length; m++) {
    const p = loop2[m], q = loop2[(m + 1) % loop2.length];
    const ex = q[0] - p[0], ez = q[1] - p[1];
    const den = dir[0] * ez - dir[1] * ex;
    if (Math.abs(den) < 1e-12) continue;
    const tt = ((p[0] - c2[0]) * ez - (p[1] - c2[1]) * ex) / den;
    const u = ((p[0] - c2[0]) * dir[1] - (p[1] - c2[1]) * dir[0]) / den;
    if (tt > 0 && u >= 0 && u <= 1 && (best === null || tt < best)) best = tt;
  }
  const p2 = [c2[0] + dir[0] * best, c2[1] + dir[1] * best];
  loopPts.push(add(planePt, add(mul(ePlaneX, p2[0]), mul(ePlaneZ, p2[1]))));
}

// The forehead anchor: the hat line's front point on the midline (where a brim's front meets the head).
const forehead = [0, frontY, frontPt[2]];
const noseBridge = C[LM.noseBridge];
const r1 = (p) => p.map((x) => +x.toFixed(1));
const anchors = {
  noseBridge: r1(noseBridge),
  forehead: r1(forehead),
  crown: r1(crown),
  earTopLeft: r1(earL.top), earTopRight: r1(earR.top),
  earLobeLeft: r1(earL.lobe), earLobeRight: r1(earR.lobe),
};
console.log('anchors (canonical mm):', JSON.stringify(anchors));

// Head bounds in canonical mm (for the fallback and for tests).
const bounds = { min: [0, 1, 2].map((k) => Math.min(...V.map((p) => p[k]))), max: [0, 1, 2].map((k) => Math.max(...V.map((p) => p[k]))) };

const f6 = (x) => +x.toFixed(6);
const data = `// Generated by scripts/head-model-fit.mjs from jeeliz_head_occluder.obj (jeeliz/jeelizFaceFilter@171048f0
// demos/threejs/glassesVTO/dev/face.obj, Apache-2.0) and MediaPipe's canonical_face_model.obj. Do not edit:
// rerun the script. Canonical-face millimetres: x to the subject's left, y up, z out of the face (the
// frame of FaceState.pose; multiply by FaceState.modelScale for this shopper).
import type { Vec3 } from '../math/types.js';

/**
 * Head-model units to canonical mm: p_canonical = scale * R * p_head + t (R row-major). Found by trimmed
 * ICP (best ${KEEP * 100} % of the 468 canonical vertices to their closest points on the head's triangles),
 * RMS ${rms.toFixed(2)} mm, median ${pct(0.5).toFixed(2)} mm, p90 ${pct(0.9).toFixed(2)} mm; rotation ${rotDeg.toFixed(2)} deg.
 */
export const HEAD_MODEL_TRANSFORM = {
  scale: ${f6(T.s)},
  rotation: ${JSON.stringify(T.R.map((r) => r.map(f6)))},
  translation: ${JSON.stringify(T.t.map(f6))},
} as const;

/** ICP residuals (mm) at named canonical landmarks after the fit. */
export const HEAD_MODEL_FIT_RESIDUALS = ${JSON.stringify(residualAt)} as const;

/** The aligned head's bounding box (canonical mm), ears and neck included. */
export const HEAD_MODEL_BOUNDS = { min: ${JSON.stringify(r1(bounds.min))}, max: ${JSON.stringify(r1(bounds.max))} } as const;

export type HeadAnchorName = 'noseBridge' | 'forehead' | 'crown' | 'earTopLeft' | 'earTopRight' | 'earLobeLeft' | 'earLobeRight';

/**
 * Head anchors (canonical mm). How each was chosen (scripts/head-model-fit.mjs; checked on renders of the
 * aligned head with the anchors as dots, docs/head-model.md):
 * - noseBridge: canonical landmark 168 (the tracked face itself: where a bridge rests);
 * - forehead: the head's midline surface at the height of landmark 10 (top of the face mesh) minus 15 mm,
 *   just above the brow ridge: the hat line's front;
 * - crown: the head model's highest vertex (top of the head);
 * - earTopLeft / earTopRight: the highest vertex of each ear, an ear vertex being one that stands free of
 *   the skull (seen along x from outside, another vertex of that side lies behind it, 6 mm or more further
 *   in), searched on the side of the head between the chin and 70 mm up, 10-110 mm behind the face;
 * - earLobeLeft / earLobeRight: the lowest vertex of each ear so found (where an earring hangs).
 * Left and right are the subject's own (left: +x).
 */
export const HEAD_ANCHORS: { readonly [K in HeadAnchorName]: Readonly<Vec3> } = {
${Object.entries(anchors).map(([k, p]) => `  ${k}: { x: ${p[0]}, y: ${p[1]}, z: ${p[2]} },`).join('\n')}
};

/**
 * The hat line: where a hat's sweatband sits, a plane through the points 13 mm above both ear tops and the
 * forehead anchor (so it tilts front-up like a worn hat), cut with the head; \`loop\` is the outer loop of
 * that cut (its convex hull: a band bridges hollows), 24 points by angle around the centre, \`centre\` and
 * the semi-axes the loop's extents along \`axisX\` (breadth, to the subject's left) and \`axisZ\` (length,
 * to the front), \`normal\` the plane's upward normal. \`perimeter\` is the loop's length (mm), a head
 * circumference of the canonical (average adult) head.
 */
export const HAT_LINE = {
  centre: { x: ${r1(centre)[0]}, y: ${r1(centre)[1]}, z: ${r1(centre)[2]} },
  normal: { x: ${f6(normal[0])}, y: ${f6(normal[1])}, z: ${f6(normal[2])} },
  axisX: { x: ${f6(ePlaneX[0])}, y: ${f6(ePlaneX[1])}, z: ${f6(ePlaneX[2])} },
  axisZ: { x: ${f6(ePlaneZ[0])}, y: ${f6(ePlaneZ[1])}, z: ${f6(ePlaneZ[2])} },
  semiAxes: { breadth: ${+(breadth / 2).toFixed(1)}, length: ${+(length / 2).toFixed(1)} },
  perimeter: ${+perimeter.toFixed(1)},
  loop: [
${loopPts.map((p) => `    { x: ${r1(p)[0]}, y: ${r1(p)[1]}, z: ${r1(p)[2]} },`).join('\n')}
  ],
} as const;

/** The head's breadth and length at the hat line (mm, canonical head): the hat line ellipse's axes. */
export const HEAD_BREADTH = ${+breadth.toFixed(1)};
export const HEAD_LENGTH = ${+length.toFixed(1)};
`;
writeFileSync(OUT, data);
console.log(`wrote ${OUT}`);

// ---- renders to look at ----
if (PNG) {
  mkdirSync(PNG, { recursive: true });
  const views = {
    front: (p) => [p[0], p[1], p[2]],
    right: (p) => [-p[2], p[1], -p[0]], // seen from the subject's right (x- side): front to the left... depth = -x
    left: (p) => [p[2], p[1], p[0]],
    top: (p) => [p[0], -p[2], p[1]],
    back: (p) => [-p[0], p[1], -p[2]],
  };
  const marks = [
    ...Object.entries(anchors).map(([, p]) => ({ p, col: [255, 0, 0] })),
    ...loopPts.map((p) => ({ p, col: [0, 160, 255] })),
    { p: [centre[0], centre[1], centre[2]], col: [0, 200, 0] },
    ...earL.ear.concat(earR.ear).map((p) => ({ p, col: [255, 200, 0], r: 1 })),
  ];
  for (const [name, view] of Object.entries(views)) {
    const W = 600, H = 700, S = 2, ox = W / 2, oy = H / 2 - 20;
    const img = new Uint8Array(W * H * 3).fill(255);
    const zb = new Float32Array(W * H).fill(-Infinity);
    const P = V.map(view);
    const light = unit([0.3, 0.4, 1]);
    for (const [i, j, l] of head.t) {
      const A = P[i], B = P[j], Cc = P[l];
      let n = unit(cross(sub(B, A), sub(Cc, A)));
      if (!Number.isFinite(n[0])) continue;
      const shade = 60 + 170 * Math.abs(dot(n, light));
      const xs2 = [A, B, Cc].map((q) => ox + q[0] * S), ys2 = [A, B, Cc].map((q) => oy - q[1] * S);
      const x0 = Math.max(0, Math.floor(Math.min(...xs2))), x1 = Math.min(W - 1, Math.ceil(Math.max(...xs2)));
      const y0 = Math.max(0, Math.floor(Math.min(...ys2))), y1 = Math.min(H - 1, Math.ceil(Math.max(...ys2)));
      const den = (ys2[1] - ys2[2]) * (xs2[0] - xs2[2]) + (xs2[2] - xs2[1]) * (ys2[0] - ys2[2]);
      if (Math.abs(den) < 1e-9) continue;
      for (let y = y0; y <= y1; y++) for (let x = x0; x <= x1; x++) {
        const w0 = ((ys2[1] - ys2[2]) * (x - xs2[2]) + (xs2[2] - xs2[1]) * (y - ys2[2])) / den;
        const w1 = ((ys2[2] - ys2[0]) * (x - xs2[2]) + (xs2[0] - xs2[2]) * (y - ys2[2])) / den;
        const w2 = 1 - w0 - w1;
        if (w0 < 0 || w1 < 0 || w2 < 0) continue;
        const z = w0 * A[2] + w1 * B[2] + w2 * Cc[2];
        if (z > zb[y * W + x]) { zb[y * W + x] = z; img.set([shade, shade * 0.9, shade * 0.8], (y * W + x) * 3); }
      }
    }
    // canonical face vertices (green, small) where in front of the head surface or within 3 mm of it
    for (const c of C) {
      const q = view(c), x = Math.round(ox + q[0] * S), y = Math.round(oy - q[1] * S);
      if (x < 0 || y < 0 || x >= W || y >= H) continue;
      if (q[2] >= zb[y * W + x] - 3) img.set([0, 150, 0], (y * W + x) * 3);
    }
    for (const m of marks) {
      const q = view(m.p), cx = Math.round(ox + q[0] * S), cy = Math.round(oy - q[1] * S);
      const visible = q[2] >= (zb[cy * W + cx] ?? -Infinity) - 6;
      const rr = m.r ?? 4;
      for (let dy = -rr; dy <= rr; dy++) for (let dx = -rr; dx <= rr; dx++) {
        if (dx * dx + dy * dy > rr * rr) continue;
        const x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= W || y >= H) continue;
        if (visible || dx * dx + dy * dy > (rr - 1) ** 2) img.set(m.col, (y * W + x) * 3);
      }
    }
    writeFileSync(join(PNG, `head-model-${name}.png`), png(W, H, img));
  }
  console.log(`renders in ${PNG}/head-model-{front,right,left,top,back}.png`);
}

function png(w, h, rgb) {
  const raw = Buffer.alloc((w * 3 + 1) * h);
  for (let y = 0; y < h; y++) { raw[y * (w * 3 + 1)] = 0; Buffer.from(rgb.buffer, y * w * 3, w * 3).copy(raw, y * (w * 3 + 1) + 1); }
  const crcTable = Array.from({ length: 256 }, (_, n) => { let c = n; for (let k = 0; k < 8; k++) c = c & 1 ? 0xedb88320 ^ (c >>> 1) : c >>> 1; return c >>> 0; });
  const crc = (buf) => { let c = 0xffffffff; for (const b of buf) c = crcTable[(c ^ b) & 0xff] ^ (c >>> 8); return (c ^ 0xffffffff) >>> 0; };
  const chunk = (type, data) => { const len = Buffer.alloc(4); len.writeUInt32BE(data.length); const td = Buffer.concat([Buffer.from(type), data]); const c = Buffer.alloc(4); c.writeUInt32BE(crc(td)); return Buffer.concat([len, td, c]); };
  const ihdr = Buffer.alloc(13); ihdr.writeUInt32BE(w, 0); ihdr.writeUInt32BE(h, 4); ihdr[8] = 8; ihdr[9] = 2; ihdr[10] = 0; ihdr[11] = 0; ihdr[12] = 0;
  return Buffer.concat([Buffer.from([137, 80, 78, 71, 13, 10, 26, 10]), chunk('IHDR', ihdr), chunk('IDAT', deflateSync(raw)), chunk('IEND', Buffer.alloc(0))]);
}
