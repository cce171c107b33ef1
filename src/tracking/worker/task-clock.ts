/**
 * The timestamps the worker gives MediaPipe's VIDEO-mode tasks: one clock for all of them, increasing for
 * the worker's whole life. A still photo's frames are STILL_FRAME_MS apart on it (protocol.ts says why);
 * live frames keep their own spacing, shifted past the last timestamp when the still clock ran ahead.
 */
import { STILL_FRAME_MS, type TrackerFrame } from '../protocol.js';

export class TaskClock {
  private last = 0;
  /** Added to live frames' own timestamps once a still photo's clock ran ahead of them. */
  private offset = 0;

  next(frame: Pick<TrackerFrame, 'timestamp' | 'still'>): number {
    let t: number;
    if (frame.still) {
      t = this.last + STILL_FRAME_MS;
    } else {
      t = Math.round(frame.timestamp) + this.offset;
      if (t <= this.last) {
        this.offset += this.last + 1 - t;
        t = this.last + 1;
      }
    }
    this.last = t;
    return t;
  }
}
