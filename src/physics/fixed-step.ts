/**
 * Fixed-rate stepping for a variable display clock: display time goes into an accumulator and leaves it in
 * whole steps of `stepSeconds`, so a 30 Hz and a 60 Hz display (or a dropped frame) drive the simulation
 * through the same steps. After a stall (a background tab, a slow frame) at most `maxSteps` steps run and the
 * rest of the backlog is dropped: the simulation skips ahead instead of spiralling (each late frame running
 * more steps, which makes it later still). Pure; no engine, no DOM.
 */

/** Accumulator slack: display clocks that are exact multiples of the step (1/30 = 2 x 1/60) in floating point. */
const EPS = 1e-9;

export class FixedStepper {
  readonly stepSeconds: number;
  readonly maxSteps: number;
  private accumulator = 0;

  constructor(stepSeconds = 1 / 60, maxSteps = 5) {
    if (!(stepSeconds > 0) || !Number.isFinite(stepSeconds)) throw new RangeError(`FixedStepper: stepSeconds must be > 0 (got ${stepSeconds})`);
    if (!Number.isInteger(maxSteps) || maxSteps < 1) throw new RangeError(`FixedStepper: maxSteps must be an integer >= 1 (got ${maxSteps})`);
    this.stepSeconds = stepSeconds;
    this.maxSteps = maxSteps;
  }

  /**
   * Adds `elapsedSeconds` of display time and calls `step(stepSeconds)` once per whole step it covers, at
   * most `maxSteps` times. Returns how many steps ran. Negative, NaN or infinite elapsed times add nothing
   * (a clock that went backwards); a backlog beyond `maxSteps` steps is dropped.
   */
  advance(elapsedSeconds: number, step: (dt: number) => void): number {
    if (Number.isFinite(elapsedSeconds) && elapsedSeconds > 0) this.accumulator += elapsedSeconds;
    const cap = this.maxSteps * this.stepSeconds;
    if (this.accumulator > cap) this.accumulator = cap;
    let steps = 0;
    while (steps < this.maxSteps && this.accumulator + EPS * this.stepSeconds >= this.stepSeconds) {
      this.accumulator = Math.max(0, this.accumulator - this.stepSeconds);
      steps++;
      step(this.stepSeconds);
    }
    return steps;
  }

  /** The display time not yet stepped, as a fraction of a step in [0, 1) (for interpolating a render). */
  get alpha(): number {
    return Math.min(this.accumulator / this.stepSeconds, 1);
  }

  /** Drops the accumulated time (after a pause or a remount). */
  reset(): void {
    this.accumulator = 0;
  }
}
