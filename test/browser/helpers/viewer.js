// Viewer helpers shared by the browser tests that try products on photos.

/**
 * Waits until a still photo's frames have been tracked: `ready(frameState)` holds and the frame state has
 * stopped changing for six polls (1.5 s). Rejects after `timeoutMs` with what was missing.
 */
export async function settle(viewer, { ready = (s) => !!s.face, timeoutMs = 60000 } = {}) {
  const t0 = performance.now();
  let last = null;
  let stable = 0;
  while (performance.now() - t0 < timeoutMs) {
    await new Promise((r) => setTimeout(r, 250));
    const s = viewer.frameState;
    if (s && ready(s) && s.time !== last) { last = s.time; stable = 0; } else if (s && ready(s)) stable++;
    if (stable >= 6) return s;
  }
  const s = viewer.frameState;
  throw new Error(`tracking did not settle (face ${!!s?.face}, hands ${s?.hands.length ?? 0})`);
}
