import { STILL_FRAME_MS } from '../../src/tracking/protocol.js';
import { TaskClock } from '../../src/tracking/worker/task-clock.js';

describe('the worker\'s task clock', () => {
  it('a still photo\'s frames are STILL_FRAME_MS apart whatever their wall-clock times: the same photo, the same timestamps', () => {
    const run = (times: number[]) => {
      const clock = new TaskClock();
      clock.next({ timestamp: 1000 });
      return times.map((timestamp) => clock.next({ timestamp, still: true }));
    };
    const fast = run([1010, 1020, 1030, 1040]);
    const loaded = run([1200, 1900, 1950, 3100]);
    expect(fast).toEqual([1000 + STILL_FRAME_MS, 1000 + 2 * STILL_FRAME_MS, 1000 + 3 * STILL_FRAME_MS, 1000 + 4 * STILL_FRAME_MS]);
    expect(loaded).toEqual(fast);
  });

  it('live frames keep their own spacing, also after a still clock ran ahead of them, and never go back', () => {
    const clock = new TaskClock();
    expect(clock.next({ timestamp: 500.4 })).toBe(500);
    expect(clock.next({ timestamp: 533.3 })).toBe(533);
    // 30 still frames: the still clock runs 30 steps ahead while only 300 ms pass.
    let t = 0;
    for (let i = 0; i < 30; i++) t = clock.next({ timestamp: 540 + i * 10, still: true });
    expect(t).toBe(533 + 30 * STILL_FRAME_MS);
    // The camera again at 850 ms: just after the still clock, then 33 ms apart as the frames came.
    const a = clock.next({ timestamp: 850 });
    const b = clock.next({ timestamp: 883 });
    const c = clock.next({ timestamp: 916 });
    expect(a).toBe(t + 1);
    expect(b - a).toBe(33);
    expect(c - b).toBe(33);
    // Two frames in the same millisecond still get increasing timestamps.
    expect(clock.next({ timestamp: 916.2 })).toBeGreaterThan(c);
  });
});
