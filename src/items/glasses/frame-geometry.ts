/**
 * A parametric glasses frame built from the numbers on the temple, so every size is exact. Local frame:
 * origin at the bridge centre on the front of the lens plane, x to the wearer's left, y up, +z away from
 * the face, millimetres. Lens centres sit at y = 0. The outermost points are at x = +/- frameWidth / 2.
 */
import {
  BoxGeometry, DoubleSide, ExtrudeGeometry, Group, Mesh, MeshPhysicalMaterial, MeshStandardMaterial, Path, Shape, ShapeGeometry,
} from 'three';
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

export interface GlassesMeshes {
  group: Group;
  /** Temple pivots at the hinges (wearer's right, left): rotate about y to splay the temples. */
  rightTemple: Group;
  leftTemple: Group;
  /** Length of the straight part of each temple (mm), up to the bend behind the ear. */
  templeStraight: number;
}

export function buildFrame(size: GlassesSize, style: GlassesFrameStyle): GlassesMeshes {
  const group = new Group();
  group.name = `glasses-${size.id}`;
  const frameMat = new MeshStandardMaterial({ color: style.color, roughness: 0.35, metalness: 0.1 });
  const lensMat = new MeshPhysicalMaterial({
    color: style.lensColor, transparent: true, opacity: style.lensOpacity, roughness: 0.05, side: DoubleSide, depthWrite: false,
  });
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
    group.add(rimMesh);
    const lens = new Mesh(new ShapeGeometry(shapeFrom(inner, cx)), lensMat);
    lens.position.z = -t / 2;
    lens.name = side < 0 ? 'lens-right' : 'lens-left';
    group.add(lens);
  }
  // Bridge across the nose, a little above the lens centres.
  const bridgeSpan = size.bridgeWidth + 2 * rim * 0.5;
  const bridge = new Mesh(new BoxGeometry(bridgeSpan, 3, t * 0.8), frameMat);
  bridge.position.set(0, size.lensHeight * 0.22, -t / 2);
  bridge.name = 'bridge';
  group.add(bridge);
  // End pieces from the rim to the hinge, ending exactly at the declared frame width.
  const endStart = size.bridgeWidth / 2 + size.lensWidth + rim * 0.5;
  const endLength = Math.max(0.5, half - endStart);
  const hingeY = size.lensHeight * 0.28;
  const templeStraight = Math.min(size.templeLength * 0.72, size.templeLength - 10);
  const temples: Group[] = [];
  for (const side of [-1, 1]) {
    const end = new Mesh(new BoxGeometry(endLength, 5, t), frameMat);
    end.position.set(side * (endStart + endLength / 2), hingeY, -t / 2);
    end.name = side < 0 ? 'endpiece-right' : 'endpiece-left';
    group.add(end);
    const pivot = new Group();
    pivot.name = side < 0 ? 'temple-right' : 'temple-left';
    pivot.position.set(side * (half - 1.2), hingeY, -t);
    const straight = new Mesh(new BoxGeometry(2, 4, templeStraight), frameMat);
    straight.position.z = -templeStraight / 2;
    pivot.add(straight);
    const bendLength = size.templeLength - templeStraight;
    const bend = new Group();
    bend.position.z = -templeStraight;
    bend.rotation.x = (35 * Math.PI) / 180;
    const tip = new Mesh(new BoxGeometry(2, 3.5, bendLength), frameMat);
    tip.position.z = -bendLength / 2;
    bend.add(tip);
    pivot.add(bend);
    group.add(pivot);
    temples.push(pivot);
  }
  return { group, rightTemple: temples[0]!, leftTemple: temples[1]!, templeStraight };
}
