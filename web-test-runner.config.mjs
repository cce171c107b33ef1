// Real-browser tests (`npm run test:browser`, i.e. `web-test-runner`), run by @web/test-runner in headless
// Chromium through Playwright. Playwright never downloads a browser here: it drives the system Chromium
// (Debian package, /usr/bin/chromium; CHROMIUM_PATH overrides). Run `npm run assets` first (`npm test`
// does, through `pretest`): tests load models, wasm and media from /assets/..., the SDK from /dist/...
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { esbuildPlugin } from '@web/dev-server-esbuild';
import { playwrightLauncher } from '@web/test-runner-playwright';
import { defaultReporter } from '@web/test-runner';
import { timingReporter } from './test/timing-reporter.mjs';
import { readmeSiteMiddleware } from './test/readme-site.mjs';
import { shopifySiteMiddleware } from './test/shopify-site.mjs';
import { reactSiteMiddleware } from './test/react-site.mjs';

const ROOT = dirname(fileURLToPath(import.meta.url));
const executablePath = process.env.CHROMIUM_PATH || '/usr/bin/chromium';
// The fake camera plays this clip (640x480, 30 fps, one face and a thumbs-up hand) to getUserMedia.
const FAKE_CAMERA = join(ROOT, 'assets/media/video/face_thumbsup_dim_640x480_30fps.mjpeg');
const TEN_MINUTES = 10 * 60 * 1000;
// MediaPipe's glog chatter (I/W lines, graph start/stop, XNNPACK notes): hidden; its E (error) lines are kept.
const MEDIAPIPE_NOISE = /^(?:[IW]\d{4} |Graph (?:successfully started|finished closing)|INFO: Created TensorFlow Lite)/;

if (!existsSync(executablePath)) {
  throw new Error(
    `web-test-runner: no Chromium at ${executablePath}. Install it (Debian: apt-get install -y chromium) ` +
      'or set CHROMIUM_PATH to a Chromium/Chrome binary. Browsers downloaded by Playwright are not used.',
  );
}
if (!existsSync(FAKE_CAMERA)) {
  throw new Error(`web-test-runner: ${FAKE_CAMERA} is missing: run \`npm run assets\` first.`);
}

/** Serves /assets-no-segmentation/... as /assets/..., except the segmentation model, which is missing. */
function withoutSegmentationModel(ctx, next) {
  if (!ctx.path.startsWith('/assets-no-segmentation/')) return next();
  if (ctx.path.endsWith('/selfie_segmentation.tflite')) {
    ctx.status = 404;
    return undefined;
  }
  ctx.url = ctx.url.replace('/assets-no-segmentation/', '/assets/');
  return next();
}

export default {
  rootDir: ROOT,
  files: ['test/browser/**/*.test.{js,ts}'],
  nodeResolve: true,
  reporters: [defaultReporter(), timingReporter()],
  // 2-core CI machines; MediaPipe tasks are heavy (wasm compile + model load per test file). Two files at a
  // time in one browser: MediaPipe's wasm runs on one thread, so a second page uses the second core (the
  // whole suite took 1020 s instead of 1483 s one at a time on this machine, the same 178 tests passing).
  concurrency: 2,
  concurrentBrowsers: 1,
  browserStartTimeout: TEN_MINUTES,
  testsStartTimeout: TEN_MINUTES,
  testsFinishTimeout: TEN_MINUTES,
  testFramework: {
    config: { timeout: 120_000 },
  },
  filterBrowserLogs: ({ args }) => !(typeof args[0] === 'string' && MEDIAPIPE_NOISE.test(args[0])),
  // /readme-site/: the README's pages built from the `npm pack` tarball, served untransformed (test/readme-site.mjs).
  // /shopify-site/: the Shopify app block rendered with liquidjs (test/shopify-site.mjs).
  // /react-site/: the React examples bundled with esbuild, React 18 and 19 (test/react-site.mjs).
  // /assets-no-segmentation/: /assets/ without the selfie segmentation model (404), for the watch's fallback.
  middleware: [readmeSiteMiddleware(ROOT), shopifySiteMiddleware(ROOT), reactSiteMiddleware(ROOT), withoutSegmentationModel],
  plugins: [esbuildPlugin({ ts: true, target: 'es2022' })],
  browsers: [
    playwrightLauncher({
      product: 'chromium',
      launchOptions: {
        executablePath,
        headless: true,
        args: [
          // root in a container; no GPU; a closed network (without these Chromium floods it with retries)
          '--no-sandbox',
          '--disable-gpu',
          '--disable-quic',
          '--no-first-run',
          '--disable-background-networking',
          '--disable-component-update',
          '--disable-sync',
          // WebGL/WebGL2 through SwiftShader (MediaPipe's CPU delegate still opens a WebGL2 context)
          '--use-angle=swiftshader',
          '--enable-unsafe-swiftshader',
          // fake camera: getUserMedia plays FAKE_CAMERA, no permission prompt
          '--use-fake-device-for-media-stream',
          '--use-fake-ui-for-media-stream',
          `--use-file-for-fake-video-capture=${FAKE_CAMERA}`,
        ],
      },
    }),
  ],
};
