// Shared by scripts/record-landmarks.mjs and scripts/bench.mjs: the repository's static server
// (scripts/serve.mjs on a free port) and headless system Chromium through playwright-core, with SwiftShader
// WebGL and the fake camera playing the repository's 640x480 clip. See ../shared/TOOLCHAIN.md.
import { spawn } from 'node:child_process';
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { gzipSync } from 'node:zlib';
import { chromium } from 'playwright-core';

export const REPO = resolve(dirname(fileURLToPath(import.meta.url)), '..');
export const FAKE_CAMERA = join(REPO, 'assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg');
const CHROMIUM = process.env.CHROMIUM_PATH || '/usr/bin/chromium';

/**
 * The dist chunks an entry (a file name in dist/, e.g. 'hat.js') pulls in, itself included: its static and
 * dynamic relative imports, transitively. Used by the benches' download figures.
 */
export function chunks(entry, seen = new Set()) {
  if (seen.has(entry)) return seen;
  seen.add(entry);
  const text = readFileSync(join(REPO, 'dist', entry), 'utf8');
  for (const m of text.matchAll(/(?:from\s*|import\s*\(\s*)['"]\.\/([^'"]+\.js)['"]/g)) chunks(m[1], seen);
  return seen;
}

/**
 * The download a dist entry adds when first used: gzip -9 bytes of each chunk it pulls in that the plugin
 * entry does not (an item's own code). Empty when dist/<entry> is missing (run `npx rollup -c`).
 */
export function ownChunksGzip(entry) {
  if (!existsSync(join(REPO, 'dist', entry))) return [];
  const shared = chunks('plugin.js');
  return [...chunks(entry)].filter((c) => !shared.has(c)).map((chunk) => ({ chunk, bytes: gzipSync(readFileSync(join(REPO, 'dist', chunk)), { level: 9 }).length }));
}

/** Median and p95 ms of `runs` calls of `fn` after `warmup` untimed ones (the Node benches' timer). */
export function timeRuns(fn, runs, warmup = 20) {
  for (let i = 0; i < warmup; i++) fn();
  const ms = [];
  for (let i = 0; i < runs; i++) {
    const t0 = process.hrtime.bigint();
    fn();
    ms.push(Number(process.hrtime.bigint() - t0) / 1e6);
  }
  ms.sort((a, b) => a - b);
  return { median: ms[Math.floor(ms.length / 2)], p95: ms[Math.min(ms.length - 1, Math.floor(0.95 * ms.length))] };
}

/** Starts scripts/serve.mjs on a free port; resolves { origin, close }. */
export function startServer() {
  return new Promise((resolveStart, reject) => {
    const child = spawn(process.execPath, [join(REPO, 'scripts/serve.mjs')], {
      env: { ...process.env, PORT: '0', HOST: '127.0.0.1' },
      stdio: ['ignore', 'pipe', 'inherit'],
    });
    let buffer = '';
    const timer = setTimeout(() => reject(new Error('serve.mjs did not start within 10 s')), 10000);
    child.stdout.on('data', (chunk) => {
      buffer += chunk;
      const m = /http:\/\/([\d.]+):(\d+)\//.exec(buffer);
      if (m) {
        clearTimeout(timer);
        child.stdout.removeAllListeners('data');
        child.stdout.resume();
        resolveStart({ origin: `http://${m[1]}:${m[2]}`, close: () => child.kill('SIGTERM') });
      }
    });
    child.on('exit', (code) => reject(new Error(`serve.mjs exited (${code})`)));
  });
}

/**
 * Headless Chromium and a page on the bench page of the local server. `isolated` adds COOP/COEP headers to
 * every response (through Playwright's router), so the page is cross-origin isolated and performance.now()
 * has 5 us resolution instead of 100 us.
 */
export async function openBenchPage({ isolated = false } = {}) {
  for (const need of [CHROMIUM, FAKE_CAMERA]) {
    if (!existsSync(need)) throw new Error(`${need} is missing (Chromium: apt-get install -y chromium; media: npm run assets)`);
  }
  const server = await startServer();
  const browser = await chromium.launch({
    executablePath: CHROMIUM,
    args: [
      '--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
      '--disable-background-networking', '--disable-component-update', '--disable-sync',
      '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
      '--use-fake-device-for-media-stream', '--use-fake-ui-for-media-stream',
      `--use-file-for-fake-video-capture=${FAKE_CAMERA}`,
    ],
  });
  // Every page in its own browser context (its own window: no background-tab throttling, no shared globals),
  // with the same logging and, when isolated, the same COOP/COEP headers.
  const preparePage = async () => {
    const page = await browser.newPage({ viewport: { width: 800, height: 600 } });
    const quiet = /^(?:[IW]\d{4} |Graph (?:successfully started|finished closing)|INFO: Created TensorFlow Lite|.*GPU stall due to ReadPixels)/;
    page.on('console', (msg) => {
      if (msg.type() === 'error' || process.env.BENCH_VERBOSE) {
        if (!quiet.test(msg.text())) console.error(`[page] ${msg.text()}`);
      }
    });
    if (isolated) {
      await page.route(`${server.origin}/**`, async (route) => {
        const response = await route.fetch();
        await route.fulfill({
          response,
          headers: { ...response.headers(), 'cross-origin-opener-policy': 'same-origin', 'cross-origin-embedder-policy': 'require-corp' },
        });
      });
    }
    page.on('pageerror', (e) => console.error(`[page error] ${e.message}`));
    await page.goto(`${server.origin}/scripts/bench-page.html`);
    return page;
  };
  const page = await preparePage();
  return {
    page,
    origin: server.origin,
    /** Another bench page in the same browser (its own context), for side-by-side runs. */
    newPage: preparePage,
    async close() {
      await browser.close().catch(() => {});
      server.close();
    },
  };
}
