/**
 * Parametric hats in real millimetres, and the fitting of a glTF hat to a size. Local frame (the hat's):
 * origin at the centre of the sweatband's ellipse at the hat line (the sweatband's lower edge), x to the
 * wearer's left, y up (out of the crown), +z to the front (the forehead), millimetres.
 *
 * Every size is built at its own circumference: the sweatband is the ellipse of that circumference
 * (ellipse.ts), and the hat's other measurements are the spec's (given at the reference size) graded by
 * circumference / reference circumference, so two sizes of the same hat differ by their circumference
 * ratio in every dimension.
 *
 * Object3D names: `crown`, `band` (fedora ribbon), `brim` (fedora), `sweatband`, `cuff` (beanie), and the
 * depth-only `hat-head` (the head inside the hat: see headInsideGeometry).
 */
import {
  BufferAttribute, BufferGeometry, ClampToEdgeWrapping, DataTexture, DoubleSide, Group, LinearFilter, LinearMipmapLinearFilter, Mesh,
  MeshStandardMaterial, NoColorSpace, RGBAFormat, RepeatWrapping, Vector2, type Object3D,
} from 'three';
import { createOccluderMaterial } from '../../plugin.js';
import { CROWN_WALL, ellipsePerimeter, sweatbandEllipse } from './ellipse.js';
import type { HatSize, HatStyle } from './spec.js';

/** Segments around the hat. */
const AROUND = 128;
/** Height of the sweatband's leather, mm. */
const SWEATBAND_HEIGHT = 24;
/** Brim thickness (felt), mm. */
const BRIM_THICKNESS = 3;

export interface HatMeshes {
  group: Group;
  /** The depth-only head inside the hat, in the hat's frame (added to the host's occluders by the plugin). */
  head: Mesh;
  /** The sweatband's semi-axes at the hat line, mm. */
  ellipse: { a: number; b: number };
  /** Overall brim width (fedora), or the hat's outer breadth (beanie), mm. */
  width: number;
}

/** A point of the ellipse (a, b) at angle th (th = 0: +x, the wearer's left; pi/2: +z, the front) and its outward unit normal. */
function ellipseAt(a: number, b: number, th: number): { x: number; z: number; nx: number; nz: number } {
  const c = Math.cos(th), s = Math.sin(th);
  const nx = c / a, nz = s / b;
  const len = Math.hypot(nx, nz);
  return { x: a * c, z: b * s, nx: nx / len, nz: nz / len };
}

/**
 * A surface from rows of rings: rows[r][i] is [x, y, z], each ring AROUND points closed around. uv.x runs
 * around (0-1 over the ring, times `uRepeat`), uv.y along the rows (0-1).
 */
function ringSurface(rows: [number, number, number][][], uRepeat = 1): BufferGeometry {
  const n = rows[0]!.length;
  const positions = new Float32Array(rows.length * (n + 1) * 3);
  const uvs = new Float32Array(rows.length * (n + 1) * 2);
  rows.forEach((ring, r) => {
    for (let i = 0; i <= n; i++) {
      const p = ring[i % n]!;
      positions.set(p, (r * (n + 1) + i) * 3);
      uvs.set([(i / n) * uRepeat, r / (rows.length - 1)], (r * (n + 1) + i) * 2);
    }
  });
  const index: number[] = [];
  for (let r = 0; r + 1 < rows.length; r++) {
    for (let i = 0; i < n; i++) {
      const v00 = r * (n + 1) + i, v01 = v00 + 1, v10 = v00 + n + 1, v11 = v10 + 1;
      index.push(v00, v01, v11, v00, v11, v10);
    }
  }
  const g = new BufferGeometry();
  g.setAttribute('position', new BufferAttribute(positions, 3));
  g.setAttribute('uv', new BufferAttribute(uvs, 2));
  g.setIndex(index);
  g.computeVertexNormals();
  g.computeBoundingSphere();
  return g;
}

const angle = (i: number) => Math.PI / 2 + (2 * Math.PI * i) / AROUND; // starts at the front
const smooth = (e0: number, e1: number, x: number) => {
  const t = Math.max(0, Math.min(1, (x - e0) / (e1 - e0)));
  return t * t * (3 - 2 * t);
};

/** The grading factor of a size: its circumference over the reference size's. */
export function gradeOf(size: HatSize, reference: HatSize): number {
  return size.circumference / reference.circumference;
}

/**
 * The sweatband: a leather strip inside the crown, its lower edge (the hat line, y = 0) exactly the
 * ellipse of the size's circumference. Returned as its own mesh so tests can measure it.
 */
function sweatband(a: number, b: number, material: MeshStandardMaterial): Mesh {
  const rows: [number, number, number][][] = [];
  for (const y of [0, SWEATBAND_HEIGHT]) {
    const ring: [number, number, number][] = [];
    for (let i = 0; i < AROUND; i++) {
      const e = ellipseAt(a, b, angle(i));
      ring.push([e.x, y, e.z]);
    }
    rows.push(ring);
  }
  const mesh = new Mesh(ringSurface(rows), material);
  mesh.name = 'sweatband';
  return mesh;
}

/**
 * A fedora: an elliptic crown of `crownHeight` tapering 8 % to the top, its front 6 % lower than its back,
 * pinched at the front (the crown's sides pushed in by `pinch` towards the top front), a centre dent of
 * `crease` (the teardrop crown); a ribbon band round its base; a snap brim `brimWidth` across (its sides
 * turned up, its front snapped down); the sweatband inside.
 */
export function buildFedora(size: HatSize, style: HatStyle, grade: number): HatMeshes {
  const { a, b } = sweatbandEllipse(size.circumference);
  const A = a + CROWN_WALL, B = b + CROWN_WALL;
  const H = style.crownHeight * grade;
  const pinch = style.pinch * grade;
  const crease = style.crease * grade;
  const brimOuter = (style.brimWidth * grade) / 2; // half the overall width: the brim's edge at the sides
  const reach = brimOuter - A; // how far the brim reaches beyond the crown (at the sides)
  const felt = new MeshStandardMaterial({ color: style.color, roughness: 0.85, metalness: 0, side: DoubleSide });
  const ribbon = new MeshStandardMaterial({ color: style.bandColor, roughness: 0.45, metalness: 0, side: DoubleSide });
  const leather = new MeshStandardMaterial({ color: '#3b2a1e', roughness: 0.7, metalness: 0, side: DoubleSide });
  const group = new Group();
  group.name = 'hat';

  // The crown's wall at height fraction t and angle th, `out` mm outside its surface.
  const wallTop = (e: { nz: number }) => H * (1 - 0.06 * Math.max(0, e.nz));
  const wall = (th: number, t: number, out = 0): [number, number, number] => {
    const e = ellipseAt(A, B, th);
    const taper = 1 - 0.08 * t;
    const front = smooth(0.2, 0.9, e.nz);
    let x = e.x * taper + out * e.nx;
    const z = e.z * taper + out * e.nz;
    x -= Math.sign(e.x) * pinch * smooth(0.35, 1, t) * front;
    return [x, BRIM_THICKNESS + t * (wallTop(e) - BRIM_THICKNESS), z];
  };
  const rows: [number, number, number][][] = [];
  const WALL_ROWS = 14;
  for (let r = 0; r <= WALL_ROWS; r++) rows.push(Array.from({ length: AROUND }, (_, i) => wall(angle(i), r / WALL_ROWS)));
  // The top: rings from the wall's top edge in to the centre, rounded over at the edge, dented along x = 0.
  const TOP_ROWS = 12;
  const top = rows[rows.length - 1]!;
  const w = 0.42 * A;
  for (let k = 1; k <= TOP_ROWS; k++) {
    const rho = 1 - k / TOP_ROWS;
    rows.push(top.map(([x, y, z]) => {
      const px = x * rho, pz = z * rho;
      const round = 5 * grade * Math.sqrt(Math.max(0, 1 - rho * rho));
      const dent = crease * Math.exp(-((px / w) ** 2)) * (1 - rho ** 3);
      return [px, y + round - dent, pz] as [number, number, number];
    }));
  }
  // The crown's highest point (the rounded edge of the top, beside the dent) stands exactly H above the hat line.
  let top0 = -Infinity;
  for (const ring of rows) for (const p of ring) top0 = Math.max(top0, p[1]);
  const k = (H - BRIM_THICKNESS) / (top0 - BRIM_THICKNESS);
  for (const ring of rows) for (const p of ring) p[1] = BRIM_THICKNESS + (p[1] - BRIM_THICKNESS) * k;
  const crownMesh = new Mesh(ringSurface(rows), felt);
  crownMesh.name = 'crown';
  group.add(crownMesh);

  // The ribbon band: 0.8 mm outside the crown, from the brim up 30 mm (graded).
  const bandTop = (30 * grade) / H;
  const bandRows: [number, number, number][][] = [];
  for (let r = 0; r <= 3; r++) bandRows.push(Array.from({ length: AROUND }, (_, i) => wall(angle(i), (r / 3) * bandTop, 0.8)));
  const band = new Mesh(ringSurface(bandRows), ribbon);
  band.name = 'band';
  group.add(band);

  // The brim: rings from the crown's base out to the edge, the edge `reach` beyond the crown along the
  // ellipse normal. Curl: sides up, front down, back up, growing with the square of the distance out.
  const BRIM_ROWS = 10;
  const brimY = (e: { nx: number; nz: number }, f: number) => reach * f * f * (0.1 * e.nx * e.nx - 0.1 * Math.max(0, e.nz) ** 2 + 0.05 * Math.max(0, -e.nz) ** 2);
  const brimRing = (f: number, dy: number) => Array.from({ length: AROUND }, (_, i): [number, number, number] => {
    const e = ellipseAt(A, B, angle(i));
    return [e.x + reach * f * e.nx, brimY(e, f) + dy, e.z + reach * f * e.nz];
  });
  const brimRows: [number, number, number][][] = [];
  for (let r = 0; r <= BRIM_ROWS; r++) brimRows.push(brimRing(r / BRIM_ROWS, BRIM_THICKNESS)); // top surface, in to out
  brimRows.push(brimRing(1, 0)); // the edge
  for (let r = BRIM_ROWS; r >= 0; r--) brimRows.push(brimRing(r / BRIM_ROWS, 0)); // underside, out to in
  const brim = new Mesh(ringSurface(brimRows), felt);
  brim.name = 'brim';
  group.add(brim);

  group.add(sweatband(a, b, leather));
  const head = new Mesh(headInsideGeometry(a, b, Math.min(0.75 * a, H - 10)), createOccluderMaterial());
  head.name = 'hat-head';
  head.renderOrder = -1;
  return { group, head, ellipse: { a, b }, width: 2 * brimOuter };
}

/**
 * A knit's rib textures, made in code (no image to download): an albedo with a light and a dark wale per
 * rib and a normal map of the ribs' relief. u runs across one rib.
 */
export function ribTextures(): { map: DataTexture; normalMap: DataTexture } {
  const W = 16, Hh = 4;
  const albedo = new Uint8Array(W * Hh * 4);
  const normal = new Uint8Array(W * Hh * 4);
  for (let y = 0; y < Hh; y++) {
    for (let x = 0; x < W; x++) {
      const t = (2 * Math.PI * (x + 0.5)) / W;
      const rib = 0.5 + 0.5 * Math.cos(t);
      const v = Math.round(255 * (0.72 + 0.28 * rib));
      albedo.set([v, v, v, 255], (y * W + x) * 4);
      const slope = -0.7 * Math.sin(t);
      const len = Math.hypot(slope, 1);
      normal.set([Math.round(127.5 + 127.5 * (-slope / len)), 128, Math.round(127.5 + 127.5 / len), 255], (y * W + x) * 4);
    }
  }
  const make = (data: Uint8Array, colorSpace: string) => {
    const tex = new DataTexture(data, W, Hh, RGBAFormat);
    tex.wrapS = RepeatWrapping;
    tex.wrapT = ClampToEdgeWrapping;
    tex.magFilter = LinearFilter;
    tex.minFilter = LinearMipmapLinearFilter;
    tex.generateMipmaps = true;
    tex.colorSpace = colorSpace as DataTexture['colorSpace'];
    tex.needsUpdate = true;
    return tex;
  };
  return { map: make(albedo, 'srgb'), normalMap: make(normal, NoColorSpace) };
}

/** Rib pitch of the knit, mm. */
const RIB_PITCH = 4.5;
/** The knit's thickness over the head (dome), and the folded cuff's (two layers), mm. */
const KNIT = 3;
const CUFF = 7;

/**
 * A cuffed beanie: a knit dome fitted over the head (its inside the sweatband ellipse at the hat line,
 * closing over `crownHeight` as a superellipse: upright sides, a rounded top), and a folded cuff of
 * `cuffHeight` round its base, both ribbed.
 */
export function buildBeanie(size: HatSize, style: HatStyle, grade: number, textures: { map: DataTexture; normalMap: DataTexture }): HatMeshes {
  const { a, b } = sweatbandEllipse(size.circumference);
  const H = style.crownHeight * grade;
  const cuffH = style.cuffHeight * grade;
  const ribs = Math.round(ellipsePerimeter(a, b) / RIB_PITCH);
  const knit = new MeshStandardMaterial({ color: style.color, roughness: 1, metalness: 0, map: textures.map, normalMap: textures.normalMap, normalScale: new Vector2(0.9, 0.9), side: DoubleSide });
  const cuffKnit = knit.clone();
  cuffKnit.color.set(style.bandColor);
  const group = new Group();
  group.name = 'hat';
  const p = 2.6;
  const DOME_ROWS = 24;
  const rows: [number, number, number][][] = [];
  for (let r = 0; r <= DOME_ROWS; r++) {
    const y = (H * r) / DOME_ROWS;
    const f = Math.max(0, 1 - (y / H) ** p) ** (1 / p);
    rows.push(Array.from({ length: AROUND }, (_, i) => {
      const e = ellipseAt(a, b, angle(i));
      return [(e.x + KNIT * e.nx) * f, y, (e.z + KNIT * e.nz) * f] as [number, number, number];
    }));
  }
  const dome = new Mesh(ringSurface(rows, ribs), knit);
  dome.name = 'crown';
  group.add(dome);
  if (cuffH > 0) {
    const cuffRows: [number, number, number][][] = [];
    for (const [out, y] of [[KNIT, 0], [KNIT + CUFF, 0], [KNIT + CUFF, cuffH], [KNIT, cuffH + 2]] as const) {
      cuffRows.push(Array.from({ length: AROUND }, (_, i) => {
        const e = ellipseAt(a, b, angle(i));
        const f = Math.max(0, 1 - (y / H) ** p) ** (1 / p);
        return [(e.x + out * e.nx) * f, y, (e.z + out * e.nz) * f] as [number, number, number];
      }));
    }
    const cuff = new Mesh(ringSurface(cuffRows, ribs), cuffKnit);
    cuff.name = 'cuff';
    group.add(cuff);
  }
  const leather = new MeshStandardMaterial({ color: style.color, roughness: 1, metalness: 0, side: DoubleSide });
  group.add(sweatband(a, b, leather));
  const head = new Mesh(headInsideGeometry(a, b, Math.min(0.75 * a, H - KNIT - 2)), createOccluderMaterial());
  head.name = 'hat-head';
  head.renderOrder = -1;
  return { group, head, ellipse: { a, b }, width: 2 * (a + KNIT + CUFF) };
}

/** How far the depth-only head inside the hat stays inside the sweatband, mm. */
export const HEAD_INSET = 2;
/** How far below the hat line the depth-only head reaches, mm. */
export const HEAD_BELOW = 110;

/**
 * The head inside the hat, as a depth-only occluder in the hat's frame: the sweatband ellipse moved
 * HEAD_INSET inwards, running HEAD_BELOW down from the hat line (narrowing 8 % towards the jaw) and
 * closed above by a dome of height `dome`. The hat is worn on the head, so the sweatband is the head at
 * the hat line: this hides the back of the crown and of the brim behind the head from any view, where the
 * host's generic head (narrower than most heads at the hat line) would let the brim show through the head.
 */
export function headInsideGeometry(a: number, b: number, dome: number): BufferGeometry {
  const ia = a - HEAD_INSET, ib = b - HEAD_INSET;
  const rows: [number, number, number][][] = [];
  const ring = (y: number, f: number) => Array.from({ length: 64 }, (_, i): [number, number, number] => {
    const th = (2 * Math.PI * i) / 64;
    return [ia * f * Math.cos(th), y, ib * f * Math.sin(th)];
  });
  rows.push(ring(-HEAD_BELOW, 0.001));
  rows.push(ring(-HEAD_BELOW, 0.92));
  rows.push(ring(-HEAD_BELOW / 2, 0.97));
  rows.push(ring(0, 1));
  for (let k = 1; k <= 8; k++) {
    const phi = (k / 8) * (Math.PI / 2);
    rows.push(ring(dome * Math.sin(phi), Math.max(0.001, Math.cos(phi))));
  }
  const g = ringSurface(rows);
  g.deleteAttribute('uv');
  g.deleteAttribute('normal');
  return g;
}

/**
 * The circumference of a glTF hat's opening, in the model's units, and where it is: the model (its
 * world matrices as loaded; +y up, front +z) is cut at its lowest 3 % of height; in each of 72 sectors
 * round the cut's centre (the middle of its extent) the innermost vertex is the opening's edge; the closed
 * polygon of those is the sweatband. Null when the cut leaves a gap over 30 degrees (not a hat's opening).
 */
export function measureOpening(root: Object3D): { circumference: number; centre: { x: number; z: number }; bottom: number } | null {
  root.updateMatrixWorld(true);
  const pts: { x: number; y: number; z: number }[] = [];
  let minY = Infinity, maxY = -Infinity;
  root.traverse((o) => {
    const mesh = o as Mesh;
    if (!mesh.isMesh) return;
    const pos = mesh.geometry.getAttribute('position');
    const m = mesh.matrixWorld.elements;
    for (let i = 0; i < pos.count; i++) {
      const x = pos.getX(i), y = pos.getY(i), z = pos.getZ(i);
      const p = { x: m[0]! * x + m[4]! * y + m[8]! * z + m[12]!, y: m[1]! * x + m[5]! * y + m[9]! * z + m[13]!, z: m[2]! * x + m[6]! * y + m[10]! * z + m[14]! };
      pts.push(p);
      minY = Math.min(minY, p.y);
      maxY = Math.max(maxY, p.y);
    }
  });
  if (pts.length === 0) return null;
  const cut = pts.filter((p) => p.y <= minY + 0.03 * (maxY - minY));
  let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
  for (const p of cut) { x0 = Math.min(x0, p.x); x1 = Math.max(x1, p.x); z0 = Math.min(z0, p.z); z1 = Math.max(z1, p.z); }
  const cx = (x0 + x1) / 2, cz = (z0 + z1) / 2;
  const SECTORS = 72;
  const inner: ({ x: number; z: number; r: number } | null)[] = Array(SECTORS).fill(null);
  for (const p of cut) {
    const dx = p.x - cx, dz = p.z - cz;
    const r = Math.hypot(dx, dz);
    const k = Math.floor(((Math.atan2(dz, dx) + Math.PI) / (2 * Math.PI)) * SECTORS) % SECTORS;
    if (!inner[k] || r < inner[k]!.r) inner[k] = { x: dx, z: dz, r };
  }
  // A mesh's ring may have fewer vertices than sectors: walk the filled ones, but an opening has no gap
  // wider than 30 degrees (a flat or one-sided cut is not an opening).
  const filled = inner.map((s, k) => (s ? k : -1)).filter((k) => k >= 0);
  if (filled.length < 8) return null;
  for (let i = 0; i < filled.length; i++) {
    const gap = (filled[(i + 1) % filled.length]! - filled[i]! + SECTORS) % SECTORS || SECTORS;
    if (gap > SECTORS / 12) return null;
  }
  let c = 0;
  for (let i = 0; i < filled.length; i++) {
    const p = inner[filled[i]!]!, q = inner[filled[(i + 1) % filled.length]!]!;
    c += Math.hypot(q.x - p.x, q.z - p.z);
  }
  return { circumference: c, centre: { x: cx, z: cz }, bottom: minY };
}
