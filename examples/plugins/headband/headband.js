// A third-party item plugin for TrueSize Try-On: an elastic fabric headband worn around the forehead.
//
// Plain ES module, no build step. It imports only the SDK's public plugin entry ('truesize-tryon/plugin')
// and three, as any plugin published outside the SDK would. Register it lazily:
//
//   import { registerItemType } from 'truesize-tryon';
//   registerItemType('headband', () => import('./headband.js').then((m) => m.default));
//
// and mount a product of that type: viewer.mount({ type: 'headband', id: 'stride', sizes: [...] }).
// README.md beside this file explains the spec, the geometry and the choices below.
//
// Conventions (from the plugin contract, src/items/contract.ts): everything is in millimetres. The face's
// model frame is MediaPipe's canonical face scaled to this user (x to the wearer's left, y up, z out of
// the face); `poseToMatrix(face.pose, offset)` turns a point of that frame into the scene matrix the host
// applies to the item's group.
import {
  BufferAttribute, BufferGeometry, ClampToEdgeWrapping, DataTexture, Group, LinearFilter, LinearMipmapLinearFilter, Matrix4, Mesh,
  MeshStandardMaterial, NoColorSpace, RGBAFormat, RepeatWrapping, SRGBColorSpace, Vector2,
} from 'three';
import {
  FACE, TryOnError, applyMat3, backProject, canonicalFace, createOccluderMaterial, poseToMatrix, specValidation, transpose3,
} from 'truesize-tryon/plugin';

const { baseProduct, color, invalid, join, numberInRange, object, positive, string, withUnknownFieldWarnings } = specValidation;

// ---- the spec ------------------------------------------------------------------------------------------

/**
 * @typedef {{ id: string, label: string, headCircumference: { min: number, max: number } }} HeadbandSize
 * @typedef {{ width: number, thickness: number, color: string }} HeadbandBand
 * @typedef {{ aboveBrows: number, tilt: number }} HeadbandFit
 * @typedef {Omit<import('truesize-tryon/plugin').ProductBase, 'type' | 'sizes'> & { type: 'headband', sizes: HeadbandSize[], band: HeadbandBand, fit: HeadbandFit }} HeadbandProduct
 */

/** Plausible adult (and teen) head circumferences, mm: anything outside is a typo (cm for mm, say). */
export const HEAD_CIRCUMFERENCE_RANGE = { min: 440, max: 680 };

/**
 * Validates and normalises a headband product spec. Throws TryOnError('invalid-spec') naming the JSON path
 * (`sizes[1].headCircumference.max`); fields it does not know go to `onWarning` with the nearest known name.
 *
 * {
 *   type: 'headband', id, name?, units?: 'mm', defaultSize?,
 *   sizes: [{ id, label?, headCircumference: { min, max } }],   // the heads the size fits, mm
 *          (or { id, label?, circumference }: one head size, mm)
 *   band?: { width = 40, thickness = 4, color = '#2f6db5' },    // mm; width is the band's height on the head
 *   fit?:  { aboveBrows = 8, tilt = 0 },                         // mm above the eyebrows; degrees, + lowers the back
 * }
 */
/**
 * @param {unknown} spec
 * @param {(warning: import('truesize-tryon/plugin').SpecWarning) => void} [onWarning]
 * @returns {HeadbandProduct}
 */
export function validateHeadband(spec, onWarning) {
  return withUnknownFieldWarnings(() => parseHeadband(spec), onWarning);
}

/** @returns {HeadbandProduct} */
function parseHeadband(spec) {
  const { base, sizes, root } = baseProduct(spec, 'headband');
  const bandJson = root.band === undefined ? {} : object(root.band, 'band');
  const band = {
    width: numberInRange(bandJson, 'width', 'band', 8, 90, 40),
    thickness: numberInRange(bandJson, 'thickness', 'band', 0.5, 15, 4),
    color: color(bandJson, 'color', 'band', '#2f6db5'),
  };
  const fitJson = root.fit === undefined ? {} : object(root.fit, 'fit');
  const fit = {
    aboveBrows: numberInRange(fitJson, 'aboveBrows', 'fit', 0, 40, 8),
    tilt: numberInRange(fitJson, 'tilt', 'fit', -20, 30, 0),
  };
  const parsedSizes = sizes.map((s, i) => {
    const path = join('sizes', i);
    const hcPath = join(path, 'headCircumference');
    let min, max, minPath, maxPath;
    if (s.circumference !== undefined) {
      // One number: a band made for one head size (min = max).
      if (s.headCircumference !== undefined) invalid(join(path, 'circumference'), 'give either circumference (one head size) or headCircumference ({ "min", "max" }), not both');
      min = max = positive(s, 'circumference', path);
      minPath = maxPath = join(path, 'circumference');
    } else {
      if (s.headCircumference === undefined) {
        invalid(hcPath, 'is required: { "min": ..., "max": ... }, the head circumferences the size fits, in millimetres (or "circumference": one number)');
      }
      const hc = object(s.headCircumference, hcPath);
      min = positive(hc, 'min', hcPath);
      max = positive(hc, 'max', hcPath);
      minPath = join(hcPath, 'min');
      maxPath = join(hcPath, 'max');
    }
    const { min: lo, max: hi } = HEAD_CIRCUMFERENCE_RANGE;
    if (min < lo || min > hi) invalid(minPath, `${min} mm is not a head circumference (${lo}-${hi} mm); sizes are in millimetres`);
    if (max < lo || max > hi) invalid(maxPath, `${max} mm is not a head circumference (${lo}-${hi} mm); sizes are in millimetres`);
    if (max < min) invalid(maxPath, `${max} mm is less than min (${min} mm)`);
    return { id: String(s.id), label: s.label === undefined ? String(s.id) : string(s, 'label', path), headCircumference: { min, max } };
  });
  return { ...base, type: /** @type {const} */ ('headband'), sizes: parsedSizes, band, fit };
}

// ---- the geometry --------------------------------------------------------------------------------------

/**
 * Head breadth over head length of adults (the cephalic index, about 0.78 for the ANSUR II means: head
 * breadth about 152 mm, head length about 195 mm). The band, worn, takes the head's outline at its
 * height: an ellipse of this aspect.
 */
export const HEAD_ASPECT = 0.78;

/**
 * The circumference a size is drawn at: the middle of the heads it fits. The band is elastic: worn, it is
 * stretched to the wearer's head, so its inner circumference is the head's. We draw it at the size's
 * nominal head, not fitted to the tracked face: the face tracker does not see the back of the head, so it
 * cannot measure a circumference, and fitting the band to the face would make S and L look the same. A
 * size too small for the wearer shows sunk into the forehead; a size too large floats off the temples.
 */
export function wornCircumference(size) {
  return (size.headCircumference.min + size.headCircumference.max) / 2;
}

/**
 * Semi-axes (mm) of the ellipse of perimeter `circumference` and aspect `aspect` (x over z):
 * Ramanujan's second approximation, P = pi (a + b) (1 + 3h / (10 + sqrt(4 - 3h))), h = ((a - b) / (a + b))^2,
 * solved for b with a = aspect * b (error below 1e-5 of P for head shapes).
 */
export function ellipseForCircumference(circumference, aspect = HEAD_ASPECT) {
  const h = ((1 - aspect) / (1 + aspect)) ** 2;
  const b = circumference / (Math.PI * (1 + aspect) * (1 + (3 * h) / (10 + Math.sqrt(4 - 3 * h))));
  return { a: aspect * b, b };
}

/** Canonical face scale of an average adult (ANSUR II bizygomatic 138.2 mm over the canonical 153.2 mm). */
const AVERAGE_MODEL_SCALE = 138.2 / 153.2;
/** The forehead's midline in canonical mm, bottom to top: [y, z] of landmarks 8, 9, 151, 10. */
const MIDLINE = [8, 9, 151, FACE.foreheadTop];
/** Upper edges of the eyebrows (wearer's right 63, 105, 66, 107 and their mirrors): the brow line. */
const BROWS = [63, 105, 66, 107, 293, 334, 296, 336];
/** The forehead's lateral edges at the temples (silhouette of a frontal face, at band height): right, left. */
export const TEMPLE_LANDMARKS = { right: 21, left: 251 };

let canonical = null;
function canonicalHead() {
  if (canonical) return canonical;
  const c = canonicalFace();
  canonical = {
    midline: MIDLINE.map((id) => [c[id].y, c[id].z]),
    brow: BROWS.reduce((sum, id) => sum + c[id].y, 0) / BROWS.length,
  };
  return canonical;
}

/** Depth z (canonical mm) of the forehead's midline at height y, and its slope dz/dy (linear, extrapolated above 10). */
function forehead(y) {
  const m = canonicalHead().midline;
  let i = 0;
  while (i < m.length - 2 && y > m[i + 1][0]) i++;
  const [y0, z0] = m[i];
  const [y1, z1] = m[i + 1];
  const slope = (z1 - z0) / (y1 - y0);
  return { z: z0 + slope * (y - y0), slope };
}

/**
 * Where the band sits, in the face's model frame (mm, x left, y up, z forward, scaled to the user by
 * `modelScale`): its lower edge `aboveBrows` above the brow line, its inner surface touching the forehead
 * on the midline at its centre height. Returns the front point (centre height, on the forehead) and the
 * forehead's lean there (radians, top edge towards the back).
 */
export function bandAnchor(modelScale, band, fit) {
  const head = canonicalHead();
  const y = head.brow * modelScale + fit.aboveBrows + band.width / 2;
  const f = forehead(y / modelScale);
  return { front: { x: 0, y, z: f.z * modelScale + STANDOFF }, lean: Math.atan(-f.slope) };
}

const PROFILE_CORNER_STEPS = 5;
/** Rib pitch of the knit, mm (the fabric's texture runs across the band). */
const RIB_PITCH = 2.4;
/** How far the band's inner surface stands off the forehead on the midline, mm (fabric and skin give). */
export const STANDOFF = 1;

/**
 * The band's cross-section leans back at the top by the forehead's slope at the front, fading to upright
 * towards the temples and the back (the sides and back of the skull are near vertical at the widest
 * circumference): the lean at angle th (th = pi/2 at the front) is lean * max(0, sin th).
 */
const leanAt = (lean, th) => lean * Math.max(0, Math.sin(th));

/** Points of the inner ellipse (a, b) at angle th, with its outward normal (nx, nz). */
function ellipsePoint(a, b, th) {
  const nx0 = Math.cos(th) / a;
  const nz0 = Math.sin(th) / b;
  const len = Math.hypot(nx0, nz0);
  return { x: a * Math.cos(th), z: b * Math.sin(th), nx: nx0 / len, nz: nz0 / len };
}

/** A point at distance d outward of the inner surface and height y (before the lean), at angle th. */
function surfacePoint(e, phi, d, y) {
  const c = Math.cos(phi);
  const s = Math.sin(phi);
  // The cross-section turns about the band's centre line (d = 0, y = 0), top inwards.
  const dd = d * c - y * s;
  return [e.x + dd * e.nx, d * s + y * c, e.z + dd * e.nz];
}

/**
 * The band's mesh: an elliptic ring, inner semi-axes a (x) and b (z), `width` tall (y) and `thickness`
 * thick, with a rounded-rectangle cross-section; uv.x counts knit ribs along the band, uv.y runs across
 * it (0 at the lower edge, 1 at the top). Local frame: the ellipse's centre at the origin, y up, the front
 * (the forehead) at +z. The seam lies at the back (-z), hidden by the head.
 */
export function bandGeometry(a, b, width, thickness, lean = 0, segments = 192) {
  const r = Math.min(thickness / 2, width / 4) * 0.95;
  // The cross-section outline, counter-clockwise in (d = outward from the inner surface, y): inner face,
  // bottom, outer face, top, with rounded corners.
  const profile = [];
  const corner = (cd, cy, from) => {
    for (let k = 0; k <= PROFILE_CORNER_STEPS; k++) {
      const t = from + ((Math.PI / 2) * k) / PROFILE_CORNER_STEPS;
      profile.push([cd + r * Math.cos(t), cy + r * Math.sin(t)]);
    }
  };
  const h = width / 2;
  corner(r, -h + r, Math.PI); // inner-bottom
  corner(thickness - r, -h + r, (3 * Math.PI) / 2); // outer-bottom
  corner(thickness - r, h - r, 0); // outer-top
  corner(r, h - r, Math.PI / 2); // inner-top
  const n = profile.length;
  // Arc length along the inner ellipse, for the ribs (a whole number of them round the band).
  const rings = segments + 1;
  const arc = new Float64Array(rings);
  let prev = ellipsePoint(a, b, -Math.PI / 2);
  for (let i = 1; i < rings; i++) {
    const e = ellipsePoint(a, b, -Math.PI / 2 + (2 * Math.PI * i) / segments);
    arc[i] = arc[i - 1] + Math.hypot(e.x - prev.x, e.z - prev.z);
    prev = e;
  }
  const ribs = Math.max(1, Math.round(arc[segments] / RIB_PITCH));
  const positions = new Float32Array(rings * n * 3);
  const uvs = new Float32Array(rings * n * 2);
  for (let i = 0; i < rings; i++) {
    const th = -Math.PI / 2 + (2 * Math.PI * i) / segments;
    const e = ellipsePoint(a, b, th);
    const phi = leanAt(lean, th);
    for (let j = 0; j < n; j++) {
      const [d, y] = profile[j];
      positions.set(surfacePoint(e, phi, d, y), (i * n + j) * 3);
      uvs[(i * n + j) * 2] = (arc[i] / arc[segments]) * ribs;
      uvs[(i * n + j) * 2 + 1] = (y + h) / width;
    }
  }
  const index = [];
  for (let i = 0; i < segments; i++) {
    for (let j = 0; j < n; j++) {
      const j2 = (j + 1) % n;
      const v00 = i * n + j, v01 = i * n + j2, v10 = (i + 1) * n + j, v11 = (i + 1) * n + j2;
      index.push(v00, v10, v11, v00, v11, v01);
    }
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(positions, 3));
  geometry.setAttribute('uv', new BufferAttribute(uvs, 2));
  geometry.setIndex(index);
  geometry.computeVertexNormals();
  geometry.computeBoundingSphere();
  return geometry;
}

/**
 * The head inside the band, as a depth-only occluder: the band's inner surface moved 1.5 mm inwards (with
 * its lean), 1 mm taller than the band at each edge, capped top and bottom. The band is worn on the head,
 * so its inner surface is the head at that height: this hides the band's back half behind the head from
 * any view, where the host's generic head ellipsoid (narrower than most heads at forehead height) would
 * let its sides show.
 */
export function headInsideGeometry(a, b, width, lean = 0, segments = 96) {
  const inset = 1.5;
  const h = width / 2 + 1;
  const positions = [0, -h, -b * 0.2, 0, h, -b * 0.2];
  for (let i = 0; i < segments; i++) {
    const th = (2 * Math.PI * i) / segments;
    const e = ellipsePoint(a, b, th);
    const phi = leanAt(lean, th);
    positions.push(...surfacePoint(e, phi, -inset, -h), ...surfacePoint(e, phi, -inset, h));
  }
  const index = [];
  for (let i = 0; i < segments; i++) {
    const lo = 2 + 2 * i, hi = lo + 1;
    const lo2 = 2 + 2 * ((i + 1) % segments), hi2 = lo2 + 1;
    index.push(lo, lo2, hi2, lo, hi2, hi, 0, lo2, lo, 1, hi, hi2);
  }
  const geometry = new BufferGeometry();
  geometry.setAttribute('position', new BufferAttribute(new Float32Array(positions), 3));
  geometry.setIndex(index);
  geometry.computeBoundingSphere();
  return geometry;
}

/**
 * The knit's textures, made in code (no image to download, no DOM): a colour map (ribs, a stitched line
 * 3 mm inside each edge) and a normal map (the ribs' relief). u runs along one rib, v across the band.
 */
export function knitTextures(width) {
  const W = 16, H = 128;
  const albedo = new Uint8Array(W * H * 4);
  const normal = new Uint8Array(W * H * 4);
  for (let y = 0; y < H; y++) {
    const mmFromEdge = Math.min(y + 0.5, H - y - 0.5) * (width / H);
    const stitch = Math.abs(mmFromEdge - 3) < 0.45;
    for (let x = 0; x < W; x++) {
      const t = (2 * Math.PI * (x + 0.5)) / W;
      const rib = 0.5 + 0.5 * Math.cos(t); // 1 on a rib's crest, 0 in the groove
      const o = (y * W + x) * 4;
      const v = Math.round(255 * (stitch ? 0.62 : 0.8 + 0.2 * rib));
      albedo.set([v, v, v, 255], o);
      const slope = -0.55 * Math.sin(t); // d(height)/du, scaled
      const len = Math.hypot(slope, 1);
      normal.set([Math.round(127.5 + 127.5 * (-slope / len)), 128, Math.round(127.5 + 127.5 * (1 / len)), 255], o);
    }
  }
  const make = (data, colorSpace) => {
    const tex = new DataTexture(data, W, H, RGBAFormat);
    tex.wrapS = RepeatWrapping;
    tex.wrapT = ClampToEdgeWrapping;
    tex.magFilter = LinearFilter;
    tex.minFilter = LinearMipmapLinearFilter;
    tex.generateMipmaps = true;
    tex.colorSpace = colorSpace;
    tex.needsUpdate = true;
    return tex;
  };
  return { map: make(albedo, SRGBColorSpace), normalMap: make(normal, NoColorSpace) };
}

// ---- the fit report ------------------------------------------------------------------------------------

/** One-sigma landmark error of a silhouette point, pixels. */
const CONTOUR_SD_PX = 1.5;
/** The temples are measured only on a face turned less than this (the far temple leaves the silhouette). */
export const MAX_MEASURE_YAW_DEG = 20;

/**
 * What the face can honestly tell about this item: the breadth of the forehead at the temples, from the
 * image silhouette at landmarks 21 / 251 back-projected at the model's depth for them and taken along the
 * head's own left-right axis (as the glasses plugin measures the face width). The head circumference, the
 * band's size, cannot be measured (the back of the head is not seen), so the report carries no verdict and
 * no recommended size: only `templeBreadth` (with its one-sigma uncertainty) beside the band's own inner
 * breadth at that height. Null when the head is turned more than MAX_MEASURE_YAW_DEG.
 */
export function measureTemples(frame, a) {
  const face = frame.face;
  if (!face) return null;
  const r = face.pose.rotation;
  const fwd = applyMat3(r, { x: 0, y: 0, z: 1 });
  const yaw = (Math.atan2(fwd.x, -fwd.z) * 180) / Math.PI;
  if (Math.abs(yaw) > MAX_MEASURE_YAW_DEG) return null;
  const rt = transpose3(r);
  const t = face.pose.translation;
  const k = frame.intrinsics;
  const headX = (id) => {
    const p = backProject(k, face.landmarks[id], face.points[id].z);
    return { x: applyMat3(rt, { x: p.x - t.x, y: p.y - t.y, z: p.z - t.z }).x, z: p.z };
  };
  const right = headX(TEMPLE_LANDMARKS.right);
  const left = headX(TEMPLE_LANDMARKS.left);
  const breadth = left.x - right.x;
  if (!Number.isFinite(breadth) || breadth <= 0) return null;
  const mmPerPx = (right.z + left.z) / 2 / k.fx;
  const rel = Math.hypot(frame.scale.expectedError, (Math.SQRT2 * CONTOUR_SD_PX * mmPerPx) / breadth);
  return {
    measures: { templeBreadth: breadth, bandBreadth: 2 * a },
    uncertainty: { templeBreadth: rel * breadth },
  };
}

// ---- the plugin ----------------------------------------------------------------------------------------

class HeadbandInstance {
  constructor(product) {
    this.product = product;
    this.group = new Group();
    this.group.name = `headband-${product.id}`;
    this.group.matrixAutoUpdate = false;
    // One pivot at the band's front point, turned by the tilt; the band hangs from it.
    this.pivot = new Group();
    this.pivot.name = 'headband-pivot';
    this.group.add(this.pivot);
    this.textures = knitTextures(product.band.width);
    this.material = new MeshStandardMaterial({
      color: product.band.color, roughness: 0.95, metalness: 0, map: this.textures.map,
      normalMap: this.textures.normalMap, normalScale: new Vector2(0.8, 0.8),
    });
    this.band = null;
    this.mask = null;
    this.size = null;
    this.ellipse = null;
    this.tiltMatrix = new Matrix4().makeRotationX((-product.fit.tilt * Math.PI) / 180);
  }

  async setSize(sizeId) {
    const size = this.product.sizes.find((s) => s.id === sizeId);
    if (!size) throw new TryOnError('unknown-size', `Size "${sizeId}" is not one of ${this.product.sizes.map((s) => `"${s.id}"`).join(', ')}.`);
    const { width, thickness } = this.product.band;
    const { a, b } = ellipseForCircumference(wornCircumference(size));
    const { lean } = bandAnchor(AVERAGE_MODEL_SCALE, this.product.band, this.product.fit);
    this.disposeMeshes();
    this.band = new Mesh(bandGeometry(a, b, width, thickness, lean), this.material);
    this.band.name = 'headband';
    this.mask = new Mesh(headInsideGeometry(a, b, width, lean), createOccluderMaterial());
    this.mask.name = 'headband-head';
    // Drawn before the band with the host's occluders (negative render order), like a lens mask.
    this.mask.renderOrder = -1;
    for (const m of [this.band, this.mask]) {
      m.position.set(0, 0, -b); // the ellipse's front at the pivot
      this.pivot.add(m);
    }
    this.size = size;
    this.ellipse = { a, b };
  }

  update(frame) {
    const face = frame.face;
    if (!face || !this.band) return { matrix: null };
    const { front } = bandAnchor(face.modelScale, this.product.band, this.product.fit);
    // The head's axes at the band's front point; the tilt turns the band about the left-right axis there.
    const matrix = poseToMatrix(face.pose, front).multiply(this.tiltMatrix);
    const update = { matrix };
    const fit = measureTemples(frame, this.ellipse.a);
    if (fit) update.fit = fit;
    return update;
  }

  disposeMeshes() {
    for (const m of [this.band, this.mask]) {
      if (!m) continue;
      this.pivot.remove(m);
      m.geometry.dispose();
      if (m !== this.band) m.material.dispose();
    }
    this.band = null;
    this.mask = null;
  }

  dispose() {
    this.disposeMeshes();
    this.material.dispose();
    this.textures.map.dispose();
    this.textures.normalMap.dispose();
  }
}

/** @type {import('truesize-tryon/plugin').ItemPlugin<HeadbandProduct>} */
const headband = {
  type: 'headband',
  validate: validateHeadband,
  needs: () => ({ face: true }),
  sizes(product) {
    const cm = (mm) => (mm / 10).toFixed(mm % 10 ? 1 : 0);
    return product.sizes.map((s) => ({
      id: s.id,
      label: s.label,
      description: `head ${cm(s.headCircumference.min)}${s.headCircumference.max > s.headCircumference.min ? `-${cm(s.headCircumference.max)}` : ''} cm · ${product.band.width} mm band`,
    }));
  },
  create(product) {
    return new HeadbandInstance(product);
  },
};

export default headband;
