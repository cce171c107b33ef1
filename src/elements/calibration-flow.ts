/**
 * The hand-wave calibration flow inside <tryon-viewer>: an overlay that tells the shopper what to do,
 * draws the tracked hand, shows which tilts are covered and the focal length's uncertainty, and can be
 * cancelled. Frames are judged by calibration/capture.ts; the solver (calibration/solve-intrinsics.ts, a
 * lazily loaded chunk) re-runs as views accumulate until fx's standard deviation is below the target.
 */
import { TryOnError } from '../core/errors.js';
import type { FrameState } from '../core/frame-state.js';
import { imagePointToView, imageToView, type ViewLayout } from '../math/projection.js';
import type { Vec2 } from '../math/types.js';
import type { CalibrationCapture, FrameVerdict, TiltDirection } from '../calibration/capture.js';
import type { IntrinsicsSolution, SolveIntrinsicsOptions } from '../calibration/solve-intrinsics.js';

export interface CalibrateOptions {
  /** Stop when fxStd / fx falls below this (default 0.01, i.e. 1 %). */
  targetRelativeStd?: number;
  /** Give up after this many milliseconds (default 120000) with `calibration-timeout`. */
  timeoutMs?: number;
  /** Views needed before the first solve (default 12). */
  minViews?: number;
  /** Cancels the flow (rejects with `aborted`). */
  signal?: AbortSignal;
  /** Called on every tracked frame with the flow's progress. */
  onProgress?: (progress: CalibrationProgress) => void;
  /** Passed to `solveIntrinsics` (method, thresholds). */
  solver?: SolveIntrinsicsOptions;
  /**
   * URL of dist/calibration-worker.js, where the solves run (default: beside the SDK module); null solves on
   * the main thread. A worker that cannot load falls back to the main thread by itself.
   */
  workerUrl?: string | null;
  /** Store the result for this camera (default true). */
  store?: boolean;
}

export interface CalibrationProgress {
  acceptedViews: number;
  lastVerdict: FrameVerdict;
  coverage: Record<TiltDirection, number>;
  nextDirection: TiltDirection;
  /** Latest solve, when there is one. */
  fx?: number;
  relativeStd?: number;
  rejections: Record<string, number>;
}

export interface CalibrationResult extends IntrinsicsSolution {
  width: number;
  height: number;
  /** fxStd / fx. */
  relativeStd: number;
  calibratedAt: string;
}

const BONES: readonly [number, number][] = [
  [0, 1], [1, 2], [2, 3], [3, 4], [0, 5], [5, 6], [6, 7], [7, 8], [5, 9], [9, 10], [10, 11], [11, 12],
  [9, 13], [13, 14], [14, 15], [15, 16], [13, 17], [17, 18], [18, 19], [19, 20], [0, 17],
];

const PROMPTS: Record<TiltDirection, string> = {
  left: 'Turn your open hand slowly to the left',
  right: 'Turn your open hand slowly to the right',
  up: 'Tilt your fingertips slowly away from you',
  down: 'Tilt your fingertips slowly towards you',
};

const REASONS: Record<string, string> = {
  'no-hand': 'no hand in view',
  'low-confidence': 'the hand was unclear',
  'not-open': 'fingers not spread',
  'not-flat': 'hand not flat',
  'motion-blur': 'moving too fast',
  'too-similar': 'same view as before',
};

export interface FlowHost {
  container: HTMLElement;
  /** Subscribes to processed frames; returns the unsubscribe function. */
  onFrame(listener: (frame: FrameState) => void): () => void;
  layout(): ViewLayout;
}

/** Runs one calibration; resolves with the solution for the source's resolution. */
export async function runCalibrationFlow(host: FlowHost, options: CalibrateOptions = {}): Promise<CalibrationResult> {
  const [{ CalibrationCapture: Capture }, { SolverClient }] = await Promise.all([
    import('../calibration/capture.js'),
    import('../calibration/solver-client.js'),
  ]);
  // Solves run in dist/calibration-worker.js (beside the SDK) so the preview and overlay keep moving.
  const solver = new SolverClient(options.workerUrl === undefined ? new URL('./calibration-worker.js', import.meta.url).href : options.workerUrl);
  const target = options.targetRelativeStd ?? 0.01;
  const minViews = options.minViews ?? 12;
  const capture: CalibrationCapture = new Capture();
  const ui = buildOverlay(host.container);
  return new Promise<CalibrationResult>((resolve, reject) => {
    let solving = false;
    let best: (IntrinsicsSolution & { relativeStd: number }) | null = null;
    let solvedAt = 0;
    let size: { width: number; height: number } | null = null;
    let lastError: TryOnError | null = null;
    const finish = (error: TryOnError | null, result?: CalibrationResult) => {
      unsubscribe();
      solver.dispose();
      clearTimeout(timer);
      options.signal?.removeEventListener('abort', onAbort);
      ui.remove();
      if (error) reject(error);
      else resolve(result!);
    };
    const onAbort = () => finish(new TryOnError('aborted', 'Calibration was cancelled.'));
    options.signal?.addEventListener('abort', onAbort);
    ui.cancel.addEventListener('click', onAbort);
    const timer = setTimeout(() => {
      const counts = capture.rejections();
      const top = Object.entries(counts).sort((a, b) => b[1] - a[1]).slice(0, 3).map(([r, n]) => `${REASONS[r] ?? r} (${n} frames)`).join(', ');
      const where = best ? `the focal length is still uncertain by ${(best.relativeStd * 100).toFixed(1)} % (target ${(target * 100).toFixed(0)} %)` : lastError ? lastError.message : `only ${capture.views.length} usable views`;
      finish(new TryOnError('calibration-timeout', `Calibration could not converge: ${where}. Most frames were rejected because: ${top || 'none'}. Try brighter light, hold the hand 25-50 cm away with fingers spread, and tilt it in every direction.`));
    }, options.timeoutMs ?? 120000);
    const unsubscribe = host.onFrame((frame) => {
      size = frame.imageSize;
      const hand = frame.hands[0];
      const verdict = capture.observe(
        hand
          ? {
              landmarks: hand.landmarks,
              worldLandmarks: hand.worldLandmarks.map((p) => ({ x: p.x / 1000, y: p.y / 1000, z: p.z / 1000 })),
              score: hand.score,
              time: frame.time,
              ...(hand.image ? { image: hand.image } : {}),
            }
          : null,
      );
      ui.draw(hand?.landmarks ?? null, frame.imageSize, host.layout(), verdict.accepted);
      const views = capture.views;
      const progress: CalibrationProgress = {
        acceptedViews: views.length,
        lastVerdict: verdict,
        coverage: capture.coverage(),
        nextDirection: capture.nextDirection(),
        rejections: capture.rejections() as Record<string, number>,
      };
      if (best) {
        progress.fx = best.fx;
        progress.relativeStd = best.relativeStd;
      }
      ui.update(progress, verdict, minViews, target);
      options.onProgress?.(progress);
      // Re-solve every 3 new views at first, then every 10 % more views (a solve costs ~5 ms per view).
      if (!solving && views.length >= minViews && views.length >= solvedAt + Math.max(3, Math.round(solvedAt / 10))) {
        solving = true;
        solvedAt = views.length;
        const imageSize = size;
        solver
          .solve(views, imageSize, options.solver)
          .then((solution) => {
            const relativeStd = solution.fxStd / solution.fx;
            if (!best || relativeStd < best.relativeStd) best = { ...solution, relativeStd };
            if (relativeStd < target) {
              finish(null, { ...solution, width: imageSize.width, height: imageSize.height, relativeStd, calibratedAt: new Date().toISOString() });
            }
          })
          .catch((error: unknown) => {
            lastError = error instanceof TryOnError ? error : new TryOnError('calibration-degenerate', String(error));
          })
          .finally(() => {
            solving = false;
          });
      }
    });
  });
}

function buildOverlay(container: HTMLElement) {
  const doc = container.ownerDocument;
  const canvas = doc.createElement('canvas');
  canvas.setAttribute('part', 'calibration-hand');
  canvas.style.cssText = 'position:absolute;inset:0;width:100%;height:100%;pointer-events:none';
  const panel = doc.createElement('div');
  panel.setAttribute('part', 'calibration-panel');
  panel.style.cssText = 'position:absolute;left:0;right:0;bottom:0;padding:0.8em 1em;background:var(--tryon-overlay-background,rgba(0,0,0,.72));display:grid;gap:0.4em';
  panel.innerHTML = `
    <strong class="prompt" part="calibration-prompt">Hold up one open hand, fingers spread, 25-50 cm from the camera</strong>
    <div class="tilts" part="calibration-tilts" aria-label="Tilts covered">
      <span data-dir="left">◀ left</span> <span data-dir="up">▲ away</span> <span data-dir="down">▼ towards</span> <span data-dir="right">right ▶</span>
    </div>
    <progress max="1" value="0" part="calibration-progress"></progress>
    <span class="status" part="calibration-status" aria-live="polite"></span>
    <button type="button" part="calibration-cancel">Cancel</button>`;
  container.replaceChildren(canvas, panel);
  const ctx = canvas.getContext('2d');
  const q = <T extends Element>(s: string) => panel.querySelector<T>(s)!;
  return {
    cancel: q<HTMLButtonElement>('button'),
    remove: () => container.replaceChildren(),
    draw(points: readonly Vec2[] | null, image: { width: number; height: number }, layout: ViewLayout, accepted: boolean) {
      if (!ctx) return;
      const dpr = globalThis.devicePixelRatio || 1;
      canvas.width = Math.round(layout.width * dpr);
      canvas.height = Math.round(layout.height * dpr);
      ctx.setTransform(dpr, 0, 0, dpr, 0, 0);
      ctx.clearRect(0, 0, layout.width, layout.height);
      if (!points) return;
      const map = imageToView(image.width, image.height, layout);
      const v = points.map((p) => imagePointToView(map, p));
      ctx.strokeStyle = accepted ? '#3ddc84' : '#ffd166';
      ctx.lineWidth = 3;
      ctx.beginPath();
      for (const [a, b] of BONES) { ctx.moveTo(v[a]!.x, v[a]!.y); ctx.lineTo(v[b]!.x, v[b]!.y); }
      ctx.stroke();
    },
    update(p: CalibrationProgress, verdict: FrameVerdict, minViews: number, target: number) {
      const prompt = q<HTMLElement>('.prompt');
      if (!verdict.accepted && verdict.reason === 'no-hand') prompt.textContent = 'Hold up one open hand, fingers spread, 25-50 cm from the camera';
      else if (verdict.reason === 'not-open' || verdict.reason === 'not-flat') prompt.textContent = 'Spread your fingers and keep the hand flat';
      else if (verdict.reason === 'motion-blur') prompt.textContent = 'A little slower';
      else prompt.textContent = PROMPTS[p.nextDirection];
      for (const el of panel.querySelectorAll<HTMLElement>('[data-dir]')) {
        el.style.opacity = p.coverage[el.dataset.dir as TiltDirection] > 0 ? '1' : '0.4';
      }
      const progress = q<HTMLProgressElement>('progress');
      progress.value = p.relativeStd ? Math.min(1, target / p.relativeStd) : Math.min(0.5, p.acceptedViews / minViews / 2);
      q<HTMLElement>('.status').textContent =
        `${p.acceptedViews} views` + (p.fx ? ` · f ${p.fx.toFixed(0)} px ± ${((p.relativeStd ?? 0) * 100).toFixed(1)} %` : '') +
        (!verdict.accepted && verdict.reason ? ` · ${REASONS[verdict.reason]}` : '');
    },
  };
}
