/**
 * The clock the frame loop runs on. In a page it is the display's (requestAnimationFrame and
 * performance.now()); tests inject a fake one and advance it by hand, so what a mounted item sees frame by
 * frame is reproducible.
 */
export interface FrameClock {
  /** Monotonic milliseconds. */
  now(): number;
  /** Calls `callback` before the next repaint; returns a handle for `cancel`. */
  request(callback: () => void): number;
  cancel(handle: number): void;
}

/** The display's clock: requestAnimationFrame and performance.now(). Touches `window` only when called. */
export const animationFrameClock: FrameClock = {
  now: () => performance.now(),
  request: (callback) => requestAnimationFrame(() => callback()),
  cancel: (handle) => cancelAnimationFrame(handle),
};
