// The calibration solver in its worker (dist/calibration-worker.js), as viewer.calibrate() runs it: same
// result as on the main thread, views with grey images cross intact, and a worker that cannot load falls
// back to the main thread.
import { assert, assertEqual } from './helpers/assert.js';
import { SolverClient } from '/src/calibration/solver-client.ts';
import { solveIntrinsics } from '/src/calibration/solve-intrinsics.ts';
import { syntheticCalibrationSet } from '/test/synthetic/synthetic-hands.ts';

describe('calibration solver worker', function () {
  this.timeout(60000);
  const set = syntheticCalibrationSet({ seed: 7 });

  it('solves in the worker with the main thread result', async () => {
    const client = new SolverClient('/dist/calibration-worker.js');
    assert(client.usesWorker, 'expected the worker to be used');
    const [inWorker, here] = await Promise.all([client.solve(set.views, set.imageSize), solveIntrinsics(set.views, set.imageSize)]);
    assertEqual(inWorker.fx, here.fx, 'fx');
    assertEqual(inWorker.usedViews, here.usedViews, 'usedViews');
    // Rejections cross as TryOnErrors with their code.
    let code = null;
    await client.solve(set.views.slice(0, 3), set.imageSize).catch((e) => (code = e.code));
    assertEqual(code, 'calibration-degenerate', 'error code');
    client.dispose();
  });

  it('carries grey images across (refinement runs in the worker)', async () => {
    // A flat grey image: no texture, so nothing is refined, but the views must arrive with their images.
    const image = { width: 64, height: 64, data: new Uint8Array(64 * 64).fill(128), x0: 0, y0: 0, scale: 1 };
    const client = new SolverClient('/dist/calibration-worker.js');
    const r = await client.solve(set.views.map((v) => ({ ...v, image })), set.imageSize);
    assertEqual(r.refinedLandmarks, 0, 'refinedLandmarks');
    client.dispose();
  });

  it('falls back to the main thread when the worker cannot load', async () => {
    const client = new SolverClient('/dist/no-such-worker.js');
    const r = await client.solve(set.views, set.imageSize);
    const here = await solveIntrinsics(set.views, set.imageSize);
    assertEqual(r.fx, here.fx, 'fx');
    assert(!client.usesWorker, 'the client should have given up on the worker');
  });

  it('rejects solves still in flight with aborted when disposed', async () => {
    const client = new SolverClient('/dist/calibration-worker.js');
    const pending = client.solve(set.views, set.imageSize);
    client.dispose();
    let code = null;
    await pending.catch((e) => (code = e.code));
    assertEqual(code, 'aborted', 'code');
  });
});
