// Builds dist/: ESM library entries with three external (code-split so each item type and the calibration
// path load only when used), the tracking worker as one classic script (MediaPipe inside, it needs
// importScripts), and two self-contained builds (three inside, elements defined): an ES module for
// <script type="module"> and a classic IIFE for a plain <script src> tag (globals under TrueSizeTryOn).
import typescript from '@rollup/plugin-typescript';
import resolve from '@rollup/plugin-node-resolve';
import commonjs from '@rollup/plugin-commonjs';
import terser from '@rollup/plugin-terser';
import { existsSync, readdirSync } from 'node:fs';

// Every item type is a folder under src/items/ with an index.ts: each is an entry (dist/<type>.js, the
// package export truesize-tryon/items/<type>), so a new built-in type needs no edit here.
const itemEntries = Object.fromEntries(
  readdirSync('src/items', { withFileTypes: true })
    .filter((d) => d.isDirectory() && existsSync(`src/items/${d.name}/index.ts`))
    .map((d) => [d.name, `src/items/${d.name}/index.ts`]),
);

// Type-checking is `npm run typecheck`'s job; the build only transpiles (3x faster).
const ts = () =>
  typescript({ tsconfig: './tsconfig.json', declaration: false, declarationDir: undefined, outDir: 'dist', noCheck: true });
const minify = () => terser({ ecma: 2022, module: true, compress: { passes: 2 } });
const external = (id) => id === 'three' || id.startsWith('three/');
// ammo.js (the physics engine, loaded only for items with physics) is an Emscripten UMD script: commonjs turns
// it into a module with a default export (its node-only branch's fs/path requires stay unresolved, never run).
// Its Node-only branch's require("fs") / require("path") are replaced by empty objects: the branch never runs
// in a browser, and a bare require() left in an ES module makes integrators' bundlers (esbuild, webpack) fail.
const ammoNodeless = () => ({
  name: 'ammo-nodeless',
  transform(code, id) {
    if (!/node_modules\/ammojs-typed\/.*\.js$/.test(id)) return null;
    return { code: code.replace(/require\((["'])(fs|path)\1\)/g, '({})'), map: null };
  },
});
const ammo = () => [ammoNodeless(), commonjs({ include: /node_modules\/ammojs-typed\//, ignore: ['fs', 'path', 'crypto'] })];
// The one-file builds inline every dynamic import, which would put the physics engine (about 52 KB gzip of
// ammo.js glue) into every page that pastes the script. Instead their physics loader imports dist/physics.js
// (an ES module beside the script, like the workers) at run time, only when an item asks for physics.
const physicsBesideScript = () => ({
  name: 'physics-beside-script',
  resolveId(id, importer) {
    if (importer && /physics\/load\.js$/.test(id)) return '\0physics-beside-script';
    return null;
  },
  load(id) {
    if (id !== '\0physics-beside-script') return null;
    return "export const createAmmoWorld = (options) => import(/* @vite-ignore */ new URL('./physics.js', import.meta.url).href).then((m) => m.createAmmoWorld(options));";
  },
});

export default [
  {
    input: {
      index: 'src/index.ts',
      define: 'src/define.ts',
      plugin: 'src/plugin.ts',
      ...itemEntries,
      calibration: 'src/calibration/index.ts',
      // createAmmoWorld(): a few hundred bytes; the engine and the world are its dynamic imports (own chunks)
      physics: 'src/physics/load.ts',
      // truesize-tryon/react: the React 18 wrapper (react is an optional peer dependency, never bundled)
      react: 'src/react/index.ts',
    },
    external: (id) => external(id) || id === 'react' || id.startsWith('react/'),
    plugins: [resolve(), ammo(), ts(), minify()],
    output: {
      dir: 'dist',
      format: 'es',
      entryFileNames: '[name].js',
      chunkFileNames: '[name]-[hash].js',
      sourcemap: true,
    },
  },
  {
    input: 'src/tracking/worker/tracking-worker.ts',
    plugins: [resolve(), commonjs(), ts(), terser({ ecma: 2022 })],
    output: { file: 'dist/tracking-worker.js', format: 'iife', sourcemap: true },
  },
  {
    // The calibration solver for viewer.calibrate(), off the main thread (see src/calibration/solver-client.ts).
    input: 'src/calibration/worker/solver-worker.ts',
    plugins: [resolve(), ts(), terser({ ecma: 2022 })],
    output: { file: 'dist/calibration-worker.js', format: 'iife', sourcemap: true, inlineDynamicImports: true },
  },
  {
    input: 'src/standalone.ts',
    plugins: [physicsBesideScript(), resolve(), ts(), minify()],
    output: { file: 'dist/truesize-tryon.standalone.js', format: 'es', inlineDynamicImports: true, sourcemap: true },
  },
  {
    // Classic script: no import/export/import.meta in the output. Rollup rewrites import.meta.url (the
    // workers' base) to document.currentScript.src, read once when the script runs (src/standalone-classic.ts).
    input: 'src/standalone-classic.ts',
    plugins: [physicsBesideScript(), resolve(), ts(), terser({ ecma: 2022, compress: { passes: 2 } })],
    output: { file: 'dist/truesize-tryon.classic.js', format: 'iife', name: 'TrueSizeTryOn', inlineDynamicImports: true, sourcemap: true },
  },
];
