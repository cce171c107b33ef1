import { describe, expect, it } from '@jest/globals';
import { SolverClient } from '../../src/calibration/solver-client.js';
import { solveIntrinsics } from '../../src/calibration/solve-intrinsics.js';
import { syntheticCalibrationSet } from '../synthetic/synthetic-hands.js';

describe('SolverClient (no Worker in Node: solves on the calling thread)', () => {
  const set = syntheticCalibrationSet({ seed: 12 });

  it('gives the same solution as solveIntrinsics', async () => {
    const client = new SolverClient('calibration-worker.js');
    expect(client.usesWorker).toBe(false);
    const a = await client.solve(set.views, set.imageSize);
    const b = await solveIntrinsics(set.views, set.imageSize);
    expect(a.fx).toBe(b.fx);
    client.dispose();
  });

  it('passes solver errors through as TryOnErrors', async () => {
    const client = new SolverClient(null);
    await expect(client.solve(set.views.slice(0, 3), set.imageSize)).rejects.toMatchObject({ code: 'calibration-degenerate' });
  });
});
