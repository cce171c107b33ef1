// Main-thread side of helpers/face-landmarker-worker.js: start a worker, send a message, await the answer.
export const FACE_WORKER_URL = new URL('./face-landmarker-worker.js', import.meta.url).href;

export function startFaceWorker({ module = false } = {}) {
  const worker = new Worker(FACE_WORKER_URL, module ? { type: 'module' } : undefined);
  const errors = [];
  worker.addEventListener('error', (e) => errors.push(e.message ?? 'worker error'));
  const request = (msg, transfer = [], timeoutMs = 90_000) =>
    new Promise((resolve, reject) => {
      const timer = setTimeout(() => reject(new Error(`worker: no answer to ${msg.type} in ${timeoutMs} ms ${errors.join('; ')}`)), timeoutMs);
      worker.addEventListener(
        'message',
        ({ data }) => {
          clearTimeout(timer);
          resolve(data);
        },
        { once: true },
      );
      worker.postMessage(msg, transfer);
    });
  return { worker, request, errors, terminate: () => worker.terminate() };
}
