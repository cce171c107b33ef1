/**
 * The frame loop: one callback per display frame on an injectable clock, with the time since the last one.
 * The session hangs tracking, physics steps and rendering on it.
 */
import type { FrameClock } from './clock.js';

export class FrameLoop {
  private handle = 0;
  private running = false;
  private last: number | null = null;

  constructor(private readonly clock: FrameClock, private readonly onFrame: (now: number, elapsedSeconds: number) => void) {}

  get isRunning(): boolean {
    return this.running;
  }

  start(): void {
    if (this.running) return;
    this.running = true;
    this.last = null;
    const loop = () => {
      if (!this.running) return;
      this.handle = this.clock.request(loop);
      const now = this.clock.now();
      const elapsed = this.last === null ? 0 : Math.max(0, now - this.last) / 1000;
      this.last = now;
      this.onFrame(now, elapsed);
    };
    this.handle = this.clock.request(loop);
  }

  stop(): void {
    this.running = false;
    this.clock.cancel(this.handle);
  }
}
