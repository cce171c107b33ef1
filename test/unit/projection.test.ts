import { Group, PerspectiveCamera, Vector3 } from 'three';
import { projectPoint } from '../../src/math/camera.js';
import { imagePointToView, imageToView, viewPointToImage, type ViewLayout } from '../../src/math/projection.js';
import type { Intrinsics, Vec3 } from '../../src/math/types.js';
import { applyIntrinsicsToCamera, applyMirrorToRoot } from '../../src/render/camera-from-intrinsics.js';

/** Projects an OpenCV camera-frame point (mm) through the three.js camera and returns canvas device pixels. */
function threePixel(k: Intrinsics, layout: ViewLayout, dpr: number, p: Vec3) {
  const camera = new PerspectiveCamera();
  applyIntrinsicsToCamera(camera, k, layout);
  const root = new Group();
  applyMirrorToRoot(root, layout.mirror);
  const child = new Group();
  root.add(child);
  // OpenCV (y down, z forward) -> OpenGL (y up, -z forward).
  child.position.set(p.x, -p.y, -p.z);
  root.updateMatrixWorld(true);
  const world = new Vector3().setFromMatrixPosition(child.matrixWorld);
  const ndc = world.project(camera);
  const bufferW = Math.round(layout.width * dpr);
  const bufferH = Math.round(layout.height * dpr);
  return { x: ((ndc.x + 1) / 2) * bufferW, y: ((1 - ndc.y) / 2) * bufferH };
}

function expectedPixel(k: Intrinsics, layout: ViewLayout, dpr: number, p: Vec3) {
  const image = projectPoint(k, p);
  const view = imagePointToView(imageToView(k.width, k.height, layout), image);
  // The drawing buffer is rounded to whole pixels and stretched over the element by CSS.
  const sx = Math.round(layout.width * dpr) / layout.width;
  const sy = Math.round(layout.height * dpr) / layout.height;
  return { x: view.x * sx, y: view.y * sy };
}

const K: Intrinsics = { fx: 912.4, fy: 905.1, cx: 661.3, cy: 349.2, width: 1280, height: 720 };
const points: Vec3[] = [
  { x: 0, y: 0, z: 400 },
  { x: 73.5, y: -41.2, z: 350 },
  { x: -120, y: 88, z: 700 },
  { x: 31, y: 160, z: 1500 },
];
const layouts: [string, ViewLayout][] = [
  ['same size', { width: 1280, height: 720, fit: 'cover', mirror: false }],
  ['cover, portrait element', { width: 390, height: 844, fit: 'cover', mirror: false }],
  ['cover, mirrored', { width: 390, height: 844, fit: 'cover', mirror: true }],
  ['contain, square element', { width: 600, height: 600, fit: 'contain', mirror: false }],
  ['contain, mirrored', { width: 600, height: 600, fit: 'contain', mirror: true }],
  ['fill', { width: 800, height: 800, fit: 'fill', mirror: false }],
];

describe('three.js camera built from K projects like OpenCV', () => {
  for (const [name, layout] of layouts) {
    for (const dpr of [1, 2.75]) {
      it(`${name}, device pixel ratio ${dpr}`, () => {
        for (const p of points) {
          const got = threePixel(K, layout, dpr, p);
          const want = expectedPixel(K, layout, dpr, p);
          expect(Math.abs(got.x - want.x)).toBeLessThan(0.001);
          expect(Math.abs(got.y - want.y)).toBeLessThan(0.001);
        }
      });
    }
  }

  it('a mirrored view puts a point on the other side of the element', () => {
    const layout: ViewLayout = { width: 640, height: 480, fit: 'cover', mirror: true };
    const k: Intrinsics = { fx: 600, fy: 600, cx: 320, cy: 240, width: 640, height: 480 };
    const got = threePixel(k, layout, 1, { x: 100, y: 0, z: 600 });
    expect(got.x).toBeCloseTo(320 - 100, 6);
  });

  it('cover crops and contain letterboxes as CSS object-fit does', () => {
    const cover = imageToView(1280, 720, { width: 390, height: 844, fit: 'cover', mirror: false });
    expect(cover.scaleX).toBeCloseTo(844 / 720, 12);
    expect(cover.offsetY).toBeCloseTo(0, 12);
    expect(cover.offsetX).toBeCloseTo((390 - 1280 * (844 / 720)) / 2, 12);
    const contain = imageToView(1280, 720, { width: 600, height: 600, fit: 'contain', mirror: false });
    expect(contain.scaleX).toBeCloseTo(600 / 1280, 12);
    expect(contain.offsetY).toBeCloseTo((600 - 720 * (600 / 1280)) / 2, 12);
  });

  it('view and image coordinates round-trip', () => {
    const map = imageToView(1280, 720, { width: 390, height: 844, fit: 'cover', mirror: true });
    const back = viewPointToImage(map, imagePointToView(map, { x: 123.4, y: 567.8 }));
    expect(back.x).toBeCloseTo(123.4, 9);
    expect(back.y).toBeCloseTo(567.8, 9);
  });
});
