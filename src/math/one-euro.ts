/**
 * One Euro filter (Casiez, Roussel, Vogel 2012): a low-pass filter whose cut-off rises with speed, so a
 * still head does not jitter and a moving one does not lag. One instance filters a vector of values.
 */
export interface OneEuroOptions {
  /** Cut-off frequency at rest, Hz (default 1.2). Lower: less jitter, more lag. */
  minCutoff?: number;
  /** Speed coefficient (default 0.02). Higher: less lag when moving. */
  beta?: number;
  /** Cut-off for the derivative, Hz (default 1). */
  derivativeCutoff?: number;
}

const alpha = (cutoff: number, dt: number) => {
  const tau = 1 / (2 * Math.PI * cutoff);
  return 1 / (1 + tau / dt);
};

export class OneEuroFilter {
  private readonly minCutoff: number;
  private readonly beta: number;
  private readonly dCutoff: number;
  private x: Float64Array | null = null;
  private dx: Float64Array | null = null;
  private lastTime = 0;

  constructor(options: OneEuroOptions = {}) {
    this.minCutoff = options.minCutoff ?? 1.2;
    this.beta = options.beta ?? 0.02;
    this.dCutoff = options.derivativeCutoff ?? 1;
  }

  reset(): void {
    this.x = null;
    this.dx = null;
  }

  /** Filters `values` observed at `timeMs`; returns the filtered values (a new array). */
  filter(values: ArrayLike<number>, timeMs: number): Float64Array {
    const n = values.length;
    const x = this.x;
    const dx = this.dx;
    // First sample, a changed size or time going backwards: restart from this sample.
    if (!x || !dx || x.length !== n || timeMs < this.lastTime) {
      this.x = Float64Array.from(values as ArrayLike<number>);
      this.dx = new Float64Array(n);
      this.lastTime = timeMs;
      return Float64Array.from(this.x);
    }
    if (timeMs === this.lastTime) return Float64Array.from(x);
    const dt = (timeMs - this.lastTime) / 1000;
    this.lastTime = timeMs;
    const ad = alpha(this.dCutoff, dt);
    for (let i = 0; i < n; i++) {
      const prev = x[i]!;
      const dHat = dx[i]! + ad * ((values[i]! - prev) / dt - dx[i]!);
      dx[i] = dHat;
      x[i] = prev + alpha(this.minCutoff + this.beta * Math.abs(dHat), dt) * (values[i]! - prev);
    }
    return Float64Array.from(x);
  }
}
