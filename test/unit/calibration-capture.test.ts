import { CalibrationCapture } from '../../src/calibration/capture.js';
import { syntheticCalibrationSet } from '../synthetic/synthetic-hands.js';

const set = syntheticCalibrationSet({ seed: 3, views: 30, width: 640, height: 480 });
const observe = (i: number, time: number, score = 0.95) => ({ ...set.views[i]!, score, time });

describe('CalibrationCapture', () => {
  it('accepts distinct tilted views of an open hand and covers several tilt directions', () => {
    const capture = new CalibrationCapture();
    let accepted = 0;
    set.views.forEach((_, i) => {
      // Each pose is seen twice, 0.5 s apart, as a slow wave would show it.
      if (capture.observe(observe(i, i * 1000)).accepted) accepted++;
      if (capture.observe(observe(i, i * 1000 + 500)).accepted) accepted++;
    });
    // At most one view per pose; poses that repeat an earlier tilt and place are skipped.
    expect(accepted).toBeGreaterThanOrEqual(12);
    expect(accepted).toBeLessThanOrEqual(30);
    expect(capture.views).toHaveLength(accepted);
    const covered = Object.values(capture.coverage()).filter((n) => n > 0).length;
    expect(covered).toBeGreaterThanOrEqual(3);
  });

  it("keeps each accepted frame's grey hand crop with its view (for the solver's landmark refinement)", () => {
    const capture = new CalibrationCapture();
    const crop = (i: number) => ({ width: 2, height: 1, data: new Uint8Array([i, i]), x0: 10, y0: 20, scale: 2 });
    set.views.forEach((_, i) => capture.observe({ ...observe(i, i * 1000), image: crop(i) }));
    expect(capture.views.length).toBeGreaterThan(0);
    for (const v of capture.views) expect(v.image?.data[0]).toBe(set.views.findIndex((s) => s.landmarks[0]!.x === v.landmarks[0]!.x));
    // Without crops, views carry none.
    const bare = new CalibrationCapture();
    set.views.forEach((_, i) => bare.observe(observe(i, i * 1000)));
    expect(bare.views.every((v) => v.image === undefined)).toBe(true);
  });

  it('says why a frame is rejected', () => {
    const capture = new CalibrationCapture();
    expect(capture.observe(null).reason).toBe('no-hand');
    expect(capture.observe(observe(0, 0, 0.3)).reason).toBe('low-confidence');
    expect(capture.observe(observe(0, 100)).accepted).toBe(true);
    expect(capture.observe(observe(0, 200)).reason).toBe('too-similar');
    // A far pose 33 ms later: the landmarks moved faster than a slow wave.
    expect(capture.observe(observe(15, 233)).reason).toBe('motion-blur');
    // A fist: every fingertip folded back onto its knuckle.
    const open = set.views[5]!.worldLandmarks;
    const fist = open.map((p, i) => ([8, 12, 16, 20].includes(i) ? { ...open[i - 3]!, z: open[i - 3]!.z + 0.01 } : p));
    expect(capture.observe({ landmarks: set.views[5]!.landmarks, worldLandmarks: fist, score: 0.95, time: 5000 }).reason).toBe('not-open');
    const rejections = capture.rejections();
    expect(rejections['no-hand']).toBe(1);
    expect(rejections['too-similar']).toBe(1);
  });

  it('asks for the least covered tilt next', () => {
    const capture = new CalibrationCapture();
    capture.observe(observe(0, 0));
    capture.observe(observe(0, 500));
    const coverage = capture.coverage();
    const next = capture.nextDirection();
    expect(coverage[next]).toBe(Math.min(...Object.values(coverage)));
  });
});
