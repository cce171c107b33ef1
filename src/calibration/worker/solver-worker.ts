/**
 * dist/calibration-worker.js: runs `solveIntrinsics` off the main thread for `viewer.calibrate()`, so the
 * camera preview and the guidance overlay keep moving while a solve (up to a few seconds with landmark
 * refinement at 100+ views) runs. One request at a time per message id; plain data in and out.
 */
import { solveIntrinsics } from '../solve-intrinsics.js';
import type { SolverRequest, SolverResponse } from '../solver-client.js';

interface WorkerScope {
  onmessage: ((event: MessageEvent<SolverRequest>) => void) | null;
  postMessage(message: SolverResponse): void;
}
const scope = self as unknown as WorkerScope;

scope.onmessage = ({ data }) => {
  const { id, views, imageSize, options } = data;
  solveIntrinsics(views, imageSize, options).then(
    (result) => scope.postMessage({ id, ok: true, result }),
    (error: unknown) => {
      const e = error as { code?: string; message?: string } | undefined;
      scope.postMessage({ id, ok: false, code: e?.code ?? 'calibration-degenerate', message: e?.message ?? String(error) });
    },
  );
};
