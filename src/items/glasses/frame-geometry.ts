/**
 * A parametric glasses frame built from the numbers on the temple, so every size is exact. Local frame:
 * origin at the bridge centre on the front of the lens plane, x to the wearer's left, y up, +z away from
 * the face, millimetres. Lens centres sit at y = 0 (the optical centre height: level with the pupils when
 * fit.verticalOffset is 0). The outermost points are at x = +/- frameWidth / 2.
 *
 * Parts (Object3D names, wearer's left/right): `front` (rims, lenses, bridge, end pieces, tilted by the
 * pantoscopic angle), `lens-left` / `lens-right`, `temple-left` / `temple-right` (pivots at the hinges, not
 * tilted: each is aimed from its hinge at the ear, see `aimTemple`).
 */
import {
  BoxGeometry, DoubleSide, ExtrudeGeometry, Group, Mesh, MeshPhysicalMaterial, MeshStandardMaterial, Path, Shape, ShapeGeometry, type Color, type Vector3,
} from 'three';
import { createOccluderMaterial, type Vec3 } from '../../plugin.js';
import type { GlassesFrameStyle, GlassesSize, LensShape } from './spec.js';

/** Points of a lens outline of width w and height h around the origin, counter-clockwise. */
export function lensOutline(shape: LensShape, w: number, h: number, segments = 48): [number, number][] {
  const pts: [number, number][] = [];
  const a = w / 2;
  const b = h / 2;
  for (let i = 0; i < segments; i++) {
    const t = (i / segments) * Math.PI * 2;
    const c = Math.cos(t);
    const s = Math.sin(t);
    if (shape === 'round') {
      pts.push([a * c, b * s]);
    } else if (shape === 'rectangle') {
      // Superellipse: a rounded rectangle with smooth corners.
      const n = 5;
      pts.push([a * Math.sign(c) * Math.abs(c) ** (2 / n), b * Math.sign(s) * Math.abs(s) ** (2 / n)]);
    } else {
      // Aviator: a superellipse that narrows towards the bottom-inner corner (a teardrop).
      const n = 3;
      const x = a * Math.sign(c) * Math.abs(c) ** (2 / n);
      let y = b * Math.sign(s) * Math.abs(s) ** (2 / n);
      if (y < 0) y *= 1 - 0.25 * Math.max(0, -c);
      pts.push([x, y]);
    }
  }
  return pts;
}

function shapeFrom(points: [number, number][], dx: number): Shape {
  const shape = new Shape();
  points.forEach(([x, y], i) => (i === 0 ? shape.moveTo(x + dx, y) : shape.lineTo(x + dx, y)));
  shape.closePath();
  return shape;
}

/** A temple: a pivot at the hinge (named `temple-right` / `temple-left`), its straight arm and the earpiece. */
export interface Temple {
  pivot: Group;
  arm: Mesh;
  /** Pivot of the earpiece at the end of the arm; it bends down behind the ear. */
  bend: Group;
  tip: Mesh;
  /** The hinge in the front's frame (mm). */
  hinge: Vec3;
}

export interface GlassesMeshes {
  group: Group;
  /** Rims, lenses, bridge and end pieces (named `front`). */
  front: Group;
  /** Wearer's right (x < 0) and left temple; null for a glTF model whose temples the SDK cannot pivot. */
  right: Temple | null;
  left: Temple | null;
  /** A glTF model's temples, pivoted at their front ends (see the glasses plugin's fitModel). */
  modelTemples?: { side: 'right' | 'left'; pivot: Group; hinge: Vec3; rest: Vector3 }[];
  /** Total temple length (mm): the arm plus the earpiece. */
  templeLength: number;
  /** Nominal length of the straight part of each temple (mm), used for the splay estimate. */
  templeStraight: number;
}

/** How far the earpiece bends down behind the ear, radians. */
export const EARPIECE_DROP = (40 * Math.PI) / 180;
/** How far it turns in towards the head behind the ear (to rest on the skull, hidden by the head), radians. */
export const EARPIECE_INWARD = (30 * Math.PI) / 180;
/** The shortest straight arm drawn (mm), and the shortest earpiece. */
const MIN_ARM = 20;
const MIN_TIP = 12;

/**
 * Hinge height above the lens centres and the hinge position of each side, in the front's frame (mm). The
 * hinge is on the back face of the end piece, 1.2 mm inside the declared frame width.
 */
export function hingePosition(size: GlassesSize, style: GlassesFrameStyle, side: -1 | 1): Vec3 {
  return { x: side * (size.frameWidth / 2 - 1.2), y: size.lensHeight * 0.28, z: -style.thickness };
}

export function buildFrame(size: GlassesSize, style: GlassesFrameStyle): GlassesMeshes {
  const group = new Group();
  group.name = `glasses-${size.id}`;
  const front = new Group();
  front.name = 'front';
  group.add(front);
  const frameMat = new MeshStandardMaterial({ color: style.color, roughness: 0.35, metalness: 0.1 });
  const lensMat = createLensMaterial(style.lensColor, style.lensOpacity);
  const half = size.frameWidth / 2;
  const lensX = size.bridgeWidth / 2 + size.lensWidth / 2;
  // Room between the lens and the hinge; the rim may not poke beyond the declared frame width.
  const room = half - (size.bridgeWidth / 2 + size.lensWidth);
  const rim = Math.max(0.8, Math.min(style.rimWidth, room > 0 ? room : style.rimWidth));
  const t = style.thickness;
  for (const side of [-1, 1]) {
    const cx = side * lensX;
    const inner = lensOutline(style.shape, size.lensWidth, size.lensHeight);
    const outer = lensOutline(style.shape, size.lensWidth + 2 * rim, size.lensHeight + 2 * rim);
    const rimShape = shapeFrom(outer, cx);
    const hole = new Path();
    inner.forEach(([x, y], i) => (i === 0 ? hole.moveTo(x + cx, y) : hole.lineTo(x + cx, y)));
    rimShape.holes.push(hole);
    const rimMesh = new Mesh(new ExtrudeGeometry(rimShape, { depth: t, bevelEnabled: false, curveSegments: 4 }), frameMat);
    rimMesh.position.z = -t;
    rimMesh.name = side < 0 ? 'rim-right' : 'rim-left';
    front.add(rimMesh);
    // The lens is centred on (cx, 0): its optical centre is level with the lens centres, y = 0.
    const lens = new Mesh(new ShapeGeometry(shapeFrom(inner, cx)), lensMat);
    lens.position.z = -t / 2;
    lens.name = side < 0 ? 'lens-right' : 'lens-left';
    lens.renderOrder = 1;
    front.add(lens);
    // A depth-only copy of the lens, drawn with the occluders: what lies behind a lens (the far temple seen
    // through the far lens on a turned head) is not drawn, and the lens itself still passes the depth test.
    const mask = new Mesh(lens.geometry, createOccluderMaterial());
    mask.position.z = -t / 2;
    mask.renderOrder = -1;
    mask.name = side < 0 ? 'lens-mask-right' : 'lens-mask-left';
    front.add(mask);
  }
  // Bridge across the nose, a little above the lens centres.
  const bridgeSpan = size.bridgeWidth + 2 * rim * 0.5;
  const bridge = new Mesh(new BoxGeometry(bridgeSpan, 3, t * 0.8), frameMat);
  bridge.position.set(0, size.lensHeight * 0.22, -t / 2);
  bridge.name = 'bridge';
  front.add(bridge);
  // End pieces from the rim to the hinge, ending exactly at the declared frame width.
  const endStart = size.bridgeWidth / 2 + size.lensWidth + rim * 0.5;
  const endLength = Math.max(0.5, half - endStart);
  const templeStraight = Math.min(size.templeLength * 0.72, size.templeLength - 10);
  const templeMat = frameMat.clone();
  const temples: Temple[] = [];
  for (const side of [-1, 1] as const) {
    const hinge = hingePosition(size, style, side);
    const end = new Mesh(new BoxGeometry(endLength, 5, t), frameMat);
    end.position.set(side * (endStart + endLength / 2), hinge.y, -t / 2);
    end.name = side < 0 ? 'endpiece-right' : 'endpiece-left';
    front.add(end);
    const pivot = new Group();
    pivot.name = side < 0 ? 'temple-right' : 'temple-left';
    pivot.position.set(hinge.x, hinge.y, hinge.z);
    // Unit-length boxes along -z from their own origin; `aimTemples` stretches them to the ear.
    const arm = new Mesh(new BoxGeometry(2, 4, 1).translate(0, 0, -0.5), templeMat);
    arm.name = side < 0 ? 'arm-right' : 'arm-left';
    pivot.add(arm);
    const bend = new Group();
    // Down, then in towards the head (a right temple, x < 0, turns towards +x): Euler YXZ.
    bend.rotation.set(-EARPIECE_DROP, side * EARPIECE_INWARD, 0, 'YXZ');
    const tip = new Mesh(new BoxGeometry(2, 3.5, 1).translate(0, 0, -0.5), templeMat);
    tip.name = side < 0 ? 'earpiece-right' : 'earpiece-left';
    bend.add(tip);
    pivot.add(bend);
    group.add(pivot);
    const temple: Temple = { pivot, arm, bend, tip, hinge };
    temples.push(temple);
    // Until the first tracked frame: straight back, the nominal length.
    aimTemple(temple, { x: hinge.x, y: hinge.y, z: hinge.z - templeStraight }, size.templeLength);
  }
  return { group, front, right: temples[0]!, left: temples[1]!, templeLength: size.templeLength, templeStraight };
}

/**
 * Points a temple from its hinge at the ear-top point `ear` (the front's frame, mm): the straight arm ends
 * there (never shorter than 20 mm nor leaving less than 12 mm of earpiece), and the rest of the temple's
 * length is the earpiece, bent down by EARPIECE_DROP and in by EARPIECE_INWARD behind the ear.
 */
export function aimTemple(temple: Temple, ear: Vec3, templeLength: number): void {
  const d = { x: ear.x - temple.hinge.x, y: ear.y - temple.hinge.y, z: ear.z - temple.hinge.z };
  const distance = Math.hypot(d.x, d.y, d.z) || 1;
  const armLength = Math.max(MIN_ARM, Math.min(distance, templeLength - MIN_TIP));
  // The arm runs along the pivot's -z: yaw about y, then pitch about x (Euler order YXZ) maps -z onto d.
  temple.pivot.rotation.set(Math.asin(Math.max(-1, Math.min(1, d.y / distance))), Math.atan2(-d.x, -d.z), 0, 'YXZ');
  // The arm runs 1.5 mm past the bend so that the joint with the earpiece shows no notch.
  temple.arm.scale.set(1, 1, armLength + 1.5);
  temple.bend.position.set(0, 0, -armLength);
  temple.tip.scale.set(1, 1, Math.max(MIN_TIP, templeLength - armLength));
}

/** The material of a lens: tinted glass, alpha-blended over the camera image, reflecting the environment. */
export function createLensMaterial(color: string | Color, opacity: number): MeshPhysicalMaterial {
  return new MeshPhysicalMaterial({
    color, transparent: true, opacity, metalness: 0, roughness: 0.04, ior: 1.5, specularIntensity: 1,
    envMapIntensity: 1, side: DoubleSide, depthWrite: false,
  });
}
