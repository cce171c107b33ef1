/**
 * The hats' meshes in real millimetres, measured on the built three.js geometry: the sweatband's
 * circumference is the size's (US 7 1/8 against the published 56.8 cm), two sizes differ by their
 * circumference ratio, the brim is as wide as the spec says, the crown as tall; a glTF hat's opening is
 * measured (a cone of known radius; the CC BY clown hat), and its sizes are scaled to their circumferences.
 */
import { readFileSync } from 'node:fs';
import { Box3, BufferGeometry, ConeGeometry, Group, Mesh, MeshBasicMaterial, Vector3, type Object3D } from 'three';
import { GLTFLoader } from 'three/examples/jsm/loaders/GLTFLoader.js';
import { buildBeanie, buildFedora, gradeOf, measureOpening, ribTextures } from '../../src/items/hat/hat-geometry.js';
import { validateHat } from '../../src/items/hat/spec.js';

const product = (hat: Record<string, unknown>) => validateHat({
  type: 'hat', id: 'g', sizeSystem: 'us', sizes: [{ id: 'a', size: '6 7/8' }, { id: 'b', size: '7 1/8' }, { id: 'c', size: '7 5/8' }], defaultSize: 'b', hat,
});

/** Perimeter of a mesh's lowest ring (vertices at its minimum y), walked in angle order round their centre. */
function lowestRingPerimeter(mesh: Mesh): number {
  const pos = mesh.geometry.getAttribute('position');
  let minY = Infinity;
  for (let i = 0; i < pos.count; i++) minY = Math.min(minY, pos.getY(i));
  const pts: [number, number][] = [];
  for (let i = 0; i < pos.count; i++) if (Math.abs(pos.getY(i) - minY) < 1e-4) pts.push([pos.getX(i), pos.getZ(i)]);
  const cx = pts.reduce((s, p) => s + p[0], 0) / pts.length, cz = pts.reduce((s, p) => s + p[1], 0) / pts.length;
  const uniq = [...new Map(pts.map((p) => [`${p[0].toFixed(4)},${p[1].toFixed(4)}`, p])).values()];
  uniq.sort((p, q) => Math.atan2(p[1] - cz, p[0] - cx) - Math.atan2(q[1] - cz, q[0] - cx));
  let c = 0;
  for (let i = 0; i < uniq.length; i++) {
    const p = uniq[i]!, q = uniq[(i + 1) % uniq.length]!;
    c += Math.hypot(q[0] - p[0], q[1] - p[1]);
  }
  return c;
}
const named = (root: Object3D, name: string) => root.getObjectByName(name) as Mesh;
const box = (o: Object3D) => new Box3().setFromObject(o);

describe('fedora', () => {
  const p = product({ shape: 'fedora', brimWidth: 290, crownHeight: 115 });
  const ref = p.sizes[1]!;
  const built = p.sizes.map((s) => buildFedora(s, p.hat, gradeOf(s, ref)));

  it('the sweatband of US 7 1/8 measures 56.8 cm round (the published figure, to the table\'s millimetre)', () => {
    const c = lowestRingPerimeter(named(built[1]!.group, 'sweatband'));
    expect(Math.abs(c - 568)).toBeLessThan(1.5);
    // Each size's sweatband is its own circumference (the polygon's 128 chords read 0.02 % short).
    p.sizes.forEach((s, i) => expect(lowestRingPerimeter(named(built[i]!.group, 'sweatband')) / s.circumference).toBeCloseTo(1, 3));
  });

  it('the sweatband is an ellipse of breadth / length 0.8 (a head\'s shape)', () => {
    const b = box(named(built[1]!.group, 'sweatband'));
    expect((b.max.x - b.min.x) / (b.max.z - b.min.z)).toBeCloseTo(0.8, 3);
  });

  it('the brim is brimWidth across at the reference size and graded by circumference at the others', () => {
    const widths = built.map((m) => { const b = box(named(m.group, 'brim')); return b.max.x - b.min.x; });
    expect(widths[1]).toBeCloseTo(290, 1);
    expect(widths[0]! / widths[1]!).toBeCloseTo(p.sizes[0]!.circumference / ref.circumference, 4);
    expect(widths[2]! / widths[1]!).toBeCloseTo(p.sizes[2]!.circumference / ref.circumference, 4);
    // 6 7/8 to 7 5/8: 548.6 to 608.5 mm, 10.9 % more.
    expect(widths[2]! / widths[0]!).toBeCloseTo(7.625 / 6.875, 4);
  });

  it('the crown stands crownHeight above the hat line, its top dented, its front pinched', () => {
    const crown = named(built[1]!.group, 'crown');
    const b = box(crown);
    expect(b.max.y).toBeCloseTo(115, 1);
    const pos = crown.geometry.getAttribute('position');
    // The dent: the crown's centre (x = z = 0 in the top) lies below its rim.
    let centreY = Infinity;
    for (let i = 0; i < pos.count; i++) if (Math.hypot(pos.getX(i), pos.getZ(i)) < 1e-3) centreY = Math.min(centreY, pos.getY(i));
    expect(centreY).toBeLessThan(115 - 15);
    // The pinch: at the top, the crown is narrower across its front than across its back.
    const across = (front: boolean) => {
      let w = 0;
      for (let i = 0; i < pos.count; i++) {
        if (Math.abs(pos.getY(i) - 95) > 10) continue;
        const z = pos.getZ(i);
        if (front ? z > 55 && z < 75 : z < -55 && z > -75) w = Math.max(w, Math.abs(pos.getX(i)));
      }
      return w;
    };
    expect(across(true)).toBeLessThan(across(false) - 3);
  });

  it('the depth-only head fills the sweatband (2 mm inside) and reaches below the hat line', () => {
    const head = built[1]!.head;
    const b = box(head);
    const sb = box(named(built[1]!.group, 'sweatband'));
    expect(sb.max.x - b.max.x).toBeCloseTo(2, 1);
    expect(sb.max.z - b.max.z).toBeCloseTo(2, 1);
    expect(b.min.y).toBeLessThan(-100);
  });
});

describe('beanie', () => {
  const p = product({ shape: 'beanie', crownHeight: 100, cuffHeight: 45 });
  const ref = p.sizes[1]!;
  const textures = ribTextures();
  const m = buildBeanie(ref, p.hat, gradeOf(ref, ref), textures);

  it('its sweatband is the size\'s circumference, its dome crownHeight tall, its cuff cuffHeight', () => {
    expect(lowestRingPerimeter(named(m.group, 'sweatband')) / ref.circumference).toBeCloseTo(1, 3);
    expect(box(named(m.group, 'crown')).max.y).toBeCloseTo(100, 3);
    const cuff = box(named(m.group, 'cuff'));
    expect(cuff.max.y - cuff.min.y).toBeCloseTo(45 + 2, 3);
    // The cuff's outside is a folded knit (7 mm) over the dome's 3 mm: the hat is wider than the sweatband.
    expect(m.width).toBeGreaterThan(box(named(m.group, 'sweatband')).max.x * 2 + 15);
  });
});

describe('glTF hats', () => {
  it('measures the opening of an open cone of known radius', () => {
    const cone = new Mesh(new ConeGeometry(90, 150, 96, 4, true), new MeshBasicMaterial());
    const root = new Group();
    root.add(cone);
    const o = measureOpening(root)!;
    // 2 pi 90 = 565.5 mm; the 72-sector polygon reads up to 0.1 % short.
    expect(o.circumference / (2 * Math.PI * 90)).toBeCloseTo(1, 2);
    expect(o.bottom).toBeCloseTo(-75, 6);
    expect(Math.hypot(o.centre.x, o.centre.z)).toBeLessThan(0.5);
  });

  it('is null for a mesh with no opening round its base (a flat card)', () => {
    const g = new BufferGeometry().setFromPoints([new Vector3(0, 0, 0), new Vector3(10, 0, 0), new Vector3(0, 10, 0)]);
    const root = new Group();
    root.add(new Mesh(g, new MeshBasicMaterial()));
    expect(measureOpening(root)).toBeNull();
  });

  it('measures the CC BY clown hat (mindar_hat_clown.glb, units unknown): an opening a hat size would scale', async () => {
    const bytes = readFileSync(new URL('../../assets/media/products/mindar_hat_clown.glb', import.meta.url));
    const gltf = await new GLTFLoader().parseAsync(bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength), '');
    const o = measureOpening(gltf.scene)!;
    expect(o).not.toBeNull();
    const b = box(gltf.scene);
    // The opening is the hat's base: no wider round than the model's own base outline.
    expect(o.circumference).toBeGreaterThan(0);
    expect(o.circumference).toBeLessThan(Math.PI * Math.max(b.max.x - b.min.x, b.max.z - b.min.z));
    console.log(`clown hat: bounding box ${(b.max.x - b.min.x).toFixed(2)} x ${(b.max.y - b.min.y).toFixed(2)} x ${(b.max.z - b.min.z).toFixed(2)} units, opening ${o.circumference.toFixed(2)} units round`);
  });
});
