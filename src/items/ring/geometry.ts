/**
 * The parametric ring: a band of revolution about the ring's local +y axis (the finger's direction), its
 * inner radius the size's, with the profile's cross-section, and an optional stone on top (+z, the back of
 * the finger). Millimetres. The finger occluder is a depth-only cylinder in the same frame.
 */
import {
  Color, CylinderGeometry, DoubleSide, Group, LatheGeometry, Mesh, MeshPhysicalMaterial, MeshStandardMaterial, OctahedronGeometry, Vector2,
} from 'three';
import { createOccluderMaterial } from '../../plugin.js';
import type { BandProfile, RingBand, RingStone } from './spec.js';

/**
 * The band's cross-section (r, y) as a closed outline, counter-clockwise, inner radius `ri`: flat (a
 * rectangle with 0.1 mm bevels), comfort (inside and outside domed: the inside by a quarter of the
 * thickness), d-shape (flat inside, the outside a half ellipse).
 */
export function bandProfile(profile: BandProfile, ri: number, thickness: number, width: number, segments = 12): Vector2[] {
  const h = width / 2, t = thickness;
  const pts: Vector2[] = [];
  const arc = (r0: number, bulge: number, fromY: number, toY: number): void => {
    for (let i = 0; i <= segments; i++) {
      const y = fromY + ((toY - fromY) * i) / segments;
      const s = y / h;
      pts.push(new Vector2(r0 + bulge * Math.sqrt(Math.max(0, 1 - s * s)), y));
    }
  };
  if (profile === 'flat') {
    const b = Math.min(0.1, t / 4, h / 4);
    pts.push(
      new Vector2(ri + b, -h), new Vector2(ri + t - b, -h), new Vector2(ri + t, -h + b), new Vector2(ri + t, h - b),
      new Vector2(ri + t - b, h), new Vector2(ri + b, h), new Vector2(ri, h - b), new Vector2(ri, -h + b),
    );
  } else if (profile === 'comfort') {
    // Outside: edge thickness 0.6 t rising to t at the middle; inside: 0.25 t of dome towards the finger.
    const edge = 0.6 * t, dome = 0.25 * t;
    arc(ri + dome + edge, t - edge, -h, h);
    arc(ri + dome, -dome, h, -h);
  } else {
    const edge = 0.25 * t;
    arc(ri + edge, t - edge, -h, h);
    pts.push(new Vector2(ri, h), new Vector2(ri, -h));
  }
  pts.push(pts[0]!.clone());
  return pts;
}

export interface RingMeshes {
  group: Group;
  /** The band's inner radius as built, mm. */
  innerRadius: number;
  outerRadius: number;
}

export function buildRing(innerDiameter: number, band: RingBand, stone?: RingStone): RingMeshes {
  const ri = innerDiameter / 2;
  const group = new Group();
  group.name = 'ring';
  const metal = new MeshStandardMaterial({ color: new Color(band.color), metalness: band.metalness, roughness: band.roughness, side: DoubleSide });
  const bandMesh = new Mesh(new LatheGeometry(bandProfile(band.profile, ri, band.thickness, band.width), 96), metal);
  bandMesh.name = 'band';
  group.add(bandMesh);
  const ro = ri + band.thickness;
  if (stone) {
    const setting = new Group();
    setting.name = 'stone-setting';
    const r = stone.diameter / 2;
    const base = ro - 0.3 * band.thickness;
    const gem = new Mesh(new OctahedronGeometry(1, 0), new MeshPhysicalMaterial({ color: new Color(stone.color), metalness: 0, roughness: 0.05, clearcoat: 1, reflectivity: 1, ior: 2.4 }));
    gem.name = 'stone';
    // A brilliant's proportions, roughly: crown 0.35 r above the girdle, pavilion 0.85 r below.
    gem.scale.set(r, r, 0.6 * r);
    gem.rotation.set(0, 0, Math.PI / 4);
    gem.position.set(0, 0, base + 0.75 * r + 0.6);
    if (stone.setting === 'bezel') {
      const collar = new Mesh(new CylinderGeometry(r + 0.4, r + 0.2, 0.75 * r + 0.6, 32, 1, true), metal);
      collar.rotation.x = Math.PI / 2;
      collar.position.set(0, 0, base + (0.75 * r + 0.6) / 2);
      setting.add(collar);
    } else {
      for (let k = 0; k < 4; k++) {
        const a = Math.PI / 4 + (k * Math.PI) / 2;
        const prong = new Mesh(new CylinderGeometry(0.3, 0.4, 0.75 * r + 1.2, 8), metal);
        prong.rotation.x = Math.PI / 2;
        prong.position.set(Math.cos(a) * r * 0.85, Math.sin(a) * r * 0.85, base + (0.75 * r + 1.2) / 2);
        setting.add(prong);
      }
    }
    setting.add(gem);
    group.add(setting);
  }
  return { group, innerRadius: ri, outerRadius: ro };
}

/**
 * The finger under the ring: a depth-only cylinder along the ring's axis (local +y) from the MCP to the
 * PIP end of the phalanx, radius 1 (scaled per frame to the finger), drawn before the items.
 */
export function buildFingerOccluder(): Mesh {
  const geometry = new CylinderGeometry(1, 1, 1, 40, 1, false);
  const mesh = new Mesh(geometry, createOccluderMaterial());
  mesh.name = 'ring-finger-occluder';
  mesh.renderOrder = -1;
  mesh.matrixAutoUpdate = false;
  mesh.frustumCulled = false;
  return mesh;
}
