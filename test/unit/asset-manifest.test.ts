/**
 * The runtime manifest (scripts/assets-manifest.json "runtime", what `npx truesize-tryon assets` installs):
 * every file the SDK loads at run time has a public https origin (no mirror path), the set is exactly what
 * an asset-base must hold for src/core/assets.ts, its origins are the SDK's own defaults, and the pinned
 * checksums of the npm files are those of the installed packages. Also: every demo/test file either has a
 * public origin or is marked mirror-only (derived, optional), with how it was made.
 */
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { OFFICIAL_MODEL_URLS, OFFICIAL_OPENCV_URL, OFFICIAL_WASM_BASE, assetUrls } from '../../src/core/assets.js';
import { OFFICIAL_AMMO_WASM_URL, ammoWasmUrl } from '../../src/physics/load.js';

const ROOT = process.cwd();
interface Origin { url: string; sha256?: string; checksumFromMirror?: boolean }
interface RuntimeEntry { target: string; sha256: string; bytes: number; origin: Origin; npm?: { package: string; version: string; path: string }; mirror?: string; calibrationOnly?: boolean }
interface FileEntry { target: string; sha256: string; origin: Origin | string | null; mirrorOnly?: boolean; derivedFrom?: string; sourceUrl?: string; optional?: boolean }
const manifest = JSON.parse(readFileSync(join(ROOT, 'scripts/assets-manifest.json'), 'utf8')) as { runtime: RuntimeEntry[]; files: FileEntry[] };
const pkg = JSON.parse(readFileSync(join(ROOT, 'package.json'), 'utf8'));

/** A public origin: an absolute https URL on a real host (not a file, a mirror folder or a local server). */
function isPublicOrigin(url: unknown): boolean {
  if (typeof url !== 'string') return false;
  let u: URL;
  try {
    u = new URL(url);
  } catch {
    return false;
  }
  return u.protocol === 'https:' && u.hostname.includes('.') && !/^(localhost|127\.|10\.|192\.168\.)/.test(u.hostname) && !/\/(shared|mirror)\//.test(u.pathname);
}

describe('runtime asset manifest', () => {
  const byTarget = new Map(manifest.runtime.map((e) => [e.target, e]));

  it('gives every runtime asset a public https origin URL', () => {
    expect(manifest.runtime.length).toBeGreaterThanOrEqual(6);
    const bad = manifest.runtime.filter((e) => !isPublicOrigin(e.origin?.url)).map((e) => `${e.target}: ${JSON.stringify(e.origin)}`);
    expect(bad).toEqual([]);
    for (const e of manifest.runtime) {
      expect(e.sha256).toMatch(/^[0-9a-f]{64}$/);
      expect(e.bytes).toBeGreaterThan(0);
    }
  });

  it('holds exactly the files the SDK loads from an asset base', () => {
    const base = 'https://shop.example/tryon-assets/';
    const urls = assetUrls(base, 'https://shop.example/p/1');
    const rel = (u: string) => u.slice(base.length);
    const needed = [
      rel(urls.faceModel),
      rel(urls.handModel),
      rel(urls.segmentationModelUrl),
      rel(urls.poseModelUrl),
      rel(urls.headModel), // the head occluder's generic head (face items only; src/render/occluder.ts)
      rel(urls.opencv),
      'opencv/opencv_js.js', // imported by opencv/index.js
      rel(ammoWasmUrl({ assetBase: base, pageUrl: 'https://shop.example/p/1' })), // physics items only (src/physics/load.ts)
      // tasks-vision loads the classic loader in a classic worker and the module loader in a module worker
      ...['vision_wasm_internal.js', 'vision_wasm_internal.wasm', 'vision_wasm_module_internal.js', 'vision_wasm_module_internal.wasm'].map((f) => `${rel(urls.wasmBase)}/${f}`),
    ];
    expect([...byTarget.keys()].sort()).toEqual(needed.sort());
  });

  it('uses the SDK defaults (no asset base) as the origins', () => {
    expect(byTarget.get('models/face_landmarker.task')!.origin.url).toBe(OFFICIAL_MODEL_URLS.face);
    expect(byTarget.get('models/hand_landmarker.task')!.origin.url).toBe(OFFICIAL_MODEL_URLS.hand);
    expect(byTarget.get('models/selfie_segmentation.tflite')!.origin.url).toBe(OFFICIAL_MODEL_URLS.segmentation);
    expect(byTarget.get('models/pose_landmarker_lite.task')!.origin.url).toBe(OFFICIAL_MODEL_URLS.pose);
    const defaults = assetUrls(null, 'https://shop.example/p/1');
    expect(defaults.segmentationModelUrl).toBe(OFFICIAL_MODEL_URLS.segmentation);
    expect(defaults.poseModelUrl).toBe(OFFICIAL_MODEL_URLS.pose);
    expect(byTarget.get('opencv/index.js')!.origin.url).toBe(OFFICIAL_OPENCV_URL);
    expect(byTarget.get('ammo/ammo.wasm.wasm')!.origin.url).toBe(OFFICIAL_AMMO_WASM_URL);
    expect(byTarget.get('models/jeeliz_head_occluder.obj')!.origin.url).toBe(defaults.headModel);
    expect(ammoWasmUrl({ pageUrl: 'https://shop.example/p/1' })).toBe(OFFICIAL_AMMO_WASM_URL);
    for (const e of manifest.runtime.filter((x) => x.target.startsWith('mediapipe/wasm/'))) {
      expect(e.origin.url).toBe(`${OFFICIAL_WASM_BASE}/${e.target.split('/').pop()}`);
    }
  });

  it('pins the npm files to the installed dependency versions and bytes', () => {
    for (const e of manifest.runtime.filter((x) => x.npm)) {
      const { package: name, version, path } = e.npm!;
      expect(pkg.dependencies[name]).toBe(version);
      expect(e.origin.url).toContain(`${name}@${version}/`);
      const bytes = readFileSync(join(ROOT, 'node_modules', name, path));
      expect(createHash('sha256').update(bytes).digest('hex')).toBe(e.sha256);
      expect(bytes.length).toBe(e.bytes);
    }
  });

  it('agrees with the demo manifest on the models', () => {
    for (const e of manifest.runtime.filter((x) => x.target.startsWith('models/'))) {
      const f = manifest.files.find((x) => x.target === e.target)!;
      expect(f.sha256).toBe(e.sha256);
      expect((f.origin as Origin).url).toBe(e.origin.url);
    }
  });

  it('ships the CLI and the manifest in the package', () => {
    expect(pkg.bin['truesize-tryon']).toBe('./bin/truesize-tryon.mjs');
    expect(pkg.files).toEqual(expect.arrayContaining(['bin', 'scripts/assets-manifest.json', 'dist']));
  });
});

describe('demo and test media manifest', () => {
  it('gives every file a public origin, or marks it mirror-only with the public file it was derived from and how', () => {
    const bad = manifest.files
      .filter((f) => !(typeof f.origin === 'object' && f.origin && isPublicOrigin(f.origin.url)))
      .filter((f) => !(f.origin === null && f.mirrorOnly === true && isPublicOrigin(f.sourceUrl) && typeof f.derivedFrom === 'string' && f.derivedFrom.length > 10))
      .map((f) => `${f.target}: ${JSON.stringify(f.origin)}`);
    expect(bad).toEqual([]);
  });

  it('keeps the runtime free of mirror-only files (the SDK and the demo run without them)', () => {
    const mirrorOnly = new Set(manifest.files.filter((f) => f.mirrorOnly).map((f) => f.target));
    expect(manifest.runtime.filter((e) => mirrorOnly.has(e.target))).toEqual([]);
    // The demo names a mirror-only file only as an optional sample (examples/products.js leaves it out when absent).
    const products = readFileSync(join(ROOT, 'examples/products.js'), 'utf8');
    for (const target of mirrorOnly) {
      const file = target.split('/').pop()!;
      for (const line of products.split('\n').filter((l) => l.includes(file))) expect(line).toContain('optional: true');
    }
  });
});
