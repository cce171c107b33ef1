/**
 * The host's fixed-rate stepper (src/physics/fixed-step.ts): the same steps from a 30 Hz and a 60 Hz
 * display, a bounded number after a stall, and simulation time that follows display time.
 */
import { FixedStepper } from '../../src/physics/fixed-step.js';

function drive(stepper: FixedStepper, frameSeconds: number, totalSeconds: number): { steps: number; simulated: number } {
  let steps = 0;
  let simulated = 0;
  const frames = Math.round(totalSeconds / frameSeconds);
  for (let i = 0; i < frames; i++) {
    steps += stepper.advance(frameSeconds, (dt) => {
      simulated += dt;
    });
  }
  return { steps, simulated };
}

describe('FixedStepper', () => {
  it('gives 30 Hz and 60 Hz display clocks the same number of 1/60 s steps over 2 s (within 1)', () => {
    const at30 = drive(new FixedStepper(1 / 60, 5), 1 / 30, 2);
    const at60 = drive(new FixedStepper(1 / 60, 5), 1 / 60, 2);
    expect(Math.abs(at30.steps - at60.steps)).toBeLessThanOrEqual(1);
    // ... and both follow the display clock: 2 s are 120 steps (within one).
    expect(Math.abs(at60.steps - 120)).toBeLessThanOrEqual(1);
    expect(Math.abs(at30.steps - 120)).toBeLessThanOrEqual(1);
    expect(at30.simulated).toBeCloseTo(at30.steps / 60, 12);
  });

  it('follows an irregular display clock (jittered 40-60 Hz frames) without drift', () => {
    const stepper = new FixedStepper(1 / 60, 5);
    let t = 0;
    let steps = 0;
    let seed = 7;
    for (let i = 0; i < 500; i++) {
      seed = (seed * 1103515245 + 12345) % 2 ** 31;
      const frame = 1 / 60 + (seed / 2 ** 31) * (1 / 40 - 1 / 60);
      t += frame;
      steps += stepper.advance(frame, () => {});
    }
    expect(Math.abs(steps - t * 60)).toBeLessThanOrEqual(1);
  });

  it('runs at most maxSteps after a 1 s stall, then continues in real time', () => {
    const stepper = new FixedStepper(1 / 60, 5);
    const dts: number[] = [];
    expect(stepper.advance(1, (dt) => dts.push(dt))).toBe(5);
    expect(dts).toEqual([1 / 60, 1 / 60, 1 / 60, 1 / 60, 1 / 60]);
    // the backlog was dropped: the next frame steps once, not the 55 steps of the stall
    expect(stepper.advance(1 / 60, () => {})).toBe(1);
    expect(stepper.alpha).toBeLessThan(1e-6);
  });

  it('keeps a partial step for the next frame (alpha) and steps nothing for a zero, negative or NaN frame', () => {
    const stepper = new FixedStepper(0.01, 3);
    expect(stepper.advance(0.004, () => {})).toBe(0);
    expect(stepper.alpha).toBeCloseTo(0.4, 9);
    expect(stepper.advance(0.007, () => {})).toBe(1);
    expect(stepper.alpha).toBeCloseTo(0.1, 9);
    expect(stepper.advance(0, () => {})).toBe(0);
    expect(stepper.advance(-1, () => {})).toBe(0);
    expect(stepper.advance(Number.NaN, () => {})).toBe(0);
    expect(stepper.alpha).toBeCloseTo(0.1, 9);
    stepper.reset();
    expect(stepper.alpha).toBe(0);
  });

  it('rejects a non-positive step and a maxSteps below 1', () => {
    expect(() => new FixedStepper(0)).toThrow(RangeError);
    expect(() => new FixedStepper(1 / 60, 0)).toThrow(RangeError);
    expect(() => new FixedStepper(1 / 60, 2.5)).toThrow(RangeError);
    expect(new FixedStepper().stepSeconds).toBeCloseTo(1 / 60, 15);
    expect(new FixedStepper().maxSteps).toBe(5);
  });
});
