// The React examples (examples/react) bundled with esbuild, for test/browser/react.test.js. Used by
// web-test-runner.config.mjs as a middleware. /react-site/<variant>.html is a page with <div id="root"> and
// the variant's bundle, built once per run on first request:
//   react18-wrapper  examples/react/main-wrapper.tsx with React 18.3.1 (examples/react/react18/node_modules)
//   react19-wrapper  the same entry with React 19 (the repository's react, react-dom)
//   react19-jsx      examples/react/main19.tsx: <tryon-viewer> in JSX, React 19
// 'truesize-tryon', 'truesize-tryon/define' and 'truesize-tryon/react' resolve through this package's own
// "exports" (a package can import itself by name), i.e. to the built dist/ files. The workers are served
// beside the bundle (README: "copy the two workers next to the bundle"). A bundle that holds two copies of
// React, or React of the wrong major version, fails the build.
import { existsSync, readFileSync } from 'node:fs';
import { join, relative } from 'node:path';
import { build } from 'esbuild';

const PREFIX = '/react-site/';
const WORKERS = ['tracking-worker.js', 'calibration-worker.js'];

export const VARIANTS = {
  'react18-wrapper': { entry: 'examples/react/main-wrapper.tsx', react: 'examples/react/react18', major: 18 },
  'react19-wrapper': { entry: 'examples/react/main-wrapper.tsx', react: '.', major: 19 },
  'react19-jsx': { entry: 'examples/react/main19.tsx', react: '.', major: 19 },
};

/** esbuild plugin: react, react-dom (and their subpaths) resolved from `dir`, for every importer. */
const reactFrom = (dir) => ({
  name: 'react-from',
  setup(b) {
    b.onResolve({ filter: /^(react|react-dom|scheduler)(\/.*)?$/ }, (args) => {
      if (args.pluginData?.reactFrom) return undefined;
      return b.resolve(args.path, { kind: args.kind, resolveDir: dir, pluginData: { reactFrom: true } });
    });
  },
});

export async function bundle(root, name) {
  const variant = VARIANTS[name];
  const reactDir = join(root, variant.react);
  const version = JSON.parse(readFileSync(join(reactDir, 'node_modules/react/package.json'), 'utf8')).version;
  if (Number(version.split('.')[0]) !== variant.major) throw new Error(`${name}: React ${version} in ${reactDir}, expected ${variant.major}`);
  for (const f of ['dist/index.js', 'dist/define.js', 'dist/react.js', ...WORKERS.map((w) => `dist/${w}`)]) {
    if (!existsSync(join(root, f))) throw new Error(`${f} is missing: build first (npx rollup -c)`);
  }
  const t0 = performance.now();
  const result = await build({
    absWorkingDir: root,
    entryPoints: [variant.entry],
    bundle: true,
    format: 'esm',
    target: 'es2022',
    jsx: 'automatic',
    // Not examples/react/tsconfig.json: its `paths` point the SDK at src/ for type-checking; a shop's
    // bundle takes the package (exports -> dist/).
    tsconfig: 'tsconfig.json',
    write: false,
    metafile: true,
    logLevel: 'silent',
    define: { 'process.env.NODE_ENV': '"development"' },
    // dist's ammo.js chunk (physics, loaded only for items with physics) keeps Emscripten's node-only
    // require('fs'/'path') branch, never run in a browser: a bundler must leave them out (esbuild: external;
    // webpack: resolve.fallback { fs: false, path: false }).
    external: ['fs', 'path', 'crypto'],
    plugins: [reactFrom(reactDir)],
  });
  const inputs = Object.keys(result.metafile.inputs);
  const reacts = new Set(inputs.map((p) => p.match(/^(.*node_modules\/react)\/(?:index|cjs\/react\.)/)?.[1]).filter(Boolean));
  if (reacts.size !== 1) throw new Error(`${name}: the bundle holds ${reacts.size} copies of React: ${[...reacts].join(', ')}`);
  const sdk = inputs.filter((p) => p.startsWith('dist/'));
  if (!sdk.includes('dist/react.js') && variant.entry.includes('wrapper')) throw new Error(`${name}: truesize-tryon/react did not resolve to dist/react.js (${sdk.join(', ')})`);
  const js = result.outputFiles[0].text;
  return {
    js,
    log: `react-site: ${name} (${variant.entry}, React ${version} from ${relative(root, [...reacts][0]) || '.'}) bundled in ${((performance.now() - t0) / 1000).toFixed(1)} s, ${(js.length / 1e6).toFixed(2)} MB, SDK files ${sdk.length}`,
  };
}

const page = (name) => `<!doctype html>
<html lang="en">
<meta charset="utf-8">
<title>${name}</title>
<div id="root"></div>
<script type="module" src="./${name}.js"></script>
</html>
`;

/** Koa middleware for the web-test-runner config: the bundled React examples under /react-site/. */
export function reactSiteMiddleware(root, log = (m) => console.log(m)) {
  const bundles = new Map();
  return async (ctx, next) => {
    if (!ctx.path.startsWith(PREFIX)) return next();
    const rest = ctx.path.slice(PREFIX.length);
    try {
      ctx.set('Cache-Control', 'no-store');
      if (WORKERS.includes(rest)) {
        ctx.type = 'text/javascript';
        ctx.body = readFileSync(join(root, 'dist', rest));
        return;
      }
      const m = rest.match(/^([\w-]+)\.(html|js)$/);
      if (!m || !VARIANTS[m[1]]) {
        ctx.status = 404;
        ctx.body = `not in the React site: ${ctx.path} (${Object.keys(VARIANTS).join(', ')})`;
        return;
      }
      if (m[2] === 'html') {
        ctx.type = 'text/html; charset=utf-8';
        ctx.body = page(m[1]);
        return;
      }
      if (!bundles.has(m[1])) bundles.set(m[1], bundle(root, m[1]).then((b) => (log(b.log), b)));
      const b = await bundles.get(m[1]).catch((e) => {
        bundles.delete(m[1]);
        throw e;
      });
      ctx.type = 'text/javascript';
      ctx.body = b.js;
    } catch (error) {
      ctx.status = 500;
      ctx.type = 'text/plain';
      ctx.body = `react-site: ${error.stack ?? error}`;
      log(`react-site: ${error.stack ?? error}`);
    }
  };
}
