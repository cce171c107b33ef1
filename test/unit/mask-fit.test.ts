/** Mask size logic: the face breadth measured from the landmarks, the fitting width, verdicts and the recommended size. */
import { canonicalFace } from '../../src/plugin.js';
import { coveredHalfArc, faceWidthRelativeError, fittingWidth, maskFitAdvice, measureFaceWidth, MASK_FIT_TOLERANCE, PRIOR_FOCAL_LOG_SD, yawDeg } from '../../src/items/mask/fit.js';
import { validateMask } from '../../src/items/mask/spec.js';
import type { FaceState } from '../../src/core/frame-state.js';

const K = { fx: 900, fy: 900, cx: 320, cy: 240, width: 640, height: 480 };

/**
 * The canonical face scaled by `scale` and turned by `yaw` degrees about its vertical axis, 500 mm from a
 * pinhole camera; the landmarks are the projections of its points (so the true breadth at 234-454 is
 * 153.2 x scale).
 */
function face(scale: number, yaw = 0): FaceState {
  const c = Math.cos((yaw * Math.PI) / 180), s = Math.sin((yaw * Math.PI) / 180);
  // Model (x left, y up, z out) to camera (x right, y down, z forward), facing the camera, then yawed.
  const rotation = [c, 0, -s, 0, -1, 0, -s, 0, -c];
  const t = { x: 0, y: 0, z: 500 };
  const points = canonicalFace().slice(0, 468).map((p) => {
    const x = p.x * scale, y = p.y * scale, z = p.z * scale;
    return { x: rotation[0]! * x + rotation[1]! * y + rotation[2]! * z + t.x, y: rotation[3]! * x + rotation[4]! * y + rotation[5]! * z + t.y, z: rotation[6]! * x + rotation[7]! * y + rotation[8]! * z + t.z };
  });
  const landmarks = [...points.map((p) => ({ x: (K.fx * p.x) / p.z + K.cx, y: (K.fy * p.y) / p.z + K.cy })), ...Array.from({ length: 10 }, () => ({ x: 0, y: 0 }))];
  return { landmarks, points, pose: { rotation, translation: t }, modelScale: scale, irisLeft: t, irisRight: t, score: 1 };
}

const product = validateMask({ type: 'mask', id: 'm', sizes: [{ id: 'child' }, { id: 'S' }, { id: 'M' }, { id: 'L' }] });
const size = (id: string) => product.sizes.find((s) => s.id === id)!;
const prior = 0.05;
const iris = 0;

describe('mask fit', () => {
  it('measures the face breadth at the ears from the landmarks (canonical: 153.2 mm)', () => {
    expect(measureFaceWidth(face(1), K)).toBeCloseTo(153.2, 0);
    expect(measureFaceWidth(face(0.9), K)).toBeCloseTo(137.9, 0);
    expect(measureFaceWidth(face(1, 15), K)).toBeCloseTo(153.2, 0);
    expect(Math.abs(yawDeg(face(1, 15)))).toBeCloseTo(15, 1);
  });

  it('gives no breadth when the head is turned past 25 degrees', () => {
    expect(measureFaceWidth(face(1, 35), K)).toBeNull();
  });

  it('the breadth follows the landmarks: the outline points drawn 10 px apart widen the face', () => {
    const f = face(1);
    const lm = f.landmarks.map((p) => ({ ...p }));
    lm[234]!.x -= 5;
    lm[454]!.x += 5;
    const wider = measureFaceWidth({ ...f, landmarks: lm }, K)!;
    // 10 px at the outline's depth (about 524 mm) and fx 900: 5.8 mm.
    expect(wider - 153.2).toBeCloseTo((10 * f.points[234]!.z) / K.fx, 0);
  });

  it('M fits the average face; the fitting width scales with the face', () => {
    expect(fittingWidth(153.2)).toBeCloseTo(175, 6);
    expect(fittingWidth(127)).toBeCloseTo(145.1, 1);
    const a = maskFitAdvice(153.2, iris, size('M'), product.sizes);
    expect([a.fit, a.recommendedSize]).toEqual(['good', 'M']);
  });

  it('a child mask on an adult face is small, an L on a child\'s face large, each recommending its own', () => {
    expect(maskFitAdvice(153.2, iris, size('child'), product.sizes)).toMatchObject({ fit: 'small', recommendedSize: 'M' });
    expect(maskFitAdvice(125, iris, size('L'), product.sizes)).toMatchObject({ fit: 'large', recommendedSize: 'child' });
    expect(maskFitAdvice(125, iris, size('L'), product.sizes).advice).toMatch(/too large.*try Child/);
  });

  it('gives a verdict only beyond the tolerance and the scale\'s uncertainty', () => {
    // S (160) on a face that takes 160 + 7.5 + 1: small with an exact scale, good with the 5 % prior (8.4 mm more).
    const face = (160 + MASK_FIT_TOLERANCE + 1) / fittingWidth(1);
    expect(maskFitAdvice(face, iris, size('S'), product.sizes).fit).toBe('small');
    expect(maskFitAdvice(face, prior, size('S'), product.sizes).fit).toBe('good');
  });

  it('the breadth\'s error adds the focal length\'s with prior intrinsics', () => {
    const f = face(1);
    const scale = { source: 'iris' as const, expectedError: 0.043 };
    expect(faceWidthRelativeError({ scale, intrinsicsSource: 'calibrated' }, f)).toBeCloseTo(0.043, 6);
    // The outline (234/454 at canonical z -24.4) lies 24.4 mm behind this synthetic face's irises (at its origin, 500 mm).
    const contour = f.points[234]!.z, irisZ = 500;
    expect(contour).toBeCloseTo(524.4, 1);
    const focal = (PRIOR_FOCAL_LOG_SD * (contour - irisZ)) / contour;
    expect(faceWidthRelativeError({ scale, intrinsicsSource: 'prior' }, f)).toBeCloseTo(Math.hypot(0.043, focal), 6);
  });

  it('a too-small mask covers less of the face: the covered half arc scales with width over breadth', () => {
    expect(coveredHalfArc(175, 153.2)).toBeCloseTo(87.5, 6);
    expect(coveredHalfArc(145, 153.2)).toBeLessThan(coveredHalfArc(175, 153.2));
    expect(coveredHalfArc(175, 170)).toBeLessThan(coveredHalfArc(175, 153.2));
  });
});
